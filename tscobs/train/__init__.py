"""Training: DQN and PPO agents on any mask, to confirm the search's choice.

Needs PyTorch (the ``train`` extra: ``pip install 'tscobs[train]'``, which pins the CPU
build). The search never imports this package, and this package imports torch only
when a trainer is first used: reading a finished run's logs
(:func:`tscobs.train.logs.load_logs`) needs no torch.

A run is described by settings (:mod:`tscobs.train.settings`, no torch needed either):
a :class:`TrainRun` for one seed, a :class:`TrainStudy` for several.

Example:
    >>> from tscobs.problems.registry import make_problem
    >>> from tscobs.train import Learner, TrainRun, train
    >>> log = train(make_problem("gridworld"), "x+y", TrainRun(Learner("dqn"), 2))
    >>> list(log["episode"])
    [1, 2]
"""

from __future__ import annotations

import importlib
from typing import Any

from tscobs.train.logs import load_logs
from tscobs.train.settings import (
    Execution,
    Halving,
    Learner,
    Oneshot,
    ProblemRecord,
    TrainRun,
    TrainStudy,
)

__all__ = [
    "ALGORITHMS",
    "DQN",
    "PPO",
    "DQNSettings",
    "Execution",
    "Halving",
    "Learner",
    "Oneshot",
    "PPOSettings",
    "ProblemRecord",
    "TrainRun",
    "TrainStudy",
    "TrainingEnv",
    "load_logs",
    "make_settings",
    "run_seeds",
    "train",
    "training_env",
]

_HOMES = {
    "DQN": "dqn",
    "DQNSettings": "dqn",
    "PPO": "ppo",
    "PPOSettings": "ppo",
    "TrainingEnv": "envs",
    "training_env": "envs",
    "ALGORITHMS": "runner",
    "make_settings": "runner",
    "run_seeds": "jobs",
    "train": "runner",
}


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    try:
        import torch  # noqa: F401
    except ImportError:
        from tscobs.errors import MissingExtraError

        raise MissingExtraError(
            "training needs PyTorch: pip install 'tscobs[train]'"
        ) from None
    return getattr(importlib.import_module(f"{__name__}.{_HOMES[name]}"), name)
