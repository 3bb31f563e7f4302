"""Judge every stored result again under the calibrated default, with no new rollouts.

Usage: python experiments/rejudge.py [--out docs/rejudged.json]

For each earlier study (Fig. 3, the grid-world climb, Table 2, the softmax-50 climb,
Fig. 5b, the literature table, the quick preset and its cheapest masks) it replays the
decisions from the committed stores (traffic) or from deterministic re-evaluation into
a scratch store (grid world, Paddle: seconds), under the paper's rule (Welch, no
correction) and the new default (paired test, Holm's correction), at tails 5, 15, 25
and 50 %. A traffic store is only read: a replay that would need a mask the store does
not hold is reported as such, never computed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shutil
import tempfile
from pathlib import Path
from typing import Any

import tscobs
from tscobs.errors import TscobsError
from tscobs.problems.registry import make_problem
from tscobs.studies.costs import DEFAULT_SENSORS, cheapest_adequate

TAILS = (0.05, 0.15, 0.25, 0.5)
RULES = {"old": ("welch", "none"), "new": ("paired", "holm")}


def _copy(store: str) -> str:
    # Replays read a copy: the committed store is not even opened for writing.
    folder = tempfile.mkdtemp(prefix="rejudge-")
    target = Path(folder) / Path(store).name
    shutil.copyfile(store, target)
    return str(target)


def _climb(problem: Any, start: Any, budget: dict[str, Any], store: str, runner: Any):
    out = {}
    for tail in TAILS:
        for rule, (test, correction) in RULES.items():
            if rule == "old" and tail != budget["tail"]:
                continue
            key = f"{rule} tail {tail:g}"
            try:
                result = tscobs.hill_climb(
                    problem,
                    start,
                    tscobs.Budget(budget["policies"], budget["rollouts"], 0, tail),
                    tscobs.ClimbRule(test=test, correction=correction, design="fixed"),
                    tscobs.Runtime(executor=runner, store=store),
                )
            except TscobsError as error:
                out[key] = {"error": str(error)}
                continue
            entry: dict[str, Any] = {
                "best": result.best.bitstring,
                "moved": result.n_moved,
                "climbs": len(result.climbs),
                "n_evaluated": result.n_evaluated,
            }
            if len(result.climbs) == 1:
                entry["path"] = [
                    (s.mask.bitstring, s.p_value, s.p_adjusted) for s in result.path
                ]
                entry["trials"] = [
                    [(t.mask.bitstring, t.p_value, t.p_adjusted) for t in s.trials]
                    for s in result.path
                ]
            else:
                entry["counts"] = {m.bitstring: c for m, c in result.counts.items()}
            out[key] = entry
    return out


def _compare(problem: Any, masks: list[str], budget: dict[str, Any], store, runner):
    out = {}
    for tail in TAILS:
        for rule, (test, _) in RULES.items():
            if rule == "old" and tail != budget["tail"]:
                continue
            try:
                comparison = tscobs.compare(
                    problem,
                    masks,
                    tscobs.Budget(budget["policies"], budget["rollouts"], 0, tail),
                    runtime=tscobs.Runtime(executor=runner, store=store),
                    tail_test=tscobs.TailTest(test),
                )
            except TscobsError as error:
                out[f"{rule} tail {tail:g}"] = {"error": str(error)}
                continue
            out[f"{rule} tail {tail:g}"] = {
                row.mask.bitstring: {
                    "tail_mean": row.tail_mean,
                    "p": row.p_value,
                    "ci": None
                    if row.test is None
                    else [row.test.ci_low, row.test.ci_high],
                }
                for row in comparison.rows
            }
    return out


def _literature(store: str) -> dict[str, Any]:
    from tscobs.studies.literature import CATALOGUE, DEFAULT_BUDGET, GROUPS, rank

    problem = make_problem(
        "ingolstadt7",
        {
            "groups": "+".join(GROUPS),
            "end_time": 58200,
            "policy": "softmax",
            "temperature": 10,
        },
    )
    out = {}
    for tail in TAILS:
        for rule, (test, _) in RULES.items():
            if rule == "old" and tail != 0.25:
                continue
            try:
                ranking = rank(
                    problem,
                    CATALOGUE,
                    # The old form's numbers on the ranking's own budget (10 a task).
                    dataclasses.replace(DEFAULT_BUDGET, n_policies=100, tail=tail),
                    runtime=tscobs.Runtime(executor="stored", store=store),
                    tail_test=tscobs.TailTest(test),
                )
            except TscobsError as error:
                out[f"{rule} tail {tail:g}"] = {"error": str(error)}
                continue
            out[f"{rule} tail {tail:g}"] = [
                {
                    "keys": ",".join(r.keys),
                    "bits": r.mask.bitstring,
                    "tail_mean": r.tail_mean,
                    "p": r.p_value,
                }
                for r in ranking.rows
            ]
    return out


def _cheapest(problem: Any, store: str) -> dict[str, Any]:
    out = {}
    for rule, (test, correction) in RULES.items():
        result = tscobs.hill_climb(
            problem,
            "all",
            tscobs.Budget(40, 1, 0, 0.25, batch_size=5),
            tscobs.ClimbRule(test=test, correction=correction, design="fixed"),
            tscobs.Runtime(executor="stored", store=store),
        )
        choice = cheapest_adequate(
            result.evaluations, DEFAULT_SENSORS, test=test, best=result.best
        )
        out[rule] = {
            "search": result.best.bitstring,
            "cheapest": choice.cheapest.bitstring,
            "p": choice.p_values[choice.cheapest],
            "path": [(s.mask.bitstring, s.p_value, s.p_adjusted) for s in result.path],
            "n_evaluated": result.n_evaluated,
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/rejudged.json")
    args = parser.parse_args()
    scratch = str(Path(tempfile.mkdtemp(prefix="rejudge-")) / "scratch.sqlite")
    report: dict[str, Any] = {}

    grid = make_problem("gridworld")
    fig3 = {"policies": 1000, "rollouts": 10, "tail": 0.15}
    report["fig3"] = _compare(
        grid, ["x+y", "x", "y", "none", "x+y+t"], fig3, scratch, None
    )
    report["gridworld climb"] = _climb(grid, "all", fig3, scratch, None)
    report["gridworld every"] = _climb(grid, "every", fig3, scratch, None)
    table2 = {"policies": 500, "rollouts": 5, "tail": 0.15}
    for variant in ("baseline", "hard"):
        paddle = make_problem("paddle", {"variant": variant})
        report[f"table2 {variant}"] = _climb(
            paddle, "every", table2, scratch, "process"
        )

    softmax = make_problem(
        "ingolstadt7",
        {
            "groups": "phase+approach+wait+queue+speed",
            "policy": "softmax",
            "temperature": 50,
        },
    )
    store = _copy("runs/ingolstadt7_softmax50.sqlite")
    full = {"policies": 500, "rollouts": 1, "tail": 0.15}
    report["softmax50 climb"] = _climb(softmax, "all", full, store, "stored")
    report["fig5b"] = _compare(softmax, ["10110", "11111"], full, store, "stored")
    linear = make_problem(
        "ingolstadt7", {"groups": "phase+approach+wait+queue+speed", "policy": "linear"}
    )
    report["linear full step 1 (partial)"] = _compare(
        linear,
        ["11111", "01111"],
        full,
        _copy("runs/ingolstadt7_full.sqlite"),
        "stored",
    )
    report["literature"] = _literature(_copy("runs/ingolstadt7_literature.sqlite"))
    quick = _copy("runs/ingolstadt7_quick.sqlite")
    for name, opts in (
        ("linear", {}),
        ("softmax10", {"policy": "softmax", "temperature": 10}),
    ):
        problem = make_problem(
            "ingolstadt7",
            {
                "groups": "phase+approach+wait+queue+speed",
                "policy": "linear",
                "end_time": 58200,
                **opts,
            },
        )
        report[f"quick {name}"] = _climb(
            problem,
            "all",
            {"policies": 40, "rollouts": 1, "tail": 0.25},
            quick,
            "stored",
        )
        report[f"cheapest quick {name}"] = _cheapest(problem, quick)
    Path(args.out).write_text(json.dumps(report, indent=1, default=str))
    print(json.dumps(report, indent=1, default=str))


if __name__ == "__main__":
    main()
