"""How far the background computations of experiments/background.sh have come.

Counts only: episodes in logs, rows in stores, files present. It reads no return and
no trained value, so it is safe on a study judged blind (grid4x4) before its
judgment.

Each call appends its counts, with the time, to ${LOGS:-/tmp/logs}/status.jsonl, and
prints beside each count how much it grew since the first call recorded there and,
at that rate, how long the rest would take (a rough guide: the jobs share two cores
and each other's priorities).

usage: python experiments/status.py
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs"
STUDY = RUNS / "validity" / "grid4x4"
BLIND = ("cologne1", "ingolstadt1", "cologne3", "grid3x3")
"""Issue 41's maps, judged blind in round two of docs/validity_protocol.md."""
HISTORY = Path(os.environ.get("LOGS", "/tmp/logs")) / "status.jsonl"

# store: (rows per mask, masks) at its budget (docs/validity_protocol.md, issue 28)
STORES = {
    "ingolstadt7_standardized.sqlite": (50, 32),
    "cologne8_standardized.sqlite": (50, 32),
    "grid4x4_softmax50.sqlite": (100, 32),
    "grid4x4_standardized.sqlite": (50, 32),
}


def _lines(path: Path) -> int:
    """Rows of a CSV file, its header left out (0 when there is no file)."""
    if not path.is_file():
        return 0
    with path.open() as handle:
        return max(sum(1 for _ in handle) - 1, 0)


def truth(study: Path, seeds: int = 2, episodes: int = 100) -> dict[str, int]:
    """Seed runs complete, and episodes logged (part-way runs included)."""
    runs = logged = total = 0
    for algo in ("dqn", "ppo"):
        for bits in range(1, 32):
            for seed in range(seeds):
                total += 1
                n = _lines(study / f"{algo}-{bits:05b}" / f"seed-{seed}" / "log.csv")
                runs += n >= episodes
                logged += min(n, episodes)
    return {"runs": runs, "of": total, "episodes": logged, "budget": total * episodes}


def store(name: str, per_mask: int, masks: int) -> dict[str, int] | None:
    """Rollouts stored (up to the budget per mask) and masks complete."""
    path = RUNS / name
    if not path.is_file():
        return None
    connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        counts = Counter(
            mask for (mask,) in connection.execute("SELECT mask FROM rollouts")
        )
    finally:
        connection.close()
    return {
        "rows": sum(min(n, per_mask) for n in counts.values()),
        "budget": per_mask * masks,
        "masks": sum(n >= per_mask for n in counts.values()),
        "of": masks,
    }


def oneshot(
    algo: str, episodes: int = 200, masks: int = 31, study: Path = STUDY
) -> dict[str, int]:
    """The one training's episodes and the masks its network has scored."""
    seed = study / "oneshot" / f"{algo}-{episodes}" / "seed-0"
    scores = seed / "scores-waiting_time-k1.json"
    scored = len(json.loads(scores.read_text())["masks"]) if scores.is_file() else 0
    return {
        "episodes": min(_lines(seed / "log.csv"), episodes),
        "of": episodes,
        "scored": scored,
        "masks": masks,
    }


def confirmation(study: Path, algo: str, k: int = 5, episodes: int = 20) -> dict:
    """Episodes the prior's confirmation has logged (its top k, one seed)."""
    logs = sorted((study / f"confirm-{algo}").glob(f"{algo}-*/seed-*/log.csv"))
    logged = sum(min(_lines(log), episodes) for log in logs)
    return {"episodes": logged, "budget": k * episodes}


def counts() -> dict[str, dict[str, int] | None]:
    found: dict[str, dict[str, int] | None] = {}
    for name in ("grid4x4", *BLIND):
        folder = RUNS / "validity" / name
        found[f"{name} truth"] = truth(folder)
        for algo in ("dqn", "ppo"):
            found[f"{name} one training, {algo}"] = oneshot(algo, study=folder)
            if name in BLIND:
                found[f"{name} confirmation, {algo}"] = confirmation(folder, algo)
        found[f"{name} relevance"] = {
            "files": len(list(folder.glob("relevance-*-100.json")))
        }
        if name == "grid4x4":
            for store_name, (per_mask, masks) in STORES.items():
                found[store_name] = store(store_name, per_mask, masks)
    return found


def _pace(now: dict, first: dict | None, key: str, budget: str, hours: float) -> str:
    """'+N in H h, about R h left' from the first recorded count of this job."""
    if first is None or hours < 0.05:
        return ""
    gained = now[key] - first[key]
    left = now[budget] - now[key]
    if left <= 0:
        return ""
    if gained <= 0:
        return f" (none in {hours:.1f} h)"
    rest = left / gained * hours
    return f" (+{gained:,} in {hours:.1f} h; at that rate {rest:.1f} h left)"


def main() -> None:
    now = counts()
    history: list[dict] = []
    if HISTORY.is_file():
        lines = HISTORY.read_text().splitlines()
        history = [json.loads(line) for line in lines if line]
    HISTORY.parent.mkdir(parents=True, exist_ok=True)
    with HISTORY.open("a") as handle:
        handle.write(json.dumps({"time": time.time(), "counts": now}) + "\n")

    def first(name: str) -> tuple[dict | None, float]:
        for record in history:
            if record["counts"].get(name) is not None:
                return record["counts"][name], (time.time() - record["time"]) / 3600
        return None, 0.0

    for name, found in now.items():
        before, hours = first(name)
        if found is None:
            print(f"{name}: not started")
        elif name.endswith(" truth"):
            print(
                f"{name}: {found['runs']} of {found['of']} seed runs complete, "
                f"{found['episodes']:,} of {found['budget']:,} episodes"
                + _pace(found, before, "episodes", "budget", hours)
            )
        elif name.endswith(".sqlite"):
            print(
                f"{name}: {found['rows']:,} of {found['budget']:,} rollouts, "
                f"{found['masks']} of {found['of']} masks complete"
                + _pace(found, before, "rows", "budget", hours)
            )
        elif "confirmation" in name:
            print(f"{name}: {found['episodes']} of {found['budget']} episodes")
        elif "one training" in name:
            print(
                f"{name}: {found['episodes']} of {found['of']} training episodes, "
                f"{found['scored']} of {found['masks']} masks scored"
            )
        else:
            print(f"{name}: {'done' if found['files'] else 'not yet'}")


if __name__ == "__main__":
    main()
