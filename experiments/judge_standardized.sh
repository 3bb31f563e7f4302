#!/usr/bin/env bash
# Issue 28: judge the standardized tail on a city map against its committed truth,
# from its committed store only (docs/validity.md, "Standardized random policies"),
# and measure how much of its tail the policies' reactivity explains. It refuses to
# run until the store holds all 32 masks x 50 policies.
#
# usage: experiments/judge_standardized.sh ingolstadt7|cologne8
#   writes docs/validity_MAP_standardized.csv and .json and
#   docs/reactivity_MAP_standardized.json
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
TSCOBS=${TSCOBS:-.venv/bin/tscobs}
map=${1:-}
case $map in
    ingolstadt7) t=1.37 ;;
    cologne8) t=0.850 ;;
    *) echo "judge_standardized: give ingolstadt7 or cologne8, not '${map}'" >&2; exit 2 ;;
esac
store=runs/${map}_standardized.sqlite
if ! $PY experiments/status.py | grep -q "^${map}_standardized.sqlite: .*32 of 32 masks complete"; then
    echo "judge_standardized: not yet: $($PY experiments/status.py | grep "^${map}_standardized")" >&2
    exit 2
fi
if [[ -s $store-wal ]]; then
    echo "judge_standardized: not yet: $store-wal is not folded in (experiments/commit_progress.sh)" >&2
    exit 2
fi
# Every output into a scratch folder first; docs/ only when all of them were made.
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
JUDGE=(validate "$map" --algo dqn --algo ppo --seeds 2 --episodes 100
    --run-dir "runs/validity/$map" --no-train --relevance-episodes 0
    --family "policy=softmax,temperature=$t,standardize=3" --policies 50 --rollouts 1
    --db "$store" --cut --executor stored)
$TSCOBS "${JUDGE[@]}" --csv "$out/validity_${map}_standardized.csv" > "$out/judgment.txt"
$TSCOBS "${JUDGE[@]}" --json -q > "$out/validity_${map}_standardized.json"
$PY experiments/reactivity.py "$map" standardized --policies 50 --json \
    > "$out/reactivity_${map}_standardized.json"
$PY experiments/reactivity.py "$map" standardized --policies 50 > "$out/reactivity.txt"
cp "$out/validity_${map}_standardized.csv" "$out/validity_${map}_standardized.json" \
    "$out/reactivity_${map}_standardized.json" docs/
cat "$out/judgment.txt" "$out/reactivity.txt"
