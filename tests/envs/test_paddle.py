import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tscobs
from tscobs import Budget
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
    from tscobs.problems.gym import GymProblem
    from tscobs.problems.options import GymOptions

    batched = tscobs.make_problem("paddle", {"max_steps": "200"})
    plain = GymProblem(
        lambda: PaddleEnv(max_steps=200), GROUPS, "mlp", GymOptions(max_steps=200)
    )
    for mask in ("all", "01100"):
        a = tscobs.evaluate(
            batched, mask, Budget(n_policies=20, n_rollouts=2, seed=4)
        ).returns
        b = tscobs.evaluate(
            plain, mask, Budget(n_policies=20, n_rollouts=2, seed=4)
        ).returns
        np.testing.assert_array_equal(a, b)


def test_paddle_is_deterministic():
    p = tscobs.make_problem("paddle", {"variant": "hard", "max_steps": "300"})
    a = tscobs.evaluate(p, "all", Budget(n_policies=50, n_rollouts=2, seed=7)).returns
    np.testing.assert_array_equal(
        a,
        tscobs.evaluate(p, "all", Budget(n_policies=50, n_rollouts=2, seed=7)).returns,
    )


def test_unknown_variant():
    with pytest.raises(tscobs.TscobsError, match="unknown Paddle variant 'easy'"):
        tscobs.make_problem("paddle", {"variant": "easy"})


class _Lockstep:
    """BatchedPaddle behind the plain BatchedEnv protocol only (no advance/keep)."""

    def __init__(self, variant, max_steps):
        self._env = BatchedPaddle(variant, max_steps=max_steps)

    def reset(self, seeds):
        return self._env.reset(seeds)

    def step(self, actions):
        return self._env.step(actions)


def _follow(obs):
    """A paddle that follows the ball: it hits often, so episodes run long."""
    gap = obs[:, 1] - obs[:, 0]
    return np.where(gap > 0.2, RIGHT, np.where(gap < -0.2, LEFT, STAY))


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["baseline", "hard"])
def test_advance_and_keep_replay_single_envs_with_hits(variant):
    # Rows are dropped at odd moments; the kept ones go on exactly as single envs.
    seeds = np.arange(40) * 7919 + 11
    batched = BatchedPaddle(variant, max_steps=700)
    singles = [PaddleEnv(variant, max_steps=700) for _ in seeds]
    obs = batched.reset(seeds)
    for env, s, o in zip(singles, seeds, obs, strict=True):
        np.testing.assert_array_equal(env.reset(seed=int(s))[0], o)
    rows = np.arange(len(seeds))  # the single env of each batched row
    live = np.ones(len(seeds), dtype=bool)
    rng = np.random.default_rng(0)
    hits = ended = 0
    for t in range(700):
        actions = _follow(obs)
        noisy = rng.random(len(actions)) < 0.2
        actions[noisy] = rng.integers(0, 3, noisy.sum())
        obs, rewards, done = batched.advance(actions)
        stopped = set() if done is None else set(done.tolist())
        for i in np.flatnonzero(live):
            o, r, term, trunc, _ = singles[rows[i]].step(int(actions[i]))
            np.testing.assert_array_equal(obs[i], o, err_msg=f"step {t}, row {i}")
            assert rewards[i] == r, f"step {t}, row {i}: {rewards[i]} != {r}"
            assert (i in stopped) == (term or trunc), f"step {t}, row {i}"
            hits += r > 2
            ended += term or trunc
        if done is not None:
            live[done] = False
        if live.sum() == 0:
            break
        if t % 37 == 5:
            keep = np.flatnonzero(live | (rng.random(len(live)) < 0.3))
            obs = batched.keep(keep)
            rows, live = rows[keep], live[keep]
    assert not live.any() and ended == len(seeds)
    assert hits > 50  # the hit and miss tests were exercised, not skipped


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["baseline", "hard"])
@pytest.mark.parametrize(("n_policies", "n_rollouts"), [(7, 3), (40, 2)])
def test_batched_returns_are_the_plain_loops(variant, n_policies, n_rollouts):
    # The fast path (advance/keep), the lockstep path (step) and the single env give
    # the same returns, at two task sizes and under masks that drop inputs.
    from tscobs.problems.gym import GymProblem
    from tscobs.problems.options import GymOptions

    options = {"variant": variant, "max_steps": "1000"}
    fast = tscobs.make_problem("paddle", options)
    steps = GymOptions(max_steps=1000)
    lockstep = GymProblem(
        lambda: PaddleEnv(variant),
        GROUPS,
        "mlp",
        steps,
        batched_env_fn=lambda: _Lockstep(variant, 1000),
    )
    plain = GymProblem(lambda: PaddleEnv(variant), GROUPS, "mlp", steps)
    for mask in ("all", "01101"):
        a = tscobs.evaluate(
            fast, mask, Budget(n_policies=n_policies, n_rollouts=n_rollouts, seed=5)
        ).returns
        b = tscobs.evaluate(
            lockstep, mask, Budget(n_policies=n_policies, n_rollouts=n_rollouts, seed=5)
        ).returns
        c = tscobs.evaluate(
            plain, mask, Budget(n_policies=n_policies, n_rollouts=n_rollouts, seed=5)
        ).returns
        np.testing.assert_array_equal(a, c)
        np.testing.assert_array_equal(b, c)
        assert len(np.unique(a)) > n_policies // 2  # varied, not a lucky constant


@pytest.mark.parametrize(("problem_steps", "env_steps"), [(120, 1000), (1000, 150)])
def test_the_shorter_step_limit_cuts_the_episodes(problem_steps, env_steps):
    from tscobs.problems.gym import GymProblem
    from tscobs.problems.options import GymOptions

    def problem(batched):
        return GymProblem(
            lambda: PaddleEnv(max_steps=env_steps),
            GROUPS,
            "softmax",
            GymOptions(max_steps=problem_steps),
            batched_env_fn=(
                (lambda: BatchedPaddle(max_steps=env_steps)) if batched else None
            ),
        )

    fast = tscobs.evaluate(
        problem(True), "all", Budget(n_policies=15, n_rollouts=2, seed=2, batch_size=4)
    ).returns
    plain = tscobs.evaluate(
        problem(False), "all", Budget(n_policies=15, n_rollouts=2, seed=2)
    ).returns
    np.testing.assert_array_equal(fast, plain)


def test_batched_step_checks_its_actions():
    env = BatchedPaddle()
    env.reset(np.arange(3))
    with pytest.raises(ValueError, match="invalid action"):
        env.step(np.array([0, 3, 1]))
    with pytest.raises(ValueError, match="expected 3 actions"):
        env.step(np.array([0, 1]))
