"""tscobs train and tscobs curves."""

import json

import pandas as pd
import pytest

from tscobs.cli import main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_train_writes_a_run_directory_and_resumes_it(capsys, tmp_path):
    folder = tmp_path / "run"
    args = ["train", "gridworld", "--mask", "x+y", "--episodes", "6", "--seeds", "2"]
    args += ["--workers", "1", "--run-dir", str(folder)]
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    report = json.loads(out)
    assert report["seeds"] == [0, 1] and report["mask"]["bits"] == "110"
    assert "seed 1: episode 6/6" in err  # progress, one line per episode
    first = pd.read_csv(folder / "seed-0" / "log.csv")
    assert list(first["episode"]) == [1, 2, 3, 4, 5, 6]
    settings = json.loads((folder / "settings.json").read_text())
    assert settings["algo"] == "dqn" and settings["settings"]["lr"] == 1e-3
    # Running it again finds everything done: no episode runs, the numbers stay.
    code, out, err = run(capsys, *args, "--quiet")
    assert code == 0 and err == ""
    assert "return" in out and str(folder) in out
    again = pd.read_csv(folder / "seed-0" / "log.csv")
    pd.testing.assert_frame_equal(first, again)


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["process", "ray"])
def test_train_on_other_executors_gives_the_serial_numbers(capsys, tmp_path, executor):
    if executor == "ray":
        pytest.importorskip("ray")
    args = ["train", "gridworld", "--mask", "x+y", "--episodes", "4", "--seeds", "2"]
    code, _, err = run(
        capsys, *args, "--executor", "serial", "--run-dir", str(tmp_path / "here"), "-q"
    )
    assert code == 0, err
    code, _, err = run(
        capsys,
        *args,
        "--executor",
        executor,
        "--workers",
        "2",
        "--run-dir",
        str(tmp_path / executor),
        "-q",
    )
    assert code == 0, err
    for seed in (0, 1):
        here = pd.read_csv(tmp_path / "here" / f"seed-{seed}" / "log.csv")
        there = pd.read_csv(tmp_path / executor / f"seed-{seed}" / "log.csv")
        cols = [c for c in here.columns if c != "seconds"]
        pd.testing.assert_frame_equal(here[cols], there[cols])


def test_curves_table_plot_and_csv(capsys, tmp_path):
    for mask in ("x+y", "t"):
        code, _, err = run(
            capsys,
            "train",
            "gridworld",
            "-m",
            mask,
            "--episodes",
            "4",
            "--seeds",
            "2",
            "--workers",
            "1",
            "--run-dir",
            str(tmp_path / mask),
            "-q",
        )
        assert code == 0, err
    png, csv = tmp_path / "curves.png", tmp_path / "curves.csv"
    code, out, err = run(
        capsys,
        "curves",
        str(tmp_path / "x+y"),
        str(tmp_path / "t"),
        "--last",
        "2",
        "--plot",
        str(png),
        "--csv",
        str(csv),
    )
    assert code == 0, err
    assert "x+y (dqn)" in out and "t (dqn)" in out and "last 2" in out
    assert png.stat().st_size > 1000
    frame = pd.read_csv(csv)
    assert set(frame["run"]) == {"x+y (dqn)", "t (dqn)"} and len(frame) == 16
    code, out, _ = run(capsys, "curves", str(tmp_path / "t"), "--json")
    report = json.loads(out)["runs"]["t (dqn)"]
    expected = frame[(frame["run"] == "t (dqn)") & (frame["episode"] == 1)]["return"]
    assert report["seeds"] == 2 and report["first_episode"] == expected.mean()
    t_runs = frame[frame["run"] == "t (dqn)"]
    best = t_runs.groupby("seed")["return"].max().mean()  # greater return is better
    assert report["best"] == pytest.approx(best)


BAD = [
    (["train", "gridworld", "-m", "x+z"], "unknown feature group 'z'"),
    (["train", "gridworld", "-m", "x", "--address", "h:1"], "--address needs --exec"),
    (["train", "gridworld", "-m", "x", "--algo", "a2c"], "'--algo'"),
    (["train", "gridworld", "-m", "x", "--set", "lr"], "'lr' is not KEY=VALUE"),
    (
        ["train", "gridworld", "-m", "x", "--set", "gamma=2"],
        "invalid DQN setting gamma",
    ),
    (["train", "gridworld", "-m", "x", "--set", "eps=1"], "dqn has no setting 'eps'"),
    (["train", "gridworld", "-m", "x", "--reward", "wait"], "--reward is for traffic"),
    (["train", "gridworld", "-m", "x", "--episodes", "0"], "'--episodes': 0 is not"),
    (["curves", "/nonexistent/run"], "holds no tscobs training run"),
]


@pytest.mark.parametrize(("args", "message"), BAD)
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, args, message):
    target = tmp_path / "never"
    extra = ["--run-dir", str(target)] if args[0] == "train" else []
    code, out, err = run(capsys, *args, *extra)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and message in err, err
    assert not target.exists()  # nothing half-written


def test_a_run_directory_of_another_study_is_refused(capsys, tmp_path):
    base = ["train", "gridworld", "--episodes", "2", "--run-dir", str(tmp_path), "-q"]
    assert run(capsys, *base, "-m", "x")[0] == 0
    code, _, err = run(capsys, *base, "-m", "y")
    assert code == 2 and "holds another training study (mask is 'x', not 'y')" in err


@pytest.mark.parametrize(("flag", "item"), [("--set", "lr"), ("-o", "size")])
def test_a_malformed_key_value_names_its_flag(capsys, tmp_path, flag, item):
    target = tmp_path / "never"
    args = ["train", "gridworld", "-m", "x", flag, item, "--run-dir", str(target)]
    code, _, err = run(capsys, *args)
    assert code == 2 and f"'{flag}'" in err and f"{item!r} is not KEY=VALUE" in err
    assert not target.exists()
