"""Ray tasks on an existing cluster or a local one started here (the ``ray`` extra).

Jobs' progress is not passed on from Ray workers: a job returns what its caller counts.
"""

from __future__ import annotations

import concurrent.futures as cf
from collections.abc import Iterator, Sequence
from typing import Any

from tscobs.errors import ExecutorError, MissingExtraError, TscobsError
from tscobs.executors.base import (
    DEFAULT_RETRIES,
    Progress,
    drive,
    problem_key,
    run_remote,
)

__all__ = ["RAY_CONNECT_SECONDS", "RayExecutor"]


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
        self._remote = ray.remote(max_retries=0)(run_remote)

    def run(
        self, problem: Any, tasks: Sequence[Any], progress: Progress | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Submit every job as a Ray task."""
        ray = self._ray
        key, payload = problem_key(problem)
        ref = ray.put(payload)

        def submit(_: int, task: Any) -> cf.Future[Any]:
            future: cf.Future[Any] = self._remote.remote(key, ref, task).future()
            return future

        try:
            yield from drive(submit, tasks, self.retries)
        except ray.exceptions.RayTaskError as error:
            # A job's own error (a TscobsError) reaches the caller as it was raised.
            cause = getattr(error, "cause", None)
            if isinstance(cause, TscobsError):
                raise cause from None
            raise ExecutorError(f"Ray failed: {error}") from None
        except TscobsError:
            raise
        except ray.exceptions.RayError as error:
            raise ExecutorError(f"Ray failed: {error}") from None

    def close(self) -> None:
        """Shut down a local cluster this executor started."""
        if self._started and self._ray.is_initialized():
            self._ray.shutdown()
        self._started = False
