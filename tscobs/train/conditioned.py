"""The mask-conditioned env: one network for every mask (weight sharing).

The full-space training env seen through a mask that can change per episode: the
masked-out groups' inputs are zeroed and the mask's bits are appended to every
agent's input, so one network serves every mask. :func:`draw_mask` gives each
training episode's mask (:mod:`tscobs.train.oneshot` trains and scores with it;
:mod:`tscobs.train.robustness` evaluates it under sensor failures).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tscobs import seeding
from tscobs.features import Mask
from tscobs.problems.training import Step, TrainingEnv

__all__ = ["ONESHOT", "MaskConditionedEnv", "draw_mask"]

ONESHOT = 5
"""The seeding stream of the episodes' masks."""


class MaskConditionedEnv(TrainingEnv):
    """The full-space training env seen through a mask that can change per episode.

    Every agent's input is its full observation with the masked-out groups' entries
    set to 0, followed by one 0/1 entry per group of the space (the mask's bits), so
    its size is the same under every mask.

    With ``fallback``, a group whose sensors have failed at an agent
    (:meth:`TrainingEnv.failed_groups`) is treated there as masked out while it is
    down: its inputs zeroed and its bit cleared, so the network acts as it learnt to
    without that group (:mod:`tscobs.train.robustness`).

    Args:
        env: the problem's training env with every group observed.
        groups: the feature groups, in the space's order.
        fallback: clear a failed group's bit (default: the network sees the failed
            inputs as they are).
    """

    def __init__(
        self, env: TrainingEnv, groups: Sequence[str], fallback: bool = False
    ) -> None:
        self.env = env
        self.fallback = bool(fallback)
        self.groups = list(groups)
        self.agents = list(env.agents)
        self.n_actions = list(env.n_actions)
        self.n_inputs = [n + len(self.groups) for n in env.n_inputs]
        self._columns = env.input_groups()
        self._keep: list[np.ndarray] = []
        self._bits = np.zeros(0, dtype=np.float32)
        self._chosen: frozenset[str] = frozenset()
        self.set_mask(None)

    def set_mask(self, mask: Mask | None) -> None:
        """Observe ``mask``'s groups from the next observation on (``None``: all)."""
        chosen = set(self.groups if mask is None else mask.groups)
        self._chosen = frozenset(chosen)
        self._bits = np.array(
            [1.0 if g in chosen else 0.0 for g in self.groups], dtype=np.float32
        )
        self._keep = []
        for n, columns in zip(self.env.n_inputs, self._columns, strict=True):
            keep = np.ones(n, dtype=np.float32)
            for group, indices in columns.items():
                if group not in chosen:
                    keep[np.asarray(list(indices), dtype=np.intp)] = 0.0
            self._keep.append(keep)

    def _view(self, obs: Sequence[np.ndarray]) -> list[np.ndarray]:
        if self.fallback:
            return self._fallback_view(obs)
        return [
            np.concatenate([np.asarray(o, dtype=np.float32) * k, self._bits])
            for o, k in zip(obs, self._keep, strict=True)
        ]

    def _fallback_view(self, obs: Sequence[np.ndarray]) -> list[np.ndarray]:
        out = []
        failed = self.env.failed_groups()
        for o, keep, columns, down in zip(
            obs, self._keep, self._columns, failed, strict=True
        ):
            lost = [g for g in self.groups if g in down and g in self._chosen]
            bits = self._bits
            if lost:
                keep = keep.copy()
                bits = bits.copy()
                for g in lost:
                    keep[np.asarray(list(columns[g]), dtype=np.intp)] = 0.0
                    bits[self.groups.index(g)] = 0.0
            out.append(np.concatenate([np.asarray(o, dtype=np.float32) * keep, bits]))
        return out

    def reset(self, seed: int) -> list[np.ndarray]:
        """Start an episode (under the mask set last)."""
        return self._view(self.env.reset(seed))

    def step(self, actions: list[int]) -> Step:
        """Step the env; the observations are masked and carry the mask's bits."""
        step = self.env.step(actions)
        return Step(
            self._view(step.obs), step.rewards, step.done, step.terminal, step.metrics
        )

    def input_groups(self) -> list[dict[str, list[int]]]:
        """Per agent, each group's input positions (the bits are in no group)."""
        return [{g: list(v) for g, v in c.items()} for c in self._columns]

    def failed_groups(self) -> list[frozenset[str]]:
        """The inner env's failed groups, per agent."""
        return self.env.failed_groups()

    def close(self) -> None:
        """Close the inner env."""
        self.env.close()


def draw_mask(candidates: Sequence[Mask], seed: int, episode: int) -> Mask:
    """The mask of training episode ``episode`` (0-based): uniform over the candidates.

    A function of the seed and the episode alone (counter-based), so a resumed run
    draws what an uninterrupted one would; the candidates are taken in bit-string
    order, so the order they were given in does not matter.
    """
    ordered = sorted(candidates, key=lambda m: m.bitstring)
    rng = seeding.rng(int(seed), ONESHOT, int(episode))
    return ordered[int(rng.integers(len(ordered)))]
