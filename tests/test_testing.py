import numpy as np
import pytest

from tscobs.envs.gridworld import BatchedGridWorld, GridWorldEnv
from tscobs.testing.batched import check_batched_env


def test_check_batched_env_catches_a_batched_env_that_drifts():
    seeds = np.arange(20)
    actions = np.random.default_rng(0).integers(0, 4, size=(25, 20))
    check_batched_env(GridWorldEnv, BatchedGridWorld(), seeds, actions)
    with pytest.raises(AssertionError, match="first observations differ"):
        # The batched env's time limit is 15 steps, the single env's 20.
        check_batched_env(GridWorldEnv, BatchedGridWorld(horizon=15), seeds, actions)
