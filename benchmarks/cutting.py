"""What exact cutting saves on a traffic mask: one evaluation cut, one whole.

Both evaluate the same mask on the same policies and seeds (no store, serial, in this
process), the cut one first; they must give the same tail mean (the script checks).
Reported: wall time of each and their ratio, the policies cut, and the tail mean.
Target: a 500-policy mask cut costs at most half the wall time of the whole one.

usage: python benchmarks/cutting.py [--map ingolstadt7] [--mask all] [--policies 500]
           [--policy softmax --temperature 50] [--end-time 0] [--tail 0.15]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import tscobs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="ingolstadt7")
    parser.add_argument("--mask", default="all")
    parser.add_argument("--policies", type=int, default=500)
    parser.add_argument("--policy", default="softmax")
    parser.add_argument("--temperature", default="50")
    parser.add_argument("--end-time", type=int, default=0, help="0: the map's end")
    parser.add_argument("--tail", type=float, default=0.15)
    parser.add_argument("--batch-size", type=int, default=25)
    args = parser.parse_args()
    options = {"policy": args.policy, "end_time": str(args.end_time)}
    if args.policy == "softmax":
        options["temperature"] = args.temperature
    problem = tscobs.make_problem(args.map, options)
    times = {}
    evaluations = {}
    for cut in (True, False):
        t0 = time.perf_counter()
        evaluations[cut] = tscobs.evaluate(
            problem,
            args.mask,
            tscobs.Budget(args.policies, 1, 0, args.tail, args.batch_size),
            runtime=tscobs.Runtime(cut=cut),
        )
        times[cut] = time.perf_counter() - t0
    cut, whole = evaluations[True], evaluations[False]
    assert cut.tail_mean == whole.tail_mean, (cut.tail_mean, whole.tail_mean)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}, load average {os.getloadavg()[0]:.2f}"
    )
    print(
        f"{args.map} {args.mask}, {args.policies} {args.policy} policies, tail "
        f"{args.tail}, end {args.end_time or 'map'}"
    )
    print(f"  whole: {times[False]:8.1f} s")
    print(
        f"  cut:   {times[True]:8.1f} s   {times[True] / times[False]:.2f}x whole, "
        f"{cut.n_cut} of {args.policies} policies cut"
    )
    print(f"  tail mean (both): {cut.tail_mean:,.1f}")
    met = times[True] <= 0.5 * times[False]
    print(f"target: cut <= 0.5x whole: {'met' if met else 'not met'}")


if __name__ == "__main__":
    main()
