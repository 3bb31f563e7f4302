"""A finished run's trained agents: loaded, played greedily, and what they reach.

:func:`load_agent` rebuilds one seed's learner from its folder, :func:`greedy_episode`
plays it on one env seed, and :func:`seed_interval` gives the 95 % interval of what
the agents reach: over the training seeds' means where a run has two seeds or more,
else over its evaluation episodes (one seed cannot show the spread between seeds).
Used by ``tscobs robustness`` (:mod:`tscobs.train.robustness`) and by the trained
scorers' choice under failures (:mod:`tscobs.train.failure_choice`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import RunError

__all__ = [
    "METRIC",
    "greedy_episode",
    "interval_samples",
    "load_agent",
    "seed_interval",
]

METRIC = "waiting_time"
"""What is measured: the episode's mean waiting time per vehicle (s)."""


def interval_samples(values: Any) -> tuple[np.ndarray, str]:
    """What an interval is over: the seeds' means with two seeds or more, else episodes.

    ``values`` is (n_seeds x n_episodes), the episodes the same for every seed.
    Returns the samples and ``"seeds"`` or ``"episodes"``. One seed cannot show the
    spread between training seeds, so its interval leaves that spread out.
    """
    v = np.asarray(values, dtype=np.float64)
    if v.shape[0] >= 2:
        return v.mean(axis=1), "seeds"
    return v.reshape(-1), "episodes"


def seed_interval(values: Any) -> tuple[float, float, float, str]:
    """(mean, low, high, over): the 95 % t interval of :func:`interval_samples`."""
    from tscobs.stats.intervals import t_interval

    samples, over = interval_samples(values)
    mean, low, high = t_interval(samples.reshape(-1, 1))
    return float(mean[0]), float(low[0]), float(high[0]), over


def greedy_episode(env: Any, learner: Any, seed: int, metric: str = METRIC) -> float:
    """One greedy episode on env seed ``seed``: its ``metric`` at the end.

    ``return`` is the sum of every agent's rewards; any other metric is the env's.
    """
    from tscobs.train.nets import pad

    obs = pad(env.reset(seed), learner.width)
    total = 0.0
    while True:
        step = env.step([int(a) for a in learner.greedy(obs)])
        total += float(np.sum(step.rewards))
        obs = pad(step.obs, learner.width)
        if step.done:
            break
    value = total if metric == "return" else step.metrics.get(metric)
    if value is None or not math.isfinite(float(value)):
        raise RunError(f"the env reported no {metric} at an episode's end")
    return float(value)


def load_agent(
    algo: str, settings: Any, episodes: int, directory: Path, env: Any
) -> Any:
    """The trained learner of one seed's folder, for ``env``, ready to act greedily.

    From its ``model.pt`` where the run finished, else from its ``checkpoint.pt`` (a
    rung of successive halving or a confirmation stops short of its planned
    episodes); either gives the same greedy actions. ``episodes``: the run's
    planned length (its schedule; greedy actions do not use it).

    Raises:
        RunError: neither file can be read, or its networks do not fit ``env``.
    """
    import torch

    from tscobs.train.runner import ALGORITHMS

    model = directory / "model.pt"
    path = model if model.is_file() else directory / "checkpoint.pt"
    try:
        saved = torch.load(path, weights_only=False)
    except Exception as error:
        raise RunError(
            f"cannot read {str(path)!r} ({type(error).__name__}): no trained agent "
            "to evaluate there"
        ) from None
    if path == model and list(env.n_inputs) != list(saved["n_inputs"]):
        raise RunError(
            f"{str(directory)!r}: its model's inputs do not fit the problem's env"
        )
    # Greedy actions of loaded networks draw no random number: any generators do.
    learner = ALGORITHMS[algo][0](
        env.n_inputs,
        env.n_actions,
        settings,
        int(episodes),
        np.random.default_rng(0),
        torch.Generator(),
    )
    try:
        if path == model:
            learner.load_policy(saved["networks"])
        else:
            learner.load(saved["learner"])
    except (KeyError, RuntimeError, ValueError):
        raise RunError(
            f"{str(path)!r} holds no agent that fits the problem's env"
        ) from None
    return learner
