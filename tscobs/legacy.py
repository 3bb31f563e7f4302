"""Old call forms kept for one release, each use with a DeprecationWarning (issue 43).

A public function or constructor whose many parameters became settings objects keeps
its old form for one release: it takes the old keywords as ``**old`` (and the old
positional arguments, if it had any, as ``*legacy``) and hands them to an
:class:`OldForm`, which says where each old argument goes now. Its
:meth:`~OldForm.read` refuses what Python would have refused (too many positional
arguments, an argument given twice, a keyword the function never had) and a setting
given both ways (a new parameter and its old keywords), then warns once, naming the
new form, at the caller's line.

Example:
    >>> import warnings
    >>> form = OldForm("f", {"options": ("a", "b")}, {"options": "f(Options({}))"})
    >>> with warnings.catch_warnings(record=True) as seen:
    ...     warnings.simplefilter("always")
    ...     form.read((), {"a": 1}, {"options": None}, stacklevel=2)
    {'options': {'a': 1}}
    >>> str(seen[0].message).split(" (the")[0]
    'f(..., a=...) is deprecated: write f(Options(a=...))'
    >>> form.read((), {"a": 1}, {"options": "given"})
    Traceback (most recent call last):
    ...
    TypeError: f(): give options= or its old keywords (a), not both
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["OldForm", "old_form"]


def old_form(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn that the call form ``old`` is deprecated in favour of ``new``.

    ``stacklevel`` counts from here: 3 points at the caller of the function that
    calls this.
    """
    warnings.warn(
        f"{old} is deprecated: write {new} (the old form goes in the next release)",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


@dataclass(frozen=True)
class OldForm:
    """A function's call form of before issue 43, and where its old arguments go now.

    Attributes:
        function: the function's name, as the messages show it.
        groups: each new parameter -> the old keywords that are now its fields, in
            the order the warning names them.
        new: each new parameter -> how the warning writes it; ``{}`` in it stands
            for the old keywords given (``a=..., b=...``).
        positional: the old positional parameters, in order, that the call's extra
            positional arguments are (each also one of ``groups``' keywords).
        before: the positional parameters before them, for the count that the
            refusal of too many shows.

    Raises:
        ValueError: at construction, a group without its new form, or a positional
            parameter that is no group's keyword (a mistake in the library).
    """

    function: str
    groups: Mapping[str, tuple[str, ...]]
    new: Mapping[str, str]
    positional: tuple[str, ...] = ()
    before: int = 0

    def __post_init__(self) -> None:
        missing = [g for g in self.groups if g not in self.new]
        strays = [k for k in self.positional if k not in self.known]
        if missing or strays:
            raise ValueError(
                f"OldForm {self.function}: no new form for {missing}, or positional "
                f"parameters in no group: {strays}"
            )

    @property
    def known(self) -> frozenset[str]:
        """Every old keyword the function still takes."""
        return frozenset(k for names in self.groups.values() for k in names)

    def read(
        self,
        positional: Sequence[Any],
        keywords: Mapping[str, Any],
        given: Mapping[str, Any],
        *,
        stacklevel: int = 3,
    ) -> dict[str, dict[str, Any]]:
        """The old arguments of one call, by new parameter; warns when there are any.

        Args:
            positional: the old positional arguments given.
            keywords: the old keywords given (the function's ``**old``).
            given: the new parameters given (``None``: not given).
            stacklevel: where the warning points, counted from here: 3 (the
                default) is the line that called the function that calls this.

        Returns:
            Each new parameter -> its old arguments given (empty where none was).

        Raises:
            TypeError: too many positional arguments, an argument given twice, a
                keyword that is neither old nor new (as Python says them), or a new
                parameter given together with its old keywords.
        """
        old = self._named(positional, keywords)
        parts = {
            new: {k: old[k] for k in names if k in old}
            for new, names in self.groups.items()
        }
        for new, part in parts.items():
            if part and given.get(new) is not None:
                raise TypeError(
                    f"{self.function}(): give {new}= or its old keywords "
                    f"({', '.join(part)}), not both"
                )
        if old:
            names = ", ".join(f"{k}=..." for k in old)
            old_form(
                f"{self.function}(..., {names})",
                self._new_form(parts),
                stacklevel=stacklevel + 1,
            )
        return parts

    def _named(
        self, positional: Sequence[Any], keywords: Mapping[str, Any]
    ) -> dict[str, Any]:
        """The positional and keyword arguments by name, refused as Python would."""
        f = self.function
        if len(positional) > len(self.positional):
            most, got = (
                self.before + len(self.positional),
                self.before + len(positional),
            )
            raise TypeError(
                f"{f}() takes at most {most} positional arguments ({got} given)"
            )
        named = dict(zip(self.positional, positional, strict=False))
        for name in keywords:
            if name in named:
                raise TypeError(f"{f}() got multiple values for argument {name!r}")
            if name not in self.known:
                raise TypeError(f"{f}() got an unexpected keyword argument {name!r}")
        return {**named, **keywords}

    def _new_form(self, parts: Mapping[str, Mapping[str, Any]]) -> str:
        """The new form of the old arguments ``parts``, as the warning writes it."""
        return ", ".join(
            self.new[new].format(", ".join(f"{k}=..." for k in part))
            for new, part in parts.items()
            if part
        )
