"""Where every random number comes from: one experiment seed, keyed by what it is for.

All randomness derives from the experiment seed through
:class:`numpy.random.SeedSequence` with a spawn key naming the stream and the indices it
belongs to, never a worker or an order of execution. So policy ``k`` has the same
weights, and rollout ``r`` of policy ``k`` the same environment seed, under every mask,
in every batch, on every executor.

Environment seeds are needed by the thousand, so they are mixed in numpy from one
SeedSequence state per experiment seed with the SplitMix64 finaliser, keyed by
(policy index, rollout index); they are the same as if computed one by one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "ACTIONS",
    "ENV",
    "POLICY",
    "TRAIN",
    "env_seed",
    "env_seeds",
    "rng",
    "splitmix64",
]

POLICY = 0
"""Stream of the random policies' weights, keyed by (policy index, *extra key)."""
ENV = 1
"""Stream of the environment seeds, keyed by (policy index, rollout index)."""
ACTIONS = 2
"""Stream of stochastic policies' action noise, keyed by (policy, rollout, ...)."""
TRAIN = 3
"""Stream of training runs (tscobs.train), keyed by (purpose, ...)."""


def rng(seed: int, stream: int, *key: int) -> np.random.Generator:
    """A generator for one stream and key under the experiment ``seed``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(stream, *key)))


def splitmix64(x: np.ndarray) -> np.ndarray:
    """The SplitMix64 finaliser over a uint64 array (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        z = np.asarray(x, dtype=np.uint64) + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))


def env_seeds(
    seed: int, policies: Sequence[int], rollouts: Sequence[int]
) -> np.ndarray:
    """Environment seeds, non-negative 31-bit ints: (n_policies x n_rollouts).

    Entry (i, j) depends only on ``seed``, ``policies[i]`` and ``rollouts[j]``.
    """
    base = np.random.SeedSequence(seed, spawn_key=(ENV,)).generate_state(1, np.uint64)
    k = np.asarray(policies, dtype=np.int64).astype(np.uint64).reshape(-1, 1)
    r = np.asarray(rollouts, dtype=np.int64).astype(np.uint64).reshape(1, -1)
    mixed = splitmix64(splitmix64(base[0] ^ splitmix64(k)) ^ r)
    return (mixed >> np.uint64(33)).astype(np.int64)


def env_seed(seed: int, policy: int, rollout: int) -> int:
    """The environment seed of rollout ``rollout`` of policy ``policy``."""
    return int(env_seeds(seed, [policy], [rollout])[0, 0])
