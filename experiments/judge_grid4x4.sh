#!/usr/bin/env bash
# Judge every scorer on grid4x4, the map judged blind (docs/validity_protocol.md), once,
# from committed data only: the truth's logs in runs/validity/grid4x4 and the scorers'
# stores in runs/. It refuses to run until the truth is complete, every frozen store
# holds its budget, and the protocol marks no scorer "not yet frozen".
#
# usage: experiments/judge_grid4x4.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
TSCOBS=${TSCOBS:-.venv/bin/tscobs}

$PY - <<'PY'
import sys
from pathlib import Path

import pandas as pd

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
if "<!-- not frozen -" + "->" in protocol:
    problems.append("docs/validity_protocol.md still marks a scorer 'not yet frozen'")
for store in ("runs/grid4x4_softmax50.sqlite", "runs/grid4x4_standardized.sqlite"):
    if not Path(store).is_file():
        problems.append(f"{store} does not exist (experiments/background.sh scores)")
# What --prepare made, so that the judgment trains and rolls out nothing.
for algo in ("dqn", "ppo"):
    scores = study / "oneshot" / f"{algo}-200" / "seed-0" / "scores-waiting_time-k1.json"
    if not scores.is_file():
        problems.append(f"{scores} does not exist (experiments/background.sh scores)")
if not list(study.glob("relevance-*-100.json")):
    problems.append("the relevance scores are missing (experiments/background.sh scores)")
if problems:
    print(f"judge_grid4x4: not yet: {problems[0]} ({len(problems)} problems)",
          file=sys.stderr)
    sys.exit(2)
PY

# The frozen scorers of docs/validity_protocol.md, judged once.
JUDGE=(validate grid4x4 --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir runs/validity/grid4x4 --no-train
    --family policy=softmax,temperature=50 --policies 100 --rollouts 1
    --db runs/grid4x4_softmax50.sqlite --cut --executor stored
    --transfer runs/validity/ingolstadt7 --transfer runs/validity/cologne8
    --oneshot 200:1:3)
$TSCOBS "${JUDGE[@]}" --csv docs/validity_grid4x4.csv --plot docs/validity_grid4x4_dqn.png
$TSCOBS "${JUDGE[@]}" --json -q > docs/validity_grid4x4.json
{
    echo "["
    $PY experiments/halving_judge.py grid4x4-dqn --json
    echo ","
    $PY experiments/halving_judge.py grid4x4-ppo --json
    echo "]"
} > docs/validity_grid4x4_halving.json
# Scorer 2, the standardized tail, from its own store (its budget differs).
STANDARDIZED=(validate grid4x4 --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir runs/validity/grid4x4 --no-train --relevance-episodes 0
    --family policy=softmax,temperature=1.47,standardize=3 --policies 50 --rollouts 1
    --db runs/grid4x4_standardized.sqlite --cut --executor stored)
$TSCOBS "${STANDARDIZED[@]}" --csv docs/validity_grid4x4_standardized.csv
$TSCOBS "${STANDARDIZED[@]}" --json -q > docs/validity_grid4x4_standardized.json
$PY experiments/halving_judge.py grid4x4-dqn
$PY experiments/halving_judge.py grid4x4-ppo
# Every prediction held or missed, by the protocol's rules (no judgment left to make).
$PY experiments/predictions_grid4x4.py --json > docs/validity_grid4x4_predictions.json
$PY experiments/predictions_grid4x4.py
# docs/validity.md's one-table rows for grid4x4, to paste in.
$PY experiments/predictions_grid4x4.py --rows "grid4x4 (judged blind)"
# ... and every scorer judged, for grid4x4's own section.
$PY experiments/predictions_grid4x4.py --scorers
