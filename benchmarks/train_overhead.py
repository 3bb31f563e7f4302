"""One IDQN training episode on a map against one uniform-random episode of the env.

Both run the same env (all five RESCO groups observed, the wait_norm reward, tripinfo
on) for one full episode; the IDQN episode also acts with its Q-networks and makes
one update per step from the second minibatch on (RESCO's defaults: batch 32, target
copy every 500 steps). To measure a learner past its first episode, the IDQN runs
train ``--warm`` episodes first and time the last one. Every run is a fresh process
(libsumo runs one simulation per process); runs alternate, and the medians of
--repeats runs and their ratio are printed. Target: at most 2x.

usage: python benchmarks/train_overhead.py [--map ingolstadt7] [--repeats 3] [--warm 2]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys

RANDOM = """
import random, sys, time
from tscobs.envs.tsc.traffic_env import TrafficSignalEnv
env = TrafficSignalEnv(sys.argv[1], None, "phase+approach+wait+queue+speed",
                       reward="wait_norm")
rng = random.Random(0)
t0 = time.perf_counter()
env.reset(seed=0)
while env.agents:
    env.step({a: rng.randrange(env.action_space(a).n) for a in env.agents})
print(f"wall_s={time.perf_counter() - t0:.4f}")
env.close()
"""

IDQN = """
import sys
import torch
torch.set_num_threads(1)
from tscobs.problems.registry import make_problem
from tscobs.train import Learner, TrainRun, train
warm = int(sys.argv[2])
log = train(make_problem(sys.argv[1]), "all", TrainRun(Learner("dqn"), warm, seed=0))
print(f"wall_s={log['seconds'].iloc[-1]:.4f}")
"""


def _time(code: str, *args: str) -> float:
    out = subprocess.run(
        [sys.executable, "-c", code, *args],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return float(out.strip().splitlines()[-1].split("=")[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="ingolstadt7")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--warm", type=int, default=2)
    args = parser.parse_args()
    random_s, idqn_s = [], []
    for _ in range(args.repeats):
        random_s.append(_time(RANDOM, args.map))
        idqn_s.append(_time(IDQN, args.map, str(args.warm)))
    r, q = statistics.median(random_s), statistics.median(idqn_s)
    print(
        f"machine: {platform.processor() or platform.machine()}, python "
        f"{platform.python_version()}"
    )
    print(f"{args.map}: uniform-random episode {r:.2f} s (runs {random_s})")
    print(
        f"{args.map}: IDQN training episode {q:.2f} s (runs {idqn_s}), "
        f"episode {args.warm} of a run"
    )
    print(f"ratio IDQN / random: {q / r:.2f}x (target at most 2x)")


if __name__ == "__main__":
    main()
