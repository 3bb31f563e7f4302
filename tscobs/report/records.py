"""The searches a store records, the problems they ran on, and their replays.

:func:`~tscobs.engine.search.hill_climb` records each finished search in its store's
``searches`` table, and the store records with each experiment how to make its problem
again (its *recipe*: the registry name and options, :func:`tscobs.problems.registry
.recipe`). :func:`rebuild` makes the problem from the recipe; for a store of an
earlier version, which has none, it tries the registry's names and the recorded
configuration's options until one gives the recorded fingerprint. :func:`replay` runs
the search again from the store alone (the ``stored`` executor: nothing is simulated;
a missing rollout raises :class:`~tscobs.errors.NotStoredError`).
"""

from __future__ import annotations

import os
from typing import Any

from tscobs.engine.search import SearchResult
from tscobs.errors import SettingsError, StoreError, TscobsError
from tscobs.problems.base import Problem
from tscobs.store import RecordedSearch, Store, problem_fingerprint

__all__ = ["RecordedSearch", "pick", "rebuild", "recorded_searches", "replay"]

PathLike = str | os.PathLike[str]


def recorded_searches(db: PathLike) -> list[RecordedSearch]:
    """The searches recorded in the store ``db``, oldest first (read-only)."""
    with Store(db, readonly=True) as store:
        return store.searches()


def pick(db: PathLike, number: int | None) -> RecordedSearch:
    """The recorded search ``number`` of the store ``db`` (``None``: the last).

    Raises:
        StoreError: no recorded search, or the chosen one's record is damaged.
        SettingsError: no search ``number``.
    """
    found, where = recorded_searches(db), os.fspath(db)
    if not found:
        raise StoreError(f"{where} holds no recorded search (tscobs search records)")
    chosen = [s for s in found if number is None or s.id == number]
    if not chosen:
        ids = ", ".join(str(s.id) for s in found)
        raise SettingsError(f"{where} has no search {number}; its searches: {ids}")
    _check_settings(chosen[-1], where)
    return chosen[-1]


_NEEDED: dict[str, tuple[type, ...]] = {
    "seed": (int,),
    "n_policies": (int,),
    "n_rollouts": (int,),
    "tail": (int, float),
    "alpha": (int, float),
    "starts": (list,),
}
"""The settings a replay needs, and the JSON types each may have."""

_OPTIONAL: dict[str, tuple[type, ...]] = {
    "test": (str,),
    "correction": (str,),
    "design": (str,),
    "batch": (int,),
    "futility": (int, float),
}


def _check_settings(record: RecordedSearch, where: str) -> None:
    """Refuse a record whose settings lack what a replay needs, or hold another type.

    Valid JSON of the wrong shape (``{}``, ``{"seed": "abc"}``) is as damaged as
    JSON that does not parse: one line, as :meth:`Store.searches` gives for that.
    """
    s = record.settings
    wrong = [
        key
        for key, types in (*_NEEDED.items(), *_OPTIONAL.items())
        if (key in _NEEDED or key in s)
        and (
            not isinstance(s.get(key), types)
            or isinstance(s.get(key), bool)
            or (key == "starts" and not all(isinstance(m, str) for m in s[key]))
        )
    ]
    if wrong:
        raise StoreError(
            f"{where}: recorded search {record.id} is damaged (its settings lack or "
            f"mistype {', '.join(wrong)}); give another --search"
        )


def rebuild(record: RecordedSearch) -> Problem:
    """The problem of a recorded search: from its recipe, else by matching names.

    Raises:
        StoreError: neither gives a problem with the record's fingerprint (another
            problem version, or a problem defined in Python).
    """
    problem = _from_recipe(record)
    if problem is None:
        problem = _match(record)
    if problem is None:
        raise StoreError(
            f"the problem of search {record.id} ({record.problem or '?'}) cannot be "
            "rebuilt from the store's record (another problem version, or one defined "
            "in Python): call tscobs.report.build_report(..., problem=PROBLEM)"
        )
    return problem


def _fits(problem: Problem, record: RecordedSearch) -> bool:
    seed = int(record.settings.get("seed", 0))
    return problem_fingerprint(problem, seed) == record.fingerprint


def _from_recipe(record: RecordedSearch) -> Problem | None:
    """The problem the record's recipe makes, if it has the record's fingerprint."""
    from tscobs.problems.registry import make_problem

    made = record.recipe
    if not made:
        return None
    try:
        problem = make_problem(str(made["name"]), dict(made.get("options") or {}))
    except (TscobsError, KeyError, TypeError):
        return None
    return problem if _fits(problem, record) else None


def _match(record: RecordedSearch) -> Problem | None:
    """A named problem whose options from the record's configuration fit (old stores).

    The names tried: the recorded problem name, the search's, the configuration's map
    and name, and each one's part before a ``-`` (``paddle-hard`` -> ``paddle``).
    """
    from tscobs.problems.registry import make_problem, problem_names, problem_options

    config = record.config
    names = [record.problem, record.settings.get("problem"), config.get("map")]
    names.append(config.get("name"))
    known = problem_names()
    for name in dict.fromkeys(n for c in names if c for n in (c, c.split("-")[0])):
        if name not in known:
            continue
        allowed, options = problem_options(name), {}
        for key, value in [*config.items(), *config.get("policy_options", {}).items()]:
            if key in allowed and value is not None:
                joiner = "+" if key == "groups" else ","
                options[key] = joiner.join(value) if isinstance(value, list) else value
        try:
            problem = make_problem(name, options)
        except TscobsError:
            continue
        if _fits(problem, record):
            return problem
    return None


def replay(
    problem: Problem, record: RecordedSearch, store: Any, executor: Any = "stored"
) -> SearchResult:
    """Run a recorded search again with its settings, from ``store`` (never computing).

    Raises:
        NotStoredError: the store lacks a rollout the search needs.
    """
    from tscobs.engine.budget import Budget
    from tscobs.engine.search import hill_climb
    from tscobs.engine.settings import ClimbRule, Runtime
    from tscobs.stats.sequential import SequentialDesign

    s = record.settings
    design = str(s.get("design", "fixed"))
    race = None
    if design == "sequential" and "batch" in s:
        race = SequentialDesign(batch=int(s["batch"]), futility=float(s["futility"]))
    budget = Budget(
        n_policies=int(s["n_policies"]),
        n_rollouts=int(s["n_rollouts"]),
        seed=int(s["seed"]),
        tail=float(s["tail"]),
    )
    rule = ClimbRule(
        alpha=float(s["alpha"]),
        test=str(s.get("test", "welch")),
        correction=str(s.get("correction", "none")),
        strategy=s.get("strategy", "best"),
        design=design,
        sequential=race,
    )
    runtime = Runtime(executor=executor, store=store)
    return hill_climb(problem, list(s["starts"]), budget, rule, runtime)
