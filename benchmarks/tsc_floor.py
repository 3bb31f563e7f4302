"""One uniform-random episode of the traffic env against the bare libsumo floor.

The floor is benchmarks/sumo_floor.py: a bare libsumo loop with RESCO's timing that
picks a random green every step (``floor``: reads nothing; ``reads``: also reads each
observed vehicle's wait, speed and next-TLS distance), on the same scenario files. The
env episode uses the same action stream (``random.Random(0).randrange`` per signal, in
the map's light order), so both drive the same traffic. Every run is a fresh process
(libsumo runs one simulation per process), runs alternate, and medians of --repeats runs
are reported with their ratios to the floor (``floor``, which reads nothing).

Targets (issue 45): the default env (the isolated libsumo backend, a forked worker per
simulation), all groups observed, at most 1.15x the floor; the in-process backend's
figure is shown beside it; one IDQN training episode (the second of a run, RESCO's
groups, as ``benchmarks/train_overhead.py`` runs it) at most 1.3x the floor. Ratios
are of medians within one run: on a loaded machine only they are comparable, not the
seconds.

usage: python benchmarks/tsc_floor.py [--repeats 5] [--maps ingolstadt7 grid4x4]
                                      [--no-idqn] [--sumo-rl PYTHON]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FLOOR = ROOT / "benchmarks" / "sumo_floor.py"

# An evaluation keeps its env for hundreds of episodes, so the one-time cost of making
# it (parsing the network, booting the SUMO worker process) is not an episode's: the
# env is made and one episode run untimed, then the same episode is timed, from reset
# (which starts the simulation, as the floor's start does) to its last step (which
# ends it). Its CPU seconds are this process's and, with the worker, those of the
# simulation's process: the worker has reaped it by then, so they are in the worker's
# children's times (/proc/PID/stat fields 16 and 17).
EPISODE = """
import os, random, sys, time
from tscobs.envs.tsc import parallel_env
name, features, tripinfo = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
backend = sys.argv[4] if len(sys.argv) > 4 else "libsumo"
env = parallel_env(name, features=features, tripinfo=tripinfo, backend=backend)

def simulations_cpu():
    worker = env._worker
    if worker is None or worker._process is None:
        return 0.0
    time.sleep(0.2)  # the worker reaps the finished simulation
    with open(f"/proc/{worker._process.pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[13]) + int(fields[14])) / os.sysconf("SC_CLK_TCK")

for timed in (False, True):
    rng = random.Random(0)
    before = simulations_cpu()
    c1, t1 = time.process_time(), time.perf_counter()
    env.reset(seed=0)
    while env.agents:
        env.step({a: rng.randrange(env.action_space(a).n) for a in env.agents})
    wall, cpu = time.perf_counter() - t1, time.process_time() - c1
cpu += simulations_cpu() - before
env.close()
print(f"wall_s={wall:.4f} cpu_s={cpu:.4f}")
"""


# The floor with SUMO's tripinfo output on, as the env has it for its episode metrics
# (RESCO's metrics come from tripinfo too): libsumo.start is wrapped to add the flags.
FLOOR_TRIPINFO = """
import os, runpy, sys, tempfile, libsumo
start = libsumo.start
out = os.path.join(tempfile.mkdtemp(), "tripinfo.xml")
def with_tripinfo(cmd, *a, **k):
    return start(list(cmd) + ["--tripinfo-output", out,
                              "--tripinfo-output.write-unfinished"], *a, **k)
libsumo.start = with_tripinfo
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""


# The peer env sumo-rl 1.4.5, configured RESCO-like (delta_time 10, yellow_time 3, the
# map's start and hour), run by the interpreter given with --sumo-rl (a venv with
# sumo-rl==1.4.5, pettingzoo==1.24.3 and the same SUMO wheels).
SUMO_RL = """
import os, random, sys, time
import sumo
os.environ.setdefault("SUMO_HOME", sumo.SUMO_HOME)
os.environ["LIBSUMO_AS_TRACI"] = "1"
import sumo_rl
net, routes, begin = sys.argv[1], sys.argv[2], int(sys.argv[3])
t1 = time.perf_counter()
env = sumo_rl.parallel_env(
    net_file=net,
    route_file=routes,
    use_gui=False, begin_time=begin, num_seconds=3600, delta_time=10, yellow_time=3,
    min_green=5, sumo_warnings=False)
rng = random.Random(0)
env.reset(seed=0)
while env.agents:
    env.step({a: rng.randrange(env.action_space(a).n) for a in env.agents})
env.close()
print(f"wall_s={time.perf_counter() - t1:.4f}")
"""


# One IDQN training run of two episodes (RESCO's groups, the problem's defaults); the
# second episode's seconds, as the run's log records them (its first fills the buffer).
# Its CPU seconds are those of the whole process tree (the SUMO worker and its
# simulations included) less those of a run of one episode (--cpu only).
IDQN = """
import sys
import torch
torch.set_num_threads(1)
from tscobs.problems.registry import make_problem
from tscobs.train import Learner, TrainRun, train
run = TrainRun(Learner("dqn"), int(sys.argv[2]), seed=0)
log = train(make_problem(sys.argv[1]), "all", run)
print(f"wall_s={log['seconds'].iloc[-1]:.4f}")
"""

TARGETS = {"env all groups": 1.15, "IDQN training episode": 1.3}
"""Row label -> the most its median may be, as a multiple of the floor's."""


def timed(cmd: list[str]) -> tuple[float, float]:
    """Run ``cmd``; its printed wall seconds and CPU seconds.

    The CPU seconds are the ones it prints, else its whole process tree's.
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    match = re.search(r"wall_s=([0-9.]+)", out)
    if match is None:
        raise RuntimeError(f"no timing in the output of {cmd}: {out!r}")
    cpu = re.search(r"cpu_s=([0-9.]+)", out)
    tree = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return float(match.group(1)), float(cpu.group(1)) if cpu else tree


Command = Callable[[str], list[str]]


def _commands(
    args: argparse.Namespace,
) -> tuple[dict[str, Command], dict[str, Command]]:
    """The timed runs by label, and for some labels a run whose CPU seconds to deduct.

    The IDQN run's CPU seconds are its whole process tree's (start-up, the first
    episode and the env's set-up included), so those of a one-episode run are deducted.
    """
    py = sys.executable

    def episode(*extra: str) -> Command:
        return lambda m: [py, "-c", EPISODE, m, *extra]

    runs: dict[str, Command] = {
        "floor": lambda m: [py, str(FLOOR), m, "floor"],
        "floor reads": lambda m: [py, str(FLOOR), m, "reads"],
        "floor reads + tripinfo": lambda m: [
            py,
            "-c",
            FLOOR_TRIPINFO,
            str(FLOOR),
            m,
            "reads",
        ],
        "env all groups": episode("all", "1"),
        "env all groups, in-process": episode("all", "1", "libsumo-inprocess"),
        "env all groups, no tripinfo": episode("all", "0"),
    }
    deduct: dict[str, Command] = {}
    if not args.no_idqn:
        runs["IDQN training episode"] = lambda m: [py, "-c", IDQN, m, "2"]
        deduct["IDQN training episode"] = lambda m: [py, "-c", IDQN, m, "1"]
    if args.sumo_rl:
        from tscobs.envs.tsc.network import scenario

        runs["sumo-rl 1.4.5"] = lambda m: [
            args.sumo_rl,
            "-c",
            SUMO_RL,
            str(scenario(m).net),
            ",".join(str(r) for r in scenario(m).routes),
            str(scenario(m).start_time),
        ]
    return runs, deduct


def _measure(
    name: str, runs: dict[str, Command], deduct: dict[str, Command], repeats: int
) -> dict[str, tuple[list[float], list[float]]]:
    """Label -> (wall seconds, CPU seconds) of each repetition, the runs alternating."""
    out: dict[str, tuple[list[float], list[float]]] = {k: ([], []) for k in runs}
    for _ in range(repeats):
        for label, cmd in runs.items():
            wall, cpu = timed(cmd(name))
            if label in deduct:
                cpu -= timed(deduct[label](name))[1]
            out[label][0].append(wall)
            out[label][1].append(cpu)
    return out


def _report(name: str, times: dict[str, tuple[list[float], list[float]]]) -> None:
    """Print each label's medians, as multiples of the floor's, and the verdicts."""
    wall_floor = statistics.median(times["floor"][0])
    cpu_floor = statistics.median(times["floor"][1])
    print(f"\n{name}{'':<27}  wall (s)  x floor   CPU (s)  x floor")
    for label, (walls, cpus) in times.items():
        wall, cpu = statistics.median(walls), statistics.median(cpus)
        target = TARGETS.get(label)
        verdict = ""
        if target is not None:
            met = wall / wall_floor <= target
            verdict = f"   target <= {target:.2f}x: {'met' if met else 'NOT MET'}"
        print(
            f"  {label:<30} {wall:7.3f}  {wall / wall_floor:6.2f}x  {cpu:7.3f}  "
            f"{cpu / cpu_floor:6.2f}x{verdict}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--maps", nargs="+", default=["ingolstadt7", "grid4x4"])
    parser.add_argument(
        "--no-idqn", action="store_true", help="skip the IDQN training episode"
    )
    parser.add_argument(
        "--sumo-rl",
        metavar="PYTHON",
        help="an interpreter with sumo-rl 1.4.5 installed, to time it too",
    )
    args = parser.parse_args()
    runs, deduct = _commands(args)
    print(
        f"machine: {platform.machine()} {platform.node()}, {os.cpu_count()} cores, "
        f"load average {os.getloadavg()[0]:.1f}, python {platform.python_version()}; "
        f"medians of {args.repeats} runs, alternating; the targets are on wall time"
    )
    for name in args.maps:
        _report(name, _measure(name, runs, deduct, args.repeats))
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
