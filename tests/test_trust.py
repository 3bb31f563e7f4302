"""The scorer `search` uses by default, and the validity figures it reports.

The figures are those of tscobs/kinds/*.json (``trust``), checked here against
docs/validity.md's table, the prior's replay and grid4x4's judgment.
"""

import json
from pathlib import Path

import pytest

from tscobs.cli import main
from tscobs.kinds import judged, judged_kinds
from tscobs.validity.trust import DEFAULT_SCORER, TRUST, default_scorer, trust

TABLE = Path(__file__).parents[1] / "docs" / "validity.md"


def _row(name):
    """The cells of docs/validity.md's one table whose first cell is ``name``."""
    for line in TABLE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0] == name:
            return cells
    raise AssertionError(f"docs/validity.md has no row {name!r}")


COLUMN = {"tail": (2, 3), "train": (5, 6), "oneshot": (7, 7)}


FIGURES = {
    (kind, scorer, algo): figures
    for kind, found in judged_kinds().items()
    for (scorer, algo), figures in found.trust.items()
}
"""(kind, scorer, learner): the data files' figures."""
JUDGED = [k for k in FIGURES if k[1] in COLUMN]
REPLAYED = [k for k in FIGURES if k[1] not in COLUMN]
REPLAY = Path(__file__).parents[1] / "docs" / "confirm_replay.json"


@pytest.mark.parametrize("key", JUDGED, ids=lambda k: "-".join(map(str, k)))
def test_every_figure_is_the_one_docs_validity_md_gives(key):
    _, scorer, _ = key
    found = FIGURES[key]
    rho_col, regret_col = COLUMN[scorer]
    for i, name in enumerate(found["rows"]):
        cells = _row(name)
        assert f"{found['spearman'][i]:+.2f}" in cells[rho_col], (name, cells[rho_col])
        assert found["regret"][i] in cells[regret_col], (name, cells[regret_col])
        if isinstance(found["cost_share"], float):
            assert f"{found['cost_share']:g}" in cells[regret_col], name


def _pct(share):
    """A share as the docs print it: 0.023 -> 2.3, under 0.05 % -> 0."""
    return "0" if share < 0.0005 else f"{100 * share:.1f}"


@pytest.mark.parametrize("key", REPLAYED, ids=lambda k: "-".join(map(str, k)))
def test_the_priors_figures_are_the_committed_replays(key):
    """The prior's figures are read against experiments/confirm_replay.py's output."""
    _, scorer, algo = key
    found = FIGURES[key]
    replay = json.loads(REPLAY.read_text())
    if scorer == "prior":
        cases = replay["prior_rules"][replay["prior_rule"]]["cases"]
    else:
        chosen = replay["chosen"]["design"]
        design = next(d for d in replay["designs"] if d["design"] == chosen)
        cases = design["cases"]
        assert found["cost_share"] == design["cost_training_runs"] / 62
    for i, study in enumerate(("ingolstadt7", "cologne8", "grid4x4")):
        behind = sorted(
            c["behind"] for c in cases if c["algo"] == algo and c["left_out"] == study
        )
        shown = sorted({_pct(b) for b in behind}, key=float)
        assert found["regret"][i] == "-".join(shown) + " %", (study, behind)


def test_the_old_names_are_the_data_files():
    assert TRUST == FIGURES
    assert {k: judged(k).default_scorer for k in judged_kinds()} == DEFAULT_SCORER


def test_each_default_is_a_validated_scorer_the_studies_did_not_warn_about():
    for kind, found in judged_kinds().items():
        scorer, algo = found.default_scorer
        chosen = trust(kind, scorer, algo)
        assert chosen["validated"] and "warning" not in chosen, kind
    # Traffic: the one training costs under a third of halving's cheapest share.
    assert FIGURES["traffic", "oneshot", "dqn"]["cost_share"] < 0.14 / 2
    assert FIGURES["traffic", "train", "dqn"]["cost_share"].startswith("0.14")
    # The grid world: the tail correlates best with trained agents.
    assert min(FIGURES["gridworld", "tail", None]["spearman"]) > max(
        FIGURES["gridworld", "train", "dqn"]["spearman"]
    )
    assert default_scorer("my-gym-env") == ("train", "dqn")
    assert not trust("my-gym-env", "train", "dqn")["validated"]


def test_search_without_a_scorer_names_it_and_its_figures(capsys):
    code = main(
        ["search", "gridworld", "--policies", "40", "--rollouts", "2", "--json"]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    about = json.loads(out)["scorer_choice"]
    assert about["scorer"] == "tail" and "default on gridworld" in about["chosen_by"]
    assert about["trust"]["spearman"] == [0.95, 0.90]
    code = main(["search", "gridworld", "--policies", "40", "--rollouts", "2"])
    out, _ = capsys.readouterr()
    assert "scorer: tail, the default on gridworld" in out and "+0.95" in out


def test_a_named_scorer_says_so_and_warns_where_it_was_not_trusted(capsys):
    code = main(
        [
            "search",
            "paddle",
            "--scorer",
            "tail",
            "--policies",
            "40",
            "--rollouts",
            "1",
            "-o",
            "max_steps=50",
            "--json",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    about = json.loads(out)["scorer_choice"]
    assert about["chosen_by"] == "named with --scorer"
    assert "does not predict trained agents" in about["trust"]["warning"]


@pytest.mark.slow
def test_the_default_on_traffic_is_the_one_training_with_dqn(capsys, tmp_path):
    code = main(
        [
            "search",
            "ingolstadt7",
            "-o",
            "end_time=57700",
            "--masks",
            "phase",
            "--masks",
            "phase+wait",
            "--shared-episodes",
            "2",
            "--eval-episodes",
            "1",
            "--finalists",
            "1",
            "--run-dir",
            str(tmp_path / "os"),
            "--json",
            "-q",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    report = json.loads(out)
    about = report["scorer_choice"]
    assert about["scorer"] == "oneshot" and about["algo"] == "dqn"
    assert "default on traffic" in about["chosen_by"]
    assert about["trust"]["spearman"] == [0.69, 0.67, 0.63]
    assert report["episodes"] == 2 and report["best"] in ("phase", "phase+wait")


@pytest.mark.parametrize(
    "algo, key",
    [("dqn", ("traffic", "oneshot", "dqn")), ("ppo", ("traffic", "oneshot", "ppo"))],
)
def test_the_blind_maps_figures_are_its_judgments_outputs(algo, key):
    """grid4x4's figures against the judgment's committed CSV, not the docs' text."""
    import pandas as pd

    judged = pd.read_csv(TABLE.parent / "validity_grid4x4.csv")
    rows = judged[judged["learner"] == algo].set_index("scorer")
    ranked = json.loads(rows.loc[f"oneshot[{algo}, E=200, k=1]", "spearman"])[0]
    chosen = rows.loc[f"oneshot[{algo}, E=200, k=1] + halving of 3"]
    found = FIGURES[key]
    assert found["spearman"][2] == round(ranked, 2)
    assert found["regret"][2] == f"{100 * chosen['regret_share']:.1f} %"
    assert found["cost_share"] == round(chosen["cost_ratio"], 3)
