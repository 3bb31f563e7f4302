"""Does a 30-minute screening horizon decide as the full hour does? (issue 16)

Replays, from the committed stores only (no simulation), the first step of the
softmax-50 climb on ingolstadt7 (start: all five groups; its five neighbours each drop
one group) at two horizons:

* the full hour, runs/ingolstadt7_softmax50.sqlite (500 policies per mask);
* the first 30 minutes (``-o end_time=59400``), runs/ingolstadt7_softmax50_30min.sqlite
  (150 policies per neighbour, 200 for the start).

Both stores use the same seeds, so policy k of a mask meets the same traffic and draws
the same actions in both for the first 30 minutes. For each horizon and budget it prints
each neighbour's paired test against the start (one-sided: is the neighbour's tail the
greater?), with its 95 % CI and Holm-adjusted p-value, and the step's decision (the
best significant neighbour, else none). Then how the two horizons agree: the rank
correlation of the six masks' tail means, and per mask the overlap of the two tails
and the rank correlation of the policies' returns (whole episodes only).

usage: python experiments/screening.py [--json]
"""

from __future__ import annotations

import argparse
import json
import sqlite3
from typing import Any

import numpy as np
from scipy import stats as sps

from tscobs import stats
from tscobs.engine.evaluation import Budget, Runtime, TailTest, compare
from tscobs.problems.registry import make_problem
from tscobs.stats.tails import tail_size
from tscobs.store import Store

OPTIONS = {
    "groups": "phase+approach+wait+queue+speed",
    "policy": "softmax",
    "temperature": 50,
}
START = "11111"
NEIGHBOURS = ("01111", "10111", "11011", "11101", "11110")
HORIZONS = {
    "60 min": ("runs/ingolstadt7_softmax50.sqlite", {}),
    "30 min": ("runs/ingolstadt7_softmax50_30min.sqlite", {"end_time": 59400}),
}
TAIL = 0.15
ALPHA = 0.05


def step(horizon: str, n: int) -> dict[str, Any]:
    """The climb's first step at ``horizon`` on the first ``n`` policies."""
    # Read only: a replay must not change a committed store (not even add a table).
    with Store(HORIZONS[horizon][0], readonly=True) as store:
        return _step(horizon, n, store)


def _step(horizon: str, n: int, store: Store) -> dict[str, Any]:
    _, extra = HORIZONS[horizon]
    problem = make_problem("ingolstadt7", {**OPTIONS, **extra})
    rows = []
    for nb in NEIGHBOURS:
        cmp = compare(
            problem,
            [nb, START],
            Budget(n, 1, 0, TAIL),
            runtime=Runtime(executor="stored", store=store),
            tail_test=TailTest("paired"),
        )
        first, other = cmp.rows
        r = other.test
        assert r is not None
        rows.append(
            {
                "mask": nb,
                "tail_mean": first.tail_mean,
                "diff": r.difference,
                "ci": [r.ci_low, r.ci_high],
                "p": r.p_value,
            }
        )
    adjusted = stats.adjust([row["p"] for row in rows], "holm")
    for row, p in zip(rows, adjusted, strict=True):
        row["p_holm"] = p
    significant = [row for row in rows if row["p_holm"] < ALPHA]
    best = max(significant, key=lambda row: row["diff"]) if significant else None
    move = best["mask"] if best else None
    start = compare(
        problem,
        [START, NEIGHBOURS[0]],
        Budget(n, 1, 0, TAIL),
        runtime=Runtime(executor="stored", store=store),
    ).rows[0]
    return {
        "horizon": horizon,
        "policies": n,
        "start_tail_mean": start.tail_mean,
        "neighbours": rows,
        "move": move,
    }


def returns(horizon: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per mask: (policy index, return) of its whole (uncut) stored episodes."""
    path, _ = HORIZONS[horizon]
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    kinds = con.execute("SELECT COUNT(DISTINCT fingerprint) FROM rollouts").fetchone()
    assert kinds == (1,), f"{path} holds rollouts of several settings"
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for mask in (START, *NEIGHBOURS):
        got = con.execute(
            "SELECT policy, return, metrics FROM rollouts WHERE mask = ? "
            "ORDER BY policy",
            (mask,),
        ).fetchall()
        whole = [(p, r) for p, r, m in got if not json.loads(m or "{}").get("cut")]
        out[mask] = (
            np.array([p for p, _ in whole], dtype=int),
            np.array([r for _, r in whole], dtype=float),
        )
    con.close()
    return out


def agreement(n: int) -> dict[str, Any]:
    """How the 30-minute horizon's returns agree with the hour's, on ``n`` policies."""
    full, short = returns("60 min"), returns("30 min")
    k = tail_size(n, TAIL)
    per_mask = {}
    for mask in (START, *NEIGHBOURS):
        fp, fr = full[mask]
        sp_, sr = short[mask]
        fp, fr = fp[fp < n], fr[fp < n]
        # The hour's tail (its top k policies; every one is whole in the full store).
        tail_full = set(fp[np.argsort(-fr, kind="stable")[:k]].tolist())
        # The 30-minute tail: its top k, all whole (cut episodes are below them).
        keep = sp_ < n
        tail_short = set(sp_[keep][np.argsort(-sr[keep], kind="stable")[:k]].tolist())
        both = np.intersect1d(fp, sp_[keep])
        rho = sps.spearmanr(
            fr[np.searchsorted(fp, both)], sr[keep][np.searchsorted(sp_[keep], both)]
        ).statistic
        per_mask[mask] = {
            "tail_overlap": len(tail_full & tail_short) / k,
            "spearman_whole": float(rho),
            "whole_in_both": len(both),
        }
    return {"policies": n, "tail_size": k, "masks": per_mask}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    steps = [step("30 min", 150), step("60 min", 150), step("60 min", 500)]
    masks = (START, *NEIGHBOURS)

    def means(s: dict[str, Any]) -> list[float]:
        by = {row["mask"]: row["tail_mean"] for row in s["neighbours"]}
        return [s["start_tail_mean"], *(by[m] for m in NEIGHBOURS)]

    ranks = {
        "30 min@150 vs 60 min@150": float(
            sps.spearmanr(means(steps[0]), means(steps[1])).statistic
        ),
        "30 min@150 vs 60 min@500": float(
            sps.spearmanr(means(steps[0]), means(steps[2])).statistic
        ),
        "60 min@150 vs 60 min@500": float(
            sps.spearmanr(means(steps[1]), means(steps[2])).statistic
        ),
    }
    report = {
        "steps": steps,
        "mask_rank_spearman": ranks,
        "agreement": agreement(150),
        "masks": list(masks),
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    for s in steps:
        print(
            f"\n{s['horizon']}, {s['policies']} policies: start {START} tail mean "
            f"{s['start_tail_mean']:,.0f}; move: {s['move'] or 'none'}"
        )
        print(
            "  mask   tail mean     diff vs start   95% CI                 p       "
            "p_holm"
        )
        for row in s["neighbours"]:
            lo, hi = row["ci"]
            print(
                f"  {row['mask']}  {row['tail_mean']:>12,.0f}  {row['diff']:>12,.0f}  "
                f"[{lo:>9,.0f}, {hi:>9,.0f}]  {row['p']:.4f}  {row['p_holm']:.4f}"
            )
    print("\nrank correlation of the six masks' tail means:")
    for label, rho in ranks.items():
        print(f"  {label}: {rho:+.3f}")
    a = report["agreement"]
    print(f"\nper mask, first {a['policies']} policies (tail of {a['tail_size']}):")
    for mask, row in a["masks"].items():
        print(
            f"  {mask}: tails overlap {row['tail_overlap']:.0%}, Spearman of whole "
            f"returns {row['spearman_whole']:+.3f} over {row['whole_in_both']} policies"
        )


if __name__ == "__main__":
    main()
