"""Judge successive halving against a validity study's ground truth (issue 18).

Replays ``tscobs search PROBLEM --scorer train`` on a copy of a committed validity
study (its logs only), so no episode is trained: every rung of a halving whose
``--max-episodes`` is the study's is a prefix of the study's runs with the same seeds.
The candidates are the study's masks with every seed finished. For each schedule it
prints the returned mask, its trained value and rank, its regret against the best
trained mask (absolute, and as a share of the best's magnitude), and its cost in
episodes against training every candidate to the end.

usage: python experiments/halving_judge.py STUDY [--json]
       STUDY: gridworld-dqn, gridworld-ppo, paddle, paddle-hard, ingolstadt7-dqn,
              ingolstadt7-ppo, cologne8-dqn, cologne8-ppo, grid4x4-dqn,
              grid4x4-ppo, and MAP-dqn, MAP-ppo for the blind maps cologne1,
              ingolstadt1, cologne3 and grid3x3
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import tempfile
from pathlib import Path
from typing import Any

from tscobs.problems.registry import make_problem
from tscobs.train.halving import successive_halving
from tscobs.train.runner import make_settings
from tscobs.train.settings import Halving, Learner, ProblemRecord
from tscobs.validity.runs import HIGHER_IS_BETTER, ground_truth, trainable
from tscobs.validity.scorers import competition_rank

ROOT = Path(__file__).resolve().parents[1] / "runs" / "validity"

# The traffic schedules, fixed on ingolstadt7 in session 6 and reused unchanged on the
# held-out map.
TRAFFIC_SCHEDULES = [(6, 2.0), (11, 3.0), (10, 2.0)]

# study: (folder, problem, options, learner, seeds, episodes, metric, schedules)
# A schedule is (min episodes, eta); every one uses the study's episodes as its max.
STUDIES: dict[str, tuple[Any, ...]] = {
    "gridworld-dqn": (
        "gridworld",
        "gridworld",
        {},
        "dqn",
        5,
        200,
        "return",
        [(25, 2.0), (50, 2.0), (13, 2.0)],
    ),
    "gridworld-ppo": (
        "gridworld",
        "gridworld",
        {},
        "ppo",
        5,
        1000,
        "return",
        [(125, 2.0), (250, 2.0)],
    ),
    "paddle": (
        "paddle",
        "paddle",
        {"variant": "baseline"},
        "dqn",
        3,
        300,
        "return",
        [(32, 2.0), (18, 2.0), (33, 3.0)],
    ),
    "paddle-hard": (
        "paddle-hard",
        "paddle",
        {"variant": "hard"},
        "dqn",
        3,
        300,
        "return",
        [(32, 2.0), (18, 2.0), (33, 3.0)],
    ),
    "ingolstadt7-dqn": (
        "ingolstadt7",
        "ingolstadt7",
        {},
        "dqn",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
    "ingolstadt7-ppo": (
        "ingolstadt7",
        "ingolstadt7",
        {},
        "ppo",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
    # The held-out map (not tuned on).
    "cologne8-dqn": (
        "cologne8",
        "cologne8",
        {},
        "dqn",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
    "cologne8-ppo": (
        "cologne8",
        "cologne8",
        {},
        "ppo",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
    # The third map, judged blind (docs/validity_protocol.md): run only by
    # experiments/judge_grid4x4.sh, once its truth is complete.
    "grid4x4-dqn": (
        "grid4x4",
        "grid4x4",
        {},
        "dqn",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
    "grid4x4-ppo": (
        "grid4x4",
        "grid4x4",
        {},
        "ppo",
        2,
        100,
        "waiting_time",
        TRAFFIC_SCHEDULES,
    ),
}
# Issue 41's four maps, judged blind with the same schedules (validity_protocol.md):
# run only by experiments/judge_blind.sh MAP, once the map's truth is complete.
BLIND = {
    "cologne1": "cologne1",
    "ingolstadt1": "ingolstadt1",
    "cologne3": "cologne3",
    "grid3x3": "networks/grid3x3",
}
for _map, _problem in BLIND.items():
    for _algo in ("dqn", "ppo"):
        STUDIES[f"{_map}-{_algo}"] = (
            _map,
            _problem,
            {},
            _algo,
            2,
            100,
            "waiting_time",
            TRAFFIC_SCHEDULES,
        )


def _copy_logs(source: Path, target: Path) -> None:
    """The study's settings and logs, without checkpoints or models."""
    for path in sorted(source.glob("*/settings.json")) + sorted(
        source.glob("*/seed-*/log.csv")
    ):
        dest = target / path.relative_to(source)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, dest)


def judge(name: str) -> dict[str, Any]:
    folder, problem_name, options, algo, n_seeds, episodes, metric, plans = STUDIES[
        name
    ]
    problem = make_problem(problem_name, options)
    study = ROOT / folder
    truth = ground_truth(
        study, algo, trainable(problem), metric=metric, episodes=episodes
    )
    complete = sorted(
        (m for m, t in truth.items() if len(t.seeds) == n_seeds),
        key=lambda m: m.bitstring,
    )
    sign = 1.0 if HIGHER_IS_BETTER[metric] else -1.0
    ranked = sorted(complete, key=lambda m: -sign * truth[m].mean)
    best = ranked[0]
    rows = []
    for min_episodes, eta in plans:
        with tempfile.TemporaryDirectory() as scratch:
            _copy_logs(study, Path(scratch))
            halving = Halving(
                Learner(algo, make_settings(algo)),
                min_episodes=min_episodes,
                max_episodes=episodes,
                eta=eta,
                seeds=range(n_seeds),
                metric=metric,
                record=ProblemRecord(problem_name, options),
            )
            result = successive_halving(problem, complete, halving, scratch)
        assert result.trained == 0, "a replay must not train"
        chosen = result.best
        regret = sign * (truth[best].mean - truth[chosen].mean) + 0.0  # no -0.0
        rows.append(
            {
                "min_episodes": min_episodes,
                "eta": eta,
                "rungs": [r.episodes for r in result.rungs],
                "last_rung_masks": len(result.rungs[-1].scores),
                "chosen": chosen.bitstring,
                "chosen_value": truth[chosen].mean,
                "chosen_rank": competition_rank(
                    chosen, {m: truth[m] for m in complete}, sign
                ),
                "regret": regret,
                "regret_share": regret / abs(truth[best].mean)
                if truth[best].mean
                else math.nan,
                "episodes": result.episodes,
                "episodes_full": result.episodes_full,
                "cost": result.episodes / result.episodes_full,
            }
        )
    return {
        "study": name,
        "learner": algo,
        "metric": metric,
        "masks": len(complete),
        "seeds": n_seeds,
        "episodes": episodes,
        "best": best.bitstring,
        "best_value": truth[best].mean,
        "worst_value": truth[ranked[-1]].mean,
        "halvings": rows,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=sorted(STUDIES))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    report = judge(args.study)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(
        f"{report['study']}: {report['masks']} masks x {report['seeds']} seeds x "
        f"{report['episodes']} episodes ({report['learner']}, {report['metric']}); "
        f"best trained {report['best']} {report['best_value']:.3f}, worst "
        f"{report['worst_value']:.3f}"
    )
    print(
        "  min  eta  rungs                     chosen  value     rank  regret (share)"
        "      episodes (cost)"
    )
    for r in report["halvings"]:
        rungs = ",".join(str(e) for e in r["rungs"])
        print(
            f"  {r['min_episodes']:>3}  {r['eta']:>3g}  {rungs:<24}  {r['chosen']}  "
            f"{r['chosen_value']:>8.3f}  {r['chosen_rank']:>4}  {r['regret']:>7.3f} "
            f"({r['regret_share']:>5.1%})  {r['episodes']:>7,} of "
            f"{r['episodes_full']:,} ({r['cost']:.2f})"
        )


if __name__ == "__main__":
    main()
