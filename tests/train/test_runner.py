"""Run directories: logs, checkpoints, exact resume, seeds in parallel processes."""

import dataclasses
import json
import os
import stat

import pandas as pd
import pytest

from tscobs.errors import TscobsError
from tscobs.problems.registry import make_problem
from tscobs.train import (
    Execution,
    Learner,
    TrainRun,
    TrainStudy,
    load_logs,
    make_settings,
    run_seeds,
    train,
)

PPO_SMALL = {"update_every": "32", "minibatch": "8", "lr": "3e-3"}


@pytest.fixture(scope="module")
def grid():
    return make_problem("gridworld")


class StopError(Exception):
    pass


def _stop_after(n):
    def progress(row):
        if row["episode"] == n:
            raise StopError

    return progress


def _run(algo="dqn", episodes=2, seed=0, **kwargs):
    return TrainRun(Learner(algo), episodes, seed, **kwargs)


def _study(episodes, seeds=(0,), workers=1):
    return TrainStudy(
        Learner("dqn"), episodes, seeds, execution=Execution(workers=workers)
    )


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["dqn", "ppo"])
def test_an_interrupted_run_resumes_to_the_same_numbers(grid, tmp_path, algo):
    settings = make_settings(algo, PPO_SMALL if algo == "ppo" else {})
    run = TrainRun(Learner(algo, settings), episodes=30, seed=1)
    whole = train(grid, "x+y", run)
    folder = tmp_path / "run"
    with pytest.raises(StopError):
        stopped = dataclasses.replace(run, checkpoint_seconds=0)
        train(grid, "x+y", stopped, folder, progress=_stop_after(13))
    assert len(pd.read_csv(folder / "log.csv")) == 13
    assert not (folder / "model.pt").exists()
    episodes = []
    resumed = train(
        grid, "x+y", run, folder, progress=lambda row: episodes.append(row["episode"])
    )
    assert episodes == list(range(14, 31))  # only the missing episodes ran
    cols = [c for c in whole.columns if c != "seconds"]
    pd.testing.assert_frame_equal(resumed[cols], whole[cols])
    pd.testing.assert_frame_equal(
        pd.read_csv(folder / "log.csv")[cols], whole[cols], check_dtype=False
    )
    assert (folder / "model.pt").is_file()


def test_a_run_stopped_before_its_first_checkpoint_interval_resumes(grid, tmp_path):
    # The log is written every episode; a run killed before the checkpoint interval
    # is first up used to leave a log with no checkpoint, which no rerun could
    # resume (seen when a study's process was stopped with SIGTERM).
    whole = train(grid, "x+y", _run(episodes=12, seed=2))
    folder = tmp_path / "run"
    with pytest.raises(StopError):
        stopped = _run(episodes=12, seed=2, checkpoint_seconds=1e9)
        train(grid, "x+y", stopped, folder, progress=_stop_after(5))
    assert len(pd.read_csv(folder / "log.csv")) == 5
    assert (folder / "checkpoint.pt").is_file()
    resumed = train(grid, "x+y", _run(episodes=12, seed=2), folder)
    cols = [c for c in whole.columns if c != "seconds"]
    pd.testing.assert_frame_equal(resumed[cols], whole[cols])


def test_a_checkpoint_of_another_run_is_refused(grid, tmp_path):
    train(grid, "x+y", _run(), tmp_path)
    with pytest.raises(TscobsError, match="holds a run with other settings"):
        train(grid, "x", _run(), tmp_path)


@pytest.mark.slow
def test_seeds_in_worker_processes_match_seeds_run_here(grid, tmp_path):
    here = run_seeds(grid, "x+y", _study(8, [0, 1]), tmp_path / "a")
    rows: list[tuple[int, int]] = []
    there = run_seeds(
        grid,
        "x+y",
        _study(8, [0, 1], workers=2),
        tmp_path / "b",
        progress=lambda seed, row: rows.append((seed, int(row["episode"]))),
    )
    # Each episode's row comes back from its worker, once.
    assert sorted(rows) == [(s, e) for s in (0, 1) for e in range(1, 9)]
    for seed in (0, 1):
        cols = [c for c in here[seed].columns if c != "seconds"]
        pd.testing.assert_frame_equal(here[seed][cols], there[seed][cols])
    logs = load_logs(tmp_path / "b")
    assert sorted(logs["seed"].unique()) == [0, 1] and len(logs) == 16
    settings = json.loads((tmp_path / "b" / "settings.json").read_text())
    assert settings["mask"] == "x+y" and settings["seeds"] == [0, 1]
    assert settings["settings"]["target_update"] == 500


def test_a_run_directory_keeps_one_study(grid, tmp_path):
    run_seeds(grid, "x+y", _study(2, [0]), tmp_path / "r")
    # More seeds of the same study are welcome.
    run_seeds(grid, "x+y", _study(2, [1]), tmp_path / "r")
    assert json.loads((tmp_path / "r" / "settings.json").read_text())["seeds"] == [0, 1]
    with pytest.raises(TscobsError, match="holds another training study \\(episodes"):
        run_seeds(grid, "x+y", _study(3, [0]), tmp_path / "r")
    with pytest.raises(TscobsError, match="holds another training study \\(mask"):
        run_seeds(grid, "x", _study(2, [0]), tmp_path / "r")
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(TscobsError, match="is not empty and holds no tscobs"):
        run_seeds(grid, "x+y", _study(2), tmp_path / "other")


def test_load_logs_refuses_a_folder_without_a_run(tmp_path):
    with pytest.raises(TscobsError, match="holds no tscobs training run"):
        load_logs(tmp_path)


def test_run_files_are_whole_with_umask_modes_and_no_temporaries(grid, tmp_path):
    folder = tmp_path / "run"
    old = os.umask(0o027)
    try:
        train(grid, "x", _run(episodes=3, checkpoint_seconds=0), folder)
    finally:
        os.umask(old)
    names = sorted(p.name for p in folder.iterdir())
    assert names == ["checkpoint.pt", "log.csv", "model.pt"]  # no temporaries left
    for name in names:
        assert stat.S_IMODE((folder / name).stat().st_mode) == 0o640, name


def test_a_committed_log_without_checkpoint_is_kept(grid, tmp_path):
    # Committed studies hold logs but no checkpoints: a finished seed is not trained
    # again, and a part-way one is refused rather than overwritten.
    folder = tmp_path / "run"
    first = run_seeds(grid, "x+y", _study(4, [0, 1]), folder)
    for seed in (0, 1):
        (folder / f"seed-{seed}" / "checkpoint.pt").unlink()
    log0 = (folder / "seed-0" / "log.csv").read_bytes()
    pd.read_csv(folder / "seed-1" / "log.csv").head(2).to_csv(
        folder / "seed-1" / "log.csv", index=False
    )
    episodes = []
    again = train(
        grid,
        "x+y",
        _run(episodes=4),
        folder / "seed-0",
        progress=lambda row: episodes.append(row["episode"]),
    )
    assert episodes == []
    assert (folder / "seed-0" / "log.csv").read_bytes() == log0
    assert list(again["return"]) == list(first[0]["return"])
    with pytest.raises(TscobsError, match="holds 2 of 4 episodes and no checkpoint"):
        run_seeds(grid, "x+y", _study(4, [1]), folder)
    assert len(pd.read_csv(folder / "seed-1" / "log.csv")) == 2


@pytest.mark.slow
def test_settings_are_written_whole_and_a_failed_write_keeps_the_old_ones(
    grid, tmp_path, monkeypatch, capsys
):
    # settings.json used to be written in place: a full disk (or a kill) part-way
    # left invalid JSON that no later command could resume from, and a traceback.
    from pathlib import Path

    from tscobs.cli import main

    run = tmp_path / "run"
    args = [
        "train",
        "gridworld",
        "-m",
        "x+y",
        "--episodes",
        "2",
        "--run-dir",
        str(run),
        "-q",
    ]
    assert main(args) == 0
    settings = run / "settings.json"
    kept = settings.read_bytes()
    stamp = settings.stat().st_mtime_ns
    assert main(args) == 0  # resumed: the same settings are not written again
    assert settings.stat().st_mtime_ns == stamp
    capsys.readouterr()

    real = Path.write_text

    def full_disk(self, *a, **k):
        if self.parent == run and self.name.startswith(".settings.json"):
            real(self, '{"half": ', *a[1:], **k)
            raise OSError(28, "No space left on device", str(self))
        return real(self, *a, **k)

    monkeypatch.setattr(Path, "write_text", full_disk)
    code = main([*args[:-1], "--seeds", "2", "-q"])  # another seed: new settings
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "No space left" in err, err
    assert settings.read_bytes() == kept
    assert not [p for p in run.iterdir() if p.name.startswith(".settings")]
    monkeypatch.undo()
    assert main([*args[:-1], "--seeds", "2", "-q"]) == 0  # and it resumes
    assert json.loads(settings.read_text())["seeds"] == [0, 1]


def test_a_checkpoint_of_another_problem_configuration_is_not_resumed(tmp_path):
    # The checkpoint's identity held the learner, mask, seed and settings but not
    # the problem: train() on a 3 x 3 grid world returned a 10 x 10 one's run.
    import torch

    from tscobs.errors import RunError

    big, small = (make_problem("gridworld", {"size": n}) for n in ("10", "3"))
    whole = train(big, "x+y", _run(episodes=3))
    train(big, "x+y", _run(episodes=3, until=2), tmp_path)
    with pytest.raises(RunError, match="holds a run with other settings"):
        train(small, "x+y", _run(episodes=3), tmp_path)
    # A checkpoint made before the problem was recorded still resumes, exactly.
    path = tmp_path / "checkpoint.pt"
    saved = torch.load(path, weights_only=False)
    del saved["identity"]["problem"]
    torch.save(saved, path)
    resumed = train(big, "x+y", _run(episodes=3), tmp_path)
    columns = ["episode", "return", "steps", "loss"]
    pd.testing.assert_frame_equal(resumed[columns], whole[columns])
