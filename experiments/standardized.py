"""The standardized random-policy family of issue 28: its pilot, temperature and table.

For each problem, with the pilot fixed in docs/validity_protocol.md (``standardize=3``
uniform-random episodes on traffic, 20 on the cheap secondary problems), prints:

- per feature group, the pilot's mean and standard deviation of the raw inputs (as
  the problem scales them: ``drq_norm`` on traffic), pooled over every input of every
  agent: docs/features.md's table;
- the softmax temperature chosen by the rule written down before any standardized
  score was seen: the temperature at which the mean action entropy of the family's
  policies 0-49 (seed 0, the full mask) over the pilot's standardized observations
  is half its maximum. It reads no return and no trained result.

usage: python experiments/standardized.py PROBLEM [PROBLEM ...] [--json]
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from tscobs.problems.policies import linear_scores
from tscobs.problems.registry import make_problem
from tscobs.problems.standardize import half_entropy_temperature, mean_entropy

PILOT_EPISODES = {"gridworld": 20, "paddle": 20, "paddle-hard": 20}
"""Pilot episodes per problem; 3 on every traffic map (1,080 decisions per signal)."""
TRAFFIC_PILOT = 3
POLICIES = 50
OPTIONS: dict[str, dict[str, Any]] = {
    "paddle-hard": {"variant": "hard"},
}


def _agents(problem: Any) -> list[tuple[tuple[int, ...], dict[str, list[int]]]]:
    """Per agent: its policy key and its groups' input indices."""
    if hasattr(problem, "agents"):
        env = problem.env
        return [((i,), env.layout(a)) for i, a in enumerate(env.possible_agents)]
    return [((), problem.groups)]


def measure(name: str) -> dict[str, Any]:
    base = name.split("-")[0] if name in OPTIONS else name
    episodes = PILOT_EPISODES.get(name, TRAFFIC_PILOT)
    options = {
        **OPTIONS.get(name, {}),
        "policy": "softmax",
        "standardize": episodes,
    }
    problem = make_problem(base, options)
    pilot = problem.pilot_observations(episodes)
    s = problem.standardizer
    agents = _agents(problem)
    table = s.group_table([groups for _, groups in agents])
    scores = []
    for i, (key, _) in enumerate(agents):
        z = s.apply(i, pilot[i])
        n_actions = (
            int(problem.env.action_space(problem.env.possible_agents[i]).n)
            if hasattr(problem, "agents")
            else problem.n_actions
        )
        params = problem.policy.sample(
            0, range(POLICIES), z.shape[1], n_actions, key=key
        )
        # (policies x steps x actions): every policy on every pilot step
        scores.append(
            np.stack(
                [
                    linear_scores(
                        {"W": params["W"][k : k + 1].repeat(len(z), 0)}, "W", z
                    )
                    for k in range(POLICIES)
                ]
            )
        )
    t = half_entropy_temperature(scores)
    return {
        "problem": name,
        "pilot_episodes": episodes,
        "steps": int(sum(len(x) for x in pilot)),
        "groups": table,
        "temperature": t,
        "entropy_at_50": mean_entropy(scores, 50.0),
        "statistics": s.digest(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="+")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    for name in args.problems:
        report = measure(name)
        if args.json:
            print(json.dumps(report))
            continue
        groups = "  ".join(f"{g} {v['std']:.3g}" for g, v in report["groups"].items())
        print(
            f"{name}: pilot {report['pilot_episodes']} episodes ({report['steps']} "
            f"steps); raw std per group: {groups}; half-entropy temperature "
            f"{report['temperature']:.3g} (entropy at T=50: "
            f"{report['entropy_at_50']:.2f})",
            flush=True,
        )


if __name__ == "__main__":
    main()
