#!/usr/bin/env bash
# Start (or resume) the project's long computations in the background, niced, in
# priority order. Every job resumes from its store or run directories, so running
# this again after a stop loses at most a task or a checkpoint interval. Stop them
# with SIGTERM (not SIGINT: background jobs ignore it):
#   pkill -TERM -f 'validity_train.py|tscobs validate|tscobs compare|tscobs search'
# Logs go to ${LOGS:-/tmp/logs}. To commit what they have made (the WAL of each store
# folded in, counts only in the message, no log value shown): experiments/commit_progress.sh
#
# usage: experiments/background.sh [truth|blind|scores|standardized|oneshot|climbs|all]
#   (default: all = truth, then scores and standardized at the lowest priority)
#   How far each has come (counts only, nothing read): python experiments/status.py
#   SCORE_WORKERS=2 experiments/background.sh scores: grid4x4's scores on both cores,
#   once the truth is done (the number of workers does not change the numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
TSCOBS=.venv/bin/tscobs
LOGS=${LOGS:-/tmp/logs}
mkdir -p "$LOGS"
what=${1:-all}

start() {  # start NAME NICE COMMAND...: unless a job with that command line runs
    local name=$1 level=$2
    shift 2
    if pgrep -f -- "$*" > /dev/null; then
        echo "already running: $name"
        return
    fi
    nohup nice -n "$level" "$@" >> "$LOGS/$name.log" 2>&1 &
    echo "started $name (log $LOGS/$name.log)"
}

BLIND_MAPS="cologne1 ingolstadt1 cologne3 grid3x3"
if [[ $what == truth || $what == all ]]; then
    # 1. The validity studies' ground truth, one process per core. The ingolstadt7,
    #    cologne8, Paddle and grid4x4 truths are complete; issue 41's four maps are
    #    trained now, cheapest first, and judged blind (docs/validity_protocol.md,
    #    "Round two": nobody reads them before experiments/judge_blind.sh MAP).
    for i in 1 2; do
        if (( $(pgrep -fc "validity_train.py $BLIND_MAPS" || true) < 2 )); then
            nohup nice -n 15 $PY experiments/validity_train.py $BLIND_MAPS \
                >> "$LOGS/truth$i.log" 2>&1 &
            echo "started truth$i (log $LOGS/truth$i.log)"
        fi
    done
fi
if [[ $what == blind ]]; then
    # 1b. Issue 41: each blind map's scorers' own runs, with the frozen settings of
    #     docs/validity_protocol.md ("Round two"), reading no truth: the relevance
    #     episodes and the one-training runs (validate --prepare), then the prior's
    #     confirmation for each learner (seed 2, top 5, 20 episodes each). One
    #     command after the other, map by map, at the lowest priority.
    if pgrep -f "judge-blind-scores" > /dev/null; then
        echo "already running: blind"
    else
        nohup nice -n 19 bash -c '
            : judge-blind-scores
            for map in '"$BLIND_MAPS"'; do
                problem=$map; [[ $map == grid3x3 ]] && problem=networks/grid3x3
                '"$TSCOBS"' validate $problem --algo dqn --algo ppo --seeds 2 \
                    --episodes 100 --run-dir runs/validity/$map --prepare \
                    --family none --no-store --oneshot 200:1:3 -q || exit 1
                for algo in dqn ppo; do
                    '"$TSCOBS"' search $problem --scorer prior --algo $algo \
                        --confirm 5 --seed 2 --run-dir runs/validity/$map/confirm-$algo \
                        --executor serial --json -q \
                        > "'"$LOGS"'/confirm_${map}_$algo.json" || exit 1
                done
            done' >> "$LOGS/blind.log" 2>&1 &
        echo "started blind (log $LOGS/blind.log)"
    fi
fi
if [[ $what == scores || $what == all ]]; then
    # 2. grid4x4's scorers' own runs (docs/validity_protocol.md): the judging
    #    commands of scorers 1 (softmax T=50, 100 policies, with the relevance
    #    episodes and the one training of scorer 3) and 2 (standardized, 50
    #    policies) with --prepare, which neither trains nor reads the truth. Their
    #    keys and folders are the judgment's, which replays them. One command after
    #    the other, at the lowest priority (below the truth).
    if pgrep -f "validate grid4x4.*--prepare" > /dev/null; then
        echo "already running: scores"
    else
        nohup nice -n 19 bash -c '
            study="--algo dqn --algo ppo --seeds 2 --episodes 100
                --run-dir runs/validity/grid4x4 --no-train --rollouts 1 --cut
                --executor process --workers '"${SCORE_WORKERS:-1}"' --batch-size 5 -q"
            '"$TSCOBS"' validate grid4x4 --prepare $study \
                --family policy=softmax,temperature=50 --policies 100 \
                --db runs/grid4x4_softmax50.sqlite --oneshot 200:1:3 &&
            '"$TSCOBS"' validate grid4x4 --prepare $study --relevance-episodes 0 \
                --family policy=softmax,temperature=1.47,standardize=3 \
                --policies 50 --db runs/grid4x4_standardized.sqlite' \
            >> "$LOGS/scores.log" 2>&1 &
        echo "started scores (log $LOGS/scores.log)"
    fi
fi
if [[ $what == standardized || $what == all ]]; then
    # 2b. Issue 28: the standardized tail on the two city maps (the rule in
    #     docs/validity_protocol.md, scorer 2): 50 softmax policies per mask at the
    #     half-entropy temperature, cut, one map after the other, into the
    #     committed stores. Judged by the same command with --executor stored.
    #     STANDARDIZED_WORKERS=2 runs it on both cores once grid4x4's scores are
    #     done (the executor does not change the numbers).
    if [[ -n ${STANDARDIZED_WORKERS:-} ]]; then
        STANDARDIZED_EXECUTOR="--executor process --workers $STANDARDIZED_WORKERS"
    else
        STANDARDIZED_EXECUTOR="--executor serial"
    fi
    if pgrep -f "ingolstadt7:1.37 cologne8:0.850" > /dev/null; then
        echo "already running: standardized"
    else
        nohup nice -n 19 bash -c '
            for spec in ingolstadt7:1.37 cologne8:0.850; do
                map=${spec%%:*}; t=${spec##*:}
                '"$TSCOBS"' validate $map --algo dqn --algo ppo --seeds 2 \
                    --episodes 100 --run-dir runs/validity/$map --no-train \
                    --relevance-episodes 0 \
                    --family policy=softmax,temperature=$t,standardize=3 \
                    --policies 50 --rollouts 1 --db runs/${map}_standardized.sqlite \
                    --cut '"$STANDARDIZED_EXECUTOR"' --batch-size 5 -q --json \
                    > "'"$LOGS"'/standardized_$map.json" || exit 1
            done' >> "$LOGS/standardized.log" 2>&1 &
        echo "started standardized (log $LOGS/standardized.log)"
    fi
fi
if [[ $what == oneshot ]]; then
    # 2c. Issue 29: the one-training scorer on the two city maps (E training
    #     episodes, K greedy evaluation episodes per mask), into
    #     runs/validity/MAP/oneshot/; the tail is replayed from its store.
    if pgrep -f "validate.*--oneshot" > /dev/null; then
        echo "already running: oneshot"
    else
        nohup nice -n 15 bash -c '
            for map in ingolstadt7 cologne8; do
                for spec in ${ONESHOT_SPECS:-200:1}; do
                    '"$TSCOBS"' validate $map --algo dqn --algo ppo --seeds 2 \
                        --episodes 100 --run-dir runs/validity/$map --no-train \
                        --relevance-episodes 0 --oneshot $spec \
                        --family policy=softmax,temperature=50 --policies 200 \
                        --rollouts 1 --db runs/${map}_softmax50.sqlite --cut \
                        --executor stored -q --json \
                        > "'"$LOGS"'/oneshot_${map}_${spec/:/-}.json" || exit 1
                done
            done' >> "$LOGS/oneshot.log" 2>&1 &
        echo "started oneshot (log $LOGS/oneshot.log)"
    fi
fi
if [[ $what == climbs ]]; then
    # 3. Issue 16, once the truth is done: the paper's linear climb, and the climb at
    #    a 30-minute screening horizon.
    start linear 19 $TSCOBS search --config configs/resco_ingolstadt7.yaml \
        --db runs/ingolstadt7_full.sqlite --workers 1 --json
    start screen30 19 $TSCOBS search --config configs/resco_ingolstadt7_softmax50.yaml \
        -o end_time=59400 --db runs/ingolstadt7_softmax50_30min.sqlite --workers 1 --json
fi
