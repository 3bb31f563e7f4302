"""The result store: every rollout's return and metrics in SQLite, so work resumes.

A rollout is stored under a *fingerprint* of everything that determines it besides the
mask and its indices: the problem's configuration (env settings, feature groups, policy
family and options) and the experiment seed. Together with the mask (as bits), the
policy index and the rollout index, that names it exactly. :func:`tscobs.evaluate` reads
what is stored and computes only the rest, so an interrupted evaluation or search
(Ctrl-C, a crash, a killed machine) picks up where it stopped when run again, and a
multi-start search reuses every mask another start or another run has evaluated.

Each task's results are written in one transaction: a crash leaves whole tasks or none.
The database runs in WAL mode (readers do not block the writer). A new store gets its
tables, its application id and its schema version in one transaction, so a creation
that is interrupted (Ctrl-C, a killed process) or raced by another process leaves
either nothing or a whole store. An existing file is first inspected read-only; only
once it is known to be a tscobs store (or an empty database, or one holding exactly
tscobs' tables) is it written to. Any other file (not SQLite at all, another
application's database, a damaged one, one written by a newer tscobs) is refused with a
clear error and its bytes are left as they were. A write that fails because the disk is
full raises :class:`StoreWriteError`; what was stored before is kept.

The default location is ``$TSCOBS_DB`` if set, else a store per study (per problem:
``~/.cache/tscobs/gridworld.sqlite``, ``~/.cache/tscobs/ingolstadt7.sqlite``, ...), so
that unrelated studies do not share one file (:func:`default_path`).
"""

from __future__ import annotations

import json
import os
import random
import re
import sqlite3
import time
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager, suppress
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.errors import StoreError, StoreWriteError, TscobsError
from tscobs.fingerprint import canonical as _canonical
from tscobs.fingerprint import fingerprint, problem_fingerprint, problem_version

__all__ = [
    "APPLICATION_ID",
    "Store",
    "StoreError",
    "StoreWriteError",
    "cache_dir",
    "default_path",
    "fingerprint",
    "problem_fingerprint",
    "problem_version",
]

APPLICATION_ID = 0x74736362  # "tscb", in SQLite's header: marks a tscobs store
SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS experiments (
    fingerprint TEXT PRIMARY KEY,
    problem TEXT NOT NULL,
    config TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS rollouts (
    fingerprint TEXT NOT NULL,
    mask TEXT NOT NULL,
    policy INTEGER NOT NULL,
    rollout INTEGER NOT NULL,
    return REAL NOT NULL,
    metrics TEXT,
    PRIMARY KEY (fingerprint, mask, policy, rollout)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS searches (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    fingerprint TEXT NOT NULL,
    created TEXT NOT NULL DEFAULT (datetime('now')),
    settings TEXT NOT NULL,
    result TEXT NOT NULL
);
"""


_SQLITE_MAGIC = b"SQLite format 3\x00"
_JOURNAL_MAGIC = bytes.fromhex("d9d505f920a163d7")
# SQLite's result codes (the low byte of an extended code) that this module tells apart.
_SQLITE_CORRUPT = 11
_SQLITE_FULL = 13
_SQLITE_IOERR = 10
_SQLITE_NOTADB = 26
_SQLITE_BUSY = 5
_SQLITE_READONLY_ROLLBACK = 776
_STATEMENTS = [s.strip() for s in _SCHEMA.split(";") if s.strip()]
_TIMEOUT = 60.0  # seconds to wait for another process's lock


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


def _is_disk_failure(error: sqlite3.Error) -> bool:
    """Whether an error says a write (or the disk under it) failed: full, I/O error."""
    return _is(error, _SQLITE_FULL, _SQLITE_IOERR)


def _use_wal(db: sqlite3.Connection) -> None:
    """Put the database in WAL mode (once; it stays so), waiting for other processes.

    Switching a rollback-journal file takes an exclusive lock, and where two processes
    want it at once SQLite answers one of them "database is locked" without waiting
    (that would deadlock), so the switch is retried until it is done or times out.
    """
    deadline = time.monotonic() + _TIMEOUT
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
def _own_schema() -> dict[str, str]:
    """Each name in a store's schema -> its CREATE statement, as SQLite records it."""
    db = sqlite3.connect(":memory:")
    try:
        db.executescript(_SCHEMA)
        return {
            name: _normalized(sql)
            for name, sql in db.execute(
                "SELECT name, sql FROM sqlite_master WHERE sql IS NOT NULL"
            )
        }
    finally:
        db.close()


def cache_dir() -> Path:
    """Where the default stores live: ``~/.cache/tscobs``."""
    return Path.home() / ".cache" / "tscobs"


SHARED = "results.sqlite"
"""The one store earlier versions used for every study."""


def default_path(study: str | None = None) -> Path:
    """The store to use when none is given.

    ``$TSCOBS_DB`` if set; else the study's own ``~/.cache/tscobs/STUDY.sqlite``
    (``STUDY`` the problem's name, made safe as a file name). Where the study has no
    store of its own yet and the shared ``results.sqlite`` of earlier versions exists,
    that one is used, so that nothing it holds is computed again. Without a study:
    the shared one.
    """
    env = os.environ.get("TSCOBS_DB")
    if env:
        return Path(env)
    shared = cache_dir() / SHARED
    if not study:
        return shared
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", study).strip("._") or "study"
    own = cache_dir() / f"{name}.sqlite"
    if not own.exists() and shared.is_file():
        return shared
    return own


class Store:
    """A tscobs result store in one SQLite file.

    Args:
        path: the database file; created (with its folder) if missing.
    """

    def __init__(
        self, path: str | os.PathLike[str] | None = None, *, readonly: bool = False
    ) -> None:
        self.path = Path(path) if path is not None else default_path()
        self.readonly = bool(readonly)
        if self.path.is_dir():
            raise StoreError(f"{self.path} is a folder, not a store file")
        if self.readonly:
            self._db = self._open_readonly()
            return
        try:
            # Everything is read (read-only) before anything is written.
            to_write = self._inspect_file()
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = self._connect(to_write)
        except sqlite3.Error as error:
            raise self._error(error) from None
        except OSError as error:
            raise StoreError(f"{self.path} cannot be opened: {error}") from None

    # -- opening ---------------------------------------------------------------------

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
            uri = p.absolute().as_uri() + "?mode=ro"
            return sqlite3.connect(uri, uri=True, timeout=_TIMEOUT)
        except sqlite3.Error as error:
            raise self._error(error) from None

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
        if app_id not in (0, APPLICATION_ID):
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
        if app_id != APPLICATION_ID:
            raise StoreError(
                f"{p} is an SQLite database with an interrupted write of another "
                f"program ({p.name}-journal); open it with that program, or give "
                "another --db path"
            )
        self._recover()
        return self._inspect_readonly()

    def _recover(self) -> None:
        """Open the file for writing, so SQLite rolls back an interrupted write."""
        db = sqlite3.connect(self.path, timeout=_TIMEOUT)
        try:
            db.execute("SELECT count(*) FROM sqlite_master").fetchone()
        except sqlite3.DatabaseError as error:
            if _is_disk_failure(error) or _is(error, _SQLITE_BUSY):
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
        uri = self.path.absolute().as_uri() + "?mode=ro"
        db = sqlite3.connect(uri, uri=True, timeout=_TIMEOUT)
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
            return to_write
        finally:
            db.close()

    def _inspect(self, db: sqlite3.Connection) -> bool:
        """Check what ``db`` holds; whether tables, id or version must be written."""
        app_id = int(db.execute("PRAGMA application_id").fetchone()[0])
        if app_id not in (0, APPLICATION_ID):
            raise self._foreign_id(app_id)
        objects = db.execute("SELECT type, name, sql FROM sqlite_master").fetchall()
        names = {name for _, name, _ in objects}
        own = _own_schema()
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
                if version > SCHEMA_VERSION:
                    raise StoreError(
                        f"{self.path} was written by a newer tscobs (schema "
                        f"{version}); upgrade tscobs"
                    )
        return app_id == 0 or version != SCHEMA_VERSION or not own.keys() <= names

    def _connect(self, to_write: bool) -> sqlite3.Connection:
        """Open the (inspected) file for writing: WAL mode, and what is missing."""
        db = sqlite3.connect(self.path, timeout=_TIMEOUT)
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
                db.execute(f"PRAGMA application_id={APPLICATION_ID}")
                for statement in _STATEMENTS:
                    db.execute(statement)
                db.execute(
                    "INSERT OR IGNORE INTO meta VALUES ('schema', ?)",
                    (str(SCHEMA_VERSION),),
                )
            db.commit()
        except BaseException:
            _rollback(db)
            raise

    def _foreign_id(self, app_id: int) -> StoreError:
        return StoreError(
            f"{self.path} is another application's SQLite database "
            f"(application id {app_id:#x}); give another --db path"
        )

    def _error(self, error: sqlite3.Error) -> TscobsError:
        """The one-line error for an SQLite error met while opening or writing."""
        if _is_disk_failure(error):
            return self._write_error(error)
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

    def _write_error(self, error: sqlite3.Error) -> StoreWriteError:
        if _is(error, _SQLITE_FULL):
            why = "the disk is full"
        else:
            why = f"the write failed ({error}; is the disk full?)"
        return StoreWriteError(
            f"could not write to the store {self.path}: {why}; what was stored "
            "before is kept, and the same command resumes from there once there "
            "is room"
        )

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed, or rolled back on any error."""
        db = self._db
        try:
            yield db
            db.commit()
        except BaseException as error:
            _rollback(db)
            if isinstance(error, sqlite3.Error) and _is_disk_failure(error):
                raise self._write_error(error) from None
            raise

    def close(self) -> None:
        """Close the database."""
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- rollouts ------------------------------------------------------------------

    def register(self, fp: str, problem: str, config: Mapping[str, Any]) -> None:
        """Record what a fingerprint stands for (once; not in a read-only store)."""
        if self.readonly:
            return
        with self._transaction() as db:
            db.execute(
                "INSERT OR IGNORE INTO experiments VALUES (?, ?, ?)",
                (
                    fp,
                    problem,
                    json.dumps(_canonical(config), sort_keys=True, default=str),
                ),
            )

    def load(
        self, fp: str, mask: str, n_policies: int, n_rollouts: int
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Stored returns and metrics of policies < n_policies, rollouts < n_rollouts.

        Returns:
            (n_policies x n_rollouts) returns with NaN where nothing is stored, and
            name -> array of the same shape for each stored metric.
        """
        returns = np.full((n_policies, n_rollouts), np.nan)
        metrics: dict[str, np.ndarray] = {}
        rows = self._db.execute(
            "SELECT policy, rollout, return, metrics FROM rollouts "
            "WHERE fingerprint=? AND mask=? AND policy<? AND rollout<?",
            (fp, mask, n_policies, n_rollouts),
        )
        for policy, rollout, ret, extra in rows:
            try:
                value = float(ret)
                found = json.loads(extra).items() if extra else ()
                for name, m in found:
                    metrics.setdefault(name, np.full((n_policies, n_rollouts), np.nan))[
                        policy, rollout
                    ] = float(m)
            except (TypeError, ValueError, AttributeError):
                raise StoreError(
                    f"{self.path} is damaged: the stored rollout of mask {mask} "
                    f"(policy {policy}, rollout {rollout}) holds {ret!r}, not a "
                    "number; give another --db path"
                ) from None
            returns[policy, rollout] = value
        return returns, metrics

    def save(
        self,
        fp: str,
        mask: str,
        policies: Iterable[int],
        rollouts: Iterable[int],
        returns: np.ndarray,
        metrics: Mapping[str, np.ndarray] | None = None,
    ) -> None:
        """Store one task's results in one transaction."""
        if self.readonly:
            raise StoreError(f"{self.path} was opened to read only: nothing is saved")
        pol, rol = list(policies), list(rollouts)
        rows = []
        for i, k in enumerate(pol):
            for j, r in enumerate(rol):
                extra = (
                    json.dumps({n: float(v[i, j]) for n, v in metrics.items()})
                    if metrics
                    else None
                )
                rows.append((fp, mask, int(k), int(r), float(returns[i, j]), extra))
        with self._transaction() as db:
            db.executemany(
                "INSERT OR REPLACE INTO rollouts VALUES (?, ?, ?, ?, ?, ?)", rows
            )

    def count(self, fp: str | None = None) -> int:
        """How many rollouts are stored (under ``fp``, or in all)."""
        if fp is None:
            return int(self._db.execute("SELECT COUNT(*) FROM rollouts").fetchone()[0])
        return int(
            self._db.execute(
                "SELECT COUNT(*) FROM rollouts WHERE fingerprint=?", (fp,)
            ).fetchone()[0]
        )

    # -- searches ------------------------------------------------------------------

    def save_search(self, fp: str, settings: Mapping[str, Any], result: Any) -> int:
        """Record a finished search; its id (0: a read-only store records none)."""
        if self.readonly:
            return 0
        with self._transaction() as db:
            cur = db.execute(
                "INSERT INTO searches (fingerprint, settings, result) VALUES (?, ?, ?)",
                (
                    fp,
                    json.dumps(_canonical(settings), default=str),
                    json.dumps(_canonical(result), default=str),
                ),
            )
        return int(cur.lastrowid or 0)

    # -- export ----------------------------------------------------------------------

    def tables(self) -> dict[str, pd.DataFrame]:
        """The rollouts (with their problem) and the searches, as data frames."""
        rollouts = pd.read_sql_query(
            "SELECT e.problem, r.fingerprint, r.mask, r.policy, r.rollout, "
            "r.return, r.metrics, e.config FROM rollouts r "
            "JOIN experiments e USING (fingerprint) "
            "ORDER BY e.problem, r.fingerprint, r.mask, r.policy, r.rollout",
            self._db,
        )
        # The problem version that made each rollout (1 before versions existed).
        versions = {
            c: int(json.loads(c).get("version", 1)) for c in rollouts["config"].unique()
        }
        rollouts.insert(2, "version", rollouts.pop("config").map(versions))
        searches = pd.read_sql_query(
            "SELECT id, fingerprint, created, settings, result "
            "FROM searches ORDER BY id",
            self._db,
        )
        return {"rollouts": rollouts, "searches": searches}


def _rollback(db: sqlite3.Connection) -> None:
    """Roll back what is pending; a failure to do so (the disk is gone) is ignored."""
    with suppress(sqlite3.Error):
        db.rollback()
