"""Where jobs run: here, in local worker processes, on Ray, or on any Executor.

One job runner for the whole package: rollout batches (a
:class:`~tscobs.executors.tasks.Task`, which the engine makes), training runs and
halving rungs (any picklable job with ``run(problem, report)``, see
:mod:`tscobs.executors.base`) run on the same runners, with the same retries and the
same stopping guarantees.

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
from collections.abc import Callable, Iterator
from typing import Any

from tscobs.errors import (
    NotStoredError,
    SettingsError,
    TaskFailedError,
    UnknownNameError,
    unknown,
)
from tscobs.executors.base import (
    DEFAULT_RETRIES,
    External,
    Job,
    Progress,
    Runner,
    Serial,
    StoredOnly,
    in_worker,
)
from tscobs.executors.processes import Processes
from tscobs.executors.ray_cluster import RayExecutor

__all__ = [
    "DEFAULT_RETRIES",
    "EXECUTORS",
    "External",
    "Job",
    "NotStoredError",
    "Processes",
    "Progress",
    "RayExecutor",
    "Runner",
    "Serial",
    "StoredOnly",
    "TaskFailedError",
    "in_worker",
    "make_executor",
    "running",
]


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
