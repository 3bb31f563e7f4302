"""Replay the prior and every confirmation design on the judged maps' committed logs.

For issue 40: which prior rule, and which confirmation (train the prior's top K masks
for E episodes on S seeds, score each by the mean waiting time of the prefix's last
W episodes, keep the prior's first unless another beats it by a relative margin M),
chooses best on a map the prior did not see. Each of ingolstadt7, cologne8 and
grid4x4 is left out in turn; the prior is the shipped code
(:func:`tscobs.validity.prior.rank_masks`) on the other two, and the confirmation is
read from the left-out map's own 100-episode logs: the first E episodes of a run are
exactly what a run of E episodes would have logged, with the exploration schedule of
a 100-episode run (DQN's epsilon is still 0.875 at episode 11 and 0.39 at episode
50), which is the only kind of short run these logs can replay. A design that needs
its own exploration schedule, greedy evaluation episodes or the one-training scorer
restricted to K masks cannot be replayed from them and is not in this table.

With one seed (S = 1) each of seeds 0 and 1 is a replicate, so a design is judged on
12 cases (6 map-learner pairs x 2 seeds); with two, on 6. Regret is the chosen
mask's truth behind the left-out map's best. The replay's confirmation reads a
prefix of the same runs whose last 10 episodes are the truth, so it is more
favourable to confirmation than a fresh run would be; that is said beside the result.

The written rule (docs/validity_protocol.md, "The prior and its confirmation"):
among designs costing at most one training run (K x S x E <= 100 episodes), the one
with the smallest worst regret over every case; ties by the smaller mean regret,
then the lower cost, then the smaller K, then the larger margin. The prior rule is
chosen first, by the smallest worst held-out regret over the six pairs, ties by the
mean. A design must do better than the prior alone (K = 1) on worst regret to be
kept; otherwise the confirmation only measures the prior's first mask.

usage: python experiments/confirm_replay.py [--json PATH]
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from tscobs.train.confirm import confirm_choice
from tscobs.validity.atlas import ATLAS_STUDIES, LEARNERS, build_atlas
from tscobs.validity.prior import PriorRule, rank_masks

ROOT = Path("runs/validity")
KS, SEEDS, PREFIXES, WINDOWS = (2, 3, 4, 5), (1, 2), (11, 20, 25, 33, 50), (5, 10)
MARGINS = (0.0, 0.02, 0.05, 0.10)
BUDGET = 100  # episodes: one training run


@dataclass(frozen=True)
class Design:
    k: int
    seeds: int
    episodes: int
    window: int
    margin: float

    @property
    def cost(self) -> float:
        """In training runs (one mask, one seed, 100 episodes)."""
        return self.k * self.seeds * self.episodes / 100

    def name(self) -> str:
        return (
            f"K={self.k} S={self.seeds} E={self.episodes} W={self.window} "
            f"M={self.margin:g}"
        )


def curves(study: str, algo: str) -> dict[str, dict[int, list[float]]]:
    """Per mask bits and seed: the waiting time of every logged episode."""
    out: dict[str, dict[int, list[float]]] = {}
    for folder in sorted((ROOT / study).glob(f"{algo}-*")):
        bits = folder.name.split("-")[1]
        for log in sorted(folder.glob("seed-*/log.csv")):
            seed = int(log.parent.name[5:])
            out.setdefault(bits, {})[seed] = list(pd.read_csv(log)["waiting_time"])
    return out


def score(curve: dict[int, list[float]], seeds: tuple[int, ...], d: Design) -> float:
    values = [
        statistics.fmean(curve[s][d.episodes - d.window : d.episodes]) for s in seeds
    ]
    return statistics.fmean(values)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write every variant's cases here")
    args = parser.parse_args(argv)
    atlas = build_atlas([ROOT / s for s in ATLAS_STUDIES])
    logs = {(s, a): curves(s, a) for s in ATLAS_STUDIES for a in LEARNERS}

    # 1. The prior rule, on its own.
    priors: dict[str, Any] = {}
    for rule in PriorRule:
        cases = []
        for algo, held in itertools.product(LEARNERS, ATLAS_STUDIES):
            ranking = rank_masks(atlas, algo, rule=rule, leave_out=[held])
            study = next(s for s in atlas.studies if s.name == held)
            cases.append(
                {
                    "algo": algo,
                    "left_out": held,
                    "chosen": ranking.best.mask,
                    "behind": study.behind(algo)[ranking.best.bits],
                }
            )
        b = [c["behind"] for c in cases]
        priors[rule.value] = {
            "cases": cases,
            "worst": max(b),
            "mean": statistics.fmean(b),
        }
    rule = min(
        PriorRule, key=lambda r: (priors[r.value]["worst"], priors[r.value]["mean"])
    )

    # 2. Every confirmation design on the chosen prior.
    designs = [
        Design(k, s, e, w, m)
        for k, s, e, w, m in itertools.product(KS, SEEDS, PREFIXES, WINDOWS, MARGINS)
        if w <= e
    ]
    rows = []
    for d in designs:
        cases = []
        for algo, held in itertools.product(LEARNERS, ATLAS_STUDIES):
            order = rank_masks(atlas, algo, rule=rule, leave_out=[held]).top(d.k)
            study = next(s for s in atlas.studies if s.name == held)
            behind = study.behind(algo)
            seed_sets = [(0,), (1,)] if d.seeds == 1 else [(0, 1)]
            for seeds in seed_sets:
                scores = {b: score(logs[held, algo][b], seeds, d) for b in order}
                chosen = confirm_choice(order, scores, d.margin)
                cases.append(
                    {
                        "algo": algo,
                        "left_out": held,
                        "seeds": list(seeds),
                        "chosen": chosen,
                        "behind": behind[chosen],
                    }
                )
        b = [c["behind"] for c in cases]
        rows.append(
            {"design": d, "cases": cases, "worst": max(b), "mean": statistics.fmean(b)}
        )
    eligible = [
        r
        for r in rows
        if r["design"].k * r["design"].seeds * r["design"].episodes <= BUDGET
    ]
    best = min(
        eligible,
        key=lambda r: (
            round(r["worst"], 6),
            round(r["mean"], 6),
            r["design"].cost,
            r["design"].k,
            -r["design"].margin,
        ),
    )
    alone = priors[rule.value]
    kept = best["worst"] < alone["worst"]

    print("prior rules (worst / mean held-out regret over 6 pairs):")
    for name, p in priors.items():
        print(
            f"  {name}: {100 * p['worst']:.1f} % / {100 * p['mean']:.1f} %  "
            + ", ".join(
                f"{c['algo']} {c['left_out']} {100 * c['behind']:.1f} %"
                for c in p["cases"]
            )
        )
    print(f"chosen prior rule: {rule.value}")
    print(f"\n{len(rows)} confirmation designs; {len(eligible)} cost <= 1 training run")
    print("| design | cost (training runs) | worst | mean | cases behind > 5 % |")
    print("|---|---|---|---|---|")
    ranked = sorted(rows, key=lambda r: (r["worst"], r["mean"], r["design"].cost))
    for r in ranked:
        d = r["design"]
        over = sum(c["behind"] > 0.05 for c in r["cases"])
        mark = " **chosen**" if r is best else ""
        print(
            f"| {d.name()}{mark} | {d.cost:.2f} | {100 * r['worst']:.1f} % | "
            f"{100 * r['mean']:.1f} % | {over}/{len(r['cases'])} |"
        )
    print(
        f"\nchosen: {best['design'].name()} (worst {100 * best['worst']:.1f} %, "
        f"mean {100 * best['mean']:.1f} %); prior alone: worst "
        f"{100 * alone['worst']:.1f} %, mean {100 * alone['mean']:.1f} %; "
        + (
            "kept (better than the prior alone)"
            if kept
            else "not better than the prior alone on worst regret"
        )
    )
    if args.json:
        out = {
            "prior_rules": priors,
            "prior_rule": rule.value,
            "budget_episodes": BUDGET,
            "designs": [
                {
                    **{k: v for k, v in r.items() if k != "design"},
                    "design": vars(r["design"]),
                    "cost_training_runs": r["design"].cost,
                }
                for r in rows
            ],
            "chosen": {
                "design": vars(best["design"]),
                "worst": best["worst"],
                "mean": best["mean"],
                "better_than_prior_alone": kept,
            },
        }
        args.json.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
