"""Evaluate masks: roll out random policies, keep the right tail of their means.

:func:`evaluate`, :func:`evaluate_many` and :func:`compare` are the one-call forms of
an :class:`~tscobs.engine.evaluator.Evaluator`: give them a problem and the budget's
numbers (as before), or an Evaluator that already holds them (and its runner, store
and cache). Because every task's numbers depend only on its (mask, policy indices,
rollout indices, seed), the result is the same however the work is cut.
:func:`compare` evaluates several masks on the same policies and seeds and tests each
against the first.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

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
from tscobs.errors import InvalidMaskError, SettingsError
from tscobs.executors.tasks import Task
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem

__all__ = [
    "BYTES_PER_ROLLOUT",
    "DEFAULT_BATCH",
    "Budget",
    "Comparison",
    "ComparisonRow",
    "Evaluation",
    "Evaluator",
    "Progress",
    "Task",
    "check_budget",
    "compare",
    "evaluate",
    "evaluate_many",
    "opened_store",
    "tasks",
]


@contextmanager
def evaluator_for(
    target: Problem | Evaluator,
    n_policies: int | None = None,
    n_rollouts: int | None = None,
    seed: int | None = None,
    tail: float | None = None,
    *,
    batch_size: int | None = None,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
    defaults: Budget | None = None,
    cut: bool | None = None,
    test: str | None = None,
) -> Iterator[Evaluator]:
    """The Evaluator a one-call function works with.

    ``target`` is an Evaluator (used as it is, left open) or a problem, for which one
    is made from the numbers given (``defaults``' where ``None``) and closed at the
    end.

    ``cut`` is the Evaluator's (``None``: where the problem allows it); ``test``, the
    test its evaluations are for, turns cutting off where that test needs whole
    episodes (:data:`tscobs.stats.EXACT_UNDER_CUTTING`).

    Raises:
        SettingsError: an Evaluator together with budget numbers, a runner or a
            store (they belong to the Evaluator), or cutting with a test that is
            not exact under it.
    """
    exact = test is None or test in stats.EXACT_UNDER_CUTTING
    if not exact and cut:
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
        given = {
            "n_policies": n_policies,
            "n_rollouts": n_rollouts,
            "seed": seed,
            "tail": tail,
            "batch_size": batch_size,
            "executor": executor,
            "store": store,
            "progress": progress,
            "cut": cut,
        }
        extra = [k for k, v in given.items() if v is not None]
        if extra:
            raise SettingsError(
                f"{', '.join(extra)} belong to the Evaluator: give them when making "
                "it, not with it"
            )
        yield target
        return
    base = defaults if defaults is not None else Budget()
    budget = Budget(
        n_policies=base.n_policies if n_policies is None else n_policies,
        n_rollouts=base.n_rollouts if n_rollouts is None else n_rollouts,
        seed=base.seed if seed is None else seed,
        tail=base.tail if tail is None else tail,
        batch_size=base.batch_size if batch_size is None else batch_size,
    )
    with Evaluator(
        target,
        budget,
        executor=executor,
        store=store,
        progress=progress,
        cut=cut if exact else False,
    ) as made:
        yield made


def evaluate(
    problem: Problem | Evaluator,
    mask: MaskLike,
    n_policies: int | None = None,
    n_rollouts: int | None = None,
    seed: int | None = None,
    tail: float | None = None,
    *,
    batch_size: int | None = None,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
    cut: bool | None = None,
) -> Evaluation:
    """Roll out ``n_policies`` random policies ``n_rollouts`` times each under ``mask``.

    Args:
        problem: the problem (feature space, env, policy family), or an
            :class:`~tscobs.engine.evaluator.Evaluator` holding the budget, runner and
            store (then give none of the arguments below).
        mask: the mask, as a :class:`Mask` or anything ``problem.space.mask`` parses.
        n_policies: random policies, indices ``0 .. n_policies - 1`` (default 1000).
        n_rollouts: episodes per policy, indices ``0 .. n_rollouts - 1`` (default 10).
        seed: the experiment seed (default 0); with it, the numbers are the same on
            every run.
        tail: the right-tail fraction kept, in (0, 1] (default 0.15).
        batch_size: policies per task (default 100); does not change the numbers.
        progress: called with the number of rollouts finished (or found stored).
        executor: where tasks run: ``None``/``"serial"`` (here), ``"process"``,
            ``"ray"``, a :class:`concurrent.futures.Executor`, or a runner from
            :func:`tscobs.executors.make_executor` (kept open for the caller).
        store: a :class:`tscobs.store.Store` (or a path to one): stored rollouts are
            reused, new ones saved task by task.
        cut: cut hopeless episodes (default: where the problem allows it; see
            :mod:`tscobs.engine.evaluator`).

    Returns:
        The :class:`Evaluation` of the mask.
    """
    with evaluator_for(
        problem,
        n_policies,
        n_rollouts,
        seed,
        tail,
        batch_size=batch_size,
        progress=progress,
        executor=executor,
        store=store,
        cut=cut,
    ) as ev:
        return ev.evaluate(mask)


def evaluate_many(
    problem: Problem | Evaluator,
    budgets: Mapping[Mask, int],
    n_rollouts: int | None = None,
    seed: int | None = None,
    tail: float | None = None,
    *,
    batch_size: int | None = None,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
    cut: bool | None = None,
) -> dict[Mask, Evaluation]:
    """Evaluate several masks at once, each on its own number of policies.

    The masks' tasks run together (one pool serves them all), so a few policies of
    each of several masks keep every worker busy. The numbers are those
    :func:`evaluate` gives mask by mask.

    Args:
        problem: the problem, or an Evaluator (as for :func:`evaluate`).
        budgets: mask -> its policies (indices ``0 .. n - 1``).
        n_rollouts: episodes per policy (default 10).
        seed: the experiment seed (default 0).
        tail: the right-tail fraction (default 0.15).
        batch_size: policies per task (default 100).
        progress: called with the number of rollouts finished (or found stored).
        executor: where tasks run (as for :func:`evaluate`).
        store: the result store (as for :func:`evaluate`).
        cut: cut hopeless episodes (as for :func:`evaluate`).
    """
    with evaluator_for(
        problem,
        None,
        n_rollouts,
        seed,
        tail,
        batch_size=batch_size,
        progress=progress,
        executor=executor,
        store=store,
        cut=cut,
    ) as ev:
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
    n_policies: int | None = None,
    n_rollouts: int | None = None,
    seed: int | None = None,
    tail: float | None = None,
    *,
    test: str = stats.DEFAULT_TEST,
    alternative: stats.Alternative = "greater",
    confidence: float = 0.95,
    batch_size: int | None = None,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
    cut: bool | None = None,
) -> Comparison:
    """Evaluate masks on the same policies and seeds; test the first against each other.

    Args:
        problem: the problem, or an Evaluator (as for :func:`evaluate`).
        masks: at least two masks; the first is the reference.
        n_policies: random policies per mask (default 1000).
        n_rollouts: episodes per policy (default 10).
        seed: the experiment seed (default 0).
        tail: the right-tail fraction (default 0.15).
        test: one of :data:`tscobs.stats.TESTS` (default ``paired``).
        alternative: about the reference's tail; ``greater`` asks whether the first
            mask's tail beats each other mask's.
        confidence: level of the interval of each tail-mean difference.
        batch_size: policies per task (default 100).
        progress: called with the number of rollouts finished after each task.
        executor: where tasks run (see :func:`evaluate`); one pool serves every mask.
        store: a result store or its path (see :func:`evaluate`).
        cut: cut hopeless episodes (as for :func:`evaluate`; off for a test that
            needs whole episodes).
    """
    if len(masks) < 2:
        raise InvalidMaskError(f"compare needs at least two masks, got {len(masks)}")
    stats.check_test(test)
    with evaluator_for(
        problem,
        n_policies,
        n_rollouts,
        seed,
        tail,
        batch_size=batch_size,
        progress=progress,
        executor=executor,
        store=store,
        cut=cut,
        test=test,
    ) as ev:
        ev.budget.check(test)
        parsed = [ev.problem.space.mask(m) for m in masks]
        done = ev.evaluate_many(parsed)
    b = ev.budget
    evaluations = [done[m] for m in parsed]
    first = evaluations[0]
    rows = [ComparisonRow(first, None)]
    for other in evaluations[1:]:
        result = stats.compare_tails(
            first.policy_means,
            other.policy_means,
            b.tail,
            test=test,
            alternative=alternative,
            confidence=confidence,
            seed=b.seed,
        )
        rows.append(ComparisonRow(other, result))
    return Comparison(rows=tuple(rows), test=test, alternative=alternative)
