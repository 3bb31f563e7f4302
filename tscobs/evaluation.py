"""The old path of :mod:`tscobs.engine.evaluation` (issue 43).

It still works, with a DeprecationWarning on each use, and goes in the next release.
"""

from typing import Any

from tscobs.lazy import moved


def __getattr__(name: str) -> Any:
    return moved(__name__, "tscobs.engine.evaluation", name)
