"""Output files that appear whole, together, or not at all.

Each file is first written to a temporary name beside its target; only when every file
of a command has been written are they renamed into place. A failure part way leaves
no file behind, and an unwritable target is reported before any work starts.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from types import TracebackType

from tscobs.errors import OutputError, TscobsError

__all__ = ["Outputs", "check_writable"]


def check_writable(path: str | os.PathLike[str]) -> Path:
    """Raise :class:`TscobsError` unless a file can be created at ``path``."""
    target = Path(path)
    folder = target.parent
    if not folder.is_dir():
        raise OutputError(
            f"cannot write {str(target)!r}: folder {str(folder)!r} does not exist"
        )
    if target.is_dir():
        raise OutputError(f"cannot write {str(target)!r}: it is a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(
            f"cannot write {str(target)!r}: folder {str(folder)!r} is not writable"
        )
    return target


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class Outputs:
    """A set of files written together: ``with Outputs() as out: out.temp(path)``.

    :meth:`temp` returns a temporary path to write the file to; leaving the block
    without an error renames every temporary file to its target, an error removes
    them all.
    """

    def __init__(self) -> None:
        self._pending: list[tuple[Path, Path]] = []

    def temp(self, target: str | os.PathLike[str]) -> Path:
        """A temporary path beside ``target`` to write it to."""
        final = check_writable(target)
        try:
            fd, name = tempfile.mkstemp(
                prefix=f".{final.name}.", suffix=final.suffix, dir=final.parent
            )
        except OSError as error:
            raise OutputError(
                f"cannot write {str(target)!r}: {error.strerror}"
            ) from None
        os.close(fd)
        os.chmod(name, 0o666 & ~_umask())
        self._pending.append((Path(name), final))
        return Path(name)

    def __enter__(self) -> Outputs:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if kind is None:
            try:
                for tmp, final in self._pending:
                    os.replace(tmp, final)
            except OSError as failure:
                name = self._target(failure.filename)
                self._discard()
                raise OutputError(
                    f"cannot write {name!r}: {failure.strerror}"
                ) from None
        else:
            name = self._target(getattr(error, "filename", None))
            self._discard()
            if isinstance(error, OSError) and not isinstance(error, TscobsError):
                raise OutputError(
                    f"cannot write {name or 'an output'!r}: {error.strerror}"
                ) from None

    def _target(self, filename: object) -> str | None:
        """The user's path for a temporary file's name (errors name the target)."""
        if filename is None:
            return None
        for tmp, final in self._pending:
            if str(tmp) == str(filename):
                return str(final)
        return str(filename)

    def _discard(self) -> None:
        for tmp, _ in self._pending:
            tmp.unlink(missing_ok=True)
        self._pending = []
