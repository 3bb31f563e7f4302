"""tscobs search --scorer train: successive halving of short training runs.

Real DQN training on the grid world, with tiny budgets (5 to 20 episodes), so no
known answer is asserted: DQN needs a few hundred episodes to learn the grid world
(tests/train/test_learning.py), and below 100 every mask scores about alike. What is
checked is the mechanism: the rungs, the resume, the prefix property and the inputs.
"""

import itertools
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tscobs.cli import main
from tscobs.errors import TscobsError
from tscobs.problems.registry import make_problem
from tscobs.train import Execution, Halving, Learner, TrainRun, load_logs, train
from tscobs.train.halving import (
    halving_cost,
    rung_episodes,
    schedule,
    successive_halving,
)

BASE = ["search", "gridworld", "--scorer", "train", "--algo", "dqn"]
TINY = ["--min-episodes", "5", "--max-episodes", "20", "--eta", "2", "--seeds", "1"]
FOUR = ["--masks", "x+y", "--masks", "x", "--masks", "t", "--masks", "none"]
VALIDITY = Path(__file__).parents[2] / "runs" / "validity" / "gridworld"


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def logs(root):
    return {
        p.relative_to(root): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(Path(root).glob("*/seed-*/log.csv"))
    }


@pytest.fixture(scope="module")
def grid():
    return make_problem("gridworld")


def test_the_schedule_and_its_cost():
    assert rung_episodes(5, 20, 2) == [5, 10, 20]
    assert rung_episodes(25, 200, 2) == [25, 50, 100, 200]
    assert rung_episodes(5, 100, 3) == [5, 15, 45, 100]
    assert rung_episodes(7, 7, 2) == [7]
    # 8 masks: 8, 4, then 2, which leave one: no rung trains a single mask.
    assert schedule(8, 25, 200, 2) == [(25, 8), (50, 4), (100, 2)]
    assert schedule(8, 5, 10, 2) == [(5, 8), (10, 4)]  # stops at max episodes
    assert halving_cost(8, 5, 25, 200, 2) == 5 * (8 * 25 + 4 * 25 + 2 * 50)
    with pytest.raises(TscobsError, match="eta must be greater than 1"):
        rung_episodes(5, 20, 1.0)


@pytest.mark.slow
def test_halving_keeps_the_best_half_per_rung_and_resumes_for_free(
    capsys, tmp_path, grid
):
    root = tmp_path / "halving"
    csv = tmp_path / "rungs.csv"
    args = [*BASE, *TINY, "--run-dir", str(root)]
    code, out, err = run(capsys, *args, "--json", "--csv", str(csv))
    assert code == 0, err
    report = json.loads(out)
    assert report["command"] == "search" and report["problem"] == "gridworld"
    rungs = report["rungs"]
    assert [r["episodes"] for r in rungs] == [5, 10, 20]
    # Half of each rung goes on, and the masks tied with the last of them.
    sizes = [len(r["masks"]) for r in rungs]
    assert sizes[0] == 8 and sizes[1] >= 4 and sizes[2] >= 2
    for rung, nxt in itertools.pairwise(rungs):
        values = [m["value"] for m in rung["masks"]]
        assert values == sorted(values, reverse=True)  # best first (return)
        kept = [m["mask"] for m in rung["masks"] if m["kept"]]
        assert kept == [m["mask"] for m in rung["masks"]][: len(nxt["masks"])]
        assert sorted(kept) == sorted(m["mask"] for m in nxt["masks"])
    assert report["best"] == rungs[-1]["masks"][0]["mask"]
    assert (
        report["episodes"]
        == report["trained"]
        == (sizes[0] * 5 + sizes[1] * 5 + sizes[2] * 10)
    )
    assert report["episodes_full"] == 8 * 20
    assert f"rung 3/3: {sizes[2]} masks to 20 episodes" in err  # progress on stderr
    assert len(pd.read_csv(csv)) == sum(sizes)
    # Every run is an ordinary run directory of a whole 20-episode run.
    for masks in rungs[0]["masks"]:
        folder = root / f"dqn-{masks['bits']}"
        settings = json.loads((folder / "settings.json").read_text())
        assert settings["episodes"] == 20 and settings["seeds"] == [0]
        done = max(
            r["episodes"]
            for r in rungs
            if any(m["mask"] == masks["mask"] for m in r["masks"])
        )
        assert len(load_logs(folder)) == done
    # (3) Run again: every rung is on disk, nothing is trained or rewritten.
    before = logs(root)
    code, again, err = run(capsys, *args, "--json")
    assert code == 0, err
    assert json.loads(again)["trained"] == 0
    assert json.loads(again)["rungs"] == rungs
    assert logs(root) == before
    # The table: one per rung, the choice and the cost.
    code, text, _ = run(capsys, *args, "-q")
    assert code == 0
    assert "rung 1: 5 episodes (last 5)" in text and "kept" in text
    assert f"best mask: {report['best']} [" in text
    spent = report["episodes"]
    assert f"training episodes: {spent} of 160" in text and "this run trained 0" in text
    # (4) A rung's run is the prefix of the whole run of the same seed.
    whole = train(grid, "x+y", TrainRun(Learner("dqn"), 20)).drop(columns="seconds")
    part = pd.read_csv(root / "dqn-110" / "seed-0" / "log.csv").drop(columns="seconds")
    pd.testing.assert_frame_equal(part, whole.iloc[: len(part)], check_dtype=False)


@pytest.mark.slow
def test_the_same_seed_gives_the_same_output(capsys, tmp_path):
    outs = []
    for name in ("a", "b"):
        code, out, err = run(
            capsys,
            *BASE,
            *TINY,
            *FOUR,
            "--seeds",
            "2",
            "--seed",
            "3",
            "--json",
            "--run-dir",
            str(tmp_path / name),
        )
        assert code == 0, err
        report = json.loads(out)
        assert report.pop("run_dir") == str(tmp_path / name)
        outs.append(report)
    assert outs[0] == outs[1]
    assert outs[0]["settings"]["seeds"] == [3, 4]
    sizes = [len(r["masks"]) for r in outs[0]["rungs"]]
    assert sizes[0] == 4 and sizes[1] >= 2  # (more where a tie reached the cut)
    assert all(len(m["per_seed"]) == 2 for m in outs[0]["rungs"][0]["masks"])


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["process", "ray"])
def test_other_executors_give_the_numbers_of_a_serial_run(capsys, tmp_path, executor):
    # Worker processes, or a real Ray cluster started here with two CPUs (every
    # (mask, seed) run of a rung a Ray task training in its own folder).
    if executor == "ray":
        pytest.importorskip("ray")
    args = [*BASE, "--min-episodes", "3", "--max-episodes", "6", "--masks", "x+y"]
    args += ["--masks", "t", "--masks", "x", "--seeds", "2", "--json", "-q"]
    reports = []
    for name in ("serial", executor):
        code, out, err = run(
            capsys,
            *args,
            "--executor",
            name,
            "--workers",
            "2",
            "--run-dir",
            str(tmp_path / name),
        )
        assert code == 0, err
        reports.append(json.loads(out))
        del reports[-1]["run_dir"]
    assert reports[0] == reports[1]
    # One rung: 3 masks x 2 seeds x 3 episodes, and the one mask it keeps is the
    # answer (not trained further).
    assert reports[1]["trained"] == 3 * 2 * 3
    assert logs(tmp_path / "serial").keys() == logs(tmp_path / executor).keys()


def test_an_interrupted_halving_resumes_without_training_a_rung_again(grid, tmp_path):
    class StopError(Exception):
        pass

    done = []

    def stop_after_20(n):
        done.append(n)
        if len(done) == 20:  # rung 1 is 4 masks x 2 seeds x 2 episodes = 16
            raise StopError

    halving = Halving(
        Learner("dqn"),
        min_episodes=2,
        max_episodes=8,
        eta=2,
        seeds=[0, 1],
        execution=Execution(checkpoint_seconds=0),
    )
    masks = ["x+y", "x", "t", "none"]
    with pytest.raises(StopError):
        successive_halving(grid, masks, halving, tmp_path, progress=stop_after_20)
    # Rung 1 and 4 episodes of rung 2 are on disk: only the others are trained
    # (rung 2 holds 2 masks, or more where a tie reached rung 1's cut).
    again = successive_halving(grid, masks, halving, tmp_path)
    sizes = [len(r.scores) for r in again.rungs]
    assert sizes[0] == 4 and sizes[1] >= 2
    assert again.episodes == 2 * (4 * 2 + sizes[1] * 2)
    assert again.trained == again.episodes - 20
    fresh = successive_halving(grid, masks, halving, tmp_path / "f")
    assert fresh.trained == fresh.episodes
    assert [r.scores for r in again.rungs] == [r.scores for r in fresh.rungs]


@pytest.mark.skipif(
    not (VALIDITY / "dqn-110" / "seed-0" / "log.csv").is_file(),
    reason="the validity study's grid-world runs are not here",
)
def test_a_rung_is_the_prefix_of_the_validity_studys_run(grid, tmp_path):
    # The study's DQN runs: RESCO's settings, 200 episodes; a halving run with the
    # same settings and max episodes is the same run, stopped early.
    part = train(grid, "x+y", TrainRun(Learner("dqn"), 200, until=6), tmp_path)
    truth = pd.read_csv(VALIDITY / "dqn-110" / "seed-0" / "log.csv")
    cols = [c for c in part.columns if c != "seconds"]
    pd.testing.assert_frame_equal(part[cols], truth[cols].iloc[:6], check_dtype=False)


@pytest.mark.slow
def test_objective_cheapest_takes_the_cheapest_adequate_finalist(capsys, tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text(
        "sensors:\n  gps: {cost: 5, provides: [x, y]}\n"
        "  clock: {cost: 1, provides: [t]}\n"
    )
    pareto = tmp_path / "pareto.csv"
    args = [*BASE, *TINY[:-1], "2", *FOUR, "--run-dir", str(tmp_path / "r"), "--json"]
    args += ["--objective", "cheapest", "--costs", str(costs), "-q"]
    code, out, err = run(capsys, *args, "--margin", "1000", "--pareto-csv", str(pareto))
    assert code == 0, err
    report = json.loads(out)
    choice, finalists = report["objective"], report["rungs"][-1]["masks"]
    assert [m["mask"] for m in choice["masks"]] == [m["mask"] for m in finalists]
    assert all(m["adequate"] for m in choice["masks"])  # within a margin of 1000
    assert choice["cheapest"]["cost"] == min(m["cost"] for m in choice["masks"])
    assert "95% interval over 2 seeds" in choice["rule"]
    # The interval is over seeds, paired: each mask's difference from the best.
    per_seed = {m["mask"]: m["per_seed"] for m in finalists}
    for row in choice["masks"]:
        d = np.subtract(per_seed[row["mask"]], per_seed[report["best"]])
        assert row["diff"] == pytest.approx(d.mean())
        half = 12.7062 * d.std(ddof=1) / np.sqrt(2)  # t(0.975, 1 df)
        assert row["diff_low"] == pytest.approx(d.mean() - half, rel=1e-4, abs=1e-9)
    # A Pareto front per rung: each compares masks trained as long, the first
    # every mask, the last the finalists; none on a front is dominated in its rung.
    rows = pd.read_csv(pareto)
    stages = list(dict.fromkeys(rows["stage"]))
    assert stages == [f"rung {i + 1}" for i in range(len(report["rungs"]))]
    for stage, rung in zip(stages, report["rungs"], strict=True):
        mine = rows[rows["stage"] == stage]
        assert set(mine["mask"]) == {m["mask"] for m in rung["masks"]}
        assert set(mine["episodes"]) == {rung["episodes"]}
        for _, r in mine[mine["front"]].iterrows():
            better = (mine["cost"] <= r["cost"]) & (mine["value"] > r["value"])
            assert not better.any()
    assert set(rows[rows["stage"] == "rung 1"]["mask"]) == {"x+y", "x", "t", "none"}
    assert len(stages) > 1  # so that the per-rung split is exercised
    code, out, _ = run(capsys, *args, "--margin", "0")
    assert code == 0
    choice = json.loads(out)["objective"]
    assert choice["best"]["mask"] == json.loads(out)["best"]
    assert all(m["diff_low"] >= 0 for m in choice["masks"] if m["adequate"])


BAD = [
    ([*BASE, "--eta", "1"], "'--eta'"),
    ([*BASE, "--min-episodes", "30", "--max-episodes", "20"], "min episodes (30)"),
    (["search", "gridworld", "--scorer", "train"], "needs --algo"),
    (["search", "gridworld", "--algo", "dqn"], "--algo needs --scorer train"),
    (["search", "gridworld", "--eta", "3"], "--eta needs --scorer train"),
    ([*BASE, "--policies", "10"], "--policies does not apply to --scorer train"),
    ([*BASE, "--start", "x"], "--start does not apply to --scorer train"),
    ([*BASE, "--executor", "stored"], "--executor stored does not apply"),
    ([*BASE, "--address", "127.0.0.1:1"], "--address needs --executor ray"),
    ([*BASE, "--metric", "delay"], "problem gridworld logs no delay (it has: return)"),
    ([*BASE, "--masks", "x+z"], "unknown feature group 'z'"),
    ([*BASE, "--masks", "x", "--masks", "x"], "listed twice"),
    ([*BASE, "--objective", "cheapest"], "no sensor provides feature group 'x'"),
    ([*BASE, "--algo", "a2c"], "'--algo'"),
]


@pytest.mark.parametrize(("args", "message"), BAD)
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, args, message):
    target = tmp_path / "never"
    code, out, err = run(capsys, *args, "--run-dir", str(target))
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and message in err, err
    assert not target.exists()  # nothing written


def test_a_run_directory_of_another_study_is_refused(capsys, tmp_path, grid):
    # A training run's own folder is not a folder of runs.
    code, _, err = run(
        capsys,
        "train",
        "gridworld",
        "-m",
        "x",
        "--episodes",
        "2",
        "--run-dir",
        str(tmp_path / "one"),
        "-q",
    )
    assert code == 0, err
    code, _, err = run(capsys, *BASE, *TINY, "--run-dir", str(tmp_path / "one"))
    assert code == 2 and "is one training run, not a folder of runs" in err
    # A mask's folder with a run of other episodes: refused before anything is written.
    root = tmp_path / "other"
    code, _, err = run(
        capsys,
        "train",
        "gridworld",
        "-m",
        "t",
        "--episodes",
        "3",
        "--run-dir",
        str(root / "dqn-001"),
        "-q",
    )
    assert code == 0, err
    code, out, err = run(capsys, *BASE, *TINY, "--run-dir", str(root))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "holds another training study (episodes is 3, not 20)" in err
    assert sorted(p.name for p in root.iterdir()) == ["dqn-001"]


@pytest.mark.slow
def test_a_rung_keeps_every_mask_tied_at_its_cut(capsys, tmp_path):
    # Grid world DQN after 5 episodes: most masks score the same floor, so the cut
    # falls inside a tie; every mask tied with the last one kept must go on.
    code, out, err = run(
        capsys,
        *BASE,
        *TINY,
        "--seeds",
        "1",
        "--run-dir",
        str(tmp_path / "h"),
        "--json",
        "-q",
    )
    assert code == 0, err
    report = json.loads(out)
    ties = 0
    for rung in report["rungs"][:-1]:
        kept = [m for m in rung["masks"] if m["kept"]]
        dropped = [m for m in rung["masks"] if not m["kept"]]
        edge = kept[-1]["value"]
        assert all(m["value"] != edge for m in dropped)
        ties += sum(m["value"] == edge for m in kept) > 1
    assert ties > 0  # the budget is tiny enough that a tie does reach a cut
    # the cost counts what was trained, the tied masks too
    assert report["episodes"] == report["trained"]


@pytest.mark.slow
def test_search_train_with_its_defaults_returns_x_plus_y(capsys, tmp_path):
    code, out, err = run(
        capsys, *BASE, "--run-dir", str(tmp_path / "h"), "--json", "-q"
    )
    assert code == 0, err
    report = json.loads(out)
    assert report["best"] == "x+y"
    assert report["settings"]["seeds"] == [0, 1, 2, 3, 4]


def test_the_metric_choices_are_the_metrics_with_a_direction():
    from tscobs.cli.halving import METRIC_CHOICES
    from tscobs.train.summary import HIGHER_IS_BETTER

    assert sorted(METRIC_CHOICES) == sorted(HIGHER_IS_BETTER)
