"""The one place that evaluates masks: an :class:`Evaluator`.

An Evaluator owns a problem, a budget, the runner, the store and the masks' returns.
Every command and search evaluates through one. It keeps, for each mask, the returns of
the policies it has so far: asking for a mask's first 100 policies and later for its
first 200 computes policies 100-199 only (sequential tests extend a mask in batches).
With a store, a policy already stored is read instead of rolled out, and every new one
is saved task by task, so a stopped run resumes. Because a task's numbers depend only
on its (mask, policies, rollouts, seed), the numbers are the same however the work is
cut, whichever runner runs it, and whatever was stored or cached before.

    >>> from tscobs import Budget, Evaluator, make_problem
    >>> problem = make_problem("gridworld")
    >>> with Evaluator(problem, Budget(n_policies=40, n_rollouts=2)) as ev:
    ...     first = ev.evaluate("x+y", 20)
    ...     more = ev.evaluate("x+y")  # computes policies 20-39 only
    >>> bool((more.returns[:20] == first.returns).all())
    True
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tscobs import stats
from tscobs.budget import Budget, check_budget, tasks
from tscobs.errors import SettingsError
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem
from tscobs.tasks import Task

__all__ = ["Evaluation", "Evaluator", "Progress"]

Progress = Callable[[int], None]
"""Called with the number of rollouts just finished (or found stored)."""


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

    def first(self, n: int) -> Evaluation:
        """This evaluation on its first ``n`` policies (itself if it has ``n``)."""
        if n == self.n_policies:
            return self
        if not 1 <= n <= self.n_policies:
            raise SettingsError(
                f"{self.mask} has {self.n_policies} policies evaluated, not {n}"
            )
        return Evaluation(
            mask=self.mask,
            returns=self.returns[:n],
            seed=self.seed,
            tail=self.tail,
            metrics={k: v[:n] for k, v in self.metrics.items()},
        )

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


@contextlib.contextmanager
def opened_store(store: Any) -> Iterator[Any]:
    """A Store for a path (closed afterwards), or the store or ``None`` as given."""
    from tscobs.store import Store

    if store is None or isinstance(store, Store):
        yield store
        return
    db = Store(os.fspath(store))
    try:
        yield db
    finally:
        db.close()


class Evaluator:
    """Evaluates masks of one problem at one budget, each policy once.

    Use it as a context manager (or call :meth:`close`): a runner or store it made
    from a name or a path is closed at the end; one given as an object is left open
    for its owner. The runner starts at the first rollout that is not stored, so an
    evaluation read wholly from a store starts no worker.

    Args:
        problem: the problem (feature space, env, policy family).
        budget: policies, rollouts, seed, tail and task size (default
            :class:`~tscobs.budget.Budget`'s).
        executor: where tasks run: ``None``/``"serial"`` (here), ``"process"``,
            ``"ray"``, ``"stored"``, a :class:`concurrent.futures.Executor`, or a
            runner from :func:`tscobs.executors.make_executor`.
        store: a :class:`tscobs.store.Store` or a path to one.
        progress: called with the number of rollouts finished (or found stored).
        known: evaluations already made at this budget's seed and rollouts, used
            instead of computing those masks' first policies again.
    """

    def __init__(
        self,
        problem: Problem,
        budget: Budget | None = None,
        *,
        executor: Any = None,
        store: Any = None,
        progress: Progress | None = None,
        known: Mapping[Mask, Evaluation] | None = None,
    ) -> None:
        self.problem = problem
        self.budget = budget if budget is not None else Budget()
        self.progress = progress
        self._executor = executor
        self._store_spec = store
        self._stack = contextlib.ExitStack()
        self._runner: Any = None
        self._db: Any = None
        self._store_open = False
        self._fp = ""
        self._returns: dict[Mask, np.ndarray] = {}
        self._metrics: dict[Mask, dict[str, np.ndarray]] = {}
        for evaluation in (known or {}).values():
            self.add(evaluation)

    # -- lifetime ---------------------------------------------------------------------

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the runner and store this evaluator opened (the cache stays)."""
        try:
            self._stack.close()
        finally:
            self._runner, self._db, self._store_open = None, None, False
            self._stack = contextlib.ExitStack()

    @property
    def store(self) -> Any:
        """The :class:`~tscobs.store.Store` (opened on first use), or ``None``."""
        if not self._store_open:
            self._db = self._stack.enter_context(opened_store(self._store_spec))
            self._store_open = True
            if self._db is not None:
                from tscobs.store import problem_fingerprint, problem_version

                self._fp = problem_fingerprint(self.problem, self.budget.seed)
                self._db.register(
                    self._fp,
                    self.problem.name,
                    {**self.problem.config(), "version": problem_version(self.problem)},
                )
        return self._db

    @property
    def fingerprint(self) -> str:
        """The store's key for this problem and seed."""
        from tscobs.store import problem_fingerprint

        return self._fp or problem_fingerprint(self.problem, self.budget.seed)

    def _run(self, work: list[Task]) -> Iterator[tuple[Task, Any]]:
        if not work:
            return
        if self._runner is None:
            from tscobs.executors import running

            self._runner = self._stack.enter_context(running(self._executor))
        yield from self._runner.run(self.problem, work)

    # -- the cache --------------------------------------------------------------------

    def held(self, mask: MaskLike) -> int:
        """How many of the mask's policies (from 0) this evaluator holds."""
        m = self.problem.space.mask(mask)
        return int(self._returns[m].shape[0]) if m in self._returns else 0

    def add(self, evaluation: Evaluation) -> None:
        """Take an evaluation made elsewhere (at this budget's seed and rollouts)."""
        b = self.budget
        if evaluation.seed != b.seed or evaluation.n_rollouts != b.n_rollouts:
            raise SettingsError(
                f"an evaluation of {evaluation.mask} at seed {evaluation.seed} and "
                f"{evaluation.n_rollouts} rollouts cannot join one at seed {b.seed} "
                f"and {b.n_rollouts} rollouts"
            )
        if evaluation.n_policies > self.held(evaluation.mask):
            self._returns[evaluation.mask] = evaluation.returns
            self._metrics[evaluation.mask] = dict(evaluation.metrics)

    def _evaluation(self, mask: Mask, n: int) -> Evaluation:
        return Evaluation(
            mask=mask,
            returns=self._returns[mask],
            seed=self.budget.seed,
            tail=self.budget.tail,
            metrics=self._metrics[mask],
        ).first(n)

    # -- evaluating -------------------------------------------------------------------

    def evaluate(self, mask: MaskLike, n_policies: int | None = None) -> Evaluation:
        """The mask's evaluation on its first ``n_policies`` (default the budget's)."""
        m = self.problem.space.mask(mask)
        return self.evaluate_many([m], n_policies)[m]

    def evaluate_many(
        self,
        masks: Mapping[MaskLike, int] | Iterable[MaskLike],
        n_policies: int | None = None,
    ) -> dict[Mask, Evaluation]:
        """Several masks at once, so that their tasks keep every worker busy.

        Args:
            masks: masks (each on ``n_policies``), or mask -> its own number of
                policies.
            n_policies: policies per mask where ``masks`` gives none (default: the
                budget's).

        Returns:
            mask -> its :class:`Evaluation`, in the order given (a mask given twice
            appears once).
        """
        b = self.budget
        default = b.n_policies if n_policies is None else n_policies
        wanted: dict[Mask, int] = {}
        if isinstance(masks, Mapping):
            items = [(self.problem.space.mask(k), int(v)) for k, v in masks.items()]
        else:
            items = [(self.problem.space.mask(k), default) for k in masks]
        for m, n in items:
            check_budget(n, b.n_rollouts, b.tail, b.seed)
            wanted[m] = max(n, wanted.get(m, 0))
        self._extend(wanted)
        return {m: self._evaluation(m, n) for m, n in wanted.items()}

    def _extend(self, wanted: Mapping[Mask, int]) -> None:
        """Bring every mask to its number of policies: read, then roll out the rest."""
        b = self.budget
        rollouts = b.n_rollouts
        short = {m: n for m, n in wanted.items() if self.held(m) < n}
        if not short:
            return
        db = self.store
        returns: dict[Mask, np.ndarray] = {}
        metrics: dict[Mask, dict[str, np.ndarray]] = {}
        work: list[Task] = []
        for m, n in short.items():
            have = self.held(m)
            returns[m] = np.full((n, rollouts), np.nan)
            metrics[m] = {}
            if have:
                returns[m][:have] = self._returns[m]
                for name, values in self._metrics[m].items():
                    metrics[m][name] = np.full((n, rollouts), np.nan)
                    metrics[m][name][:have] = values
            if db is not None:
                stored, stored_metrics = db.load(self._fp, m.bitstring, n, rollouts)
                returns[m][have:] = stored[have:]
                for name, values in stored_metrics.items():
                    metrics[m].setdefault(name, np.full((n, rollouts), np.nan))
                    metrics[m][name][have:] = values[have:]
            todo = [int(k) for k in np.flatnonzero(np.isnan(returns[m]).any(axis=1))]
            found = n - have - len(todo)
            if self.progress is not None and found > 0:
                self.progress(found * rollouts)
            work.extend(tasks(m, todo, rollouts, b.seed, b.batch_size))
        for task, result in self._run(work):
            m, rows = task.mask, np.array(task.policies)
            returns[m][rows] = result.returns
            for name, values in result.metrics.items():
                metrics[m].setdefault(name, np.full((short[m], rollouts), np.nan))[
                    rows
                ] = values
            if db is not None:
                db.save(
                    self._fp,
                    m.bitstring,
                    task.policies,
                    task.rollouts,
                    result.returns,
                    result.metrics,
                )
            if self.progress is not None:
                self.progress(task.size)
        for m in short:
            self._returns[m], self._metrics[m] = returns[m], metrics[m]
