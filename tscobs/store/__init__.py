"""The result store: every rollout's return and metrics in SQLite, so work resumes.

A rollout is stored under a *fingerprint* of everything that determines it besides the
mask and its indices: the problem's configuration (env settings, feature groups, policy
family and options) and the experiment seed. Together with the mask (as bits), the
policy index and the rollout index, that names it exactly. :func:`tscobs.evaluate` reads
what is stored and computes only the rest, so an interrupted evaluation or search
(Ctrl-C, a crash, a killed machine) picks up where it stopped when run again, and a
multi-start search reuses every mask another start or another run has evaluated.

Each task's results are written in one transaction: a crash leaves whole tasks or none.
The database runs in WAL mode (readers do not block the writer). A file is written to
only once it is known to be a store (:mod:`tscobs.store.files`: any other file is
refused and left as it was); a write that fails because the disk is full raises
:class:`StoreWriteError`, and what was stored before is kept.

Each fingerprint's experiment records the problem's name and configuration, and, for a
problem made by :func:`~tscobs.problems.registry.make_problem`, its *recipe*: the
registry name and options that make it again (table ``recipes``; a store made before
it existed gets it with the first recipe written to it, and opening such a store, to
read or to write, changes nothing). :meth:`Store.searches` gives the
recorded searches with all of it (``tscobs report``).

The default location is ``$TSCOBS_DB`` if set, else a store per study (per problem:
``~/.cache/tscobs/gridworld.sqlite``, ``~/.cache/tscobs/ingolstadt7.sqlite``, ...), so
that unrelated studies do not share one file (:func:`default_path`).
"""

from __future__ import annotations

import json
import os
import re
import sqlite3
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.errors import StoreError, StoreWriteError
from tscobs.fingerprint import canonical as _canonical
from tscobs.fingerprint import fingerprint, problem_fingerprint, problem_version
from tscobs.store.files import FileFormat, StoreFile, is_disk_failure, rollback

__all__ = [
    "APPLICATION_ID",
    "RecordedSearch",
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

_RECIPES = """
CREATE TABLE IF NOT EXISTS recipes (
    fingerprint TEXT PRIMARY KEY,
    recipe TEXT NOT NULL
) WITHOUT ROWID
"""
_SCHEMA += _RECIPES + ";\n"

ADDED_TABLES = frozenset({"recipes"})
"""Tables added after schema 1: a store made before lacks them until one is written."""


@dataclass(frozen=True)
class RecordedSearch:
    """A search recorded in a store.

    Attributes:
        id: its id in the store's ``searches`` table (``tscobs report --search``).
        fingerprint: the problem and seed its rollouts are stored under.
        created: when it finished (UTC, as SQLite wrote it).
        settings: its settings (budget, seed, tail, alpha, test, strategy, starts).
        result: its summary (the mask returned, each climb's path).
        problem: the problem's name, as the store records it.
        config: the problem's configuration, as the store records it.
        recipe: how to make the problem again, ``{"name": NAME, "options":
            {...}}`` for :func:`~tscobs.problems.registry.make_problem`; ``None``
            where the store has none (an earlier version's, or a problem made
            otherwise).
    """

    id: int
    fingerprint: str
    created: str
    settings: dict[str, Any]
    result: dict[str, Any]
    problem: str
    config: dict[str, Any]
    recipe: dict[str, Any] | None = None


def _metrics(extra: str | None) -> dict[str, float]:
    """A rollout's stored metrics (JSON of name -> number); raises if they are not."""
    found = json.loads(extra) if extra else {}
    return {str(name): float(m) for name, m in found.items()}


def _damaged(path: Path, mask: str, policy: int, rollout: int, ret: object) -> str:
    return (
        f"{path} is damaged: the stored rollout of mask {mask} (policy {policy}, "
        f"rollout {rollout}) holds {ret!r}, not a number; give another --db path"
    )


# Rows load() cannot read: a return that is not a number, or metrics that may not be
# JSON of numbers (checked again in Python, which, unlike SQLite, reads NaN).
_SUSPECT_ROWS = """
SELECT mask, policy, rollout, return, metrics FROM rollouts
WHERE typeof(return) NOT IN ('real', 'integer') OR (metrics IS NOT NULL AND CASE
    WHEN json_valid(metrics) THEN json_type(metrics) != 'object' OR EXISTS (
        SELECT 1 FROM json_each(rollouts.metrics) WHERE type NOT IN ('real', 'integer'))
    ELSE 1 END)
"""


def _audit(path: Path, db: sqlite3.Connection) -> str | None:
    """Why a store's rows cannot be read (the first damaged rollout), or None.

    Run before a writer's first write, so a damaged store is refused as it was.
    """
    tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master")}
    if "rollouts" not in tables:
        return None
    for mask, policy, rollout, ret, extra in db.execute(_SUSPECT_ROWS):
        try:
            float(ret)
            _metrics(extra)
        except (TypeError, ValueError, AttributeError):
            return _damaged(path, mask, policy, rollout, ret)
    return None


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
        layout = FileFormat(_SCHEMA, SCHEMA_VERSION, APPLICATION_ID, ADDED_TABLES)
        self._file = StoreFile(
            self.path,
            layout,
            readonly=self.readonly,
            audit=lambda db: _audit(self.path, db),
        )
        self._db = self._file.open()

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed, or rolled back on any error."""
        db = self._db
        try:
            yield db
            db.commit()
        except BaseException as error:
            rollback(db)
            if isinstance(error, sqlite3.Error) and is_disk_failure(error):
                raise self._file.write_error(error) from None
            raise

    def close(self) -> None:
        """Close the database."""
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- rollouts ------------------------------------------------------------------

    def register(
        self,
        fp: str,
        problem: str,
        config: Mapping[str, Any],
        recipe: Mapping[str, Any] | None = None,
    ) -> None:
        """Record what a fingerprint stands for (once; not in a read-only store).

        ``recipe`` (``{"name": NAME, "options": {...}}``, JSON-able) is how to make
        the problem again; an experiment recorded without one gets it here.
        """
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
            if recipe is not None:
                db.execute(_RECIPES)  # a store made before recipes existed gets it
                db.execute(
                    "INSERT OR IGNORE INTO recipes VALUES (?, ?)",
                    (fp, json.dumps(dict(recipe), sort_keys=True)),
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
                value, found = float(ret), _metrics(extra)
            except (TypeError, ValueError, AttributeError):
                raise StoreError(
                    _damaged(self.path, mask, policy, rollout, ret)
                ) from None
            for name, m in found.items():
                metrics.setdefault(name, np.full((n_policies, n_rollouts), np.nan))[
                    policy, rollout
                ] = m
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

    def searches(self) -> list[RecordedSearch]:
        """The recorded searches, oldest first, each with its experiment and recipe.

        Raises:
            StoreError: a search whose record is not valid JSON, or not JSON
                objects.
        """
        tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master")}
        recipe = "r.recipe" if "recipes" in tables else "NULL"
        join = "LEFT JOIN recipes r USING (fingerprint) " if "recipes" in tables else ""
        rows = self._db.execute(
            "SELECT s.id, s.fingerprint, s.created, s.settings, s.result, e.problem, "
            f"e.config, {recipe} FROM searches s "
            f"LEFT JOIN experiments e USING (fingerprint) {join}ORDER BY s.id"
        ).fetchall()
        found = []
        for i, fp, created, settings, result, name, config, how in rows:
            try:
                s, r, c = (
                    json.loads(text or "{}") for text in (settings, result, config)
                )
                made = json.loads(how) if how else None
            except (TypeError, ValueError):
                raise StoreError(
                    f"{self.path}: recorded search {i} is damaged (its settings, "
                    "result or experiment are not valid JSON); give another --search"
                ) from None
            if not all(isinstance(v, dict) for v in (s, r, c)) or not isinstance(
                made, dict | None
            ):
                # Valid JSON of another type ('[1,2]', '7'): as damaged as bad JSON.
                raise StoreError(
                    f"{self.path}: recorded search {i} is damaged (its settings, "
                    "result or experiment are not JSON objects); give another --search"
                )
            found.append(
                RecordedSearch(int(i), fp, str(created), s, r, name or "", c, made)
            )
        return found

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
