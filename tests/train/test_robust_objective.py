"""search --objective robust (issue 42) for successive halving, the one-training
scorer's finalists and the prior's confirmation: their trained agents scored under
sensor failures, and the cheapest mask within the margin of the best under them.

The fast tests are the choice's known answers and the refusals; the slow ones train
briefly on a generated 2x2 grid with SUMO.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from tscobs.cli import main
from tscobs.features import FeatureSpace
from tscobs.train.failure_choice import UnderFailures

GROUPS = ("phase", "approach", "wait", "queue", "speed")


class Costs:
    """One unit per observed group."""

    def cost(self, mask):
        return float(len(mask))


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code, out, err, words):
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert "Traceback" not in err and words in err, err


# -- the choice: known answers ------------------------------------------------------


def planted():
    space = FeatureSpace(GROUPS)
    values = {
        space.mask("all"): np.array([[10.0, 12.0], [14.0, 16.0]]),  # seeds 11, 15
        space.mask("wait"): np.array([[12.0, 14.0], [15.0, 17.0]]),  # seeds 13, 16
        space.mask("phase"): np.array([[20.0, 20.0], [30.0, 30.0]]),  # seeds 20, 30
    }
    return space, UnderFailures(values, (0, 1), "waiting_time", "rung 1, 6/h", 20)


def test_the_robust_choice_is_the_cheapest_within_the_margin_over_seeds():
    space, under = planted()
    assert under.best() == space.mask("all")  # the lowest waiting: 13 s
    assert under.samples()[space.mask("wait")] == [13.0, 16.0]  # the seeds' means
    # wait - all, per seed: -2, -1 (lower is better): mean -1.5, sd 0.707, t(1) 12.71
    wide = under.choice(Costs(), margin=10.0)
    row = {r["bits"]: r for r in wide["masks"]}["00100"]
    assert row["diff"] == pytest.approx(-1.5)
    assert row["diff_low"] == pytest.approx(-1.5 - 12.7062 * 0.5, abs=1e-3)
    assert row["adequate"] and wide["cheapest"]["mask"] == "wait"
    # phase: -9, -15, its interval reaches -50: not adequate even at a margin of 10
    assert not {r["bits"]: r for r in wide["masks"]}["10000"]["adequate"]
    strict = under.choice(Costs(), margin=0.0)
    assert strict["cheapest"]["bits"] == "11111"  # nothing cheaper shown no worse
    rows = {r["bits"]: r for r in strict["masks_under_failures"]}
    assert rows["00100"]["waiting_time"] == 14.5 and rows["00100"]["seeds"] == [0, 1]
    assert rows["00100"]["interval_over"] == "seeds"
    assert rows["00100"]["per_episode"] == [12.0, 14.0, 15.0, 17.0]
    stages = {r["stage"] for r in strict["pareto"]}
    assert stages == {"rung 1, 6/h"}


def test_with_one_seed_the_interval_is_over_the_same_episodes():
    space = FeatureSpace(GROUPS)
    one = UnderFailures(
        {
            space.mask("all"): np.array([[10.0, 20.0, 30.0]]),
            space.mask("wait"): np.array([[11.0, 21.0, 31.0]]),  # 1 s worse each time
        },
        (4,),
        "waiting_time",
        "confirmation",
        20,
    )
    assert one.samples()[space.mask("wait")] == [11.0, 21.0, 31.0]
    choice = one.choice(Costs(), margin=1.0)
    row = {r["bits"]: r for r in choice["masks"]}["00100"]
    # Paired by episode, the difference is -1 each time: no spread, exactly -1.
    assert row["diff"] == pytest.approx(-1.0) and row["adequate"]
    assert choice["cheapest"]["mask"] == "wait"
    assert choice["masks_under_failures"][0]["interval_over"] == "episodes"


# -- refusals: one line, exit 2, before any problem or file -------------------------

PRIOR = ["grid4x4", "--scorer", "prior", "--algo", "dqn"]
TRAIN = ["grid4x4", "--scorer", "train", "--algo", "dqn"]
ROBUST = ["--objective", "robust"]
RATE1 = ["--failure-rate", "1"]
REFUSED = [
    ([*PRIOR, *ROBUST], "--objective robust with --scorer prior needs --confirm K"),
    ([*PRIOR, *ROBUST, "--failure-rate", "1"], "needs --confirm K"),
    ([*PRIOR, "--confirm", "2", *ROBUST], "--objective robust needs --failure-rate P"),
    ([*TRAIN, *ROBUST], "--objective robust needs --failure-rate P"),
    ([*TRAIN, "--failure-rate", "1"], "--failure-rate needs --objective robust"),
    (
        [*PRIOR, "--confirm", "2", "--failure-minutes", "5"],
        "--failure-minutes needs --objective robust",
    ),
    (
        [*TRAIN, "--eval-episodes", "3"],
        "--eval-episodes with --scorer train is the evaluation under sensor",
    ),
    ([*TRAIN, *ROBUST, "--failure-rate", "0"], "--failure-rate"),
    (
        ["gridworld", "--scorer", "train", "--algo", "dqn", *ROBUST, *RATE1],
        "--objective robust is for traffic problems",
    ),
    (
        ["gridworld", "--scorer", "tail", *ROBUST],
        "use --scorer oneshot, train or prior --confirm K, not --scorer tail",
    ),
    (
        ["gridworld", "--scorer", "tail", "--failure-rate", "1"],
        "--failure-rate needs --scorer train, oneshot or prior",
    ),
]


@pytest.mark.parametrize(("args", "words"), REFUSED)
def test_bad_robust_options_are_one_line_and_write_nothing(
    capsys, tmp_path, monkeypatch, args, words
):
    monkeypatch.chdir(tmp_path)  # where the default run directories would go
    one_line(*run(capsys, "search", *args), words)
    assert list(tmp_path.iterdir()) == []


def test_a_robustness_file_that_is_none_is_refused_before_the_page(capsys, tmp_path):
    bad = tmp_path / "r.json"
    bad.write_text(json.dumps({"rows": [{"mask": "wait"}]}))
    (tmp_path / "search").mkdir()
    out = tmp_path / "page.html"
    args = ["report", "--run-dir", str(tmp_path / "search"), "--out", str(out)]
    one_line(*run(capsys, *args, "--robustness", str(bad)), "tscobs robustness")
    one_line(
        *run(capsys, "report", "--db", "x.db", "--out", str(out), "--robustness", "r"),
        "--robustness goes with --run-dir",
    )
    assert not out.exists()


# -- real training on a generated 2x2 grid (slow) ----------------------------------

RATE = ["--failure-rate", "60", "--failure-minutes", "5"]


def quiet_main(*args):
    """main() with its stdout kept: (exit code, what it printed)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(list(args))
    return code, out.getvalue()


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    from tscobs.envs.tsc.generate import generate

    made = generate("grid", tmp_path_factory.mktemp("robust") / "grid", size=2, end=300)
    return str(made.net.parent)


def halving_args(grid, root):
    args = ["search", grid, "-o", "end_time=300", "--scorer", "train", "--algo"]
    args += ["dqn", "--masks", "phase", "--masks", "all", "--min-episodes", "2"]
    args += ["--max-episodes", "2", "--seeds", "2", "--objective", "robust", *RATE]
    return [*args, "--eval-episodes", "1", "--run-dir", str(root), "--json", "-q"]


@pytest.fixture(scope="module")
def halved(grid, tmp_path_factory):
    """A halving of phase (no sensor) and every group, 2 seeds, under failures."""
    root = tmp_path_factory.mktemp("halving") / "runs"
    code, out = quiet_main(*halving_args(grid, root), "--executor", "serial")
    assert code == 0
    return root, json.loads(out)


@pytest.mark.sumo
@pytest.mark.slow
def test_halving_robust_scores_its_last_rung_and_tscobs_robustness_agrees(
    capsys, tmp_path, grid, halved
):
    root, report = halved
    objective = report["objective"]
    assert objective["evaluated"].startswith("the last rung's trained agents")
    assert objective["failure_rate"] == 60.0 and objective["failure_minutes"] == 5.0
    under = {r["bits"]: r for r in objective["masks_under_failures"]}
    assert set(under) == {"10000", "11111"}
    assert all(
        r["seeds"] == [0, 1] and r["interval_over"] == "seeds" for r in under.values()
    )
    means = {b: r["waiting_time"] for b, r in under.items()}
    assert objective["best"]["bits"] == min(means, key=means.get)
    adequate = [r for r in objective["masks"] if r["adequate"]]
    assert objective["cheapest"]["cost"] == min(r["cost"] for r in adequate)
    # Cost: 2 masks x 2 seeds x 2 episodes trained, then 2 x 2 x 1 evaluated, in
    # training runs of 2 episodes.
    assert objective["episodes_under_failures"] == 4
    assert report["cost"]["training_runs"] == (8 + 4) / 2
    assert {r["stage"] for r in objective["pareto"]} == {
        "rung 1",
        "rung 1, 60 failures per hour",
    }
    # tscobs robustness evaluates the same agents on the same failure seeds: the same
    # numbers. The sensorless mask meets no failure; the sensors' agent does.
    file = tmp_path / "robustness.json"
    runs = [str(root / "dqn-10000"), str(root / "dqn-11111")]
    args = ["robustness", *runs, "--failure-rate", "0", *RATE, "--episodes", "1"]
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    file.write_text(out)
    rows = {
        (r["bits"], r["failure_rate"]): r["per_episode"]
        for r in json.loads(out)["rows"]
    }
    for bits, row in under.items():
        assert np.ravel(rows[(bits, 60.0)]).tolist() == row["per_episode"]
    assert rows[("10000", 0.0)] == rows[("10000", 60.0)]
    assert rows[("11111", 0.0)] != rows[("11111", 60.0)]
    # The report shows both: the search's scores and tscobs robustness's table.
    page = tmp_path / "page.html"
    args = ["report", "--run-dir", str(root), "--robustness", str(file)]
    code, _, err = run(capsys, *args, "--out", str(page))
    assert code == 0, err
    text = page.read_text()
    assert "The cheapest adequate mask under 60 sensor failures per hour" in text
    section = text[text.index("<h2>Under sensor failures</h2>") :]
    assert "Scored by the last rung" in section and "None measured" not in section
    assert "tscobs robustness: " in section and section.count("<img") == 1
    assert section.count("<tr") == (1 + 2) + (1 + 4)  # headers and rows


@pytest.mark.sumo
@pytest.mark.slow
def test_the_same_seed_gives_the_same_robust_choice(grid, halved):
    root, report = halved
    (kept,) = root.glob("failures-waiting_time-k1-*.json")
    before = kept.read_bytes()
    first = {k: v for k, v in report.items() if k != "trained"}  # episodes trained now
    code, again = quiet_main(*halving_args(grid, root), "--executor", "serial")
    again = json.loads(again)
    assert code == 0 and again["trained"] == 0
    assert {k: v for k, v in again.items() if k != "trained"} == first
    assert kept.read_bytes() == before  # read back, not evaluated
    kept.unlink()  # evaluated again from the stored agents: the same numbers
    code, fresh = quiet_main(*halving_args(grid, root), "--executor", "serial")
    assert code == 0
    assert {k: v for k, v in json.loads(fresh).items() if k != "trained"} == first
    assert kept.read_bytes() == before


@pytest.mark.sumo
@pytest.mark.slow
def test_the_prior_with_confirm_scores_the_confirmed_agents(capsys, tmp_path, grid):
    root = tmp_path / "confirm"
    args = ["search", grid, "-o", "end_time=60", "--scorer", "prior", "--algo"]
    args += ["dqn", "--confirm", "2", "--objective", "robust", *RATE]
    args += ["--eval-episodes", "2", "--run-dir", str(root), "--json", "-q"]
    code, out, err = run(capsys, *args)
    assert code == 0, err
    report = json.loads(out)
    confirmation, objective = report["confirmation"], report["objective"]
    under = objective["masks_under_failures"]
    assert sorted(r["bits"] for r in under) == sorted(confirmation["masks"])
    assert all(
        r["interval_over"] == "episodes" and len(r["per_episode"]) == 2 for r in under
    )
    assert objective["evaluated"].startswith("the confirmation's trained agents")
    best = min(r["waiting_time"] for r in under)
    assert objective["margin_share"] == 0.05
    assert objective["margin"] == pytest.approx(0.05 * best)
    # 2 masks x 20 episodes of a 100-episode run, then 2 x 2 greedy episodes.
    assert report["cost"]["training_runs"] == pytest.approx(0.4 + 4 / 100)
    assert report["best_bits"] == confirmation["chosen"]  # the confirmation's own


@pytest.mark.sumo
@pytest.mark.slow
def test_oneshot_with_finalists_scores_the_finalists_agents(
    capsys, tmp_path, monkeypatch, grid
):
    from tscobs.cli import halving

    # A one-rung halving of 2 episodes for the finalists (the validated one is 100).
    short = {"min": 2, "max": 2, "eta": 3.0, "seeds": 1}
    monkeypatch.setitem(halving.TRAIN_DEFAULTS, ("traffic", "dqn"), short)
    root = tmp_path / "oneshot"
    args = ["search", grid, "-o", "end_time=60", "--scorer", "oneshot", "--algo"]
    args += ["dqn", "--shared-episodes", "2", "--eval-episodes", "1"]
    args += ["--masks", "phase", "--masks", "wait", "--masks", "all"]
    args += ["--finalists", "2", "--objective", "robust", *RATE]
    code, out, err = run(capsys, *args, "--run-dir", str(root), "--json", "-q")
    assert code == 0, err
    report = json.loads(out)
    objective = report["objective"]
    assert objective["evaluated"].startswith("the last rung's trained agents")
    finalists = {m["bits"] for m in report["finalists"]["rungs"][-1]["masks"]}
    assert {r["bits"] for r in objective["masks_under_failures"]} == finalists
    assert len(finalists) == 2
    # Not the shared network: no scores of it under failures were made.
    assert not list((root / "seed-0").glob("scores-*-failures-*.json"))
    assert list((root / "finalists").glob("failures-*.json"))
    # 2 shared + 3 scored + 2 finalists x 2 episodes + 2 x 1 under failures
    assert report["episodes_spent"] == 2 + 3 + 4 + 2
