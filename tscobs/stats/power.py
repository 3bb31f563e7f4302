"""Sizing a budget: how many policies the paired test needs to see an effect.

The paired test (:func:`tscobs.stats.paired_tail_test`) is a t-test over the n
per-policy differences of influence values, ``d_i = psi_i(A) - psi_i(B)``, with
``k - 1`` degrees of freedom (k the tail size). Their standard deviation ``sd``
depends on the tail fraction, the spread of the two masks' returns and how strongly
common random numbers correlate them, but not on n. So with ``sd`` measured on a
pilot (or a store), the power for a tail-mean difference ``effect`` at n policies is
that of a one-sided t-test with noncentrality ``effect * sqrt(n) / sd``::

    power(n) = P(T'(df = k - 1, ncp = effect sqrt(n) / sd) > t_{1 - alpha, k - 1})

:func:`policies_needed` inverts it. ``sd`` from the parts: for influence values of
spread ``sd_a`` and ``sd_b`` correlated at ``rho``,
``sd = sqrt(sd_a^2 + sd_b^2 - 2 rho sd_a sd_b)`` (:func:`difference_sd`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats as sps

from tscobs.errors import StatsError
from tscobs.stats.comparisons import MIN_PAIRED_TAIL
from tscobs.stats.tails import tail_influence, tail_size

__all__ = [
    "PilotSpread",
    "difference_sd",
    "measure",
    "paired_power",
    "policies_needed",
]


def _check(effect: float, sd: float, tail: float, alpha: float) -> None:
    if not (math.isfinite(effect) and effect > 0):
        raise StatsError(f"the effect must be a positive number, got {effect}")
    if not (math.isfinite(sd) and sd >= 0):
        raise StatsError(f"sd must be a number >= 0, got {sd}")
    if not 0.0 < tail <= 1.0:
        raise StatsError(f"tail must be in (0, 1], got {tail}")
    if not 0.0 < alpha < 1.0:
        raise StatsError(f"alpha must be in (0, 1), got {alpha}")


def paired_power(
    n_policies: int, effect: float, sd: float, tail: float = 0.15, alpha: float = 0.05
) -> float:
    """Power of the one-sided paired test with ``n_policies`` policies.

    Args:
        n_policies: policies per mask (the same indices under both masks).
        effect: the true tail-mean difference to detect (> 0, in return units).
        sd: standard deviation of the per-policy influence-value differences.
        tail: the tail fraction.
        alpha: the test's level (one-sided).

    Returns:
        The probability of rejecting; 0 when the tail is too small for the test.
    """
    _check(effect, sd, tail, alpha)
    k = tail_size(int(n_policies), tail)
    if k < MIN_PAIRED_TAIL:
        return 0.0
    if sd == 0.0:
        return 1.0
    df = k - 1
    ncp = effect * math.sqrt(n_policies) / sd
    return float(sps.nct.sf(sps.t.ppf(1.0 - alpha, df), df, ncp))


def policies_needed(
    effect: float,
    sd: float,
    tail: float = 0.15,
    alpha: float = 0.05,
    power: float = 0.8,
    limit: int = 10_000_000,
) -> int:
    """The fewest policies for which :func:`paired_power` reaches ``power``.

    Raises:
        StatsError: bad arguments, or more than ``limit`` policies would be needed.
    """
    _check(effect, sd, tail, alpha)
    if not 0.0 < power < 1.0:
        raise StatsError(f"power must be in (0, 1), got {power}")
    low = max(1, math.ceil(MIN_PAIRED_TAIL / tail - 1e-9))
    if paired_power(low, effect, sd, tail, alpha) >= power:
        return low
    high = low
    while paired_power(high, effect, sd, tail, alpha) < power:
        high *= 2
        if high > limit:
            raise StatsError(
                f"more than {limit:,} policies would be needed for an effect of "
                f"{effect:g} at sd {sd:g}"
            )
    while high - low > 1:  # power rises with n (df and ncp both grow)
        mid = (low + high) // 2
        if paired_power(mid, effect, sd, tail, alpha) >= power:
            high = mid
        else:
            low = mid
    return high


def difference_sd(sd_a: float, sd_b: float, rho: float) -> float:
    """The spread of the influence differences from each mask's spread and rho."""
    if not -1.0 <= rho <= 1.0:
        raise StatsError(f"rho must be in [-1, 1], got {rho}")
    return math.sqrt(max(0.0, sd_a**2 + sd_b**2 - 2.0 * rho * sd_a * sd_b))


class PilotSpread:
    """What a pilot (two masks on the same policies) says about the paired test.

    Attributes:
        n_policies: the pilot's policies.
        tail: the tail fraction.
        difference: the observed tail-mean difference (A - B).
        sd: the spread of the per-policy influence differences.
        sd_a: the spread of A's influence values.
        sd_b: the spread of B's.
        rho: the correlation of the two masks' influence values.
        spearman: the rank correlation of the two masks' per-policy means.
    """

    def __init__(self, a_means: np.ndarray, b_means: np.ndarray, tail: float) -> None:
        x = np.asarray(a_means, dtype=np.float64).reshape(-1)
        y = np.asarray(b_means, dtype=np.float64).reshape(-1)
        if len(x) != len(y) or len(x) < 3:
            raise StatsError(
                "a pilot needs the same policies (at least 3) under both masks, "
                f"got {len(x)} and {len(y)}"
            )
        psi_a, psi_b = tail_influence(x, tail), tail_influence(y, tail)
        self.n_policies = len(x)
        self.tail = tail
        self.difference = float(psi_a.mean() - psi_b.mean())
        self.sd = float(np.std(psi_a - psi_b, ddof=1))
        self.sd_a = float(np.std(psi_a, ddof=1))
        self.sd_b = float(np.std(psi_b, ddof=1))
        both = self.sd_a > 0 and self.sd_b > 0
        self.rho = float(np.corrcoef(psi_a, psi_b)[0, 1]) if both else math.nan
        self.spearman = float(sps.spearmanr(x, y).statistic)


def measure(a_means: np.ndarray, b_means: np.ndarray, tail: float) -> PilotSpread:
    """The :class:`PilotSpread` of two masks' per-policy means (same policies)."""
    return PilotSpread(a_means, b_means, tail)
