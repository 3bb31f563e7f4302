"""The one-training scorer: one mask-conditioned learner scores every mask.

Real DQN training on the grid world. The known answer (x+y, the mask fully trained
agents need) is asserted at the validated defaults, in the slow test; the others
check the mechanism: what the shared network sees, determinism, resume.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from tscobs.cli import main
from tscobs.problems.registry import make_problem
from tscobs.train import Execution, Learner, Oneshot, make_settings
from tscobs.train.conditioned import MaskConditionedEnv, draw_mask
from tscobs.train.envs import training_env
from tscobs.train.nets import pad
from tscobs.train.oneshot import oneshot


@pytest.fixture(scope="module")
def grid():
    return make_problem("gridworld")


def test_a_masked_out_input_changes_no_action(grid):
    env = MaskConditionedEnv(training_env(grid, grid.space.all()), grid.space.groups)
    learner = make_settings("dqn")
    from tscobs.train.dqn import DQN
    from tscobs.train.runner import _generators

    rng, generator = _generators(0)
    dqn = DQN(env.n_inputs, env.n_actions, learner, 10, rng, generator)
    env.set_mask(grid.space.mask("y"))
    rng = np.random.default_rng(3)
    changed_x = 0
    for _ in range(200):
        raw = rng.integers(-9, 10, size=3).astype(np.float32)
        other = raw.copy()
        other[0] += rng.integers(1, 5)  # x, masked out
        a, b = env._view([raw]), env._view([other])
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[0][3:], [0.0, 1.0, 0.0])  # the mask's bits
        assert dqn.greedy(pad(a, dqn.width))[0] == dqn.greedy(pad(b, dqn.width))[0]
        # y is observed: changing it changes the input the network sees
        moved = raw.copy()
        moved[1] += 1
        changed_x += not np.array_equal(env._view([moved])[0], a[0])
    assert changed_x == 200


def test_masks_are_drawn_by_a_counter_based_rule(grid):
    masks = grid.space.masks()
    drawn = [draw_mask(masks, 0, e) for e in range(400)]
    assert drawn == [draw_mask(list(reversed(masks)), 0, e) for e in range(400)]
    counts = {m: drawn.count(m) for m in masks}
    assert min(counts.values()) > 25  # every candidate gets trained on
    assert drawn != [draw_mask(masks, 1, e) for e in range(400)]


def _scores(root, grid, progress=None, checkpoint_seconds=30.0, executor=None):
    execution = Execution(executor, checkpoint_seconds=checkpoint_seconds)
    study = Oneshot(Learner("dqn"), 60, 3, seed=0, execution=execution)
    result = oneshot(grid, grid.space.masks(), study, root, progress)
    return {m.bitstring: v for m, v in result.values.items()}, result


@pytest.mark.slow
def test_the_same_seed_gives_the_same_scores_in_any_process(grid, tmp_path):
    here, result = _scores(tmp_path / "a", grid)
    assert result.cost == 60 + 3 * 8
    log = (tmp_path / "a" / "seed-0" / "log.csv").read_text().splitlines()
    assert log[0].startswith("episode,mask,return") and len(log) == 61
    code = (
        "import json, sys\n"
        "from tscobs.problems.registry import make_problem\n"
        "from tscobs.train import Learner, Oneshot\n"
        "from tscobs.train.oneshot import oneshot\n"
        "g = make_problem('gridworld')\n"
        "study = Oneshot(Learner('dqn'), episodes=60, eval_episodes=3, seed=0)\n"
        "r = oneshot(g, g.space.masks(), study, sys.argv[1])\n"
        "print(json.dumps({m.bitstring: v for m, v in r.values.items()}))\n"
    )
    env = {**os.environ, "PYTHONHASHSEED": "4321"}
    out = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "b")],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(out.stdout) == here


class StopRunError(Exception):
    """Raised by :func:`stop_after`'s progress callback: a run stopped part-way."""


def stop_after(n):
    """A progress callback that stops the run once ``n`` episodes are done."""
    seen = 0

    def progress(k):
        nonlocal seen
        seen += k
        if seen >= n:
            raise StopRunError

    return progress


@pytest.mark.slow
def test_an_interrupted_run_resumes_to_the_same_numbers(grid, tmp_path):
    whole, _ = _scores(tmp_path / "whole", grid)

    # Stopped in the training (episode 30 of 60), then in the evaluation (after
    # the 30 left and 12 more: four of the eight masks scored), then to the end.
    for n in (30, 30 + 12):
        with pytest.raises(StopRunError):
            _scores(
                tmp_path / "cut", grid, progress=stop_after(n), checkpoint_seconds=0.0
            )
    path = next((tmp_path / "cut" / "seed-0").glob("scores-*.json"))
    assert len(json.loads(path.read_text())["masks"]) == 4  # kept as each was scored
    again, _ = _scores(tmp_path / "cut", grid)
    assert again == whole


@pytest.mark.slow
def test_a_fresh_checkout_without_checkpoints_gives_the_same_scores(grid, tmp_path):
    # Checkpoints are not committed. A checkout of a run whose evaluation stopped
    # part-way evaluates the rest from the committed model.pt; one whose training
    # stopped part-way moves it to .orphaned/ and trains it again. Both give the
    # uninterrupted run's scores.
    whole, _ = _scores(tmp_path / "whole", grid)

    evaluating = tmp_path / "evaluating"
    with pytest.raises(StopRunError):
        _scores(evaluating, grid, progress=stop_after(60 + 12))  # 4 of 8 masks
    (evaluating / "seed-0" / "checkpoint.pt").unlink()
    assert (evaluating / "seed-0" / "model.pt").is_file()
    again, _ = _scores(evaluating, grid)
    assert again == whole
    assert not (evaluating / ".orphaned").exists()

    training = tmp_path / "training"
    with pytest.raises(StopRunError):
        _scores(training, grid, progress=stop_after(30), checkpoint_seconds=0.0)
    (training / "seed-0" / "checkpoint.pt").unlink()
    again, _ = _scores(training, grid)
    assert again == whole
    moved = training / ".orphaned" / "seed-0.0" / "log.csv"
    assert len(moved.read_text().splitlines()) == 1 + 30


@pytest.mark.slow
def test_a_run_directory_of_another_run_is_refused(grid, tmp_path):
    _scores(tmp_path / "r", grid)
    with pytest.raises(Exception, match="holds another training study"):
        study = Oneshot(Learner("dqn"), episodes=61)
        oneshot(grid, grid.space.masks(), study, tmp_path / "r")


@pytest.mark.slow
def test_search_oneshot_with_its_defaults_returns_x_plus_y(capsys, tmp_path):
    code = main(
        [
            "search",
            "gridworld",
            "--scorer",
            "oneshot",
            "--algo",
            "dqn",
            "--run-dir",
            str(tmp_path / "os"),
            "--json",
            "-q",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    report = json.loads(out)
    assert report["best"] == "x+y"
    assert report["episodes"] == 400 and report["eval_episodes"] == 20
    assert report["episodes_spent"] == 400 + 20 * 8
    # One unit of cost: training runs of one full run's episodes, and their share of
    # training all 8 masks on 2 seeds (it divided by one seed before: issue 40, 6).
    full = report["episodes_full"] / 8
    assert report["cost"]["training_runs"] == pytest.approx(560 / full)
    assert report["cost_share"] == pytest.approx(560 / full / 16)


def test_oneshot_options_are_checked_before_any_work(capsys, tmp_path):
    for args, message in [
        (["--scorer", "oneshot"], "--scorer oneshot needs --algo"),
        (
            ["--scorer", "oneshot", "--algo", "dqn", "--eta", "3"],
            "--eta does not apply to --scorer oneshot",
        ),
        (["--shared-episodes", "5"], "--shared-episodes needs --scorer oneshot"),
        (
            ["--scorer", "oneshot", "--algo", "dqn", "--metric", "delay"],
            "--metric delay is for traffic problems",
        ),
    ]:
        where = ["--run-dir", str(tmp_path / "x")] if "oneshot" in args else []
        code = main(["search", "gridworld", *args, *where])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_finalists_are_the_shared_networks_best_and_halving_chooses_among_them(
    capsys, tmp_path
):
    costs = tmp_path / "costs.yaml"
    costs.write_text(
        "sensors:\n  gps: {cost: 5, provides: [x, y]}\n"
        "  clock: {cost: 1, provides: [t]}\n"
    )
    code = main(
        [
            "search",
            "gridworld",
            "--scorer",
            "oneshot",
            "--algo",
            "dqn",
            "--shared-episodes",
            "60",
            "--eval-episodes",
            "3",
            "--finalists",
            "2",
            "--run-dir",
            str(tmp_path / "os"),
            "--json",
            "-q",
            "--objective",
            "cheapest",
            "--costs",
            str(costs),
            "--margin",
            "1000",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    report = json.loads(out)
    top2 = [m["mask"] for m in report["masks"][:2]]
    halved = report["finalists"]
    assert sorted(halved["settings"]["masks"]) == sorted(top2)
    assert report["best"] == halved["best"] and report["best"] in top2
    assert report["episodes_spent"] == 60 + 3 * 8 + halved["episodes"]
    # The cheapest adequate mask is a finalist; the Pareto rows are every mask as
    # the shared network scored it, then each of the finalists' rungs, a front each.
    assert report["objective"]["cheapest"]["mask"] in top2
    rows = report["objective"]["pareto"]
    stages = list(dict.fromkeys(r["stage"] for r in rows))
    assert stages[0] == "one training" and len(stages) == 1 + len(halved["rungs"])
    shared = [r for r in rows if r["stage"] == "one training"]
    assert {r["mask"] for r in shared} == {m["mask"] for m in report["masks"]}
    assert {r["value"] for r in shared} == {
        m[report["metric"]] for m in report["masks"]
    }
    for stage in stages[1:]:
        assert {r["mask"] for r in rows if r["stage"] == stage} <= set(top2)


@pytest.mark.slow
def test_the_evaluations_are_the_same_with_worker_processes(grid, tmp_path):
    # The masks' evaluations run as executor tasks: serial and in worker processes
    # they give the same scores (the shared training is the same run, copied).
    import shutil

    serial, _ = _scores(tmp_path / "serial", grid)
    shutil.copytree(tmp_path / "serial", tmp_path / "pooled")
    for scores in (tmp_path / "pooled" / "seed-0").glob("scores-*.json"):
        scores.unlink()
    from tscobs.executors import make_executor

    runner = make_executor("process", workers=2)
    try:
        pooled, _ = _scores(tmp_path / "pooled", grid, executor=runner)
    finally:
        runner.close()
    assert pooled == serial
