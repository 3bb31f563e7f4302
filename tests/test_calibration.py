"""The default test's error rates, measured by simulation (numpy only).

Acceptance of the calibrated-statistics work: under the null the paired test rejects
at its nominal rate, for independent and correlated (common random numbers) samples
and for normal, heavy-tailed and bimodal returns; a climb finds planted features; a
climb on a null problem moves at most alpha of the time; the sequential design keeps
its power. The sequential design is measured through :func:`tscobs.hill_climb` itself
(on :class:`NullProblem`, whose rollouts are cheap numpy draws with a known effect),
not through a copy of its race. Every simulation is seeded, so these are known
answers, not flaky ones; each bound is a quantile of the binomial law of its count
(the arithmetic is at ``NULL_CLIMBS``).
"""

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pytest
from scipy import optimize, special
from scipy import stats as sps

import tscobs
from tscobs import Budget, ClimbRule, stats
from tscobs.features import FeatureSpace, Mask
from tscobs.problems.base import Rollouts
from tscobs.problems.options import PlantedOptions
from tscobs.seeding import splitmix64
from tscobs.stats import power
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
    v = _shaped(z, kind)
    return v[:, 0], v[:, 1]


def _shaped(z: np.ndarray, kind: str) -> np.ndarray:
    """Standard normals as normal, heavy-tailed (t with 3 df) or bimodal returns."""
    if kind == "normal":
        return z
    if kind == "heavy":
        return sps.t.ppf(sps.norm.cdf(z), 3)
    # jam or flow: 70 % of the policies jam
    u = np.clip(sps.norm.cdf(z), 1e-12, 1 - 1e-12)
    jam = sps.norm.ppf(np.clip(u / 0.7, 1e-12, 1 - 1e-12)) * 0.5 - 5.0
    flow = sps.norm.ppf(np.clip((u - 0.7) / 0.3, 1e-12, 1 - 1e-12)) * 0.05 - 0.4
    return np.where(u < 0.7, jam, flow)


@pytest.mark.parametrize(
    ("kind", "rho"),
    [
        # normal at both ends and jam-or-flow at 0.9 in the fast loop, the rest in CI
        (kind, rho)
        if (kind, rho) in {("normal", 0.0), ("normal", 0.9), ("bimodal", 0.9)}
        else pytest.param(kind, rho, marks=pytest.mark.slow)
        for rho in (0.0, 0.5, 0.9)
        for kind in ("normal", "heavy", "bimodal")
    ],
)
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
    problem = planted_problem(PlantedOptions(noise=2.0, noise_groups=3))
    found = [
        str(
            tscobs.hill_climb(
                problem, "all", Budget(n_policies=500, n_rollouts=2, seed=s)
            ).best
        )
        for s in range(10)
    ]
    assert found.count("a+b") >= 9, found


def _normals(seed: int, key: int, policies: Sequence[int], n: int) -> np.ndarray:
    """Standard normals keyed by (seed, key, policy, rollout): batch-independent."""
    k = np.asarray(policies, dtype=np.int64).astype(np.uint64).reshape(-1, 1)
    r = np.arange(n, dtype=np.uint64).reshape(1, -1)
    base = splitmix64(splitmix64(np.uint64(seed)) ^ np.uint64(key))
    bits = splitmix64(splitmix64(base ^ splitmix64(k)) ^ r)
    return special.ndtri(((bits >> np.uint64(11)).astype(np.float64) + 0.5) * 2.0**-53)


class NullProblem:
    """Masks whose returns are cheap numpy draws with a known effect.

    Policy k's return under a mask is ``effects[mask]`` (default 0) plus
    ``sqrt(rho) s_k + sqrt(1 - rho) e_{mask, k}``, with s and e standard normals
    hashed from the seed, the policy, the rollout (and the mask for e), then shaped
    ``normal``, ``heavy`` or ``bimodal`` (:func:`_shaped`). Any two masks' returns
    correlate at ``rho``, as under common random numbers, and a policy's return
    does not depend on the batch it is rolled out in.
    """

    name = "null"

    def __init__(
        self,
        groups: Sequence[str],
        kind: str = "normal",
        rho: float = 0.9,
        effects: Mapping[str, float] | None = None,
    ) -> None:
        self._space = FeatureSpace(groups)
        self.kind = kind
        self.rho = float(rho)
        self.effects = {self._space.mask(m): v for m, v in (effects or {}).items()}

    @property
    def space(self) -> FeatureSpace:
        return self._space

    def config(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "rho": self.rho,
            "effects": {str(m): v for m, v in self.effects.items()},
        }

    def rollout(
        self, mask: Mask, policies: Sequence[int], rollouts: Sequence[int], seed: int
    ) -> Rollouts:
        shared = _normals(seed, 0, policies, len(rollouts))
        own = _normals(seed, 1 + int(mask.bitstring, 2), policies, len(rollouts))
        z = np.sqrt(self.rho) * shared + np.sqrt(1.0 - self.rho) * own
        return Rollouts(returns=_shaped(z, self.kind) + self.effects.get(mask, 0.0))


# The null climbs. With N independent null climbs the number M that move is
# Binomial(N, r), r the climb's false-move rate. The test passes when M <= k, k the
# 0.99 quantile of Binomial(N, ALPHA): a calibrated climb (r <= ALPHA) passes with
# probability >= 0.99. A climb at twice its rate (r = 2 ALPHA) should fail with
# probability >= 0.99 too: P(Binomial(N, 2 ALPHA) > k) >= 0.99. In the normal
# approximation k ~ N a + z sqrt(N a (1 - a)) must lie below
# 2 N a - z sqrt(2 N a (1 - 2 a)), z = 2.326, so
#     sqrt(N) > z (sqrt(a (1 - a)) + sqrt(2 a (1 - 2 a))) / a
#             = 2.326 (0.218 + 0.300) / 0.05 = 24.1,   N > 581   (a = 0.05).
# Exactly, at N = 600: k = 43 (7.2 %); P(M <= 43 | r = 0.05) = 0.992 and
# P(M > 43 | r = 0.10) = 0.990 (test_the_null_bound_tells_twice_alpha_from_alpha).
# The bound it replaces (at most 2 moves in 20 climbs) passed a climb at 2 ALPHA with
# probability 0.68, and a calibrated one at exactly ALPHA with 0.92.
ALPHA = 0.05
NULL_CLIMBS = 600
NULL_BOUND = int(sps.binom.ppf(0.99, NULL_CLIMBS, ALPHA))
POLICIES = 500


def test_the_null_bound_tells_twice_alpha_from_alpha():
    assert NULL_BOUND == 43
    assert sps.binom.cdf(NULL_BOUND, NULL_CLIMBS, ALPHA) >= 0.99
    assert sps.binom.sf(NULL_BOUND, NULL_CLIMBS, 2 * ALPHA) >= 0.99


def _null_climbs(
    groups: Sequence[str], kind: str, rho: float, alpha: float = ALPHA
) -> list[tscobs.SearchResult]:
    """NULL_CLIMBS seeded climbs from "all" on a problem where no mask is better."""
    problem = NullProblem(groups, kind, rho)
    return [
        tscobs.hill_climb(
            problem,
            "all",
            Budget(n_policies=POLICIES, n_rollouts=1, seed=s),
            ClimbRule(alpha=alpha),
        )
        for s in range(NULL_CLIMBS)
    ]


@pytest.mark.parametrize(
    ("kind", "rho"),
    [
        ("bimodal", 0.9),
        pytest.param("normal", 0.0, marks=pytest.mark.slow),
        pytest.param("heavy", 0.5, marks=pytest.mark.slow),
    ],
)
def test_the_race_keeps_the_false_positive_rate(kind, rho):
    # One group: a climb from "all" is one race of "none" against it (m = 1), with
    # looks every 50 policies from 100 to 500, so the share of climbs that move is
    # the sequential design's false-positive rate, run by the shipped search.
    results = _null_climbs(["a"], kind, rho)
    moved = sum(r.n_moved for r in results)
    assert moved <= NULL_BOUND, (moved, NULL_CLIMBS)
    # Not far below alpha either (that would cost power): a race at alpha / 2 shows
    # fewer than this with probability 0.99.
    assert moved >= sps.binom.ppf(0.01, NULL_CLIMBS, ALPHA / 2), moved
    # and it stops early mostly
    used = np.mean([r.path[0].trials[0].n_policies for r in results]) / POLICIES
    assert used < 0.6, used


@pytest.mark.slow
def test_a_climb_on_a_null_problem_moves_at_most_alpha():
    # Four groups: the first step races four neighbours, each at alpha / 4
    # (Bonferroni), so a climb leaves its start at most alpha of the time. The four
    # comparisons share the current mask, so Bonferroni is conservative here: at
    # twice alpha this climb still moves only about 6.5 % of the time, under the
    # bound. What this test catches is a step without its correction (12 %); a race
    # at twice its level is caught by the one-group test above.
    moved = sum(r.n_moved for r in _null_climbs(["a", "b", "c", "d"], "normal", 0.9))
    assert moved <= NULL_BOUND, (moved, NULL_CLIMBS)


# The power test: a planted effect that tscobs.stats.power says the fixed 500-policy
# paired test finds with probability POWER. Out of POWER_CLIMBS seeded climbs the fixed
# design must find it a number of times inside the two-sided 0.99 interval of
# Binomial(POWER_CLIMBS, POWER), and the race at least the 0.01 quantile of
# Binomial(POWER_CLIMBS, POWER - 0.1): racing may cost up to 10 points of power
# (OBF boundaries and futility), no more. At 300 climbs the bound is 191, which a
# race at POWER - 0.2 falls short of with probability 0.89.
POWER = 0.8
POWER_CLIMBS = 300


def test_the_race_finds_a_planted_effect_at_the_stated_power():
    null = NullProblem(["a"], "normal", 0.9)
    everything, nothing = null.space.mask("all"), null.space.mask("none")
    pilot = range(100_000)  # a pilot on seeds no climb below uses
    sd = power.measure(
        null.rollout(nothing, pilot, [0], 10**6).returns[:, 0],
        null.rollout(everything, pilot, [0], 10**6).returns[:, 0],
        0.15,
    ).sd
    effect = optimize.brentq(
        lambda d: power.paired_power(POLICIES, d, sd) - POWER, 1e-3, 10.0
    )
    planted = NullProblem(["a"], "normal", 0.9, effects={"none": effect})
    runs = {
        design: [
            tscobs.hill_climb(
                planted,
                "all",
                Budget(n_policies=POLICIES, n_rollouts=1, seed=s),
                ClimbRule(alpha=ALPHA, design=design),
            )
            for s in range(POWER_CLIMBS)
        ]
        for design in ("fixed", "sequential")
    }
    found = {d: sum(r.best == nothing for r in rs) for d, rs in runs.items()}
    low, high = sps.binom.ppf([0.005, 0.995], POWER_CLIMBS, POWER)
    assert low <= found["fixed"] <= high, (effect, found)
    assert found["sequential"] >= sps.binom.ppf(0.01, POWER_CLIMBS, POWER - 0.1), found
    used = np.mean([r.path[0].trials[0].n_policies for r in runs["sequential"]])
    assert used < 0.8 * POLICIES, used
