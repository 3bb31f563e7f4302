"""Where tasks run: here, in local worker processes, on Ray, or on any Executor.

Every task's numbers depend only on the task (:mod:`tscobs.seeding`), so the results are
identical whatever runs them and however many workers there are. Workers keep their
problem, and so its environment (a SUMO simulation, say), alive between tasks.

* ``serial``: in this process, one task after another.
* ``process``: a pool of local worker processes (``workers``, default: the number of
  cores), started with the ``spawn`` method (safe with SUMO and threads), each holding
  one copy of the problem for all its tasks. A run stopped by Ctrl-C (or SIGTERM, see
  :mod:`tscobs.interrupts`) stops its workers at once; a worker whose parent dies,
  even by SIGKILL, ends itself.
* ``ray``: Ray tasks on an existing cluster (``address``) or a local one; Ray is the
  ``ray`` extra.
* any :class:`concurrent.futures.Executor` (e.g. Dask's ``Client.get_executor()``);
* ``stored``: nothing runs; a task raises :class:`NotStoredError`. For replaying a
  search or a comparison from its result store with a guarantee of no new rollouts.

A task that fails, or whose worker dies, is retried up to ``retries`` times; a task
that fails every time raises :class:`TaskFailedError`, naming mask, policies and seed.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
import pickle
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Any, Protocol

from tscobs.errors import (
    ExecutorError,
    MissingExtraError,
    NotStoredError,
    SettingsError,
    TaskFailedError,
    TscobsError,
    UnknownNameError,
    unknown,
)
from tscobs.interrupts import exit_with_parent, ignore_ctrl_c, starting_workers
from tscobs.tasks import Task

if TYPE_CHECKING:
    from tscobs.problems.base import Problem, Rollouts

__all__ = [
    "EXECUTORS",
    "External",
    "NotStoredError",
    "Processes",
    "RayExecutor",
    "Runner",
    "Serial",
    "StoredOnly",
    "TaskFailedError",
    "make_executor",
    "running",
]

DEFAULT_RETRIES = 3


class Runner(Protocol):
    """Runs tasks of one problem; yields (task, result) as they finish."""

    def run(
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Run every task, yielding each result as soon as it is ready."""
        ...

    def close(self) -> None:
        """Release the workers."""
        ...


def _execute(problem: Problem, task: Task) -> Rollouts:
    if task.cut_below is not None:
        rollout: Any = problem.rollout
        return rollout(
            task.mask, task.policies, task.rollouts, task.seed, cut_below=task.cut_below
        )
    return problem.rollout(task.mask, task.policies, task.rollouts, task.seed)


class Serial:
    """Run tasks in this process, one after another (retrying a failing task)."""

    def __init__(self, retries: int = DEFAULT_RETRIES) -> None:
        self.retries = retries

    def run(
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Run the tasks in order."""
        for task in tasks:
            for attempt in range(1, self.retries + 2):
                try:
                    result = _execute(problem, task)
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
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Refuse the first task (if there is one)."""
        for task in tasks:
            raise NotStoredError(
                f"the store does not hold mask {task.mask} ({task.mask.bitstring}) "
                f"at this budget (policies from {task.policies[0]}, seed "
                f"{task.seed}); run without --executor stored to compute it"
            )
        yield from ()

    def close(self) -> None:
        """Nothing to release."""


# -- worker side -------------------------------------------------------------------

_WORKER: dict[str, Problem] = {}


def _init_worker(key: str, payload: bytes, parent: int | None = None) -> None:
    # Ctrl-C is the parent's to handle (it stops the workers); a worker whose parent
    # has died (killed, crashed) ends itself.
    ignore_ctrl_c()
    if parent is not None:
        exit_with_parent(parent)
    _WORKER.clear()
    _WORKER[key] = pickle.loads(payload)


def _run_in_worker(key: str, task: Task) -> Rollouts:
    return _execute(_WORKER[key], task)


_THREAD = threading.local()


def _run_with(key: str, payload: bytes, task: Task) -> Rollouts:
    """For executors without initialisers: keep the problem per worker, by key.

    The copy is per thread: problems hold stateful envs, and a thread pool (or a
    Dask worker with several threads) runs tasks side by side in one process.
    """
    cache: dict[str, Problem] = getattr(_THREAD, "problems", {})
    problem = cache.get(key)
    if problem is None:
        cache = {key: pickle.loads(payload)}
        _THREAD.problems = cache
        problem = cache[key]
    return _execute(problem, task)


def _key(problem: Problem) -> tuple[str, bytes]:
    payload = pickle.dumps(problem)
    import hashlib

    return hashlib.sha256(payload).hexdigest()[:24], payload


def _drive(
    submit: Any,
    tasks: Sequence[Task],
    retries: int,
    on_broken: Any = None,
) -> Iterator[tuple[Task, Rollouts]]:
    """Submit tasks, yield results as they complete, resubmit failures (bounded)."""
    tries = {i: 0 for i in range(len(tasks))}
    pending: dict[cf.Future[Rollouts], int] = {}
    try:
        for i in tries:
            pending[submit(tasks[i])] = i
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            broken = False
            failed: list[tuple[int, BaseException]] = []
            for future in done:
                i = pending.pop(future)
                try:
                    yield tasks[i], future.result()
                except TscobsError:
                    raise
                except BrokenProcessPool as lost:
                    broken = True
                    failed.append((i, lost))
                except Exception as crash:
                    failed.append((i, crash))
            if broken and on_broken is not None:
                # Every task still in the broken pool is lost with it.
                for future in list(pending):
                    gone = BrokenProcessPool("worker died")
                    failed.append((pending.pop(future), gone))
                on_broken()
            for i, error in failed:
                tries[i] += 1
                if tries[i] > retries:
                    reason = (
                        "its worker died"
                        if isinstance(error, BrokenProcessPool)
                        else error
                    )
                    raise TaskFailedError(tasks[i], tries[i], reason)
                pending[submit(tasks[i])] = i
    finally:
        # Stopped early (a failure, Ctrl-C, a caller that stopped reading): tasks not
        # yet started are dropped, so that they hold up no later run.
        for future in pending:
            future.cancel()


class Processes:
    """A pool of local worker processes, each keeping the problem alive.

    Workers ignore Ctrl-C: a run stopped by it (or by any exception) stops its busy
    workers at once, here or in :meth:`close`, rather than waiting for their tasks. A
    worker whose parent process dies ends itself (:func:`.interrupts.exit_with_parent`).

    Args:
        workers: worker processes (default: the number of cores).
        retries: tries after the first for a failing task or one whose worker died.
    """

    def __init__(
        self, workers: int | None = None, retries: int = DEFAULT_RETRIES
    ) -> None:
        self.workers = int(workers or os.cpu_count() or 1)
        if self.workers < 1:
            raise SettingsError(f"workers must be at least 1, got {workers}")
        self.retries = retries
        self._pool: cf.ProcessPoolExecutor | None = None
        self._key: str | None = None
        self._payload = b""
        self._busy: set[cf.Future[Rollouts]] = set()

    def _start(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            self._pool = cf.ProcessPoolExecutor(
                self.workers,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker,
                initargs=(self._key or "", self._payload, os.getpid()),
            )
        return self._pool

    def _restart(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None
        self._busy.clear()

    def _stop(self) -> None:
        """Stop the pool now: its busy workers are terminated, not waited for."""
        pool, self._pool = self._pool, None
        self._busy.clear()
        if pool is not None:
            _terminate(pool)

    def _submit(self, key: str, task: Task) -> cf.Future[Rollouts]:
        with starting_workers():  # the pool starts its workers as tasks come
            future = self._start().submit(_run_in_worker, key, task)
        self._busy.add(future)
        future.add_done_callback(self._busy.discard)
        return future

    def run(
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Run the tasks on the pool (started on first use, kept for later calls)."""
        key, payload = _key(problem)
        if key != self._key:
            self._restart()
            self._key, self._payload = key, payload

        def submit(task: Task) -> cf.Future[Rollouts]:
            return self._submit(key, task)

        try:
            yield from _drive(submit, tasks, self.retries, on_broken=self._restart)
        except (KeyboardInterrupt, SystemExit):
            self._stop()
            raise

    def close(self) -> None:
        """Stop the workers (a task still running is stopped, not waited for)."""
        if any(not future.done() for future in list(self._busy)):
            self._stop()
        elif self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        self._pool = None

    def __del__(self) -> None:
        with contextlib.suppress(Exception):  # never raise from a finaliser
            self._restart()


def _terminate(pool: cf.ProcessPoolExecutor, grace: float = 5.0) -> None:
    """Shut ``pool`` down now: terminate its workers, kill any left after ``grace``."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        with contextlib.suppress(Exception):
            process.terminate()
    deadline = time.monotonic() + grace
    for process in processes:
        with contextlib.suppress(Exception):
            process.join(max(0.0, deadline - time.monotonic()))
            if process.is_alive():
                process.kill()
                process.join(1.0)
    # The pool's manager thread finds its workers gone, fails what was left and
    # releases the queues (so no semaphore is left for the resource tracker).
    manager = getattr(pool, "_executor_manager_thread", None)
    if manager is not None:
        manager.join(grace)


class External:
    """Any :class:`concurrent.futures.Executor`: thread pools, Dask, loky, ...

    Each worker keeps the last problem it was sent (keyed by its pickle), so its env
    lives on between tasks.

    Args:
        executor: the executor; it stays the caller's to shut down.
        retries: tries after the first for a failing task.
    """

    def __init__(self, executor: cf.Executor, retries: int = DEFAULT_RETRIES) -> None:
        self.executor = executor
        self.retries = retries

    def run(
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Submit every task to the executor."""
        key, payload = _key(problem)

        def submit(task: Task) -> cf.Future[Rollouts]:
            return self.executor.submit(_run_with, key, payload, task)

        yield from _drive(submit, tasks, self.retries)

    def close(self) -> None:
        """The executor belongs to the caller: nothing to release."""


class RayExecutor:
    """Ray tasks on a cluster (``address``) or on a local one started here.

    Args:
        address: a Ray cluster's address (``ray start --head`` prints it), or ``None``
            for a local cluster.
        num_cpus: CPUs of a local cluster (default: all).
        retries: tries after the first for a failing task or a lost worker.
    """

    def __init__(
        self,
        address: str | None = None,
        num_cpus: int | None = None,
        retries: int = DEFAULT_RETRIES,
    ) -> None:
        try:
            import ray
        except ImportError:
            raise MissingExtraError(
                "the ray executor needs Ray: pip install 'tscobs[ray]'"
            ) from None
        self._ray = ray
        self.retries = retries
        self._started = False
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {
                "include_dashboard": False,
                "log_to_driver": False,
            }
            if address is not None:
                _check_reachable(address)
                kwargs["address"] = address
            elif num_cpus is not None:
                kwargs["num_cpus"] = num_cpus
            try:
                ray.init(**kwargs)
            except (ConnectionError, RuntimeError, ValueError) as error:
                raise ExecutorError(
                    f"cannot reach a Ray cluster at {address}: {error}"
                ) from None
            self._started = True
        self._remote = ray.remote(max_retries=0)(_run_with)

    def run(
        self, problem: Problem, tasks: Sequence[Task]
    ) -> Iterator[tuple[Task, Rollouts]]:
        """Submit every task as a Ray task."""
        ray = self._ray
        key, payload = _key(problem)
        ref = ray.put(payload)

        def submit(task: Task) -> cf.Future[Rollouts]:
            future: cf.Future[Rollouts] = self._remote.remote(key, ref, task).future()
            return future

        try:
            yield from _drive(submit, tasks, self.retries)
        except TaskFailedError:
            raise
        except ray.exceptions.RayError as error:
            raise ExecutorError(f"Ray failed: {error}") from None

    def close(self) -> None:
        """Shut down a local cluster this executor started."""
        if self._started and self._ray.is_initialized():
            self._ray.shutdown()
        self._started = False


@contextlib.contextmanager
def running(spec: Any) -> Iterator[Runner]:
    """A runner for ``spec``: one made here is closed afterwards, a given one is not."""
    if hasattr(spec, "run") and hasattr(spec, "close"):
        yield spec
        return
    runner = make_executor(spec)
    try:
        yield runner
    finally:
        runner.close()


RAY_CONNECT_SECONDS = 10.0
"""How long to try to reach a Ray cluster's address before giving up."""


def _check_reachable(address: str, timeout: float = RAY_CONNECT_SECONDS) -> None:
    """Refuse a Ray address that nothing answers at, in bounded time.

    Ray itself retries an unreachable head for minutes, printing its retry logs. A
    ``host:port`` address is probed with a TCP connection first; other forms (``auto``,
    ``ray://...``) are left to Ray.
    """
    import socket

    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit() or "://" in address or not host:
        return
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except OSError as error:
        reason = error.strerror or type(error).__name__
        raise ExecutorError(
            f"cannot reach a Ray cluster at {address} ({reason}, after at most "
            f"{timeout:g} s); start one with 'ray start --head' or check the address"
        ) from None


def make_executor(
    spec: str | cf.Executor | Runner | None,
    *,
    workers: int | None = None,
    address: str | None = None,
    retries: int = DEFAULT_RETRIES,
) -> Runner:
    """A runner from a name (:data:`RUNNERS`), an Executor or a runner."""
    if spec is None:
        spec = "serial"
    if isinstance(spec, str):
        if spec not in RUNNERS:
            raise UnknownNameError(unknown("executor", spec, EXECUTORS))
        return RUNNERS[spec](workers, address, retries)
    if isinstance(spec, cf.Executor):
        return External(spec, retries)
    if hasattr(spec, "run") and hasattr(spec, "close"):
        return spec
    raise SettingsError(f"cannot run tasks on {spec!r}: give a name or an Executor")


RunnerFactory = Callable[[int | None, str | None, int], Runner]
"""(workers, address, retries) -> a runner."""

RUNNERS: dict[str, RunnerFactory] = {
    "serial": lambda workers, address, retries: Serial(retries),
    "process": lambda workers, address, retries: Processes(workers, retries),
    "ray": lambda workers, address, retries: RayExecutor(address, workers, retries),
    "stored": lambda workers, address, retries: StoredOnly(),
}
"""The runners by name. A new executor is a class with ``run`` and ``close`` (see
:class:`Runner`) and one entry here; the command line's ``--executor`` lists them."""

EXECUTORS = tuple(RUNNERS)
"""The runners' names."""
