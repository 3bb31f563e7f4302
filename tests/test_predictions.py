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
        for a, values in (
            ("dqn", {m: 10.0 + i for i, m in enumerate(masks)}),
            ("ppo", ppo_truth(masks)),
        )
        for m, v in values.items()
    ]
    rows = [
        {
            "learner": a,
            "scorer": predictions.TAIL,
            "spearman": list(tail_rho),
            "regret": 0.0,
            "regret_share": 0.5,
            "cost_ratio": 1.0,
            "top": "00001",
            "kendall": [0.0, -0.3, 0.3],
            "climb": None,
            "climb_rank": None,
        }
        for a in ("dqn", "ppo")
    ]
    tail = {bits[m]: (-5.0 if "wait" in m else 0.0) for m in masks}
    return {
        "metric": "waiting_time",
        "truth": truth,
        "scorers": rows,
        "scores": {predictions.TAIL: tail},
    }


def test_a_prediction_is_held_or_missed_by_its_rule_and_not_judged_without_its_data():
    def needs_wait(masks):
        return {m: (1.0 if "wait" in m else 2.0) for m in masks}

    marks = {m["number"]: m for m in predictions.check(_study(needs_wait), None, None)}
    assert marks["1a"]["held"] is True and marks["1b"]["held"] is True
    assert marks["6"]["held"] is True
    # the full space (index 30: 40.0) is far behind IDQN's best (10.0); IPPO's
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
    assert "| speed (0 s, 50.0 %) |" in lines[2]  # the top mask by name
    assert lines[3].startswith("| ppo |")
    # a scorer that two judgments both ran is one row, not two
    assert predictions.scorer_table([study, study]) == lines


def test_a_halving_cell_shows_one_value_where_its_schedules_agree():
    study = _study(lambda masks: {m: 1.0 for m in masks})
    halving = [
        {
            "learner": a,
            "halvings": [
                {"regret": r, "regret_share": r / 50, "cost": c}
                for r, c in ((0.0, 0.139), (0.0, 0.245), (x, 0.232))
            ],
        }
        for a, x in (("dqn", 1.72), ("ppo", 0.0))
    ]
    rows = predictions.table_rows(study, None, halving, "grid4x4")
    cells = [[c.strip() for c in row.split("|")[1:-1]] for row in rows]
    assert cells[0][6] == "0 s-1.72 s (0.0 %-3.4 %), 0.14-0.24"
    assert cells[1][6] == "0 s (0.0 %), 0.14-0.24"


# -- every rule, held and missed at its boundary -------------------------------------

MASKS = [
    "+".join(g for i, g in enumerate(GROUPS) if bits >> (4 - i) & 1)
    for bits in range(1, 32)
]


def _row(learner, scorer, rho, share=0.0, cost=1.0, top="00001"):
    return {
        "learner": learner,
        "scorer": scorer,
        "spearman": [rho[0], rho[1], rho[2]],
        "regret": 0.0,
        "regret_share": share,
        "cost_ratio": cost,
        "top": top,
        "kendall": [0.0, -0.3, 0.3],
        "climb": None,
        "climb_rank": None,
    }


def _judged(
    rows=(), dqn=None, ppo=None, tail_scores=None, standardized=(), halving=None
):
    """The marks of a synthetic judgment: the rows given, every other scorer absent."""
    bits = {m: f"{b:05b}" for b, m in enumerate(MASKS, start=1)}
    dqn = dqn or {m: 10.0 + i for i, m in enumerate(MASKS)}
    ppo = ppo or {m: 10.0 + i for i, m in enumerate(MASKS)}
    truth = [
        {"learner": a, "mask": m, "bits": bits[m], "waiting_time": v}
        for a, values in (("dqn", dqn), ("ppo", ppo))
        for m, v in values.items()
    ]
    study = {
        "metric": "waiting_time",
        "truth": truth,
        "scorers": list(rows),
        "scores": {},
    }
    if tail_scores is not None:
        study["scores"][predictions.TAIL] = {bits[m]: v for m, v in tail_scores.items()}
    other = {"scorers": list(standardized)} if standardized else None
    marks = predictions.check(study, other, halving)
    return {m["number"]: m["held"] for m in marks}


def _both(scorer, rho, **kw):
    return [_row(a, scorer.format(a=a), rho, **kw) for a in predictions.LEARNERS]


def test_prediction_1a_reads_the_intervals_lower_end():
    tail = predictions.TAIL
    assert _judged(_both(tail, (0.1, -0.2, 0.4)))["1a"] is True  # point above 0
    assert _judged(_both(tail, (0.1, 0.0, 0.4)))["1a"] is True  # at most 0
    assert _judged(_both(tail, (-0.1, 0.01, 0.4)))["1a"] is False
    assert _judged(_both(tail, (0.1, float("nan"), 0.4)))["1a"] is None


def test_prediction_1b_counts_the_pairs_the_wait_masks_score_lower():
    def scores(above):  # `wait` masks at -5, others at 0; `above` of the `wait` at 1
        out = {m: (-5.0 if "wait" in m else 0.0) for m in MASKS}
        for m in [m for m in MASKS if "wait" in m][:above]:
            out[m] = 1.0
        return out

    assert _judged(tail_scores=scores(0))["1b"] is True
    assert _judged(tail_scores=scores(1))["1b"] is True  # 225 of 240 pairs
    assert _judged(tail_scores=scores(2))["1b"] is False  # 210 of 240
    tied = dict.fromkeys(MASKS, 0.0)
    assert _judged(tail_scores=tied)["1b"] is False  # a tie is not lower


def test_predictions_2_3_11_need_plus_one_half_and_2_a_near_best_top():
    transfer, short = predictions.TRANSFER, predictions.SHORT
    assert _judged(_both(transfer, (0.5, 0.2, 0.8), share=0.10))["2"] is True
    assert _judged(_both(transfer, (0.49, 0.2, 0.8), share=0.0))["2"] is False
    assert _judged(_both(transfer, (0.9, 0.2, 0.95), share=0.11))["2"] is False
    assert _judged(_both(short, (0.5, 0.2, 0.8)))["3"] is True
    assert _judged(_both(short, (0.49, 0.2, 0.8)))["3"] is False
    tail = _both(predictions.TAIL, (0.1, -0.2, 0.4))
    one = predictions.ONESHOT
    assert _judged([*tail, *_both(one, (0.5, 0.2, 0.8))])["11"] is True
    assert _judged([*tail, *_both(one, (0.49, 0.2, 0.8))])["11"] is False
    high_tail = _both(predictions.TAIL, (0.6, 0.3, 0.8))
    assert _judged([*high_tail, *_both(one, (0.55, 0.2, 0.8))])["11"] is False


def test_predictions_5_and_13b_need_transfer_strictly_above():
    transfer = _both(predictions.TRANSFER, (0.3, 0.0, 0.6))
    for number, scorer, where in (
        ("5", predictions.TAIL, "rows"),
        ("13b", predictions.STANDARDIZED, "standardized"),
    ):
        for theirs, held in ((0.29, True), (0.3, False), (0.5, False)):
            rows = _both(scorer, (theirs, -0.2, 0.6))
            marks = _judged(
                [*transfer, *rows] if where == "rows" else transfer,
                standardized=rows if where == "standardized" else (),
            )
            assert marks[number] is held, (number, theirs)


def test_prediction_4_needs_four_of_six_halvings_near_the_best_and_cheap():
    def halving(good, share=0.05, cost=0.25):
        rows = [
            {"min_episodes": 6, "eta": 2.0, "regret_share": share, "cost": cost}
            for _ in range(good)
        ]
        rows += [
            {"min_episodes": 6, "eta": 2.0, "regret_share": 0.2, "cost": 0.1}
            for _ in range(6 - good)
        ]
        return [
            {"learner": "dqn", "halvings": rows[:3]},
            {"learner": "ppo", "halvings": rows[3:]},
        ]

    assert _judged(halving=halving(4))["4"] is True
    assert _judged(halving=halving(3))["4"] is False
    assert _judged(halving=halving(6, cost=0.26))["4"] is False
    assert _judged(halving=halving(6, share=0.051))["4"] is False


def test_prediction_7_reads_idqns_best_five_and_worst_eight():
    good = {m: 50.0 for m in MASKS}
    for i, m in enumerate(
        ["approach", "queue", "approach+queue", "phase+queue", "queue+speed"]
    ):
        good[m] = 1.0 + i
    for i, m in enumerate(["speed", "approach+speed", "phase+speed"]):
        good[m] = 90.0 + i
    good["approach"] = 95.0  # among the worst, so the best five need another
    good["phase+approach"] = 5.5
    marks = _judged(dqn=good)
    assert marks["7a"] is True and marks["7b"] is True and marks["7"] is True
    bad_best = dict(good, phase=0.5)  # `phase` alone among the five best
    marks = _judged(dqn=bad_best)
    assert marks["7a"] is False and marks["7"] is False
    speed_good = dict(good, speed=0.1)  # speed alone no longer among the worst
    marks = _judged(dqn=speed_good)
    assert marks["7b"] is False and marks["7"] is False
    missing = {m: v for m, v in good.items() if m != "approach+speed"}
    assert _judged(dqn=missing)["7b"] is None


def test_predictions_8_and_9_compare_the_learners():
    def other(rho_dqn, rho_ppo):
        return [
            _row("dqn", "trained[ppo]", (rho_dqn, 0.0, 0.8)),
            _row("ppo", "trained[dqn]", (rho_ppo, 0.0, 0.8)),
        ]

    assert _judged(other(0.49, 0.49))["8"] is True
    assert _judged(other(0.5, 0.2))["8"] is False
    relevance = [
        _row("dqn", "relevance", (0.3, 0.0, 0.6)),
        _row("ppo", "relevance", (0.2, 0.0, 0.6)),
    ]
    assert _judged(relevance)["9"] is True
    relevance[1]["spearman"][0] = 0.3
    assert _judged(relevance)["9"] is False


def test_prediction_12_holds_for_one_learner_of_two():
    name = predictions.FINALISTS
    near = _row("dqn", name.format(a="dqn"), (0.5, 0.2, 0.8), share=0.05, cost=0.05)
    far = _row("ppo", name.format(a="ppo"), (0.5, 0.2, 0.8), share=0.3, cost=0.05)
    assert _judged([near, far])["12"] is True
    assert _judged([near])["12"] is True  # one learner that holds is enough
    dear = dict(near, cost_ratio=0.051)
    assert _judged([dear, far])["12"] is False
    assert _judged([far])["12"] is None  # the other learner might have held


def test_a_prediction_in_parts_holds_only_if_every_part_holds():
    tail = predictions.TAIL
    wait_lower = {m: (-5.0 if "wait" in m else 0.0) for m in MASKS}
    both = _judged(_both(tail, (0.1, -0.2, 0.4)), tail_scores=wait_lower)
    assert (both["1a"], both["1b"], both["1"]) == (True, True, True)
    one = _judged(_both(tail, (0.3, 0.1, 0.4)), tail_scores=wait_lower)
    assert (one["1a"], one["1b"], one["1"]) == (False, True, False)
    unread = _judged(_both(tail, (0.1, -0.2, 0.4)))  # no scores: 1b not judged
    assert (unread["1a"], unread["1b"], unread["1"]) == (True, None, None)


def test_require_all_fails_when_a_prediction_cannot_be_judged(tmp_path):
    import subprocess
    import sys

    path = tmp_path / "judgment.json"
    path.write_text(json.dumps(_study(lambda masks: {m: 1.0 for m in masks})))
    args = [
        sys.executable,
        str(SCRIPT),
        "--validate",
        str(path),
        "--standardized",
        str(tmp_path / "none.json"),
        "--halving",
        str(tmp_path / "none.json"),
    ]
    plain = subprocess.run(args, capture_output=True, text=True)
    assert plain.returncode == 0, plain.stderr
    strict = subprocess.run([*args, "--require-all"], capture_output=True, text=True)
    assert strict.returncode == 1 and "not judged: 2" in strict.stderr, strict.stderr
    assert strict.stdout == plain.stdout  # the marks are printed either way


@pytest.mark.slow
def test_the_scorer_names_are_those_validate_writes(tmp_path):
    # The names the rules look up, against a real judgment's output: on the grid
    # world, with the protocol's families, its one-training settings (but 20
    # training episodes) and transfer folders named as the city maps are.
    import contextlib
    import io
    import shutil

    from tscobs.cli import main
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study

    problem = make_problem("gridworld")
    study = tmp_path / "study"
    train_study(
        problem,
        StudyRuns(
            problem.space.masks(),
            ["dqn", "ppo"],
            study,
            seeds=(0,),
            episodes=20,
            problem_name="gridworld",
        ),
    )
    for name in ("ingolstadt7", "cologne8"):
        shutil.copytree(study, tmp_path / name)
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(
            [
                "validate",
                "gridworld",
                "--algo",
                "dqn",
                "--algo",
                "ppo",
                "--seeds",
                "1",
                "--episodes",
                "20",
                "--last",
                "4",
                "--run-dir",
                str(study),
                "--no-train",
                "--policies",
                "34",
                "--rollouts",
                "1",
                "--relevance-episodes",
                "5",
                "--no-store",
                "-q",
                "--json",
                "--family",
                "policy=softmax,temperature=50",
                "--family",
                "policy=softmax,temperature=1.47,standardize=3",
                "--transfer",
                str(tmp_path / "ingolstadt7"),
                "--transfer",
                str(tmp_path / "cologne8"),
                "--oneshot",
                "20:1:3",
            ]
        )
    assert code == 0
    report = json.loads(buffer.getvalue())
    names = {(r["learner"], r["scorer"]) for r in report["scorers"]}
    for a in predictions.LEARNERS:
        other = "ppo" if a == "dqn" else "dqn"
        for scorer in (
            predictions.TAIL,
            predictions.STANDARDIZED,
            predictions.TRANSFER,
            predictions.SHORT,
            predictions.ONESHOT,
            predictions.FINALISTS,
            "relevance",
            f"trained[{other}]",
        ):
            # (E=20 here, for time: the protocol's E=200 is only a number in it)
            name = scorer.format(a=a).replace("E=200,", "E=20,")
            assert (a, name) in names, (a, name)
    assert predictions.TAIL in report["scores"]


# -- round two (experiments/predictions_blind.py) -----------------------------------

BLIND = SCRIPT.parent / "predictions_blind.py"
BLIND_MAPS = ("cologne1", "ingolstadt1", "cologne3", "grid3x3")


def _blind_docs(tmp_path, maps, prior, confirmed):
    """Judgments of ``maps`` planted from grid4x4's, with planted prior regrets."""
    docs = SCRIPT.parents[1] / "docs"
    judged = json.loads((docs / "validity_grid4x4.json").read_text())
    for row in judged["scorers"]:  # the three-map transfer of round two
        row["scorer"] = row["scorer"].replace(
            "ingolstadt7+cologne8]", "ingolstadt7+cologne8+grid4x4]"
        )
    halving = (docs / "validity_grid4x4_halving.json").read_text()
    out = tmp_path / "docs"
    out.mkdir()
    for name in ("validity_grid4x4.json", "validity_grid4x4_halving.json"):
        (out / name).write_text((docs / name).read_text())
    for i, name in enumerate(maps):
        (out / f"blind_{name}.json").write_text(json.dumps(judged))
        (out / f"blind_{name}_halving.json").write_text(halving)
        planted = {
            algo: {
                "prior": {"regret_share": prior[algo][i], "spearman": 0.6},
                "prior+confirm": {"regret_share": confirmed[algo][i]},
            }
            for algo in ("dqn", "ppo")
        }
        (out / f"blind_{name}_prior.json").write_text(json.dumps(planted))
    return out


def _mark(docs, *extra):
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, str(BLIND), "--docs", str(docs), "--json", *extra],
        capture_output=True,
        text=True,
    )
    return done.returncode, done.stdout, done.stderr


def test_round_two_is_marked_by_its_frozen_readings(tmp_path):
    prior = {"dqn": [0.0] * 4, "ppo": [0.04, 0.04, 0.04, 0.20]}
    confirmed = {"dqn": [0.03] * 4, "ppo": [0.03] * 4}
    docs = _blind_docs(tmp_path, BLIND_MAPS, prior, confirmed)
    code, out, err = _mark(docs, "--require-all")
    assert code == 0, err
    held = {p["number"]: p["held"] for p in json.loads(out)["predictions"]}
    assert held["1"] is False  # 7 of 8 within 5 %, but the worst is 20 % > 15 %
    assert held["2"] and held["3"] and held["4"] and held["5"]
    # grid4x4's own figures, four times: every scorer's prediction holds
    for number in ("6", "7", "8", "9", "10", "11", "12", "13", "14"):
        assert held[number], number
    found = {p["number"]: p["measured"] for p in json.loads(out)["predictions"]}
    assert "the rule picks prior+confirm (1.00 training runs" in found["15"]
    assert held["15"]


def test_round_two_is_pending_until_all_four_are_judged(tmp_path):
    same = {"dqn": [0.0] * 3, "ppo": [0.0] * 3}
    docs = _blind_docs(tmp_path, BLIND_MAPS[:3], same, same)
    code, out, _ = _mark(docs)
    assert code == 0
    assert all(p["held"] is None for p in json.loads(out)["predictions"])
    code, out, err = _mark(docs, "--require-all")
    assert code == 2 and "grid3x3 not judged yet" in err and out == ""
