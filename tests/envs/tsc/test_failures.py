"""Sensor failures (issue 42): settings, schedules, what a failed input shows, and
that a problem without them is exactly what it was before failures existed."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from tscobs import seeding
from tscobs.envs.tsc import sumo
from tscobs.envs.tsc.failures import (
    FAILURES,
    FailureSettings,
    failure_settings,
    outages,
)
from tscobs.errors import ProblemError
from tscobs.fingerprint import problem_fingerprint
from tscobs.problems.registry import make_problem
from tscobs.problems.traffic import TrafficProblem

# Computed with the code before issue 42 (commit 59cc27d), SUMO as the stores were
# made: the configs, byte for byte, and the stores' fingerprints at seed 0.
BEFORE = {
    "ingolstadt7": (
        {},
        '{"controlled": null, "end_time": 61200, "groups": ["phase", "approach", '
        '"wait", "queue", "speed"], "map": "ingolstadt7", "max_green": null, "net": '
        '"ingolstadt7.net.xml", "policy": "linear", "policy_options": {}, "problem": '
        '"traffic", "reward": "wait", "routes": ["ingolstadt7.rou.xml"], "scale": '
        '"drq_norm", "start_time": 57600, "step_length": 10, "yellow_length": 3}',
        "f0d140ba9d0edd76b8f7c8d01f81d6cc",
    ),
    "cologne8": (
        {"policy": "softmax", "temperature": "50"},
        None,
        "72f18540c0a0ae34ee6da92f4c49029f",
    ),
    "grid4x4": ({"end_time": "600"}, None, "38b5be575436dc66a8d690f21ed0a777"),
}


@pytest.fixture
def stores_sumo(monkeypatch):
    monkeypatch.setattr(sumo, "installed_version", lambda: sumo.STORES_MADE_WITH)


@pytest.mark.parametrize("name", sorted(BEFORE))
def test_without_failures_the_config_and_fingerprint_are_as_before(name, stores_sumo):
    options, text, digest = BEFORE[name]
    for extra in (
        {},
        {"failure_rate": "0"},
        {"failure_rate": "0", "failure_minutes": "5"},
    ):
        problem = make_problem(name, {**options, **extra})
        assert "failures" not in problem.config()
        if text is not None:
            assert json.dumps(problem.config(), sort_keys=True, default=str) == text
        assert problem_fingerprint(problem, 0) == digest
    on = make_problem(name, {**options, "failure_rate": "0.1"})
    assert on.config()["failures"] == {"rate": 0.1, "minutes": 30.0, "mode": "zero"}
    assert problem_fingerprint(on, 0) != digest
    noisy = make_problem(
        name,
        {
            **options,
            "failure_rate": "0.1",
            "failure_mode": "noise",
            "failure_noise": "0.5",
        },
    )
    assert noisy.config()["failures"]["noise"] == 0.5
    assert problem_fingerprint(noisy, 0) != problem_fingerprint(on, 0)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"failure_rate": "-0.1"}, "failure_rate must be at least 0"),
        ({"failure_rate": "0.1", "failure_minutes": "0"}, "failure_minutes"),
        ({"failure_minutes": "-3"}, "failure_minutes"),  # checked even when off
        ({"failure_rate": "0.1", "failure_mode": "garbage"}, "unknown failure_mode"),
        ({"failure_rate": "0.1", "failure_mode": "noise"}, "needs failure_noise > 0"),
        ({"failure_rate": "1", "failure_noise": "0.2"}, "is for failure_mode=noise"),
        ({"failure_rate": "nan"}, "failure_rate"),
        ({"failure_rate": "x"}, "must be a number"),
        ({"failure_rate": "1", "failure_groups": "camera"}, "unknown group 'camera'"),
        ({"failure_rate": "1", "failure_groups": "phase"}, "phase has no sensor"),
        ({"failure_rate": "1", "failure_groups": "wait+wait"}, "listed twice"),
    ],
)
def test_bad_failure_options_are_one_line(options, message):
    with pytest.raises(ProblemError, match=message) as caught:
        make_problem("ingolstadt7", options)
    assert "\n" not in str(caught.value)


def test_settings_are_frozen_and_checked():
    s = FailureSettings(0.5, 20.0, "hold")
    with pytest.raises(AttributeError):
        s.rate = 1.0  # type: ignore[misc]
    with pytest.raises(ProblemError, match="positive number of failures"):
        FailureSettings(0.0)
    assert failure_settings(0.0) is None
    assert s.down_share == pytest.approx((0.5 / 3) / (1 + 0.5 / 3))
    with (  # the old keyword form (TrafficOptions' failure_* fields are checked)
        pytest.warns(DeprecationWarning, match="TrafficOptions"),
        pytest.raises(ProblemError, match="FailureSettings"),
    ):
        TrafficProblem("ingolstadt7", failures={"rate": 1})


def test_outages_keep_the_long_run_share_and_reuse_draws_across_rates():
    s = FailureSettings(2.0, 15.0)
    duration = 3600.0 * 200
    down = sum(
        end - start for start, end in outages(s, seeding.rng(0, FAILURES, 9), duration)
    )
    assert down / duration == pytest.approx(s.down_share, abs=0.04)
    # at the start: the stationary probability of being down
    starts = [outages(s, seeding.rng(k, FAILURES, 9), 1.0) for k in range(4000)]
    share = np.mean([bool(o) and o[0][0] == 0.0 for o in starts])
    assert share == pytest.approx(s.down_share, abs=0.03)
    a = outages(s, seeding.rng(3, FAILURES, 1), 3600.0)
    assert a == outages(s, seeding.rng(3, FAILURES, 1), 3600.0)


def _episode(problem, seed, mask="all"):
    env = problem.training_env(problem.space.mask(mask), "wait")
    observations = [np.stack(env.reset(seed))]
    failed = [env.failed_groups()]
    total = 0.0
    step = None
    while step is None or not step.done:
        step = env.step([k % n for k, n in enumerate(env.n_actions)])
        observations.append(np.stack(step.obs))
        failed.append(env.failed_groups())
        total += float(np.sum(step.rewards))
    schedule = env.env.failure_schedule()
    layout = env.input_groups()
    env.close()
    return np.stack(observations), schedule, failed, total, layout


@pytest.mark.sumo
@pytest.mark.slow
def test_what_a_failed_input_shows(grid):
    base = {"end_time": "300"}
    folder = str(grid.net.parent)
    clean = make_problem(folder, base)
    obs0, _, failed0, _, layout = _episode(clean, 5)
    assert all(f == frozenset() for row in failed0 for f in row)
    opts = {**base, "failure_rate": "6", "failure_minutes": "2"}
    runs = {
        mode: _episode(make_problem(folder, {**opts, "failure_mode": mode, **extra}), 5)
        for mode, extra in (
            ("zero", {}),
            ("hold", {}),
            ("noise", {"failure_noise": "0.3"}),
        )
    }
    zero_obs, schedule, failed, _, _ = runs["zero"]
    assert set(schedule) and all(
        not down.any() for agent in schedule.values() for down in [agent["phase"]]
    )  # the controller's own phase never fails
    n_failed = 0
    for a, agent in enumerate(schedule):
        per_lane = len(layout[a]["phase"])
        for g, down in schedule[agent].items():
            columns = np.asarray(layout[a][g]).reshape(per_lane, -1)
            assert down.shape == (len(obs0), per_lane)
            for t in range(len(obs0)):
                assert (g in failed[t][a]) == bool(down[t].any())
                for lane in range(per_lane):
                    cols = columns[lane]
                    # Same actions, so the same traffic: a working input is exact.
                    if not down[t, lane]:
                        assert np.array_equal(zero_obs[t, a, cols], obs0[t, a, cols])
                        continue
                    n_failed += 1
                    assert not zero_obs[t, a, cols].any()
                    held = runs["hold"][0][t, a, cols]
                    before = [u for u in range(t) if not down[u, lane]]
                    last = obs0[before[-1], a, cols] if before else 0.0 * held
                    assert np.array_equal(held, last)
                    noisy = runs["noise"][0][t, a, cols]
                    assert (noisy >= 0).all()
    assert n_failed > 50
    # The same seed, the same failures; another seed, others.
    again = _episode(make_problem(folder, {**opts, "failure_mode": "zero"}), 5)
    assert np.array_equal(again[0], zero_obs)
    other = _episode(make_problem(folder, {**opts, "failure_mode": "zero"}), 6)[1]
    assert any(
        not np.array_equal(schedule[a][g], other[a][g])
        for a in schedule
        for g in schedule[a]
    )
    # Only the chosen groups fail, exactly as they do when every group fails.
    only = make_problem(folder, {**opts, "failure_groups": "queue+approach"})
    assert only.config()["failures"]["groups"] == ["approach", "queue"]
    chosen = _episode(only, 5)[1]
    for a in chosen:
        for g, down in chosen[a].items():
            if g in ("approach", "queue"):
                assert np.array_equal(down, schedule[a][g])
            else:
                assert not down.any()
    # A mask that observes fewer groups gets the same failures of those it has.
    masked = _episode(
        make_problem(folder, {**opts, "failure_mode": "zero"}), 5, "approach+queue"
    )[1]
    for a in masked:
        assert set(masked[a]) == {"approach", "queue"}
        for g, down in masked[a].items():
            assert np.array_equal(down, schedule[a][g])


DRIVER = r"""
import json, sys
import numpy as np
from tscobs.problems.registry import make_problem

folder = sys.argv[1]
problem = make_problem(folder, {"end_time": "300", "failure_rate": "4",
                                "failure_minutes": "3", "failure_mode": "noise",
                                "failure_noise": "0.2"})
result = problem.rollout(problem.space.all(), [0, 1], [0], 0)
env = problem.env
env.reset(seed=11)
schedule = {a: {g: np.flatnonzero(d).tolist() for g, d in s.items()}
            for a, s in env.failure_schedule().items()}
print(json.dumps({"returns": result.returns.tolist(), "schedule": schedule},
                 sort_keys=True))
env.close()
"""


@pytest.mark.sumo
@pytest.mark.slow
def test_the_same_seed_gives_the_same_failures_in_two_processes(grid):
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", DRIVER, str(grid.net.parent)],
            env=dict(os.environ, PYTHONHASHSEED=str(h)),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for h in (0, 1)
    ]
    outs = []
    for proc in procs:
        out, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err[-3000:]
        outs.append(out.strip().splitlines()[-1])
    assert outs[0] == outs[1]
    parsed = json.loads(outs[0])
    assert any(v for s in parsed["schedule"].values() for v in s.values())
    # and a process without failures gives other returns for the same policies
    clean = make_problem(str(grid.net.parent), {"end_time": "300"})
    plain = clean.rollout(clean.space.all(), [0, 1], [0], 0).returns.tolist()
    clean.env.close()
    assert plain != parsed["returns"]


@pytest.mark.sumo
@pytest.mark.slow
def test_every_executor_gives_the_same_failures(grid):
    # The problem (and its failure model) is pickled into worker processes; each
    # draws the failures of an episode from its seed alone.
    from tscobs.executors import make_executor
    from tscobs.executors.tasks import Task

    problem = make_problem(
        str(grid.net.parent),
        {
            "end_time": "300",
            "failure_rate": "6",
            "failure_minutes": "2",
            "failure_mode": "hold",
        },
    )
    mask = problem.space.mask("approach+wait+queue")
    work = [Task(mask, (0, 1), (0,), 0), Task(mask, (2,), (0, 1), 0)]
    results = {}
    for kind in ("serial", "process"):
        runner = make_executor(kind, workers=2)
        try:
            got = dict(runner.run(problem, work))
        finally:
            runner.close()
        results[kind] = [got[t].returns.tolist() for t in work]
    problem.env.close()
    assert results["process"] == results["serial"]
    clean = make_problem(str(grid.net.parent), {"end_time": "300"})
    plain = [
        clean.rollout(t.mask, t.policies, t.rollouts, 0).returns.tolist() for t in work
    ]
    clean.env.close()
    assert plain != results["serial"]
