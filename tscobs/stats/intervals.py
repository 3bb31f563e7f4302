"""Confidence intervals: of a tail mean (bootstrap), and of curves over runs (t).

:func:`tail_mean_ci` gives the interval beside a mask's tail mean; :func:`t_interval`
the band of a learning curve over seeds.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

from tscobs.errors import StatsError
from tscobs.stats.tails import tail_means, tail_size

__all__ = ["t_interval", "tail_mean_ci"]


def t_interval(
    samples: np.ndarray, confidence: float = 0.95
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean and Student-t confidence interval of each column (e.g. seeds x episodes).

    Args:
        samples: (n_runs x n_points); NaN entries (a run without that point) are
            left out of their column.
        confidence: the interval's coverage, in (0, 1).

    Returns:
        (mean, low, high), each (n_points,). A column with fewer than two values
        has a NaN interval.
    """
    if not 0.0 < confidence < 1.0:
        raise StatsError(f"confidence must be in (0, 1), got {confidence}")
    x = np.asarray(samples, dtype=np.float64)
    if x.ndim != 2:
        raise StatsError(f"samples must be 2-d (runs x points), got shape {x.shape}")
    n = np.sum(~np.isnan(x), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n > 0, np.nansum(x, axis=0) / np.maximum(n, 1), np.nan)
        dev = np.where(np.isnan(x), 0.0, x - mean)
        var = np.sum(dev**2, axis=0) / (n - 1)
        df = np.maximum(n - 1, 1)
        half = sps.t.ppf(0.5 + confidence / 2.0, df) * np.sqrt(var / n)
    half = np.where(n >= 2, half, np.nan)
    return mean, mean - half, mean + half


def tail_mean_ci(
    means: np.ndarray,
    tail: float,
    *,
    confidence: float = 0.95,
    n_resamples: int = 2_000,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile bootstrap interval of one sample's tail mean (SciPy's bootstrap).

    Args:
        means: (n_policies,) per-policy mean returns.
        tail: the tail fraction, in (0, 1].
        confidence: the interval's level, in (0, 1).
        n_resamples: bootstrap resamples.
        seed: seed of the resampling.
    """
    if not 0.0 < confidence < 1.0:
        raise StatsError(f"confidence must be in (0, 1), got {confidence}")
    x = np.asarray(means, dtype=np.float64).reshape(-1)
    k = tail_size(len(x), tail)
    if np.ptp(x) == 0.0:
        return float(x[0]), float(x[0])

    def statistic(u: np.ndarray, axis: int = -1) -> np.ndarray:
        return tail_means(u, k, axis)

    result = sps.bootstrap(
        (x,),
        statistic,
        vectorized=True,
        n_resamples=n_resamples,
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)
