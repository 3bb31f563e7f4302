"""The per-kind data files (tscobs/kinds/*.json) against the committed judgments.

Each figure the files hold was read off a judgment whose output is committed in docs/:
the studies' runs (docs/validity.md), the halving replay, validate's JSON, the blind
record (tscobs/validity/blind_record.json) and the prior's replay
(docs/confirm_replay.json). tests/test_trust.py checks the trust figures against
docs/validity.md's tables; here the schedules, defaults and notes.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from tscobs.kinds import (
    KINDS,
    UNSTUDIED,
    judged,
    judged_kinds,
    measured,
    oneshot_defaults,
    train_defaults,
)
from tscobs.problems.registry import make_problem
from tscobs.validity.blind import blind_record

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
LEARNERS = {"dqn": "IDQN", "ppo": "IPPO"}


def _validity_row(name: str) -> list[str]:
    """The cells of the docs/validity.md table row whose first cell starts so."""
    for line in (DOCS / "validity.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0].startswith(name):
            return cells
    raise AssertionError(f"docs/validity.md has no row {name!r}")


# The study whose runs each validated halving replays (a rung is a prefix of them).
STUDY_ROWS = {
    ("gridworld", "dqn"): "grid world, DQN (",
    ("gridworld", "ppo"): "grid world, PPO (",
    ("paddle", "dqn"): "Paddle hard, DQN (",
    ("traffic", "dqn"): "ingolstadt7, IDQN (",
    ("traffic", "ppo"): "ingolstadt7, IPPO (",
}


def test_every_kind_has_its_file_and_no_file_is_left_unread():
    files = sorted(p.stem for p in (ROOT / "tscobs" / "kinds").glob("*.json"))
    assert files == sorted(KINDS) == sorted(judged_kinds())
    assert judged("my-gym-env") is UNSTUDIED
    assert judged("traffic").default_scorer == ("oneshot", "dqn")
    assert judged("traffic").finalists == 3


@pytest.mark.parametrize("key", sorted(STUDY_ROWS), ids="-".join)
def test_each_validated_halving_runs_as_long_as_the_study_it_replays(key):
    kind, algo = key
    cells = _validity_row(STUDY_ROWS[key])
    seeds, episodes = re.search(r"\((\d+)(?: seeds)? x ([\d,]+)\)", cells[0]).groups()
    learner = judged(kind).halving.learners[algo]
    assert (learner.seeds, learner.max_episodes) == (
        int(seeds),
        int(episodes.replace(",", "")),
    )
    assert set(STUDY_ROWS) == set(train_defaults())


def test_the_traffic_schedule_is_the_one_the_halving_replay_and_record_judged():
    schedule = judged("traffic").halving
    replay = json.loads((DOCS / "validity_grid4x4_halving.json").read_text())
    record = blind_record()["maps"]["grid4x4"]
    for study in replay:
        algo = study["learner"]
        learner = schedule.learners[algo]
        assert (learner.max_episodes, learner.seeds) == (
            study["episodes"],
            study["seeds"],
        )
        (frozen,) = [
            h
            for h in study["halvings"]
            if (h["min_episodes"], h["eta"]) == (schedule.min_episodes, schedule.eta)
        ]
        assert record[algo]["train"]["chosen"] == frozen["chosen"]
        assert record[algo]["train"]["training_runs"] == frozen["episodes"] / 100
        # What search prints beside it names the same schedule.
        settings = judged("traffic").trust["train", algo]["settings"]
        assert settings == (
            f"successive halving from {schedule.min_episodes} episodes, eta "
            f"{schedule.eta:g}, {learner.seeds} seeds"
        )


def test_the_traffic_one_training_is_the_one_validate_judged_blind():
    found = judged("traffic")
    judged_json = json.loads((DOCS / "validity_grid4x4.json").read_text())
    rows = {(r["learner"], r["scorer"]): r for r in judged_json["scorers"]}
    record = blind_record()["maps"]["grid4x4"]
    for algo, one in found.oneshot.items():
        name = (
            f"oneshot[{algo}, E={one.episodes}, k={one.eval_episodes}] "
            f"+ halving of {found.finalists}"
        )
        row = rows[algo, name]
        assert record[algo]["oneshot"]["chosen"] == row["top"]
        assert found.trust["oneshot", algo]["cost_share"] == round(row["cost_ratio"], 3)
        assert found.trust["oneshot", algo]["settings"] == (
            f"one shared training of {one.episodes} episodes, {one.eval_episodes} "
            f"greedy episode per mask, then halving of the {found.finalists} best"
        )


@pytest.mark.parametrize(
    "kind, algo, row",
    [
        ("gridworld", "dqn", "grid world, DQN"),
        ("gridworld", "ppo", "grid world, PPO"),
        ("paddle", "dqn", "Paddle hard, DQN"),
    ],
)
def test_the_other_one_trainings_are_those_docs_validity_md_measured(kind, algo, row):
    one = judged(kind).oneshot[algo]
    cell = _validity_row(row)[7]  # one training: Spearman [95 % CI] (E x K)
    assert f"({one.episodes} x {one.eval_episodes})" in cell


def test_the_record_columns_costs_are_those_the_record_and_the_replay_give():
    from tscobs.validity.registry import SCORERS

    runs = {
        scorer: [
            v[algo][scorer]["training_runs"]
            for v in blind_record()["maps"].values()
            for algo in LEARNERS
            if scorer in v[algo]
        ]
        for scorer in SCORERS
    }
    about = {s.name: s.record for s in SCORERS.values() if s.record is not None}
    for scorer, record in about.items():
        stated = float(re.search(r"\((?:about )?([\d.]+) runs?\)", record).group(1))
        if runs[scorer]:
            assert all(round(r) == stated for r in runs[scorer]), scorer
    replay = json.loads((DOCS / "confirm_replay.json").read_text())
    chosen = next(
        d for d in replay["designs"] if d["design"] == replay["chosen"]["design"]
    )
    assert chosen["cost_training_runs"] == 1.0  # "prior + confirmation (1 run)"
    schedule, finalists = judged("traffic").halving, judged("traffic").finalists
    assert f"halving {schedule.min_episodes}/eta {schedule.eta:g} " in about["train"]
    assert f" + {finalists} finalists " in about["oneshot"]


def test_search_reads_its_defaults_from_the_files_and_falls_back_on_the_unstudied():
    from tscobs.cli import halving, learner

    assert train_defaults() == halving.TRAIN_DEFAULTS
    assert oneshot_defaults() == halving.ONESHOT_DEFAULTS
    assert learner.halving_defaults("traffic", "ppo") == {
        "min": 11,
        "max": 100,
        "eta": 3.0,
        "seeds": 2,
    }
    # A learner no study validated on a kind, and a kind no study judged: the same.
    unstudied = {"min": 25, "max": 200, "eta": 2.0, "seeds": 1}
    assert learner.halving_defaults("paddle", "ppo") == unstudied
    assert learner.halving_defaults("my-gym-env", "dqn") == unstudied
    assert learner.oneshot_defaults_for("paddle", "ppo") == {"episodes": 200, "eval": 5}
    assert learner.oneshot_defaults_for("gridworld", "dqn") == {
        "episodes": 400,
        "eval": 20,
    }


@pytest.mark.parametrize(
    "name, options, algo, max_episodes, expected",
    [
        ("ingolstadt7", {}, "dqn", 100, (11, 3.0)),
        ("ingolstadt7", {}, "ppo", 5, (5, 3.0)),  # capped at the runs' length
        ("gridworld", {}, "dqn", 200, (25, 2.0)),
        ("gridworld", {}, "ppo", 1000, (125, 2.0)),  # an eighth of the runs
        ("gridworld", {}, "ppo", 400, (50, 2.0)),
        ("gridworld", {}, "ppo", 7, (1, 2.0)),
        ("paddle", {"variant": "hard"}, "dqn", 300, (33, 3.0)),
        ("paddle", {}, "ppo", 300, (33, 3.0)),  # the kind's, for another learner
        ("planted", {}, "dqn", 200, (25, 2.0)),  # no study: 25, eta 2
        ("planted", {}, "dqn", 10, (10, 2.0)),
    ],
)
def test_the_validated_schedule_known_answers(
    name, options, algo, max_episodes, expected
):
    from tscobs.train.halving import VALIDATED, validated_schedule

    problem = make_problem(name, options)
    assert validated_schedule(problem, algo, max_episodes) == expected
    assert VALIDATED == {
        "traffic": (11, 3.0),
        "gridworld": (25, 2.0),
        "paddle": (33, 3.0),
    }


def test_the_measured_notes_are_found_by_problem_name():
    line = measured("cologne8")
    assert line is not None and line.startswith(
        "validity (docs/validity.md): on cologne8"
    )
    assert "paddle-hard" in judged("paddle").measured
    assert measured("planted") is None
