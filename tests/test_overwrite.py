"""No output overwrites an input, and reading changes nothing (issue 30).

Each case exited 0 and destroyed its input before the one rule
(tscobs.outputs.refuse_overwrite) was applied to every command.
"""

import sqlite3

import pytest

from tscobs.cli import main
from tscobs.store import Store


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def snapshot(*paths):
    return {p: p.read_bytes() if p.is_file() else None for p in paths}


@pytest.fixture
def store(tmp_path, capsys):
    path = tmp_path / "grid.db"
    code = main(
        [
            "evaluate",
            "gridworld",
            "--mask",
            "x",
            "--policies",
            "40",
            "--rollouts",
            "1",
            "--db",
            str(path),
            "-q",
        ]
    )
    assert code == 0
    capsys.readouterr()
    return path


def one_line(code, out, err, *words):
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


def test_export_never_writes_over_its_store(capsys, tmp_path, store):
    target = tmp_path / "rollouts.csv"
    store.rename(target)
    before = snapshot(target)
    one_line(
        *run(capsys, "export", "--db", str(target), "--out", str(tmp_path)),
        "which this command reads",
    )
    assert snapshot(target) == before


def test_report_never_writes_over_a_log_or_its_costs(capsys, tmp_path, store):
    log = tmp_path / "run1" / "seed-0" / "log.csv"
    log.parent.mkdir(parents=True)
    log.write_text("episode,return\n1,0.0\n")
    costs = tmp_path / "k.yaml"
    costs.write_text("sensors: {}\n")
    before = snapshot(log, costs)
    runs = str(tmp_path / "run1")
    one_line(
        *run(capsys, "report", "--db", str(store), "--runs", runs, "--out", str(log)),
        "lies inside",
    )
    one_line(
        *run(
            capsys,
            "report",
            "--db",
            str(store),
            "--costs",
            str(costs),
            "--out",
            str(costs),
        ),
        "--costs",
    )
    assert snapshot(log, costs) == before


def test_validate_never_writes_into_its_study(capsys, tmp_path):
    log = tmp_path / "study" / "dqn-100" / "seed-0" / "log.csv"
    log.parent.mkdir(parents=True)
    log.write_text("x")
    for flag in ("--csv", "--plot"):
        out = log if flag == "--csv" else log.with_suffix(".png")
        one_line(
            *run(
                capsys,
                "validate",
                "gridworld",
                "--no-train",
                "--no-store",
                "--run-dir",
                str(tmp_path / "study"),
                flag,
                str(out),
            ),
            "lies inside",
        )
    assert log.read_text() == "x" and not log.with_suffix(".png").exists()


def test_a_halving_csv_never_lands_in_its_run_directory(capsys, tmp_path):
    settings = tmp_path / "halv" / "dqn-110" / "settings.json"
    settings.parent.mkdir(parents=True)
    settings.write_text("{}")
    one_line(
        *run(
            capsys,
            "search",
            "gridworld",
            "--scorer",
            "train",
            "--algo",
            "dqn",
            "--run-dir",
            str(tmp_path / "halv"),
            "--csv",
            str(settings),
        ),
        "lies inside",
    )
    assert settings.read_text() == "{}"


def test_a_symlink_or_hard_link_to_the_store_is_the_store(capsys, tmp_path, store):
    before = snapshot(store)
    (tmp_path / "link.csv").symlink_to(store)
    (tmp_path / "hard").mkdir()
    (tmp_path / "hard" / "rollouts.csv").hardlink_to(store)
    for out in (tmp_path / "link.csv", tmp_path / "hard" / "rollouts.csv"):
        one_line(
            *run(
                capsys,
                "evaluate",
                "gridworld",
                "--mask",
                "x",
                "--policies",
                "40",
                "--rollouts",
                "1",
                "--db",
                str(store),
                "--csv",
                str(out),
                "-q",
            ),
            "result store",
        )
    one_line(
        *run(capsys, "export", "--db", str(store), "--out", str(tmp_path / "hard")),
        "which this command reads",
    )
    assert snapshot(store) == before


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--name", "../../../escape"], ["plain file stem"]),
        (["--demand", "nan"], ["finite"]),
    ],
)
def test_generate_refuses_bad_names_and_numbers_before_writing(
    capsys, tmp_path, extra, words
):
    out = tmp_path / "a" / "b" / "out"
    one_line(*run(capsys, "networks", "generate", "grid", str(out), *extra), *words)
    assert not any(tmp_path.rglob("*.xml")) and not out.exists()


def test_replaying_a_missing_store_creates_nothing(capsys, tmp_path):
    path = tmp_path / "none.sqlite"
    for command in (
        ["evaluate", "gridworld", "--mask", "x", "--policies", "40"],
        ["power", "gridworld", "x", "none", "--policies", "40"],
    ):
        code, out, err = run(
            capsys, *command, "--executor", "stored", "--db", str(path), "-q"
        )
        one_line(code, out, err, "no result store")
        assert not path.exists()


def test_reading_a_store_leaves_the_file_as_it_was(capsys, tmp_path, store):
    empty = tmp_path / "empty.sqlite"
    empty.write_bytes(b"")
    one_line(
        *run(capsys, "export", "--db", str(empty), "--out", str(tmp_path)), "empty file"
    )
    assert empty.read_bytes() == b""
    # A store in rollback-journal mode stays in it after export and a replay.
    with sqlite3.connect(store) as db:
        db.execute("PRAGMA journal_mode=DELETE")
    before = snapshot(store)
    out = tmp_path / "out"
    out.mkdir()
    assert main(["export", "--db", str(store), "--out", str(out)]) == 0
    assert (
        main(
            [
                "evaluate",
                "gridworld",
                "--mask",
                "x",
                "--policies",
                "40",
                "--rollouts",
                "1",
                "--db",
                str(store),
                "--executor",
                "stored",
                "-q",
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert snapshot(store) == before
    with Store(store, readonly=True) as s:
        assert len(s.tables()["rollouts"]) == 40


@pytest.mark.parametrize(
    "args",
    [
        ["search", "gridworld", "--scorer", "train", "--algo", "dqn", "--eta", "inf"],
        ["power", "gridworld", "x", "none", "--power", "nan"],
        ["power", "gridworld", "x", "none", "--effect", "nan"],
        ["train", "gridworld", "--mask", "x", "--checkpoint-seconds", "nan"],
        ["search", "gridworld", "--objective", "cheapest", "--margin", "inf"],
        ["networks", "generate", "grid", "OUT", "--length", "inf"],
    ],
)
def test_a_float_option_refuses_nan_and_infinity_before_any_work(
    capsys, tmp_path, args
):
    args = [str(tmp_path / "out") if a == "OUT" else a for a in args]
    one_line(*run(capsys, *args), "not a finite number")
    assert not any(tmp_path.iterdir())


def test_a_huge_eta_is_one_rung_not_an_overflow():
    from tscobs.train.halving import rung_episodes

    assert rung_episodes(2, 4, 1e308) == [2, 4]


@pytest.mark.parametrize("content", [b"", b"\x00\xff\xfe binary", b"a,b\n1,2\n"])
def test_validate_on_a_broken_log_is_one_line(capsys, tmp_path, content):
    # A real run of this study (validate reads a log only from a folder whose
    # settings.json is this study's), then its log broken.
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study

    problem = make_problem("gridworld")
    train_study(
        problem,
        StudyRuns(
            [problem.space.mask("x+y")],
            ["dqn"],
            tmp_path / "study",
            seeds=(0,),
            episodes=5,
            problem_name="gridworld",
        ),
    )
    log = tmp_path / "study" / "dqn-110" / "seed-0" / "log.csv"
    log.write_bytes(content)
    one_line(
        *run(
            capsys,
            "validate",
            "gridworld",
            "--no-train",
            "--no-store",
            "--run-dir",
            str(tmp_path / "study"),
            "--episodes",
            "5",
            "--last",
            "2",
            "--relevance-episodes",
            "0",
            "--policies",
            "40",
            "--rollouts",
            "1",
        ),
        "not a training log",
    )
    assert log.read_bytes() == content


def test_validate_stored_fails_before_any_training(capsys, tmp_path):
    db = tmp_path / "s.sqlite"
    Store(db).close()
    one_line(
        *run(
            capsys,
            "validate",
            "gridworld",
            "--executor",
            "stored",
            "--db",
            str(db),
            "--run-dir",
            str(tmp_path / "study"),
            "--episodes",
            "5",
            "--last",
            "2",
            "--relevance-episodes",
            "0",
            "--policies",
            "40",
            "--rollouts",
            "1",
        ),
        "does not hold",
    )
    assert not (tmp_path / "study").exists() or not any(
        (tmp_path / "study").rglob("log.csv")
    )


def test_report_on_damaged_inputs_is_one_line(capsys, tmp_path, store):
    code, _, err = run(
        capsys,
        "search",
        "gridworld",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--db",
        str(store),
        "-q",
    )
    assert code == 0, err
    binary = tmp_path / "costs.yaml"
    binary.write_bytes(b"\x00\xff\xfe\x01")
    one_line(
        *run(
            capsys,
            "report",
            "--db",
            str(store),
            "--costs",
            str(binary),
            "--out",
            str(tmp_path / "r.html"),
        ),
        "cannot be read",
    )
    with sqlite3.connect(store) as db:
        db.execute("UPDATE searches SET settings = '{not json'")
    one_line(
        *run(capsys, "report", "--db", str(store), "--out", str(tmp_path / "r.html")),
        "not valid JSON",
    )
    assert not (tmp_path / "r.html").exists()


@pytest.mark.parametrize(
    "column, value",
    [("settings", "[1, 2]"), ("result", "7"), ("settings", '{"seed": "one"}')],
)
def test_a_search_record_of_the_wrong_json_type_is_one_line(
    capsys, tmp_path, store, column, value
):
    # Valid JSON of the wrong type gave an AttributeError traceback (issue 44, 2).
    code, _, err = run(
        capsys,
        "search",
        "gridworld",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--db",
        str(store),
        "-q",
    )
    assert code == 0, err
    with sqlite3.connect(store) as db:
        db.execute(f"UPDATE searches SET {column} = ?", (value,))
    before = store.read_bytes()
    one_line(
        *run(capsys, "report", "--db", str(store), "--out", str(tmp_path / "r.html")),
        "is damaged",
    )
    assert not (tmp_path / "r.html").exists()
    assert store.read_bytes() == before


def test_a_stored_return_that_is_not_a_number_is_one_line(capsys, store):
    with sqlite3.connect(store) as db:
        db.execute("UPDATE rollouts SET return = 'lots' WHERE policy = 3")
    one_line(
        *run(
            capsys,
            "evaluate",
            "gridworld",
            "--mask",
            "x",
            "--policies",
            "40",
            "--rollouts",
            "1",
            "--db",
            str(store),
            "--executor",
            "stored",
            "-q",
        ),
        "not a number",
    )


def test_report_refuses_a_store_that_every_other_command_refuses(
    capsys, tmp_path, store
):
    code, _, err = run(
        capsys,
        "search",
        "gridworld",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--db",
        str(store),
        "-q",
    )
    assert code == 0, err
    with sqlite3.connect(store) as db:
        db.execute("UPDATE meta SET value = '99' WHERE key = 'schema'")
    one_line(
        *run(capsys, "report", "--db", str(store), "--out", str(tmp_path / "r.html")),
        "newer tscobs",
    )
    one_line(
        *run(capsys, "export", "--db", str(store), "--out", str(tmp_path)),
        "newer tscobs",
    )


def _small_files(limit):
    import resource
    import signal

    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write fails instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


@pytest.mark.parametrize(
    "command", [pytest.param("train", marks=pytest.mark.slow), "export"]
)
def test_a_full_disk_is_one_line(tmp_path, store, command):
    import subprocess
    import sys

    args = {
        "train": [
            "train",
            "gridworld",
            "--mask",
            "x",
            "--episodes",
            "5",
            "--run-dir",
            str(tmp_path / "run"),
            "-q",
        ],
        "export": ["export", "--db", str(store), "--out", str(tmp_path)],
    }[command]
    done = subprocess.run(
        [sys.executable, "-m", "tscobs", *args],
        capture_output=True,
        text=True,
        preexec_fn=_small_files(2_000),
        timeout=300,
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert "disk full" in done.stderr


def test_compare_and_evaluate_never_write_over_their_config(capsys, tmp_path):
    # They checked their outputs against the store only; search, validate and train
    # counted --config as an input.
    config = tmp_path / "c.yaml"
    config.write_text("policies: 40\nrollouts: 1\n")
    before = snapshot(config)
    for command in (
        ["compare", "gridworld", "x+y", "x"],
        ["evaluate", "gridworld", "--mask", "x"],
    ):
        one_line(
            *run(
                capsys,
                *command,
                "--config",
                str(config),
                "--no-store",
                "--executor",
                "serial",
                "-q",
                "--csv",
                str(config),
            ),
            "is --config",
        )
    assert snapshot(config) == before


def test_no_output_overwrites_your_own_networks_files(capsys, tmp_path):
    # A generated (or your own) scenario's files lie where an output may well be
    # pointed; evaluating it with --csv on its network exited 0 and replaced it.
    net = tmp_path / "net1"
    assert main(["networks", "generate", "single", str(net), "--end", "60"]) == 0
    capsys.readouterr()
    files = sorted(net.glob("*.xml"))
    before = snapshot(*files)
    for path, words in (
        (net / "single.net.xml", "is the network "),
        (net / "single.rou.xml", "is the network's demand"),
    ):
        one_line(
            *run(
                capsys,
                "evaluate",
                str(net),
                "-m",
                "all",
                "--policies",
                "4",
                "--rollouts",
                "1",
                "--no-store",
                "--executor",
                "serial",
                "-q",
                "-o",
                "end_time=60",
                "--csv",
                str(path),
            ),
            *words,
        )
    assert snapshot(*files) == before
