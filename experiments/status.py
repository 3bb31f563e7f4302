"""How far the background computations of experiments/background.sh have come.

Counts only: episodes in logs, rows in stores, files present. It reads no return and
no trained value, so it is safe on a study judged blind (grid4x4) before its
judgment.

usage: python experiments/status.py
"""

from __future__ import annotations

import sqlite3
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs"

# store: (rows per mask, masks) at its budget (docs/validity_protocol.md, issue 28)
STORES = {
    "ingolstadt7_standardized.sqlite": (50, 32),
    "cologne8_standardized.sqlite": (50, 32),
    "grid4x4_softmax50.sqlite": (100, 32),
    "grid4x4_standardized.sqlite": (50, 32),
}


def truth(study: Path, seeds: int = 2, episodes: int = 100) -> str:
    done = total = 0
    for algo in ("dqn", "ppo"):
        for bits in range(1, 32):
            for seed in range(seeds):
                total += 1
                log = study / f"{algo}-{bits:05b}" / f"seed-{seed}" / "log.csv"
                if log.is_file():
                    with log.open() as handle:
                        done += sum(1 for _ in handle) - 1 >= episodes
    return f"{study.name} truth: {done} of {total} seed runs complete"


def store(name: str, per_mask: int, masks: int) -> str:
    path = RUNS / name
    if not path.is_file():
        return f"{name}: not started"
    connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        counts = Counter(
            mask for (mask,) in connection.execute("SELECT mask FROM rollouts")
        )
    finally:
        connection.close()
    rows = sum(min(n, per_mask) for n in counts.values())
    full = sum(n >= per_mask for n in counts.values())
    return (
        f"{name}: {rows:,} of {per_mask * masks:,} rollouts, "
        f"{full} of {masks} masks complete"
    )


def main() -> None:
    print(truth(RUNS / "validity" / "grid4x4"))
    for name, (per_mask, masks) in STORES.items():
        print(store(name, per_mask, masks))
    study = RUNS / "validity" / "grid4x4"
    for algo in ("dqn", "ppo"):
        scores = study / "oneshot" / f"{algo}-200" / "seed-0"
        done = (scores / "scores-waiting_time-k1.json").is_file()
        print(f"grid4x4 one training, {algo}: {'done' if done else 'not yet'}")
    relevance = list(study.glob("relevance-*-100.json"))
    print(f"grid4x4 relevance: {'done' if relevance else 'not yet'}")


if __name__ == "__main__":
    main()
