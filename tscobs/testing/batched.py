"""Conformance check for batched envs: do they replay the single env exactly?

A :class:`~tscobs.problems.base.BatchedEnv` must make episode i, reset with
``seeds[i]``, follow the Gymnasium env reset with the same seed, step for step, and
earn 0 once ended. :func:`check_batched_env` drives both with the same actions and
fails on the first difference; use it on your own batched envs as tscobs does on its.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from tscobs.problems.base import BatchedEnv

__all__ = ["check_batched_env"]


def check_batched_env(
    make_env: Callable[[], Any],
    batched: BatchedEnv,
    seeds: np.ndarray,
    actions: np.ndarray,
) -> None:
    """Raise AssertionError unless ``batched`` replays ``make_env()`` exactly.

    Args:
        make_env: makes one single (Gymnasium) env; called once per seed.
        batched: the batched env.
        seeds: (n,) reset seeds, one episode each.
        actions: (steps x n) actions; every episode must end within ``steps``.
    """
    singles = [make_env() for _ in seeds]
    obs_b = batched.reset(seeds)
    obs_s = np.stack(
        [env.reset(seed=int(s))[0] for env, s in zip(singles, seeds, strict=True)]
    )
    np.testing.assert_array_equal(obs_b, obs_s, err_msg="first observations differ")
    done = np.zeros(len(seeds), dtype=bool)
    for t in range(len(actions)):
        obs_b, rew_b, done_b = batched.step(actions[t])
        for i, env in enumerate(singles):
            if done[i]:
                assert rew_b[i] == 0.0, f"episode {i} earned {rew_b[i]} after its end"
                continue
            o, r, term, trunc, _ = env.step(int(actions[t, i]))
            np.testing.assert_array_equal(
                obs_b[i], o, err_msg=f"episode {i}, step {t}: observations differ"
            )
            assert rew_b[i] == r, f"episode {i}, step {t}: reward {rew_b[i]} != {r}"
            done[i] = term or trunc
        np.testing.assert_array_equal(done_b, done, err_msg=f"step {t}: done differs")
    assert done.all(), "some episodes did not end within the actions given"
