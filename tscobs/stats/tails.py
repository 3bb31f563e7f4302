"""The right tail of a sample: its size, its values, its mean and their influence.

The method judges a mask by the best ``tail`` fraction of its random policies' mean
returns; these are the primitives every test and interval takes tails with.
"""

from __future__ import annotations

import math

import numpy as np

from tscobs.errors import StatsError

__all__ = ["right_tail", "tail_influence", "tail_mean", "tail_means", "tail_size"]


def tail_size(n: int, tail: float) -> int:
    """How many of ``n`` values form the right tail: ceil(tail * n), at least 1.

    Raises:
        StatsError: ``tail`` outside (0, 1] or ``n`` < 1.
    """
    if not 0.0 < tail <= 1.0:
        raise StatsError(f"tail must be in (0, 1], got {tail}")
    if n < 1:
        raise StatsError(f"need at least one value to take a tail of, got {n}")
    # The small slack keeps 0.15 * 1000 (= 150.00000000000003) at 150.
    return max(1, math.ceil(tail * n - 1e-9))


def right_tail(values: np.ndarray, tail: float) -> np.ndarray:
    """The largest ``tail_size(len(values), tail)`` values, in descending order.

    Args:
        values: (n,) values, e.g. per-policy mean returns.
        tail: the fraction kept, in (0, 1].
    """
    x = np.asarray(values, dtype=np.float64).reshape(-1)
    k = tail_size(len(x), tail)
    return np.sort(x)[::-1][:k]


def tail_mean(values: np.ndarray, tail: float) -> float:
    """The mean of :func:`right_tail`."""
    return float(np.mean(right_tail(values, tail)))


def tail_means(x: np.ndarray, k: int, axis: int = -1) -> np.ndarray:
    """Mean of the k largest entries along ``axis``."""
    x = np.moveaxis(np.asarray(x, dtype=np.float64), axis, -1)
    if k == x.shape[-1]:
        return np.asarray(x.mean(axis=-1))
    top = -np.partition(-x, k - 1, axis=-1)[..., :k]
    return np.asarray(top.mean(axis=-1))


def tail_influence(values: np.ndarray, tail: float) -> np.ndarray:
    """Each value's influence value for the upper-tail mean.

    With q the k-th largest of the n values (k = :func:`tail_size`), value i gets
    ``q + max(x_i - q, 0) * n / k``. Their mean is exactly the tail mean, and their
    spread is that of the tail mean's influence function (the upper superquantile's),
    so a t-statistic over them is the delta-method test of the tail mean.
    """
    x = np.asarray(values, dtype=np.float64).reshape(-1)
    n = len(x)
    k = tail_size(n, tail)
    q = float(-np.partition(-x, k - 1)[k - 1])
    return np.asarray(q + np.maximum(x - q, 0.0) * (n / k))
