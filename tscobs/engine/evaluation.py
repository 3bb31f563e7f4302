"""Evaluate masks: roll out random policies, keep the right tail of their means.

:func:`evaluate`, :func:`evaluate_many` and :func:`compare` are the one-call forms of
an :class:`~tscobs.engine.evaluator.Evaluator`: give them a problem with its settings
(a :class:`Budget`, a :class:`~tscobs.engine.settings.Runtime`, for compare a
:class:`~tscobs.engine.settings.TailTest`), or an Evaluator that already holds them
(and its runner, store and cache). The old form, each setting its own number or
keyword, still works for one release, with a DeprecationWarning
(:func:`~tscobs.engine.settings.engine_form`). Because every task's numbers depend only
on its (mask, policy indices, rollout indices, seed), the result is the same however
the work is cut.
:func:`compare` evaluates several masks on the same policies and seeds and tests each
against the first.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pandas as pd

from tscobs import stats
from tscobs.engine.budget import (
    BYTES_PER_ROLLOUT,
    DEFAULT_BATCH,
    Budget,
    check_budget,
    tasks,
)
from tscobs.engine.evaluator import Evaluation, Evaluator, Progress, opened_store
from tscobs.engine.settings import (
    BUDGET_KEYWORDS,
    RUNTIME_KEYWORDS,
    TAIL_TEST_KEYWORDS,
    Runtime,
    TailTest,
    engine_form,
    old_budget,
)
from tscobs.errors import InvalidMaskError, SettingsError
from tscobs.executors.tasks import Task
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from tscobs.engine.settings import OldComparisonKeywords, OldEvaluationKeywords

__all__ = [
    "BYTES_PER_ROLLOUT",
    "DEFAULT_BATCH",
    "Budget",
    "Comparison",
    "ComparisonRow",
    "Evaluation",
    "Evaluator",
    "Progress",
    "Runtime",
    "TailTest",
    "Task",
    "check_budget",
    "compare",
    "evaluate",
    "evaluate_many",
    "evaluator_for",
    "old_settings",
    "opened_store",
    "split_numbers",
    "tasks",
]


_BUDGET_AND_RUNTIME = {"budget": BUDGET_KEYWORDS, "runtime": RUNTIME_KEYWORDS}
_NUMBERS = ("n_policies", "n_rollouts", "seed", "tail")
_EVALUATE = engine_form("evaluate", _BUDGET_AND_RUNTIME, _NUMBERS)
_EVALUATE_MANY = engine_form(  # its policies were always the mapping's
    "evaluate_many",
    {
        "budget": tuple(k for k in BUDGET_KEYWORDS if k != "n_policies"),
        "runtime": RUNTIME_KEYWORDS,
    },
    _NUMBERS[1:],
)
_COMPARE = engine_form(
    "compare", {**_BUDGET_AND_RUNTIME, "tail_test": TAIL_TEST_KEYWORDS}, _NUMBERS
)


@contextmanager
def evaluator_for(
    target: Problem | Evaluator,
    budget: Budget | None = None,
    runtime: Runtime | None = None,
    test: str | None = None,
) -> Iterator[Evaluator]:
    """The Evaluator a one-call function works with.

    ``target`` is an Evaluator (used as it is, left open) or a problem, for which one
    is made with ``budget`` and ``runtime`` (default :class:`Budget`'s and
    :class:`Runtime`'s) and closed at the end.

    ``test``, the test the evaluations are for, turns cutting off where that test
    needs whole episodes (:data:`tscobs.stats.EXACT_UNDER_CUTTING`).

    Raises:
        SettingsError: an Evaluator together with a budget or a runtime setting
            (they belong to the Evaluator), or cutting with a test that is not exact
            under it.
    """
    runtime = runtime if runtime is not None else Runtime()
    exact = test is None or test in stats.EXACT_UNDER_CUTTING
    if not exact and runtime.cut:
        raise SettingsError(
            f"the {test} test needs whole episodes: cutting is exact only for "
            f"{', '.join(stats.EXACT_UNDER_CUTTING)} (use --no-cut)"
        )
    if isinstance(target, Evaluator):
        if not exact and target.cutting:
            raise SettingsError(
                f"the {test} test needs whole episodes, and this Evaluator cuts "
                "them: make it with cut=False"
            )
        if budget is not None:
            raise SettingsError(
                "a budget belongs to the Evaluator: give it when making it, not with it"
            )
        _refuse_with_evaluator(runtime.given())
        yield target
        return
    if not exact:
        runtime = dataclasses.replace(runtime, cut=False)
    with Evaluator(target, budget, runtime) as made:
        yield made


def _refuse_with_evaluator(given: Sequence[str]) -> None:
    if given:
        raise SettingsError(
            f"{', '.join(given)} belong to the Evaluator: give them when making "
            "it, not with it"
        )


def split_numbers(
    budget: Budget | float | None, numbers: Sequence[float]
) -> tuple[Budget | None, tuple[Any, ...]]:
    """The Budget given, and the old form's numbers given in its place (issue 43).

    Raises:
        TypeError: numbers after a Budget.
    """
    if isinstance(budget, Budget):
        if numbers:
            raise TypeError("give a Budget or the old numbers, not both")
        return budget, ()
    if budget is None and not numbers:
        return None, ()
    return None, (budget, *numbers)


def old_settings(
    target: Problem | Evaluator,
    parts: Mapping[str, Mapping[str, Any]],
    budget: Budget | None,
    runtime: Runtime | None,
    base: Budget | None = None,
) -> tuple[Budget | None, Runtime | None]:
    """The budget and runtime of a call in the old form (``OldForm.read``'s parts).

    The budget is ``base`` (default :class:`Budget`'s) with the numbers given; a
    number or runtime keyword given as ``None`` is not given, as before.

    Raises:
        SettingsError: an Evaluator with budget numbers or runtime keywords.
    """
    numbers, running = parts["budget"], parts["runtime"]
    if isinstance(target, Evaluator):
        given = {**numbers, **running}
        _refuse_with_evaluator([k for k, v in given.items() if v is not None])
        return budget, runtime
    if numbers:
        budget = old_budget(numbers, base)
    if running:
        runtime = Runtime(**running)
    return budget, runtime


def evaluate(
    problem: Problem | Evaluator,
    mask: MaskLike,
    budget: Budget | int | None = None,
    *numbers: float,
    runtime: Runtime | None = None,
    **old: Unpack[OldEvaluationKeywords],
) -> Evaluation:
    """Roll out the budget's random policies, each its rollouts, under ``mask``.

        >>> from tscobs import Budget, evaluate, make_problem
        >>> ev = evaluate(make_problem("gridworld"), "x+y", Budget(40, 2))
        >>> ev.returns.shape
        (40, 2)

    Args:
        problem: the problem (feature space, env, policy family), or an
            :class:`~tscobs.engine.evaluator.Evaluator` holding the budget and the
            runtime (then give neither).
        mask: the mask, as a :class:`Mask` or anything ``problem.space.mask`` parses.
        budget: policies, rollouts, seed, tail and task size (default
            :class:`Budget`'s: 1000 policies x 10 rollouts, seed 0, tail 0.15); with
            the same budget, the numbers are the same on every run.
        *numbers: deprecated: the old form's n_policies, n_rollouts, seed and tail,
            the first in ``budget``'s place.
        runtime: where the work runs and is kept, progress and cutting
            (:class:`~tscobs.engine.settings.Runtime`).
        **old: deprecated: the old form's keywords (``n_policies=``, ``store=``,
            ...), read into ``budget`` and ``runtime`` with a DeprecationWarning.

    Returns:
        The :class:`Evaluation` of the mask.
    """
    budget, given = split_numbers(budget, numbers)
    if given or old:
        parts = _EVALUATE.read(given, old, {"budget": budget, "runtime": runtime})
        budget, runtime = old_settings(problem, parts, budget, runtime)
    with evaluator_for(problem, budget, runtime) as ev:
        return ev.evaluate(mask)


def evaluate_many(
    problem: Problem | Evaluator,
    budgets: Mapping[Mask, int],
    budget: Budget | int | None = None,
    *numbers: float,
    runtime: Runtime | None = None,
    **old: Unpack[OldEvaluationKeywords],
) -> dict[Mask, Evaluation]:
    """Evaluate several masks at once, each on its own number of policies.

    The masks' tasks run together (one pool serves them all), so a few policies of
    each of several masks keep every worker busy. The numbers are those
    :func:`evaluate` gives mask by mask.

    Args:
        problem: the problem, or an Evaluator (as for :func:`evaluate`).
        budgets: mask -> its policies (indices ``0 .. n - 1``).
        budget: rollouts, seed, tail and task size (as for :func:`evaluate`; its
            number of policies is not used).
        *numbers: deprecated: the old form's n_rollouts, seed and tail, the first in
            ``budget``'s place.
        runtime: where the work runs and is kept (as for :func:`evaluate`).
        **old: deprecated: the old form's keywords (as for :func:`evaluate`).
    """
    budget, given = split_numbers(budget, numbers)
    if given or old:
        parts = _EVALUATE_MANY.read(given, old, {"budget": budget, "runtime": runtime})
        budget, runtime = old_settings(problem, parts, budget, runtime)
    with evaluator_for(problem, budget, runtime) as ev:
        return ev.evaluate_many(budgets)


@dataclass(frozen=True)
class ComparisonRow:
    """One mask of a :class:`Comparison`: its evaluation and its test against the first.

    Attributes:
        evaluation: the mask's evaluation.
        test: the first mask's tail tested against this one's (``None`` for the first).
    """

    evaluation: Evaluation
    test: stats.TailComparison | None

    @property
    def mask(self) -> Mask:
        """The mask."""
        return self.evaluation.mask

    @property
    def tail_mean(self) -> float:
        """The mask's tail mean."""
        return self.evaluation.tail_mean

    @property
    def p_value(self) -> float | None:
        """p-value of "the first mask's tail is greater than this one's"."""
        return None if self.test is None else self.test.p_value


@dataclass(frozen=True)
class Comparison:
    """Masks evaluated on the same policies and seeds, each tested against the first.

    Attributes:
        rows: one per mask, in the order given; ``rows[0]`` is the reference.
        test: the tail test used.
        alternative: the alternative about the reference's tail.
    """

    rows: tuple[ComparisonRow, ...]
    test: str
    alternative: str

    @property
    def reference(self) -> Mask:
        """The first mask, against which the others are tested."""
        return self.rows[0].mask

    def to_frame(self) -> pd.DataFrame:
        """A table with one row per mask: tail mean, p-value, difference and its CI."""
        records = []
        for row in self.rows:
            record = row.evaluation.summary()
            t = row.test
            record.update(
                p_value=None if t is None else t.p_value,
                statistic=None if t is None else t.statistic,
                difference=None if t is None else t.difference,
                ci_low=None if t is None else t.ci_low,
                ci_high=None if t is None else t.ci_high,
            )
            records.append(record)
        return pd.DataFrame.from_records(records)


def compare(
    problem: Problem | Evaluator,
    masks: Sequence[MaskLike],
    budget: Budget | int | None = None,
    *numbers: float,
    runtime: Runtime | None = None,
    tail_test: TailTest | None = None,
    **old: Unpack[OldComparisonKeywords],
) -> Comparison:
    """Evaluate masks on the same policies and seeds; test the first against each other.

    Args:
        problem: the problem, or an Evaluator (as for :func:`evaluate`).
        masks: at least two masks; the first is the reference.
        budget: policies, rollouts, seed, tail and task size (as for
            :func:`evaluate`).
        *numbers: deprecated: the old form's n_policies, n_rollouts, seed and tail
            (as for :func:`evaluate`).
        runtime: where the work runs and is kept (as for :func:`evaluate`); one pool
            serves every mask; cutting is off for a test that needs whole episodes.
        tail_test: the test, its alternative about the reference's tail and the
            level of each difference's interval
            (:class:`~tscobs.engine.settings.TailTest`: paired, greater, 0.95).
        **old: deprecated: the old form's keywords (``n_policies=``, ``test=``,
            ...), read into the settings with a DeprecationWarning.
    """
    if len(masks) < 2:
        raise InvalidMaskError(f"compare needs at least two masks, got {len(masks)}")
    budget, given = split_numbers(budget, numbers)
    if given or old:
        parts = _COMPARE.read(
            given, old, {"budget": budget, "runtime": runtime, "tail_test": tail_test}
        )
        if parts["tail_test"]:
            tail_test = TailTest(**parts["tail_test"])
        budget, runtime = old_settings(problem, parts, budget, runtime)
    asked = tail_test if tail_test is not None else TailTest()
    with evaluator_for(problem, budget, runtime, asked.test) as ev:
        ev.budget.check(asked.test)
        parsed = [ev.problem.space.mask(m) for m in masks]
        done = ev.evaluate_many(parsed)
    rows = _tested([done[m] for m in parsed], ev.budget, asked)
    return Comparison(rows=rows, test=asked.test, alternative=asked.alternative)


def _tested(
    evaluations: Sequence[Evaluation], budget: Budget, asked: TailTest
) -> tuple[ComparisonRow, ...]:
    """The first evaluation, then each other tested against it."""
    first = evaluations[0]
    rows = [ComparisonRow(first, None)]
    for other in evaluations[1:]:
        result = stats.compare_tails(
            first.policy_means,
            other.policy_means,
            budget.tail,
            test=asked.test,
            alternative=asked.alternative,
            options=stats.ComparisonOptions(
                confidence=asked.confidence, seed=budget.seed
            ),
        )
        rows.append(ComparisonRow(other, result))
    return tuple(rows)
