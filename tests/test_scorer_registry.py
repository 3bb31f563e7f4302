"""The scorer registry: every name the committed judgments hold, read and judged."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import click
import pytest

from tscobs.errors import SettingsError
from tscobs.validity.registry import (
    FINALISTS,
    ONESHOT,
    PATTERNS,
    SCORERS,
    SHORT,
    TAIL,
    TRAINED,
    TRANSFER,
    Cost,
    scorer,
    search_scorers,
    study_name,
)

DOCS = Path(__file__).resolve().parents[1] / "docs"
JUDGMENTS = sorted([*DOCS.glob("validity_*.json"), *DOCS.glob("blind_*.json")])
STUDIES = [p for p in JUDGMENTS if "scorers" in json.loads(p.read_text())]
"""validate's JSON outputs: every score per mask, and the rows judged per learner."""


def _committed_names() -> set[str]:
    """Every scorer name in the committed judgment outputs (JSON and CSV)."""
    names: set[str] = set()
    for path in STUDIES:
        found = json.loads(path.read_text())
        names |= {row["scorer"] for row in found["scorers"]} | set(found["scores"])
    for path in DOCS.glob("validity_*.csv"):
        with path.open() as f:
            names |= {row["scorer"] for row in csv.DictReader(f) if "scorer" in row}
    return names


def test_the_committed_judgments_are_read():
    assert len(STUDIES) >= 4 and len(_committed_names()) > 40


@pytest.mark.parametrize("name", sorted(_committed_names()))
def test_every_committed_name_is_read_by_one_pattern_that_writes_it(name):
    readers = [p for p in PATTERNS if p.read(name) is not None]
    assert len(readers) == 1, (name, [p.key for p in readers])
    found = study_name(name)
    assert found.pattern.name(**found.parts) == name


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.name)
def test_the_rows_validate_judged_are_those_the_names_say(path):
    """Per learner, the rows of the committed output are exactly the scorers the
    registry judges for it, in the order of the study's board (validity/study.py)."""
    found = json.loads(path.read_text())
    scores = found["scores"]
    learners = list(dict.fromkeys(r["learner"] for r in found["truth"]))
    expected = []
    for algo in learners:
        truth = [r["bits"] for r in found["truth"] if r["learner"] == algo]
        full = "1" * len(truth[0])
        for name, values in scores.items():
            judged = study_name(name).judged_for(algo)
            if study_name(name).pattern is TRAINED:
                judged &= sum(m in values for m in truth) >= 3 and full in values
            if judged:
                expected.append((algo, name))
    assert [(r["learner"], r["scorer"]) for r in found["scorers"]] == expected


def test_names_read_back_into_their_parts():
    name = study_name("oneshot[ppo, E=200, k=1] + halving of 3")
    assert name.pattern is FINALISTS and name.learner == "ppo"
    assert dict(name.parts) == {
        "learner": "ppo",
        "episodes": "200",
        "eval": "1",
        "finalists": "3",
    }
    assert study_name("oneshot[ppo, E=200, k=1]").pattern is ONESHOT
    transfer = study_name("trained[dqn, ingolstadt7+cologne8]")
    assert transfer.pattern is TRANSFER and transfer.parts["studies"] == (
        "ingolstadt7+cologne8"
    )
    assert study_name("tail[paddle, 500 x 5]").parts == {"label": "paddle, 500 x 5"}
    for label in ("", "a] + halving of 3", "x, y [z]"):  # any label reads back
        assert study_name(TAIL.name(label=label)).parts == {"label": label}
    assert SHORT.name(k=20, learner="dqn") == "short-20[dqn]"
    assert TAIL.name(label="policy=softmax,temperature=50") == (
        "tail[policy=softmax,temperature=50]"
    )


@pytest.mark.parametrize(
    "name, judged_for",
    [
        ("short-20[dqn]", {"dqn"}),  # a learner's own: for it only
        ("oneshot[ppo, E=200, k=1] + halving of 3", {"ppo"}),
        ("trained[dqn, cologne8]", {"dqn"}),
        ("trained[dqn]", {"ppo"}),  # another learner's truth: never its own
        ("tail[policy=softmax,temperature=50]", {"dqn", "ppo"}),  # everyone's
        ("relevance", {"dqn", "ppo"}),
        ("groups (fewer first)", {"dqn", "ppo"}),
    ],
)
def test_which_learners_a_name_is_judged_for(name, judged_for):
    assert {a for a in ("dqn", "ppo") if study_name(name).judged_for(a)} == judged_for


@pytest.mark.parametrize(
    "name", ["short-x[dqn]", "oneshot[dqn, E=200]", "trained[]", "tails[a]", ""]
)
def test_a_name_no_pattern_reads_is_refused(name):
    with pytest.raises(SettingsError, match="is not the name of a validity study"):
        study_name(name)


def test_the_scorers_search_names_and_their_costs():
    assert search_scorers() == ("tail", "train", "oneshot", "prior")
    assert scorer("tail").learner("dqn") is None
    assert scorer("oneshot").learner("ppo") == "ppo"
    assert scorer("train").training_runs(1518) == 15.18  # episodes / 100
    assert scorer("prior-confirm").training_runs(1) == 1.0  # its own runs
    assert scorer("transfer").training_runs(6200) == 0.0  # trains nothing
    assert {s.name for s in SCORERS.values() if s.cost is Cost.NONE} == {
        "tail",
        "transfer",
    }
    with pytest.raises(SettingsError, match="no scorer is called 'halving'"):
        scorer("halving")


def test_search_offers_the_registrys_scorers():
    # tscobs/cli/halving.py still spells the --scorer choices out: they must be these.
    from tscobs.cli.search import search_command

    (option,) = [p for p in search_command.params if p.name == "scorer"]
    assert isinstance(option.type, click.Choice)
    assert tuple(option.type.choices) == search_scorers()


def test_the_registry_and_the_trust_figures_import_no_heavy_library():
    # So that the command line's help can offer the registry's scorers and defaults.
    code = (
        "import sys\n"
        "import tscobs.kinds, tscobs.validity.registry, tscobs.validity.trust\n"
        "tscobs.validity.trust.trust_line('traffic', 'oneshot', 'dqn', 'by default')\n"
        "heavy = ('pandas', 'scipy', 'numpy', 'torch', 'gymnasium')\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout.splitlines()[-1] == "[]"
