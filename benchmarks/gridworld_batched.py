"""Grid world: policy-steps per second, batched evaluation vs a plain Gymnasium loop.

Both evaluate the same 1000 sign policies x 10 rollouts (same seeds, so the same
episodes: the script checks that the returns are identical) under the full mask x+y+t.
The plain loop is GymProblem without a batched env: one Gymnasium episode at a time, one
policy call per step. Reports medians of --repeats runs, measured in one process, and
the ratio. Target (issue 2): at least 100x.

usage: python benchmarks/gridworld_batched.py [--repeats 5] [--mask x+y+t]
"""

from __future__ import annotations

import argparse
import functools
import platform
import statistics
import time

import numpy as np

import tscobs
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.problems.base import GymProblem


class CountingGridWorld(GridWorldEnv):
    """The grid world, counting its steps (to know how many policy-steps were taken)."""

    steps = 0

    def step(self, action):  # type: ignore[no-untyped-def]
        CountingGridWorld.steps += 1
        return super().step(action)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--mask", default="x+y+t")
    parser.add_argument("--policies", type=int, default=1000)
    parser.add_argument("--rollouts", type=int, default=10)
    args = parser.parse_args()

    batched = tscobs.make_problem("gridworld")
    plain = GymProblem(functools.partial(CountingGridWorld), GROUPS, policy="sign")

    CountingGridWorld.steps = 0
    reference = tscobs.evaluate(plain, args.mask, args.policies, args.rollouts, 0)
    steps = CountingGridWorld.steps
    check = tscobs.evaluate(batched, args.mask, args.policies, args.rollouts, 0)
    assert np.array_equal(reference.returns, check.returns), "batched != plain"

    t_batched, t_plain = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        tscobs.evaluate(
            batched,
            args.mask,
            args.policies,
            args.rollouts,
            0,
            batch_size=args.policies,
        )
        t_batched.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        tscobs.evaluate(plain, args.mask, args.policies, args.rollouts, 0)
        t_plain.append(time.perf_counter() - t0)
    b, p = statistics.median(t_batched), statistics.median(t_plain)
    print(
        f"machine: {platform.machine()} {platform.processor() or ''} "
        f"python {platform.python_version()} numpy {np.__version__}"
    )
    print(
        f"gridworld {args.policies} policies x {args.rollouts} rollouts, mask "
        f"{args.mask}: {steps} policy-steps, medians of {args.repeats} runs"
    )
    print(f"batched: {b:.4f} s = {steps / b:,.0f} policy-steps/s")
    print(f"plain:   {p:.4f} s = {steps / p:,.0f} policy-steps/s")
    print(f"ratio batched/plain: {p / b:.1f}x (target >= 100x)")


if __name__ == "__main__":
    main()
