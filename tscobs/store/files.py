"""A store's SQLite file, opened safely: nothing is written to a file not known ours.

An existing file is first inspected read-only; only once it is known to be a store
(or an empty database, or one holding exactly the store's tables) is it written to.
Any other file (not SQLite at all, another application's database, a damaged one, one
written by a newer tscobs) is refused with a clear error and its bytes are left as they
were. A new store gets its tables, its application id and its schema version in one
transaction, so a creation that is interrupted or raced by another process leaves
either nothing or a whole store. SQLite's errors become one-line errors here
(:meth:`StoreFile.error`); a write that fails because the disk is full raises
:class:`~tscobs.errors.StoreWriteError`.

What the store keeps in the file, and how it reads and writes it, is
:class:`tscobs.store.Store`'s.
"""

from __future__ import annotations

import random
import sqlite3
import time
from collections.abc import Callable, Set
from contextlib import suppress
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from tscobs.errors import StoreError, StoreWriteError, TscobsError

__all__ = ["TIMEOUT", "FileFormat", "StoreFile", "is_disk_failure", "rollback"]

_SQLITE_MAGIC = b"SQLite format 3\x00"
_JOURNAL_MAGIC = bytes.fromhex("d9d505f920a163d7")
# SQLite's result codes (the low byte of an extended code) that this module tells apart.
_SQLITE_CORRUPT = 11
_SQLITE_FULL = 13
_SQLITE_IOERR = 10
_SQLITE_NOTADB = 26
_SQLITE_BUSY = 5
_SQLITE_READONLY_ROLLBACK = 776
TIMEOUT = 60.0
"""Seconds to wait for another process's lock."""


# What SQLite's messages say, for a Python (3.10) whose errors lack sqlite_errorcode.
_MESSAGES = {
    "database disk image is malformed": _SQLITE_CORRUPT,
    "file is not a database": _SQLITE_NOTADB,
    "database or disk is full": _SQLITE_FULL,
    "disk I/O error": _SQLITE_IOERR,
    "database is locked": _SQLITE_BUSY,
}


def _code(error: sqlite3.Error) -> int | None:
    """The SQLite result code of an error (extended where Python has it), or None."""
    code = getattr(error, "sqlite_errorcode", None)
    if code is not None:
        return int(code)
    return next((c for text, c in _MESSAGES.items() if text in str(error)), None)


def _is(error: sqlite3.Error, *codes: int) -> bool:
    """Whether an error's primary result code is one of ``codes``."""
    code = _code(error)
    return code is not None and code & 0xFF in codes


def is_disk_failure(error: sqlite3.Error) -> bool:
    """Whether an error says a write (or the disk under it) failed: full, I/O error."""
    return _is(error, _SQLITE_FULL, _SQLITE_IOERR)


def _use_wal(db: sqlite3.Connection) -> None:
    """Put the database in WAL mode (once; it stays so), waiting for other processes.

    Switching a rollback-journal file takes an exclusive lock, and where two processes
    want it at once SQLite answers one of them "database is locked" without waiting
    (that would deadlock), so the switch is retried until it is done or times out.
    """
    deadline = time.monotonic() + TIMEOUT
    while True:
        try:
            if db.execute("PRAGMA journal_mode").fetchone()[0] != "wal":
                db.execute("PRAGMA journal_mode=WAL").fetchall()
            return
        except sqlite3.OperationalError as error:
            if not _is(error, _SQLITE_BUSY) or time.monotonic() > deadline:
                raise
            time.sleep(random.uniform(0.005, 0.05))


def _plausible(header: bytes) -> bool:
    """Whether the first 100 bytes of a file are a valid SQLite header.

    That is, a page size (a power of two from 512 to 65536) and the fixed payload
    fractions (64, 32, 32) at their offsets.
    """
    if len(header) < 100:
        return False
    size = int.from_bytes(header[16:18], "big")
    size = 65536 if size == 1 else size
    return 512 <= size <= 65536 and size & (size - 1) == 0 and header[21:24] == b"@  "


def _normalized(sql: str) -> str:
    return " ".join(sql.split())


@cache
def _own_schema(schema: str) -> dict[str, str]:
    """Each name in ``schema`` -> its CREATE statement, as SQLite records it."""
    db = sqlite3.connect(":memory:")
    try:
        db.executescript(schema)
        return {
            name: _normalized(sql)
            for name, sql in db.execute(
                "SELECT name, sql FROM sqlite_master WHERE sql IS NOT NULL"
            )
        }
    finally:
        db.close()


@dataclass(frozen=True)
class FileFormat:
    """What a store's SQLite file holds: its schema, version and application id.

    Attributes:
        schema: the store's CREATE statements (``IF NOT EXISTS``), ``;``-separated.
        version: the schema version a store of this tscobs has.
        application_id: the id in SQLite's header that marks the file as a store.
        optional: tables a store of an earlier version may lack: opening it does
            not add them (the store adds each where it first writes to it).
    """

    schema: str
    version: int
    application_id: int
    optional: Set[str] = frozenset()


class StoreFile:
    """The SQLite file of a store of format ``layout``.

    Args:
        path: the file.
        layout: its schema, version, application id and optional tables.
        readonly: open to read only: nothing is created or changed.
        audit: for a writer, a check of what the file holds (read-only, before the
            first write): the one-line reason it is damaged, or None. SQLite's own
            check passes a file whose rows hold what the store cannot read (a return
            of ``'abc'``); found only later, the file would already be changed.
    """

    def __init__(
        self,
        path: Path,
        layout: FileFormat,
        *,
        readonly: bool = False,
        audit: Callable[[sqlite3.Connection], str | None] | None = None,
    ) -> None:
        self.path = path
        self.schema = layout.schema
        self.version = layout.version
        self.application_id = layout.application_id
        self.optional = frozenset(layout.optional)
        self.readonly = readonly
        self.audit = audit

    def open(self) -> sqlite3.Connection:
        """The connection to the file, once it is known to be (or to become) a store.

        A writer's file is created (with its folder) if missing, put in WAL mode and
        given what it lacks; a reader's must exist, and its journal mode is left as
        it is.

        Raises:
            StoreError: the file is not a store (or cannot become one); a reader's
                file is missing or empty.
        """
        if self.path.is_dir():
            raise StoreError(f"{self.path} is a folder, not a store file")
        if self.readonly:
            return self._open_readonly()
        try:
            # Everything is read (read-only) before anything is written.
            to_write = self._inspect_file()
            self.path.parent.mkdir(parents=True, exist_ok=True)
            return self._connect(to_write)
        except sqlite3.Error as error:
            raise self.error(error) from None
        except OSError as error:
            raise StoreError(f"{self.path} cannot be opened: {error}") from None

    def _connect_readonly(self) -> sqlite3.Connection:
        """A read-only connection; in a read-only folder, the file as it is.

        SQLite needs to create a ``-shm`` file beside a WAL-mode database even to read
        it. Where it cannot (a read-only folder) and no ``-wal`` or journal holds
        writes not yet in the file, the file alone is read (``immutable``).
        """
        uri = self.path.absolute().as_uri()
        db = sqlite3.connect(uri + "?mode=ro", uri=True, timeout=TIMEOUT)
        try:
            db.execute("SELECT count(*) FROM sqlite_master").fetchone()
        except sqlite3.OperationalError:
            db.close()
            pending = (Path(f"{self.path}-{s}").exists() for s in ("wal", "journal"))
            if any(pending):
                raise
            return sqlite3.connect(uri + "?immutable=1", uri=True)
        return db

    def _open_readonly(self) -> sqlite3.Connection:
        """Open an existing store to read only: nothing is created or changed.

        A missing or empty file is refused (a reader has nothing to read there), and
        the journal mode is left as it is.
        """
        p = self.path
        if not p.is_file():
            raise StoreError(f"no result store at {str(p)!r} (this command only reads)")
        if p.stat().st_size == 0:
            raise StoreError(f"{str(p)!r} is an empty file, not a tscobs store")
        try:
            if self._inspect_file():
                raise StoreError(f"{str(p)!r} holds no tscobs tables: not a store")
            return self._connect_readonly()
        except sqlite3.Error as error:
            raise self.error(error) from None

    def _inspect_file(self) -> bool:
        """Check, without writing, that the file is (or may become) a store.

        Returns:
            whether anything must be created (tables, application id, schema version).

        Raises:
            StoreError: the file is not SQLite, another application's, damaged or newer.
        """
        p = self.path
        if not p.exists():
            return True
        if self._was_empty_before_journal():
            # The first write to a new database was interrupted (its journal records an
            # empty file): SQLite rolls it back, to the empty file, when opened.
            self._recover()
        with open(p, "rb") as f:
            header = f.read(100)
        if not header:
            return True
        if not header.startswith(_SQLITE_MAGIC):
            raise StoreError(
                f"{p} is not a tscobs store (not an SQLite database); "
                "give another --db path"
            )
        if not _plausible(header):
            raise StoreError(
                f"{p} is a damaged SQLite database (its header is not valid) and was "
                "left as it is; give another --db path"
            )
        # The id in the file itself can be older than the one in its WAL, but a file
        # marked as another application's is refused before it is even opened.
        app_id = int.from_bytes(header[68:72], "big")
        if app_id not in (0, self.application_id):
            raise self._foreign_id(app_id)
        try:
            return self._inspect_readonly()
        except sqlite3.OperationalError as error:
            code = _code(error)
            hot = code == _SQLITE_READONLY_ROLLBACK or (
                code is None
                and "readonly database" in str(error)
                and Path(f"{p}-journal").exists()
            )
            if not hot:
                raise
        # A rollback-journal database whose last write was interrupted: SQLite rolls the
        # write back when the file is next opened for writing. That is done here only
        # for a file of ours (the one case left: it was empty before, is done above).
        if app_id != self.application_id:
            raise StoreError(
                f"{p} is an SQLite database with an interrupted write of another "
                f"program ({p.name}-journal); open it with that program, or give "
                "another --db path"
            )
        self._recover()
        return self._inspect_readonly()

    def _recover(self) -> None:
        """Open the file for writing, so SQLite rolls back an interrupted write."""
        db = sqlite3.connect(self.path, timeout=TIMEOUT)
        try:
            db.execute("SELECT count(*) FROM sqlite_master").fetchone()
        except sqlite3.DatabaseError as error:
            if is_disk_failure(error) or _is(error, _SQLITE_BUSY):
                raise
            # Not (or no longer) an SQLite file: what it is, is found out next.
        finally:
            db.close()

    def _was_empty_before_journal(self) -> bool:
        """Whether a rollback journal beside the file records an empty database."""
        try:
            with open(f"{self.path}-journal", "rb") as f:
                header = f.read(28)
        except OSError:
            return False
        return header.startswith(_JOURNAL_MAGIC) and header[16:20] == b"\0\0\0\0"

    def _inspect_readonly(self) -> bool:
        db = self._connect_readonly()
        try:
            to_write = self._inspect(db)
            check = db.execute("PRAGMA quick_check").fetchall()
            if not check or check[0][0] != "ok":
                # SQLite lists every problem it found: one line says the first.
                lines = [
                    line
                    for row in check
                    for line in str(row[0]).splitlines()
                    if line.strip()
                ] or ["?"]
                more = f", and {len(lines) - 1} more" if len(lines) > 1 else ""
                raise StoreError(
                    f"{self.path} is damaged ({lines[0].strip()}{more}) and was "
                    "left as it is; give another --db path"
                )
            damage = None if self.readonly or not self.audit else self.audit(db)
            if damage is not None:
                raise StoreError(damage)
            return to_write
        finally:
            db.close()

    def _inspect(self, db: sqlite3.Connection) -> bool:
        """Check what ``db`` holds; whether tables, id or version must be written."""
        app_id = int(db.execute("PRAGMA application_id").fetchone()[0])
        if app_id not in (0, self.application_id):
            raise self._foreign_id(app_id)
        objects = db.execute("SELECT type, name, sql FROM sqlite_master").fetchall()
        names = {name for _, name, _ in objects}
        own = _own_schema(self.schema)
        if app_id == 0 and objects:
            # Without our id, only tscobs' own tables (left, say, by an old tscobs whose
            # creation was interrupted) make a file ours.
            user_version = int(db.execute("PRAGMA user_version").fetchone()[0])
            ours = user_version == 0 and all(
                own.get(name) == _normalized(sql)
                if sql is not None
                else kind == "index" and name.startswith("sqlite_autoindex_")
                for kind, name, sql in objects
            )
            if not ours:
                # Its own tables first: they say whose it is.
                tables = sorted(
                    (name for kind, name, _ in objects if kind == "table"),
                    key=lambda name: name in own,
                )
                raise StoreError(
                    f"{self.path} is an SQLite database of another application "
                    f"(tables: {', '.join(tables[:5]) or 'none'}); "
                    "give another --db path"
                )
        version = None
        if "meta" in names:
            row = db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
            if row is not None:
                try:
                    version = int(row[0])
                except (TypeError, ValueError):
                    version = 0
                if version < 1:
                    raise StoreError(
                        f"{self.path} has an unreadable schema version {row[0]!r}; "
                        "give another --db path"
                    )
                if version > self.version:
                    raise StoreError(
                        f"{self.path} was written by a newer tscobs (schema "
                        f"{version}); upgrade tscobs"
                    )
        needed = own.keys() - self.optional
        return app_id == 0 or version != self.version or not needed <= names

    def _connect(self, to_write: bool) -> sqlite3.Connection:
        """Open the (inspected) file for writing: WAL mode, and what is missing."""
        db = sqlite3.connect(self.path, timeout=TIMEOUT)
        try:
            _use_wal(db)
            db.execute("PRAGMA synchronous=NORMAL")
            if to_write:
                self._create(db)
        except BaseException:
            db.close()
            raise
        return db

    def _create(self, db: sqlite3.Connection) -> None:
        """Tables, application id and schema version, in one transaction."""
        db.execute("BEGIN IMMEDIATE")
        try:
            # Another process may have created the store since it was inspected.
            if self._inspect(db):
                db.execute(f"PRAGMA application_id={self.application_id}")
                for statement in self.schema.split(";"):
                    if statement.strip():
                        db.execute(statement)
                db.execute(
                    "INSERT OR IGNORE INTO meta VALUES ('schema', ?)",
                    (str(self.version),),
                )
            db.commit()
        except BaseException:
            rollback(db)
            raise

    def _foreign_id(self, app_id: int) -> StoreError:
        return StoreError(
            f"{self.path} is another application's SQLite database "
            f"(application id {app_id:#x}); give another --db path"
        )

    def error(self, error: sqlite3.Error) -> TscobsError:
        """The one-line error for an SQLite error met while opening or writing."""
        if is_disk_failure(error):
            return self.write_error(error)
        if _is(error, _SQLITE_CORRUPT, _SQLITE_NOTADB):
            return StoreError(
                f"{self.path} is a damaged SQLite database ({error}) and was left as "
                "it is; give another --db path"
            )
        if _is(error, _SQLITE_BUSY):
            return StoreError(
                f"{self.path} is locked by another process ({error}); try again "
                "when it is done"
            )
        return StoreError(f"{self.path} is not a usable tscobs store: {error}")

    def write_error(self, error: sqlite3.Error) -> StoreWriteError:
        """The one-line error for a write that failed: the disk is full, or I/O."""
        if _is(error, _SQLITE_FULL):
            why = "the disk is full"
        else:
            why = f"the write failed ({error}; is the disk full?)"
        return StoreWriteError(
            f"could not write to the store {self.path}: {why}; what was stored "
            "before is kept, and the same command resumes from there once there "
            "is room"
        )


def rollback(db: sqlite3.Connection) -> None:
    """Roll back what is pending; a failure to do so (the disk is gone) is ignored."""
    with suppress(sqlite3.Error):
        db.rollback()
