"""Paddle, a single-player Pong: the method's second experiment, single and batched.

A 600 x 600 field centred on (0, 0). The paddle sits at y = -275, is 100 px wide and
moves ``paddle_speed`` px left or right per action (0 left, 1 stay, 2 right), its centre
bounded to |x| <= 225. The ball starts at y = 100 and moves ``ball_speed`` px per step
on each axis; it bounces off the side walls (|x| > 290) and the top (y > 290). It is hit
when it is moving down, |y + 250| < ``hit_window`` and it is within 55 px of the
paddle's x: its vertical motion reverses and the step pays +3. It is missed when
y < -290: -3 and the episode ends. Each move (left or right) costs -0.1.

Variants:

* ``baseline``: ball 3 px per axis per step, paddle 20 px per move, hit window 2 px
  (the description of the method's paper).
* ``hard``: everything that moves is **2x** faster: ball 6 px, paddle 40 px, and the hit
  window 4 px (scaled with the ball's speed, so that a falling ball still passes through
  it exactly once: with 6 px steps a 2 px window would be skipped).

The start is random and seeded: the ball's x is an integer in [-280, 280] and its two
directions are random signs; the paddle starts at x = 0. An episode is cut (truncated)
after ``max_steps`` steps, 1000 by default (about three full up-and-down cycles of the
ball at baseline speed). Observation groups: ``paddle_x``, ``ball_x``, ``ball_y``
(scaled by 0.01), ``ball_dx``, ``ball_dy`` (raw px per step).

The start is a counter-based hash of the reset seed, so :class:`BatchedPaddle` replays
:class:`PaddleEnv` exactly from the same seeds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from tscobs.seeding import splitmix64

__all__ = ["GROUPS", "VARIANTS", "BatchedPaddle", "PaddleEnv", "Settings", "settings"]

GROUPS: dict[str, list[int]] = {
    "paddle_x": [0],
    "ball_x": [1],
    "ball_y": [2],
    "ball_dx": [3],
    "ball_dy": [4],
}
"""The feature groups, in the order used for bit strings (``00111``)."""

PADDLE_Y = -275.0
HIT_Y = -250.0
HIT_REACH = 55.0
PADDLE_BOUND = 225.0
WALL = 290.0
START_Y = 100.0
HIT_REWARD = 3.0
MISS_REWARD = -3.0
MOVE_COST = -0.1
SCALE = 0.01
LEFT, STAY, RIGHT = 0, 1, 2


@dataclass(frozen=True)
class Settings:
    """The speeds of a variant (px per step) and its hit window (px)."""

    ball_speed: float
    paddle_speed: float
    hit_window: float


VARIANTS: dict[str, Settings] = {
    "baseline": Settings(3.0, 20.0, 2.0),
    "hard": Settings(6.0, 40.0, 4.0),
}
"""The variants: ``hard`` is the baseline with every speed (and the window) doubled."""


def settings(variant: str) -> Settings:
    """The settings of a variant; raises ValueError naming the valid ones."""
    try:
        return VARIANTS[variant]
    except KeyError:
        raise ValueError(
            f"unknown Paddle variant {variant!r}; valid: {', '.join(VARIANTS)}"
        ) from None


def starts(seeds: np.ndarray, speed: float) -> tuple[np.ndarray, ...]:
    """Ball x, dx and dy at the start of the episodes reset with ``seeds``."""
    h = splitmix64(np.asarray(seeds, dtype=np.int64).astype(np.uint64))
    x = (h % np.uint64(561)).astype(np.float64) - 280.0
    dx = np.where((h >> np.uint64(40)) & np.uint64(1), speed, -speed)
    dy = np.where((h >> np.uint64(41)) & np.uint64(1), speed, -speed)
    return x, dx, dy


def _check(max_steps: int) -> None:
    if max_steps < 1:
        raise ValueError(f"max_steps must be at least 1, got {max_steps}")


class PaddleEnv(gym.Env[np.ndarray, np.int64]):
    """Paddle as a Gymnasium env.

    Args:
        variant: ``baseline`` or ``hard``.
        max_steps: steps after which an episode is truncated.
        render_mode: ``None`` or ``"rgb_array"`` (a 150 x 150 RGB picture of the
            field, from numpy alone).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}  # noqa: RUF012

    def __init__(
        self,
        variant: str = "baseline",
        max_steps: int = 1000,
        render_mode: str | None = None,
    ) -> None:
        _check(max_steps)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(
                f"unknown render_mode {render_mode!r}; valid: None, 'rgb_array'"
            )
        self.render_mode = render_mode
        self.variant = variant
        self.settings = settings(variant)
        self.max_steps = max_steps
        v = self.settings.ball_speed
        high = np.array(
            [2.25, 2.9 + v * SCALE, 2.9 + v * SCALE, v, v], dtype=np.float32
        )
        low = -high.copy()
        low[2] = (-WALL - v) * SCALE
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self.action_space = gym.spaces.Discrete(3)
        self._state = np.zeros(5)
        self._t = 0
        self._over = True

    def _obs(self) -> np.ndarray:
        px, bx, by, dx, dy = self._state
        return np.array([px * SCALE, bx * SCALE, by * SCALE, dx, dy], dtype=np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; the ball's start is a function of ``seed`` when given."""
        super().reset(seed=seed)
        key = seed if seed is not None else int(self.np_random.integers(2**62))
        x, dx, dy = starts(np.array([key]), self.settings.ball_speed)
        self._state = np.array([0.0, x[0], START_Y, dx[0], dy[0]])
        self._t = 0
        self._over = False
        return self._obs(), {}

    def render(self) -> np.ndarray | None:
        """The field as a (150, 150, 3) uint8 picture: paddle white, ball orange."""
        if self.render_mode != "rgb_array":
            return None
        cell = 4.0  # pixels of the field per picture pixel
        size = int(2 * 300 / cell)
        frame = np.zeros((size, size, 3), dtype=np.uint8)
        frame[:, :] = (20, 30, 40)
        px, bx, by = (float(v) for v in self._state[:3])

        def at(x: float, y: float) -> tuple[int, int]:
            col = int(np.clip((x + 300) / cell, 0, size - 1))
            row = int(np.clip((300 - y) / cell, 0, size - 1))
            return row, col

        row, left = at(px - HIT_REACH, PADDLE_Y)
        _, right = at(px + HIT_REACH, PADDLE_Y)
        frame[max(0, row - 1) : row + 2, left : right + 1] = (240, 240, 240)
        row, col = at(bx, by)
        frame[max(0, row - 2) : row + 3, max(0, col - 2) : col + 3] = (255, 140, 0)
        return frame

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Move the paddle, then the ball; pay for moves, hits and the miss."""
        if not self.action_space.contains(np.int64(action)):
            raise ValueError(
                f"invalid action {action!r}; valid: 0 left, 1 stay, 2 right"
            )
        if self._over:
            raise RuntimeError("the episode has ended: call reset()")
        s = self.settings
        px, bx, by, dx, dy = (float(v) for v in self._state)
        a = int(action)
        reward = 0.0
        if a != STAY:
            px = min(max(px + (a - 1) * s.paddle_speed, -PADDLE_BOUND), PADDLE_BOUND)
            reward += MOVE_COST
        bx, by = bx + dx, by + dy
        if abs(bx) > WALL:
            dx = -dx
        if by > WALL:
            dy = -dy
        if dy < 0 and abs(by - HIT_Y) < s.hit_window and abs(bx - px) <= HIT_REACH:
            dy = -dy
            reward += HIT_REWARD
        terminated = by < -WALL
        if terminated:
            reward += MISS_REWARD
        self._t += 1
        truncated = not terminated and self._t >= self.max_steps
        self._over = terminated or truncated
        self._state = np.array([px, bx, by, dx, dy])
        return self._obs(), reward, terminated, truncated, {}


class BatchedPaddle:
    """Many Paddle episodes stepped at once in numpy.

    Episode i reset with ``seeds[i]`` follows :class:`PaddleEnv` reset with the same
    seed step for step; ended episodes ignore their actions and earn 0.

    Besides the :class:`~tscobs.problems.base.BatchedEnv` protocol (:meth:`reset`,
    :meth:`step`) it has the faster one of :class:`~tscobs.problems.base.RunningEnv`
    (:meth:`advance`, :meth:`keep`) that ``GymProblem`` uses: it steps its current rows
    only, reports the rows that ended, and drops the ended ones when told.

    Every row steps with the same array operations as :class:`PaddleEnv`'s scalar
    ones, in the same order, so the results are the same floats. Two things make a
    step cheap: the state is one (5 x n) array updated in place, a row per variable,
    and the hit and miss tests run only on steps where some ball may be low enough
    for them (a ball moves ``ball_speed`` px a step, so the lowest ball says how many
    steps are safe). An ended row is *parked*: its ball stands still at the start
    height, where no test fires; its observations and rewards after its end mean
    nothing. :attr:`done` holds the flags that :meth:`step` returns.

    Args:
        variant: ``baseline`` or ``hard``.
        max_steps: steps after which an episode is truncated.
    """

    def __init__(self, variant: str = "baseline", max_steps: int = 1000) -> None:
        _check(max_steps)
        self.variant = variant
        self.settings = settings(variant)
        self.max_steps = max_steps
        s = self.settings
        # By action (0 left, 1 stay, 2 right): the paddle's move and the step's cost,
        # the values PaddleEnv computes ((a - 1) * speed; MOVE_COST when moving).
        self._moves = np.array([-s.paddle_speed, 0.0, s.paddle_speed])
        self._costs = np.array([MOVE_COST, 0.0, MOVE_COST])
        self._scale = np.array([[SCALE], [SCALE], [SCALE], [1.0], [1.0]])
        # A ball at or above this height is neither in the hit window nor missed.
        self._low = HIT_Y + s.hit_window
        # An ended row's ball (x, y, dx, dy): still, at the start height.
        self._parked = np.array([[0.0], [START_Y], [0.0], [0.0]])
        self._rows(np.zeros((5, 0)), np.zeros(0, dtype=bool))
        self._t = 0
        self._quiet = 0
        self.done = np.zeros(0, dtype=bool)

    def _rows(self, state: np.ndarray, live: np.ndarray) -> None:
        """Take ``state`` (5 x rows: px, bx, by, dx, dy) as the current rows."""
        self._s = state
        self._live = live
        self._px = state[0]
        self._ball = state[1:3]
        self._vel = state[3:5]
        self._obs = np.empty(state.shape[::-1], dtype=np.float32)
        self._far = np.empty((2, state.shape[1]), dtype=bool)
        self._size = np.empty((2, state.shape[1]))
        self._observe()

    def _observe(self) -> None:
        # As PaddleEnv._obs: float32 of the scaled float64 values, one row per episode.
        np.multiply(self._s, self._scale, out=self._obs.T)

    def reset(self, seeds: np.ndarray) -> np.ndarray:
        """Start one episode per seed; returns (n x 5) observations."""
        x, dx, dy = starts(seeds, self.settings.ball_speed)
        n = len(x)
        state = np.stack([np.zeros(n), x, np.full(n, START_Y), dx, dy])
        self._rows(state, np.ones(n, dtype=bool))
        self._t = 0
        self._calm()
        self.done = np.zeros(n, dtype=bool)
        return self._obs.copy()

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step every running episode; returns observations, rewards, done flags."""
        a = np.asarray(actions, dtype=np.int64)
        if a.shape != self.done.shape:
            raise ValueError(f"expected {len(self.done)} actions, got shape {a.shape}")
        if len(a) and (a.min() < LEFT or a.max() > RIGHT):
            raise ValueError("invalid action; valid: 0 left, 1 stay, 2 right")
        ended_before = self.done.copy()
        obs, reward, ended = self.advance(a)
        np.copyto(reward, 0.0, where=ended_before)
        if ended is not None:
            self.done[ended] = True
        return obs.copy(), reward, self.done.copy()

    def advance(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Step the current rows with their actions (0, 1 or 2; not checked).

        Returns:
            The rows' observations (a buffer the next call overwrites), their rewards
            (those of rows that ended before mean nothing), and the indices of the
            rows that ended at this step (``None`` if none did).
        """
        a = actions
        px = self._px
        self._t += 1
        np.add(px, self._moves.take(a), out=px)
        np.minimum(px, PADDLE_BOUND, out=px)
        np.maximum(px, -PADDLE_BOUND, out=px)
        reward = self._costs.take(a)
        ball, vel = self._ball, self._vel
        ball += vel
        # |bx| > WALL: a side wall. |by| > WALL: the top, or a miss (by < -WALL), on a
        # step that tests for misses (it is low), which undoes that flip.
        np.greater(np.abs(ball, out=self._size), WALL, out=self._far)
        np.negative(vel, out=vel, where=self._far)
        ended = None
        if self._quiet > 0:
            self._quiet -= 1
            self._observe()
        else:
            ended = self._hits_and_misses(reward)
        if self._t >= self.max_steps:  # truncated (the missed rows are live still)
            ended = np.flatnonzero(self._live)
            self._s[1:, ended] = self._parked
        if ended is not None:
            self._live[ended] = False
        return self._obs, reward, ended

    def _hits_and_misses(self, reward: np.ndarray) -> np.ndarray | None:
        """Hit the falling balls in the window and reach; end (and park) the missed.

        Also writes the observations (before parking: an episode's last observation
        is its ball below the field).
        """
        s = self._s
        px, bx, by, _, dy = s
        hit = (
            (dy < 0)
            & (np.abs(by - HIT_Y) < self.settings.hit_window)
            & (np.abs(bx - px) <= HIT_REACH)
        )
        np.negative(dy, out=dy, where=hit)
        np.add(reward, HIT_REWARD, out=reward, where=hit)
        missed = by < -WALL
        ended = np.flatnonzero(missed)
        if len(ended):
            np.negative(dy, out=dy, where=missed)  # undo the flip of |by| > WALL
            np.add(reward, MISS_REWARD, out=reward, where=missed)
        self._observe()
        if len(ended):
            s[1:, ended] = self._parked
        self._calm()
        return ended if len(ended) else None

    def _calm(self) -> None:
        """Count the coming steps on which no ball can reach the hit window."""
        if self._s.shape[1] == 0:
            self._quiet = 0
            return
        lowest = float(self._s[2].min())
        # After k steps every ball is at least lowest - k * speed high (one fewer step,
        # to leave a margin).
        steps = (lowest - self._low) // self.settings.ball_speed - 1
        self._quiet = max(0, int(steps))

    def keep(self, rows: np.ndarray) -> np.ndarray:
        """Keep only the current rows ``rows`` (in that order); returns their obs."""
        self._rows(self._s[:, rows], self._live[rows])
        self.done = self.done[rows]
        return self._obs
