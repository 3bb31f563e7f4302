"""What a trainer steps: a problem's env under a mask, as a few agents.

A trainer sees every env as a set of agents that all act at every step (one agent for
a Gymnasium env, one per controlled signal for the traffic env), each with its own
observation size and number of actions. A problem that can be trained builds one with
its ``training_env(mask, reward)`` method (:func:`tscobs.train.training_env` asks for
it); this module holds the interface and the Gymnasium adapter.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["GymTrainingEnv", "Step", "TrainingEnv"]


@dataclass
class Step:
    """What one step of every agent gives back.

    Attributes:
        obs: per agent, the next observation (float32, 1-d).
        rewards: per agent, the reward.
        done: the episode is over (terminated or cut by a time limit).
        terminal: the episode reached a terminal state: no value after it. A time
            limit ends an episode without a terminal state (the learners bootstrap).
        metrics: at the end of an episode, the env's episode metrics.
    """

    obs: list[np.ndarray]
    rewards: list[float]
    done: bool
    terminal: bool
    metrics: dict[str, float] = field(default_factory=dict)


class TrainingEnv:
    """What a trainer steps: the agents, their sizes, reset and step.

    A problem that can be trained returns one from its ``training_env(mask, reward)``.
    """

    agents: list[str]
    n_inputs: list[int]
    n_actions: list[int]

    def reset(self, seed: int) -> list[np.ndarray]:
        """Start an episode with this seed; per agent, the first observation."""
        raise NotImplementedError

    def step(self, actions: list[int]) -> Step:
        """One action per agent, in the order of :attr:`agents`."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the env."""

    def input_groups(self) -> list[dict[str, list[int]]]:
        """Per agent, each feature group's positions in its observation.

        Needed to mask groups out of a full observation (the one-training scorer,
        :mod:`tscobs.train.oneshot`); an env that cannot say refuses.
        """
        raise NotImplementedError(f"{type(self).__name__} does not know its groups")

    def failed_groups(self) -> list[frozenset[str]]:
        """Per agent, the feature groups whose sensors are failed now.

        For a fallback that tells a mask-conditioned network a group is gone
        (:mod:`tscobs.train.robustness`). An env without a failure model has none.
        """
        return [frozenset() for _ in self.agents]


class GymTrainingEnv(TrainingEnv):
    """A Gymnasium env seen through a mask, as one agent named ``agent``.

    Args:
        env: the env.
        keep: the flat observation indices the mask keeps.
        max_steps: cut episodes after this many steps (a time limit).
        groups: the problem's groups (group -> flat observation indices), for
            :meth:`input_groups`.
    """

    def __init__(
        self,
        env: Any,
        keep: np.ndarray,
        max_steps: int,
        groups: dict[str, list[int]] | None = None,
    ) -> None:
        self.env = env
        self.groups = dict(groups or {})
        self.keep = np.asarray(keep, dtype=np.intp)
        self.max_steps = int(max_steps)
        self.agents = ["agent"]
        self.n_inputs = [len(self.keep)]
        self.n_actions = [int(env.action_space.n)]
        self._t = 0
        self._return = 0.0

    def _view(self, obs: Any) -> list[np.ndarray]:
        flat = np.asarray(obs, dtype=np.float32).reshape(-1)
        return [flat[self.keep]]

    def reset(self, seed: int) -> list[np.ndarray]:
        """Reset the Gymnasium env with ``seed``."""
        obs, _ = self.env.reset(seed=int(seed))
        self._t = 0
        return self._view(obs)

    def step(self, actions: list[int]) -> Step:
        """Step the Gymnasium env."""
        obs, reward, terminated, truncated, _ = self.env.step(int(actions[0]))
        self._t += 1
        done = bool(terminated or truncated or self._t >= self.max_steps)
        return Step(self._view(obs), [float(reward)], done, bool(terminated))

    def input_groups(self) -> list[dict[str, list[int]]]:
        """Each group's positions among the kept entries (one agent)."""
        position = {int(i): p for p, i in enumerate(self.keep)}
        return [
            {
                g: [position[i] for i in idx if i in position]
                for g, idx in self.groups.items()
            }
        ]

    def close(self) -> None:
        """Close the Gymnasium env."""
        self.env.close()
