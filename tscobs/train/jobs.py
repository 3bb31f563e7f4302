"""Training runs as jobs for the package's one runner (:mod:`tscobs.executors`).

A :class:`TrainJob` trains one (mask, seed) run in its own folder, to the end or to a
rung of successive halving. It runs wherever rollouts run: here, in local worker
processes, or on Ray; the numbers are the same everywhere (a run's seed fixes them).
:func:`run_seeds` trains a study's seeds so, into one run directory.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from tscobs.errors import TrainingError, TscobsError
from tscobs.executors import in_worker, make_executor
from tscobs.features import Mask
from tscobs.train.logs import check_study, describe_study, write_settings
from tscobs.train.runner import resolve, train
from tscobs.train.settings import Execution, TrainRun, TrainStudy

__all__ = ["TrainJob", "run_jobs", "run_seeds"]


@dataclass(frozen=True)
class TrainJob:
    """Train one run into ``directory`` and return how many episodes it trained.

    Each finished episode's row is reported as it ends. In a worker, a job that fails
    raises :class:`~tscobs.errors.TrainingError` naming its run; only a worker that
    dies under it (killed, out of memory) is tried again, and the run then resumes
    from its last checkpoint. Here, its errors are raised as they are.
    """

    mask: Mask
    training: TrainRun
    directory: str

    @property
    def seed(self) -> int:
        """The run's seed."""
        return self.training.seed

    def describe(self) -> str:
        """The run in words."""
        return f"training {self.mask} ({self.mask.bitstring}) seed {self.seed}"

    def run(self, problem: Any, report: Callable[[Any], None]) -> int:
        """Train (resuming what the folder holds); return the episodes trained now."""
        worker = in_worker()
        if worker:
            import torch

            torch.set_num_threads(1)  # the workers share the cores
        trained = 0

        def progress(row: dict[str, Any]) -> None:
            nonlocal trained
            trained += 1
            report(row)

        try:
            train(problem, self.mask, self.training, self.directory, progress)
        except Exception as error:
            if not worker:  # here: the caller sees the error as it was raised
                raise
            # In a worker: one error that pickles and names the run, and that is not
            # tried again (a bug or a bad setting fails every time).
            text = str(error) if isinstance(error, TscobsError) else repr(error)
            raise TrainingError(f"{self.describe()}: {text}") from None
        return trained


def _runner(execution: Execution, n_jobs: int) -> tuple[Any, bool]:
    """The runner of ``execution``, and whether it was made here (to be closed).

    Its executor, or by name (``serial``, ``process``, ``ray``); by default
    ``process`` with several workers and jobs, else ``serial``.
    """
    executor = execution.executor
    if executor is None:
        executor = "process" if execution.workers > 1 and n_jobs > 1 else "serial"
    if not isinstance(executor, str):
        return executor, False
    made = make_executor(executor, workers=execution.workers, address=execution.address)
    return made, True


def run_jobs(
    problem: Any,
    jobs: Sequence[TrainJob],
    execution: Execution | None = None,
    on_episode: Callable[[TrainJob, dict[str, Any] | None], None] | None = None,
) -> list[int]:
    """Run training jobs on a runner; returns each job's episodes trained, in order.

    ``execution``: where (its runner, or one by name: ``serial``, ``process``,
    ``ray``; default: local processes with several workers and jobs, else here).
    ``on_episode(job, row)`` is called once per episode trained: with its row as it
    ends where the runner passes progress on, else with ``None`` for each, when the
    job ends.
    """
    seen = {id(job): 0 for job in jobs}

    def progress(job: TrainJob, row: Any) -> None:
        seen[id(job)] += 1
        if on_episode is not None:
            on_episode(job, row)

    runner, own = _runner(execution or Execution(), len(jobs))
    trained: list[int] = [0] * len(jobs)
    index = {id(job): i for i, job in enumerate(jobs)}
    try:
        for job, episodes in runner.run(problem, list(jobs), progress):
            trained[index[id(job)]] = int(episodes)
            for _ in range(int(episodes) - seen[id(job)]):  # not passed on as it ran
                progress(job, None)
    finally:
        if own:
            runner.close()
    return trained


def run_seeds(
    problem: Any,
    mask: Mask | str,
    study: TrainStudy,
    directory: str | Path,
    progress: Callable[[int, dict[str, Any]], None] | None = None,
) -> dict[int, pd.DataFrame]:
    """Train one run per seed of ``study`` under ``directory``.

    The seeds run on the package's runner (:func:`run_jobs`): the study's executor
    ``serial``, ``process`` (the default with several workers) or ``ray`` (a local
    cluster, or the one at its address), or a runner. ``progress(seed, row)`` gets
    each episode's row as it ends (not from Ray workers).

    ``directory/settings.json`` records the study; a directory that holds another
    study (other problem, options, mask, algorithm, episodes, reward or settings) is
    refused, and seeds already trained or part way are resumed.

    Returns:
        seed -> its episode log.
    """
    m = problem.space.mask(mask)
    learner = resolve(study.learner)
    folder = Path(directory)
    described = describe_study(problem, m, learner, study.episodes, study.record)
    known = check_study(folder, described)
    run = TrainRun(
        learner,
        int(study.episodes),
        checkpoint_seconds=study.execution.checkpoint_seconds,
    )
    jobs = [
        # Absolute: a Ray worker's working directory is not this process's.
        TrainJob(
            m,
            dataclasses.replace(run, seed=int(seed)),
            str(folder.absolute() / f"seed-{int(seed)}"),
        )
        for seed in study.seeds
    ]

    def on_episode(job: TrainJob, row: dict[str, Any] | None) -> None:
        if progress is not None and row is not None:
            progress(job.seed, row)

    # The runner before the folder: a Ray cluster that cannot be reached (or started)
    # is refused while the folder is as it was, not locked to this study.
    runner, own = _runner(study.execution, len(jobs))
    try:
        folder.mkdir(parents=True, exist_ok=True)
        all_seeds = sorted({*known, *study.seeds})
        write_settings(folder, {**described, "seeds": all_seeds})
        run_jobs(problem, jobs, Execution(runner), on_episode)
    finally:
        if own:
            runner.close()
    return {s: pd.read_csv(folder / f"seed-{s}" / "log.csv") for s in study.seeds}
