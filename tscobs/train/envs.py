"""The envs the trainers learn on: any problem's env under a mask, as a few agents.

A trainer sees every env as a set of agents that all act at every step (one agent for
a Gymnasium env, one per controlled signal for the traffic env), each with its own
observation size and number of actions. Each problem builds its own
(``problem.training_env(mask, reward)``); :func:`training_env` asks it.
"""

from __future__ import annotations

from typing import Any

from tscobs.errors import ProblemError
from tscobs.features import Mask
from tscobs.problems.training import GymTrainingEnv, Step, TrainingEnv

__all__ = ["GymTrainingEnv", "Step", "TrainingEnv", "training_env"]


def training_env(problem: Any, mask: Mask, reward: str | None = None) -> TrainingEnv:
    """The env of ``problem`` as a trainer sees it under ``mask``.

    Any problem with a ``training_env(mask, reward)`` method can be trained: it
    returns a :class:`TrainingEnv` that observes the masked groups only, exactly what
    the random policies saw (:class:`~tscobs.problems.base.GymProblem` and
    :class:`~tscobs.problems.traffic.TrafficProblem` have one).

    Args:
        problem: the problem.
        mask: a mask of the problem's space.
        reward: the env's reward where the problem offers several (traffic: default
            ``wait_norm``, RESCO's choice for its learning agents); ``None`` for the
            problem's own.

    Raises:
        ProblemError: a mask of another space, a problem without a training env, or
            what the problem refuses (a reward it does not offer, an empty traffic
            mask).
    """
    if mask.space != problem.space:
        raise ProblemError(f"mask {mask} is not a mask of {problem.space!r}")
    from tscobs.problems.base import TrainableProblem

    if not isinstance(problem, TrainableProblem):
        raise ProblemError(
            f"cannot train on problem {getattr(problem, 'name', problem)!r}: it has "
            "no training_env(mask, reward) method to build its env"
        )
    env: TrainingEnv = problem.training_env(mask, reward)
    return env
