"""Right tails and their comparison: small pure functions over arrays.

The method judges a mask by the *right tail* of its policies' mean returns: the best
``tail`` fraction of the random policies, which stands for what a trained agent could
reach. Two masks are compared on their tails with one of :data:`TESTS`:

* ``paired`` (the default): a paired t-test of the tail-mean difference over the
  policy indices that both masks share. Each policy gets the influence value of the
  upper-tail mean, ``psi_i = q + max(x_i - q, 0) * n / k`` (q the k-th largest of
  the n per-policy means), whose mean is exactly the tail mean; the test is a
  one-sample t-test on ``psi_i(A) - psi_i(B)`` with ``k - 1`` degrees of freedom
  (only the policies in a tail carry the variance). It uses the pairing that common
  random numbers create, and it is calibrated (docs/statistics.md has the
  derivation and the simulations);
* ``paired-bootstrap``: a paired bootstrap of the tail-mean difference (policy
  indices resampled jointly, SciPy's BCa interval, p-value from the shifted
  bootstrap distribution);
* ``welch``: Welch's t-test on the two tails (the paper's choice, kept for
  reproducing it). Tails are order statistics, not independent draws, so it is
  liberal: 6-17 % false positives at alpha 0.05 (docs/statistics.md);
* ``mannwhitney``: the Mann-Whitney U test on the two tails (also liberal);
* ``permutation``: a permutation test of the difference of tail means that permutes
  the *full* samples between the masks and recomputes both tails each time (SciPy's
  ``permutation_test``); exact under exchangeability, but it ignores the pairing.

The unpaired tests treat the two samples as independent. Under common random numbers
they are not (policy k has the same weights for the shared groups under both masks),
and that does not make them safe: the pairing hides real differences from them, while
Welch's and Mann-Whitney's own liberality stays (Welch still over-rejects at a
per-policy correlation of 0.5).

Alternatives follow SciPy: ``greater`` (the default) tests whether the first sample's
tail is greater than the second's. :func:`adjust` corrects the p-values of the
comparisons one search step makes (Holm's step-down by default).

The tail primitives live in :mod:`tscobs.stats.tails`, the intervals in
:mod:`tscobs.stats.intervals` and the corrections in :mod:`tscobs.stats.corrections`;
all are re-exported here.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from scipy import stats as sps

from tscobs.errors import StatsError, UnknownNameError, unknown
from tscobs.legacy import OldForm
from tscobs.stats.corrections import CORRECTIONS, adjust, check_correction
from tscobs.stats.intervals import t_interval, tail_mean_ci
from tscobs.stats.tails import (
    right_tail,
    tail_influence,
    tail_mean,
    tail_means,
    tail_size,
)

__all__ = [
    "CORRECTIONS",
    "DEFAULT_TEST",
    "EXACT_UNDER_CUTTING",
    "MIN_PAIRED_TAIL",
    "PAIRED_TESTS",
    "TESTS",
    "Alternative",
    "ComparisonOptions",
    "StatsError",
    "TailComparison",
    "TestResult",
    "adjust",
    "bootstrap_ci",
    "check_correction",
    "check_test",
    "check_test_budget",
    "compare_tails",
    "mann_whitney",
    "paired_bootstrap",
    "paired_tail_test",
    "permutation_test",
    "right_tail",
    "t_interval",
    "tail_influence",
    "tail_mean",
    "tail_mean_ci",
    "tail_size",
    "welch",
]

Alternative = Literal["greater", "less", "two-sided"]
_ALTERNATIVES = ("greater", "less", "two-sided")
TESTS = ("paired", "paired-bootstrap", "welch", "mannwhitney", "permutation")
"""The names of the tail tests."""
DEFAULT_TEST = "paired"
"""The test used unless another is asked for."""
PAIRED_TESTS = ("paired", "paired-bootstrap")
"""The tests that pair policies by index (both masks need the same policies)."""
EXACT_UNDER_CUTTING = ("paired", "welch", "mannwhitney")
"""The tests whose result depends on the tails alone (for the paired test: on the
influence values, q for every policy outside the tail), so that episodes cut below
the tail (tscobs.engine.evaluator) change nothing. The permutation test and the paired
bootstrap look at every policy's value and need uncut episodes."""

MIN_PAIRED_TAIL = 5
"""The fewest policies a tail may hold for the paired tests."""


@dataclass(frozen=True)
class TestResult:
    """A test's statistic and p-value (``df`` for the t-tests, else ``None``)."""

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
        ci_low: lower end of the confidence interval of ``difference`` (the paired
            t-interval for ``paired``, a bootstrap interval otherwise).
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


@dataclass(frozen=True)
class ComparisonOptions:
    """How :func:`compare_tails` computes its interval and its resampling tests.

    Attributes:
        confidence: level of the interval of the tail-mean difference, in (0, 1).
        n_resamples: the permutation test's resamples.
        n_bootstrap: bootstrap resamples (the unpaired tests' interval and the
            paired bootstrap, which takes at least 1,000); 0 skips the unpaired
            tests' interval (NaN bounds).
        seed: seed of the permutation test and the bootstrap.

    Raises:
        StatsError: a confidence outside (0, 1).
    """

    confidence: float = 0.95
    n_resamples: int = 10_000
    n_bootstrap: int = 2_000
    seed: int = 0

    def __post_init__(self) -> None:
        if not 0.0 < self.confidence < 1.0:
            raise StatsError(f"confidence must be in (0, 1), got {self.confidence}")


def check_test(test: str) -> None:
    """Raise an UnknownNameError unless ``test`` is in :data:`TESTS`."""
    if test not in TESTS:
        raise UnknownNameError(unknown("test", test, TESTS))


def _check_alternative(alternative: str) -> None:
    if alternative not in _ALTERNATIVES:
        raise UnknownNameError(unknown("alternative", alternative, _ALTERNATIVES))


def check_test_budget(n_policies: int, tail: float, test: str) -> None:
    """Raise a :class:`StatsError` when ``test`` cannot judge tails of this size.

    The paired tests need :data:`MIN_PAIRED_TAIL` policies in the tail, the Welch
    test 2; the message says how many policies (or what tail) would do.
    """
    need = MIN_PAIRED_TAIL if test in PAIRED_TESTS else 2 if test == "welch" else 1
    k = tail_size(int(n_policies), float(tail))
    if k >= need:
        return
    policies = math.ceil((need - 1e-9) / float(tail))
    fraction = math.ceil(100 * need / int(n_policies)) / 100
    hint = f"use at least {policies} policies" + (
        f" or a tail of at least {fraction:.2g}" if fraction <= 1 else ""
    )
    raise StatsError(
        f"the {test} test needs at least {need} policies in each tail; "
        f"{n_policies} policies with tail {tail} give {k}: {hint}"
    )


def _tail_difference(ka: int, kb: int) -> Any:
    """The vectorised statistic tail_mean(u) - tail_mean(v) for SciPy's resamplers."""

    def statistic(u: np.ndarray, v: np.ndarray, axis: int = -1) -> np.ndarray:
        return tail_means(u, ka, axis) - tail_means(v, kb, axis)

    return statistic


def _paired(a: np.ndarray, b: np.ndarray, test: str) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(a, dtype=np.float64).reshape(-1)
    y = np.asarray(b, dtype=np.float64).reshape(-1)
    if len(x) != len(y):
        raise StatsError(
            f"the {test} test pairs policies by index, so both masks need the same "
            f"policies; got {len(x)} and {len(y)} (evaluate both with the same "
            "--policies, or use --test permutation)"
        )
    return x, y


def _p_from_sides(greater: float, less: float, alternative: str) -> float:
    if alternative == "greater":
        return greater
    if alternative == "less":
        return less
    return min(1.0, 2.0 * min(greater, less))


def paired_tail_test(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    alternative: Alternative = "greater",
    confidence: float = 0.95,
) -> tuple[TestResult, tuple[float, float]]:
    """The paired influence-value t-test of tail_mean(a) - tail_mean(b).

    Args:
        a_means: (n,) per-policy mean returns under the first mask, in policy order.
        b_means: (n,) the same policies' means under the second mask.
        tail: the tail fraction, in (0, 1].
        alternative: ``greater`` tests tail_mean(a) > tail_mean(b).
        confidence: level of the two-sided t-interval of the difference.

    Returns:
        (t, p-value, df = k - 1) and the t-interval of the difference. Identical
        influence values (no difference at all) give t = 0, p = 1 and a zero-width
        interval.
    """
    _check_alternative(alternative)
    x, y = _paired(a_means, b_means, "paired")
    n = len(x)
    k = tail_size(n, tail)
    if k < 2:
        raise StatsError(
            f"the paired test needs at least 2 policies in the tail, got {k}"
        )
    d = tail_influence(x, tail) - tail_influence(y, tail)
    diff = float(d.mean())
    df = float(k - 1)
    se = float(d.std(ddof=1)) / math.sqrt(n)
    if se == 0.0:
        if diff == 0.0:
            return TestResult(0.0, 1.0, df), (0.0, 0.0)
        up = 0.0 if diff > 0 else 1.0
        p = _p_from_sides(up, 1.0 - up, alternative)
        return TestResult(math.copysign(math.inf, diff), p, df), (diff, diff)
    t = diff / se
    p = _p_from_sides(float(sps.t.sf(t, df)), float(sps.t.cdf(t, df)), alternative)
    half = float(sps.t.ppf(0.5 + confidence / 2.0, df)) * se
    return TestResult(t, p, df), (diff - half, diff + half)


def paired_bootstrap(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    alternative: Alternative = "greater",
    options: ComparisonOptions | None = None,
    **old: Any,
) -> tuple[TestResult, tuple[float, float]]:
    """A paired bootstrap of tail_mean(a) - tail_mean(b) (SciPy's, BCa interval).

    Policy indices are resampled jointly. The p-value is the share of bootstrap
    differences, shifted to a null mean, at least as extreme as the observed one:
    ``(1 + #{d* - d >= d}) / (1 + B)`` for ``greater``.

    Args:
        a_means: (n,) per-policy mean returns under the first mask, in policy order.
        b_means: (n,) the same policies' means under the second mask.
        tail: the tail fraction, in (0, 1].
        alternative: ``greater`` tests tail_mean(a) > tail_mean(b).
        options: the interval's level (``confidence``), the resamples
            (``n_bootstrap``) and their ``seed``.
        **old: the old form's ``confidence``, ``n_resamples`` (now ``n_bootstrap``)
            and ``seed``, which work for one more release, with a
            DeprecationWarning.

    Returns:
        (the observed difference, p-value) and the BCa interval.
    """
    _check_alternative(alternative)
    how = _options(
        "paired_bootstrap",
        options,
        old,
        ("confidence", "n_resamples", "seed"),
        {"n_resamples": "n_bootstrap"},
    )
    x, y = _paired(a_means, b_means, "paired-bootstrap")
    k = tail_size(len(x), tail)

    statistic = _tail_difference(k, k)
    observed = float(statistic(x, y))
    if np.ptp(x - y) == 0.0:
        # x = y + c: every resample's difference is c.
        up = 1.0 if observed == 0.0 else 0.0 if observed > 0 else 1.0
        down = 1.0 if observed == 0.0 else 1.0 - up
        p = _p_from_sides(up, down, alternative)
        return TestResult(observed, p), (observed, observed)
    result = sps.bootstrap(
        (x, y),
        statistic,
        paired=True,
        vectorized=True,
        n_resamples=how.n_bootstrap,
        confidence_level=how.confidence,
        method="BCa",
        rng=np.random.default_rng(how.seed),
    )
    null = np.asarray(result.bootstrap_distribution) - observed
    slack = 1e-9 * max(1.0, abs(observed))
    greater = (1 + int(np.sum(null >= observed - slack))) / (1 + len(null))
    less = (1 + int(np.sum(null <= observed + slack))) / (1 + len(null))
    low, high = result.confidence_interval
    return TestResult(observed, _p_from_sides(greater, less, alternative)), (
        float(low),
        float(high),
    )


def _options(
    function: str,
    options: ComparisonOptions | None,
    old: dict[str, Any],
    known: tuple[str, ...],
    renamed: dict[str, str] | None = None,
) -> ComparisonOptions:
    """A function's options: as given, else from its old keywords (deprecated)."""
    new = {"options": f"{function}(a, b, tail, ..., options=ComparisonOptions(...))"}
    form = OldForm(function, {"options": known}, new)
    given = form.read((), old, {"options": options}, stacklevel=4)["options"]
    if options is not None:
        return options
    names = renamed or {}
    return ComparisonOptions(**{names.get(k, k): v for k, v in given.items()})


def welch(
    a: np.ndarray, b: np.ndarray, alternative: Alternative = "greater"
) -> TestResult:
    """Welch's t-test of mean(a) against mean(b) (SciPy's ``ttest_ind``).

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
    if x.var() == 0.0 and y.var() == 0.0:
        diff = float(x.mean() - y.mean())
        if diff == 0.0:
            return TestResult(0.0, 1.0, math.nan)
        up = 0.0 if diff > 0 else 1.0
        return TestResult(
            math.copysign(math.inf, diff),
            _p_from_sides(up, 1 - up, alternative),
            math.nan,
        )
    result = sps.ttest_ind(x, y, equal_var=False, alternative=alternative)
    return TestResult(float(result.statistic), float(result.pvalue), float(result.df))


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
    if np.all(np.concatenate([x, y]) == x[0]):
        return TestResult(0.5 * len(x) * len(y), 1.0)
    result = sps.mannwhitneyu(x, y, alternative=alternative)
    return TestResult(float(result.statistic), float(result.pvalue))


def permutation_test(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    alternative: Alternative = "greater",
    n_resamples: int = 10_000,
    seed: int = 0,
) -> TestResult:
    """Pooled permutation test of tail_mean(a) - tail_mean(b) (SciPy's).

    The pooled per-policy means are split at random into samples of the original sizes
    and both tail means recomputed. SciPy enumerates every split when there are no
    more than ``n_resamples`` (an exact test), and otherwise gives the Monte Carlo
    p-value ``(1 + hits) / (1 + n_resamples)``; two-sided is twice the smaller
    one-sided p-value.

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

    result = sps.permutation_test(
        (x, y),
        _tail_difference(ka, kb),
        permutation_type="independent",
        vectorized=True,
        n_resamples=n_resamples,
        alternative=alternative,
        rng=np.random.default_rng(seed),
    )
    return TestResult(float(result.statistic), float(result.pvalue))


def bootstrap_ci(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    *,
    confidence: float = 0.95,
    n_resamples: int = 2_000,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile bootstrap interval of tail_mean(a) - tail_mean(b), unpaired.

    Each sample is resampled on its own (SciPy's ``bootstrap``), its tail retaken,
    and the interval spans the central ``confidence`` share of the differences.
    """
    if not 0.0 < confidence < 1.0:
        raise StatsError(f"confidence must be in (0, 1), got {confidence}")
    x = np.asarray(a_means, dtype=np.float64).reshape(-1)
    y = np.asarray(b_means, dtype=np.float64).reshape(-1)
    ka, kb = tail_size(len(x), tail), tail_size(len(y), tail)
    if np.ptp(x) == 0.0 and np.ptp(y) == 0.0:
        d = float(x[0] - y[0])
        return d, d

    result = sps.bootstrap(
        (x, y),
        _tail_difference(ka, kb),
        vectorized=True,
        n_resamples=n_resamples,
        confidence_level=confidence,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def compare_tails(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float = 0.15,
    *,
    test: str = DEFAULT_TEST,
    alternative: Alternative = "greater",
    options: ComparisonOptions | None = None,
    **old: Any,
) -> TailComparison:
    """Compare the right tails of two samples of per-policy mean returns.

    Args:
        a_means: (n_a,) per-policy means under the first mask, in policy order.
        b_means: (n_b,) per-policy means under the second mask; the paired tests
            need the same policies (n_b = n_a, index k the same policy).
        tail: the tail fraction, in (0, 1].
        test: one of :data:`TESTS` (default ``paired``).
        alternative: about the first sample's tail; ``greater`` by default.
        options: the interval's level, the resamples and their seed
            (:class:`ComparisonOptions`; default: its defaults).
        **old: the old form's ``confidence``, ``n_resamples``, ``n_bootstrap`` and
            ``seed``, which work for one more release, with a DeprecationWarning.
    """
    check_test(test)
    _check_alternative(alternative)
    known = ("confidence", "n_resamples", "n_bootstrap", "seed")
    how = _options("compare_tails", options, old, known)
    ta, tb = right_tail(a_means, tail), right_tail(b_means, tail)
    result, interval = _test(a_means, b_means, tail, test, alternative, how)
    if interval is None:
        interval = (
            bootstrap_ci(
                a_means,
                b_means,
                tail,
                confidence=how.confidence,
                n_resamples=how.n_bootstrap,
                seed=how.seed,
            )
            if how.n_bootstrap > 0
            else (math.nan, math.nan)
        )
    return TailComparison(
        test=test,
        alternative=alternative,
        statistic=result.statistic,
        p_value=result.p_value,
        difference=float(ta.mean() - tb.mean()),
        ci_low=interval[0],
        ci_high=interval[1],
        confidence=how.confidence,
        n_tail=(len(ta), len(tb)),
    )


def _test(
    a_means: np.ndarray,
    b_means: np.ndarray,
    tail: float,
    test: str,
    alternative: Alternative,
    how: ComparisonOptions,
) -> tuple[TestResult, tuple[float, float] | None]:
    """The test's result, and its interval where the test gives one."""
    if test == "paired":
        return paired_tail_test(
            a_means, b_means, tail, alternative=alternative, confidence=how.confidence
        )
    if test == "paired-bootstrap":
        bootstrap = dataclasses.replace(how, n_bootstrap=max(how.n_bootstrap, 1_000))
        return paired_bootstrap(
            a_means, b_means, tail, alternative=alternative, options=bootstrap
        )
    if test in ("welch", "mannwhitney"):
        tails = right_tail(a_means, tail), right_tail(b_means, tail)
        unpaired = welch if test == "welch" else mann_whitney
        return unpaired(*tails, alternative), None
    result = permutation_test(
        a_means,
        b_means,
        tail,
        alternative=alternative,
        n_resamples=how.n_resamples,
        seed=how.seed,
    )
    return result, None
