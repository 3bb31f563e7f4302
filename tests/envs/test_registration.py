"""Gymnasium conventions: registered ids, render modes, and the env checker."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tscobs  # noqa: F401  (registers the ids)
from tscobs.envs import IDS


@pytest.mark.parametrize("env_id", IDS)
def test_registered_ids_make_envs_that_pass_the_checker(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    env.close()


def test_the_hard_id_is_the_hard_variant_and_same_seed_same_start():
    hard = gym.make("tscobs/PaddleHard-v0").unwrapped
    assert hard.variant == "hard" and hard.settings.ball_speed == 6
    a, _ = gym.make("tscobs/Paddle-v0").reset(seed=5)
    b, _ = gym.make("tscobs/Paddle-v0").reset(seed=5)
    np.testing.assert_array_equal(a, b)


def test_paddle_renders_the_field_as_rgb():
    env = gym.make("tscobs/Paddle-v0", render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    assert frame.shape == (150, 150, 3) and frame.dtype == np.uint8
    assert (frame == (255, 140, 0)).all(axis=2).any()  # the ball
    assert (frame == (240, 240, 240)).all(axis=2).any()  # the paddle
    from tscobs.envs.paddle import PaddleEnv

    with pytest.raises(ValueError, match="unknown render_mode 'ansi'"):
        PaddleEnv(render_mode="ansi")
