"""The default test's error rates, measured by simulation (numpy only, seconds).

Acceptance of the calibrated-statistics work: under the null the paired test rejects
at its nominal rate, for independent and correlated (common random numbers) samples
and for normal, heavy-tailed and bimodal returns; a climb finds planted features; a
climb on a null problem rarely moves. Every simulation is seeded, so these are known
answers, not flaky ones: the bounds are wide enough for the Monte Carlo error
(4,000 repeats: standard error 0.0034 at a rate of 0.05).
"""

import numpy as np
import pytest
from scipy import stats as sps

import tscobs
from tscobs import stats
from tscobs.testing import planted_problem

REPEATS = 4000


def _paired_p(x: np.ndarray, y: np.ndarray, tail: float) -> np.ndarray:
    """The paired test's one-sided p-value for each row pair (vectorised copy check)."""
    return np.array(
        [
            stats.paired_tail_test(a, b, tail)[0].p_value
            for a, b in zip(x, y, strict=True)
        ]
    )


def _null_samples(kind: str, rho: float, n: int, seed: int) -> tuple:
    """REPEATS pairs of samples of n with the same marginal, correlated at rho."""
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((REPEATS, 2, n))
    z[:, 1] = rho * z[:, 0] + np.sqrt(1 - rho**2) * z[:, 1]
    if kind == "normal":
        v = z
    elif kind == "heavy":
        v = sps.t.ppf(sps.norm.cdf(z), 3)
    else:  # jam or flow: 70 % of the policies jam
        u = np.clip(sps.norm.cdf(z), 1e-12, 1 - 1e-12)
        jam = sps.norm.ppf(np.clip(u / 0.7, 1e-12, 1 - 1e-12)) * 0.5 - 5.0
        flow = sps.norm.ppf(np.clip((u - 0.7) / 0.3, 1e-12, 1 - 1e-12)) * 0.05 - 0.4
        v = np.where(u < 0.7, jam, flow)
    return v[:, 0], v[:, 1]


@pytest.mark.parametrize("kind", ["normal", "heavy", "bimodal"])
@pytest.mark.parametrize("rho", [0.0, 0.5, 0.9])
def test_paired_test_false_positive_rate(kind, rho):
    x, y = _null_samples(kind, rho, 500, seed=int(rho * 10) + len(kind))
    rate = float(np.mean(_paired_p(x, y, 0.15) < 0.05))
    assert 0.03 <= rate <= 0.07, rate


def test_paired_test_is_calibrated_on_a_small_budget():
    # 40 policies, tail 0.25: ten in the tail.
    x, y = _null_samples("normal", 0.9, 40, seed=3)
    rate = float(np.mean(_paired_p(x, y, 0.25) < 0.05))
    assert 0.03 <= rate <= 0.07, rate


def test_welch_over_rejects_where_the_paired_test_does_not():
    # The reason the default changed: Welch on the two tails calls a null difference
    # significant far more often than alpha (independent samples, tail 0.5).
    x, y = _null_samples("normal", 0.0, 500, seed=8)
    tails_x = -np.sort(-x, axis=1)[:, :250]
    tails_y = -np.sort(-y, axis=1)[:, :250]
    welch = sps.ttest_ind(tails_x, tails_y, axis=1, equal_var=False)
    rate = float(np.mean(welch.pvalue / 2 < 0.05))  # one-sided, either direction
    assert rate > 0.15, rate


def test_paired_test_has_power_under_common_random_numbers():
    # A real +0.1 sd shift at correlation 0.97: the paired test finds it nearly
    # always, Welch on the tails rarely.
    rng = np.random.default_rng(4)
    z = rng.standard_normal((400, 2, 500))
    y = z[:, 0]
    x = 0.97 * z[:, 0] + np.sqrt(1 - 0.97**2) * z[:, 1] + 0.1
    paired = float(np.mean(_paired_p(x, y, 0.15) < 0.05))
    welch = float(
        np.mean(
            [
                stats.compare_tails(a, b, 0.15, test="welch").p_value < 0.05
                for a, b in zip(x[:100], y[:100], strict=True)
            ]
        )
    )
    assert paired > 0.9 > 0.5 > welch, (paired, welch)


def test_planted_features_are_found():
    # Two informative groups, three of noise; the climb starts from all five.
    problem = planted_problem(noise=2.0, noise_groups=3)
    found = [
        str(
            tscobs.hill_climb(problem, "all", n_policies=500, n_rollouts=2, seed=s).best
        )
        for s in range(10)
    ]
    assert found.count("a+b") >= 9, found


def test_a_climb_on_a_null_problem_rarely_moves(landscape):
    # No group changes the expected return; masks correlate at 0.9 as under common
    # random numbers. Holm's correction keeps a step's false moves at alpha.
    moved = sum(
        tscobs.hill_climb(
            landscape(["a", "b", "c", "d"], {}, rho=0.9),
            "all",
            n_policies=200,
            n_rollouts=1,
            seed=s,
        ).n_moved
        for s in range(20)
    )
    assert moved <= 2, moved


def _race(x: np.ndarray, y: np.ndarray, tail: float, alpha: float) -> tuple[bool, int]:
    """One sequential comparison of x against y: (crossed, policies used)."""
    from tscobs.sequential import SequentialDesign, z_of

    points, bounds = SequentialDesign().plan(len(x), alpha)
    for j, (n, bound) in enumerate(zip(points, bounds, strict=True)):
        z = z_of(stats.paired_tail_test(x[:n], y[:n], tail)[0].p_value)
        if z >= bound:
            return True, n
        if j >= 1 and z <= 0.0:
            return False, n
    return False, len(x)


@pytest.mark.parametrize("rho", [0.0, 0.9])
def test_sequential_design_keeps_the_false_positive_rate(rho):
    # Under the null the race crosses its efficacy boundary at most alpha of the
    # time, with looks every 50 policies from 100 to 500, and stops early mostly.
    x, y = _null_samples("bimodal" if rho else "normal", rho, 500, seed=21)
    runs = [_race(a, b, 0.15, 0.05) for a, b in zip(x[:2000], y[:2000], strict=True)]
    rate = float(np.mean([crossed for crossed, _ in runs]))
    used = float(np.mean([n for _, n in runs])) / 500
    assert 0.02 <= rate <= 0.065, rate
    assert used < 0.6, used


def test_sequential_design_keeps_its_power():
    # A real difference that the fixed 500-policy test finds about 70 % of the time
    # (rho 0.9, +0.1 sd): the race finds it nearly as often, with fewer policies.
    rng = np.random.default_rng(5)
    z = rng.standard_normal((600, 2, 500))
    y = z[:, 0]
    x = 0.9 * z[:, 0] + np.sqrt(1 - 0.81) * z[:, 1] + 0.1
    fixed = float(np.mean(_paired_p(x, y, 0.15) < 0.05))
    runs = [_race(a, b, 0.15, 0.05) for a, b in zip(x, y, strict=True)]
    raced = float(np.mean([c for c, _ in runs]))
    assert fixed - 0.1 <= raced <= fixed + 0.02, (fixed, raced)
    assert float(np.mean([n for _, n in runs])) < 500 * 0.8
