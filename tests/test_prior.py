"""The prior: known answers on the judged maps, planted rankings, ties, refusals."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from tscobs.cli import main
from tscobs.errors import SettingsError
from tscobs.train.confirm import confirm_choice
from tscobs.validity.atlas import GROUPS, Atlas, AtlasStudy, Trained, load_atlas
from tscobs.validity.prior import PriorRule, rank_masks

REPLAY = Path(__file__).parents[1] / "docs" / "confirm_replay.json"


def _run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _one_line(code, out, err, *words):
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


# -- known answers: each judged map left out, as docs/confirm_replay.json records ----


@pytest.mark.parametrize(
    "algo, left_out, chosen, behind",
    [
        ("dqn", "ingolstadt7", "approach+queue+speed", 0.0230),
        ("dqn", "cologne8", "approach+queue+speed", 0.0000),
        ("dqn", "grid4x4", "approach+queue+speed", 0.0),
        ("ppo", "ingolstadt7", "approach+wait+queue", 0.0063),
        ("ppo", "cologne8", "wait+speed", 0.0913),
        ("ppo", "grid4x4", "approach+wait+queue+speed", 0.0311),
    ],
)
def test_the_min_max_prior_on_each_map_it_did_not_see(algo, left_out, chosen, behind):
    atlas = load_atlas()
    ranking = rank_masks(atlas, algo, leave_out=(left_out,))
    assert ranking.rule is PriorRule.MIN_MAX and ranking.left_out == (left_out,)
    assert ranking.best.mask == chosen
    study = next(s for s in atlas.studies if s.name == left_out)
    assert study.behind(algo)[ranking.best.bits] == pytest.approx(behind, abs=5e-5)
    # the replay's committed record says the same
    cases = json.loads(REPLAY.read_text())["prior_rules"]["min-max"]["cases"]
    case = next(c for c in cases if c["algo"] == algo and c["left_out"] == left_out)
    assert case["chosen"] == chosen
    assert case["behind"] == pytest.approx(behind, abs=5e-5)


def test_held_out_is_the_same_check_inside_the_atlas():
    atlas = load_atlas()
    full = rank_masks(atlas, "ppo")
    for held in full.held_out:
        alone = rank_masks(atlas, "ppo", leave_out=(held.study,))
        assert held.chosen == alone.best.bits


# -- planted atlases ----------------------------------------------------------------


def _study(name, values):
    """A study whose every mask waits 100 s but those given (bits -> seconds)."""
    from tscobs.features import FeatureSpace

    masks = [m.bitstring for m in FeatureSpace(GROUPS).masks() if not m.is_empty]
    trained = {b: Trained((values.get(b, 100.0),) * 2, (0, 1)) for b in masks}
    return AtlasStudy(name, name, name, 100, {"dqn": trained}, {"dqn": {}})


def _atlas(*studies):
    return Atlas(GROUPS, "waiting_time", 10, tuple(studies))


def test_a_planted_mask_good_on_every_map_is_ranked_first():
    # 00110 (wait+queue) is best on A and B; 10000 second on both.
    atlas = _atlas(
        _study("A", {"00110": 50.0, "10000": 90.0}),
        _study("B", {"00110": 50.0, "10000": 60.0}),
    )
    for rule in PriorRule:
        ranking = rank_masks(atlas, "dqn", rule=rule)
        assert [r.bits for r in ranking.rows[:2]] == ["00110", "10000"], rule
        assert ranking.best.behind == {"A": 0.0, "B": 0.0}
    row = rank_masks(atlas, "dqn").rows[1]
    assert row.worst == pytest.approx(0.8) and row.median == pytest.approx(0.5)


def test_min_max_prefers_the_mask_never_far_behind_where_mean_rank_ties():
    # 00110 is best on A and 4 % behind on B; 10000 best on B, 80 % behind on A.
    atlas = _atlas(
        _study("A", {"00110": 50.0, "10000": 90.0}),
        _study("B", {"00110": 52.0, "10000": 50.0}),
    )
    assert rank_masks(atlas, "dqn").best.bits == "00110"
    # by mean rank the two tie (1.5 each), and a tie goes to fewer sensors
    assert rank_masks(atlas, "dqn", rule=PriorRule.MEAN_RANK).best.bits == "10000"


def test_a_tie_goes_to_fewer_sensors_then_the_lower_bits():
    atlas = _atlas(_study("A", {"11000": 50.0, "00100": 50.0, "00010": 50.0}))
    order = [r.bits for r in rank_masks(atlas, "dqn").rows[:3]]
    assert order == ["00010", "00100", "11000"]


def test_the_prior_refuses_what_it_has_no_truth_for():
    atlas = _atlas(_study("A", {}))
    with pytest.raises(SettingsError, match="no study trained with ppo"):
        rank_masks(atlas, "ppo")
    with pytest.raises(SettingsError, match="other than A"):
        rank_masks(atlas, "dqn", leave_out=("A",))
    with pytest.raises(SettingsError, match="no truth for none"):
        rank_masks(atlas, "dqn", candidates=["00000"])


# -- the confirmation's choice ------------------------------------------------------


def test_the_confirmation_keeps_the_prior_unless_beaten_by_the_margin():
    order = ["a", "b", "c"]
    assert confirm_choice(order, {"a": 10.0, "b": 10.0, "c": 11.0}, 0.0) == "a"
    assert confirm_choice(order, {"a": 10.0, "b": 9.9, "c": 9.5}, 0.0) == "c"
    # with a 5 % margin, 9.6 is not enough (the bar is 9.5), 9.4 is
    assert confirm_choice(order, {"a": 10.0, "b": 9.6, "c": 9.6}, 0.05) == "a"
    assert confirm_choice(order, {"a": 10.0, "b": 9.4, "c": 9.4}, 0.05) == "b"
    with pytest.raises(SettingsError):
        confirm_choice([], {}, 0.0)


# -- the command --------------------------------------------------------------------


def test_search_prior_on_a_resco_map_leaves_that_map_out(capsys, tmp_path):
    out = tmp_path / "prior.csv"
    code, text, err = _run(
        capsys,
        "search",
        "grid4x4",
        "--scorer",
        "prior",
        "--algo",
        "dqn",
        "--json",
        "--csv",
        str(out),
    )
    assert code == 0, err
    report = json.loads(text)
    assert report["best"] == "approach+queue+speed"
    prior = report["prior"]
    assert prior["left_out"] == ["grid4x4"]
    assert prior["studies"] == ["ingolstadt7", "cologne8"]
    assert len(prior["ranking"]) == 31
    for row in prior["ranking"]:
        assert set(row["behind"]) == {"ingolstadt7", "cologne8"}
        assert row["worst"] == max(row["behind"].values())
    assert report["cost"]["training_runs"] == 0
    trust = report["scorer_choice"]["trust"]
    assert trust["validated"] and trust["regret"] == ["2.3 %", "0 %", "0 %"]
    with out.open() as handle:
        rows = list(csv.DictReader(handle))
    assert [r["mask"] for r in rows] == [r["mask"] for r in prior["ranking"]]
    assert float(rows[0]["behind cologne8"]) == pytest.approx(
        prior["ranking"][0]["behind"]["cologne8"]
    )


def test_search_prior_on_ones_own_network_uses_every_atlas_map(capsys, tmp_path):
    net = tmp_path / "mynet"
    assert (
        main(["networks", "generate", "grid", str(net), "--size", "2", "--end", "300"])
        == 0
    )
    capsys.readouterr()
    code, text, err = _run(
        capsys, "search", str(net), "--scorer", "prior", "--algo", "ppo", "--json"
    )
    assert code == 0, err
    report = json.loads(text)
    assert report["prior"]["left_out"] == []
    assert report["prior"]["studies"] == ["ingolstadt7", "cologne8", "grid4x4"]
    assert len(report["prior"]["held_out"]) == 3
    code, text, err = _run(
        capsys, "search", str(net), "--scorer", "prior", "--algo", "ppo"
    )
    assert code == 0, err
    assert f"best: {report['best']}; cost 0 training runs" in text


def test_cheapest_is_the_least_cost_mask_within_the_margin_everywhere(capsys):
    from tscobs.studies.costs import default_costs

    code, text, err = _run(
        capsys,
        "search",
        "cologne8",
        "--scorer",
        "prior",
        "--algo",
        "dqn",
        "--objective",
        "cheapest",
        "--margin",
        "0.1",
        "--json",
    )
    assert code == 0, err
    report = json.loads(text)
    costs = default_costs()
    from tscobs.features import FeatureSpace

    space = FeatureSpace(GROUPS)
    within = [r for r in report["prior"]["ranking"] if r["worst"] <= 0.1]
    assert within, "the planted margin admits the prior's best at least"
    least = min(costs.cost(space.mask(r["bits"])) for r in within)
    chosen = report["objective"]
    assert chosen["found"] and chosen["cost"] == least
    assert chosen["worst"] <= 0.1


@pytest.mark.parametrize(
    "extra, words",
    [
        (("--algo", "dqn", "--margin", "0.1"), "add --objective cheapest"),
        (("--algo", "dqn", "--metric", "delay"), "--metric does not apply"),
        (("--algo", "dqn", "--confirm", "3", "--executor", "stored"), "trains"),
        (("--algo", "dqn", "--run-dir", "r"), "--run-dir needs --confirm"),
        (("--algo", "dqn", "--finalists", "3"), "does not apply to --scorer prior"),
        (("--algo", "dqn", "--confirm", "40"), "exceeds the 31 candidates"),
        (("--algo", "dqn", "--objective", "cheapest", "--margin", "2"), "below 1"),
        ((), "needs --algo"),
    ],
)
def test_bad_prior_options_are_one_line_and_write_nothing(
    capsys, tmp_path, monkeypatch, extra, words
):
    monkeypatch.chdir(tmp_path)
    _one_line(*_run(capsys, "search", "grid4x4", "--scorer", "prior", *extra), words)
    assert list(tmp_path.iterdir()) == []


def test_a_problem_the_atlas_does_not_hold_is_refused(capsys):
    _one_line(
        *_run(capsys, "search", "gridworld", "--scorer", "prior", "--algo", "dqn"),
        "the atlas holds truths for phase",
    )


def test_the_csv_may_not_be_the_atlas(capsys, tmp_path):
    atlas = tmp_path / "a.json"
    atlas.write_text(load_atlas().to_json())
    before = atlas.read_bytes()
    _one_line(
        *_run(
            capsys,
            "search",
            "grid4x4",
            "--scorer",
            "prior",
            "--algo",
            "dqn",
            "--atlas",
            str(atlas),
            "--csv",
            str(atlas),
        ),
        "which this command reads",
    )
    assert atlas.read_bytes() == before


# -- the confirmation, on a real network (slow: it trains) --------------------------


@pytest.fixture(scope="module")
def small_grid(tmp_path_factory):
    from tscobs.envs.tsc.generate import generate

    folder = tmp_path_factory.mktemp("net") / "g2"
    generate("grid", folder, size=2, end=300, demand=1800)
    return folder


@pytest.mark.slow
def test_a_confirmation_trains_the_top_k_resumes_and_repeats(small_grid, tmp_path):
    import pandas as pd

    from tscobs.problems.registry import make_problem
    from tscobs.train.confirm import ConfirmDesign, ConfirmRun, confirm
    from tscobs.train.settings import Learner

    problem = make_problem(str(small_grid), {})
    design = ConfirmDesign(k=2, episodes=2, planned=10, window=1)
    order = ["01011", "10000"]
    run = ConfirmRun(Learner("dqn"), seed=4, design=design)
    first = confirm(problem, order, run, tmp_path / "a")
    assert first.order == tuple(order) and first.trained == 4
    for bits, score in first.scores.items():  # episode 2 of seed 4's log
        log = pd.read_csv(tmp_path / "a" / f"dqn-{bits}" / "seed-4" / "log.csv")
        assert len(log) == 2 and score == log["waiting_time"].iloc[1]
    assert first.chosen == confirm_choice(order, first.scores, 0.0)
    again = confirm(problem, order, run, tmp_path / "a")
    assert again.trained == 0 and again.scores == first.scores  # resumed, not redone
    fresh = confirm(problem, order, run, tmp_path / "b")
    assert fresh.scores == first.scores  # same seed, same numbers


@pytest.mark.slow
def test_search_prior_with_confirm_prints_its_cost_in_training_runs(
    capsys, small_grid, tmp_path
):
    code, text, err = _run(
        capsys,
        "search",
        str(small_grid),
        "--scorer",
        "prior",
        "--algo",
        "dqn",
        "--confirm",
        "1",
        "-o",
        "end_time=120",
        "--run-dir",
        str(tmp_path / "c"),
        "--json",
        "-q",
    )
    assert code == 0, err
    report = json.loads(text)
    confirmation = report["confirmation"]
    assert confirmation["masks"] == [report["prior"]["ranking"][0]["bits"]]
    assert confirmation["episodes_per_mask"] == 20 and confirmation["window"] == 10
    assert report["cost"]["training_runs"] == pytest.approx(0.2)
    assert report["best_bits"] == confirmation["chosen"]
    assert not report["scorer_choice"]["trust"]["validated"]  # only K = 5 was measured
    assert (tmp_path / "c" / "search.json").is_file()
