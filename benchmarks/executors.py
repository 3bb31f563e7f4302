"""Rollouts per second on 1 and 2 local workers, on a local Ray cluster, and a rerun
of a finished search against its store.

The workload is the grid world through the plain Gymnasium loop (one episode at a time,
as a SUMO env runs), 2000 policies x 5 rollouts of one mask in tasks of 100 policies;
the pools are started and warmed up before timing (their start-up is reported apart).
Also the batched grid world, whose tasks are milliseconds long, to show where process
overhead dominates. Targets: at least 1.8x at 2 workers; Ray within 15 % of
the process executor; a rerun of a finished search computes no rollout.

usage: python benchmarks/executors.py [--repeats 3] [--no-ray]
"""

from __future__ import annotations

import argparse
import functools
import os
import platform
import statistics
import tempfile
import time

import tscobs
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.executors import Processes, Serial, make_executor
from tscobs.problems.gym import GymProblem
from tscobs.problems.options import GymOptions


def timed(problem, runner, n_policies, n_rollouts, repeats):  # type: ignore[no-untyped-def]
    on = tscobs.Runtime(executor=runner)
    tscobs.evaluate(problem, "x+y+t", tscobs.Budget(20, 1, 0), runtime=on)  # warm up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        budget = tscobs.Budget(n_policies, n_rollouts, 0, batch_size=100)
        tscobs.evaluate(problem, "x+y+t", budget, runtime=on)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def traffic(n: int, no_ray: bool) -> None:
    """ingolstadt7 rollouts per second: each task is seconds of SUMO."""
    from tscobs.problems.options import TrafficOptions
    from tscobs.problems.traffic import TrafficProblem

    problem = TrafficProblem(
        "ingolstadt7",
        TrafficOptions(
            policy="softmax", end_time=58200, policy_options={"temperature": 10.0}
        ),
    )
    mask = problem.space.all()
    results = {}
    runners = {
        "serial": lambda: Serial(),
        "process x1": lambda: Processes(1),
        "process x2": lambda: Processes(2),
    }
    if not no_ray:
        runners["ray local x2"] = lambda: make_executor("ray", workers=2)
    reference = None
    for name, make in runners.items():
        runner = make()
        on = tscobs.Runtime(executor=runner)
        tscobs.evaluate(problem, mask, tscobs.Budget(2, 1, 1, batch_size=1), runtime=on)
        t0 = time.perf_counter()
        ev = tscobs.evaluate(
            problem, mask, tscobs.Budget(n, 1, 0, batch_size=1), runtime=on
        )
        results[name] = time.perf_counter() - t0
        runner.close()
        if reference is None:
            reference = ev.returns
        assert (ev.returns == reference).all(), f"{name} gave other numbers"
    if problem._env is not None:
        problem.env.close()
    print(
        f"ingolstadt7, softmax T=10, 600 s horizon: {n} episodes, one per task "
        "(the same returns from every executor)"
    )
    one = results["process x1"]
    for name, seconds in results.items():
        print(
            f"  {name:<14} {seconds:7.2f} s  {n / seconds:6.2f} rollouts/s  "
            f"{one / seconds:5.2f}x process x1"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-ray", action="store_true")
    parser.add_argument(
        "--traffic",
        type=int,
        metavar="N",
        help="also time N ingolstadt7 episodes (softmax T=10 policies, 10-minute "
        "horizon) on 1 and 2 workers and on Ray",
    )
    args = parser.parse_args()
    if args.traffic:
        traffic(args.traffic, args.no_ray)
        return
    plain = GymProblem(
        functools.partial(GridWorldEnv),
        GROUPS,
        "sign",
        GymOptions(name="gridworld-plain"),
    )
    batched = tscobs.make_problem("gridworld")
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
        f"{platform.python_version()}; medians of {args.repeats}"
    )
    for label, problem, n_p in (
        ("plain loop", plain, 2000),
        ("batched", batched, 20000),
    ):
        n_r = 5
        rollouts = n_p * n_r
        results = {}
        serial = Serial()
        results["serial (this process)"] = timed(
            problem, serial, n_p, n_r, args.repeats
        )
        for workers in (1, 2):
            t0 = time.perf_counter()
            runner = Processes(workers)
            on = tscobs.Runtime(executor=runner)
            tscobs.evaluate(problem, "none", tscobs.Budget(2, 1, 0), runtime=on)
            start = time.perf_counter() - t0
            results[f"process x{workers} (start {start:.1f} s)"] = timed(
                problem, runner, n_p, n_r, args.repeats
            )
            runner.close()
        if not args.no_ray:
            t0 = time.perf_counter()
            ray = make_executor("ray", workers=2)
            on = tscobs.Runtime(executor=ray)
            tscobs.evaluate(problem, "none", tscobs.Budget(2, 1, 0), runtime=on)
            start = time.perf_counter() - t0
            results[f"ray local x2 (start {start:.1f} s)"] = timed(
                problem, ray, n_p, n_r, args.repeats
            )
            ray.close()
        print(f"\ngrid world, {label}: {n_p} policies x {n_r} rollouts")
        one = next(v for k, v in results.items() if k.startswith("process x1"))
        for name, seconds in results.items():
            print(
                f"  {name:<32} {seconds:7.3f} s  {rollouts / seconds:10,.0f} "
                f"rollouts/s  {one / seconds:5.2f}x process x1"
            )
    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "store.sqlite")
        t0 = time.perf_counter()
        budget, kept = tscobs.Budget(300, 5), tscobs.Runtime(store=db)
        tscobs.hill_climb(plain, "every", budget, runtime=kept)
        first = time.perf_counter() - t0
        from tscobs.testing.faults import Flaky

        counting = Flaky(plain, os.path.join(tmp, "marks"), failures=0)
        t0 = time.perf_counter()
        tscobs.hill_climb(counting, "every", budget, runtime=kept)
        rerun = time.perf_counter() - t0
        print(
            f"\nsearch --start every (plain grid world, 300 x 5): first run "
            f"{first:.2f} s, rerun against its store {rerun:.2f} s, "
            f"tasks recomputed: {counting.calls}"
        )


if __name__ == "__main__":
    main()
