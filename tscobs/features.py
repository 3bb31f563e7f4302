"""Feature spaces and masks: the one vocabulary of tscobs.

A :class:`FeatureSpace` is an ordered tuple of named feature groups; a :class:`Mask` is
a subset of them. Masks are written ``x+y`` (groups joined by ``+``, always printed in
space order), as a bit string ``110`` (one digit per group, in space order), or as
``none`` / ``all``.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TypeAlias

from tscobs.errors import InvalidMaskError, UnknownGroupError, unknown

__all__ = ["FeatureSpace", "Mask", "MaskLike"]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_RESERVED = ("none", "all", "every")


class FeatureSpace:
    """An ordered collection of named feature groups.

    Args:
        groups: the group names, in the order used for bit strings and printing. Names
            are identifiers (letters, digits, ``_``; not starting with a digit), unique,
            and not ``none``, ``all`` or ``every`` in any case.

    Example:
        >>> space = FeatureSpace(["x", "y", "t"])
        >>> str(space.mask("110"))
        'x+y'
        >>> [str(m) for m in space.mask("x").neighbours()]
        ['none', 'x+y', 'x+t']
    """

    __slots__ = ("_groups", "_index")

    def __init__(self, groups: Sequence[str]) -> None:
        names = tuple(groups)
        if not names:
            raise InvalidMaskError("a feature space needs at least one group")
        for name in names:
            if not isinstance(name, str) or not _NAME.match(name):
                raise InvalidMaskError(
                    f"invalid group name {name!r}: use letters, digits and '_', "
                    "not starting with a digit"
                )
            if name.lower() in _RESERVED:
                raise InvalidMaskError(f"{name!r} is reserved and cannot name a group")
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise InvalidMaskError(f"duplicate group names: {', '.join(duplicates)}")
        self._groups = names
        self._index = {name: i for i, name in enumerate(names)}

    @property
    def groups(self) -> tuple[str, ...]:
        """The group names in space order."""
        return self._groups

    def __len__(self) -> int:
        return len(self._groups)

    def __iter__(self) -> Iterator[str]:
        return iter(self._groups)

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FeatureSpace) and other._groups == self._groups

    def __hash__(self) -> int:
        return hash(self._groups)

    def __repr__(self) -> str:
        return f"FeatureSpace({list(self._groups)!r})"

    def index(self, name: str) -> int:
        """Return the position of group ``name``; raise :class:`UnknownGroupError`."""
        try:
            return self._index[name]
        except KeyError:
            raise UnknownGroupError(
                unknown("feature group", name, self._groups)
            ) from None

    def all(self) -> Mask:
        """The mask that selects every group."""
        return Mask(self, (True,) * len(self))

    def none(self) -> Mask:
        """The empty mask."""
        return Mask(self, (False,) * len(self))

    def mask(self, spec: MaskLike) -> Mask:
        """Parse a mask.

        Args:
            spec: a :class:`Mask` of this space (returned as is); a string: ``all``,
                ``none``, a bit string with one ``0``/``1`` per group in space order
                (``110``), or group names joined by ``+`` in any order (``y+x``); or an
                iterable of group names.

        Raises:
            UnknownGroupError: a name that is not a group of this space (the message
                lists the valid ones).
            InvalidMaskError: an empty string, a bit string of the wrong length, or
                a group named twice.
        """
        if isinstance(spec, Mask):
            if spec.space != self:
                raise InvalidMaskError(
                    f"mask {spec} belongs to {spec.space!r}, not to {self!r}"
                )
            return spec
        if isinstance(spec, str):
            parsed = self._parse_text(spec.strip())
            if isinstance(parsed, Mask):
                return parsed
            names: Iterable[str] = parsed
        else:
            names = spec
        selected = [False] * len(self)
        for name in names:
            if not isinstance(name, str) or not name:
                raise InvalidMaskError(f"invalid group name {name!r} in mask {spec!r}")
            i = self.index(name)
            if selected[i]:
                raise InvalidMaskError(
                    f"group {name!r} is listed twice in mask {spec!r}; name each "
                    "group once"
                )
            selected[i] = True
        return Mask(self, tuple(selected))

    def _parse_text(self, text: str) -> Mask | list[str]:
        """``all``, ``none`` or a bit string as a mask; else the '+'-joined names."""
        if not text:
            raise InvalidMaskError(
                "empty mask; give group names joined by '+' "
                f"({'+'.join(self._groups)}), a bit string, 'all' or 'none'"
            )
        lowered = text.lower()
        if lowered == "all":
            return self.all()
        if lowered == "none":
            return self.none()
        if set(text) <= {"0", "1"}:
            if len(text) != len(self):
                raise InvalidMaskError(
                    f"bit string {text!r} has {len(text)} digits; the space has "
                    f"{len(self)} groups ({', '.join(self._groups)})"
                )
            return Mask(self, tuple(c == "1" for c in text))
        return [part.strip() for part in text.split("+")]

    def masks(self) -> list[Mask]:
        """Every mask of the space, ``2 ** len(self)`` of them, in bit-string order."""
        return [
            Mask(self, bits)
            for bits in itertools.product((False, True), repeat=len(self))
        ]


@dataclass(frozen=True)
class Mask:
    """A subset of a :class:`FeatureSpace`'s groups. Hashable, ordered by bit string.

    Build masks with :meth:`FeatureSpace.mask` rather than directly.

    Attributes:
        space: the feature space the mask belongs to.
        bits: one flag per group, in space order.
    """

    space: FeatureSpace
    bits: tuple[bool, ...]

    def __post_init__(self) -> None:
        if len(self.bits) != len(self.space):
            raise InvalidMaskError(
                f"mask has {len(self.bits)} bits for a space of "
                f"{len(self.space)} groups"
            )

    @property
    def groups(self) -> tuple[str, ...]:
        """The selected group names, in space order."""
        return tuple(
            g for g, on in zip(self.space.groups, self.bits, strict=True) if on
        )

    @property
    def bitstring(self) -> str:
        """The mask as ``0``/``1`` digits in space order, e.g. ``110``."""
        return "".join("1" if on else "0" for on in self.bits)

    @property
    def is_empty(self) -> bool:
        """Whether no group is selected."""
        return not any(self.bits)

    def __str__(self) -> str:
        return "+".join(self.groups) if any(self.bits) else "none"

    def __repr__(self) -> str:
        return f"Mask({str(self)!r})"

    def __len__(self) -> int:
        """The number of selected groups."""
        return sum(self.bits)

    def __contains__(self, name: object) -> bool:
        return (
            isinstance(name, str)
            and name in self.space
            and self.bits[self.space.index(name)]
        )

    def __lt__(self, other: Mask) -> bool:
        return self.bits < other.bits

    def flip(self, name: str) -> Mask:
        """Return this mask with group ``name`` toggled."""
        i = self.space.index(name)
        bits = list(self.bits)
        bits[i] = not bits[i]
        return Mask(self.space, tuple(bits))

    def neighbours(self) -> list[Mask]:
        """The masks that differ from this one in exactly one group, in space order."""
        return [self.flip(name) for name in self.space.groups]


MaskLike: TypeAlias = "Mask | str | Iterable[str]"
"""What :meth:`FeatureSpace.mask` accepts: a Mask, a mask string, or group names."""
