"""The protocol's predictions are marked by arithmetic: the script that marks them."""

import importlib.util
import json
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "experiments" / "predictions_grid4x4.py"
spec = importlib.util.spec_from_file_location("predictions_grid4x4", SCRIPT)
assert spec is not None and spec.loader is not None
predictions = importlib.util.module_from_spec(spec)
spec.loader.exec_module(predictions)


@pytest.mark.parametrize(
    ("with_", "without", "fewest"),
    [
        ([1, 2, 3], [4, 5], 0),  # separated
        ([1, 2, 6], [4, 5], 1),  # one `wait` mask among the others
        ([1, 5, 6], [2, 3], 2),  # two either way
        ([3], [3], 1),  # a tie counts against the split
        ([9, 8], [1, 2], 2),  # reversed: leave out the smaller side
    ],
)
def test_fewest_masks_to_leave_out_for_a_clean_split(with_, without, fewest):
    assert predictions.fewest_to_leave_out(with_, without) == fewest


GROUPS = ["phase", "approach", "wait", "queue", "speed"]


def _study(ppo_truth, tail_rho=(-0.1, -0.5, 0.2)):
    masks = [
        "+".join(g for i, g in enumerate(GROUPS) if bits >> (4 - i) & 1)
        for bits in range(1, 32)
    ]
    bits = {m: f"{b:05b}" for b, m in enumerate(masks, start=1)}
    truth = [
        {"learner": a, "mask": m, "bits": bits[m], "waiting_time": v}
        for a, values in (("dqn", {m: 10.0 + i for i, m in enumerate(masks)}),
                          ("ppo", ppo_truth(masks)))
        for m, v in values.items()
    ]  # fmt: skip
    rows = [
        {"learner": a, "scorer": predictions.TAIL, "spearman": list(tail_rho),
         "regret": 0.0, "regret_share": 0.5, "cost_ratio": 1.0, "top": "00001",
         "kendall": [0.0, -0.3, 0.3], "climb": None, "climb_rank": None}
        for a in ("dqn", "ppo")
    ]  # fmt: skip
    tail = {bits[m]: (-5.0 if "wait" in m else 0.0) for m in masks}
    return {"metric": "waiting_time", "truth": truth, "scorers": rows,
            "scores": {predictions.TAIL: tail}}  # fmt: skip


def test_a_prediction_is_held_or_missed_by_its_rule_and_not_judged_without_its_data():
    def needs_wait(masks):
        return {m: (1.0 if "wait" in m else 2.0) for m in masks}

    marks = {m["number"]: m for m in predictions.check(_study(needs_wait), None, None)}
    assert marks["1a"]["held"] is True and marks["1b"]["held"] is True
    assert marks["6"]["held"] is True
    # the full space (index 30: 31.0) is far behind IDQN's best (10.0); IPPO's
    # best is 1.0 and the full space holds wait: 0 % behind
    assert marks["10"]["held"] is True
    assert marks["2"]["held"] is None and marks["13a"]["held"] is None
    assert marks["4"]["held"] is None

    def three_without_wait_lead(masks):
        found = needs_wait(masks)
        for m in ("phase", "speed", "queue"):
            found[m] = 0.5
        return found

    marks = {
        m["number"]: m
        for m in predictions.check(
            _study(three_without_wait_lead, tail_rho=(0.4, 0.1, 0.6)), None, None
        )
    }
    assert marks["6"]["held"] is False and "3 of 31" in marks["6"]["measured"]
    assert marks["1a"]["held"] is False
    assert marks["10"]["held"] is False  # IPPO's best is now 0.5: 100 % behind
    json.dumps(marks)  # what the judge script writes


def test_the_table_rows_leave_a_cell_blank_without_its_data():
    def needs_wait(masks):
        return {m: (1.0 if "wait" in m else 2.0) for m in masks}

    study = _study(needs_wait)
    rows = predictions.table_rows(study, None, None, "grid4x4 (judged blind)")
    assert len(rows) == 2 and rows[0].startswith(
        "| grid4x4 (judged blind), IDQN | 31 |"
    )
    cells = [c.strip() for c in rows[1].split("|")[1:-1]]
    assert cells[2] == "-0.10 [-0.50, +0.20]" and cells[3] == "0 s (50.0 %)"
    assert cells[4:] == [""] * 5  # no standardized, short, halving, one training


def test_the_scorer_table_has_a_row_per_learner_and_scorer_judged():
    study = _study(lambda masks: {m: 1.0 for m in masks})
    lines = predictions.scorer_table([study, None])
    assert len(lines) == 2 + 2  # header, rule, the tail for each learner
    assert lines[2].startswith(f"| dqn | {predictions.TAIL} | -0.10 [-0.50, +0.20] |")
    assert lines[3].startswith("| ppo |")
