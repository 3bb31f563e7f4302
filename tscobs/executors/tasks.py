"""The unit of work: every rollout index of a few policy indices under one mask."""

from __future__ import annotations

from dataclasses import dataclass

from tscobs.features import Mask

__all__ = ["Task"]


@dataclass(frozen=True)
class Task:
    """One unit of work: every rollout index of a few policy indices under a mask.

    ``cut_below``: where set, a policy whose mean return is sure to end below it may
    be cut short (only for a problem whose rewards are never positive; see
    :mod:`tscobs.engine.evaluator`).
    """

    mask: Mask
    policies: tuple[int, ...]
    rollouts: tuple[int, ...]
    seed: int
    cut_below: float | None = None

    @property
    def size(self) -> int:
        """The number of rollouts in the task."""
        return len(self.policies) * len(self.rollouts)

    def describe(self) -> str:
        """The task in words: its mask, policies and seed (for error messages)."""
        policies = self.policies
        span = (
            f"{policies[0]}..{policies[-1]}" if len(policies) > 1 else str(policies[0])
        )
        return (
            f"mask {self.mask} ({self.mask.bitstring}), policies {span}, "
            f"seed {self.seed}"
        )
