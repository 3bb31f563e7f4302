"""The envs the trainers learn on: any problem's env under a mask, as a few agents.

A trainer sees every env as a set of agents that all act at every step (one agent for
a Gymnasium env, one per controlled signal for the traffic env), each with its own
observation size and number of actions. :func:`training_env` builds it from a problem
and a mask: the masked groups only, exactly what the random policies saw.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tscobs.errors import ProblemError
from tscobs.features import Mask

__all__ = ["Step", "TrainingEnv", "training_env"]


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
    """Base of the two adapters: the agents, their sizes, reset and step."""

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


class GymTrainingEnv(TrainingEnv):
    """A Gymnasium env seen through a mask, as one agent named ``agent``.

    Args:
        env: the env.
        keep: the flat observation indices the mask keeps.
        max_steps: cut episodes after this many steps (a time limit).
    """

    def __init__(self, env: Any, keep: np.ndarray, max_steps: int) -> None:
        self.env = env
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

    def close(self) -> None:
        """Close the Gymnasium env."""
        self.env.close()


class TrafficTrainingEnv(TrainingEnv):
    """The PettingZoo traffic env, one agent per controlled signal.

    Episodes end at the scenario's end time, a time limit: never terminal.
    """

    def __init__(self, env: Any) -> None:
        self.env = env
        self.agents = list(env.possible_agents)
        self.n_inputs = [
            int(np.prod(env.observation_space(a).shape)) for a in self.agents
        ]
        self.n_actions = [int(env.action_space(a).n) for a in self.agents]

    def reset(self, seed: int) -> list[np.ndarray]:
        """Start SUMO with ``seed``."""
        obs, _ = self.env.reset(seed=int(seed))
        return [np.asarray(obs[a], dtype=np.float32) for a in self.agents]

    def step(self, actions: list[int]) -> Step:
        """Advance one decision step."""
        obs, rewards, _, _, infos = self.env.step(
            {a: int(x) for a, x in zip(self.agents, actions, strict=True)}
        )
        done = not self.env.agents
        metrics: dict[str, float] = {}
        if done:
            first: dict[str, Any] = next(iter(infos.values()), {})
            metrics = dict(first.get("metrics", {}))
        return Step(
            [np.asarray(obs[a], dtype=np.float32) for a in self.agents],
            [float(rewards[a]) for a in self.agents],
            done,
            False,
            metrics,
        )

    def close(self) -> None:
        """Stop SUMO."""
        self.env.close()


def training_env(problem: Any, mask: Mask, reward: str | None = None) -> TrainingEnv:
    """The env of ``problem`` as a trainer sees it under ``mask``.

    Args:
        problem: a :class:`~tscobs.problems.base.GymProblem` or
            :class:`~tscobs.problems.traffic.TrafficProblem`.
        mask: a mask of the problem's space.
        reward: for traffic, the env's reward (default ``wait_norm``, RESCO's choice
            for its learning agents); other problems have their env's own reward.

    Raises:
        ProblemError: a problem of another kind, a reward for a non-traffic problem,
            or an empty mask on traffic (no lane is observed).
    """
    from tscobs.problems.base import GymProblem

    if mask.space != problem.space:
        raise ProblemError(f"mask {mask} is not a mask of {problem.space!r}")
    if isinstance(problem, GymProblem):
        if reward is not None:
            raise ProblemError(
                f"problem {problem.name} has its env's own reward; --reward is for "
                "traffic problems"
            )
        return GymTrainingEnv(
            problem.env_fn(), problem.observed(mask), problem.max_steps
        )
    from tscobs.problems.traffic import TrafficProblem

    if isinstance(problem, TrafficProblem):
        if mask.is_empty:
            raise ProblemError(
                "a traffic agent needs at least one feature group to observe; "
                f"choose a mask of {', '.join(problem.space.groups)}"
            )
        from tscobs.envs.tsc.env import TrafficSignalEnv

        env = TrafficSignalEnv(
            problem.map,
            problem.controlled,
            list(mask.groups),
            scale=problem.scale,
            reward=reward or "wait_norm",
            end_time=problem.end_time,
            max_green=problem.max_green,
            cells=problem.cells,
            cell_length=problem.cell_length,
        )
        return TrafficTrainingEnv(env)
    raise ProblemError(
        f"cannot train on problem {getattr(problem, 'name', problem)!r}: it is "
        "neither a Gymnasium nor a traffic problem"
    )
