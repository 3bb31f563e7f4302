"""Train the validity study's ground truth: every mask, per learner, over several seeds.

Usage: python experiments/validity_train.py STUDY [STUDY ...]   (see STUDIES below)

Several studies are trained one after the other, so a core stays busy when the first
is done.

Resumable: finished seeds are skipped and part-way seeds resume from their checkpoints,
so the same command continues a stopped study. A part-way seed with no checkpoint
(checkpoints are not committed, so a fresh checkout has them) is moved to
runs/validity/STUDY/.orphaned/ and trained again from its first episode.
Run it niced in the background, e.g.
``nohup nice -n 10 python experiments/validity_train.py ingolstadt7 &``. Its runs are
ordinary ``tscobs train`` run directories under runs/validity/STUDY/ALGO-BITS.

Several processes may run the same study at once (one per free core): each run is
locked while it trains, and a process skips the runs another one holds.
"""

from __future__ import annotations

import sys
import time

import torch

from tscobs.problems.registry import make_problem
from tscobs.validity import StudyRuns, train_study

STUDIES = {
    # name: (problem, options, learners, seeds, episodes)
    "ingolstadt7": ("ingolstadt7", {}, ("dqn", "ppo"), (0, 1), 100),
    # The held-out map: RESCO's cologne8 (8 signals), the same learners and budget.
    "cologne8": ("cologne8", {}, ("dqn", "ppo"), (0, 1), 100),
    # The third map, judged blind (issue 27): RESCO's grid4x4 (16 signals, a
    # synthetic grid), the same learners and budget. Nobody reads its truth before
    # docs/validity_protocol.md is committed.
    "grid4x4": ("grid4x4", {}, ("dqn", "ppo"), (0, 1), 100),
    # Issue 41: four more maps judged blind, each the grid4x4 protocol. RESCO's three
    # remaining small maps, and a network of one's own (networks/grid3x3, made by
    # `tscobs networks generate grid networks/grid3x3 --size 3 --lanes 2 --length 200
    # --demand 1200 --end 3600 --seed 11 --name grid3x3`). Nobody reads their truth
    # before experiments/judge_blind.sh; docs/validity_protocol.md froze them first.
    "cologne1": ("cologne1", {}, ("dqn", "ppo"), (0, 1), 100),
    "ingolstadt1": ("ingolstadt1", {}, ("dqn", "ppo"), (0, 1), 100),
    "cologne3": ("cologne3", {}, ("dqn", "ppo"), (0, 1), 100),
    "grid3x3": ("networks/grid3x3", {}, ("dqn", "ppo"), (0, 1), 100),
    "paddle": ("paddle", {"variant": "baseline"}, ("dqn",), (0, 1, 2), 300),
    "paddle-hard": ("paddle", {"variant": "hard"}, ("dqn",), (0, 1, 2), 300),
    "gridworld": ("gridworld", {}, ("dqn", "ppo"), (0, 1, 2, 3, 4), 300),
}


def main(name: str) -> None:
    problem_name, options, algos, seeds, episodes = STUDIES[name]
    problem = make_problem(problem_name, options)
    torch.set_num_threads(1)
    started = time.monotonic()

    def on_run(algo: str, mask: object) -> None:
        print(
            f"[{time.monotonic() - started:8.0f} s] {name}: {algo} on {mask}",
            flush=True,
        )

    def on_orphan(old: object, moved: object) -> None:
        print(
            f"[{time.monotonic() - started:8.0f} s] {name}: {old} stopped part-way "
            f"with no checkpoint (a fresh checkout); moved to {moved}, training it "
            "again from its first episode",
            flush=True,
        )

    skipped = train_study(
        problem,
        StudyRuns(
            problem.space.masks(),
            algos,
            f"runs/validity/{name}",
            seeds=seeds,
            episodes=episodes,
            problem_name=problem_name,
            options=options,
        ),
        on_run=on_run,
        restart_orphans=True,
        on_orphan=on_orphan,
    )
    left = ", ".join(f"{algo} on {mask}" for algo, mask in skipped)
    print(
        f"[{time.monotonic() - started:8.0f} s] {name}: complete"
        + (f" but for the runs other processes hold ({left})" if skipped else ""),
        flush=True,
    )


if __name__ == "__main__":
    names = sys.argv[1:]
    unknown = [n for n in names if n not in STUDIES]
    if not names or unknown:
        print(
            f"usage: validity_train.py STUDY [STUDY ...]; studies: "
            f"{', '.join(STUDIES)}"
            + (f" (unknown: {', '.join(unknown)})" if unknown else ""),
            file=sys.stderr,
        )
        sys.exit(2)
    for study in names:
        main(study)
