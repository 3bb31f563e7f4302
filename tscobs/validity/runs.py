"""Where a validity study's runs live, training them, and what they reached."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.errors import RunError, SettingsError
from tscobs.features import Mask
from tscobs.train.logs import (
    logged_episodes,
    move_orphan,
    run_dir,
    seed_logs,
    trainable,
)
from tscobs.train.summary import HIGHER_IS_BETTER
from tscobs.validity.settings import StudyRuns

__all__ = [
    "HIGHER_IS_BETTER",
    "SHORT_WINDOW",
    "StudyRuns",
    "Truth",
    "check_runs",
    "ground_truth",
    "run_dir",
    "short_training",
    "study_order",
    "train_study",
    "trainable",
    "training_order",
]


@contextlib.contextmanager
def _claimed(directory: Path) -> Iterator[bool]:
    """Hold ``directory``'s training lock if no other process holds it.

    Yields whether this process got it. The lock is an ``flock`` on a file beside the
    run directory, so it goes with its process however that ends (and several
    processes can share one study: each trains the runs the others are not
    training). Where ``fcntl`` is missing (Windows) every claim succeeds.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield True
        return
    directory.parent.mkdir(parents=True, exist_ok=True)
    path = directory.parent / f".{directory.name}.lock"
    with open(path, "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        try:
            yield True
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def study_order(masks: Sequence[Mask], seed: int = 0) -> list[Mask]:
    """``masks`` in the study's training order: a permutation fixed by ``seed``.

    The permutation is of the masks sorted by bit string, so it does not depend on
    the order they were given in.
    """
    ordered = sorted(masks, key=lambda m: m.bitstring)
    perm = np.random.default_rng(np.random.SeedSequence([seed, 0x7A11D])).permutation(
        len(ordered)
    )
    return [ordered[int(i)] for i in perm]


def training_order(problem: Any, masks: Sequence[Mask]) -> list[Mask]:
    """The masks a study trains, in the study's order.

    That is :func:`study_order` of all the masks given, less those the problem
    cannot train on (:func:`trainable`). Leaving a mask out does not reshuffle the
    others, so a study resumed after the rule changed keeps its order.
    """
    can = set(trainable(problem, masks))
    return [m for m in study_order(masks) if m in can]


def train_study(
    problem: Any,
    runs: StudyRuns,
    *,
    on_run: Callable[[str, Mask], None] | None = None,
    restart_orphans: bool = False,
    on_orphan: Callable[[Path, Path], None] | None = None,
) -> list[tuple[str, Mask]]:
    """Train every (mask, learner) pair of ``runs`` over its seeds; finished seeds skip.

    Masks go in :func:`study_order`; for each mask every learner is trained before
    the next mask, so a partial study has whole masks. Masks the problem cannot
    train on are left out (:func:`trainable`). Several processes may train one study
    at once: a (mask, learner) run being trained by another process is skipped (see
    :func:`_claimed`), so a second process started on the same study works on the
    next runs. ``on_run(learner, mask)`` is told before each run is trained.

    Returns the (learner, mask) runs skipped because another process held them and
    still unfinished at the end (a run another process finished meanwhile is done).

    A seed's log shorter than the episodes with no checkpoint beside it cannot be
    resumed (checkpoints are not committed, so every fresh checkout of a study
    stopped part-way has such logs), and training refuses it. With
    ``restart_orphans`` such a seed folder is moved to ``root/.orphaned/`` (kept,
    never deleted) and the seed trained again from its first episode, which gives
    the numbers the interrupted run would have; ``on_orphan(old, moved_to)`` is
    told of each. Only folders of runs this process holds are touched.
    """
    skipped: list[tuple[str, Mask]] = []
    for mask in training_order(problem, runs.masks):
        for algo in runs.algos:
            with _claimed(run_dir(runs.root, algo, mask)) as mine:
                if not mine:
                    skipped.append((algo, mask))
                    continue
                if restart_orphans:
                    _move_orphans(runs, algo, mask, on_orphan)
                if on_run is not None:
                    on_run(algo, mask)
                _train_run(problem, runs, algo, mask)
    return [
        (algo, mask)
        for algo, mask in skipped
        if not _finished(run_dir(runs.root, algo, mask), runs.seeds, runs.episodes)
    ]


def _move_orphans(
    runs: StudyRuns,
    algo: str,
    mask: Mask,
    on_orphan: Callable[[Path, Path], None] | None,
) -> None:
    """Move the run's seed folders that stopped part-way with no checkpoint aside."""
    directory = run_dir(runs.root, algo, mask)
    for seed in runs.seeds:
        folder = directory / f"seed-{seed}"
        moved = move_orphan(
            folder, runs.episodes, Path(runs.root) / ".orphaned" / directory.name
        )
        if moved is not None and on_orphan is not None:
            on_orphan(folder, moved)


def _train_run(problem: Any, runs: StudyRuns, algo: str, mask: Mask) -> None:
    """Train one (learner, mask) run over the study's seeds (resumed)."""
    from tscobs.train.jobs import run_seeds
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Execution, Learner, TrainStudy

    study = TrainStudy(
        Learner(algo, make_settings(algo)),
        runs.episodes,
        runs.seeds,
        runs.record,
        Execution(workers=runs.workers),
    )
    run_seeds(problem, mask, study, run_dir(runs.root, algo, mask))


def check_runs(problem: Any, runs: StudyRuns, *, same_problem: bool = True) -> None:
    """Refuse a study folder whose runs were trained as another study.

    Every (learner, mask) run folder there must record what :func:`train_study`
    would train into it: this problem (its name and configuration, so the map's
    files and the SUMO release), the mask, the learner at its default settings, and
    the episodes. Training checks this before it trains; reading a truth without
    training (``validate --no-train``) did not, so another map's runs, or runs of
    another length, were read as this study's truth. Reads settings files only (the
    seeds are not read). With ``same_problem`` false (another map's runs, read by
    the transfer scorer), the problem is not compared: only the mask, the learner
    and its settings, and the episodes.

    Raises:
        RunError: naming the run folder and the first setting that differs.
    """
    from tscobs.train.logs import check_study, describe_study
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Learner

    record = runs.record
    for algo in runs.algos:
        learner = Learner(algo, make_settings(algo))
        for mask in runs.masks:
            folder = run_dir(runs.root, algo, mask)
            if folder.exists():
                described = describe_study(
                    problem, mask, learner, runs.episodes, record
                )
                # The options only name the problem (paddle's default variant given
                # or not); its configuration is what determines a return.
                del described["options"]
                if not same_problem:
                    del described["problem"], described["config"]
                check_study(folder, described)


def _finished(directory: Path, seeds: Sequence[int], episodes: int) -> bool:
    """Whether every seed's log in ``directory`` holds ``episodes`` episodes."""
    for seed in seeds:
        log = directory / f"seed-{seed}" / "log.csv"
        if not log.is_file() or logged_episodes(log) < episodes:
            return False
    return True


# -- the ground truth ------------------------------------------------------------------


@dataclass(frozen=True)
class Truth:
    """What training reached on one mask: each seed's mean over its last episodes.

    Attributes:
        mask: the mask.
        values: (n_seeds,) per seed, the metric's mean over its last ``last``
            episodes.
        seeds: the seeds, in the order of ``values``.
    """

    mask: Mask
    values: np.ndarray
    seeds: tuple[int, ...]

    @property
    def mean(self) -> float:
        """The mean over seeds."""
        return float(np.mean(self.values))

    def interval(self, confidence: float = 0.95) -> tuple[float, float]:
        """Student-t interval of the mean over seeds (NaN with one seed)."""
        from tscobs.stats.intervals import t_interval

        _, low, high = t_interval(self.values.reshape(-1, 1), confidence)
        return float(low[0]), float(high[0])


def _read_log(path: Path) -> pd.DataFrame:
    """A seed's ``log.csv``, or one clear error when it is not a readable log."""
    try:
        log = pd.read_csv(path)
    except (OSError, ValueError, UnicodeDecodeError, pd.errors.ParserError) as error:
        kind = "empty" if isinstance(error, pd.errors.EmptyDataError) else "unreadable"
        raise RunError(
            f"{str(path)!r} is {kind}, not a training log (a CSV with an episode "
            "column); remove that seed's folder to train it again"
        ) from None
    if "episode" not in log:
        raise RunError(
            f"{str(path)!r} has no 'episode' column: not a training log; remove that "
            "seed's folder to train it again"
        )
    return log


def ground_truth(
    root: str | os.PathLike[str],
    algo: str,
    masks: Sequence[Mask],
    *,
    metric: str,
    episodes: int,
    last: int = 10,
) -> dict[Mask, Truth]:
    """Each mask's trained performance from its run directory, finished seeds only.

    A seed counts once its log holds ``episodes`` episodes; a mask with no finished
    seed is left out, so a study stopped part way gives the masks it has.

    Raises:
        TscobsError: ``metric`` is not in the logs, or ``last`` is not in
            [1, episodes].
    """
    if not 1 <= last <= episodes:
        raise SettingsError(f"last must be in [1, {episodes}], got {last}")
    out: dict[Mask, Truth] = {}
    for mask in masks:
        folder = run_dir(root, algo, mask)
        values, seeds = [], []
        for log_path in seed_logs(folder):
            log = _read_log(log_path)
            if len(log) < episodes:
                continue
            if metric not in log:
                raise RunError(f"{str(log_path)!r} has no {metric!r} column")
            values.append(float(log[metric].iloc[episodes - last : episodes].mean()))
            seeds.append(int(log_path.parent.name[5:]))
        if values:
            out[mask] = Truth(mask, np.array(values), tuple(seeds))
    return out


SHORT_WINDOW = 5
"""Episodes the short-training scorer averages, ending at its k-th."""


def short_training(
    root: str | os.PathLike[str],
    algo: str,
    masks: Sequence[Mask],
    *,
    metric: str,
    k: int,
    episodes: int | None = None,
) -> dict[Mask, float]:
    """The short-training scorer: the metric over episodes ``k - 4 .. k``.

    That is the last :data:`SHORT_WINDOW` of the first ``k`` episodes.

    It reads the same logs as :func:`ground_truth`: what the first k episodes of
    training would have said, at no extra cost. With ``episodes`` it reads only the
    seeds that :func:`ground_truth` counts (those finished), so both see the same
    runs; without, every seed with at least k episodes. Seeds are read in order.
    """
    need = k if episodes is None else max(k, episodes)
    out = {}
    for mask in masks:
        values = []
        for log_path in seed_logs(run_dir(root, algo, mask)):
            log = _read_log(log_path)
            if len(log) >= need and metric in log:
                early = log[metric].iloc[max(0, k - SHORT_WINDOW) : k]
                values.append(float(early.mean()))
        if values:
            out[mask] = float(np.mean(values))
    return out
