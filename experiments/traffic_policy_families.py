"""Which random-policy families give the method a usable signal on traffic?

For each family setting, rolls out N random policies (full RESCO mask) on ingolstadt7
over a given horizon and compares their returns (summed RESCO wait) and average delays
with the uniform-random and fixed-time controllers on the same SUMO seeds. Prints a
table; `--json` for the raw numbers.

usage: python experiments/traffic_policy_families.py [--policies 20] [--end 58200]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from tscobs import seeding
from tscobs.envs.tsc.controllers import simulate
from tscobs.problems.options import TrafficOptions
from tscobs.problems.traffic import TrafficProblem

SETTINGS = [
    ("linear", {}, None),
    ("linear, bias x0.1", {"bias": 0.1}, None),
    ("linear, max-green 60 s", {}, 60),
    ("softmax T=1", {"temperature": 1.0}, None),
    ("softmax T=10", {"temperature": 10.0}, None),
    ("softmax T=30", {"temperature": 30.0}, None),
    ("softmax T=50", {"temperature": 50.0}, None),
    ("softmax T=100", {"temperature": 100.0}, None),
    ("linear, max-green 20 s", {}, 20),
    ("mlp (16)", {"hidden": 16}, None),
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policies", type=int, default=20)
    parser.add_argument("--end", type=int, default=58200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    parser.add_argument(
        "--only",
        nargs="+",
        metavar="SETTING",
        help="run only the settings whose label starts with one of these",
    )
    args = parser.parse_args()
    seeds = seeding.env_seeds(args.seed, range(args.policies), [0])[:, 0]
    rows = []
    for label, options, max_green in SETTINGS:
        if args.only and not any(label.startswith(o) for o in args.only):
            continue
        family = label.split(",")[0].split(" ")[0]
        problem = TrafficProblem(
            "ingolstadt7",
            TrafficOptions(
                policy=family,
                policy_options=options,
                end_time=args.end,
                max_green=max_green or 0,  # 0: no limit
            ),
        )
        t0 = time.perf_counter()
        rollouts = problem.rollout(
            problem.space.all(), range(args.policies), [0], args.seed
        )
        seconds = (time.perf_counter() - t0) / args.policies
        problem.env.close()
        rows.append(
            (label, rollouts.returns[:, 0], rollouts.metrics["delay"][:, 0], seconds)
        )
    for controller in ("random", "fixed"):
        returns, delays = [], []
        t0 = time.perf_counter()
        for s in seeds[: min(len(seeds), 5)]:
            result = simulate("ingolstadt7", controller, int(s), end_time=args.end)
            returns.append(result["return"])
            delays.append(result["delay"])
        seconds = (time.perf_counter() - t0) / len(returns)
        rows.append(
            (f"controller: {controller}", np.array(returns), np.array(delays), seconds)
        )
    if args.json:
        print(
            json.dumps(
                [
                    {
                        "setting": r[0],
                        "returns": r[1].tolist(),
                        "delays": r[2].tolist(),
                        "seconds": r[3],
                    }
                    for r in rows
                ]
            )
        )
        return
    print(
        f"ingolstadt7, {args.end - 57600} s horizon, {args.policies} policies "
        "(controllers: 5 seeds)"
    )
    print(
        f"{'setting':<26} {'median return':>14} {'best return':>12} "
        f"{'median delay':>13} {'best delay':>11} {'s/episode':>10}"
    )
    for label, returns, delays, seconds in rows:
        print(
            f"{label:<26} {np.median(returns):14.0f} {returns.max():12.0f} "
            f"{np.median(delays):13.1f} {delays.min():11.1f} {seconds:10.2f}"
        )


if __name__ == "__main__":
    main()
