"""How long `tscobs --help` and `tscobs search --help` take, against importing click.

Each is a fresh interpreter (``python -m tscobs ...``, as the console script runs it),
timed from start to exit; runs alternate, and medians of --repeats runs are reported
with their ratio to ``python -c "import click"`` (the floor: the interpreter and click
alone). Target: each help under 0.3 s, so the command modules import only
click and light modules, and the library (NumPy, pandas, SciPy, torch, Gymnasium) is
imported by the command that runs.

usage: python benchmarks/cli_help.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time

TARGET_S = 0.3

COMMANDS = {
    'python -c "import click"': [sys.executable, "-c", "import click"],
    "tscobs --help": [sys.executable, "-m", "tscobs", "--help"],
    "tscobs search --help": [sys.executable, "-m", "tscobs", "search", "--help"],
}


def run_once(argv: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    for argv in COMMANDS.values():  # warm the file cache and the bytecode
        run_once(argv)
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for _ in range(args.repeats):
        for name, argv in COMMANDS.items():
            times[name].append(run_once(argv))
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}; medians of {args.repeats} runs "
        f"(load average {os.getloadavg()[0]:.2f})"
    )
    floor = statistics.median(times['python -c "import click"'])
    met = True
    for name, samples in times.items():
        median = statistics.median(samples)
        line = f"  {name:<26} {median:6.3f} s  {median / floor:5.2f}x import click"
        if name.startswith("tscobs"):
            ok = median < TARGET_S
            met = met and ok
            line += f"  (target < {TARGET_S} s: {'met' if ok else 'NOT met'})"
        print(line)
    print(f"target {'met' if met else 'NOT met'}: every help under {TARGET_S} s")


if __name__ == "__main__":
    main()
