"""Local worker processes: the package's one process pool.

Rollout batches, training runs and halving rungs all run here (see
:mod:`tscobs.executors.base` for what a job is). Workers are started with the
``spawn`` method (safe with SUMO, torch and threads) and each keeps one copy of the
problem for all its jobs. A run stopped by Ctrl-C (or SIGTERM, see
:mod:`tscobs.interrupts`) stops its workers at once; a worker whose parent dies, even
by SIGKILL, ends itself. Jobs' progress comes back through a queue while they run.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import itertools
import multiprocessing
import os
import time
from collections.abc import Iterator, Sequence
from typing import Any

from tscobs.errors import SettingsError
from tscobs.executors.base import (
    DEFAULT_RETRIES,
    Progress,
    drive,
    execute,
    mark_worker,
    problem_key,
)
from tscobs.interrupts import exit_with_parent, ignore_ctrl_c, starting_workers

__all__ = ["Processes"]

_WORKER: dict[str, Any] = {}
_CHANNEL: list[Any] = []


def _init_worker(
    key: str, payload: bytes, parent: int | None = None, channel: Any = None
) -> None:
    # Ctrl-C is the parent's to handle (it stops the workers); a worker whose parent
    # has died (killed, crashed) ends itself.
    import pickle

    ignore_ctrl_c()
    if parent is not None:
        exit_with_parent(parent)
    mark_worker()
    _WORKER.clear()
    _WORKER[key] = pickle.loads(payload)
    _CHANNEL[:] = [channel]


def _run_in_worker(key: str, run: int, index: int, task: Any, wanted: bool) -> Any:
    # Progress goes back only where the parent reads it: unread, it would fill the
    # pipe and stop the worker.
    channel = _CHANNEL[0] if _CHANNEL and wanted else None

    def report(item: Any) -> None:
        if channel is not None:
            channel.put((run, index, item))

    return execute(_WORKER[key], task, report)


class Processes:
    """A pool of local worker processes, each keeping the problem alive.

    Workers ignore Ctrl-C: a run stopped by it (or by any exception) stops its busy
    workers at once, here or in :meth:`close`, rather than waiting for their jobs. A
    worker whose parent process dies ends itself (:func:`.interrupts.exit_with_parent`).

    Args:
        workers: worker processes (default: the number of cores).
        retries: tries after the first for a failing job or one whose worker died.
    """

    def __init__(
        self, workers: int | None = None, retries: int = DEFAULT_RETRIES
    ) -> None:
        self.workers = int(workers or os.cpu_count() or 1)
        if self.workers < 1:
            raise SettingsError(f"workers must be at least 1, got {workers}")
        self.retries = retries
        self._pool: cf.ProcessPoolExecutor | None = None
        self._channel: Any = None
        self._key: str | None = None
        self._payload = b""
        self._busy: set[cf.Future[Any]] = set()
        self._runs = itertools.count()

    def _start(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            context = multiprocessing.get_context("spawn")
            # A SimpleQueue writes in the caller (no feeder thread): a job's progress
            # is in the pipe before its result is sent, so none is lost at its end.
            self._channel = context.SimpleQueue()
            self._pool = cf.ProcessPoolExecutor(
                self.workers,
                mp_context=context,
                initializer=_init_worker,
                initargs=(self._key or "", self._payload, os.getpid(), self._channel),
            )
        return self._pool

    def _drop_channel(self) -> None:
        channel, self._channel = self._channel, None
        if channel is not None:
            with contextlib.suppress(Exception):
                channel.close()

    def _restart(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None
        self._drop_channel()
        self._busy.clear()

    def _stop(self) -> None:
        """Stop the pool now: its busy workers are terminated, not waited for."""
        pool, self._pool = self._pool, None
        self._busy.clear()
        if pool is not None:
            _terminate(pool)
        self._drop_channel()

    def _submit(
        self, key: str, run: int, index: int, task: Any, wanted: bool
    ) -> cf.Future[Any]:
        with starting_workers():  # the pool starts its workers as jobs come
            future = self._start().submit(_run_in_worker, key, run, index, task, wanted)
        self._busy.add(future)
        future.add_done_callback(self._busy.discard)
        return future

    def _poll(self, run: int, tasks: Sequence[Any], progress: Progress) -> None:
        """Pass on every progress item of this run that has arrived."""
        while self._channel is not None:
            try:
                if self._channel.empty():
                    return
                sent, index, item = self._channel.get()
            except (OSError, ValueError, EOFError):
                return
            if sent == run:
                progress(tasks[index], item)

    def run(
        self, problem: Any, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run the jobs on the pool (started on first use, kept for later calls)."""
        key, payload = problem_key(problem)
        if key != self._key:
            self._restart()
            self._key, self._payload = key, payload
        run = next(self._runs)

        def submit(index: int, task: Any) -> cf.Future[Any]:
            return self._submit(key, run, index, task, progress is not None)

        def poll() -> None:
            if progress is not None:
                self._poll(run, tasks, progress)

        try:
            yield from drive(
                submit,
                tasks,
                self.retries,
                on_broken=self._restart,
                poll=None if progress is None else poll,
            )
            poll()
        except (KeyboardInterrupt, SystemExit):
            self._stop()
            raise

    def close(self) -> None:
        """Stop the workers (a job still running is stopped, not waited for)."""
        if any(not future.done() for future in list(self._busy)):
            self._stop()
        elif self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        self._pool = None
        self._drop_channel()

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
