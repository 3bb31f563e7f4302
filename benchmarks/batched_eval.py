"""Policy-steps per second: the batched numpy evaluation vs a plain Gymnasium loop.

Both evaluate the same random policies and rollouts (same seeds, so the same episodes:
the script checks that the returns are identical) under one mask. The plain loop is
GymProblem without a batched env: one Gymnasium episode at a time, one policy call per
step. Reports medians of --repeats runs, measured in one process, and the ratio.
Targets: at least 100x (grid world, 1000 x 10; Paddle).

usage: python benchmarks/batched_eval.py gridworld [--policies 1000 --rollouts 10]
       python benchmarks/batched_eval.py paddle [--policies 200 --rollouts 5]
"""

from __future__ import annotations

import argparse
import functools
import os
import platform
import statistics
import time
from typing import Any

import numpy as np

import tscobs
from tscobs.envs import gridworld, paddle
from tscobs.problems.gym import GymProblem
from tscobs.problems.options import GymOptions

STEPS = {"n": 0}


class CountingGridWorld(gridworld.GridWorldEnv):
    """The grid world, counting its steps."""

    def step(self, action: Any) -> Any:
        STEPS["n"] += 1
        return super().step(action)


class CountingPaddle(paddle.PaddleEnv):
    """Paddle, counting its steps."""

    def step(self, action: Any) -> Any:
        STEPS["n"] += 1
        return super().step(action)


PLAIN = {
    "gridworld": lambda: GymProblem(
        functools.partial(CountingGridWorld), gridworld.GROUPS, policy="sign"
    ),
    "paddle": lambda: GymProblem(
        functools.partial(CountingPaddle),
        paddle.GROUPS,
        "mlp",
        GymOptions(max_steps=1000),
    ),
}
DEFAULTS = {"gridworld": (1000, 10, "x+y+t"), "paddle": (200, 5, "all")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", choices=sorted(PLAIN))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--mask")
    parser.add_argument("--policies", type=int)
    parser.add_argument("--rollouts", type=int)
    args = parser.parse_args()
    n_p, n_r, mask = DEFAULTS[args.problem]
    n_p = args.policies or n_p
    n_r = args.rollouts or n_r
    mask = args.mask or mask

    batched = tscobs.make_problem(args.problem)
    plain = PLAIN[args.problem]()
    STEPS["n"] = 0
    budget = tscobs.Budget(n_p, n_r, 0)
    reference = tscobs.evaluate(plain, mask, budget)
    steps = STEPS["n"]
    check = tscobs.evaluate(batched, mask, budget)
    assert np.array_equal(reference.returns, check.returns), "batched != plain"

    t_batched, t_plain = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        tscobs.evaluate(batched, mask, tscobs.Budget(n_p, n_r, 0, batch_size=n_p))
        t_batched.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        tscobs.evaluate(plain, mask, budget)
        t_plain.append(time.perf_counter() - t0)
    b, p = statistics.median(t_batched), statistics.median(t_plain)
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(
        f"machine: {platform.machine()} python {platform.python_version()} "
        f"numpy {np.__version__}, load average {load}"
    )
    print(
        f"{args.problem} {n_p} policies x {n_r} rollouts, mask {mask}: "
        f"{steps} policy-steps, medians of {args.repeats} runs"
    )
    print(f"batched: {b:.4f} s = {steps / b:,.0f} policy-steps/s")
    print(f"plain:   {p:.4f} s = {steps / p:,.0f} policy-steps/s")
    print(f"ratio batched/plain: {p / b:.1f}x (target >= 100x)")


if __name__ == "__main__":
    main()
