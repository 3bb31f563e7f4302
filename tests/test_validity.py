"""The validity study: scorer arithmetic by hand, and the command end to end."""

import contextlib
import io
import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from tscobs.cli import main
from tscobs.direction import Direction
from tscobs.features import FeatureSpace
from tscobs.validity import (
    Judging,
    Scored,
    Truth,
    greedy_climb,
    judge,
    relevance,
    study_order,
)


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


SPACE = FeatureSpace(["a", "b"])


def _truth(values):
    return {
        SPACE.mask(k): Truth(SPACE.mask(k), np.array(v, dtype=float), (0, 1))
        for k, v in values.items()
    }


def test_judge_hand_computed():
    # Trained returns: 11 best (10), then 10 (8), 01 (5), 00 (1).
    truth = _truth({"11": [9, 11], "10": [8, 8], "01": [4, 6], "00": [1, 1]})
    # The scorer ranks 10 first, then 11, 01, 00: one swap of four.
    scores = {SPACE.mask(k): v for k, v in {"11": 3, "10": 4, "01": 2, "00": 1}.items()}
    r = judge(
        Scored("s", scores, 40), truth, Judging(Direction.HIGHER, 160, n_bootstrap=200)
    )
    assert r.spearman[0] == pytest.approx(0.8)  # 1 - 6 * 2 / (4 * 15)
    assert r.kendall[0] == pytest.approx(4 / 6)  # 5 concordant, 1 discordant
    assert r.top == SPACE.mask("10")
    assert r.regret == pytest.approx(2.0) and r.regret_share == pytest.approx(0.2)
    # Greedy climb from 11: its best neighbour 10 scores higher, then 10's
    # neighbours (00 scores 1, 11 scores 3) are not better.
    assert r.climb == SPACE.mask("10") and r.climb_rank == 2
    assert r.cost_ratio == pytest.approx(0.25)
    assert r.spearman[1] <= r.spearman[0] <= r.spearman[2]


def test_judge_orients_a_metric_where_lower_is_better():
    # Waiting times: 00 waits least. A scorer that predicts 00 best is perfect.
    truth = _truth({"11": [30, 30], "10": [20, 20], "01": [15, 15], "00": [10, 10]})
    scores = {SPACE.mask(k): v for k, v in {"11": 0, "10": 1, "01": 2, "00": 3}.items()}
    r = judge(
        Scored("s", scores, 1), truth, Judging(Direction.LOWER, 1, n_bootstrap=50)
    )
    assert r.spearman[0] == pytest.approx(1.0) and r.regret == 0.0
    assert r.climb == SPACE.mask("00") and r.climb_rank == 1


def test_greedy_climb_stops_where_no_neighbour_is_better():
    scores = {SPACE.mask(k): v for k, v in {"11": 1, "10": 0, "01": 2, "00": 5}.items()}
    assert greedy_climb(scores, SPACE.mask("11")) == SPACE.mask("00")
    scores[SPACE.mask("01")] = 0.5
    assert greedy_climb(scores, SPACE.mask("11")) == SPACE.mask("11")


def test_greedy_climb_without_a_score_for_its_start_returns_none():
    # Short training in a study that has not trained the full space yet.
    scores = {SPACE.mask(k): v for k, v in {"10": 1, "01": 2, "00": 0}.items()}
    assert greedy_climb(scores, SPACE.mask("11")) is None
    truth = _truth({"10": [1, 1], "01": [2, 2], "00": [0, 0]})
    r = judge(
        Scored("s", scores, 1), truth, Judging(Direction.HIGHER, 1, n_bootstrap=50)
    )
    assert r.climb is None and r.climb_rank is None
    assert r.to_dict()["climb"] is None


def test_tied_masks_share_their_best_rank():
    # 11 and 10 train the same; a climb returning 10 is as good as the best.
    truth = _truth({"11": [5, 5], "10": [5, 5], "01": [3, 3], "00": [1, 1]})
    values = {"11": 1, "10": 2, "01": 0, "00": 0.5}
    scores = {SPACE.mask(k): v for k, v in values.items()}
    r = judge(
        Scored("s", scores, 1), truth, Judging(Direction.HIGHER, 1, n_bootstrap=50)
    )
    assert r.climb == SPACE.mask("10") and r.climb_rank == 1 and r.regret == 0.0


def test_a_perfect_scorer_on_three_masks_keeps_its_interval_at_one():
    # Resamples that pick one mask three times have no ranking: they are skipped,
    # not counted as a correlation of 0 (which pulled the interval down to 0).
    space = FeatureSpace(["a", "b"])
    truth = {
        space.mask(k): Truth(space.mask(k), np.array(v, dtype=float), (0, 1))
        for k, v in {"11": [3, 3], "10": [2, 2], "01": [1, 1]}.items()
    }
    scores = {space.mask(k): v for k, v in {"11": 3, "10": 2, "01": 1}.items()}
    r = judge(
        Scored("s", scores, 1), truth, Judging(Direction.HIGHER, 1, n_bootstrap=400)
    )
    assert r.spearman == pytest.approx((1.0, 1.0, 1.0))


def test_relevance_finds_the_informative_feature():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(2000, 3))
    y = 2.0 * x[:, 0] + rng.normal(size=2000)
    data = [(x, y)]
    informative = relevance(data, [np.array([0])])
    noise = relevance(data, [np.array([1])])
    both = relevance(data, [np.array([0, 1, 2])])
    # I = -log(1 - R^2) / 2 with R^2 = 4 / 5.
    assert informative == pytest.approx(-0.5 * np.log(0.2), rel=0.05)
    assert noise == pytest.approx(0.0, abs=0.01)
    assert both <= informative + 0.01  # noise columns add nothing out of sample
    assert relevance(data, [np.array([], dtype=int)]) == 0.0


def test_study_order_is_a_fixed_permutation():
    space = FeatureSpace(["a", "b", "c"])
    order = study_order(space.masks())
    assert sorted(m.bitstring for m in order) == [m.bitstring for m in space.masks()]
    assert order == study_order(list(reversed(space.masks())))


@contextlib.contextmanager
def _held(run, episodes=0):
    """Another process holding the study's lock on ``run`` until the block ends.

    With ``episodes``, it writes that run's seed-0 log of that many episodes while
    it holds the lock (it finished the run meanwhile). The lock is an flock, which
    a second open file in this process also sees as held.
    """
    finish = (
        "(p / 'seed-0').mkdir(parents=True);"
        f"(p / 'seed-0' / 'log.csv').write_text('episode' + ''.join("
        f"'\\n' + str(i + 1) for i in range({episodes})) + '\\n');"
        if episodes
        else ""
    )
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, fcntl, pathlib; p = pathlib.Path(sys.argv[1]);"
            "p.parent.mkdir(parents=True, exist_ok=True);"
            "f = open(p.parent / ('.' + p.name + '.lock'), 'a');"
            "fcntl.flock(f, fcntl.LOCK_EX);"
            f"{finish}"
            "print('held', flush=True); sys.stdin.read()",
            str(run),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        yield
    finally:
        holder.communicate("")


def test_a_run_another_process_trains_is_skipped(tmp_path):
    # Two processes on one study: the run the other holds is left to it, the rest
    # trained.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study
    from tscobs.validity.runs import run_dir

    problem = make_problem("gridworld")
    space = problem.space
    masks = [space.mask("x"), space.mask("y")]
    held = run_dir(tmp_path, "dqn", masks[0])
    with _held(held):
        skipped = train_study(
            problem, StudyRuns(masks, ["dqn"], tmp_path, seeds=(0,), episodes=3)
        )
    assert skipped == [("dqn", masks[0])]
    assert not held.exists()
    assert (run_dir(tmp_path, "dqn", masks[1]) / "seed-0" / "log.csv").is_file()
    # Released: the same call now trains the run that was held, and only that one.
    assert (
        train_study(
            problem, StudyRuns(masks, ["dqn"], tmp_path, seeds=(0,), episodes=3)
        )
        == []
    )
    assert (held / "seed-0" / "log.csv").is_file()


def test_a_held_run_finished_meanwhile_is_not_reported(tmp_path):
    # The other process finishes the run it holds: at the end it is done, so it is
    # not among the runs left to others.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study
    from tscobs.validity.runs import run_dir

    problem = make_problem("gridworld")
    masks = [problem.space.mask("x"), problem.space.mask("y")]
    with _held(run_dir(tmp_path, "dqn", masks[0]), episodes=3):
        skipped = train_study(
            problem, StudyRuns(masks, ["dqn"], tmp_path, seeds=(0,), episodes=3)
        )
    assert skipped == []


def test_a_part_way_seed_without_checkpoint_is_moved_aside_and_trained_again(tmp_path):
    # A fresh checkout of a study stopped part-way: the log is committed, the
    # checkpoint (ignored by git) is not. Training refuses it unless asked to restart
    # orphans; then the old folder is kept under .orphaned/ and the seed trained from
    # its first episode gives the numbers of an uninterrupted run.
    from tscobs.errors import RunError
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study
    from tscobs.validity.runs import run_dir

    problem = make_problem("gridworld")
    masks = [problem.space.mask("x")]
    train_study(problem, StudyRuns(masks, ["dqn"], tmp_path, seeds=(0, 1), episodes=3))
    folder = run_dir(tmp_path, "dqn", masks[0])
    whole = (folder / "seed-0" / "log.csv").read_text()
    untouched = (folder / "seed-1" / "log.csv").read_text()
    lines = whole.splitlines(keepends=True)
    (folder / "seed-0" / "log.csv").write_text("".join(lines[:3]))  # 2 of 3 episodes
    (folder / "seed-0" / "checkpoint.pt").unlink()
    (folder / "seed-0" / "model.pt").unlink()
    (folder / "seed-1" / "checkpoint.pt").unlink()  # finished: never an orphan
    with pytest.raises(RunError, match="no checkpoint"):
        train_study(
            problem, StudyRuns(masks, ["dqn"], tmp_path, seeds=(0, 1), episodes=3)
        )
    told = []
    train_study(
        problem,
        StudyRuns(masks, ["dqn"], tmp_path, seeds=(0, 1), episodes=3),
        restart_orphans=True,
        on_orphan=lambda old, new: told.append((old, new)),
    )
    moved = tmp_path / ".orphaned" / folder.name / "seed-0.0"
    assert told == [(folder / "seed-0", moved)]
    assert (moved / "log.csv").read_text() == "".join(lines[:3])
    trained = pd.read_csv(folder / "seed-0" / "log.csv")
    expected = pd.read_csv(io.StringIO(whole))
    pd.testing.assert_frame_equal(
        trained.drop(columns="seconds"), expected.drop(columns="seconds")
    )
    assert (folder / "seed-1" / "log.csv").read_text() == untouched


@pytest.mark.slow
def test_a_truth_read_without_training_must_be_this_studys(capsys, tmp_path):
    # validate --no-train used to read any run folder's logs as the truth: another
    # problem's runs, or longer runs read as their first episodes. Now each is
    # refused in one line, naming the first setting that differs.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study

    hard = make_problem("paddle", {"variant": "hard"})
    masks = [hard.space.mask(b) for b in ("10000", "01000", "00100")]
    train_study(
        hard,
        StudyRuns(
            masks,
            ["dqn"],
            tmp_path / "hard",
            seeds=(0,),
            episodes=2,
            problem_name="paddle",
            options={"variant": "hard"},
        ),
    )
    judged = [
        "validate",
        "paddle",
        "--algo",
        "dqn",
        "--seeds",
        "1",
        "--last",
        "1",
        "--no-train",
        "--no-store",
        "--policies",
        "34",
        "--rollouts",
        "1",
        "--relevance-episodes",
        "0",
        "-q",
        "--run-dir",
        str(tmp_path / "hard"),
    ]
    for extra, message in [
        (["--episodes", "2"], "(config.name is 'paddle-hard', not 'paddle')"),
        (["--variant", "hard", "--episodes", "1"], "(episodes is 2, not 1)"),
    ]:
        code, out, err = run(capsys, *judged, *extra)
        assert code == 2 and out == "" and err.count("\n") == 1, err
        assert message in err and "/hard/dqn-" in err, err
    # The same study is read (options naming the default variant or not).
    code, out, err = run(capsys, *judged, "--variant", "hard", "--episodes", "2")
    assert code == 0, err


@pytest.mark.slow
def test_validate_gridworld_end_to_end_and_resumes(capsys, tmp_path):
    args = [
        "validate",
        "gridworld",
        "--episodes",
        "12",
        "--seeds",
        "2",
        "--last",
        "4",
        "--run-dir",
        str(tmp_path / "study"),
        "--policies",
        "100",
        "--rollouts",
        "2",
        "--relevance-episodes",
        "5",
        "--no-store",
        "-q",
    ]
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    report = json.loads(out)
    assert report["training_episodes"] == {"dqn": 8 * 2 * 12}
    assert len(report["truth"]) == 8
    names = {r["scorer"] for r in report["scorers"]}
    assert {"relevance", "short-5[dqn]", "short-10[dqn]"} <= names
    assert any(n.startswith("tail[") for n in names)
    # the per-mask scores behind the table: each scorer's top mask is the best
    # scored of the trained masks
    trained = {t["bits"] for t in report["truth"]}
    for row in report["scorers"]:
        scores = report["scores"][row["scorer"]]
        assert trained <= set(scores)
        best = max(scores[b] for b in trained)
        assert scores[row["top"]] == best
    logs = sorted((tmp_path / "study").glob("dqn-*/seed-*/log.csv"))
    assert len(logs) == 16
    stamps = [p.stat().st_mtime_ns for p in logs]
    code, again, _ = run(capsys, *args, "--json")  # resumes: nothing retrained
    assert code == 0
    assert [p.stat().st_mtime_ns for p in logs] == stamps
    assert json.loads(again)["scorers"] == report["scorers"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--algo", "sarsa"], "'--algo'"),
        (["--masks", "phase+wait"], "unknown feature group 'phase'"),
        (["--last", "50"], "--last 50 is more than --episodes 12"),
        (["--metric", "delay"], "--metric delay is for traffic problems"),
        (["--oneshot", "200:0"], "--oneshot '200:0': give E, E:K or E:K:M"),
        (["--oneshot", "200:1:2:3"], "--oneshot '200:1:2:3': give E, E:K or E:K:M"),
        (["--masks", "x", "--masks", "x", "--masks", "y"], "at least 3 distinct"),
        (["--family", "none", "--family", "policy=sign"], "--family none cannot be"),
        (["--transfer", "nowhere"], "--transfer 'nowhere': no such study folder"),
        (["--cut"], "--cut: the episodes of gridworld cannot be cut"),
    ],
)
def test_validate_bad_input_is_one_line(capsys, tmp_path, extra, message):
    code, out, err = run(
        capsys,
        "validate",
        "gridworld",
        "--episodes",
        "12",
        "--run-dir",
        str(tmp_path / "s"),
        "--no-store",
        *extra,
    )
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err
    assert not (tmp_path / "s").exists()


def test_study_settings_are_checked_once_and_frozen(tmp_path):
    # What a study is asked to do is checked when it is built (before anything is
    # trained or written), read once (a range of seeds, the library's tuples of the
    # one-training scorers) and not changed afterwards.
    from dataclasses import FrozenInstanceError

    from tscobs.errors import SettingsError, UnknownNameError
    from tscobs.validity import OneshotScorer, StudySettings

    masks = [SPACE.mask(k) for k in ("11", "10", "01")]
    study = StudySettings(
        masks,
        ["dqn"],
        tmp_path,
        seeds=range(3),
        episodes=20,
        last=5,
        metric="waiting_time",
        oneshot=[(200, 1, 3), OneshotScorer(100)],
    )
    assert study.masks == tuple(masks) and study.seeds == (0, 1, 2)
    assert study.training_episodes == 3 * 3 * 20
    assert study.direction is Direction.LOWER and study.studies == {}
    assert study.oneshot == (OneshotScorer(200, 1, 3), OneshotScorer(100, 1, 0))
    assert study.oneshot[0].halving_name("ppo") == (
        "oneshot[ppo, E=200, k=1] + halving of 3"
    )
    with pytest.raises(FrozenInstanceError):
        study.episodes = 3
    with pytest.raises(UnknownNameError, match="unknown metric 'speed'; valid: return"):
        StudySettings(
            masks, ["dqn"], tmp_path, seeds=[0], episodes=20, last=5, metric="speed"
        )
    with pytest.raises(SettingsError, match=r"last must be in \[1, 20\], got 21"):
        StudySettings(
            masks, ["dqn"], tmp_path, seeds=[0], episodes=20, last=21, metric="return"
        )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("text", "spec"),
    [("200", (200, 1, 0)), ("200:5", (200, 5, 0)), ("200:1:4", (200, 1, 4))],
)
def test_a_one_training_scorer_is_read_from_e_k_m(text, spec):
    from tscobs.validity import OneshotScorer

    parsed = OneshotScorer.parse(text)
    assert (parsed.episodes, parsed.eval_episodes, parsed.finalists) == spec
    assert parsed.name("dqn") == f"oneshot[dqn, E={spec[0]}, k={spec[1]}]"


@pytest.mark.parametrize("text", ["", "0", "200:0", "a:1", "1:2:3:4", "200:-1"])
def test_a_one_training_scorer_that_is_not_e_k_m_is_refused(text):
    from tscobs.errors import SettingsError
    from tscobs.validity import OneshotScorer

    with pytest.raises(SettingsError, match="give E, E:K or E:K:M"):
        OneshotScorer.parse(text)


def test_validate_refuses_a_run_directory_of_another_study(capsys, tmp_path):
    study = tmp_path / "s"
    code, _, _ = run(
        capsys,
        "train",
        "gridworld",
        "--mask",
        "x+y",
        "--episodes",
        "3",
        "--run-dir",
        str(study / "dqn-110"),
        "-q",
    )
    assert code == 0
    code, _, err = run(
        capsys,
        "validate",
        "gridworld",
        "--episodes",
        "12",
        "--seeds",
        "1",
        "--run-dir",
        str(study),
        "--no-store",
        "-q",
        "--relevance-episodes",
        "0",
        "--policies",
        "100",
    )
    assert code == 2 and "holds another training study (episodes is 3" in err


def test_search_reminds_of_the_measured_agreement(capsys):
    code, out, _ = run(
        capsys,
        "search",
        "gridworld",
        "--policies",
        "200",
        "--rollouts",
        "2",
        "--no-store",
        "-q",
    )
    assert code == 0
    assert out.splitlines()[-1].startswith("validity (docs/validity.md): on gridworld")
    code, out, _ = run(
        capsys, "search", "planted", "--policies", "200", "--no-store", "-q"
    )
    assert "validity (docs/validity.md): on" not in out  # no study of planted
    assert "no validity study judged --scorer tail on planted" in out


def test_a_traffic_study_leaves_out_the_empty_mask():
    # A traffic agent must observe something, so its study trains 31 of 32 masks;
    # the grid world's agent can learn blind, so all 8 of its masks are trained.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import trainable

    traffic = make_problem("ingolstadt7")
    masks = trainable(traffic)
    assert len(masks) == 31
    assert all(not m.is_empty for m in masks)
    assert len(trainable(make_problem("gridworld"))) == 8
    # Leaving the empty mask out keeps the others in the order of all 32.
    from tscobs.validity.runs import training_order

    every = traffic.space.masks()
    expected = [m for m in study_order(every) if not m.is_empty]
    assert training_order(traffic, every) == expected


def test_relevance_scores_are_kept_in_the_study_folder(tmp_path, monkeypatch):
    # The uniform-random rollouts are made once; a later study reads the scores,
    # and only a mask the file lacks brings the rollouts back.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import scoring

    calls = []
    real = scoring.uniform_rollouts

    def counted(*args, **kwargs):
        calls.append(args[1:])
        return real(*args, **kwargs)

    monkeypatch.setattr(scoring, "uniform_rollouts", counted)
    problem = make_problem("gridworld")
    space = problem.space
    some = [space.mask("x"), space.mask("x+y")]
    first = scoring.relevance_scores(problem, some, 5, 0, tmp_path)
    assert len(calls) == 1 and len(list(tmp_path.glob("relevance-*.json"))) == 1
    assert scoring.relevance_scores(problem, some, 5, 0, tmp_path) == first
    assert len(calls) == 1  # read back, not recomputed
    more = scoring.relevance_scores(problem, [*some, space.mask("t")], 5, 0, tmp_path)
    assert len(calls) == 2 and {m: more[m] for m in some} == first
    # Another budget is another file, computed afresh.
    scoring.relevance_scores(problem, some, 6, 0, tmp_path)
    assert len(calls) == 3 and len(list(tmp_path.glob("relevance-*.json"))) == 2


@pytest.mark.slow
def test_with_two_learners_each_is_judged_by_the_others_trained_ranking(
    capsys, tmp_path
):
    # Each learner's report has the other's trained values as a scorer (its cost:
    # the other's training), never its own.
    args = [
        "validate",
        "gridworld",
        "--algo",
        "dqn",
        "--algo",
        "ppo",
        "--episodes",
        "6",
        "--seeds",
        "2",
        "--last",
        "3",
        "--run-dir",
        str(tmp_path / "study"),
        "--masks",
        "x+y+t",
        "--masks",
        "x+y",
        "--masks",
        "x",
        "--masks",
        "t",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--relevance-episodes",
        "0",
        "--no-store",
        "-q",
        "--json",
    ]
    code, out, err = run(capsys, *args)
    assert code == 0, err
    report = json.loads(out)
    by = {(r["learner"], r["scorer"]): r for r in report["scorers"]}
    assert ("dqn", "trained[ppo]") in by and ("ppo", "trained[dqn]") in by
    assert ("dqn", "trained[dqn]") not in by and ("ppo", "trained[ppo]") not in by
    assert by[("dqn", "trained[ppo]")]["episodes"] == 4 * 2 * 6


def test_every_measured_reminder_belongs_to_a_problem_search_can_name():
    # search looks the line up by problem.name: a misspelt key would never print
    from tscobs.kinds import judged_kinds
    from tscobs.problems.base import problem_kind
    from tscobs.problems.registry import make_problem, problem_names
    from tscobs.validity import measured

    keys = sorted(k for found in judged_kinds().values() for k in found.measured)
    named = {n: make_problem(n) for n in problem_names() if n in keys}
    named["paddle-hard"] = make_problem("paddle", {"variant": "hard"})
    assert len(keys) == 5
    assert set(keys) <= set(named), sorted(set(keys) - set(named))
    for kind, found in judged_kinds().items():  # each in its own kind's file
        assert {problem_kind(named[k]) for k in found.measured} == {kind}
    for key in keys:
        line = str(measured(key))
        assert re.match(rf"validity \(docs/validity\.md\): on {re.escape(key)}\b", line)


@pytest.mark.slow
def test_transfer_scores_a_mask_by_what_the_same_learner_reached_elsewhere(
    capsys, tmp_path
):
    # Two other studies (grid worlds of other sizes, the same groups) are trained
    # for real; the transfer scorers must be their truths, read back from their
    # logs, and the combined scorer the mean of their ranks.
    import pandas as pd
    from scipy.stats import rankdata

    masks = ["x+y+t", "x+y", "x", "t"]
    common = [
        "--episodes",
        "6",
        "--seeds",
        "2",
        "--last",
        "3",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--relevance-episodes",
        "0",
        "--no-store",
        "-q",
        *[a for m in masks for a in ("--masks", m)],
    ]
    for size in (6, 8):
        code, _, err = run(
            capsys,
            "validate",
            "gridworld",
            "-o",
            f"size={size}",
            "--run-dir",
            str(tmp_path / f"size{size}"),
            *common,
        )
        assert code == 0, err
    code, out, err = run(
        capsys,
        "validate",
        "gridworld",
        "--run-dir",
        str(tmp_path / "here"),
        "--transfer",
        str(tmp_path / "size6"),
        "--transfer",
        str(tmp_path / "size8"),
        "--json",
        *common,
    )
    assert code == 0, err
    report = json.loads(out)
    by = {r["scorer"]: r for r in report["scorers"]}
    space = FeatureSpace(["x", "y", "t"])
    bits = [space.mask(m).bitstring for m in masks]
    truths = {}
    for size in (6, 8):
        name = f"trained[dqn, size{size}]"
        assert by[name]["episodes"] == 0
        truths[size] = {
            b: np.mean(
                [
                    pd.read_csv(tmp_path / f"size{size}" / f"dqn-{b}" / s / "log.csv")[
                        "return"
                    ]
                    .iloc[3:6]
                    .mean()
                    for s in ("seed-0", "seed-1")
                ]
            )
            for b in bits
        }
        assert report["scores"][name] == pytest.approx(truths[size])
    ranks = np.mean([rankdata([truths[s][b] for b in bits]) for s in (6, 8)], axis=0)
    assert report["scores"]["trained[dqn, size6+size8]"] == pytest.approx(
        dict(zip(bits, ranks, strict=True))
    )


def test_transfer_from_a_study_of_other_groups_is_one_line(capsys, tmp_path):
    code, _, err = run(
        capsys,
        "train",
        "paddle",
        "--mask",
        "all",
        "--episodes",
        "1",
        "--run-dir",
        str(tmp_path / "paddle" / "dqn-11111"),
        "-q",
    )
    assert code == 0, err
    for folder, message in [
        (tmp_path / "paddle", "observes paddle_x+ball_x"),
        (tmp_path / "missing", "no such study folder"),
        (tmp_path / "here", "is this study's own folder"),
    ]:
        (tmp_path / "here").mkdir(exist_ok=True)
        code, out, err = run(
            capsys,
            "validate",
            "gridworld",
            "--episodes",
            "6",
            "--last",
            "3",
            "--run-dir",
            str(tmp_path / "here"),
            "--transfer",
            str(folder),
            "--no-store",
            "-q",
        )
        assert code == 2 and out == "" and err.count("\n") == 1, err
        assert message in err, err
    assert not any((tmp_path / "here").iterdir())  # nothing trained


@pytest.mark.slow
def test_prepare_runs_the_scorers_without_the_truth_and_the_judgment_replays_them(
    capsys, tmp_path
):
    study, db = tmp_path / "study", str(tmp_path / "store.sqlite")
    common = [
        "validate",
        "gridworld",
        "--episodes",
        "12",
        "--seeds",
        "2",
        "--last",
        "4",
        "--run-dir",
        str(study),
        "--policies",
        "100",
        "--rollouts",
        "2",
        "--relevance-episodes",
        "5",
        "--oneshot",
        "20:2",
        "--db",
        db,
        "-q",
    ]
    # A truth that cannot be read: judging fails on it, preparing never opens it.
    planted = study / "dqn-111" / "seed-0" / "log.csv"
    planted.parent.mkdir(parents=True)
    planted.write_text("this is not a training log\n")
    code, _, err = run(capsys, *common, "--no-train", "--executor", "serial")
    assert code == 2 and "dqn-111" in err, err
    code, out, err = run(capsys, *common, "--prepare", "--json")
    assert code == 0, err
    report = json.loads(out)
    assert report["truth_read"] is False
    prepared = report["prepared"]
    tail = [name for name in prepared if name.startswith("tail[")]
    assert len(tail) == 1 and prepared[tail[0]] == 8 * 100 * 2
    assert prepared["relevance"] == 5
    assert prepared["oneshot[dqn, E=20, k=2]"] == 20 + 8 * 2
    assert [p.name for p in study.iterdir()] != []
    assert not [p for p in study.glob("dqn-*") if p.name != "dqn-111"]  # no training
    shutil.rmtree(planted.parent.parent)
    # (settings.json is written again, the same; the scores are not made again)
    made = [*study.glob("relevance-*.json"), *study.rglob("oneshot/**/scores-*.json")]
    assert len(made) == 2
    kept = {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in made}
    # The judgment trains the truth, and replays the rollouts (stored: none is run)
    # and the one training (its files untouched).
    code, out, err = run(capsys, *common, "--executor", "stored", "--json")
    assert code == 0, err
    names = {r["scorer"] for r in json.loads(out)["scorers"]}
    assert {"relevance", tail[0], "oneshot[dqn, E=20, k=2]"} <= names
    assert {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in kept} == kept


def test_prepare_with_an_output_to_judge_is_one_line(capsys, tmp_path):
    code, out, err = run(
        capsys,
        "validate",
        "gridworld",
        "--prepare",
        "--csv",
        str(tmp_path / "t.csv"),
        "--run-dir",
        str(tmp_path / "s"),
        "--no-store",
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "--prepare judges nothing" in err and not (tmp_path / "s").exists()


def test_validate_refuses_foreign_runs_before_it_trains_or_makes_a_store(
    capsys, tmp_path
):
    # It used to train every other mask first (hours on a traffic map), and a
    # --transfer folder of another problem left a new store behind.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study

    problem = make_problem("gridworld")
    train_study(
        problem,
        StudyRuns(
            [problem.space.mask("none")],
            ["dqn"],
            tmp_path / "study",
            seeds=(0,),
            episodes=3,
            problem_name="gridworld",
        ),
    )
    db = tmp_path / "v.sqlite"
    common = [
        "validate",
        "gridworld",
        "--seeds",
        "1",
        "--last",
        "1",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--relevance-episodes",
        "0",
        "--executor",
        "serial",
        "--db",
        str(db),
        "-q",
    ]
    code, _, err = run(
        capsys, *common, "--run-dir", str(tmp_path / "study"), "--episodes", "2"
    )
    assert code == 2 and "(episodes is 3, not 2)" in err, err
    assert [p.name for p in (tmp_path / "study").glob("dqn-*")] == ["dqn-000"]
    assert not db.exists()
    fake = tmp_path / "fake" / "dqn-11"
    fake.mkdir(parents=True)
    (fake / "settings.json").write_text('{"config": {"groups": {"a": [0], "b": [1]}}}')
    code, _, err = run(
        capsys,
        *common,
        "--run-dir",
        str(tmp_path / "other"),
        "--no-train",
        "--transfer",
        str(tmp_path / "fake"),
    )
    assert code == 2 and "observes a+b, not x+y+t" in err, err
    assert not db.exists()


@pytest.mark.slow
def test_family_none_judges_without_any_random_policy_scorer(capsys, tmp_path):
    from tscobs.cli import main

    study = [
        "validate",
        "gridworld",
        "--masks",
        "x",
        "--masks",
        "y",
        "--masks",
        "x+y",
        "--masks",
        "t",
        "--episodes",
        "3",
        "--last",
        "2",
        "--run-dir",
        str(tmp_path / "s"),
        "--relevance-episodes",
        "5",
        "--no-store",
    ]
    assert main([*study, "--family", "none", "--json", "-q"]) == 0
    scorers = {row["scorer"] for row in json.loads(capsys.readouterr().out)["scorers"]}
    assert scorers == {"relevance", "groups (fewer first)", "groups (more first)"}
    code = main(
        [
            *study,
            "--no-train",
            "--family",
            "none",
            "--family",
            "policy=softmax,temperature=5",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "cannot be combined" in err and err.count("\n") == 1
