"""The old path of :func:`tscobs.problems.base.problem_kind` and ``episode_metrics``.

What kind a problem is belongs to what a problem is (issue 43): this path still
works, with a DeprecationWarning on each use, and goes in the next release.
"""

from typing import Any

from tscobs.lazy import moved


def __getattr__(name: str) -> Any:
    return moved(__name__, "tscobs.problems.base", name)
