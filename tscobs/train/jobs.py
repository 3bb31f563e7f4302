"""Training runs as jobs for the package's one runner (:mod:`tscobs.executors`).

A :class:`TrainJob` trains one (mask, seed) run in its own folder, to the end or to a
rung of successive halving. It runs wherever rollouts run: here, in local worker
processes, or on Ray; the numbers are the same everywhere (a run's seed fixes them).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from tscobs.errors import TrainingError, TscobsError
from tscobs.executors import in_worker, make_executor
from tscobs.features import Mask
from tscobs.train.runner import Settings, train

__all__ = ["TrainJob", "run_jobs"]


@dataclass(frozen=True)
class TrainJob:
    """Train one run (``train``'s arguments) and return how many episodes it trained.

    Each finished episode's row is reported as it ends. In a worker, a job that fails
    raises :class:`~tscobs.errors.TrainingError` naming its run; only a worker that
    dies under it (killed, out of memory) is tried again, and the run then resumes
    from its last checkpoint. Here, its errors are raised as they are.
    """

    mask: Mask
    algo: str
    episodes: int
    seed: int
    settings: Settings
    reward: str | None
    directory: str
    checkpoint_seconds: float = 30.0
    until: int | None = None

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
            train(
                problem,
                self.mask,
                self.algo,
                episodes=self.episodes,
                seed=self.seed,
                settings=self.settings,
                reward=self.reward,
                directory=self.directory,
                checkpoint_seconds=self.checkpoint_seconds,
                progress=progress,
                until=self.until,
            )
        except Exception as error:
            if not worker:  # here: the caller sees the error as it was raised
                raise
            # In a worker: one error that pickles and names the run, and that is not
            # tried again (a bug or a bad setting fails every time).
            text = str(error) if isinstance(error, TscobsError) else repr(error)
            raise TrainingError(f"{self.describe()}: {text}") from None
        return trained


def run_jobs(
    problem: Any,
    jobs: Sequence[TrainJob],
    *,
    executor: Any = None,
    workers: int = 1,
    address: str | None = None,
    on_episode: Callable[[TrainJob, dict[str, Any] | None], None] | None = None,
) -> list[int]:
    """Run training jobs on a runner; returns each job's episodes trained, in order.

    ``executor``: a runner, or its name (``serial``, ``process``, ``ray``; default:
    ``process`` with several workers, else ``serial``). ``on_episode(job, row)`` is
    called once per episode trained: with its row as it ends where the runner passes
    progress on, else with ``None`` for each, when the job ends.
    """
    if executor is None:
        executor = "process" if workers > 1 and len(jobs) > 1 else "serial"
    seen = {id(job): 0 for job in jobs}

    def progress(job: TrainJob, row: Any) -> None:
        seen[id(job)] += 1
        if on_episode is not None:
            on_episode(job, row)

    own = isinstance(executor, str)
    runner = (
        make_executor(executor, workers=workers, address=address) if own else executor
    )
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
