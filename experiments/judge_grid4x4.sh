#!/usr/bin/env bash
# Judge every scorer on grid4x4, the map judged blind (docs/validity_protocol.md), once,
# from committed data only: the truth's logs in runs/validity/grid4x4 and the scorers'
# stores in runs/. It refuses to run until the truth is complete, every frozen store
# holds every mask at its budget, what --prepare made is there, all of it is committed
# (no background job writing, no WAL left), and the protocol marks no scorer "not
# frozen". It writes every output into a scratch folder first and marks the
# predictions there (`--require-all`: a scorer or mask a rule needs must be in the
# outputs); only when all of that succeeded are the files copied into docs/ and the
# results printed. A failure before that leaves docs/ as it was and prints no result.
#
# usage: experiments/judge_grid4x4.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
TSCOBS=${TSCOBS:-.venv/bin/tscobs}

$PY - <<'PY'
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, "experiments")
from status import store  # noqa: E402  (counts rows per mask; reads no value)

problems = []
study = Path("runs/validity/grid4x4")
for algo in ("dqn", "ppo"):
    for bits in range(1, 32):
        for seed in (0, 1):
            log = study / f"{algo}-{bits:05b}" / f"seed-{seed}" / "log.csv"
            # Only the number of rows is read here: no value of the truth.
            if not log.is_file() or len(pd.read_csv(log, usecols=["episode"])) < 100:
                problems.append(f"{log} is missing or has fewer than 100 episodes")
protocol = Path("docs/validity_protocol.md").read_text()
if re.search(r"<!--[^>]*not\s+(yet\s+)?frozen", protocol, re.IGNORECASE):
    problems.append("docs/validity_protocol.md still marks a scorer 'not frozen'")
for name, per_mask in (("grid4x4_softmax50.sqlite", 100),
                       ("grid4x4_standardized.sqlite", 50)):
    found = store(name, per_mask, 32)
    if found is None:
        problems.append(f"runs/{name} does not exist (experiments/background.sh scores)")
    elif found["masks"] < found["of"]:
        problems.append(
            f"runs/{name} holds {found['masks']} of {found['of']} masks at "
            f"{per_mask} policies (experiments/background.sh scores)"
        )
    wal = Path(f"runs/{name}-wal")
    if wal.is_file() and wal.stat().st_size > 0:
        problems.append(f"{wal} is not folded in (experiments/commit_progress.sh)")
# What --prepare made, so that the judgment trains and rolls out nothing.
for algo in ("dqn", "ppo"):
    scores = study / "oneshot" / f"{algo}-200" / "seed-0" / "scores-waiting_time-k1.json"
    if not scores.is_file():
        problems.append(f"{scores} does not exist (experiments/background.sh scores)")
if not list(study.glob("relevance-*-100.json")):
    problems.append("the relevance scores are missing (experiments/background.sh scores)")
# Committed data only: nothing under runs/ that the judgment reads may differ from
# what is committed (git status shows no value, only paths).
changed = subprocess.run(
    ["git", "status", "--porcelain", "--", "runs/validity/grid4x4",
     "runs/validity/ingolstadt7", "runs/validity/cologne8",
     "runs/grid4x4_softmax50.sqlite", "runs/grid4x4_standardized.sqlite"],
    capture_output=True, text=True, check=True,
).stdout.splitlines()
if changed:
    problems.append(
        f"{len(changed)} paths it reads are not committed, e.g. {changed[0][3:]} "
        "(stop the background jobs, then experiments/commit_progress.sh)"
    )
running = subprocess.run(
    ["pgrep", "-f", "validity_train.py grid4x4|validate grid4x4"],
    capture_output=True, text=True,
).stdout.split()
if running:
    problems.append(f"{len(running)} background jobs on grid4x4 are still running")
if problems:
    print(f"judge_grid4x4: not yet: {problems[0]} ({len(problems)} problems)",
          file=sys.stderr)
    sys.exit(2)
PY

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# The frozen scorers of docs/validity_protocol.md, judged once.
JUDGE=(validate grid4x4 --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir runs/validity/grid4x4 --no-train
    --family policy=softmax,temperature=50 --policies 100 --rollouts 1
    --db runs/grid4x4_softmax50.sqlite --cut --executor stored
    --transfer runs/validity/ingolstadt7 --transfer runs/validity/cologne8
    --oneshot 200:1:3)
$TSCOBS "${JUDGE[@]}" --csv "$out/validity_grid4x4.csv" \
    --plot "$out/validity_grid4x4_dqn.png" > "$out/judgment.txt"
$TSCOBS "${JUDGE[@]}" --json -q > "$out/validity_grid4x4.json"
# The same scorers' plot for IPPO (--plot draws the first learner's).
PPO=(validate grid4x4 --algo ppo "${JUDGE[@]:6}")
$TSCOBS "${PPO[@]}" -q --plot "$out/validity_grid4x4_ppo.png" > /dev/null
{
    echo "["
    $PY experiments/halving_judge.py grid4x4-dqn --json
    echo ","
    $PY experiments/halving_judge.py grid4x4-ppo --json
    echo "]"
} > "$out/validity_grid4x4_halving.json"
# Scorer 2, the standardized tail, from its own store (its budget differs).
STANDARDIZED=(validate grid4x4 --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir runs/validity/grid4x4 --no-train --relevance-episodes 0
    --family policy=softmax,temperature=1.47,standardize=3 --policies 50 --rollouts 1
    --db runs/grid4x4_standardized.sqlite --cut --executor stored)
$TSCOBS "${STANDARDIZED[@]}" --csv "$out/validity_grid4x4_standardized.csv" \
    > "$out/standardized.txt"
$TSCOBS "${STANDARDIZED[@]}" --json -q > "$out/validity_grid4x4_standardized.json"
# Every prediction held or missed, by the protocol's rules (no judgment left to make);
# a prediction that cannot be judged stops the script here, before docs/ is touched.
MARK=(experiments/predictions_grid4x4.py --validate "$out/validity_grid4x4.json"
    --standardized "$out/validity_grid4x4_standardized.json"
    --halving "$out/validity_grid4x4_halving.json")
$PY "${MARK[@]}" --json --require-all > "$out/validity_grid4x4_predictions.json"

cp "$out"/validity_grid4x4* docs/
cat "$out/judgment.txt" "$out/standardized.txt"
$PY experiments/halving_judge.py grid4x4-dqn
$PY experiments/halving_judge.py grid4x4-ppo
$PY experiments/predictions_grid4x4.py
# docs/validity.md's one-table rows for grid4x4, to paste in.
$PY experiments/predictions_grid4x4.py --rows "grid4x4 (judged blind)"
# ... and every scorer judged, for grid4x4's own section.
$PY experiments/predictions_grid4x4.py --scorers
