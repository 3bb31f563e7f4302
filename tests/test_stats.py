import math
import re

import numpy as np
import pytest
from scipy import stats as sps

from tscobs import stats
from tscobs.errors import TscobsError, UnknownNameError


@pytest.mark.parametrize(
    ("n", "tail", "k"), [(1000, 0.15, 150), (10, 0.15, 2), (3, 0.01, 1), (7, 1.0, 7)]
)
def test_tail_size(n, tail, k):
    assert stats.tail_size(n, tail) == k


@pytest.mark.parametrize("tail", [0.0, -0.1, 1.5])
def test_tail_outside_unit_interval(tail):
    with pytest.raises(TscobsError, match=r"tail must be in \(0, 1\]"):
        stats.tail_size(10, tail)


def test_right_tail_is_the_largest_values_descending():
    values = np.array([5.0, -1.0, 3.0, 9.0, 0.0, 7.0, 2.0, 8.0, 1.0, 4.0])
    np.testing.assert_array_equal(stats.right_tail(values, 0.3), [9.0, 8.0, 7.0])
    assert stats.tail_mean(values, 0.3) == 8.0


def test_welch_hand_computed():
    # means 2.5 and 1.5; variances 5/3 and 1/3; se^2 = 0.5, t = sqrt 2;
    # df = 0.25 / ((5/12)^2/3 + (1/12)^2/3) = 108/26.
    result = stats.welch(np.array([1.0, 2, 3, 4]), np.array([1.0, 1, 2, 2]))
    assert result.statistic == pytest.approx(math.sqrt(2))
    assert result.df == pytest.approx(108 / 26)
    assert result.p_value == pytest.approx(sps.t.sf(math.sqrt(2), 108 / 26))


@pytest.mark.parametrize("alternative", ["greater", "less", "two-sided"])
def test_welch_matches_scipy(alternative):
    rng = np.random.default_rng(1)
    a, b = rng.normal(0.3, 1.0, 40), rng.normal(0.0, 2.0, 25)
    ours = stats.welch(a, b, alternative)
    ref = sps.ttest_ind(a, b, equal_var=False, alternative=alternative)
    assert ours.statistic == pytest.approx(ref.statistic)
    assert ours.p_value == pytest.approx(ref.pvalue)


def test_welch_with_constant_tails():
    # SciPy gives NaN; a tail of all 10s does beat a tail of all 8s.
    assert stats.welch(np.full(5, 10.0), np.full(5, 8.0)).p_value == 0.0
    assert stats.welch(np.full(5, 8.0), np.full(5, 10.0)).p_value == 1.0
    assert stats.welch(np.full(5, 8.0), np.full(5, 8.0)).p_value == 1.0


def test_welch_needs_two_values():
    with pytest.raises(TscobsError, match="at least 2 values in each tail"):
        stats.welch(np.array([1.0]), np.array([1.0, 2.0]))


def test_mann_whitney_hand_computed():
    # Every one of the 6 pairs has a > b: U = 6, exact p = 1 / C(5, 2).
    result = stats.mann_whitney(np.array([3.0, 4, 5]), np.array([1.0, 2]))
    assert result.statistic == 6.0
    assert result.p_value == pytest.approx(0.1)
    assert stats.mann_whitney(np.ones(4), np.ones(3)).p_value == 1.0


@pytest.mark.parametrize("alternative", ["greater", "less", "two-sided"])
def test_mann_whitney_matches_scipy(alternative):
    rng = np.random.default_rng(2)
    a, b = rng.normal(0.5, 1.0, 30), rng.normal(0.0, 1.0, 35)
    ref = sps.mannwhitneyu(a, b, alternative=alternative)
    ours = stats.mann_whitney(a, b, alternative)
    assert ours.statistic == pytest.approx(ref.statistic)
    assert ours.p_value == pytest.approx(ref.pvalue)


def test_permutation_exact_hand_computed():
    # tail 0.5 of 2 values = the max: observed 4 - 2 = 2; of the 6 splits of
    # {1,2,3,4} only the observed one reaches 2; two-sided is twice the smaller side.
    a, b = np.array([3.0, 4.0]), np.array([1.0, 2.0])
    assert stats.permutation_test(a, b, 0.5).p_value == pytest.approx(1 / 6)
    assert stats.permutation_test(
        a, b, 0.5, alternative="two-sided"
    ).p_value == pytest.approx(2 / 6)  # 2 * min(1/6, 1)
    assert stats.permutation_test(a, b, 0.5, alternative="less").p_value == 1.0
    assert stats.permutation_test(a, b, 0.5).statistic == 2.0


@pytest.mark.parametrize("alternative", ["greater", "less", "two-sided"])
def test_permutation_matches_scipy_exact(alternative):
    rng = np.random.default_rng(3)
    a, b = rng.normal(0.8, 1.0, 5), rng.normal(0.0, 1.0, 6)

    def statistic(x, y, axis):
        k_x, k_y = (
            stats.tail_size(x.shape[axis], 0.4),
            stats.tail_size(y.shape[axis], 0.4),
        )
        return -np.sort(-x, axis=axis)[..., :k_x].mean(axis=axis) + np.sort(
            -y, axis=axis
        )[..., :k_y].mean(axis=axis)

    ref = sps.permutation_test(
        (a, b),
        statistic,
        permutation_type="independent",
        alternative=alternative,
        n_resamples=10_000,
    )
    ours = stats.permutation_test(a, b, 0.4, alternative=alternative)
    assert ours.statistic == pytest.approx(ref.statistic)
    assert ours.p_value == pytest.approx(ref.pvalue)


def test_permutation_monte_carlo_is_seeded_and_sensible():
    rng = np.random.default_rng(4)
    a, b = rng.normal(0.0, 1.0, 300), rng.normal(0.0, 1.0, 300)
    p1 = stats.permutation_test(a, b, 0.15, n_resamples=2000, seed=5).p_value
    assert p1 == stats.permutation_test(a, b, 0.15, n_resamples=2000, seed=5).p_value
    assert 0.01 < p1 < 0.99  # same distribution
    shifted = stats.permutation_test(a + 1.0, b, 0.15, n_resamples=2000).p_value
    assert shifted == pytest.approx(1 / 2001)  # nothing as extreme in 2000 splits


def test_bootstrap_ci_covers_the_shift_and_is_seeded():
    rng = np.random.default_rng(6)
    a, b = rng.normal(2.0, 1.0, 2000), rng.normal(0.0, 1.0, 2000)
    low, high = stats.bootstrap_ci(a, b, 0.15, seed=1)
    observed = stats.tail_mean(a, 0.15) - stats.tail_mean(b, 0.15)
    assert low < observed < high
    assert low > 1.6 and high < 2.4
    assert (low, high) == stats.bootstrap_ci(a, b, 0.15, seed=1)


def test_compare_tails_uses_the_tails():
    rng = np.random.default_rng(7)
    # Same bulk, but a has a fatter right tail: tails differ, means barely.
    b = rng.normal(0.0, 1.0, 1000)
    a = np.where(rng.random(1000) < 0.1, rng.normal(3.0, 0.5, 1000), b)
    options = stats.ComparisonOptions(n_resamples=2000)
    for test in stats.TESTS:
        result = stats.compare_tails(a, b, 0.15, test=test, options=options)
        assert result.p_value < 0.001, test
        assert result.n_tail == (150, 150)
        assert result.difference > 0 and result.ci_low > 0
        reverse = stats.compare_tails(b, a, 0.15, test=test, options=options)
        assert reverse.p_value > 0.99, test


def test_compare_tails_bad_names():
    with pytest.raises(
        UnknownNameError,
        match="unknown test 'ttest'; valid: paired, paired-bootstrap, welch, "
        "mannwhitney, permutation",
    ):
        stats.compare_tails(np.zeros(5), np.zeros(5), test="ttest")
    with pytest.raises(UnknownNameError, match="unknown alternative"):
        stats.compare_tails(np.zeros(5), np.zeros(5), alternative="bigger")


def test_bootstrap_ci_hand_computed_for_constant_samples():
    # Every resample of a constant sample is the same: the interval is a point.
    assert stats.bootstrap_ci(np.full(5, 3.0), np.full(4, 1.0), 0.5) == (2.0, 2.0)


def test_bootstrap_ci_agrees_with_scipy():
    rng = np.random.default_rng(8)
    a, b = rng.normal(1.0, 1.0, 300), rng.normal(0.0, 1.0, 300)

    def statistic(x, y, axis):
        kx, ky = (
            stats.tail_size(x.shape[axis], 0.15),
            stats.tail_size(y.shape[axis], 0.15),
        )
        return -np.sort(-x, axis=axis)[..., :kx].mean(axis=axis) + np.sort(
            -y, axis=axis
        )[..., :ky].mean(axis=axis)

    ref = sps.bootstrap(
        (a, b),
        statistic,
        method="percentile",
        n_resamples=4000,
        random_state=0,
        vectorized=True,
    ).confidence_interval
    low, high = stats.bootstrap_ci(a, b, 0.15, n_resamples=4000, seed=0)
    # Different random streams: the ends agree to Monte Carlo error.
    assert low == pytest.approx(ref.low, abs=0.06)
    assert high == pytest.approx(ref.high, abs=0.06)


def test_t_interval_against_hand_values():
    samples = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 9.0]])
    mean, low, high = stats.t_interval(samples)
    np.testing.assert_allclose(mean, [3.0, 5.0])
    # column 0: sd 2, se 2/sqrt(3), t(0.975, 2 df) = 4.302652729911275
    half0 = 4.302652729911275 * 2.0 / np.sqrt(3.0)
    half1 = 4.302652729911275 * np.sqrt(13.0) / np.sqrt(3.0)
    np.testing.assert_allclose(high - mean, [half0, half1])
    np.testing.assert_allclose(mean - low, [half0, half1])
    # A seed that has not reached a point yet is left out; one value has no interval.
    ragged = np.array([[1.0, 2.0], [3.0, np.nan]])
    mean, low, _ = stats.t_interval(ragged)
    assert mean.tolist() == [2.0, 2.0] and np.isnan(low[1])


def test_tail_influence_hand_computed():
    # n = 10, tail 0.3: k = 3, q = 7; 8 and 9 get 7 + (x - 7) * 10 / 3.
    psi = stats.tail_influence(np.arange(10.0), 0.3)
    np.testing.assert_allclose(psi, [7.0] * 8 + [7 + 10 / 3, 7 + 20 / 3])
    assert psi.mean() == pytest.approx(stats.tail_mean(np.arange(10.0), 0.3))


def test_paired_test_hand_computed():
    a = np.array([5.0, 1.0, 4.0, 2.0, 3.0, 9.0, 0.0, 6.0, 8.0, 7.0])
    b = a - np.array([0.0, 0, 0, 0, 0, 1, 0, 0, 0.5, 0])
    # tail 0.5: k = 5. q_a = 5, q_b = 5; psi = 5 + 2 (x - 5)+.
    d = stats.tail_influence(a, 0.5) - stats.tail_influence(b, 0.5)
    np.testing.assert_allclose(d, [0, 0, 0, 0, 0, 2, 0, 0, 1, 0])
    result, (low, high) = stats.paired_tail_test(a, b, 0.5)
    se = np.std([0, 0, 0, 0, 0, 2, 0, 0, 1, 0], ddof=1) / np.sqrt(10)
    assert result.statistic == pytest.approx(0.3 / se)
    assert result.df == 4.0
    assert result.p_value == pytest.approx(sps.t.sf(0.3 / se, 4))
    half = sps.t.ppf(0.975, 4) * se
    assert (low, high) == pytest.approx((0.3 - half, 0.3 + half))
    assert stats.tail_mean(a, 0.5) - stats.tail_mean(b, 0.5) == pytest.approx(0.3)


def test_paired_test_with_no_difference_and_a_constant_one():
    a = np.arange(20.0)
    same, ci = stats.paired_tail_test(a, a.copy(), 0.25)
    assert (same.p_value, ci) == (1.0, (0.0, 0.0))
    up, _ = stats.paired_tail_test(a + 1.0, a, 0.25)
    assert up.p_value == 0.0
    assert stats.paired_tail_test(a + 1.0, a, 0.25, alternative="less")[0].p_value == 1


def test_paired_tests_need_the_same_policies():
    with pytest.raises(stats.StatsError, match=r"pairs policies by index.*500 and 200"):
        stats.compare_tails(np.zeros(500), np.zeros(200), test="paired")
    with pytest.raises(stats.StatsError, match="pairs policies by index"):
        stats.compare_tails(np.zeros(50), np.zeros(40), test="paired-bootstrap")


def test_check_test_budget_says_what_would_do():
    with pytest.raises(
        stats.StatsError,
        match=re.escape(
            "paired test needs at least 5 policies in each tail; 20 policies with "
            "tail 0.15 give 3: use at least 34 policies or a tail of at least 0.25"
        ),
    ):
        stats.check_test_budget(20, 0.15, "paired")
    stats.check_test_budget(34, 0.15, "paired")
    stats.check_test_budget(20, 0.15, "welch")


def test_paired_bootstrap_is_seeded_and_finds_a_paired_shift():
    rng = np.random.default_rng(2)
    b = rng.normal(size=300)
    a = b + 0.2 + 0.05 * rng.normal(size=300)
    seeded = stats.ComparisonOptions(seed=3)
    first = stats.compare_tails(a, b, 0.15, test="paired-bootstrap", options=seeded)
    again = stats.compare_tails(a, b, 0.15, test="paired-bootstrap", options=seeded)
    assert first == again
    assert first.p_value < 0.01 and first.ci_low < first.difference < first.ci_high
    null = stats.compare_tails(b, b.copy(), 0.15, test="paired-bootstrap")
    assert null.p_value == 1.0


def test_the_old_keywords_warn_and_give_the_same_comparison():
    # compare_tails(..., confidence=, n_resamples=, n_bootstrap=, seed=) and
    # paired_bootstrap(..., confidence=, n_resamples=, seed=) work for one release.
    rng = np.random.default_rng(5)
    b = rng.normal(size=200)
    a = b + 0.1 * rng.normal(size=200)
    old = {"confidence": 0.9, "n_resamples": 500, "n_bootstrap": 1200, "seed": 4}
    options = stats.ComparisonOptions(0.9, 500, 1200, 4)
    for test in stats.TESTS:
        new = stats.compare_tails(a, b, 0.2, test=test, options=options)
        with pytest.warns(DeprecationWarning, match="ComparisonOptions") as record:
            assert stats.compare_tails(a, b, 0.2, test=test, **old) == new
        assert record[0].filename == __file__  # the caller's line
        assert new.confidence == 0.9
    with pytest.warns(DeprecationWarning, match=r"paired_bootstrap\(a, b, tail"):
        before = stats.paired_bootstrap(a, b, 0.2, confidence=0.9, n_resamples=1200)
    now = stats.paired_bootstrap(
        a, b, 0.2, options=stats.ComparisonOptions(0.9, n_bootstrap=1200)
    )
    assert before == now


def test_comparison_options_are_checked():
    with pytest.raises(stats.StatsError, match=r"confidence must be in \(0, 1\)"):
        stats.ComparisonOptions(confidence=1.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'seeds'"):
        stats.compare_tails(np.zeros(50), np.zeros(50), seeds=3)
    with pytest.raises(
        TypeError, match=r"give options= or its old keywords \(.*\), not both"
    ):
        options = stats.ComparisonOptions()
        stats.compare_tails(np.zeros(50), np.zeros(50), options=options, seed=3)


def test_holm_and_bonferroni_hand_computed():
    p = [0.01, 0.04, 0.03, 0.5]
    # Holm: sorted 0.01, 0.03, 0.04, 0.5 times 4, 3, 2, 1, made monotone.
    assert stats.adjust(p, "holm") == pytest.approx([0.04, 0.09, 0.09, 0.5])
    assert stats.adjust(p, "bonferroni") == pytest.approx([0.04, 0.16, 0.12, 1.0])
    assert stats.adjust(p, "none") == p
    assert stats.adjust([], "holm") == []
    with pytest.raises(UnknownNameError, match="unknown correction 'sidak'"):
        stats.adjust(p, "sidak")
