"""Which sensors each traffic learner needed on every RESCO map trained, together.

For a traffic engineer choosing sensors for a map not yet trained: per learner, every
mask's trained waiting time on each committed study (the truth of docs/validity.md:
each seed's mean of its last 10 of 100 episodes, averaged over seeds), how far behind
that map's best it is, and its worst shortfall over the maps. A mask whose worst
shortfall is small was a safe choice on every map measured; "both" takes the worse
of the two learners. Read from the committed logs only; nothing is trained.

``--leave-one-out`` checks that rule on a map it did not see: per map, the mask with
the smallest worst shortfall over the other maps, and its shortfall on the map left
out.

usage: python experiments/across_maps.py [--study DIR ...] [--top N]
           [--leave-one-out] [--json]
       (default studies: runs/validity/ingolstadt7, cologne8 and grid4x4)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from tscobs.features import FeatureSpace
from tscobs.validity.runs import ground_truth

GROUPS = ("phase", "approach", "wait", "queue", "speed")
STUDIES = ("ingolstadt7", "cologne8", "grid4x4")
LEARNERS = ("dqn", "ppo")
EPISODES, LAST = 100, 10


SPACE = FeatureSpace(GROUPS)


def truth(study: Path, algo: str) -> dict[str, float]:
    """Per mask (bits): docs/validity.md's truth, ``tscobs.validity.runs.ground_truth``.

    A seed with fewer than 100 episodes is not trained yet; a mask without a trained
    seed is left out.
    """
    found = ground_truth(
        study,
        algo,
        [m for m in SPACE.masks() if not m.is_empty],
        metric="waiting_time",
        episodes=EPISODES,
        last=LAST,
    )
    return {m.bitstring: t.mean for m, t in found.items()}


def across(studies: list[Path]) -> dict[str, Any]:
    """Per learner and mask: the shortfall behind each map's best, and the worst."""
    behind: dict[str, dict[str, dict[str, float]]] = {}
    for algo in LEARNERS:
        per_map = {}
        for study in studies:
            values = truth(study, algo)
            if not values:
                raise SystemExit(f"across_maps: {study} has no trained {algo} runs")
            best = min(values.values())
            per_map[study.name] = {m: v / best - 1 for m, v in values.items()}
        common = set.intersection(*(set(v) for v in per_map.values()))
        behind[algo] = {
            m: {name: per_map[name][m] for name in per_map} for m in sorted(common)
        }
    masks = sorted(set(behind["dqn"]) & set(behind["ppo"]))
    rows = []
    for m in masks:
        worst = {a: max(behind[a][m].values()) for a in LEARNERS}
        rows.append(
            {
                "mask": str(SPACE.mask(m)),
                "bits": m,
                "groups": m.count("1"),
                "behind": {a: behind[a][m] for a in LEARNERS},
                "worst": worst,
                "worst_both": max(worst.values()),
            }
        )
    return {"studies": [s.name for s in studies], "masks": rows}


def _worst(row: dict[str, Any], learners: tuple[str, ...], maps: list[str]) -> float:
    return max(row["behind"][a][m] for a in learners for m in maps)


def leave_one_out(found: dict[str, Any]) -> list[dict[str, Any]]:
    """Per learner (and both) and map left out: the min-max mask of the other maps.

    Ties go to the mask with fewer groups (fewer sensors), then to the lower bits.
    """
    maps = found["studies"]
    out = []
    for who, learners in (("dqn", ("dqn",)), ("ppo", ("ppo",)), ("both", LEARNERS)):
        for held in maps:
            others = [m for m in maps if m != held]
            chosen = min(
                found["masks"],
                key=lambda r: (_worst(r, learners, others), r["groups"], r["bits"]),
            )
            out.append(
                {
                    "learner": who,
                    "left_out": held,
                    "mask": chosen["mask"],
                    "worst_on_others": _worst(chosen, learners, others),
                    "behind_on_left_out": _worst(chosen, learners, [held]),
                }
            )
    return out


def _pct(x: float) -> str:
    return f"{100 * x:,.0f} %" if x >= 1 else f"{100 * x:.1f} %"


def table(found: dict[str, Any], top: int) -> list[str]:
    """Markdown: the masks with the smallest worst shortfall over both learners."""
    names = found["studies"]
    head = ["mask", "groups"] + [f"{a.upper()} {n}" for a in LEARNERS for n in names]
    lines = [
        "| " + " | ".join([*head, "worst, IDQN", "worst, IPPO", "worst, both"]) + " |",
        "|" + "---|" * (len(head) + 3),
    ]
    ranked = sorted(found["masks"], key=lambda r: (r["worst_both"], r["groups"]))
    for r in ranked[:top]:
        cells = [r["mask"], str(r["groups"])]
        cells += [_pct(r["behind"][a][n]) for a in LEARNERS for n in names]
        cells += [_pct(r["worst"][a]) for a in LEARNERS] + [_pct(r["worst_both"])]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", action="append", type=Path)
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--leave-one-out", action="store_true")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    studies = args.study or [Path("runs/validity") / s for s in STUDIES]
    for s in studies:
        if not s.is_dir():
            print(f"across_maps: {s} is not a study folder", file=sys.stderr)
            return 2
    if len(studies) < 2:
        print("across_maps: give at least two --study folders", file=sys.stderr)
        return 2
    found = across(studies)
    if args.leave_one_out:
        rows = leave_one_out(found)
        if args.json:
            print(json.dumps(rows, indent=1))
            return 0
        print(
            "| learner | map left out | mask chosen on the others | worst there "
            "| behind on the map left out |"
        )
        print("|---|---|---|---|---|")
        for r in rows:
            print(
                f"| {r['learner']} | {r['left_out']} | {r['mask']} | "
                f"{_pct(r['worst_on_others'])} | {_pct(r['behind_on_left_out'])} |"
            )
    elif args.json:
        print(json.dumps(found, indent=1))
    else:
        print("\n".join(table(found, args.top)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
