import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tscobs
from tscobs.envs.paddle import (
    GROUPS,
    LEFT,
    RIGHT,
    STAY,
    VARIANTS,
    BatchedPaddle,
    PaddleEnv,
)
from tscobs.testing.batched import check_batched_env


def place(env, paddle_x=0.0, ball=(0.0, 100.0), direction=(3.0, -3.0)):
    env.reset(seed=0)
    env._state = np.array([paddle_x, ball[0], ball[1], *direction])
    return env


def test_passes_gymnasium_check_env():
    check_env(PaddleEnv(), skip_render_check=True)
    check_env(PaddleEnv("hard"), skip_render_check=True)


def test_observation_groups_and_scaling():
    env = place(PaddleEnv(), paddle_x=40.0, ball=(120.0, 100.0), direction=(3.0, -3.0))
    obs, *_ = env.step(STAY)
    np.testing.assert_allclose(obs, [0.4, 1.23, 0.97, 3.0, -3.0], rtol=1e-6)
    assert list(GROUPS) == ["paddle_x", "ball_x", "ball_y", "ball_dx", "ball_dy"]


def test_hit_reverses_the_ball_and_pays_three():
    # Falling ball one step above the hit line, 50 px from the paddle's centre.
    env = place(PaddleEnv(), paddle_x=0.0, ball=(47.0, -248.0), direction=(3.0, -3.0))
    obs, reward, terminated, _, _ = env.step(STAY)
    assert reward == 3.0 and not terminated
    assert obs[4] == 3.0  # moving up now
    assert env._state[2] == -251.0


def test_ball_beyond_reach_is_missed():
    env = place(PaddleEnv(), paddle_x=0.0, ball=(53.0, -248.0), direction=(3.0, -3.0))
    _, reward, terminated, _, _ = env.step(STAY)
    assert reward == 0.0 and not terminated  # 56 px from the paddle: no hit
    rewards = []
    while not terminated:
        _, r, terminated, _, _ = env.step(STAY)
        rewards.append(r)
    assert rewards[-1] == -3.0 and env._state[2] < -290.0
    assert len(rewards) == 14  # from -251 down past -290 at 3 px per step


def test_moves_cost_and_stop_at_the_bound():
    env = place(PaddleEnv(), paddle_x=215.0)
    _, reward, *_ = env.step(RIGHT)
    assert reward == pytest.approx(-0.1)
    assert env._state[0] == 225.0  # bounded
    env.step(RIGHT)
    assert env._state[0] == 225.0
    _, reward, *_ = env.step(LEFT)
    assert env._state[0] == 205.0 and reward == pytest.approx(-0.1)
    _, reward, *_ = env.step(STAY)
    assert reward == 0.0


def test_wall_and_top_bounces():
    env = place(PaddleEnv(), ball=(289.0, 100.0), direction=(3.0, 3.0))
    env.step(STAY)
    assert env._state[1] == 292.0 and env._state[3] == -3.0
    env.step(STAY)
    assert env._state[1] == 289.0
    env = place(PaddleEnv(), ball=(0.0, 289.0), direction=(-3.0, 3.0))
    env.step(STAY)
    assert env._state[4] == -3.0
    env = place(PaddleEnv(), ball=(-289.0, 0.0), direction=(-3.0, 3.0))
    env.step(STAY)
    assert env._state[3] == 3.0


def test_step_limit_truncates():
    env = PaddleEnv(max_steps=5)
    env.reset(seed=0)
    flags = [env.step(STAY)[3] for _ in range(5)]
    assert flags == [False, False, False, False, True]
    with pytest.raises(RuntimeError, match="episode has ended"):
        env.step(STAY)


def test_hard_variant_is_twice_as_fast_and_can_still_hit():
    assert VARIANTS["hard"].ball_speed == 2 * VARIANTS["baseline"].ball_speed
    assert VARIANTS["hard"].paddle_speed == 2 * VARIANTS["baseline"].paddle_speed
    env = PaddleEnv("hard")
    obs, _ = env.reset(seed=1)
    assert abs(obs[3]) == 6.0 and abs(obs[4]) == 6.0
    # A paddle that follows the ball hits it: the wider window is never skipped.
    hits = 0
    for _ in range(1000):
        px, bx = env._state[0], env._state[1]
        action = RIGHT if bx > px + 20 else LEFT if bx < px - 20 else STAY
        _, reward, terminated, truncated, _ = env.step(action)
        hits += reward > 2
        if terminated or truncated:
            break
    assert hits >= 3 and not terminated


def test_random_starts_are_seeded_and_varied():
    a, b = PaddleEnv(), PaddleEnv()
    np.testing.assert_array_equal(a.reset(seed=5)[0], b.reset(seed=5)[0])
    starts = {tuple(a.reset(seed=s)[0][[1, 3, 4]]) for s in range(200)}
    assert len(starts) > 150
    assert {s[1] for s in starts} == {-3.0, 3.0} and {s[2] for s in starts} == {
        -3.0,
        3.0,
    }


@pytest.mark.parametrize("variant", ["baseline", "hard"])
def test_batched_equals_single_step_for_step(variant):
    seeds = np.arange(64) * 104729 + 3
    rng = np.random.default_rng(1)
    actions = rng.integers(0, 3, size=(400, len(seeds)))
    check_batched_env(
        lambda: PaddleEnv(variant, max_steps=300),
        BatchedPaddle(variant, max_steps=300),
        seeds,
        actions,
    )


def test_paddle_problem_batched_matches_plain_loop():
    from tscobs.problems.base import GymProblem

    batched = tscobs.make_problem("paddle", {"max_steps": "200"})
    plain = GymProblem(
        lambda: PaddleEnv(max_steps=200), GROUPS, policy="mlp", max_steps=200
    )
    for mask in ("all", "01100"):
        a = tscobs.evaluate(batched, mask, 20, 2, seed=4).returns
        b = tscobs.evaluate(plain, mask, 20, 2, seed=4).returns
        np.testing.assert_array_equal(a, b)


def test_paddle_is_deterministic():
    p = tscobs.make_problem("paddle", {"variant": "hard", "max_steps": "300"})
    a = tscobs.evaluate(p, "all", 50, 2, seed=7).returns
    np.testing.assert_array_equal(a, tscobs.evaluate(p, "all", 50, 2, seed=7).returns)


def test_unknown_variant():
    with pytest.raises(tscobs.TscobsError, match="unknown Paddle variant 'easy'"):
        tscobs.make_problem("paddle", {"variant": "easy"})
