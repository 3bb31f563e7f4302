"""Rewards per signal, computed from its :class:`~.observations.Measurement`.

``wait`` is RESCO's: minus the sum of the waiting counters on the signal's lanes.
``wait_norm`` is RESCO's normalised version, ``clip(-total / 224, -4, 4)``. A new reward
is a new :class:`Reward` passed to :func:`register`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tscobs.envs.tsc.observations import VEHICLES, Measurement
from tscobs.errors import UnknownNameError, unknown

__all__ = ["REWARDS", "Reward", "register", "resolve"]


@dataclass(frozen=True)
class Reward:
    """A reward: its name, its function of a measurement, and the reads it needs."""

    name: str
    compute: Callable[[Measurement], float]
    needs: frozenset[str]


def _total_wait(m: Measurement) -> float:
    assert m.wait is not None
    return float(np.sum(m.wait))


REWARDS: dict[str, Reward] = {}
"""The registry: reward name -> definition."""


def register(reward: Reward) -> Reward:
    """Add a reward to the registry."""
    REWARDS[reward.name] = reward
    return reward


register(Reward("wait", lambda m: -_total_wait(m), frozenset({VEHICLES})))
register(
    Reward(
        "wait_norm",
        lambda m: float(np.clip(-_total_wait(m) / 224.0, -4.0, 4.0)),
        frozenset({VEHICLES}),
    )
)


def resolve(name: str) -> Reward:
    """The reward ``name``; raises UnknownNameError listing the valid ones."""
    try:
        return REWARDS[name]
    except KeyError:
        raise UnknownNameError(unknown("reward", name, sorted(REWARDS))) from None
