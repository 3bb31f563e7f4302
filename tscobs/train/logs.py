"""Reading training runs' episode logs (no torch needed)."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from tscobs.errors import RunError

__all__ = ["load_logs", "seed_logs"]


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
