"""The tail tests' false-positive rates and power, by simulation (docs/statistics.md).

Usage: python experiments/calibration.py [--repeats 2000] [--slow-repeats 400]

Two samples of per-policy means with the same marginal distribution (the null),
paired as common random numbers pair them (Gaussian copula at correlation rho), for
three shapes of returns: normal, heavy-tailed (Student t, 3 df) and bimodal "jam or
flow" (70 % of the policies jam: N(-5, 0.5); the rest flow: N(-0.4, 0.05)). Each cell
is the share of one-sided tests at alpha 0.05 that reject. The resampling tests
(paired bootstrap, permutation) run fewer repeats (--slow-repeats), with 999
resamples each. Prints markdown tables.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy import stats as sps

from tscobs import stats

SHAPES = ("normal", "heavy", "bimodal")
RHOS = (0.0, 0.5, 0.9)
SIZES = (40, 500)
TAILS = (0.05, 0.15, 0.5)


def samples(shape: str, rho: float, n: int, repeats: int, rng) -> tuple:
    z = rng.standard_normal((repeats, 2, n))
    z[:, 1] = rho * z[:, 0] + np.sqrt(1 - rho**2) * z[:, 1]
    if shape == "normal":
        v = z
    elif shape == "heavy":
        v = sps.t.ppf(sps.norm.cdf(z), 3)
    else:
        u = np.clip(sps.norm.cdf(z), 1e-12, 1 - 1e-12)
        jam = sps.norm.ppf(np.clip(u / 0.7, 1e-12, 1 - 1e-12)) * 0.5 - 5.0
        flow = sps.norm.ppf(np.clip((u - 0.7) / 0.3, 1e-12, 1 - 1e-12)) * 0.05 - 0.4
        v = np.where(u < 0.7, jam, flow)
    return v[:, 0], v[:, 1]


def rate(test: str, x, y, tail: float) -> float | None:
    try:
        stats.check_test_budget(x.shape[1], tail, test)
    except stats.StatsError:
        return None
    hits = [
        stats.compare_tails(
            a,
            b,
            tail,
            test=test,
            options=stats.ComparisonOptions(
                n_resamples=999,
                # Only the paired bootstrap's p-value needs resamples; the others'
                # CI does not enter the rate.
                n_bootstrap=999 if test == "paired-bootstrap" else 0,
                seed=i,
            ),
        ).p_value
        < 0.05
        for i, (a, b) in enumerate(zip(x, y, strict=True))
    ]
    return float(np.mean(hits))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=2000)
    parser.add_argument("--slow-repeats", type=int, default=400)
    parser.add_argument("--tests", nargs="*", default=list(stats.TESTS))
    args = parser.parse_args()
    slow = {"paired-bootstrap", "permutation"}
    for test in args.tests:
        repeats = args.slow_repeats if test in slow else args.repeats
        print(f"\n### {test} ({repeats} repeats per cell)\n")
        header = "| n | tail | " + " | ".join(
            f"{s} rho={r:g}" for s in SHAPES for r in RHOS
        )
        print(header + " |")
        print("|" + "---|" * (2 + len(SHAPES) * len(RHOS)))
        rng = np.random.default_rng(2026)
        for n in SIZES:
            for tail in TAILS:
                cells = []
                for shape in SHAPES:
                    for rho in RHOS:
                        x, y = samples(shape, rho, n, repeats, rng)
                        r = rate(test, x, y, tail)
                        cells.append("refused" if r is None else f"{r:.3f}")
                print(f"| {n} | {tail:g} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
