"""The literature's observation spaces for traffic signal control, side by side.

The reference groups (A)-(K) of the method's Table 1 are masks over the traffic env's
feature groups, here with the two the study itself is about: RESCO's five groups and
the search's choice of the paper (phase + wait + queue). :func:`rank` evaluates them all
under the same random policies and seeds (common random numbers: policy k has the same
weights for a group under every mask) and ranks them by their right tail.

Table 1's categories map to the env's groups (:mod:`tscobs.envs.tsc.observations`):
phase -> ``phase``; occupancy -> ``occupancy`` (the share of the lane covered by
vehicles); waiting time -> ``wait``; position -> ``position`` (vehicles per cell from
the stop line); speed -> ``speed``; spatial -> ``spatial`` (presence and speed per
cell). (C) and (K) are both occupancy alone: they are evaluated once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pandas as pd

from tscobs import stats
from tscobs.engine.budget import Budget
from tscobs.engine.evaluation import (
    Evaluation,
    Evaluator,
    evaluator_for,
    old_settings,
    split_numbers,
)
from tscobs.engine.settings import (
    BUDGET_KEYWORDS,
    RUNTIME_KEYWORDS,
    OldEvaluationKeywords,
    Runtime,
    TailTest,
    engine_form,
)
from tscobs.envs.tsc.observations import RESCO_GROUPS
from tscobs.errors import ProblemError, SettingsError
from tscobs.features import Mask
from tscobs.problems.base import Problem

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from tscobs.studies.costs import SensorCosts

__all__ = ["CATALOGUE", "GROUPS", "Entry", "RankRow", "Ranking", "rank"]

GROUPS = (
    "phase",
    "approach",
    "wait",
    "queue",
    "speed",
    "occupancy",
    "position",
    "spatial",
)
"""The feature space the catalogue's masks live in."""

DEFAULT_BUDGET = Budget(n_policies=500, n_rollouts=1, batch_size=10)
"""The ranking's budget unless told otherwise (a traffic episode is long)."""


@dataclass(frozen=True)
class Entry:
    """One observation space of the literature.

    Attributes:
        key: its label, ``A`` .. ``K`` for Table 1's reference groups.
        groups: the feature groups it observes.
        source: where it comes from.
    """

    key: str
    groups: tuple[str, ...]
    source: str

    @property
    def spec(self) -> str:
        """The mask as ``group+group``."""
        return "+".join(self.groups)


CATALOGUE: tuple[Entry, ...] = (
    Entry("A", ("occupancy", "wait"), "Table 1 (A): occupancy + waiting time"),
    Entry("B", ("phase", "occupancy"), "Table 1 (B): phase + occupancy"),
    Entry("C", ("occupancy",), "Table 1 (C): occupancy"),
    Entry(
        "D",
        ("phase", "occupancy", "position", "speed", "spatial"),
        "Table 1 (D): phase + occupancy + position + speed + spatial",
    ),
    Entry(
        "E",
        ("occupancy", "position", "speed", "spatial"),
        "Table 1 (E): occupancy + position + speed + spatial",
    ),
    Entry("F", ("occupancy", "speed"), "Table 1 (F): occupancy + speed"),
    Entry("G", ("phase", "position", "speed"), "Table 1 (G): phase + position + speed"),
    Entry("H", ("occupancy", "spatial"), "Table 1 (H): occupancy + spatial"),
    Entry("I", ("wait",), "Table 1 (I): waiting time"),
    Entry(
        "J",
        ("position", "speed", "spatial"),
        "Table 1 (J): position + speed + spatial",
    ),
    Entry("K", ("occupancy",), "Table 1 (K): occupancy"),
    Entry(
        "RESCO",
        RESCO_GROUPS,
        "RESCO's state (drq): its five groups",
    ),
    Entry(
        "paper",
        ("phase", "wait", "queue"),
        "the method's choice on ingolstadt7: phase + waiting time + queue",
    ),
)
"""Table 1's reference groups (A)-(K), RESCO's state and the paper's choice."""


@dataclass(frozen=True)
class RankRow:
    """One row of the ranking.

    Attributes:
        keys: the catalogue entries with this mask (``("C", "K")`` for occupancy).
        mask: the mask.
        tail_mean: its right tail's mean.
        ci_low, ci_high: bootstrap interval of the tail mean.
        p_value: of "the best mask's tail is greater than this one's" (``None`` for
            the best).
        cost: its sensor cost, when costs were given.
    """

    keys: tuple[str, ...]
    mask: Mask
    tail_mean: float
    ci_low: float
    ci_high: float
    p_value: float | None
    cost: float | None

    @property
    def n_groups(self) -> int:
        """The number of feature groups observed."""
        return len(self.mask)


@dataclass(frozen=True)
class Ranking:
    """The catalogue ranked by tail mean, best first.

    Attributes:
        rows: the ranking.
        evaluations: mask -> its evaluation.
        test: the test of each row against the best.
        confidence: level of the tail-mean intervals.
    """

    rows: tuple[RankRow, ...]
    evaluations: dict[Mask, Evaluation]
    test: str
    confidence: float

    @property
    def best(self) -> RankRow:
        """The row with the greatest tail mean."""
        return self.rows[0]

    def to_frame(self) -> pd.DataFrame:
        """One row per mask: rank, keys, mask, bits, groups, tail mean, CI, p, cost."""
        return pd.DataFrame(
            [
                {
                    "rank": i + 1,
                    "keys": ",".join(r.keys),
                    "mask": str(r.mask),
                    "bits": r.mask.bitstring,
                    "n_groups": r.n_groups,
                    "tail_mean": r.tail_mean,
                    "ci_low": r.ci_low,
                    "ci_high": r.ci_high,
                    "p_value": r.p_value,
                    "cost": r.cost,
                }
                for i, r in enumerate(self.rows)
            ]
        )


class OldRankKeywords(OldEvaluationKeywords, total=False):
    """The old keywords of :func:`rank` (issue 43)."""

    test: str
    confidence: float


_OLD_FORM = engine_form(
    "rank",
    {
        "budget": BUDGET_KEYWORDS,
        "runtime": RUNTIME_KEYWORDS,
        "tail_test": ("test", "confidence"),
    },
    ("n_policies", "n_rollouts", "seed", "tail"),
)


def rank(
    problem: Problem | Evaluator,
    entries: Sequence[Entry] = CATALOGUE,
    budget: Budget | int | None = None,
    *numbers: float,
    runtime: Runtime | None = None,
    tail_test: TailTest | None = None,
    costs: SensorCosts | None = None,
    **old: Unpack[OldRankKeywords],
) -> Ranking:
    """Evaluate the catalogue's masks on the same policies and seeds, and rank them.

    Args:
        problem: a traffic problem whose groups include every entry's groups
            (e.g. ``make_problem("ingolstadt7", {"groups": "+".join(GROUPS)})``),
            or an :class:`~tscobs.engine.evaluator.Evaluator` of one (then give
            neither ``budget`` nor ``runtime``).
        entries: the observation spaces to rank.
        budget: policies, rollouts, seed, tail and task size (default
            :data:`DEFAULT_BUDGET`: 500 policies x 1 rollout, 10 per task).
        *numbers: deprecated: the old form's n_policies, n_rollouts, seed and tail,
            the first in ``budget``'s place.
        runtime: where tasks run and are kept, and progress (as for
            :func:`~tscobs.engine.evaluation.evaluate`); cutting must be left off:
            the tail-mean intervals resample every policy.
        tail_test: the test of each mask against the best (its alternative:
            ``greater``) and the level of the tail-mean bootstrap intervals.
        costs: a :class:`~tscobs.studies.costs.SensorCosts` for a cost column.
        **old: deprecated: the old form's keywords (``n_policies=``, ``test=``,
            ``store=``, ...), read into the settings with a DeprecationWarning.
    """
    budget, given = split_numbers(budget, numbers)
    if given or old:
        news = {"budget": budget, "runtime": runtime, "tail_test": tail_test}
        parts = _OLD_FORM.read(given, old, news)
        if parts["tail_test"]:
            tail_test = TailTest(**parts["tail_test"])
        budget, runtime = old_settings(problem, parts, budget, runtime, DEFAULT_BUDGET)
    asked = tail_test if tail_test is not None else TailTest()
    if asked.alternative != "greater":
        raise SettingsError(
            "the ranking tests whether the best mask's tail is greater than each "
            "other's: leave the alternative greater"
        )
    run = runtime if runtime is not None else Runtime()
    if run.cut:
        raise SettingsError(
            "the ranking's intervals resample every policy, so they need whole "
            "episodes: the literature ranking does not cut them"
        )
    if not entries:
        raise SettingsError("no observation space to rank")
    if not isinstance(problem, Evaluator):
        budget = budget if budget is not None else DEFAULT_BUDGET
        run = dataclasses.replace(run, cut=False)
    with evaluator_for(problem, budget, run, asked.test) as ev:
        if ev.cutting:
            raise SettingsError(
                "the ranking's intervals resample every policy: give it an Evaluator "
                "made with cut=False"
            )
        ev.budget.check(asked.test)
        keys = _masks_of(ev.problem, entries)
        evaluations = ev.evaluate_many(list(keys))
    order = sorted(keys, key=lambda m: -evaluations[m].tail_mean)
    rows = _rows([(keys[m], evaluations[m]) for m in order], ev.budget, asked, costs)
    return Ranking(tuple(rows), evaluations, asked.test, asked.confidence)


def _masks_of(problem: Problem, entries: Sequence[Entry]) -> dict[Mask, list[str]]:
    """Each distinct mask of the entries, with the keys of the entries that have it."""
    space = problem.space
    missing = sorted({g for e in entries for g in e.groups} - set(space.groups))
    if missing:
        raise ProblemError(
            f"problem {problem.name} has no feature group {missing[0]!r}; the "
            f"catalogue needs groups {'+'.join(GROUPS)}"
        )
    keys: dict[Mask, list[str]] = {}
    for entry in entries:
        keys.setdefault(space.mask(entry.spec), []).append(entry.key)
    return keys


def _rows(
    ranked: Sequence[tuple[list[str], Any]],
    budget: Budget,
    asked: TailTest,
    costs: SensorCosts | None,
) -> list[RankRow]:
    """The rows, best first: intervals, and each mask tested against the best."""
    tail, seed = budget.tail, budget.seed
    test, confidence = asked.test, asked.confidence
    best = ranked[0][1]
    rows = []
    for i, (keys, one) in enumerate(ranked):
        low, high = stats.tail_mean_ci(
            one.policy_means, tail, confidence=confidence, seed=seed
        )
        p = (
            None
            if i == 0
            else float(
                stats.compare_tails(
                    best.policy_means,
                    one.policy_means,
                    tail,
                    test=test,
                    options=stats.ComparisonOptions(n_bootstrap=0, seed=seed),
                ).p_value
            )
        )
        m = one.mask
        cost = float(costs.cost(m)) if costs is not None else None
        rows.append(RankRow(tuple(keys), m, one.tail_mean, low, high, p, cost))
    return rows
