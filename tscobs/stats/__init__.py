"""The statistics: pure functions over arrays, knowing nothing of the rest of tscobs.

- :mod:`~tscobs.stats.tails`: a sample's right tail, its mean and influence values;
- :mod:`~tscobs.stats.comparisons`: the tests that compare two masks' tails (paired,
  paired bootstrap, Welch, Mann-Whitney, permutation);
- :mod:`~tscobs.stats.corrections`: the multiple-comparison corrections;
- :mod:`~tscobs.stats.intervals`: confidence intervals of means and tail means;
- :mod:`~tscobs.stats.sequential`: the group-sequential (racing) design;
- :mod:`~tscobs.stats.power`: how many policies the paired test needs.

The names of :mod:`~tscobs.stats.comparisons` (which re-exports the tail primitives,
intervals and corrections) are this package's, so ``from tscobs.stats import welch``
works as it did when the statistics were one module.
"""

from __future__ import annotations

from tscobs.stats.comparisons import (
    CORRECTIONS,
    DEFAULT_TEST,
    EXACT_UNDER_CUTTING,
    MIN_PAIRED_TAIL,
    PAIRED_TESTS,
    TESTS,
    Alternative,
    ComparisonOptions,
    StatsError,
    TailComparison,
    TestResult,
    adjust,
    bootstrap_ci,
    check_correction,
    check_test,
    check_test_budget,
    compare_tails,
    mann_whitney,
    paired_bootstrap,
    paired_tail_test,
    permutation_test,
    right_tail,
    t_interval,
    tail_influence,
    tail_mean,
    tail_mean_ci,
    tail_size,
    welch,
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
