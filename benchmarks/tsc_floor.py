"""One uniform-random episode of the traffic env against the bare libsumo floor.

The floor is benchmarks/sumo_floor.py: a bare libsumo loop with RESCO's timing that
picks a random green every step (``floor``: reads nothing; ``reads``: also reads each
observed vehicle's wait, speed and next-TLS distance), on the same scenario files. The
env episode uses the same action stream (``random.Random(0).randrange`` per signal, in
the map's light order), so both drive the same traffic. Every run is a fresh process
(libsumo runs one simulation per process), runs alternate, and medians of --repeats runs
are reported with their ratios. Target: the env with all groups observed at most 1.10x
the floor.

usage: python benchmarks/tsc_floor.py [--repeats 5] [--maps ingolstadt7 ingolstadt21]
                                      [--sumo-rl PYTHON]
"""

from __future__ import annotations

import argparse
import platform
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FLOOR = ROOT / "benchmarks" / "sumo_floor.py"

# An evaluation keeps its env for hundreds of episodes, so the one-time cost of making
# it (parsing the network, booting the SUMO worker process) is not an episode's: the
# env is made and one episode run untimed, then the same episode is timed, from reset
# (which starts the simulation, as the floor's start does) to its end.
EPISODE = """
import random, sys, time
from tscobs.envs.tsc import parallel_env
name, features, tripinfo = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
env = parallel_env(name, features=features, tripinfo=tripinfo)
for timed in (False, True):
    rng = random.Random(0)
    t1 = time.perf_counter()
    env.reset(seed=0)
    while env.agents:
        env.step({a: rng.randrange(env.action_space(a).n) for a in env.agents})
env.close()
print(f"wall_s={time.perf_counter() - t1:.4f}")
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


def timed(cmd: list[str]) -> float:
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    match = re.search(r"wall_s=([0-9.]+)", out)
    if match is None:
        raise RuntimeError(f"no timing in the output of {cmd}: {out!r}")
    return float(match.group(1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--maps", nargs="+", default=["ingolstadt7", "ingolstadt21"])
    parser.add_argument(
        "--sumo-rl",
        metavar="PYTHON",
        help="an interpreter with sumo-rl 1.4.5 installed, to time it too",
    )
    args = parser.parse_args()
    runs = {
        "floor": lambda m: [sys.executable, str(FLOOR), m, "floor"],
        "floor reads": lambda m: [sys.executable, str(FLOOR), m, "reads"],
        "floor reads + tripinfo": lambda m: [
            sys.executable,
            "-c",
            FLOOR_TRIPINFO,
            str(FLOOR),
            m,
            "reads",
        ],
        "env all groups": lambda m: [sys.executable, "-c", EPISODE, m, "all", "1"],
        "env all groups, no tripinfo": lambda m: [
            sys.executable,
            "-c",
            EPISODE,
            m,
            "all",
            "0",
        ],
    }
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
    print(
        f"machine: {platform.machine()} {platform.node()} python "
        f"{platform.python_version()}; medians of {args.repeats} runs, alternating"
    )
    for name in args.maps:
        times: dict[str, list[float]] = {k: [] for k in runs}
        for _ in range(args.repeats):
            for label, cmd in runs.items():
                times[label].append(timed(cmd(name)))
        floor = statistics.median(times["floor"])
        print(f"\n{name}")
        for label, values in times.items():
            median = statistics.median(values)
            print(f"  {label:<30} {median:7.3f} s   {median / floor:5.2f}x floor")
    print(
        "\ntarget: env all groups <= 1.10x floor (tripinfo, which the floor lacks and "
        "RESCO's metrics need, is shown separately)"
    )


if __name__ == "__main__":
    main()
