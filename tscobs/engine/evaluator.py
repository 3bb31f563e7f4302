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
import dataclasses
import math
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from tscobs import stats
from tscobs.engine.budget import Budget, check_budget, tasks
from tscobs.engine.settings import RUNTIME_KEYWORDS, Progress, Runtime, engine_form
from tscobs.errors import SettingsError
from tscobs.executors.tasks import Task
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem, can_cut
from tscobs.stats.tails import tail_size

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from tscobs.engine.settings import OldRuntimeKeywords

__all__ = ["Evaluation", "Evaluator", "Progress", "Runtime"]

_OLD_FORM = engine_form("Evaluator", {"runtime": RUNTIME_KEYWORDS})

FIRST_PHASE = 40
"""Policies of a mask rolled out whole before any is cut (half the budget's policies
if that is fewer, but at least two tails' worth)."""

CUT_RANK = 2.0
"""Where a phase cuts: at the best CUT_RANK x tail share of the policies finished."""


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

    @property
    def cut(self) -> np.ndarray:
        """(n_policies,) whether each policy's episodes were cut short.

        A cut policy's returns are upper bounds (its mean is below the tail), so the
        tail mean and the tests on tails are exact, but not the other statistics of
        the whole sample (its mean, a permutation or bootstrap over all policies).
        """
        flags = self.metrics.get("cut")
        if flags is None:
            return np.zeros(self.n_policies, dtype=bool)
        return np.asarray((flags == 1.0).any(axis=1))

    @property
    def n_cut(self) -> int:
        """How many policies were cut short."""
        return int(self.cut.sum())

    def cut_outside_tail(self) -> np.ndarray:
        """The cut policies whose bound is not below this sample's tail.

        There should be none: such a policy's true mean might belong to the tail.
        """
        cut = self.cut
        if not cut.any():
            return np.zeros(0, dtype=np.intp)
        means = self.policy_means
        k = tail_size(len(means), self.tail)
        q = float(-np.partition(-means, k - 1)[k - 1])
        return np.flatnonzero(cut & (means >= q))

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
        cut = self.n_cut
        return {
            "mask": str(self.mask),
            "bits": self.mask.bitstring,
            "tail_mean": self.tail_mean,
            "tail_size": len(self.right_tail),
            # With cut policies the sample's mean is not known, only the tail's.
            "mean": None if cut else float(means.mean()),
            "best": float(means.max()),
            "n_policies": self.n_policies,
            "n_rollouts": self.n_rollouts,
            "seed": self.seed,
            "tail": self.tail,
            "cut": cut,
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
            :class:`~tscobs.engine.budget.Budget`'s).
        runtime: the executor, the store, progress and cutting
            (:class:`~tscobs.engine.settings.Runtime`; default: here, no store, no
            progress, cut where the problem's rewards are never positive,
            ``rewards_at_most_zero``); cutting is exact for the tail mean and the
            tail-only tests (see the module's docstring).
        known: evaluations already made at this budget's seed and rollouts, used
            instead of computing those masks' first policies again.
        **old: deprecated: ``executor=``, ``store=``, ``progress=`` and ``cut=``,
            read into ``runtime`` with a DeprecationWarning.

    Raises:
        SettingsError: cutting on a problem whose episodes cannot be cut.
    """

    def __init__(
        self,
        problem: Problem,
        budget: Budget | None = None,
        runtime: Runtime | None = None,
        *,
        known: Mapping[Mask, Evaluation] | None = None,
        **old: Unpack[OldRuntimeKeywords],
    ) -> None:
        if old:
            parts = _OLD_FORM.read((), old, {"runtime": runtime})
            runtime = Runtime(**parts["runtime"])
        run = runtime if runtime is not None else Runtime()
        can = can_cut(problem)
        if run.cut and not can:
            raise SettingsError(
                f"episodes of problem {problem.name} cannot be cut: its rewards are "
                "not declared to be <= 0 (rewards_at_most_zero)"
            )
        self.cutting = can if run.cut is None else bool(run.cut)
        """Whether hopeless episodes are cut (see the module's docstring)."""
        self.problem = problem
        self.budget = budget if budget is not None else Budget()
        self.runtime = run
        """Where the work runs and is kept, progress and cutting, as given."""
        self.progress = run.progress
        self._executor = run.executor
        self._store_spec = run.store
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
                from tscobs.problems.registry import recipe
                from tscobs.store import problem_fingerprint, problem_version

                self._fp = problem_fingerprint(self.problem, self.budget.seed)
                self._db.register(
                    self._fp,
                    self.problem.name,
                    {**self.problem.config(), "version": problem_version(self.problem)},
                    recipe(self.problem),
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
        ev = Evaluation(
            mask=mask,
            returns=self._returns[mask],
            seed=self.budget.seed,
            tail=self.budget.tail,
            metrics=self._metrics[mask],
        ).first(n)
        # Rows cut at a bound this look's tail reaches, or any cut row when this
        # evaluator does not cut (given it by add/known): computed again, whole.
        stray = ev.cut_outside_tail() if self.cutting else np.flatnonzero(ev.cut)
        if stray.size:
            self._recompute(mask, [int(k) for k in stray])
            return self._evaluation(mask, n)
        return ev

    def _recompute(self, mask: Mask, rows: list[int]) -> None:
        b = self.budget
        returns = {mask: self._returns[mask].copy()}
        metrics = {mask: {k: v.copy() for k, v in self._metrics[mask].items()}}
        work = list(tasks(mask, rows, b.n_rollouts, b.seed, b.batch_size))
        self._run_into(work, returns, metrics)
        self._returns[mask], self._metrics[mask] = returns[mask], metrics[mask]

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
        short = {m: n for m, n in wanted.items() if self.held(m) < n}
        if not short:
            return
        returns: dict[Mask, np.ndarray] = {}
        metrics: dict[Mask, dict[str, np.ndarray]] = {}
        todo: dict[Mask, list[int]] = {}
        for m, n in short.items():
            returns[m], metrics[m] = self._known_rows(m, n)
            todo[m] = [int(k) for k in np.flatnonzero(np.isnan(returns[m]).any(axis=1))]
            found = n - self.held(m) - len(todo[m])
            if self.progress is not None and found > 0:
                self.progress(found * self.budget.n_rollouts)
        while any(todo.values()):
            self._run_into(self._phase_tasks(todo, returns, metrics), returns, metrics)
        for m in short:
            self._returns[m], self._metrics[m] = returns[m], metrics[m]

    def _known_rows(self, m: Mask, n: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Mask ``m``'s first ``n`` policies as far as they are known (NaN: to run).

        The rows held here first, then those the store holds; cut rows in the store
        hold bounds, not returns, so an evaluator that does not cut runs them again.
        """
        rollouts, have = self.budget.n_rollouts, self.held(m)
        returns = np.full((n, rollouts), np.nan)
        metrics: dict[str, np.ndarray] = {}
        if have:
            returns[:have] = self._returns[m]
            for name, values in self._metrics[m].items():
                metrics[name] = np.full((n, rollouts), np.nan)
                metrics[name][:have] = values
        if self.store is not None:
            stored, stored_metrics = self.store.load(self._fp, m.bitstring, n, rollouts)
            if not self.cutting and "cut" in stored_metrics:
                # Cut rows hold bounds, not returns: computed again, whole.
                stored[(stored_metrics["cut"] == 1.0).any(axis=1)] = np.nan
            returns[have:] = stored[have:]
            for name, values in stored_metrics.items():
                metrics.setdefault(name, np.full((n, rollouts), np.nan))
                metrics[name][have:] = values[have:]
        return returns, metrics

    def _phase_tasks(
        self,
        todo: dict[Mask, list[int]],
        returns: dict[Mask, np.ndarray],
        metrics: dict[Mask, dict[str, np.ndarray]],
    ) -> list[Task]:
        """One phase: every mask's next rows, with the cut its finished rows allow.

        Takes the phase's rows off ``todo``.
        """
        b = self.budget
        work: list[Task] = []
        for m, rows in todo.items():
            if not rows:
                continue
            chunk, below = self._phase(returns[m], metrics[m], rows)
            todo[m] = rows[len(chunk) :]
            # A policy with rollouts stored whole is not cut: its task would
            # replace them with bounds.
            partial = [k for k in chunk if not np.isnan(returns[m][k]).all()]
            fresh = [k for k in chunk if np.isnan(returns[m][k]).all()]
            work.extend(tasks(m, partial, b.n_rollouts, b.seed, b.batch_size))
            for task in tasks(m, fresh, b.n_rollouts, b.seed, b.batch_size):
                work.append(dataclasses.replace(task, cut_below=below))
        return work

    def _run_into(
        self,
        work: list[Task],
        returns: dict[Mask, np.ndarray],
        metrics: dict[Mask, dict[str, np.ndarray]],
    ) -> None:
        """Run tasks, filling the masks' arrays and the store as each task lands."""
        rollouts, db = self.budget.n_rollouts, self.store
        for task, result in self._run(work):
            m, rows = task.mask, np.array(task.policies)
            size = returns[m].shape[0]
            returns[m][rows] = result.returns
            if "cut" in metrics[m] and "cut" not in result.metrics:
                metrics[m]["cut"][rows] = 0.0  # computed whole this time
            for name, values in result.metrics.items():
                metrics[m].setdefault(name, np.full((size, rollouts), np.nan))[rows] = (
                    values
                )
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

    def _phase(
        self, returns: np.ndarray, metrics: dict[str, np.ndarray], rows: list[int]
    ) -> tuple[list[int], float | None]:
        """The next rows to roll out, and the mean return below which one may be cut.

        Without cutting: every row at once. With it, rows go in phases: the first
        :data:`FIRST_PHASE` policies whole (fewer on a small budget), then phases that
        double the policies finished, each cut at the :data:`CUT_RANK` x tail best of
        them (for a tail of 15 %, their 70th percentile): one tail-width below where a
        tail starts, so that a later look's tail reaches that bound only rarely. Where
        one does, :meth:`_evaluation` computes the rows it reaches again, whole: the
        results are exact either way, and the phases, fixed by what was finished before
        each, make the same cuts on every run.
        """
        if not self.cutting:
            return rows, None
        tail = self.budget.tail
        # Every finished policy counts, the cut ones with their bounds: a cut one is
        # below the cut it met, so it ranks below the share that sets the next one.
        done = ~np.isnan(returns).any(axis=1)
        means = returns[done].mean(axis=1)
        known = len(means)
        # Whole at first: FIRST_PHASE policies (half the budget's if it is small),
        # and never fewer than two tails' worth.
        first = max(math.ceil(2 / tail), min(FIRST_PHASE, self.budget.n_policies // 2))
        if known < first:
            return rows[: first - known], None
        rank = min(known, max(1, math.ceil(CUT_RANK * tail * known)))
        if rank >= known:
            return rows, None  # a tail as wide as the sample: nothing to cut
        below = float(-np.partition(-means, rank - 1)[rank - 1])
        return rows[: max(self.budget.batch_size, known)], below
