"""Summaries of training runs: each metric's first, last and best episodes over seeds.

A run's episode logs (:func:`tscobs.train.logs.load_logs`: one row per seed and
episode) are summarised per metric by :func:`run_summary`, and every logged metric at
once by :func:`curve_summary`; ``tscobs train`` and ``tscobs curves`` print these.
No torch is needed.

Example:
    >>> import pandas as pd
    >>> frame = pd.DataFrame(
    ...     {
    ...         "seed": [0, 0, 1, 1],
    ...         "episode": [1, 2, 1, 2],
    ...         "return": [1.0, 3.0, 2.0, 4.0],
    ...     }
    ... )
    >>> summary = run_summary(frame, "return", last=1)
    >>> summary["first_episode"], summary["last_mean"], summary["best"]
    (1.5, 3.5, 3.5)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pandas as pd

from tscobs.direction import HIGHER_IS_BETTER
from tscobs.stats.intervals import t_interval

__all__ = ["BETTER", "HIGHER_IS_BETTER", "METRICS", "curve_summary", "run_summary"]

METRICS = {
    "return": "return",
    "delay": "average delay (s)",
    "waiting_time": "waiting time per vehicle (s)",
    "trip_time": "average trip time (s)",
    "queue": "average queue (vehicles)",
    "steps": "steps",
    "loss": "loss",
}
"""Episode-log columns the training commands summarise, with their labels."""

# The metrics a mask can be judged by, and their direction: tscobs.direction's.

BETTER: dict[str, Callable[..., Any]] = {
    metric: max if higher else min for metric, higher in HIGHER_IS_BETTER.items()
}
"""How a metric's best episode is chosen (none for steps and loss)."""


def run_summary(frame: pd.DataFrame, metric: str, last: int) -> dict[str, Any]:
    """One run's metric over seeds: episode 1, each seed's last episodes and best.

    Args:
        frame: the run's episode logs, with ``seed``, ``episode`` and ``metric``
            columns (as :func:`tscobs.train.logs.load_logs` returns them).
        metric: the column to summarise.
        last: how many of each seed's last episodes ``last_mean`` averages.

    Returns:
        ``seeds`` and ``episodes`` (the number of episodes every seed has finished);
        ``first_episode``, the mean over seeds of episode 1; ``last_mean``, the mean
        over seeds of each seed's mean over its last ``last`` episodes, with a 95%
        t-interval over seeds (``ci_low``, ``ci_high``); ``best``, the mean over
        seeds of each seed's best episode (the smallest delay, the greatest return;
        NaN for a metric without a best, see :data:`BETTER`).
    """
    table = frame.pivot(index="seed", columns="episode", values=metric)
    n_done = int(frame.groupby("seed")["episode"].max().min())
    final = table.loc[:, max(1, n_done - last + 1) : n_done].mean(axis=1)
    mean, low, high = t_interval(final.to_numpy().reshape(-1, 1))
    pick = BETTER.get(metric)
    best = float(table.agg(pick, axis=1).mean()) if pick is not None else float("nan")
    return {
        "seeds": int(table.shape[0]),
        "episodes": n_done,
        "first_episode": float(table[1].mean()) if 1 in table else float("nan"),
        "last_mean": float(mean[0]),
        "ci_low": float(low[0]),
        "ci_high": float(high[0]),
        "best": best,
    }


def curve_summary(frame: pd.DataFrame, last: int) -> dict[str, dict[str, Any]]:
    """Per logged metric of :data:`METRICS`, the run's summary (:func:`run_summary`).

    A metric the logs lack, or hold only NaN for, is left out.
    """
    return {
        key: run_summary(frame, key, last)
        for key in METRICS
        if key in frame and not frame[key].isna().all()
    }
