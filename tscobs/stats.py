"""Right tails and their comparison: small pure functions over arrays.

The method judges a mask by the *right tail* of its policies' mean returns: the best
``tail`` fraction of the random policies, which stands for what a trained agent could
reach. Two masks are compared on their tails with

* ``welch``: Welch's unequal-variance t-test on the two tails (the paper's choice);
* ``mannwhitney``: the Mann-Whitney U test on the two tails;
* ``permutation``: a permutation test of the difference of tail means that permutes the
  *full* samples of per-policy means between the masks and recomputes both tails each
  time. Tails are order statistics, not independent draws, so the t-test's p-value is
  only approximate; the permutation test is exact under exchangeability of the
  policies' means between the masks.

Alternatives follow SciPy: ``greater`` (the default) tests whether the first sample's
tail is greater than the second's.

All three tests, and the bootstrap interval, treat the two samples as independent.
Under common random numbers they are not: policy k has the same weights for the shared
groups under both masks, so the samples are positively correlated. That makes the
tests conservative (a real difference is harder to call significant, a false one no
easier), which is the safe side for a search that must justify every move.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import stats as sps

from tscobs.errors import TscobsError, UnknownNameError, unknown

__all__ = [
    "TESTS",
    "Alternative",
    "TailComparison",
    "TestResult",
    "bootstrap_ci",
    "check_test",
    "compare_tails",
    "mann_whitney",
    "permutation_test",
    "right_tail",
    "t_interval",
    "tail_mean",
    "tail_mean_ci",
    "tail_size",
    "welch",
]

Alternative = Literal["greater", "less", "two-sided"]
_ALTERNATIVES = ("greater", "less", "two-sided")
TESTS = ("welch", "mannwhitney", "permutation")
"""The names of the tail tests."""


class StatsError(TscobsError, ValueError):
    """A statistical comparison that cannot be made with the data given."""


@dataclass(frozen=True)
class TestResult:
    """A test's statistic and p-value (``df`` for the t-test, else ``None``)."""

    statistic: float
    p_value: float
    df: float | None = None


@dataclass(frozen=True)
class TailComparison:
    """The comparison of two samples' right tails.

    Attributes:
        test: the test used.
        alternative: the alternative hypothesis (about the first sample).
        statistic: the test statistic.
        p_value: the p-value.
        difference: tail mean of the first minus tail mean of the second.
        ci_low: lower end of the bootstrap confidence interval of ``difference``.
        ci_high: upper end of that interval.
        confidence: the interval's confidence level.
        n_tail: the tail sizes (first, second).
    """

    test: str
    alternative: str
    statistic: float
    p_value: float
    difference: float
    ci_low: float
    ci_high: float
    confidence: float
    n_tail: tuple[int, int]


def check_test(test: str) -> None:
    """Raise an UnknownNameError unless ``test`` is in :data:`TESTS`."""
    if test not in TESTS:
        raise UnknownNameError(unknown("test", test, TESTS))


def _check_alternative(alternative: str) -> None:
    if alternative not in _ALTERNATIVES:
        raise UnknownNameError(unknown("alternative", alternative, _ALTERNATIVES))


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


def _row_tail_means(x: np.ndarray, k: int) -> np.ndarray:
    """Mean of the k largest entries of each row: (m x n) -> (m,)."""
    if k == x.shape[1]:
        return np.asarray(x.mean(axis=1))
    top = -np.partition(-x, k - 1, axis=1)[:, :k]
    return np.asarray(top.mean(axis=1))


def _p_from_sides(greater: float, less: float, alternative: str) -> float:
    if alternative == "greater":
        return greater
    if alternative == "less":
        return less
    return min(1.0, 2.0 * min(greater, less))


def welch(
    a: np.ndarray, b: np.ndarray, alternative: Alternative = "greater"
) -> TestResult:
    """Welch's t-test of mean(a) against mean(b).

    Args:
        a: (n_a,) first sample, e.g. a right tail; at least 2 values.
        b: (n_b,) second sample; at least 2 values.
        alternative: ``greater`` tests mean(a) > mean(b).

    Returns:
        t, its p-value and the Welch-Satterthwaite degrees of freedom. When both
        samples have zero variance the t statistic is infinite (or 0 for equal means)
        and the p-value is 0 or 1 by the sign of the difference (SciPy gives NaN).
    """
    _check_alternative(alternative)
    x = np.asarray(a, dtype=np.float64).reshape(-1)
    y = np.asarray(b, dtype=np.float64).reshape(-1)
    if len(x) < 2 or len(y) < 2:
        raise StatsError(
            f"the Welch test needs at least 2 values in each tail, got {len(x)} and "
            f"{len(y)}; raise the number of policies or the tail fraction"
        )
    va, vb = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    diff = float(x.mean() - y.mean())
    se2 = va + vb
    if se2 == 0.0:
        if diff == 0.0:
            return TestResult(0.0, 1.0, math.nan)
        up = 0.0 if diff > 0 else 1.0
        return TestResult(
            math.copysign(math.inf, diff),
            _p_from_sides(up, 1 - up, alternative),
            math.nan,
        )
    t = diff / math.sqrt(se2)
    df = se2**2 / (va**2 / (len(x) - 1) + vb**2 / (len(y) - 1))
    greater = float(sps.t.sf(t, df))
    less = float(sps.t.cdf(t, df))
    if alternative == "two-sided":
        return TestResult(t, float(2.0 * sps.t.sf(abs(t), df)), df)
    return TestResult(t, _p_from_sides(greater, less, alternative), df)


def mann_whitney(
    a: np.ndarray, b: np.ndarray, alternative: Alternative = "greater"
) -> TestResult:
    """The Mann-Whitney U test (SciPy's, exact or asymptotic as it chooses).

    Returns:
        U of ``a`` (the number of pairs with a > b, ties counting one half) and the
        p-value. Two samples of one and the same value give p = 1.
    """
    _check_alternative(alternative)
    x = np.asarray(a, dtype=np.float64).reshape(-1)
    y = np.asarray(b, dtype=np.float64).reshape(-1)
    if len(x) < 1 or len(y) < 1:
        raise StatsError("the Mann-Whitney test needs at least one value in each tail")
    u = float(np.sum(x[:, None] > y[None, :]) + 0.5 * np.sum(x[:, None] == y[None, :]))
    if np.all(np.concatenate([x, y]) == x[0]):
        return TestResult(u, 1.0)
    result = sps.mannwhitneyu(x, y, alternative=alternative)
    return TestResult(u, float(result.pvalue))


def permutation_test(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    alternative: Alternative = "greater",
    n_resamples: int = 10_000,
    seed: int = 0,
) -> TestResult:
    """Permutation test of tail_mean(a) - tail_mean(b).

    The pooled per-policy means are split at random into samples of the original sizes
    and both tail means recomputed; the one-sided p-value is the share of splits whose
    difference is at least as extreme as the observed one, the two-sided one twice the
    smaller one-sided p-value (as in SciPy). When there are no more distinct splits
    than ``n_resamples`` they are all enumerated (an exact test); otherwise the Monte
    Carlo p-value is ``(1 + hits) / (1 + n_resamples)``.

    Args:
        a_means: (n_a,) per-policy mean returns under the first mask (the full sample,
            not its tail).
        b_means: (n_b,) the same under the second mask.
        tail: the tail fraction, in (0, 1].
        alternative: ``greater`` tests tail_mean(a) > tail_mean(b).
        n_resamples: Monte Carlo splits (and the exact-enumeration threshold).
        seed: seed of the Monte Carlo splits.
    """
    _check_alternative(alternative)
    x = np.asarray(a_means, dtype=np.float64).reshape(-1)
    y = np.asarray(b_means, dtype=np.float64).reshape(-1)
    ka, kb = tail_size(len(x), tail), tail_size(len(y), tail)
    observed = float(_row_tail_means(x[None], ka)[0] - _row_tail_means(y[None], kb)[0])
    pooled = np.concatenate([x, y])
    n, na = len(pooled), len(x)
    # Float sums of the same values in another order differ in the last bits.
    slack = 1e-9 * max(1.0, abs(observed))

    def count(diffs: np.ndarray) -> tuple[int, int]:
        return (
            int(np.sum(diffs >= observed - slack)),
            int(np.sum(diffs <= observed + slack)),
        )

    hits = np.zeros(2, dtype=np.int64)
    if math.comb(n, na) <= n_resamples:
        combos = np.array(list(itertools.combinations(range(n), na)), dtype=np.intp)
        in_a = np.zeros((len(combos), n), dtype=bool)
        in_a[np.arange(len(combos))[:, None], combos] = True
        values = np.broadcast_to(pooled, in_a.shape)
        sa = values[in_a].reshape(len(combos), na)
        sb = values[~in_a].reshape(len(combos), n - na)
        hits += count(_row_tail_means(sa, ka) - _row_tail_means(sb, kb))
        total, extra = len(combos), 0
    else:
        generator = np.random.default_rng(seed)
        chunk = max(1, min(n_resamples, 2_000_000 // max(n, 1)))
        done = 0
        while done < n_resamples:
            m = min(chunk, n_resamples - done)
            shuffled = generator.permuted(np.broadcast_to(pooled, (m, n)), axis=1)
            diffs = _row_tail_means(shuffled[:, :na], ka) - _row_tail_means(
                shuffled[:, na:], kb
            )
            hits += count(diffs)
            done += m
        total, extra = n_resamples, 1
    greater, less = ((int(h) + extra) / (total + extra) for h in hits)
    # Two-sided as in SciPy: twice the smaller one-sided p-value (the null
    # distribution of a tail-mean difference need not be symmetric).
    p = _p_from_sides(greater, less, alternative)
    return TestResult(observed, float(p))


def bootstrap_ci(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    confidence: float = 0.95,
    n_resamples: int = 2_000,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile bootstrap interval of tail_mean(a) - tail_mean(b).

    Each sample of per-policy means is resampled with replacement, its tail retaken, and
    the difference recorded; the interval spans the central ``confidence`` share.

    Args:
        a_means: (n_a,) per-policy mean returns under the first mask.
        b_means: (n_b,) the same under the second mask.
        tail: the tail fraction, in (0, 1].
        confidence: the interval's level, in (0, 1).
        n_resamples: bootstrap resamples.
        seed: seed of the resampling.
    """
    if not 0.0 < confidence < 1.0:
        raise StatsError(f"confidence must be in (0, 1), got {confidence}")
    x = np.asarray(a_means, dtype=np.float64).reshape(-1)
    y = np.asarray(b_means, dtype=np.float64).reshape(-1)
    ka, kb = tail_size(len(x), tail), tail_size(len(y), tail)
    generator = np.random.default_rng(seed)
    diffs = np.empty(n_resamples)
    chunk = max(1, 2_000_000 // max(len(x) + len(y), 1))
    for start in range(0, n_resamples, chunk):
        m = min(chunk, n_resamples - start)
        ra = x[generator.integers(0, len(x), size=(m, len(x)))]
        rb = y[generator.integers(0, len(y), size=(m, len(y)))]
        diffs[start : start + m] = _row_tail_means(ra, ka) - _row_tail_means(rb, kb)
    half = (1.0 - confidence) / 2.0
    low, high = np.quantile(diffs, [half, 1.0 - half])
    return float(low), float(high)


def compare_tails(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float = 0.15,
    *,
    test: str = "welch",
    alternative: Alternative = "greater",
    confidence: float = 0.95,
    n_resamples: int = 10_000,
    n_bootstrap: int = 2_000,
    seed: int = 0,
) -> TailComparison:
    """Compare the right tails of two samples of per-policy mean returns.

    Args:
        a_means: (n_a,) per-policy means under the first mask.
        b_means: (n_b,) per-policy means under the second mask.
        tail: the tail fraction, in (0, 1].
        test: ``welch``, ``mannwhitney`` or ``permutation``.
        alternative: about the first sample's tail; ``greater`` by default.
        confidence: level of the bootstrap interval of the tail-mean difference.
        n_resamples: permutation-test resamples.
        n_bootstrap: bootstrap resamples; 0 skips the interval (NaN bounds).
        seed: seed of the permutation test and the bootstrap.
    """
    check_test(test)
    _check_alternative(alternative)
    ta, tb = right_tail(a_means, tail), right_tail(b_means, tail)
    if test == "welch":
        result = welch(ta, tb, alternative)
    elif test == "mannwhitney":
        result = mann_whitney(ta, tb, alternative)
    else:
        result = permutation_test(
            a_means,
            b_means,
            tail,
            alternative=alternative,
            n_resamples=n_resamples,
            seed=seed,
        )
    if n_bootstrap > 0:
        low, high = bootstrap_ci(
            a_means,
            b_means,
            tail,
            confidence=confidence,
            n_resamples=n_bootstrap,
            seed=seed,
        )
    else:
        low = high = math.nan
    return TailComparison(
        test=test,
        alternative=alternative,
        statistic=result.statistic,
        p_value=result.p_value,
        difference=float(ta.mean() - tb.mean()),
        ci_low=low,
        ci_high=high,
        confidence=confidence,
        n_tail=(len(ta), len(tb)),
    )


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
        raise TscobsError(f"confidence must be in (0, 1), got {confidence}")
    x = np.asarray(samples, dtype=np.float64)
    if x.ndim != 2:
        raise TscobsError(f"samples must be 2-d (runs x points), got shape {x.shape}")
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
    """Percentile bootstrap interval of one sample's tail mean.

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
    generator = np.random.default_rng(seed)
    values = np.empty(n_resamples)
    chunk = max(1, 2_000_000 // max(len(x), 1))
    for start in range(0, n_resamples, chunk):
        m = min(chunk, n_resamples - start)
        values[start : start + m] = _row_tail_means(
            x[generator.integers(0, len(x), size=(m, len(x)))], k
        )
    half = (1.0 - confidence) / 2.0
    low, high = np.quantile(values, [half, 1.0 - half])
    return float(low), float(high)
