"""The trainers learn: a small grid world solved to near-optimal return in seconds."""

import numpy as np
import pytest

from tscobs.errors import TscobsError, UnknownNameError
from tscobs.problems.registry import make_problem
from tscobs.train import Learner, TrainRun, make_settings, train

# Every grid-world start can reach the goal (+10) within the horizon, so 10 is optimal;
# an episode that misses it returns -10. Near-optimal: the goal in 90% of episodes.
OPTIMAL = 10.0
NEAR_OPTIMAL = 0.8 * OPTIMAL


@pytest.fixture(scope="module")
def grid():
    return make_problem("gridworld")


@pytest.mark.slow
def test_dqn_learns_the_grid_world(grid):
    log = train(grid, "x+y", TrainRun(Learner("dqn"), episodes=300, seed=0))
    assert log["return"].iloc[:30].mean() < 0  # random at first
    assert log["return"].iloc[-30:].mean() >= NEAR_OPTIMAL
    assert log["epsilon"].iloc[0] == 1.0 and log["epsilon"].iloc[-1] == 0.0


@pytest.mark.slow
def test_dqn_cannot_learn_what_the_mask_hides(grid):
    # With only the time step observed the goal's direction is unknown.
    log = train(grid, "t", TrainRun(Learner("dqn"), episodes=300, seed=0))
    assert log["return"].iloc[-30:].mean() < 0.5 * OPTIMAL


PPO_FAST = {"update_every": "256", "minibatch": "64", "lr": "3e-3"}


@pytest.mark.slow
def test_ppo_learns_the_grid_world(grid):
    learner = Learner("ppo", make_settings("ppo", PPO_FAST))
    log = train(grid, "x+y", TrainRun(learner, episodes=600))
    assert log["return"].iloc[:30].mean() < 0
    assert log["return"].iloc[-50:].mean() >= NEAR_OPTIMAL


@pytest.mark.parametrize("algo", [pytest.param("dqn", marks=pytest.mark.slow), "ppo"])
def test_the_same_seed_gives_the_same_curve(grid, algo):
    settings = make_settings(algo, PPO_FAST if algo == "ppo" else {})
    runs = [
        train(grid, "x+y", TrainRun(Learner(algo, settings), episodes=40, seed=s))
        for s in (3, 3, 4)
    ]
    same = [r.drop(columns="seconds") for r in runs]
    assert same[0].equals(same[1])
    assert not np.array_equal(same[0]["return"], same[2]["return"])


def test_settings_are_checked_and_converted():
    s = make_settings("dqn", {"hidden": "128,32", "lr": "5e-4", "double": "false"})
    assert s.hidden == (128, 32) and s.lr == 5e-4 and s.double is False
    assert make_settings("ppo").clip == 0.1  # RESCO's IPPO
    assert make_settings("dqn").target_update == 500  # RESCO's IDQN
    with pytest.raises(UnknownNameError, match="dqn has no setting 'lrate'; valid: lr"):
        make_settings("dqn", {"lrate": "1"})
    with pytest.raises(TscobsError, match="batch_size='x' must be an integer"):
        make_settings("dqn", {"batch_size": "x"})
    with pytest.raises(TscobsError, match="invalid PPO setting minibatch=2000"):
        make_settings("ppo", {"minibatch": "2000"})
    with pytest.raises(UnknownNameError, match="unknown algorithm 'a2c'"):
        make_settings("a2c")
