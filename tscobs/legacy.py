"""Old call forms kept for one release, each use with a DeprecationWarning (issue 43).

A public function or constructor whose many parameters became one settings object
keeps its old keywords for one release: it takes them as ``**old`` and hands them to
:func:`old_keywords`, which refuses a name the function never had (as Python would)
and warns, naming the new form, at the caller's line.

Example:
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     old_keywords("f", {"a": 1}, ("a", "b"), "f(Options(a=1))", stacklevel=2)
    {'a': 1}
    >>> str(seen[0].message).split(" (")[0]
    'f(..., a=...) is deprecated: write f(Options(a=1))'
"""

from __future__ import annotations

import warnings
from collections.abc import Collection, Mapping
from typing import Any

__all__ = ["old_form", "old_keywords"]


def old_form(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn that the call form ``old`` is deprecated in favour of ``new``.

    ``stacklevel`` 3 points at the caller of the function that calls this.
    """
    warnings.warn(
        f"{old} is deprecated: write {new} (the old form goes in the next release)",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


def old_keywords(
    function: str,
    given: Mapping[str, Any],
    known: Collection[str],
    new: str,
    *,
    stacklevel: int = 3,
) -> dict[str, Any]:
    """The old keywords ``given`` to ``function``, checked, with a warning if any.

    Args:
        function: the function's name, as the messages show it.
        given: the keywords its ``**old`` received.
        known: the old keywords it still takes.
        new: the new form, as the warning shows it.
        stacklevel: as for :func:`warnings.warn`, counted from the function that
            calls this (3: that function's caller).

    Raises:
        TypeError: a keyword that is not one of ``known``.
    """
    for name in given:
        if name not in known:
            raise TypeError(f"{function}() got an unexpected keyword argument {name!r}")
    if given:
        names = ", ".join(f"{k}=..." for k in given)
        old_form(f"{function}(..., {names})", new, stacklevel=stacklevel + 1)
    return dict(given)
