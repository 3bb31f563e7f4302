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

import dataclasses
import json
import logging
import math
import os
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
from tscobs.problems.training import Step, TrainingEnv
from tscobs.train.logs import move_orphan

__all__ = [
    "MaskConditionedEnv",
    "OneshotResult",
    "draw_mask",
    "eval_seed",
    "evaluate_candidates",
    "oneshot",
]

ONESHOT = 5
"""The seeding stream of the episodes' masks."""

SCORES_VERSION = 1
"""Bumped when an evaluation changes: older scores files are evaluated again."""


class MaskConditionedEnv(TrainingEnv):
    """The full-space training env seen through a mask that can change per episode.

    Every agent's input is its full observation with the masked-out groups' entries
    set to 0, followed by one 0/1 entry per group of the space (the mask's bits), so
    its size is the same under every mask.

    With ``fallback``, a group whose sensors have failed at an agent
    (:meth:`TrainingEnv.failed_groups`) is treated there as masked out while it is
    down: its inputs zeroed and its bit cleared, so the network acts as it learnt to
    without that group (:mod:`tscobs.train.robustness`).

    Args:
        env: the problem's training env with every group observed.
        groups: the feature groups, in the space's order.
        fallback: clear a failed group's bit (default: the network sees the failed
            inputs as they are).
    """

    def __init__(
        self, env: TrainingEnv, groups: Sequence[str], fallback: bool = False
    ) -> None:
        self.env = env
        self.fallback = bool(fallback)
        self.groups = list(groups)
        self.agents = list(env.agents)
        self.n_actions = list(env.n_actions)
        self.n_inputs = [n + len(self.groups) for n in env.n_inputs]
        self._columns = env.input_groups()
        self._keep: list[np.ndarray] = []
        self._bits = np.zeros(0, dtype=np.float32)
        self._chosen: frozenset[str] = frozenset()
        self.set_mask(None)

    def set_mask(self, mask: Mask | None) -> None:
        """Observe ``mask``'s groups from the next observation on (``None``: all)."""
        chosen = set(self.groups if mask is None else mask.groups)
        self._chosen = frozenset(chosen)
        self._bits = np.array(
            [1.0 if g in chosen else 0.0 for g in self.groups], dtype=np.float32
        )
        self._keep = []
        for n, columns in zip(self.env.n_inputs, self._columns, strict=True):
            keep = np.ones(n, dtype=np.float32)
            for group, indices in columns.items():
                if group not in chosen:
                    keep[np.asarray(list(indices), dtype=np.intp)] = 0.0
            self._keep.append(keep)

    def _view(self, obs: Sequence[np.ndarray]) -> list[np.ndarray]:
        if self.fallback:
            return self._fallback_view(obs)
        return [
            np.concatenate([np.asarray(o, dtype=np.float32) * k, self._bits])
            for o, k in zip(obs, self._keep, strict=True)
        ]

    def _fallback_view(self, obs: Sequence[np.ndarray]) -> list[np.ndarray]:
        out = []
        failed = self.env.failed_groups()
        for o, keep, columns, down in zip(
            obs, self._keep, self._columns, failed, strict=True
        ):
            lost = [g for g in self.groups if g in down and g in self._chosen]
            bits = self._bits
            if lost:
                keep = keep.copy()
                bits = bits.copy()
                for g in lost:
                    keep[np.asarray(list(columns[g]), dtype=np.intp)] = 0.0
                    bits[self.groups.index(g)] = 0.0
            out.append(np.concatenate([np.asarray(o, dtype=np.float32) * keep, bits]))
        return out

    def reset(self, seed: int) -> list[np.ndarray]:
        """Start an episode (under the mask set last)."""
        return self._view(self.env.reset(seed))

    def step(self, actions: list[int]) -> Step:
        """Step the env; the observations are masked and carry the mask's bits."""
        step = self.env.step(actions)
        return Step(
            self._view(step.obs), step.rewards, step.done, step.terminal, step.metrics
        )

    def input_groups(self) -> list[dict[str, list[int]]]:
        """Per agent, each group's input positions (the bits are in no group)."""
        return [{g: list(v) for g, v in c.items()} for c in self._columns]

    def failed_groups(self) -> list[frozenset[str]]:
        """The inner env's failed groups, per agent."""
        return self.env.failed_groups()

    def close(self) -> None:
        """Close the inner env."""
        self.env.close()


def draw_mask(candidates: Sequence[Mask], seed: int, episode: int) -> Mask:
    """The mask of training episode ``episode`` (0-based): uniform over the candidates.

    A function of the seed and the episode alone (counter-based), so a resumed run
    draws what an uninterrupted one would; the candidates are taken in bit-string
    order, so the order they were given in does not matter.
    """
    ordered = sorted(candidates, key=lambda m: m.bitstring)
    rng = seeding.rng(int(seed), ONESHOT, int(episode))
    return ordered[int(rng.integers(len(ordered)))]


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


class SharedNetwork:
    """The trained shared network as a problem the executors can run tasks of.

    A task's mask is evaluated by the network, greedy, for each rollout index ``j``
    on the env seed :func:`eval_seed` (run seed, j): its "returns" are the metric of
    each evaluation episode. Each worker process loads the network from the run's
    checkpoint once, so an evaluation is the same wherever it runs.
    """

    def __init__(
        self,
        problem: Any,
        algo: str,
        episodes: int,
        seed: int,
        settings: Any,
        reward: str | None,
        directory: Path,
        candidates: Sequence[Mask],
        metric: str,
    ) -> None:
        self.problem = problem
        self.algo = algo
        self.episodes = int(episodes)
        self.run_seed = int(seed)
        self.settings = settings
        self.reward = reward
        self.directory = Path(directory).resolve()
        self.candidates = list(candidates)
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
        from tscobs.train.nets import pad
        from tscobs.train.runner import learner_from_checkpoint

        if self._loaded is None:
            torch.set_num_threads(1)
            self._loaded = learner_from_checkpoint(
                self.problem,
                self.algo,
                self.episodes,
                self.run_seed,
                self.settings,
                self.reward,
                self.directory,
                conditioned=self.candidates,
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
    path: Path,
    identity: Mapping[str, Any],
    eval_episodes: int,
    executor: Any,
    progress: Callable[[int], None] | None,
    on_phase: Callable[[str], None] | None = None,
) -> dict[Mask, list[float]]:
    """Every candidate's evaluation episodes: those in ``path`` read, the rest run.

    Args:
        shared: the trained network as a problem (its candidates are evaluated).
        path: the scores file, written after each mask (a rerun resumes it).
        identity: what the file's scores depend on; a file of another identity is
            evaluated again.
        eval_episodes: greedy episodes per mask (rollout indices 0..K-1).
        executor: where the masks run (one task each).
        progress: called with the episodes done.
        on_phase: called with ``"evaluate"`` before any episode runs.

    Returns:
        mask -> its K episodes' metric, in the candidates' order.
    """
    masks = shared.candidates
    done = _read_scores(path, identity)
    todo = [
        m for m in sorted(masks, key=lambda m: m.bitstring) if m.bitstring not in done
    ]
    if todo:
        if on_phase is not None:
            on_phase("evaluate")
        from tscobs.executors import running
        from tscobs.executors.tasks import Task

        seed = shared.run_seed
        tasks = [Task(m, (0,), tuple(range(eval_episodes)), seed) for m in todo]
        try:
            with running(executor) as runner:
                for task, result in runner.run(shared, tasks):
                    done[task.mask.bitstring] = [float(v) for v in result.returns[0]]
                    _write_scores(path, identity, done)
                    if progress is not None:
                        progress(eval_episodes)
        finally:
            shared.close()
    elif progress is not None:
        progress(eval_episodes * len(masks))
    return {m: done[m.bitstring] for m in masks}


def oneshot(
    problem: Any,
    candidates: Sequence[Mask],
    algo: str = "dqn",
    *,
    root: str | os.PathLike[str],
    episodes: int = 200,
    eval_episodes: int = 1,
    seed: int = 0,
    metric: str = "return",
    higher_is_better: bool = True,
    settings: Any = None,
    reward: str | None = None,
    problem_name: str | None = None,
    options: Mapping[str, Any] | None = None,
    checkpoint_seconds: float = 30.0,
    progress: Callable[[int], None] | None = None,
    on_phase: Callable[[str], None] | None = None,
    executor: Any = None,
) -> OneshotResult:
    """Train one mask-conditioned learner, then score every candidate with it.

    Args:
        problem: a trainable problem.
        candidates: the masks to score (the empty mask only where the problem can
            train on it).
        algo: ``dqn`` or ``ppo``.
        root: the run directory (resumed when it holds the same run).
        episodes: the shared training's episodes.
        eval_episodes: greedy evaluation episodes per mask.
        seed: the run's seed (weights, exploration, the episodes' masks and seeds).
        metric: what ranks the masks (``return``, or an episode metric such as
            ``waiting_time``).
        higher_is_better: the metric's direction.
        settings: the learner's settings (default RESCO's).
        reward: the traffic env's reward (default ``wait_norm``).
        problem_name: the registry name recorded in ``settings.json``.
        options: the problem options recorded there.
        checkpoint_seconds: the least time between the training's checkpoints.
        progress: called with the number of episodes just finished (1 each).
        on_phase: called with ``"train"`` and ``"evaluate"`` as each begins.
        executor: where the masks' evaluations run (:mod:`tscobs.executors`: a name,
            ``serial`` by default, or a runner): one task per mask, the same numbers
            on every executor.

    Raises:
        SettingsError: no candidate, a candidate listed twice, or bad counts.
        RunError: the run directory holds another run.
    """
    from tscobs.train.runner import (
        ALGORITHMS,
        check_study,
        make_settings,
        train,
        write_settings,
    )

    masks = list(candidates)
    if not masks:
        raise SettingsError("give at least one candidate mask")
    if len(set(masks)) != len(masks):
        raise SettingsError("a candidate mask is listed twice")
    if episodes < 1 or eval_episodes < 1:
        raise SettingsError("episodes and eval_episodes must be at least 1")
    if algo not in ALGORITHMS:
        raise SettingsError(f"unknown learner {algo!r}; valid: dqn, ppo")
    settings = settings if settings is not None else make_settings(algo)
    folder = Path(root)
    described = {
        "problem": problem_name or problem.name,
        "options": dict(options or {}),
        "config": json.loads(json.dumps(problem.config(), default=str)),
        "scorer": "oneshot",
        "candidates": sorted(m.bitstring for m in masks),
        "algo": algo,
        "episodes": int(episodes),
        "reward": reward,
        "settings": json.loads(json.dumps(dataclasses.asdict(settings))),
    }
    check_study(folder, described)
    folder.mkdir(parents=True, exist_ok=True)
    write_settings(folder, {**described, "seeds": [int(seed)]})
    directory = folder / f"seed-{int(seed)}"
    moved = move_orphan(directory, episodes, folder / ".orphaned")
    if moved is not None:
        # A fresh checkout of a training stopped part-way: it cannot resume, so it
        # is trained again from its first episode (the same numbers).
        logging.getLogger("tscobs").warning(
            "%s stopped part-way with no checkpoint to resume from; moved to %s and "
            "training it again from its first episode",
            directory,
            moved,
        )
    if on_phase is not None:
        on_phase("train")
    train(
        problem,
        problem.space.all(),
        algo,
        episodes=episodes,
        seed=seed,
        settings=settings,
        reward=reward,
        directory=directory,
        checkpoint_seconds=checkpoint_seconds,
        progress=None if progress is None else (lambda row: progress(1)),
        conditioned=masks,
    )
    identity = {
        "candidates": described["candidates"],
        "metric": metric,
        "eval_episodes": int(eval_episodes),
    }
    path = directory / f"scores-{metric}-k{int(eval_episodes)}.json"
    shared = SharedNetwork(
        problem, algo, episodes, seed, settings, reward, directory, masks, metric
    )
    per_episode = evaluate_candidates(
        shared, path, identity, eval_episodes, executor, progress, on_phase
    )
    values = {m: float(np.mean(v)) for m, v in per_episode.items()}
    sign = Direction.higher_if(higher_is_better).sign
    best = min(masks, key=lambda m: (-sign * values[m], len(m), m.bitstring))
    if not all(math.isfinite(v) for v in values.values()):
        raise RunError(f"{str(path)!r} holds a score that is not a number")
    return OneshotResult(
        algo=algo,
        metric=metric,
        higher_is_better=higher_is_better,
        values=values,
        per_episode=per_episode,
        best=best,
        episodes=int(episodes),
        eval_episodes=int(eval_episodes),
        seed=int(seed),
    )
