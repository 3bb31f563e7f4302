import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from tscobs.envs.gridworld import BatchedGridWorld, GridWorldEnv, start_cells
from tscobs.testing.batched import check_batched_env

UP, LEFT, RIGHT, DOWN = 0, 1, 2, 3


def test_passes_gymnasium_check_env():
    check_env(GridWorldEnv(), skip_render_check=True)


def place(env: GridWorldEnv, agent, goal, left=None):
    env.reset(seed=0)
    env._agent = np.array(agent)
    env._goal = np.array(goal)
    env._left = env.horizon if left is None else left
    return env


def test_observation_is_raw_differences_and_steps_left():
    env = place(GridWorldEnv(), agent=(2, 3), goal=(7, 1), left=20)
    obs, reward, terminated, _, _ = env.step(RIGHT)
    np.testing.assert_array_equal(obs, [4.0, -2.0, 19.0])
    assert reward == 0.0 and not terminated


def test_reaching_the_goal_pays_ten_and_ends():
    env = place(GridWorldEnv(), agent=(4, 4), goal=(4, 5))
    obs, reward, terminated, truncated, _ = env.step(UP)
    assert reward == 10.0 and terminated and not truncated
    np.testing.assert_array_equal(obs[:2], [0.0, 0.0])


def test_time_limit_costs_ten_and_ends():
    env = place(GridWorldEnv(horizon=3), agent=(0, 0), goal=(9, 9))
    rewards = []
    for _ in range(3):
        _, r, terminated, _, _ = env.step(LEFT)
        rewards.append(r)
    assert rewards == [0.0, 0.0, -10.0] and terminated


def test_goal_on_the_last_step_wins():
    env = place(GridWorldEnv(), agent=(4, 4), goal=(5, 4), left=1)
    _, reward, terminated, _, _ = env.step(RIGHT)
    assert reward == 10.0 and terminated


@pytest.mark.parametrize(
    ("action", "agent"), [(LEFT, (0, 5)), (DOWN, (5, 0)), (RIGHT, (9, 5)), (UP, (5, 9))]
)
def test_moves_stay_inside_the_grid(action, agent):
    env = place(GridWorldEnv(), agent=agent, goal=(3, 3))
    env.step(action)
    np.testing.assert_array_equal(env._agent, agent)


def test_starts_are_distinct_cells_and_cover_the_grid():
    agent, goal = start_cells(np.arange(20_000), 10)
    assert (agent != goal).all()
    assert set(agent.tolist()) == set(range(100))
    assert set(goal.tolist()) == set(range(100))
    counts = np.bincount(agent, minlength=100)
    assert counts.min() > 120 and counts.max() < 290  # about 200 each


def test_same_seed_same_episode():
    a, b = GridWorldEnv(), GridWorldEnv()
    np.testing.assert_array_equal(a.reset(seed=42)[0], b.reset(seed=42)[0])
    assert not np.array_equal(a.reset(seed=1)[0], a.reset(seed=2)[0])


def test_batched_equals_single_step_for_step():
    seeds = np.arange(300) * 7919 + 11
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 4, size=(25, len(seeds)))
    check_batched_env(GridWorldEnv, BatchedGridWorld(), seeds, actions)


def test_stepping_an_ended_episode_is_refused():
    env = place(GridWorldEnv(), agent=(4, 4), goal=(4, 5))
    env.step(UP)
    with pytest.raises(RuntimeError, match="episode has ended"):
        env.step(UP)


def test_render_ansi_shows_agent_and_goal():
    env = place(GridWorldEnv(size=3, render_mode="ansi"), agent=(0, 0), goal=(2, 2))
    assert env.render() == "..G\n...\nA..\nsteps left: 20\n"


@pytest.mark.parametrize(
    ("kwargs", "match"), [({"size": 1}, "size"), ({"horizon": 0}, "horizon")]
)
def test_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GridWorldEnv(**kwargs)
