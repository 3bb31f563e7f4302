"""tscobs robustness (issue 42): trained agents under sensor failures, real SUMO and
real training on a generated 2x2 grid."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from tscobs.cli import main
from tscobs.envs.tsc.generate import generate
from tscobs.problems.registry import make_problem
from tscobs.train import Learner, Oneshot, ProblemRecord
from tscobs.train.conditioned import MaskConditionedEnv
from tscobs.train.oneshot import oneshot

# Every test here trains (the module's runs) and runs SUMO episodes.
pytestmark = [pytest.mark.sumo, pytest.mark.slow]

SHORT = {"end_time": "300"}


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A 2x2 grid, a 2-episode `tscobs train` run and a 2-episode one-training run."""
    root = tmp_path_factory.mktemp("robustness")
    grid = generate("grid", root / "grid", size=2, end=300)
    folder = str(grid.net.parent)
    trained = root / "train"
    code = main(
        [
            "train",
            folder,
            "-m",
            "approach+queue",
            "--episodes",
            "2",
            "-o",
            "end_time=300",
            "--run-dir",
            str(trained),
            "-q",
        ]
    )
    assert code == 0
    problem = make_problem(folder, SHORT)
    space = problem.space
    shared = root / "oneshot"
    study = Oneshot(
        Learner("dqn"),
        episodes=2,
        eval_episodes=1,
        metric="waiting_time",
        higher_is_better=False,
        record=ProblemRecord(folder, SHORT),
    )
    result = oneshot(
        problem,
        [space.mask("approach+queue"), space.mask("wait"), space.all()],
        study,
        shared,
    )
    return folder, trained, shared, result


def test_robustness_writes_json_csv_and_plot(capsys, tmp_path, runs):
    folder, trained, shared, scored = runs
    csv, plot = tmp_path / "r.csv", tmp_path / "r.png"
    args = ["robustness", str(trained), str(shared), "--failure-rate", "0"]
    args += ["--failure-rate", "6", "--failure-minutes", "3", "--episodes", "1"]
    args += ["-m", "wait", "-m", "all", "--csv", str(csv), "--plot", str(plot)]
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    report = json.loads(out)
    rows = report["rows"]
    # train: 1 mask x 2 rates; one training: 2 masks x (fallback or not) x 2 rates
    assert len(rows) == 2 + 2 * 2 * 2
    assert {r["policy"] for r in rows} == {"dqn", "oneshot-dqn"}
    by = {(r["run"], r["bits"], r["fallback"], r["failure_rate"]): r for r in rows}
    for bits in ("00100", "11111"):
        at0 = by[(str(shared), bits, False, 0.0)]
        # No failures: the fallback changes nothing, and the one-training scorer's
        # own evaluation (the same episode seed) is reproduced exactly.
        assert at0["waiting_time"] == by[(str(shared), bits, True, 0.0)]["waiting_time"]
        mask = make_problem(folder, SHORT).space.mask(bits)
        assert at0["per_episode"] == [scored.per_episode[mask]]
        assert at0["rise"] == 0.0
    assert all(np.isfinite(r["waiting_time"]) and r["waiting_time"] > 0 for r in rows)
    table = pd.read_csv(csv)
    assert len(table) == len(rows)
    assert set(table.columns) >= {"mask", "policy", "fallback", "failure_rate", "low"}
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The text table, the same numbers again (the same seeds, the same failures).
    again = tmp_path / "again.csv"
    code, out, err = run(capsys, *args[:-4], "--csv", str(again))
    assert code == 0, err
    assert "rise" in out and "oneshot-dqn" in out
    pd.testing.assert_frame_equal(pd.read_csv(again), table)


def test_the_fallback_masks_out_a_failed_group(runs):
    folder = runs[0]
    problem = make_problem(
        folder, {**SHORT, "failure_rate": "30", "failure_minutes": "2"}
    )
    groups = problem.space.groups
    env = MaskConditionedEnv(
        problem.training_env(problem.space.all(), None), groups, fallback=True
    )
    env.set_mask(problem.space.mask("approach+wait+queue"))
    columns = env.input_groups()
    seen = 0
    try:
        obs = env.reset(3)
        for _ in range(12):
            for a, failed in enumerate(env.failed_groups()):
                bits = obs[a][-len(groups) :]
                for k, g in enumerate(groups):
                    expected = g in ("approach", "wait", "queue") and g not in failed
                    assert bits[k] == float(expected)
                    if g in failed:
                        seen += 1
                        assert not obs[a][columns[a][g]].any()
            obs = env.step([0] * len(env.agents)).obs
    finally:
        env.close()
    assert seen > 0


BAD = [
    (["--failure-rate", "-1"], "failure_rate must be at least 0"),
    (["--failure-rate", "1", "--failure-minutes", "0"], "failure_minutes"),
    (["--failure-rate", "1", "--failure-mode", "smoke"], "unknown failure_mode"),
    (["--failure-rate", "1", "--failure-rate", "1"], "given twice"),
    (["--failure-rate", "1", "--plot", "OUT/r.txt"], "cannot write a figure"),
    (["--failure-rate", "1", "--csv", "OUT/r.png", "--plot", "OUT/r.png"], "both name"),
    (["--failure-rate", "1", "--csv", "TRAIN/r.csv"], "lies inside run directory"),
    (["--failure-rate", "1", "--episodes", "0"], "'--episodes': 0 is not"),
    (["--failure-rate", "1", "-m", "wait"], "--mask chooses among a one-training"),
    (["--failure-rate", "1", "--failure-groups", "phase"], "phase has no sensor"),
    (["--failure-rate", "1", "--failure-groups", "cars"], "unknown group 'cars'"),
]


@pytest.mark.parametrize(("extra", "message"), BAD)
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, runs, extra, message):
    trained = runs[1]
    extra = [
        e.replace("OUT", str(tmp_path)).replace("TRAIN", str(trained)) for e in extra
    ]
    code, out, err = run(capsys, "robustness", str(trained), *extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []
    assert not (trained / "r.csv").exists()


def test_a_folder_that_is_no_run_is_refused(capsys, tmp_path, runs):
    code, _, err = run(capsys, "robustness", str(tmp_path), "--failure-rate", "1")
    assert code == 2 and "is not a training run's folder" in err
    shared = runs[2]
    code, _, err = run(
        capsys, "robustness", str(shared), "--failure-rate", "1", "-m", "speed"
    )
    assert code == 2 and "is not a candidate of" in err


def test_search_objective_robust_scores_the_shared_network_under_failures(
    capsys, tmp_path, runs
):
    folder = runs[0]
    root = tmp_path / "shared"
    args = ["search", folder, "-o", "end_time=300", "--scorer", "oneshot"]
    args += ["--algo", "dqn", "--shared-episodes", "2", "--eval-episodes", "2"]
    args += ["--masks", "wait", "--masks", "approach+queue", "--masks", "all"]
    args += ["--run-dir", str(root), "--objective", "robust", "--failure-rate", "6"]
    args += ["--failure-minutes", "3"]
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    report = json.loads(out)
    objective = report["objective"]
    assert objective["failure_rate"] == 6.0 and objective["failure_minutes"] == 3.0
    under = {r["bits"]: r["per_episode"] for r in objective["masks_under_failures"]}
    assert set(under) == {"00100", "01010", "11111"}
    plain = {m["bits"]: m["per_episode"] for m in report["masks"]}
    assert under != plain  # the same episodes, now with failures
    assert objective["cheapest"]["bits"] in under
    best = min(under, key=lambda b: np.mean(under[b]))
    assert objective["best"]["bits"] == best
    assert report["episodes_spent"] == 2 + 2 * 2 * 3
    # The scores are kept beside the run's and read again: the same answer.
    (scores,) = (root / "seed-0").glob("scores-waiting_time-k2-failures-*.json")
    code, again, err = run(capsys, *args, "--json")
    assert code == 0, err
    assert json.loads(again)["objective"] == objective
    # The problem itself is unchanged: its plain scores are those of no failures.
    assert json.loads(again)["masks"] == report["masks"]
    assert scores.is_file()


ROBUST_BAD = [
    (["--objective", "robust"], "--objective robust needs --failure-rate"),
    (["--failure-rate", "1"], "--failure-rate needs --objective robust"),
    (["--failure-minutes", "5"], "--failure-minutes needs --objective robust"),
]


@pytest.mark.parametrize(("extra", "message"), ROBUST_BAD)
def test_search_objective_robust_bad_input(capsys, tmp_path, runs, extra, message):
    target = tmp_path / "never"
    args = ["search", runs[0], "--scorer", "oneshot", "--algo", "dqn"]
    code, out, err = run(capsys, *args, "--run-dir", str(target), *extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and message in err, err
    assert not target.exists()


@pytest.mark.parametrize(
    ("scorer", "message"),
    [
        ("prior", "--objective robust with --scorer prior needs --confirm K"),
        ("tail", "use --scorer oneshot, train or prior --confirm K, not --scorer tail"),
    ],
)
def test_objective_robust_is_for_the_scorers_that_train(capsys, scorer, message):
    args = ["search", "cologne8", "--scorer", scorer, "--objective", "robust"]
    code, out, err = run(
        capsys, *args, *(["--algo", "dqn"] if scorer == "prior" else [])
    )
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err
    code, _, err = run(
        capsys, "search", "gridworld", "--scorer", "tail", "--failure-rate", "1"
    )
    assert code == 2 and "--failure-rate needs --scorer train, oneshot or prior" in err


def test_the_old_keyword_form_warns_and_gives_the_same_rows(runs):
    # evaluate_robustness(records, rates, minutes=..., ...) works for one release.
    from tscobs.train.robustness import (
        FailureModel,
        RobustnessStudy,
        evaluate_robustness,
        read_run,
    )

    records = [read_run(runs[1])]
    study = RobustnessStudy((0.0, 6.0), FailureModel(minutes=3.0), episodes=1, seed=1)
    new = evaluate_robustness(records, study)
    with pytest.warns(DeprecationWarning, match=r"RobustnessStudy\(rates") as record:
        old = evaluate_robustness(records, [0, 6], minutes=3, episodes=1, seed=1)
    assert record[0].filename == __file__  # the caller's line
    assert json.dumps([r.to_dict() for r in old]) == json.dumps(
        [r.to_dict() for r in new]
    )  # (NaN bounds: one seed and one episode give no interval)
    assert [r.failure_rate for r in new] == [0.0, 6.0]
