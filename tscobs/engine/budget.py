"""What an evaluation spends: policies, rollouts, seed, tail and task size.

A :class:`Budget` is checked once, when it is made, so that bad numbers are refused
before any work; :func:`check_budget` is the same check for loose numbers. This module
imports nothing heavy, so the command line can check a budget before it loads the
engine.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from numbers import Integral
from typing import TYPE_CHECKING

from tscobs.errors import BudgetError

if TYPE_CHECKING:
    from tscobs.executors.tasks import Task
    from tscobs.features import Mask

__all__ = [
    "BYTES_PER_ROLLOUT",
    "DEFAULT_BATCH",
    "Budget",
    "check_budget",
    "tasks",
]

DEFAULT_BATCH = 100
"""Policies per task unless told otherwise."""

BYTES_PER_ROLLOUT = 8 * 8
"""Memory an evaluation holds per rollout: its return and up to 7 metrics, float64."""


def _positive_int(value: object) -> bool:
    return (
        isinstance(value, Integral) and not isinstance(value, bool) and int(value) >= 1
    )


def _memory() -> int:
    """This machine's physical memory in bytes (0 where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return 0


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
        raise BudgetError(
            f"the number of policies must be a positive integer, got {n_policies!r}"
        )
    if not _positive_int(n_rollouts):
        raise BudgetError(
            f"the number of rollouts must be a positive integer, got {n_rollouts!r}"
        )
    if not 0.0 < float(tail) <= 1.0:
        raise BudgetError(f"tail must be in (0, 1], got {tail}")
    if not isinstance(seed, Integral) or isinstance(seed, bool) or int(seed) < 0:
        raise BudgetError(f"the seed must be a non-negative integer, got {seed!r}")
    need = int(n_policies) * int(n_rollouts) * BYTES_PER_ROLLOUT
    have = _memory()
    if have and need > have / 2:
        raise BudgetError(
            f"{n_policies:,} policies x {n_rollouts:,} rollouts need about "
            f"{need / 2**30:,.1f} GiB of memory for their returns and metrics, and "
            f"this machine has {have / 2**30:,.1f} GiB: lower --policies or --rollouts"
        )
    if test is not None:
        from tscobs import stats

        stats.check_test_budget(int(n_policies), float(tail), test)


@dataclass(frozen=True)
class Budget:
    """The work of evaluating one mask: the same for every mask compared.

    Attributes:
        n_policies: random policies per mask, indices ``0 .. n_policies - 1``.
        n_rollouts: episodes per policy, indices ``0 .. n_rollouts - 1``.
        seed: the experiment seed (common random numbers: the same for every mask).
        tail: the right-tail fraction kept, in (0, 1].
        batch_size: policies per task; does not change the numbers.

    Raises:
        TscobsError: at construction, for numbers that cannot work.
    """

    n_policies: int = 1000
    n_rollouts: int = 10
    seed: int = 0
    tail: float = 0.15
    batch_size: int = DEFAULT_BATCH

    def __post_init__(self) -> None:
        check_budget(self.n_policies, self.n_rollouts, self.tail, self.seed)
        if not _positive_int(self.batch_size):
            raise BudgetError(
                f"batch_size must be a positive integer, got {self.batch_size!r}"
            )

    def check(self, test: str) -> None:
        """Raise if the tail is too small for ``test`` at this many policies."""
        check_budget(self.n_policies, self.n_rollouts, self.tail, self.seed, test)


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
    from tscobs.executors.tasks import Task

    rollouts = tuple(range(n_rollouts))
    indices = range(n_policies) if isinstance(n_policies, int) else list(n_policies)
    for start in range(0, len(indices), batch_size):
        yield Task(mask, tuple(indices[start : start + batch_size]), rollouts, seed)
