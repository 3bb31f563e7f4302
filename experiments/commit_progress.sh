#!/usr/bin/env bash
# Commit what the background jobs of experiments/background.sh have made so far, blind:
# the stores (their WAL folded in first, so the committed file holds every row), the
# validity run folders (truth logs, the one training's scores and model), and the
# relevance files, with a message made of counts only (experiments/status.py). Nothing
# here prints or diffs a value of a log, so it is safe on grid4x4 before its judgment.
# The jobs may go on running: a log is rewritten whole each episode, and a part-way
# seed that loses its checkpoint is trained again by the next session's start.
#
# usage: experiments/commit_progress.sh [MESSAGE PREFIX]
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
prefix=${1:-Stores and logs as they stand}

# Fold each store's WAL in. PASSIVE never blocks a writer; it reports how many of the
# WAL's frames it could copy, so a store whose WAL is not all in is named.
for store in runs/*.sqlite; do
    [[ -f $store-wal ]] || continue
    $PY - "$store" <<'PY'
import sqlite3
import sys

path = sys.argv[1]
connection = sqlite3.connect(path, timeout=30)
try:
    busy, frames, copied = connection.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()
finally:
    connection.close()
if frames > 0 and copied < frames:
    print(f"commit_progress: {path}: {copied} of {frames} WAL frames folded in "
          "(a writer was busy); the rest comes with the next commit", file=sys.stderr)
PY
done

git add runs/*.sqlite runs/validity
if git diff --cached --quiet; then
    echo "commit_progress: nothing new to commit"
    exit 0
fi
# Counts only: the status lines, less their paces.
summary=$($PY experiments/status.py | sed 's/ (+[^)]*)$//; s/ (none in [^)]*)$//')
git commit -q -m "$prefix (counts only; no truth value read; WAL folded)" -m "$summary"
git log --oneline -1
