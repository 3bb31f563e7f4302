"""Where training runs live, what their folders record, and their logs (no torch).

A run directory's ``settings.json`` records its study (:func:`describe_study`):
a folder that holds another study is refused (:func:`check_study`) and the record is
written whole (:func:`write_settings`).
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from tscobs.errors import RunError
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.train.settings import Learner, ProblemRecord

__all__ = [
    "check_study",
    "check_training_config",
    "describe_study",
    "first_difference",
    "load_logs",
    "logged_episodes",
    "move_orphan",
    "recorded_learner",
    "recorded_problem",
    "run_dir",
    "seed_logs",
    "trainable",
    "training_config",
    "write_settings",
]


def seed_logs(directory: str | os.PathLike[str]) -> list[Path]:
    """The ``seed-N/log.csv`` files of a run directory, in seed order."""
    return sorted(
        Path(directory).glob("seed-*/log.csv"),
        key=lambda p: int(p.parent.name.split("-")[1]),
    )


def load_logs(directory: str | os.PathLike[str]) -> pd.DataFrame:
    """Every seed's episode log of a run directory, with a ``seed`` column first.

    Raises:
        TscobsError: the directory holds no training run.
    """
    folder = Path(directory)
    logs = seed_logs(folder)
    if not (folder / "settings.json").is_file() or not logs:
        raise RunError(f"{str(folder)!r} holds no tscobs training run (no logs)")
    frames = []
    for path in logs:
        try:
            frame = pd.read_csv(path)
        except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError):
            raise RunError(f"{str(path)!r} is not a training log") from None
        if "episode" not in frame:
            raise RunError(f"{str(path)!r} is not a training log (no episodes)")
        if frame.empty:  # a seed that has not finished its first episode
            continue
        frame.insert(0, "seed", int(path.parent.name.split("-", 1)[1]))
        frames.append(frame)
    if not frames:
        raise RunError(f"{str(folder)!r} holds no finished episode yet")
    return pd.concat(frames, ignore_index=True)


def run_dir(root: str | os.PathLike[str], algo: str, mask: Mask) -> Path:
    """The run directory of ``algo`` on ``mask`` in the study folder ``root``."""
    return Path(root) / f"{algo}-{mask.bitstring}"


def trainable(problem: Any, masks: Sequence[Mask] | None = None) -> list[Mask]:
    """``masks`` (default: all of the problem's) less those it cannot train on.

    That is the empty mask where the problem says its agents must observe something
    (``trains_empty_mask``: a traffic agent needs at least one feature group).
    """
    chosen = list(problem.space.masks() if masks is None else masks)
    if getattr(problem, "trains_empty_mask", True):
        return chosen
    return [m for m in chosen if not m.is_empty]


def logged_episodes(log: str | os.PathLike[str]) -> int:
    """How many episodes a seed's ``log.csv`` holds, counting lines (no value read)."""
    with open(log) as f:
        return sum(1 for _ in f) - 1  # the header is not an episode


def move_orphan(
    folder: str | os.PathLike[str], episodes: int, into: str | os.PathLike[str]
) -> Path | None:
    """Move a seed folder that cannot resume into ``into``; return where it went.

    A seed folder cannot resume when its log holds fewer than ``episodes`` episodes
    and no checkpoint lies beside it: checkpoints are not committed, so a fresh
    checkout of a run stopped part-way has such folders, and training refuses them.
    A run saves its checkpoint before it writes its log, so a run still in
    progress always has one and is never moved. The folder is kept, as
    ``into/NAME.N`` (the first N free), never deleted. Returns None when there was
    nothing to move.
    """
    folder = Path(folder)
    log = folder / "log.csv"
    if not log.is_file() or (folder / "checkpoint.pt").is_file():
        return None
    if logged_episodes(log) >= episodes:
        return None
    n = 0
    while (target := Path(into) / f"{folder.name}.{n}").exists():
        n += 1
    target.parent.mkdir(parents=True, exist_ok=True)
    folder.rename(target)
    return target


def first_difference(where: str, theirs: Any, ours: Any) -> tuple[str, Any, Any]:
    """Where two recorded settings first differ: a dotted path and both values.

    So that a map's configuration, a dict of dozens of entries, is named by the one
    entry that differs (``config.name``), not written out whole.
    """
    while isinstance(theirs, dict) and isinstance(ours, dict):
        keys = [*theirs, *(k for k in ours if k not in theirs)]
        differing = [k for k in keys if theirs.get(k) != ours.get(k)]
        if not differing:
            break
        key = differing[0]
        where, theirs, ours = f"{where}.{key}", theirs.get(key), ours.get(key)
    return where, theirs, ours


# What a problem's configuration says about its random policies only: the
# no-training scorers' family. Training never uses it.
POLICY_KEYS = ("policy", "policy_options", "standardize")


def training_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a problem's configuration that training depends on.

    A search's problem may use another random-policy family than the one its
    training runs were recorded with (softmax against the default linear policy);
    both are the same training problem if everything else agrees.
    """
    return {k: v for k, v in config.items() if k not in POLICY_KEYS}


def check_training_config(
    recorded: Any, config: Mapping[str, Any], where: str | os.PathLike[str]
) -> None:
    """Refuse a run recorded with another training problem than ``config``.

    Raises:
        RunError: naming the run and the first entry that differs.
    """
    if not isinstance(recorded, Mapping):
        raise RunError(f"{str(where)!r} records no problem configuration")
    theirs, ours = training_config(recorded), training_config(config)
    if theirs != ours:
        key, a, b = first_difference("config", theirs, ours)
        raise RunError(
            f"{str(where)!r} was trained on another configuration of the problem "
            f"({key} is {a!r}, not {b!r})"
        )


# -- what a run folder records ---------------------------------------------------------


def recorded_problem(problem: Any, record: ProblemRecord) -> dict[str, Any]:
    """The problem as ``settings.json`` records it: name, options, configuration."""
    return {
        "problem": record.of(problem),
        "options": dict(record.options),
        "config": json.loads(json.dumps(problem.config(), default=str)),
    }


def recorded_learner(learner: Learner, episodes: int) -> dict[str, Any]:
    """The learner as ``settings.json`` records it (its settings resolved)."""
    return {
        "algo": learner.algo,
        "episodes": int(episodes),
        "reward": learner.reward,
        "settings": json.loads(json.dumps(dataclasses.asdict(learner.settings))),
    }


def describe_study(
    problem: Any, mask: Mask, learner: Learner, episodes: int, record: ProblemRecord
) -> dict[str, Any]:
    """The ``settings.json`` of a training study of ``mask`` (less its seeds)."""
    return {
        **recorded_problem(problem, record),
        "mask": str(mask),
        "bits": mask.bitstring,
        **recorded_learner(learner, episodes),
    }


def check_study(folder: Path, described: Mapping[str, Any]) -> list[int]:
    """The seeds ``folder``'s study lists (reads only); RunError if it holds other.

    Other: another study (problem, options, mask, algo, episodes, reward, settings).
    """
    settings_path = folder / "settings.json"
    if not settings_path.is_file():
        if folder.exists() and any(folder.iterdir()):
            raise RunError(
                f"{str(folder)!r} is not empty and holds no tscobs training run; use "
                "another run directory (--run-dir)"
            )
        return []
    try:
        existing = json.loads(settings_path.read_text())
    except (OSError, ValueError):
        raise RunError(
            f"{str(settings_path)!r} is not a tscobs run's settings file"
        ) from None
    for key, value in described.items():
        if existing.get(key) != value:
            where, theirs, ours = first_difference(key, existing.get(key), value)
            raise RunError(
                f"{str(folder)!r} holds another training study ({where} is "
                f"{theirs!r}, not {ours!r}); use another run directory (--run-dir)"
            )
    return [int(s) for s in existing.get("seeds", [])]


def write_settings(folder: Path, record: Mapping[str, Any]) -> None:
    """Write a run directory's ``settings.json``, whole or not at all.

    Left as it is when it already says the same (a replay changes no file). A full
    disk or a kill part-way leaves the old file, so the same command resumes, and
    a failure is one :class:`~tscobs.errors.OutputError` line.
    """
    path = Path(folder) / "settings.json"
    text = json.dumps(record, indent=2)
    if path.is_file() and path.read_text() == text:
        return
    with Outputs() as out:
        out.temp(path).write_text(text)
