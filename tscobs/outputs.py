"""Output files that appear whole, together, or not at all.

Each file is first written to a temporary name beside its target; only when every file
of a command has been written are they renamed into place. A failure part way leaves
no file behind, and an unwritable target is reported before any work starts.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType

from tscobs.errors import OutputError, TscobsError

__all__ = [
    "JOURNALS",
    "Outputs",
    "check_writable",
    "journal_files",
    "refuse_overwrite",
    "same_file",
]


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


def same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """Whether two paths name one file: the same real path, or a hard link."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


JOURNALS = ("-wal", "-shm", "-journal")
"""The files SQLite keeps beside a database: they hold committed data too."""

_SQLITE_HEADER = b"SQLite format 3\x00"


def _is_store(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is an SQLite database, or nothing yet (a store to create).

    An input that does not exist yet is one a command creates (a result store); a
    file that exists counts when it begins with SQLite's header.
    """
    try:
        with open(path, "rb") as file:
            return file.read(len(_SQLITE_HEADER)) == _SQLITE_HEADER
    except FileNotFoundError:
        return True
    except OSError:
        return False


def journal_files(path: str | os.PathLike[str]) -> list[Path]:
    """The journal files SQLite keeps for the database ``path``.

    SQLite names them after the database's real path (a symbolic link to a store
    keeps its journals beside the file it points to), so both spellings count.
    """
    names = {os.fspath(path), os.path.realpath(path)}
    return [Path(name + suffix) for name in sorted(names) for suffix in JOURNALS]


def _inside(path: Path, folder: Path) -> bool:
    real, top = Path(os.path.realpath(path)), Path(os.path.realpath(folder))
    return real == top or top in real.parents


def refuse_overwrite(
    outputs: Mapping[str, str | os.PathLike[str] | None],
    inputs: Mapping[str, str | os.PathLike[str] | None] | None = None,
    folders: Mapping[str, str | os.PathLike[str] | None] | None = None,
) -> None:
    """The one rule for every command: no output may overwrite an input.

    Args:
        outputs: flag -> the file a command will write (``None``: not asked for).
        inputs: flag -> a file it reads (the store, a config, a costs file).
        folders: flag -> a folder it reads or manages (a run directory, a study):
            no output may lie inside one.

    Symbolic and hard links count: a path that resolves to an input, or shares its
    inode, is that input. A store's journal files (``-wal``, ``-shm``,
    ``-journal``) are the store: a committed transaction may still lie in its
    ``-wal``, so replacing it would lose the transaction.

    Raises:
        OutputError: naming the output, the input, and what to do instead.
    """
    named = [(f, Path(p)) for f, p in outputs.items() if p is not None]
    for flag, path in named:
        for other, source in (inputs or {}).items():
            if source is not None:
                _refuse_input((flag, path), (other, source))
        for other, folder in (folders or {}).items():
            if folder is not None and _inside(path, Path(folder)):
                raise OutputError(
                    f"{flag} {str(path)!r} lies inside {other} {str(folder)!r}, which "
                    "this command reads or manages: write it outside that folder"
                )
    for i, (flag, path) in enumerate(named):
        for other, other_path in named[i + 1 :]:
            if same_file(path, other_path):
                raise OutputError(
                    f"{flag} and {other} both name {str(path)!r}: give each its own "
                    "path"
                )


def _refuse_input(
    output: tuple[str, Path], source: tuple[str, str | os.PathLike[str]]
) -> None:
    """Refuse an output (flag, path) that is an input (flag, path) or its journal."""
    (flag, path), (other, read) = output, source
    if same_file(path, read):
        raise OutputError(
            f"{flag} {str(path)!r} is {other} {str(read)!r}, which this "
            "command reads; writing it would destroy it: give another path"
        )
    if _is_store(read):
        for journal in journal_files(read):
            if same_file(path, journal):
                raise OutputError(
                    f"{flag} {str(path)!r} is a journal file of {other} "
                    f"{str(read)!r}, which holds part of its data; writing "
                    "it would destroy the store: give another path"
                )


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
