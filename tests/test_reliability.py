"""Bad input is refused in one line, before anything is opened or written."""

import hashlib
import time

import pytest

from tscobs.cli import main
from tscobs.store import Store


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_an_output_that_names_the_store_is_refused(capsys, tmp_path):
    db = tmp_path / "s.db"
    code, _, _ = run(
        capsys,
        "search",
        "gridworld",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "-q",
        "--db",
        str(db),
    )
    assert code == 0
    before = _digest(db)
    with Store(db) as store:
        stored = store.count()
    for flag in ("--csv", "--paths-csv"):
        code, out, err = run(
            capsys,
            "search",
            "gridworld",
            "--policies",
            "40",
            "--rollouts",
            "1",
            "-q",
            "--db",
            str(db),
            flag,
            str(db),
        )
        assert code == 2 and out == "" and err.count("\n") == 1
        assert f"{flag} '{db}' is the result store" in err
    assert _digest(db) == before
    with Store(db) as store:
        assert store.count() == stored > 0


def test_two_outputs_with_one_path_are_refused(capsys, tmp_path):
    target = tmp_path / "p.csv"
    code, _, err = run(
        capsys,
        "search",
        "gridworld",
        "--no-store",
        "--csv",
        str(target),
        "--paths-csv",
        str(target),
    )
    assert code == 2 and "--csv and --paths-csv both name" in err
    code, _, err = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--no-store",
        "--csv",
        str(tmp_path / "f.png"),
        "--plot",
        str(tmp_path / "f.png"),
    )
    assert code == 2 and "both name" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["evaluate", "gridworld", "-m", "x+x"], "group 'x' is listed twice"),
        (
            ["search", "gridworld", "--alpha", "nan"],
            "'--alpha': nan is not a finite number",
        ),
        (
            ["search", "gridworld", "--tail", "nan"],
            "'--tail': nan is not a finite number",
        ),
        (
            ["evaluate", "gridworld", "-m", "x", "--policies", "1000000000"],
            "1,000,000,000 policies x 10 rollouts need about",
        ),
        (
            ["evaluate", "ingolstadt7", "-m", "all", "--controlled", ","],
            "controlled=',' has an empty signal id",
        ),
    ],
)
def test_refused_before_any_store_is_made(capsys, tmp_path, args, message):
    code, out, err = run(capsys, *args, "--db", str(tmp_path / "new.db"))
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_an_unknown_signal_is_reported_before_sumo_starts(capsys):
    started = time.monotonic()
    code, _, err = run(
        capsys,
        "evaluate",
        "ingolstadt21",
        "-m",
        "all",
        "--controlled",
        "nosuch",
        "--no-store",
    )
    assert code == 2 and "unknown signal 'nosuch' on ingolstadt21; valid: 18632" in err
    assert time.monotonic() - started < 5  # SUMO takes about 15 s to load the map


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"problem: gridworld\nseed: 1.5\n", "'seed' in"),
        (b"problem: gridworld\npolicies: many\n", "must be a whole number"),
        (b"\x7fELF\x02\x01\x01\x00\xd0\xff\xfe binary", "is not a text (YAML) file"),
        # a path setting that YAML reads as a number, a boolean or a list: a
        # traceback from deep inside before
        (b"problem: gridworld\ndb: 5\n", "'db' in"),
        (b"problem: gridworld\ndb: true\n", "must be a path, got True"),
        (b"problem: gridworld\ncosts: [a]\n", "'costs' in"),
        (b"problem: [gridworld]\n", "must be a name"),
    ],
)
def test_a_bad_config_file_is_one_line(capsys, tmp_path, content, message):
    config = tmp_path / "c.yaml"
    config.write_bytes(content)
    code, out, err = run(capsys, "search", "--config", str(config), "--no-store")
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err


def test_a_failed_output_names_the_users_path(capsys, tmp_path):
    code, _, err = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "-q",
        "--no-store",
        "--csv",
        "/proc/tscobs-out.csv",
    )
    assert code == 2 and "cannot write '/proc/tscobs-out.csv'" in err
    assert ".tscobs-out.csv." not in err  # not the temporary file's name


def test_curves_on_an_empty_log_and_into_a_run(capsys, tmp_path):
    code, _, _ = run(
        capsys,
        "train",
        "gridworld",
        "--mask",
        "x+y",
        "--episodes",
        "2",
        "--run-dir",
        str(tmp_path / "run"),
        "-q",
    )
    assert code == 0
    log = tmp_path / "run" / "seed-0" / "log.csv"
    code, _, err = run(capsys, "curves", str(tmp_path / "run"), "--csv", str(log))
    assert code == 2 and "is inside the run directory" in err
    whole = log.read_text()
    log.write_text(whole.splitlines()[0] + "\n")  # a header only
    code, _, err = run(capsys, "curves", str(tmp_path / "run"))
    assert code == 2 and err.count("\n") == 1 and "holds no finished episode" in err
    log.write_text(whole)
    settings = tmp_path / "run" / "settings.json"
    for damaged in ("not json", "[1, 2]"):  # a traceback before, for both
        settings.write_text(damaged)
        code, _, err = run(capsys, "curves", str(tmp_path / "run"))
        assert code == 2 and err.count("\n") == 1, err
        assert "is not a tscobs run's settings file" in err, err


def test_an_unreachable_ray_address_is_one_line_in_bounded_time(capsys, tmp_path):
    pytest.importorskip("ray")
    started = time.monotonic()
    code, out, err = run(
        capsys,
        "evaluate",
        "gridworld",
        "-m",
        "x",
        "--policies",
        "20",
        "--executor",
        "ray",
        "--address",
        "127.0.0.1:1",
        "--db",
        str(tmp_path / "s.db"),
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "cannot reach a Ray cluster at 127.0.0.1:1" in err
    assert time.monotonic() - started < 15
    assert list(tmp_path.iterdir()) == []  # no store made


def test_a_store_path_under_a_regular_file_is_one_line(capsys, tmp_path):
    (tmp_path / "f").write_text("not a folder")
    code, out, err = run(
        capsys,
        "evaluate",
        "gridworld",
        "-m",
        "x",
        "--policies",
        "20",
        "--db",
        str(tmp_path / "f" / "s.db"),
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "cannot be opened" in err and "Traceback" not in err
