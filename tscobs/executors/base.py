"""What every runner shares: jobs, the retry loop, and the runners that start nothing.

A runner runs *jobs* of one problem. A job is either a
:class:`~tscobs.executors.tasks.Task` (a batch of rollouts: the problem's ``rollout``
runs it) or any picklable object with ``run(problem, report)`` and ``describe()`` (a
training run to its episode, a rung of successive halving, ...). ``report(item)``
sends a progress item back to the caller: at once where the runner can (here, and
from local worker processes), not at all where it cannot (Ray, other executors), so a
job returns in its result whatever the caller must count.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import pickle
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from tscobs.errors import NotStoredError, TaskFailedError, TscobsError
from tscobs.executors.tasks import Task

if TYPE_CHECKING:
    from tscobs.problems.base import Problem

__all__ = [
    "DEFAULT_RETRIES",
    "External",
    "Job",
    "Progress",
    "Runner",
    "Serial",
    "StoredOnly",
    "drive",
    "execute",
    "in_worker",
    "problem_key",
    "run_with",
]

DEFAULT_RETRIES = 3

Progress = Callable[[Any, Any], None]
"""``progress(job, item)``: called with each item a job reports."""


@runtime_checkable
class Job(Protocol):
    """Any work a runner can run besides rollouts: picklable, named in errors.

    A job that fails with a :class:`~tscobs.errors.TscobsError` fails the run at once;
    another exception, or a worker that dies under it, is retried (bounded).
    """

    def run(self, problem: Any, report: Callable[[Any], None]) -> Any:
        """Do the work with the worker's copy of ``problem``; return the result."""
        ...

    def describe(self) -> str:
        """The job in words, for error messages."""
        ...


class Runner(Protocol):
    """Runs jobs of one problem; yields (job, result) as they finish."""

    def run(
        self, problem: Any, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run every job, yielding each result as soon as it is ready."""
        ...

    def close(self) -> None:
        """Release the workers."""
        ...


_STATE = threading.local()


def in_worker() -> bool:
    """Whether this code runs in a runner's worker (a process or a Ray task)."""
    return bool(getattr(_STATE, "worker", False))


def mark_worker() -> None:
    """Record that this thread is a worker (jobs then keep to one CPU thread)."""
    _STATE.worker = True


def _ignore(_: Any) -> None:
    """Report nothing."""


def execute(problem: Any, task: Any, report: Callable[[Any], None] = _ignore) -> Any:
    """Run one job: a task's rollouts, or a job's own ``run``."""
    if not isinstance(task, Task):
        return task.run(problem, report)
    if task.cut_below is not None:
        rollout: Any = problem.rollout
        return rollout(
            task.mask, task.policies, task.rollouts, task.seed, cut_below=task.cut_below
        )
    return problem.rollout(task.mask, task.policies, task.rollouts, task.seed)


class Serial:
    """Run jobs in this process, one after another (retrying a failing one)."""

    def __init__(self, retries: int = DEFAULT_RETRIES) -> None:
        self.retries = retries

    def run(
        self, problem: Problem, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run the jobs in order."""
        for task in tasks:

            def report(item: Any, task: Any = task) -> None:
                if progress is not None:
                    progress(task, item)

            if not isinstance(task, Task):
                # A job is retried only for a worker that died under it; here no
                # worker can die, and its errors are the caller's to see as raised.
                yield task, execute(problem, task, report)
                continue
            for attempt in range(1, self.retries + 2):
                try:
                    result = execute(problem, task, report)
                    break
                except TscobsError:
                    raise
                except Exception as error:  # a crash in the env: try again
                    if attempt > self.retries:
                        raise TaskFailedError(task, attempt, error) from error
            yield task, result

    def close(self) -> None:
        """Nothing to release."""


class StoredOnly:
    """Run nothing: every task is refused, so results come from the store alone."""

    def run(
        self, problem: Problem, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Refuse the first task (if there is one)."""
        for task in tasks:
            if not isinstance(task, Task):
                raise NotStoredError(
                    f"nothing may run with --executor stored, but {task.describe()} "
                    "is not done; run without it"
                )
            raise NotStoredError(
                f"the store does not hold mask {task.mask} ({task.mask.bitstring}) "
                f"at this budget (policies from {task.policies[0]}, seed "
                f"{task.seed}); run without --executor stored to compute it"
            )
        yield from ()

    def close(self) -> None:
        """Nothing to release."""


# -- executors without initialisers ---------------------------------------------------


def run_with(key: str, payload: bytes, task: Any) -> Any:
    """Run a job, keeping the problem per worker thread, by key.

    For executors without initialisers. The copy is per thread: problems hold
    stateful envs, and a thread pool (or a Dask worker with several threads) runs
    jobs side by side in one process.
    """
    cache: dict[str, Any] = getattr(_STATE, "problems", {})
    problem = cache.get(key)
    if problem is None:
        cache = {key: pickle.loads(payload)}
        _STATE.problems = cache
        problem = cache[key]
    return execute(problem, task)


def run_remote(key: str, payload: bytes, task: Any) -> Any:
    """:func:`run_with` in a worker of its own (a Ray task): jobs keep to one thread."""
    mark_worker()
    return run_with(key, payload, task)


def problem_key(problem: Any) -> tuple[str, bytes]:
    """The problem's pickle, and a short key that names it."""
    payload = pickle.dumps(problem)
    return hashlib.sha256(payload).hexdigest()[:24], payload


def drive(
    submit: Callable[[int, Any], cf.Future[Any]],
    tasks: Sequence[Any],
    retries: int,
    on_broken: Callable[[], None] | None = None,
    poll: Callable[[], None] | None = None,
) -> Iterator[tuple[Any, Any]]:
    """Submit jobs, yield results as they complete, resubmit failures (bounded).

    ``submit(index, job)`` starts one; ``poll()``, where given, is called about every
    0.2 s while jobs run (to pass on their progress).
    """
    tries = {i: 0 for i in range(len(tasks))}
    pending: dict[cf.Future[Any], int] = {}
    try:
        for i in tries:
            pending[submit(i, tasks[i])] = i
        while pending:
            done, _ = cf.wait(
                list(pending),
                timeout=None if poll is None else 0.2,
                return_when=cf.FIRST_COMPLETED,
            )
            if poll is not None:
                poll()
            failed: list[tuple[int, BaseException]] = []
            for future in done:
                i = pending.pop(future)
                result, error = _outcome(future)
                if error is None:
                    yield tasks[i], result
                else:
                    failed.append((i, error))
            broken = any(isinstance(e, BrokenProcessPool) for _, e in failed)
            if broken and on_broken is not None:
                # Every job still in the broken pool is lost with it.
                for future in list(pending):
                    gone = BrokenProcessPool("worker died")
                    failed.append((pending.pop(future), gone))
                on_broken()
            for i, error in failed:
                tries[i] += 1
                _give_up_after(retries, tasks[i], tries[i], error)
                pending[submit(i, tasks[i])] = i
    finally:
        # Stopped early (a failure, Ctrl-C, a caller that stopped reading): jobs not
        # yet started are dropped, so that they hold up no later run.
        for future in pending:
            future.cancel()


def _outcome(future: cf.Future[Any]) -> tuple[Any, BaseException | None]:
    """A finished job's (result, None), or (None, why it failed) for a retry.

    The project's own errors (bad settings, a refused store) are no crash to retry:
    they are raised at once.
    """
    try:
        return future.result(), None
    except TscobsError:
        raise
    except Exception as crash:  # BrokenProcessPool too: its worker died
        return None, crash


def _give_up_after(retries: int, task: Any, tries: int, error: BaseException) -> None:
    """Raise :class:`TaskFailedError` once ``task`` has failed ``retries`` + 1 times."""
    if tries > retries:
        reason = "its worker died" if isinstance(error, BrokenProcessPool) else error
        raise TaskFailedError(task, tries, reason)


class External:
    """Any :class:`concurrent.futures.Executor`: thread pools, Dask, loky, ...

    Each worker keeps the last problem it was sent (keyed by its pickle), so its env
    lives on between jobs. Jobs' progress is not passed on.

    Args:
        executor: the executor; it stays the caller's to shut down.
        retries: tries after the first for a failing job.
    """

    def __init__(self, executor: cf.Executor, retries: int = DEFAULT_RETRIES) -> None:
        self.executor = executor
        self.retries = retries

    def run(
        self, problem: Problem, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Submit every job to the executor."""
        key, payload = problem_key(problem)

        def submit(_: int, task: Any) -> cf.Future[Any]:
            return self.executor.submit(run_with, key, payload, task)

        yield from drive(submit, tasks, self.retries)

    def close(self) -> None:
        """The executor belongs to the caller: nothing to release."""
