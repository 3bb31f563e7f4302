"""Traffic rollouts are a function of the seed alone (issue 14.1).

libsumo's results depend on the memory layout of the process it runs in: the same seed
and the same calls gave another return when anything else in the process had touched
the heap differently (another ``PYTHONHASHSEED``, other episodes before, a tracer).
Here the same rollouts run in fresh processes under different hash seeds, and within
each process again in another order with the C heap stirred between steps (what the
evaluate path and the tracer did by accident); returns and every metric must be equal
bit for bit. The cologne1 policies are ones whose episodes took the other branch under
the old in-process backend (so this test fails there); the generated grid has several
signals.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tscobs.envs.tsc.generate import generate

pytestmark = pytest.mark.sumo

DRIVER = r"""
import json, random, sys
from tscobs.envs.tsc.network import custom
from tscobs.problems.options import TrafficOptions
from tscobs.problems.traffic import TrafficProblem

rows = []
for case in json.loads(sys.argv[1]):
    if case.get("net"):
        where = custom(case["net"], [case["routes"]], end_time=case["end_time"])
        controlled = ",".join(case.get("controlled") or ())
        problem = TrafficProblem(where, TrafficOptions(controlled=controlled))
    else:
        options = TrafficOptions(end_time=case["end_time"])
        problem = TrafficProblem(case["map"], options)
    env = problem.env
    step, reset = env.step, env.reset
    rng = random.Random(0)
    kept = []

    def stir():
        # C-heap allocations of odd sizes, some kept, some freed: a different
        # memory layout from here on.
        for _ in range(rng.randrange(1, 12)):
            kept.append(bytearray(rng.randrange(600, 40000)))
        while len(kept) > 200:
            del kept[rng.randrange(len(kept))]

    def stirred_step(actions):
        stir()
        return step(actions)

    def stirred_reset(**kwargs):
        stir()
        return reset(**kwargs)

    mask = problem.space.mask("all")
    for stir_seed, policies in case["runs"]:
        if stir_seed:
            rng.seed(stir_seed)
            env.step, env.reset = stirred_step, stirred_reset
        else:
            env.step, env.reset = step, reset
        result = problem.rollout(mask, policies, case["rollouts"], 0)
        metrics = sorted(result.metrics.items())
        for i, k in enumerate(policies):
            row = {
                "case": case["name"],
                "policy": k,
                "returns": result.returns[i].tolist(),
                "metrics": {m: v[i].tolist() for m, v in metrics},
            }
            # repr-exact floats (NaN included) in a canonical text
            rows.append(json.dumps(row, sort_keys=True))
    env.close()
print(json.dumps(rows))
"""


def _run(cases: list[dict], hash_seed: int) -> subprocess.Popen[str]:
    env = dict(os.environ, PYTHONHASHSEED=str(hash_seed))
    return subprocess.Popen(
        [sys.executable, "-c", DRIVER, json.dumps(cases)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.slow
def test_returns_and_metrics_depend_on_the_seed_only(tmp_path):
    grid = generate("grid", tmp_path / "grid", size=2, end=300, demand=1800)
    cologne = [10, 13, 14, 21]
    ingolstadt = [0, 1]
    grid_policies = [0, 1, 2, 3]
    cases = [
        {
            "name": "cologne1",
            "map": "cologne1",
            "end_time": 26400,  # 20 minutes after its start
            "rollouts": [0],
            # in order; then reversed, with the heap stirred between steps
            "runs": [[0, cologne], [7, cologne[::-1]]],
        },
        {
            # A RESCO map with several signals (7), a short horizon.
            "name": "ingolstadt7",
            "map": "ingolstadt7",
            "end_time": 57900,  # 5 minutes after its start
            "rollouts": [0],
            "runs": [[0, ingolstadt], [5, ingolstadt[::-1]]],
        },
        {
            "name": "grid",
            "net": str(grid.net),
            "routes": str(grid.routes),
            "end_time": 300,
            "rollouts": [0, 1],
            "runs": [[0, grid_policies], [11, grid_policies[::-1]]],
        },
    ]
    # Two fresh processes at once, one per hash seed.
    procs = {h: _run(cases, h) for h in (0, 1)}
    rows: dict[tuple[str, int], dict[str, list[str]]] = {}
    for h, proc in procs.items():
        out, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err[-3000:]
        for row in json.loads(out.strip().splitlines()[-1]):
            d = json.loads(row)
            rows.setdefault((d["case"], d["policy"]), {}).setdefault(
                f"PYTHONHASHSEED={h}", []
            ).append(row)
    assert len(rows) == len(cologne) + len(ingolstadt) + len(grid_policies)
    for (case, policy), by_run in rows.items():
        assert all(len(v) == 2 for v in by_run.values())
        distinct = {row for runs in by_run.values() for row in runs}
        assert len(distinct) == 1, (
            f"{case} policy {policy}: different results for the same seed: "
            + " | ".join(f"{k}: {v}" for k, v in by_run.items())
        )
        d = json.loads(distinct.pop())
        assert all(r < 0 for r in d["returns"])  # vehicles did wait
        assert all(t > 0 for t in d["metrics"]["trips"])


@pytest.mark.slow
def test_every_executor_gives_the_same_traffic_rollouts():
    # The cologne1 policies whose episodes flipped under the in-process backend, on
    # each executor: here, two worker processes, and a local Ray cluster.
    import numpy as np

    from tscobs.executors import make_executor
    from tscobs.executors.tasks import Task
    from tscobs.problems.options import TrafficOptions
    from tscobs.problems.traffic import TrafficProblem

    problem = TrafficProblem("cologne1", TrafficOptions(end_time=26400))
    mask = problem.space.mask("all")
    work = [Task(mask, (13, 21), (0,), 0), Task(mask, (10, 14), (0,), 0)]
    results = {}
    kinds = ["serial", "process"]
    try:
        import ray  # noqa: F401

        kinds.append("ray")
    except ImportError:
        pass
    for kind in kinds:
        runner = make_executor(kind, workers=2)
        try:
            got = dict(runner.run(problem, work))
        finally:
            runner.close()
        results[kind] = np.concatenate([got[t].returns for t in work])
    problem.env.close()
    for kind in kinds[1:]:
        np.testing.assert_array_equal(results[kind], results["serial"], err_msg=kind)
