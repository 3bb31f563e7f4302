"""Fault injection for the executors' tests: problems that crash or fail on purpose.

:class:`Flaky` wraps a problem and, for the tasks it is told to, kills the worker
process (``os._exit``) or raises, a given number of times across all processes (the
count lives in marker files, so a retried task in a fresh worker sees it). It lets a
test check that a dead worker's tasks are retried and a search still finishes with
the same numbers.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tscobs.features import FeatureSpace, Mask
from tscobs.problems.base import Problem, Rollouts

__all__ = ["Flaky"]


class Flaky:
    """A problem that fails on chosen tasks, then behaves.

    Args:
        inner: the problem to wrap (its numbers are returned unchanged).
        folder: where the failure counts are kept (shared by every process).
        policy: fail on tasks holding this policy index.
        failures: how many times to fail before behaving (``-1``: always).
        mode: ``exit`` kills the process; ``raise`` raises a RuntimeError.
        after: let this many tasks (in all processes) pass before failing.
    """

    def __init__(
        self,
        inner: Problem,
        folder: str | os.PathLike[str],
        policy: int = 0,
        failures: int = 1,
        mode: str = "exit",
        after: int = 0,
    ) -> None:
        self.inner = inner
        self.folder = Path(folder)
        self.policy = policy
        self.failures = failures
        self.mode = mode
        self.after = after

    @property
    def name(self) -> str:
        """The wrapped problem's name."""
        return self.inner.name

    @property
    def space(self) -> FeatureSpace:
        """The wrapped problem's space."""
        return self.inner.space

    def config(self) -> dict[str, Any]:
        """The wrapped problem's configuration (faults do not change the numbers)."""
        return self.inner.config()

    def _count(self, name: str) -> int:
        return len(list(self.folder.glob(f"{name}-*")))

    def _mark(self, name: str) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        (self.folder / f"{name}-{os.getpid()}-{os.urandom(4).hex()}").touch()

    def _claim_failure(self) -> bool:
        """Take one of the failures left, atomically across processes.

        Two workers can reach the same policy at once (two masks' tasks); checking a
        count and then marking would let both fail. Each failure is instead a numbered
        marker created exclusively, so exactly ``failures`` tasks ever fail.
        """
        if self.failures < 0:
            self._mark("fail")
            return True
        self.folder.mkdir(parents=True, exist_ok=True)
        for slot in range(self.failures):
            try:
                (self.folder / f"fail-{slot}").touch(exist_ok=False)
            except FileExistsError:
                continue
            return True
        return False

    @property
    def calls(self) -> int:
        """How many tasks have completed, in all processes."""
        return self._count("done")

    def rollout(
        self, mask: Mask, policies: Sequence[int], rollouts: Sequence[int], seed: int
    ) -> Rollouts:
        """Fail as configured, else roll out the wrapped problem."""
        if (
            self.policy in policies
            and self._count("done") >= self.after
            and self._claim_failure()
        ):
            if self.mode == "exit":
                os._exit(13)
            raise RuntimeError(f"injected failure on policy {self.policy}")
        result = self.inner.rollout(mask, policies, rollouts, seed)
        self._mark("done")
        return result
