"""The exceptions tscobs raises, each with a message that says what is wrong.

Every error a user can cause derives from :class:`TscobsError`; the command line prints
its message on one line and exits with code 2. Subclasses also derive from the builtin
type a Python caller would expect (``ValueError`` for bad values, ``KeyError`` is
avoided because its ``str()`` adds quotes).
"""

from __future__ import annotations

__all__ = [
    "InvalidMaskError",
    "ProblemError",
    "TscobsError",
    "UnknownGroupError",
    "UnknownNameError",
]


class TscobsError(Exception):
    """Base class of every error that tscobs raises on purpose."""


class InvalidMaskError(TscobsError, ValueError):
    """A mask that cannot be parsed, or an empty one where one is needed."""


class UnknownGroupError(InvalidMaskError):
    """A feature group name that the feature space does not have."""


class UnknownNameError(TscobsError, ValueError):
    """A name (problem, policy family, test, option) that is not in its registry."""


class ProblemError(TscobsError, ValueError):
    """A problem or env that cannot be used as given (spaces, indices, options)."""


def unknown(kind: str, name: str, valid: list[str] | tuple[str, ...]) -> str:
    """Return the message for an unknown name: what it is and what would be valid.

    Args:
        kind: what the name names, e.g. ``"problem"``.
        name: the name that was given.
        valid: the names that would have been accepted.
    """
    return f"unknown {kind} {name!r}; valid: {', '.join(valid)}"
