"""Evaluate a mask: roll out random policies, keep the right tail of their means.

:func:`evaluate` cuts the work into :class:`Task` s of a few policies each (every
rollout of those policies), runs them, and assembles an :class:`Evaluation`. Because
every task's numbers depend only on its (mask, policy indices, rollout indices, seed),
the result is the same however the work is cut. :func:`compare` evaluates several masks
on the same policies and seeds and tests each against the first.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from tscobs import stats
from tscobs.errors import InvalidMaskError, TscobsError
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem
from tscobs.tasks import Task

__all__ = [
    "Comparison",
    "ComparisonRow",
    "Evaluation",
    "Progress",
    "Task",
    "check_budget",
    "compare",
    "evaluate",
    "evaluate_many",
    "tasks",
]

Progress = Callable[[int], None]
"""Called with the number of rollouts just finished."""

DEFAULT_BATCH = 100
"""Policies per task unless told otherwise."""


@dataclass(frozen=True)
class Evaluation:
    """The random-policy returns of one mask.

    Attributes:
        mask: the mask evaluated.
        returns: (n_policies x n_rollouts) episode returns; row k is policy k.
        seed: the experiment seed.
        tail: the right-tail fraction.
        metrics: name -> (n_policies x n_rollouts) episode metrics, if the problem
            reports any.
    """

    mask: Mask
    returns: np.ndarray
    seed: int
    tail: float = 0.15
    metrics: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def n_policies(self) -> int:
        """The number of policies."""
        return int(self.returns.shape[0])

    @property
    def n_rollouts(self) -> int:
        """The number of rollouts of each policy."""
        return int(self.returns.shape[1])

    @property
    def policy_means(self) -> np.ndarray:
        """(n_policies,) each policy's mean return over its rollouts."""
        return np.asarray(self.returns.mean(axis=1))

    @property
    def right_tail(self) -> np.ndarray:
        """The best ``tail`` fraction of :attr:`policy_means`, descending."""
        return stats.right_tail(self.policy_means, self.tail)

    @property
    def tail_mean(self) -> float:
        """The mean of :attr:`right_tail`: the mask's score."""
        return float(self.right_tail.mean())

    def summary(self) -> dict[str, Any]:
        """A JSON-able summary: mask, tail mean and the shape of the sample."""
        means = self.policy_means
        return {
            "mask": str(self.mask),
            "bits": self.mask.bitstring,
            "tail_mean": self.tail_mean,
            "tail_size": len(self.right_tail),
            "mean": float(means.mean()),
            "best": float(means.max()),
            "n_policies": self.n_policies,
            "n_rollouts": self.n_rollouts,
            "seed": self.seed,
            "tail": self.tail,
        }


def _positive_int(value: object) -> bool:
    return (
        isinstance(value, (int, np.integer))
        and not isinstance(value, bool)
        and bool(value >= 1)
    )


@contextmanager
def _opened(store: Any, scratch: bool = False) -> Iterator[Any]:
    """A Store for a path (closed afterwards), or the store or ``None`` as given.

    ``scratch``: with no store given, a temporary one (removed afterwards), for work
    that extends evaluations in steps and must not compute a policy twice.
    """
    from tscobs.store import Store

    if store is None and scratch:
        import tempfile

        with tempfile.TemporaryDirectory(prefix="tscobs-") as folder:
            db = Store(os.path.join(folder, "scratch.sqlite"))
            try:
                yield db
            finally:
                db.close()
        return
    if store is None or isinstance(store, Store):
        yield store
        return
    db = Store(store)
    try:
        yield db
    finally:
        db.close()


def check_budget(
    n_policies: int,
    n_rollouts: int,
    tail: float,
    seed: int = 0,
    test: str | None = None,
) -> None:
    """Raise a :class:`TscobsError` for a budget that cannot work, before any work.

    Counts must be positive integers, the tail in (0, 1], the seed a non-negative
    integer, and the tail large enough for ``test``
    (:func:`tscobs.stats.check_test_budget`).
    """
    if not _positive_int(n_policies):
        raise TscobsError(
            f"the number of policies must be a positive integer, got {n_policies!r}"
        )
    if not _positive_int(n_rollouts):
        raise TscobsError(
            f"the number of rollouts must be a positive integer, got {n_rollouts!r}"
        )
    if not 0.0 < float(tail) <= 1.0:
        raise TscobsError(f"tail must be in (0, 1], got {tail}")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise TscobsError(f"the seed must be a non-negative integer, got {seed!r}")
    need = int(n_policies) * int(n_rollouts) * BYTES_PER_ROLLOUT
    have = _memory()
    if have and need > have / 2:
        raise TscobsError(
            f"{n_policies:,} policies x {n_rollouts:,} rollouts need about "
            f"{need / 2**30:,.1f} GiB of memory for their returns and metrics, and "
            f"this machine has {have / 2**30:,.1f} GiB: lower --policies or --rollouts"
        )
    if test is not None:
        stats.check_test_budget(int(n_policies), float(tail), test)


BYTES_PER_ROLLOUT = 8 * 8
"""Memory an evaluation holds per rollout: its return and up to 7 metrics, float64."""


def _memory() -> int:
    """This machine's physical memory in bytes (0 where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return 0


def tasks(
    mask: Mask,
    n_policies: int | Sequence[int],
    n_rollouts: int,
    seed: int,
    batch_size: int,
) -> Iterator[Task]:
    """Cut an evaluation into tasks of ``batch_size`` policies (all their rollouts).

    ``n_policies`` is a count (policies 0 .. n-1) or the policy indices themselves.
    """
    rollouts = tuple(range(n_rollouts))
    indices = range(n_policies) if isinstance(n_policies, int) else list(n_policies)
    for start in range(0, len(indices), batch_size):
        yield Task(mask, tuple(indices[start : start + batch_size]), rollouts, seed)


def evaluate(
    problem: Problem,
    mask: MaskLike,
    n_policies: int = 1000,
    n_rollouts: int = 10,
    seed: int = 0,
    tail: float = 0.15,
    *,
    batch_size: int = DEFAULT_BATCH,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
) -> Evaluation:
    """Roll out ``n_policies`` random policies ``n_rollouts`` times each under ``mask``.

    Args:
        problem: the problem (feature space, env, policy family).
        mask: the mask, as a :class:`Mask` or anything ``problem.space.mask`` parses.
        n_policies: random policies, indices ``0 .. n_policies - 1``.
        n_rollouts: episodes per policy, indices ``0 .. n_rollouts - 1``.
        seed: the experiment seed; with it, the numbers are the same on every run.
        tail: the right-tail fraction kept, in (0, 1].
        batch_size: policies per task; does not change the numbers.
        progress: called with the number of rollouts finished (or found stored).
        executor: where tasks run: ``None``/``"serial"`` (here), ``"process"``,
            ``"ray"``, a :class:`concurrent.futures.Executor`, or a runner from
            :func:`tscobs.executors.make_executor` (kept open for the caller).
        store: a :class:`tscobs.store.Store` (or a path to one): stored rollouts are
            reused, new ones saved task by task.

    Returns:
        The :class:`Evaluation` of the mask.
    """
    m = problem.space.mask(mask)
    return evaluate_many(
        problem,
        {m: n_policies},
        n_rollouts,
        seed,
        tail,
        batch_size=batch_size,
        progress=progress,
        executor=executor,
        store=store,
    )[m]


def evaluate_many(
    problem: Problem,
    budgets: Mapping[Mask, int],
    n_rollouts: int = 10,
    seed: int = 0,
    tail: float = 0.15,
    *,
    batch_size: int = DEFAULT_BATCH,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
) -> dict[Mask, Evaluation]:
    """Evaluate several masks at once, each on its own number of policies.

    The masks' tasks run together (one pool serves them all), so a few policies of
    each of several masks keep every worker busy. The numbers are those
    :func:`evaluate` gives mask by mask.

    Args:
        problem: the problem.
        budgets: mask -> its policies (indices ``0 .. n - 1``).
        n_rollouts: episodes per policy.
        seed: the experiment seed.
        tail: the right-tail fraction.
        batch_size: policies per task.
        progress: called with the number of rollouts finished (or found stored).
        executor: where tasks run (as for :func:`evaluate`).
        store: the result store (as for :func:`evaluate`).
    """
    from tscobs.executors import running
    from tscobs.store import problem_fingerprint, problem_version

    for n in budgets.values():
        check_budget(n, n_rollouts, tail, seed)
    if batch_size < 1:
        raise TscobsError(f"batch_size must be at least 1, got {batch_size}")
    masks = [problem.space.mask(m) for m in budgets]
    sizes = {m: int(budgets[m]) for m in masks}
    returns: dict[Mask, np.ndarray] = {}
    metrics: dict[Mask, dict[str, np.ndarray]] = {}
    with _opened(store) as db, running(executor) as runner:
        fp = ""
        work: list[Task] = []
        if db is not None:
            fp = problem_fingerprint(problem, seed)
            db.register(
                fp,
                problem.name,
                {**problem.config(), "version": problem_version(problem)},
            )
        for m in masks:
            n = sizes[m]
            if db is not None:
                returns[m], metrics[m] = db.load(fp, m.bitstring, n, n_rollouts)
                todo = [
                    int(k) for k in np.flatnonzero(np.isnan(returns[m]).any(axis=1))
                ]
                if progress is not None and len(todo) < n:
                    progress((n - len(todo)) * n_rollouts)
            else:
                returns[m], metrics[m] = np.full((n, n_rollouts), np.nan), {}
                todo = list(range(n))
            work.extend(tasks(m, todo, n_rollouts, seed, batch_size))
        for task, result in runner.run(problem, work):
            m, rows = task.mask, np.array(task.policies)
            returns[m][rows] = result.returns
            for name, values in result.metrics.items():
                metrics[m].setdefault(name, np.full((sizes[m], n_rollouts), np.nan))[
                    rows
                ] = values
            if db is not None:
                db.save(
                    fp,
                    m.bitstring,
                    task.policies,
                    task.rollouts,
                    result.returns,
                    result.metrics,
                )
            if progress is not None:
                progress(task.size)
    return {
        m: Evaluation(
            mask=m, returns=returns[m], seed=seed, tail=tail, metrics=metrics[m]
        )
        for m in masks
    }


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
    problem: Problem,
    masks: Sequence[MaskLike],
    n_policies: int = 1000,
    n_rollouts: int = 10,
    seed: int = 0,
    tail: float = 0.15,
    *,
    test: str = stats.DEFAULT_TEST,
    alternative: stats.Alternative = "greater",
    confidence: float = 0.95,
    batch_size: int = DEFAULT_BATCH,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
) -> Comparison:
    """Evaluate masks on the same policies and seeds; test the first against each other.

    Args:
        problem: the problem.
        masks: at least two masks; the first is the reference.
        n_policies: random policies per mask.
        n_rollouts: episodes per policy.
        seed: the experiment seed.
        tail: the right-tail fraction.
        test: one of :data:`tscobs.stats.TESTS` (default ``paired``).
        alternative: about the reference's tail; ``greater`` asks whether the first
            mask's tail beats each other mask's.
        confidence: level of the interval of each tail-mean difference.
        batch_size: policies per task.
        progress: called with the number of rollouts finished after each task.
        executor: where tasks run (see :func:`evaluate`); one pool serves every mask.
        store: a result store or its path (see :func:`evaluate`).
    """
    from tscobs.executors import running

    if len(masks) < 2:
        raise InvalidMaskError(f"compare needs at least two masks, got {len(masks)}")
    stats.check_test(test)
    check_budget(n_policies, n_rollouts, tail, seed, test)
    parsed = [problem.space.mask(m) for m in masks]
    done: dict[Mask, Evaluation] = {}
    with running(executor) as runner, _opened(store) as db:
        for m in parsed:
            if m not in done:
                done[m] = evaluate(
                    problem,
                    m,
                    n_policies,
                    n_rollouts,
                    seed,
                    tail,
                    batch_size=batch_size,
                    progress=progress,
                    executor=runner,
                    store=db,
                )
    evaluations = [done[m] for m in parsed]
    first = evaluations[0]
    rows = [ComparisonRow(first, None)]
    for ev in evaluations[1:]:
        result = stats.compare_tails(
            first.policy_means,
            ev.policy_means,
            tail,
            test=test,
            alternative=alternative,
            confidence=confidence,
            seed=seed,
        )
        rows.append(ComparisonRow(ev, result))
    return Comparison(rows=tuple(rows), test=test, alternative=alternative)
