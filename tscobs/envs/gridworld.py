"""The grid world of the method's Section 3.2, as a Gymnasium env and as a batched env.

An agent and a goal stand on two distinct random cells of a ``size x size`` grid. The
observation has three feature groups, raw and not normalised:

* ``x`` = x_goal - x_agent,
* ``y`` = y_goal - y_agent,
* ``t`` = steps left until the time limit (``horizon`` at the start, 0 at the end).

Actions are 0 up (y + 1), 1 left (x - 1), 2 right (x + 1), 3 down (y - 1); opposite
moves sum to 3, which suits the ``sign`` policy family. A move off the grid leaves the
agent in place. Reaching the goal gives +10 and ends the episode; using up the
``horizon`` steps without reaching it gives -10 and ends the episode (``terminated``:
the time left is part of the state); every other step gives 0.

The start is a deterministic function of the reset seed (a counter-based hash), so the
batched env reproduces the single env episode for episode from the same seeds without
building one random generator per episode.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from tscobs.seeding import splitmix64

__all__ = ["GROUPS", "BatchedGridWorld", "GridWorldEnv"]

GROUPS: dict[str, list[int]] = {"x": [0], "y": [1], "t": [2]}
"""The feature groups: observation indices of each."""

GOAL_REWARD = 10.0
TIMEOUT_REWARD = -10.0
# Moves as (dx, dy), indexed by action.
_MOVES = np.array([[0, 1], [-1, 0], [1, 0], [0, -1]], dtype=np.int64)


def start_cells(seeds: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Agent and goal cells per seed: flat indices < size**2, always distinct."""
    h1 = splitmix64(np.asarray(seeds, dtype=np.int64).astype(np.uint64))
    h2 = splitmix64(h1)
    n_cells = np.uint64(size * size)
    agent = h1 % n_cells
    goal = (agent + np.uint64(1) + h2 % (n_cells - np.uint64(1))) % n_cells
    return agent.astype(np.int64), goal.astype(np.int64)


def _check(size: int, horizon: int) -> None:
    if size < 2:
        raise ValueError(f"grid size must be at least 2, got {size}")
    if horizon < 1:
        raise ValueError(f"horizon must be at least 1, got {horizon}")


class GridWorldEnv(gym.Env[np.ndarray, np.int64]):
    """The grid world as a Gymnasium env.

    Args:
        size: the grid is ``size x size`` cells.
        horizon: the time limit t' in steps.
        render_mode: ``None`` or ``"ansi"``.
    """

    metadata = {"render_modes": ["ansi"]}  # noqa: RUF012 (Gymnasium's convention)

    def __init__(
        self, size: int = 10, horizon: int = 20, render_mode: str | None = None
    ) -> None:
        _check(size, horizon)
        self.size = size
        self.horizon = horizon
        self.render_mode = render_mode
        span = float(size - 1)
        self.observation_space = gym.spaces.Box(
            low=np.array([-span, -span, 0.0], dtype=np.float32),
            high=np.array([span, span, float(horizon)], dtype=np.float32),
            dtype=np.float32,
        )
        self.action_space = gym.spaces.Discrete(4)
        self._agent = np.zeros(2, dtype=np.int64)
        self._goal = np.zeros(2, dtype=np.int64)
        self._left = horizon

    def _obs(self) -> np.ndarray:
        dx, dy = self._goal - self._agent
        return np.array([dx, dy, self._left], dtype=np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; the start cells are a function of ``seed`` when given."""
        super().reset(seed=seed)
        key = seed if seed is not None else int(self.np_random.integers(2**62))
        agent, goal = start_cells(np.array([key]), self.size)
        self._agent = np.array(divmod(int(agent[0]), self.size)[::-1], dtype=np.int64)
        self._goal = np.array(divmod(int(goal[0]), self.size)[::-1], dtype=np.int64)
        self._left = self.horizon
        return self._obs(), {}

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Move, count down, pay +10 at the goal or -10 at the time limit."""
        if not self.action_space.contains(np.int64(action)):
            raise ValueError(f"invalid action {action!r}; valid: 0, 1, 2, 3")
        if self._left <= 0 or np.array_equal(self._agent, self._goal):
            raise RuntimeError("the episode has ended: call reset()")
        self._agent = np.clip(self._agent + _MOVES[int(action)], 0, self.size - 1)
        self._left -= 1
        if np.array_equal(self._agent, self._goal):
            return self._obs(), GOAL_REWARD, True, False, {}
        if self._left <= 0:
            return self._obs(), TIMEOUT_REWARD, True, False, {}
        return self._obs(), 0.0, False, False, {}

    def render(self) -> str | None:
        """Draw the grid as text: ``A`` agent, ``G`` goal, top row is the highest y."""
        if self.render_mode != "ansi":
            return None
        rows = []
        for y in range(self.size - 1, -1, -1):
            cells = []
            for x in range(self.size):
                here = np.array([x, y])
                if np.array_equal(here, self._agent):
                    cells.append("A")
                elif np.array_equal(here, self._goal):
                    cells.append("G")
                else:
                    cells.append(".")
            rows.append("".join(cells))
        return "\n".join(rows) + f"\nsteps left: {self._left}\n"


class BatchedGridWorld:
    """Many grid-world episodes stepped at once in numpy.

    Episode i started from ``seeds[i]`` follows exactly the trajectory of
    :class:`GridWorldEnv` reset with the same seed and given the same actions. Episodes
    that have ended ignore their actions and earn 0.

    Args:
        size: the grid is ``size x size`` cells.
        horizon: the time limit t' in steps.
    """

    def __init__(self, size: int = 10, horizon: int = 20) -> None:
        _check(size, horizon)
        self.size = size
        self.horizon = horizon
        self.n_actions = 4
        self.obs_dim = 3
        self._agent = np.zeros((0, 2), dtype=np.int64)
        self._goal = np.zeros((0, 2), dtype=np.int64)
        self._left = np.zeros(0, dtype=np.int64)
        self.done = np.zeros(0, dtype=bool)

    def _obs(self) -> np.ndarray:
        obs = np.empty((len(self._left), 3), dtype=np.float32)
        obs[:, :2] = self._goal - self._agent
        obs[:, 2] = self._left
        return obs

    def reset(self, seeds: np.ndarray) -> np.ndarray:
        """Start one episode per seed; returns (n x 3) observations."""
        agent, goal = start_cells(seeds, self.size)
        self._agent = np.stack([agent % self.size, agent // self.size], axis=1)
        self._goal = np.stack([goal % self.size, goal // self.size], axis=1)
        self._left = np.full(len(agent), self.horizon, dtype=np.int64)
        self.done = np.zeros(len(agent), dtype=bool)
        return self._obs()

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step every running episode.

        Args:
            actions: (n,) actions, ignored for episodes that have ended.

        Returns:
            (n x 3) observations, (n,) rewards, (n,) done flags (after this step).
        """
        running = ~self.done
        moves = _MOVES[np.asarray(actions, dtype=np.int64)] * running[:, None]
        self._agent = np.clip(self._agent + moves, 0, self.size - 1)
        self._left = self._left - running
        at_goal = running & np.all(self._agent == self._goal, axis=1)
        timed_out = running & ~at_goal & (self._left <= 0)
        rewards = GOAL_REWARD * at_goal + TIMEOUT_REWARD * timed_out
        self.done = self.done | at_goal | timed_out
        return self._obs(), rewards.astype(np.float64), self.done.copy()
