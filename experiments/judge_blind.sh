#!/usr/bin/env bash
# Judge every frozen scorer on one of issue 41's blind maps (cologne1, ingolstadt1,
# cologne3, grid3x3), once, from committed data only (docs/validity_protocol.md,
# "Round two"). It refuses to run until the map's truth is complete, the prepared
# runs (one-training scores, relevance episodes) and both confirmations are there,
# all of it is committed, no background job works on the map, and the protocol marks
# no scorer "not frozen". Every output goes to a scratch folder first; only when all
# of it succeeded is it copied into docs/ (docs/blind_MAP*) and printed. A failure
# before that leaves docs/ as it was and prints no result.
#
# usage: experiments/judge_blind.sh MAP
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
TSCOBS=${TSCOBS:-.venv/bin/tscobs}
MAP=${1:?usage: experiments/judge_blind.sh MAP (cologne1, ingolstadt1, cologne3, grid3x3)}
case $MAP in
    cologne1|ingolstadt1|cologne3) PROBLEM=$MAP ;;
    grid3x3) PROBLEM=networks/grid3x3 ;;
    *) echo "judge_blind: $MAP is not one of the blind maps" >&2; exit 2 ;;
esac
STUDY=runs/validity/$MAP

MAP=$MAP $PY - <<'PY'
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd

name = os.environ["MAP"]
study = Path("runs/validity") / name
problems = []
for algo in ("dqn", "ppo"):
    for bits in range(1, 32):
        for seed in (0, 1):
            log = study / f"{algo}-{bits:05b}" / f"seed-{seed}" / "log.csv"
            # Only the number of rows is read here: no value of the truth.
            if not log.is_file() or len(pd.read_csv(log, usecols=["episode"])) < 100:
                problems.append(f"{log} is missing or has fewer than 100 episodes")
    scores = study / "oneshot" / f"{algo}-200" / "seed-0" / "scores-waiting_time-k1.json"
    if not scores.is_file():
        problems.append(f"{scores} does not exist (experiments/background.sh blind)")
    record = study / f"confirm-{algo}" / "search.json"
    try:
        confirmation = json.loads(record.read_text())["confirmation"]
        if len(confirmation["masks"]) != 5 or confirmation["seed"] != 2:
            problems.append(f"{record} is not the frozen confirmation (5 masks, seed 2)")
    except (OSError, ValueError, KeyError, TypeError):
        problems.append(f"{record} is missing (experiments/background.sh blind)")
if not list(study.glob("relevance-*-100.json")):
    problems.append("the relevance scores are missing (experiments/background.sh blind)")
protocol = Path("docs/validity_protocol.md").read_text()
if re.search(r"<!--[^>]*not\s+(yet\s+)?frozen", protocol, re.IGNORECASE):
    problems.append("docs/validity_protocol.md still marks a scorer 'not frozen'")
reads = [str(study), "runs/validity/ingolstadt7", "runs/validity/cologne8",
         "runs/validity/grid4x4", "tscobs/validity/atlas.json"]
if name == "grid3x3":
    reads.append("networks/grid3x3")
changed = subprocess.run(["git", "status", "--porcelain", "--", *reads],
                         capture_output=True, text=True, check=True).stdout.splitlines()
if changed:
    problems.append(
        f"{len(changed)} paths it reads are not committed, e.g. {changed[0][3:]} "
        "(stop the background jobs, then experiments/commit_progress.sh)"
    )
running = subprocess.run(["pgrep", "-f", f"validity_train.py.*{name}|validate .*{name}"
                          f"|search .*{name}"], capture_output=True, text=True).stdout
if running.split():
    problems.append(f"{len(running.split())} background jobs on {name} are running")
if problems:
    print(f"judge_blind: {name} not yet: {problems[0]} ({len(problems)} problems)",
          file=sys.stderr)
    sys.exit(2)
PY

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Scorers 3, 5, 6 and 7 of the protocol.
JUDGE=(validate "$PROBLEM" --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir "$STUDY" --no-train --family none --no-store
    --transfer runs/validity/ingolstadt7 --transfer runs/validity/cologne8
    --transfer runs/validity/grid4x4 --oneshot 200:1:3)
$TSCOBS "${JUDGE[@]}" --csv "$out/blind_$MAP.csv" > "$out/judgment.txt"
$TSCOBS "${JUDGE[@]}" --json -q > "$out/blind_$MAP.json"
# Scorer 4: the three halving schedules, replayed on copies of the truth's logs.
{
    echo "["
    $PY experiments/halving_judge.py "$MAP-dqn" --json
    echo ","
    $PY experiments/halving_judge.py "$MAP-ppo" --json
    echo "]"
} > "$out/blind_${MAP}_halving.json"
# Scorers 1 and 2: the prior (free, from the shipped atlas) and its committed
# confirmation, each chosen mask's regret read from the validate output's truth.
for algo in dqn ppo; do
    $TSCOBS search "$PROBLEM" --scorer prior --algo "$algo" --json > "$out/prior-$algo.json"
done
MAP=$MAP OUT=$out $PY - <<'PY'
import json
import os
from pathlib import Path

from scipy.stats import spearmanr

name, out = os.environ["MAP"], Path(os.environ["OUT"])
judged = json.loads((out / f"blind_{name}.json").read_text())
metric = judged["metric"]
result = {}
for algo in ("dqn", "ppo"):
    truth = {r["bits"]: r[metric] for r in judged["truth"] if r["learner"] == algo}
    best = min(truth.values())
    prior = json.loads((out / f"prior-{algo}.json").read_text())
    record = Path("runs/validity") / name / f"confirm-{algo}" / "search.json"
    confirmed = json.loads(record.read_text())
    ranking = prior["prior"]["ranking"]
    rho = spearmanr([r["score"] for r in ranking], [truth[r["bits"]] for r in ranking])
    result[algo] = {
        "best_truth": best,
        "prior": {
            "chosen": prior["best_bits"],
            "regret_share": truth[prior["best_bits"]] / best - 1,
            "spearman": float(rho.statistic),
            "cost_training_runs": 0.0,
            "ranking": ranking,
        },
        "prior+confirm": {
            "chosen": confirmed["best_bits"],
            "regret_share": truth[confirmed["best_bits"]] / best - 1,
            "cost_training_runs": confirmed["cost"]["training_runs"],
            "confirmation": confirmed["confirmation"],
        },
    }
(out / f"blind_{name}_prior.json").write_text(json.dumps(result, indent=1) + "\n")
PY

cp "$out"/blind_"$MAP"* docs/
cat "$out/judgment.txt"
$PY experiments/halving_judge.py "$MAP-dqn"
$PY experiments/halving_judge.py "$MAP-ppo"
$PY - "$MAP" <<'PY'
import json
import sys

name = sys.argv[1]
found = json.load(open(f"docs/blind_{name}_prior.json"))
for algo, scorers in found.items():
    for scorer in ("prior", "prior+confirm"):
        s = scorers[scorer]
        print(f"{name} {algo} {scorer}: {s['chosen']} {s['regret_share']:.1%} behind "
              f"the best, {s['cost_training_runs']:g} training runs"
              + (f", Spearman {s['spearman']:+.2f}" if "spearman" in s else ""))
PY
