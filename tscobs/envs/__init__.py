"""Environments shipped with tscobs: the grid world, Paddle and the SUMO traffic env.

Importing this package registers the Gymnasium ids (each is also the named problem's
env, with the same options):

* ``tscobs/GridWorld-v0`` (:class:`~tscobs.envs.gridworld.GridWorldEnv`);
* ``tscobs/Paddle-v0`` and ``tscobs/PaddleHard-v0``
  (:class:`~tscobs.envs.paddle.PaddleEnv`, baseline and hard variants).

The traffic env is a PettingZoo env: :func:`tscobs.envs.tsc.parallel_env`.
"""

from __future__ import annotations

import gymnasium as gym

__all__ = ["IDS", "register"]

IDS = ("tscobs/GridWorld-v0", "tscobs/Paddle-v0", "tscobs/PaddleHard-v0")
"""The Gymnasium ids this package registers."""


def register() -> None:
    """Register the Gymnasium ids (once; calling it again does nothing)."""
    if IDS[0] in gym.registry:
        return
    gym.register(
        id="tscobs/GridWorld-v0", entry_point="tscobs.envs.gridworld:GridWorldEnv"
    )
    gym.register(id="tscobs/Paddle-v0", entry_point="tscobs.envs.paddle:PaddleEnv")
    gym.register(
        id="tscobs/PaddleHard-v0",
        entry_point="tscobs.envs.paddle:PaddleEnv",
        kwargs={"variant": "hard"},
    )


register()
