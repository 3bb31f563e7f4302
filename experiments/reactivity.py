"""How strongly random policies react, per mask, and how much of the tail that explains.

Issue 28 asks whether the random-policy tail measures what a feature tells a
controller, or only how strongly a random policy reacts to it. For each mask this
measures, over the observations of the pilot (uniform-random episodes, the states a
random controller meets), the family's policies 0-49 (seed 0):

- the mean action entropy, as a share of its maximum (1: uniform choice);
- the expected phase switches per hour: 360 decisions x the mean over consecutive
  pilot steps of P(action changes) = 1 - sum_a p_t(a) p_t+1(a).

and, against the committed tail means (the store, replayed), the Spearman
correlation of the tail with each, with a bootstrap interval over masks.

``--persistence`` instead measures how slowly each feature group changes over the
pilot: per group, the mean over signals and non-constant inputs of the lag-1
autocorrelation of the inputs a random policy sees (1: the input stays as it was
from one decision to the next), with a bootstrap interval over signals. A policy
that reacts to a persistent input repeats its choice.

usage: python experiments/reactivity.py MAP FAMILY [--policies P] [--json]
       python experiments/reactivity.py MAP FAMILY --persistence [--json]
       FAMILY: softmax50 (drq_norm, T = 50; runs/MAP_softmax50.sqlite) or
               standardized (the protocol's rule; runs/MAP_standardized.sqlite)
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np
from scipy import stats as sps

from tscobs.problems.registry import make_problem
from tscobs.problems.standardize import mean_entropy

TEMPERATURES = {"ingolstadt7": 1.37, "cologne8": 0.850, "grid4x4": 1.47}  # the protocol
PILOT = 3
POLICIES = 50


def _options(name: str, family: str) -> dict[str, Any]:
    if family == "softmax50":
        return {"policy": "softmax", "temperature": 50}
    return {
        "policy": "softmax",
        "temperature": TEMPERATURES[name],
        "standardize": PILOT,
    }


def _pilot_inputs(name: str, family: str) -> tuple[Any, list[np.ndarray]]:
    """The problem, and per signal the pilot's observations as its policies see them."""
    problem = make_problem(name, _options(name, family))
    pilot = problem.pilot_observations(PILOT)
    s = problem.standardizer
    return problem, [x if s is None else s.apply(i, x) for i, x in enumerate(pilot)]


def _bootstrap(stat: Any, n: int, rng: np.random.Generator) -> tuple[float, float]:
    """95 % interval of ``stat(rows)`` over 2,000 resamples of n rows (None: skip)."""
    found = [stat(rng.integers(0, n, n)) for _ in range(2000)]
    low, high = np.quantile([f for f in found if f is not None], [0.025, 0.975])
    return float(low), float(high)


def reactivity(name: str, family: str) -> dict[str, dict[str, float]]:
    """Per mask (bits): mean entropy share and expected switches per hour."""
    problem, inputs = _pilot_inputs(name, family)
    env = problem.env
    out = {}
    for mask in problem.space.masks():
        entropies, switches = [], []
        for i, agent in enumerate(env.possible_agents):
            x = inputs[i]
            keep = np.array(
                sorted(j for g in mask.groups for j in env.layout(agent)[g]),
                dtype=np.intp,
            )
            n_actions = int(env.action_space(agent).n)
            if n_actions < 2:
                continue
            full = problem.policy.sample(
                0, range(POLICIES), x.shape[1], n_actions, key=(i,)
            )
            w = problem.policy.restrict(full, keep)["W"]  # (P, d+1, A)
            scores = np.einsum("td,pda->pta", x[:, keep], w[:, :-1, :]) + w[:, None, -1]
            z = scores / problem.policy.temperature
            z -= z.max(axis=2, keepdims=True)
            p = np.exp(z)
            p /= p.sum(axis=2, keepdims=True)
            entropies.append(mean_entropy([scores], problem.policy.temperature))
            same = np.sum(p[:, 1:, :] * p[:, :-1, :], axis=2)
            switches.append(float(np.mean(1.0 - same)) * 360.0)
        out[mask.bitstring] = {
            "entropy": float(np.mean(entropies)),
            "switches_per_hour": float(np.mean(switches)),
        }
    env.close()
    return out


def persistence(name: str, family: str) -> dict[str, list[float]]:
    """Per group: lag-1 autocorrelation of its inputs, [mean, 95 % CI over signals]."""
    problem, inputs = _pilot_inputs(name, family)
    env = problem.env
    per_signal: dict[str, list[float]] = {g: [] for g in problem.space.groups}
    for agent, x in zip(env.possible_agents, inputs, strict=True):
        for g in problem.space.groups:
            rs = []
            for j in env.layout(agent)[g]:
                a, b = x[:-1, j], x[1:, j]
                if np.ptp(a) > 0 and np.ptp(b) > 0:
                    rs.append(float(np.corrcoef(a, b)[0, 1]))
            if rs:
                per_signal[g].append(float(np.mean(rs)))
    env.close()
    rng = np.random.default_rng(0)
    out = {}
    for g, v in per_signal.items():
        arr = np.array(v)
        mean = lambda pick, arr=arr: float(arr[pick].mean())  # noqa: E731
        out[g] = [float(arr.mean()), *_bootstrap(mean, len(arr), rng)]
    return out


def tails(name: str, family: str, policies: int) -> dict[str, float]:
    """Each mask's tail mean, replayed from the committed store."""
    from tscobs.engine.evaluation import Budget, Runtime, evaluate_many
    from tscobs.store import Store

    problem = make_problem(name, _options(name, family))
    # Read only: a replay must not change a committed store (not even add a table).
    with Store(f"runs/{name}_{family}.sqlite", readonly=True) as store:
        evs = evaluate_many(
            problem,
            dict.fromkeys(problem.space.masks(), policies),
            Budget(n_rollouts=1, seed=0, tail=0.15),
            runtime=Runtime(executor="stored", store=store, cut=True),
        )
    return {m.bitstring: float(e.tail_mean) for m, e in evs.items()}


def spearman_ci(a: np.ndarray, b: np.ndarray, seed: int = 0) -> list[float]:
    def rho(pick: np.ndarray) -> float | None:
        if not (np.ptp(a[pick]) and np.ptp(b[pick])):
            return None
        return float(sps.spearmanr(a[pick], b[pick]).statistic)

    rng = np.random.default_rng(seed)
    return [float(sps.spearmanr(a, b).statistic), *_bootstrap(rho, len(a), rng)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map")
    parser.add_argument("family", choices=["softmax50", "standardized"])
    parser.add_argument("--policies", type=int, default=200)
    parser.add_argument("--json", action="store_true")
    parser.add_argument(
        "--no-tail", action="store_true", help="reactivity only (no store needed)"
    )
    parser.add_argument(
        "--persistence",
        action="store_true",
        help="lag-1 autocorrelation of each group's inputs over the pilot",
    )
    args = parser.parse_args()
    if args.persistence:
        found = persistence(args.map, args.family)
        if args.json:
            print(
                json.dumps(
                    {
                        "map": args.map,
                        "family": args.family,
                        "lag1_autocorrelation": found,
                    },
                    indent=1,
                )
            )
            return
        for g, (r, low, high) in found.items():
            print(f"{g:10s} lag-1 autocorrelation {r:+.3f} [{low:+.3f}, {high:+.3f}]")
        return
    react = reactivity(args.map, args.family)
    if args.no_tail:
        for b, r in sorted(react.items()):
            print(
                f"{b}  entropy {r['entropy']:.3f}  switches/h "
                f"{r['switches_per_hour']:6.1f}"
            )
        return
    tail = tails(args.map, args.family, args.policies)
    bits = sorted(react)
    t = np.array([tail[b] for b in bits])
    e = np.array([react[b]["entropy"] for b in bits])
    sw = np.array([react[b]["switches_per_hour"] for b in bits])
    report = {
        "map": args.map,
        "family": args.family,
        "policies": args.policies,
        "masks": {b: {**react[b], "tail": tail[b]} for b in bits},
        "spearman_tail_entropy": spearman_ci(t, e),
        "spearman_tail_switches": spearman_ci(t, sw),
        "r2_tail_on_switches": float(sps.pearsonr(t, sw).statistic ** 2),
    }
    if args.json:
        print(json.dumps(report, indent=1))
        return
    for b in bits:
        r = report["masks"][b]
        print(
            f"{b}  entropy {r['entropy']:.3f}  switches/h "
            f"{r['switches_per_hour']:6.1f}  tail {r['tail']:>14,.0f}"
        )
    print(
        "Spearman(tail, entropy) {:+.2f} [{:+.2f}, {:+.2f}]".format(
            *report["spearman_tail_entropy"]
        )
    )
    print(
        "Spearman(tail, switches) {:+.2f} [{:+.2f}, {:+.2f}]; R^2 {:.2f}".format(
            *report["spearman_tail_switches"], report["r2_tail_on_switches"]
        )
    )


if __name__ == "__main__":
    main()
