"""A choice that survives sensor failures: a search's trained agents scored under them.

``search --objective robust --failure-rate P`` asks for the cheapest mask whose metric
(waiting time) under ``P`` failures per hour stays within the margin of the best. The
one-training scorer's shared network scores every candidate
(:func:`tscobs.train.robustness.failure_scores`); successive halving and the prior's
confirmation leave one trained agent per (mask, seed), whose run folders
:func:`runs_under_failures` evaluates, greedy, on the same evaluation episodes for
every agent: env seeds :func:`~tscobs.train.oneshot.eval_seed` (``seed``, j), so the
same traffic and the same failure schedules (a schedule is a function of the env
seed). The scores are kept in the runs' folder, one file per failure model, and read
again by a rerun.

:class:`UnderFailures` then chooses with the intervals of ``--objective cheapest``
(:func:`tscobs.train.choice.cheapest_adequate`): over the training seeds where there
are two or more, else over the evaluation episodes, paired by index.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.direction import HIGHER_IS_BETTER, Direction
from tscobs.errors import RunError, SettingsError
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.train.agents import (
    greedy_episode,
    interval_samples,
    load_agent,
    seed_interval,
)

__all__ = [
    "SCORES_VERSION",
    "Evaluation",
    "GreedyJob",
    "TrainedRuns",
    "UnderFailures",
    "runs_under_failures",
]

SCORES_VERSION = 1
"""The format of the kept scores (another version is evaluated again)."""


@dataclass(frozen=True)
class Evaluation:
    """How trained agents are scored: ``episodes`` greedy episodes of ``metric``.

    Episode j runs on env seed :func:`~tscobs.train.oneshot.eval_seed` (``seed``, j)
    for every agent, so every mask and training seed meets the same failures.
    """

    metric: str
    episodes: int
    seed: int

    def __post_init__(self) -> None:
        if self.episodes < 1:
            raise SettingsError(
                f"evaluation episodes must be at least 1, got {self.episodes}"
            )

    def env_seeds(self) -> tuple[int, ...]:
        """The evaluation episodes' env seeds."""
        from tscobs.train.oneshot import eval_seed

        return tuple(eval_seed(int(self.seed), j) for j in range(int(self.episodes)))


@dataclass(frozen=True)
class TrainedRuns:
    """One trained run per (mask, seed), as successive halving leaves them.

    Attributes:
        root: the study folder (``ROOT/ALGO-BITS/seed-S``).
        algo: the learner.
        episodes: the runs' planned length (their schedule).
        trained: the episodes they were trained to (a halving's last rung).
        settings: the learner's settings.
        reward: the env's reward (``None``: the default).
        masks: the masks whose agents are evaluated.
        seeds: every mask's training seeds.
    """

    root: Path
    algo: str
    episodes: int
    trained: int
    settings: Any
    reward: str | None
    masks: tuple[Mask, ...]
    seeds: tuple[int, ...]

    def directory(self, mask: Mask, seed: int) -> Path:
        """The folder of ``mask``'s run of ``seed``."""
        from tscobs.train.logs import run_dir

        return run_dir(self.root, self.algo, mask) / f"seed-{int(seed)}"

    def logged(self, mask: Mask, seed: int) -> int:
        """The episodes that run's log holds (more than ``trained`` if trained on)."""
        log = self.directory(mask, seed) / "log.csv"
        if not log.is_file():
            raise RunError(f"{str(log.parent)!r} holds no trained run (no log.csv)")
        with open(log, encoding="utf-8") as handle:
            return max(0, sum(1 for _ in handle) - 1)


@dataclass(frozen=True)
class GreedyJob:
    """A job for the runners: one trained run's agent on the evaluation episodes."""

    mask: Mask
    seed: int
    directory: str
    algo: str
    episodes: int
    settings: Any
    reward: str | None
    metric: str
    env_seeds: tuple[int, ...]

    def describe(self) -> str:
        """The job in words."""
        return (
            f"evaluating {self.mask} ({self.mask.bitstring}) seed {self.seed} under "
            "sensor failures"
        )

    def run(self, problem: Any, report: Callable[[Any], None]) -> list[float]:
        """The metric of each evaluation episode, greedy (reports each episode)."""
        import torch

        from tscobs.train.envs import training_env

        torch.set_num_threads(1)
        env = training_env(problem, self.mask, self.reward)
        try:
            learner = load_agent(
                self.algo, self.settings, self.episodes, Path(self.directory), env
            )
            values = []
            for env_seed in self.env_seeds:
                values.append(greedy_episode(env, learner, env_seed, self.metric))
                report(1)
        finally:
            env.close()
        return values


def _identity(problem: Any, runs: TrainedRuns, plan: Evaluation) -> dict[str, Any]:
    return {
        "failures": problem.config().get("failures"),
        "algo": runs.algo,
        "metric": plan.metric,
        "env_seeds": list(plan.env_seeds()),
    }


def _scores_path(runs: TrainedRuns, identity: Mapping[str, Any]) -> Path:
    text = json.dumps(identity, sort_keys=True).encode()
    digest = hashlib.sha256(text).hexdigest()[:12]
    k = len(identity["env_seeds"])
    return runs.root / f"failures-{identity['metric']}-k{k}-{digest}.json"


def _read(path: Path, identity: Mapping[str, Any]) -> dict[str, Any]:
    if not path.is_file():
        return {}
    try:
        saved = json.loads(path.read_text())
        if saved.get("version") == SCORES_VERSION and saved.get("identity") == identity:
            return dict(saved["runs"])
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass
    return {}  # another evaluation's, or unreadable: evaluated again


def _write(path: Path, identity: Mapping[str, Any], done: Mapping[str, Any]) -> None:
    record = {"version": SCORES_VERSION, "identity": dict(identity), "runs": done}
    with Outputs() as out:
        out.temp(path).write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")


def runs_under_failures(
    problem: Any,
    runs: TrainedRuns,
    plan: Evaluation,
    *,
    executor: Any = None,
    progress: Callable[[int], None] | None = None,
) -> dict[Mask, np.ndarray]:
    """Every run's agent, greedy, on ``problem`` (with its failure model, if any).

    The scores of each (mask, seed) are written to the runs' folder as each
    finishes, keyed by what they depend on (the failure model, the metric, the env
    seeds, the episodes each run had trained); a rerun reads them instead.

    Returns:
        mask -> (n_seeds x n_episodes) of the metric, in the order of the seeds.
    """
    from tscobs.executors import running

    identity = _identity(problem, runs, plan)
    path = _scores_path(runs, identity)
    done = _read(path, identity)
    trained = {(m, s): runs.logged(m, s) for m in runs.masks for s in runs.seeds}

    def key(mask: Mask, seed: int) -> str:
        return f"{mask.bitstring}/seed-{int(seed)}"

    def fresh(mask: Mask, seed: int) -> bool:
        found = done.get(key(mask, seed))
        return isinstance(found, dict) and found.get("trained") == trained[mask, seed]

    todo = [
        GreedyJob(
            m,
            s,
            str(runs.directory(m, s).resolve()),
            runs.algo,
            runs.episodes,
            runs.settings,
            runs.reward,
            plan.metric,
            plan.env_seeds(),
        )
        for m in sorted(runs.masks, key=lambda m: m.bitstring)
        for s in runs.seeds
        if not fresh(m, s)
    ]
    if progress is not None and len(todo) < len(trained):
        progress(plan.episodes * (len(trained) - len(todo)))

    seen = {id(job): 0 for job in todo}

    def report(job: Any, _item: Any) -> None:
        seen[id(job)] += 1
        if progress is not None:
            progress(1)

    if todo:
        with running(executor) as runner:
            for job, values in runner.run(problem, todo, report):
                if progress is not None and len(values) > seen[id(job)]:
                    progress(len(values) - seen[id(job)])  # not passed on as it ran
                done[key(job.mask, job.seed)] = {
                    "trained": trained[job.mask, job.seed],
                    "values": [float(v) for v in values],
                }
                _write(path, identity, done)
    return {
        m: np.array([done[key(m, s)]["values"] for s in runs.seeds], dtype=np.float64)
        for m in runs.masks
    }


@dataclass(frozen=True)
class UnderFailures:
    """Each evaluated mask's metric under failures, and the choice it gives.

    Attributes:
        values: mask -> (n_seeds x n_episodes), the same episodes for every mask.
        seeds: the training seeds (the rows).
        metric: what was measured (its direction decides).
        stage: the Pareto stage's label (who was evaluated, under which failures).
        episodes: the training episodes behind each agent.
    """

    values: Mapping[Mask, np.ndarray]
    seeds: tuple[int, ...]
    metric: str
    stage: str
    episodes: int

    def means(self) -> dict[Mask, float]:
        """Each mask's mean over every seed and episode."""
        return {m: float(np.mean(v)) for m, v in self.values.items()}

    def samples(self) -> dict[Mask, list[float]]:
        """What the intervals are over: the seeds' means, or one seed's episodes."""
        return {m: interval_samples(v)[0].tolist() for m, v in self.values.items()}

    def best(self) -> Mask:
        """The best mean (ties: fewer groups, then the lower bit string)."""
        sign = Direction.of(self.metric).sign
        means = self.means()
        return min(means, key=lambda m: (-sign * means[m], len(m), m.bitstring))

    def rows(self) -> list[dict[str, Any]]:
        """Every mask's mean and 95 % interval under the failures, by bit string."""
        out = []
        for m in sorted(self.values, key=lambda m: m.bitstring):
            mean, low, high, over = seed_interval(self.values[m])
            finite = bool(np.isfinite(low) and np.isfinite(high))
            out.append(
                {
                    "mask": str(m),
                    "bits": m.bitstring,
                    self.metric: mean,
                    "per_episode": np.asarray(self.values[m]).reshape(-1).tolist(),
                    "low": low if finite else None,
                    "high": high if finite else None,
                    "interval_over": over,
                    "seeds": list(self.seeds),
                }
            )
        return out

    def choice(self, costs: Any, margin: float) -> dict[str, Any]:
        """The cheapest mask within ``margin`` (metric units) of the best under them.

        :func:`~tscobs.train.choice.cheapest_adequate` on :meth:`samples`, with
        the Pareto front of this one stage and every mask's row (:meth:`rows`).
        """
        from tscobs.train.choice import cheapest_adequate, pareto_stages

        higher = HIGHER_IS_BETTER[self.metric]
        choice = cheapest_adequate(
            self.samples(), self.best(), costs, margin=margin, higher_is_better=higher
        )
        means = self.means()
        points = {m: (float(costs.cost(m)), v) for m, v in means.items()}
        return {
            **choice,
            "pareto": pareto_stages(
                [(self.stage, self.episodes, points)], higher_is_better=higher
            ),
            "masks_under_failures": self.rows(),
        }
