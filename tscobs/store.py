"""The result store: every rollout's return and metrics in SQLite, so work resumes.

A rollout is stored under a *fingerprint* of everything that determines it besides the
mask and its indices: the problem's configuration (env settings, feature groups, policy
family and options) and the experiment seed. Together with the mask (as bits), the
policy index and the rollout index, that names it exactly. :func:`tscobs.evaluate` reads
what is stored and computes only the rest, so an interrupted evaluation or search
(Ctrl-C, a crash, a killed machine) picks up where it stopped when run again, and a
multi-start search reuses every mask another start or another run has evaluated.

Each task's results are written in one transaction: a crash leaves whole tasks or none.
The database runs in WAL mode (readers do not block the writer). A file that is not a
tscobs store (another SQLite database, or not SQLite at all) is refused with a clear
error and never written to.

The default location is ``$TSCOBS_DB`` if set, else ``~/.cache/tscobs/results.sqlite``.
"""

from __future__ import annotations

import hashlib
import json
import os
import sqlite3
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.errors import TscobsError

__all__ = ["APPLICATION_ID", "Store", "StoreError", "default_path", "fingerprint"]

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


class StoreError(TscobsError, ValueError):
    """A store file that cannot be used (not SQLite, another application's, newer)."""


def default_path() -> Path:
    """``$TSCOBS_DB``, else ``~/.cache/tscobs/results.sqlite``."""
    env = os.environ.get("TSCOBS_DB")
    if env:
        return Path(env)
    return Path.home() / ".cache" / "tscobs" / "results.sqlite"


def _canonical(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, Path):
        return str(value)
    return value


def fingerprint(config: Mapping[str, Any], seed: int) -> str:
    """A stable hash of a problem configuration and an experiment seed."""
    text = json.dumps(
        {"config": _canonical(config), "seed": int(seed)},
        sort_keys=True,
        separators=(",", ":"),
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class Store:
    """A tscobs result store in one SQLite file.

    Args:
        path: the database file; created (with its folder) if missing.
    """

    def __init__(self, path: str | os.PathLike[str] | None = None) -> None:
        self.path = Path(path) if path is not None else default_path()
        self._check_file()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, timeout=60.0)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
            self._init_schema()
        except sqlite3.DatabaseError as error:
            raise StoreError(
                f"{self.path} is not a usable tscobs store: {error}"
            ) from None

    def _check_file(self) -> None:
        p = self.path
        if p.is_dir():
            raise StoreError(f"{p} is a folder, not a store file")
        if not p.exists() or p.stat().st_size == 0:
            return
        with open(p, "rb") as f:
            header = f.read(100)
        if not header.startswith(b"SQLite format 3\x00"):
            raise StoreError(
                f"{p} is not a tscobs store (not an SQLite database); "
                "give another --db path"
            )
        app_id = int.from_bytes(header[68:72], "big")
        if app_id not in (0, APPLICATION_ID):
            raise StoreError(
                f"{p} is another application's SQLite database "
                f"(application id {app_id:#x}); give another --db path"
            )
        if app_id == 0:
            # An SQLite file without our id: only an empty one may become a store.
            db = sqlite3.connect(f"file:{p}?mode=ro", uri=True)
            try:
                tables = [
                    r[0]
                    for r in db.execute(
                        "SELECT name FROM sqlite_master WHERE type='table'"
                    )
                ]
            except sqlite3.DatabaseError as error:
                raise StoreError(f"{p} is a damaged SQLite database: {error}") from None
            finally:
                db.close()
            if tables:
                raise StoreError(
                    f"{p} is an SQLite database of another application (tables: "
                    f"{', '.join(tables[:5])}); give another --db path"
                )

    def _init_schema(self) -> None:
        db = self._db
        with db:
            db.execute(f"PRAGMA application_id={APPLICATION_ID}")
            db.executescript(_SCHEMA)
            row = db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
            if row is None:
                db.execute(
                    "INSERT INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),)
                )
            elif int(row[0]) > SCHEMA_VERSION:
                raise StoreError(
                    f"{self.path} was written by a newer tscobs (schema {row[0]}); "
                    "upgrade tscobs"
                )
        # Check the file's integrity quickly (a truncated or damaged file fails here).
        check = db.execute("PRAGMA quick_check").fetchone()
        if check is None or check[0] != "ok":
            raise StoreError(f"{self.path} is damaged: {check[0] if check else '?'}")

    def close(self) -> None:
        """Close the database."""
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- rollouts ------------------------------------------------------------------

    def register(self, fp: str, problem: str, config: Mapping[str, Any]) -> None:
        """Record what a fingerprint stands for (once)."""
        with self._db:
            self._db.execute(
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
            returns[policy, rollout] = ret
            if extra:
                for name, value in json.loads(extra).items():
                    metrics.setdefault(name, np.full((n_policies, n_rollouts), np.nan))[
                        policy, rollout
                    ] = value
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
        with self._db:
            self._db.executemany(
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
        """Record a finished search; returns its id."""
        with self._db:
            cur = self._db.execute(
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
            "r.return, r.metrics FROM rollouts r "
            "JOIN experiments e USING (fingerprint) "
            "ORDER BY e.problem, r.fingerprint, r.mask, r.policy, r.rollout",
            self._db,
        )
        searches = pd.read_sql_query(
            "SELECT id, fingerprint, created, settings, result "
            "FROM searches ORDER BY id",
            self._db,
        )
        return {"rollouts": rollouts, "searches": searches}
