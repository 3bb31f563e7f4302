"""One training for every mask: a mask-conditioned learner as a scorer.

Training each candidate mask costs one full run per mask (and per seed). Here one
learner is trained once, on the full observation, with a mask drawn for every
episode: the masked-out groups' inputs are zeroed and the mask's bits are appended to
every agent's input, so one network serves every mask (weight sharing). After
``episodes`` episodes each candidate mask is evaluated with the shared network, greedy,
on ``eval_episodes`` episodes whose seeds no training episode used (the same seeds for
every mask), and the masks are ranked by the metric.

The weight-sharing literature of architecture search (Sciuto, Yu et al., 2019; Ning et
al., 2021) found such shared rankings can fail; docs/validity.md judges this one
against fully trained agents instead of assuming it.

A run directory holds::

    RUN_DIR/settings.json          the study (problem, candidates, learner, settings)
    RUN_DIR/seed-S/log.csv         the shared training's episodes (with each one's mask)
    RUN_DIR/seed-S/checkpoint.pt   its state (resumes exactly)
    RUN_DIR/seed-S/model.pt        the trained networks (the evaluations need only
                                   these, so a fresh checkout that has the model
                                   but not the checkpoint goes on evaluating)
    RUN_DIR/seed-S/scores-METRIC-kK.json   each mask's evaluation (K episodes),
                                   written as it is made

so running the same command again resumes the training and evaluates only the masks
not yet evaluated: an interrupted run gives the numbers an uninterrupted one would. A
training stopped part-way whose checkpoint is gone (checkpoints are not committed) is
moved to RUN_DIR/.orphaned/ and trained again from its first episode.
"""

from __future__ import annotations

import json
import logging
import math
import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tscobs import seeding
from tscobs.direction import Direction
from tscobs.errors import RunError, SettingsError
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.problems.training import Step
from tscobs.train import conditioned
from tscobs.train.logs import (
    check_study,
    move_orphan,
    recorded_learner,
    recorded_problem,
    write_settings,
)
from tscobs.train.nets import pad
from tscobs.train.runner import ALGORITHMS, learner_from_checkpoint, resolve, train
from tscobs.train.settings import Oneshot, TrainRun

__all__ = [
    "OneshotResult",
    "ScoresFile",
    "SharedNetwork",
    "eval_seed",
    "evaluate_candidates",
    "oneshot",
]

_MOVED = ("MaskConditionedEnv", "draw_mask")
"""Names this module had, now in :mod:`tscobs.train.conditioned` (for one release)."""


def __getattr__(name: str) -> Any:
    if name in _MOVED:
        warnings.warn(
            f"tscobs.train.oneshot.{name} moved to tscobs.train.conditioned.{name}; "
            "the old name goes in the next release",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(conditioned, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


SCORES_VERSION = 1
"""Bumped when an evaluation changes: older scores files are evaluated again."""


def eval_seed(seed: int, episode: int) -> int:
    """The env seed of evaluation episode ``episode``: no training episode has it."""
    state = np.random.SeedSequence(
        int(seed), spawn_key=(seeding.TRAIN, 4, int(episode))
    ).generate_state(1, np.uint32)
    return int(state[0] >> np.uint32(1))


@dataclass(frozen=True)
class OneshotResult:
    """A one-training search: each candidate's score and the mask chosen.

    Attributes:
        algo: the learner.
        metric: the metric masks are ranked by.
        higher_is_better: its direction.
        values: mask -> the metric's mean over the evaluation episodes.
        per_episode: mask -> the metric in each evaluation episode.
        best: the best-scored mask (ties: fewer groups, then the lower bit string).
        episodes: the shared training's episodes.
        eval_episodes: evaluation episodes per mask.
        seed: the run's seed.
    """

    algo: str
    metric: str
    higher_is_better: bool
    values: dict[Mask, float]
    per_episode: dict[Mask, list[float]]
    best: Mask
    episodes: int
    eval_episodes: int
    seed: int

    @property
    def cost(self) -> int:
        """Episodes spent: the training and every evaluation."""
        return self.episodes + self.eval_episodes * len(self.values)

    def scores(self) -> dict[Mask, float]:
        """Higher = predicted better."""
        sign = Direction.higher_if(self.higher_is_better).sign
        return {m: sign * v for m, v in self.values.items()}

    def ranked(self) -> list[Mask]:
        """The candidates, best first."""
        s = self.scores()
        return sorted(s, key=lambda m: (-s[m], len(m), m.bitstring))

    def to_dict(self, full_episodes: int | None = None) -> dict[str, Any]:
        """A JSON-able summary.

        With ``full_episodes`` (one full run's length), also the cost's share of
        training every candidate that long.
        """
        out: dict[str, Any] = {
            "scorer": "oneshot",
            "algo": self.algo,
            "metric": self.metric,
            "higher_is_better": self.higher_is_better,
            "best": str(self.best),
            "best_bits": self.best.bitstring,
            "episodes": self.episodes,
            "eval_episodes": self.eval_episodes,
            "episodes_spent": self.cost,
            "seed": self.seed,
            "masks": [
                {
                    "mask": str(m),
                    "bits": m.bitstring,
                    self.metric: self.values[m],
                    "per_episode": self.per_episode[m],
                }
                for m in self.ranked()
            ],
        }
        if full_episodes:
            full = full_episodes * len(self.values)
            out["episodes_full"] = full
            out["cost_share"] = self.cost / full
        return out


def _metric_of(step: Step, total: float, metric: str) -> float:
    if metric == "return":
        return total
    if metric not in step.metrics:
        raise SettingsError(
            f"the env reports no episode metric {metric!r} (it has: "
            f"{', '.join(sorted(step.metrics)) or 'none'}); use --metric return"
        )
    return float(step.metrics[metric])


def _read_scores(path: Path, identity: Mapping[str, Any]) -> dict[str, list[float]]:
    if not path.is_file():
        return {}
    try:
        saved = json.loads(path.read_text())
        if saved.get("version") == SCORES_VERSION and saved.get("identity") == identity:
            return {str(b): [float(v) for v in vs] for b, vs in saved["masks"].items()}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass
    return {}  # another run's, or unreadable: evaluated again


def _write_scores(
    path: Path, identity: Mapping[str, Any], masks: Mapping[str, list[float]]
) -> None:
    record = {"version": SCORES_VERSION, "identity": dict(identity), "masks": masks}
    with Outputs() as out:
        out.temp(path).write_text(json.dumps(record, indent=2) + "\n")


@dataclass(frozen=True)
class ScoresFile:
    """A run's file of candidate scores, and what its scores depend on.

    Attributes:
        path: the file, written after each mask (a rerun resumes it).
        eval_episodes: greedy episodes per mask (rollout indices 0..K-1).
        failures: the failure model the masks were scored under (``None``: none).
    """

    path: Path
    eval_episodes: int
    failures: Mapping[str, Any] | None = None

    def identity(self, candidates: Sequence[Mask], metric: str) -> dict[str, Any]:
        """What the scores depend on; a file of another identity is evaluated again."""
        identity: dict[str, Any] = {
            "candidates": sorted(m.bitstring for m in candidates),
            "metric": metric,
            "eval_episodes": int(self.eval_episodes),
        }
        if self.failures is not None:
            identity["failures"] = self.failures
        return identity


class SharedNetwork:
    """The trained shared network as a problem the executors can run tasks of.

    A task's mask is evaluated by the network, greedy, for each rollout index ``j``
    on the env seed :func:`eval_seed` (run seed, j): its "returns" are the metric of
    each evaluation episode. Each worker process loads the network from the run's
    checkpoint once, so an evaluation is the same wherever it runs.

    Args:
        problem: the problem the network was trained on (or it with failures).
        run: the shared training as it was trained (its learner's settings given;
            ``conditioned``: the candidates).
        directory: the training's seed folder.
        metric: what an evaluation episode scores.
    """

    def __init__(
        self, problem: Any, run: TrainRun, directory: Path, metric: str
    ) -> None:
        self.problem = problem
        self.run = run
        self.run_seed = int(run.seed)
        self.directory = Path(directory).resolve()
        self.candidates = list(run.conditioned or ())
        self.metric = metric
        self._loaded: Any = None

    @property
    def name(self) -> str:
        """The problem's name."""
        return str(self.problem.name)

    @property
    def space(self) -> Any:
        """The problem's feature space."""
        return self.problem.space

    def config(self) -> dict[str, Any]:
        """What the evaluations depend on (never stored: nothing keys a store)."""
        return {"run": str(self.directory), "metric": self.metric}

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_loaded"] = None  # the network and env are rebuilt where unpickled
        return state

    def close(self) -> None:
        """Close the env this process opened (if any)."""
        if self._loaded is not None:
            self._loaded[1].close()
            self._loaded = None

    def rollout(
        self, mask: Mask, policies: Sequence[int], rollouts: Sequence[int], seed: int
    ) -> Any:
        """Evaluate ``mask``: one row (the network), one column per rollout index."""
        import torch

        from tscobs.problems.base import Rollouts

        if self._loaded is None:
            torch.set_num_threads(1)
            self._loaded = learner_from_checkpoint(
                self.problem, self.run, self.directory
            )
        learner, env = self._loaded
        env.set_mask(mask)
        values = np.zeros((len(policies), len(rollouts)))
        for j, r in enumerate(rollouts):
            obs = pad(env.reset(eval_seed(self.run_seed, int(r))), learner.width)
            total = 0.0
            while True:
                step = env.step([int(a) for a in learner.greedy(obs)])
                total += float(np.sum(step.rewards))
                obs = pad(step.obs, learner.width)
                if step.done:
                    break
            values[:, j] = _metric_of(step, total, self.metric)
        return Rollouts(returns=values)


def evaluate_candidates(
    shared: SharedNetwork,
    scores: ScoresFile,
    executor: Any,
    progress: Callable[[int], None] | None = None,
    on_phase: Callable[[str], None] | None = None,
) -> dict[Mask, list[float]]:
    """Every candidate's evaluation episodes: those in the file read, the rest run.

    Args:
        shared: the trained network as a problem (its candidates are evaluated).
        scores: the scores file (of another identity: evaluated again).
        executor: where the masks run (one task each).
        progress: called with the episodes done.
        on_phase: called with ``"evaluate"`` before any episode runs.

    Returns:
        mask -> its K episodes' metric, in the candidates' order.
    """
    masks = shared.candidates
    k = int(scores.eval_episodes)
    identity = scores.identity(masks, shared.metric)
    done = _read_scores(scores.path, identity)
    todo = [
        m for m in sorted(masks, key=lambda m: m.bitstring) if m.bitstring not in done
    ]
    if not todo:
        if progress is not None:
            progress(k * len(masks))
        return {m: done[m.bitstring] for m in masks}
    if on_phase is not None:
        on_phase("evaluate")
    from tscobs.executors import running
    from tscobs.executors.tasks import Task

    tasks = [Task(m, (0,), tuple(range(k)), shared.run_seed) for m in todo]
    try:
        with running(executor) as runner:
            for task, result in runner.run(shared, tasks):
                done[task.mask.bitstring] = [float(v) for v in result.returns[0]]
                _write_scores(scores.path, identity, done)
                if progress is not None:
                    progress(k)
    finally:
        shared.close()
    return {m: done[m.bitstring] for m in masks}


def _check_candidates(candidates: Sequence[Mask], algo: str) -> list[Mask]:
    masks = list(candidates)
    if not masks:
        raise SettingsError("give at least one candidate mask")
    if len(set(masks)) != len(masks):
        raise SettingsError("a candidate mask is listed twice")
    if algo not in ALGORITHMS:
        raise SettingsError(f"unknown learner {algo!r}; valid: dqn, ppo")
    return masks


def _prepare(folder: Path, described: Mapping[str, Any], study: Oneshot) -> Path:
    """Check and record the run folder; the training's seed folder, ready to train."""
    check_study(folder, described)
    folder.mkdir(parents=True, exist_ok=True)
    write_settings(folder, {**described, "seeds": [int(study.seed)]})
    directory = folder / f"seed-{int(study.seed)}"
    moved = move_orphan(directory, study.episodes, folder / ".orphaned")
    if moved is not None:
        # A fresh checkout of a training stopped part-way: it cannot resume, so it
        # is trained again from its first episode (the same numbers).
        logging.getLogger("tscobs").warning(
            "%s stopped part-way with no checkpoint to resume from; moved to %s and "
            "training it again from its first episode",
            directory,
            moved,
        )
    return directory


def oneshot(
    problem: Any,
    candidates: Sequence[Mask],
    study: Oneshot,
    root: str | os.PathLike[str],
    progress: Callable[[int], None] | None = None,
    on_phase: Callable[[str], None] | None = None,
) -> OneshotResult:
    """Train one mask-conditioned learner, then score every candidate with it.

    Args:
        problem: a trainable problem.
        candidates: the masks to score (the empty mask only where the problem can
            train on it).
        study: the learner, the training's and evaluation's episodes, the seed and
            metric, how ``settings.json`` names the problem, and where the masks'
            evaluations run.
        root: the run directory (resumed when it holds the same run).
        progress: called with the number of episodes just finished (1 each).
        on_phase: called with ``"train"`` and ``"evaluate"`` as each begins.

    Raises:
        SettingsError: no candidate, a candidate listed twice, or bad counts.
        RunError: the run directory holds another run.
    """
    masks = _check_candidates(candidates, study.learner.algo)
    learner = resolve(study.learner)
    described = {
        **recorded_problem(problem, study.record),
        "scorer": "oneshot",
        "candidates": sorted(m.bitstring for m in masks),
        **recorded_learner(learner, study.episodes),
    }
    directory = _prepare(Path(root), described, study)
    if on_phase is not None:
        on_phase("train")
    run = TrainRun(
        learner,
        study.episodes,
        study.seed,
        conditioned=tuple(masks),
        checkpoint_seconds=study.execution.checkpoint_seconds,
    )
    train(
        problem,
        problem.space.all(),
        run,
        directory,
        None if progress is None else (lambda row: progress(1)),
    )
    k = int(study.eval_episodes)
    scores = ScoresFile(directory / f"scores-{study.metric}-k{k}.json", k)
    per_episode = evaluate_candidates(
        SharedNetwork(problem, run, directory, study.metric),
        scores,
        study.execution.executor,
        progress,
        on_phase,
    )
    return _result(study, per_episode, scores.path)


def _result(
    study: Oneshot, per_episode: dict[Mask, list[float]], path: Path
) -> OneshotResult:
    """Each candidate's mean score, and the best (ties: fewer groups, lower bits)."""
    values = {m: float(np.mean(v)) for m, v in per_episode.items()}
    if not all(math.isfinite(v) for v in values.values()):
        raise RunError(f"{str(path)!r} holds a score that is not a number")
    sign = Direction.higher_if(study.higher_is_better).sign
    return OneshotResult(
        algo=study.learner.algo,
        metric=study.metric,
        higher_is_better=study.higher_is_better,
        values=values,
        per_episode=per_episode,
        best=min(values, key=lambda m: (-sign * values[m], len(m), m.bitstring)),
        episodes=int(study.episodes),
        eval_episodes=int(study.eval_episodes),
        seed=int(study.seed),
    )
