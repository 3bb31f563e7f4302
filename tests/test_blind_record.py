"""The blind record: rebuilt from the committed judgments; the docs' table agrees."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from tscobs.validity.blind import blind_record, build, record_line, render

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
COLUMNS = ("prior", "prior-confirm", "oneshot", "train", "transfer")


def test_the_committed_record_is_what_the_judgments_give():
    committed = (ROOT / "tscobs" / "validity" / "blind_record.json").read_text()
    assert render(build(DOCS)) == committed


def test_grid4x4_known_answers():
    g = blind_record()["maps"]["grid4x4"]
    assert g["dqn"]["oneshot"]["chosen"] == "01110"
    assert round(100 * g["dqn"]["oneshot"]["regret_share"], 1) == 4.5
    assert g["dqn"]["oneshot"]["training_runs"] == 2.97  # 297 episodes
    assert round(100 * g["ppo"]["train"]["regret_share"], 1) == 0.0
    assert g["ppo"]["train"]["training_runs"] == 15.18  # 1,518 episodes
    assert "prior" not in g["dqn"]  # replayed there, not judged blind


def _table() -> dict[str, list[str]]:
    text = (DOCS / "validity.md").read_text()
    section = text[text.index("## The blind record") :]
    section = section[: section.index("\n## ", 3)]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[0].endswith(("IDQN", "IPPO")):
            rows[cells[0]] = cells[1:]
    return rows


def test_the_docs_table_has_every_judged_pair_as_the_record_says():
    table = _table()
    for name, learners in blind_record()["maps"].items():
        for algo, label in (("dqn", "IDQN"), ("ppo", "IPPO")):
            cells = table[f"{name}, {label}"]
            for column, cell in zip(COLUMNS, cells, strict=True):
                entry = learners[algo].get(column)
                if entry is None:
                    continue
                shown = float(re.match(r"[\d.]+", cell).group())
                assert abs(shown - 100 * entry["regret_share"]) < 0.051, (name, column)


def test_a_round_two_judgment_enters_the_record(tmp_path):
    # A judged round-two map: validate's JSON, the halving replay and the prior file
    # under the names judge_blind.sh writes (grid4x4's own outputs stand in).
    shutil.copy(DOCS / "validity_grid4x4.json", tmp_path / "blind_cologne1.json")
    shutil.copy(
        DOCS / "validity_grid4x4_halving.json", tmp_path / "blind_cologne1_halving.json"
    )
    prior = {
        algo: {
            "prior": {"chosen": "11111", "regret_share": 0.25, "cost_training_runs": 0},
            "prior+confirm": {
                "chosen": "01111",
                "regret_share": 0.02,
                "cost_training_runs": 1.0,
            },
        }
        for algo in ("dqn", "ppo")
    }
    (tmp_path / "blind_cologne1_prior.json").write_text(json.dumps(prior))
    made = build(tmp_path)
    assert list(made["maps"]) == ["cologne1"]  # grid4x4's own files are not there
    c = made["maps"]["cologne1"]["dqn"]
    assert c["prior"] == {"chosen": "11111", "regret_share": 0.25, "training_runs": 0.0}
    assert c["prior-confirm"]["training_runs"] == 1.0
    assert c["oneshot"]["chosen"] == "01110"


def test_the_line_search_prints():
    line = record_line("oneshot", "dqn")
    assert line is not None
    assert "regret cologne1 9.2 %, grid4x4 4.5 %; worst 9.2 % over 2 blind maps" in line
    assert "at most 2.97 training runs" in line
    # The prior was replayed on grid4x4, not judged there: cologne1 is its first map.
    prior = str(record_line("prior", "ppo"))
    assert "regret cologne1 1.1 %; worst 1.1 % over 1 blind map" in prior
    assert record_line("tail", None) is None
    from tscobs.validity.trust import trust

    found = trust("traffic", "oneshot", "dqn")["blind_record"]  # search's JSON
    assert found["grid4x4"]["chosen"] == "01110"
    assert "blind_record" not in trust("gridworld", "tail", None)
