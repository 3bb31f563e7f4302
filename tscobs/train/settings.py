"""What a training run is, as settings: built once where a run is asked for.

Each kind of run has one frozen object, passed down whole: :class:`TrainRun` (one
mask, one seed), :class:`TrainStudy` (one mask on several seeds in one run
directory), :class:`Halving` (successive halving of short runs) and
:class:`Oneshot` (one mask-conditioned training scoring every mask). They share
three parts: the :class:`Learner` (what learns), the :class:`ProblemRecord` (how a
run folder names the problem) and the :class:`Execution` (where runs train, which
changes no number). Needs no torch.

Example:
    >>> run = TrainRun(Learner("ppo"), episodes=40, seed=2)
    >>> run.learner.algo, run.stop
    ('ppo', 40)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tscobs.direction import HIGHER_IS_BETTER
from tscobs.errors import SettingsError
from tscobs.features import Mask

__all__ = [
    "Execution",
    "Halving",
    "Learner",
    "Oneshot",
    "ProblemRecord",
    "TrainRun",
    "TrainStudy",
]


@dataclass(frozen=True)
class Learner:
    """What learns: the algorithm, its settings and the env's reward.

    Attributes:
        algo: ``dqn`` or ``ppo``.
        settings: the algorithm's settings
            (:func:`~tscobs.train.runner.make_settings`); ``None``: its defaults.
        reward: for traffic, the env's reward (``None``: ``wait_norm``); other
            problems have their env's own.
    """

    algo: str = "dqn"
    settings: Any = None
    reward: str | None = None


@dataclass(frozen=True)
class ProblemRecord:
    """How a run folder's ``settings.json`` names the problem.

    Attributes:
        name: its registry name or network folder (``None``: the problem's name).
        options: the problem options it was made with.
    """

    name: str | None = None
    options: Mapping[str, Any] = field(default_factory=dict)

    def of(self, problem: Any) -> str:
        """The name recorded for ``problem``."""
        return self.name or str(problem.name)


@dataclass(frozen=True)
class Execution:
    """Where runs train and how often they checkpoint: none of it changes a number.

    Attributes:
        executor: a runner (:mod:`tscobs.executors`) or its name; ``None``: the
            default of what runs (see each function).
        workers: runs trained at once.
        address: the Ray cluster's address (executor ``ray`` only).
        checkpoint_seconds: the least time between a run's checkpoints.
    """

    executor: Any = None
    workers: int = 1
    address: str | None = None
    checkpoint_seconds: float = 30.0


@dataclass(frozen=True)
class TrainRun:
    """One training run: a learner on one seed (:func:`~tscobs.train.runner.train`).

    Attributes:
        learner: what learns.
        episodes: the run's episodes (its schedules, such as DQN's epsilon, are
            those of this many).
        seed: the run's seed (initial weights, exploration, env seeds).
        until: stop after this many of the ``episodes``, checkpoint and log written;
            a later run with a greater ``until`` (or none) resumes, one with a
            smaller returns the first ``until`` rows: a stopped run is a prefix of
            the whole run.
        conditioned: train one mask-conditioned learner instead
            (:mod:`tscobs.train.conditioned`): the mask must be the full space, and
            each episode observes a mask drawn from these.
        checkpoint_seconds: the least time between checkpoints (one is always
            written at the end).

    Raises:
        SettingsError: fewer than one episode, or ``until`` outside them.
    """

    learner: Learner = field(default_factory=Learner)
    episodes: int = 100
    seed: int = 0
    until: int | None = None
    conditioned: tuple[Mask, ...] | None = None
    checkpoint_seconds: float = 30.0

    def __post_init__(self) -> None:
        if self.episodes < 1:
            raise SettingsError(f"episodes must be at least 1, got {self.episodes}")
        if self.until is not None and not 1 <= self.until <= self.episodes:
            raise SettingsError(
                f"until must be in [1, {self.episodes}], got {self.until}"
            )
        if self.conditioned is not None:
            object.__setattr__(self, "conditioned", tuple(self.conditioned))

    @property
    def stop(self) -> int:
        """The episodes this call trains to: ``until``, else all of them."""
        return self.episodes if self.until is None else int(self.until)


def _seeds(seeds: Sequence[int]) -> tuple[int, ...]:
    return tuple(int(s) for s in seeds)


@dataclass(frozen=True)
class TrainStudy:
    """One mask's learner on several seeds, in one run directory.

    Attributes:
        learner: what learns (settings ``None``: the algorithm's defaults).
        episodes: each seed's episodes.
        seeds: the seeds.
        record: how ``settings.json`` names the problem.
        execution: where the seeds train (default: local processes with several
            workers, else here).

    Raises:
        SettingsError: no seed, or one listed twice.
    """

    learner: Learner = field(default_factory=Learner)
    episodes: int = 100
    seeds: Sequence[int] = (0,)
    record: ProblemRecord = field(default_factory=ProblemRecord)
    execution: Execution = field(default_factory=Execution)

    def __post_init__(self) -> None:
        seeds = _seeds(self.seeds)
        if not seeds:
            raise SettingsError("give at least one seed")
        if len(set(seeds)) != len(seeds):
            raise SettingsError(f"a seed is listed twice in {list(seeds)}")
        object.__setattr__(self, "seeds", seeds)


@dataclass(frozen=True)
class Halving:
    """A successive halving of training runs (:mod:`tscobs.train.halving`).

    Attributes:
        learner: what learns (settings ``None``: the algorithm's defaults).
        min_episodes: the first rung's episodes.
        max_episodes: the whole run's (every run's schedule is that of these).
        eta: the factor between rungs' episodes; a rung keeps ``floor(n / eta)`` of
            its ``n`` masks, at least one.
        seeds: the seeds of every mask.
        metric: a key of :data:`tscobs.direction.HIGHER_IS_BETTER`.
        last: a rung's score averages its last ``min(last, episodes)`` episodes.
        record: how each run's ``settings.json`` names the problem.
        execution: where a rung's runs train: executor ``process`` (the default:
            local worker processes, here with one worker) or ``ray`` (Ray tasks on
            the cluster at ``address`` or a local one). Every run trains in its own
            folder, which Ray workers must see: on a cluster of several machines,
            a shared filesystem. The numbers are the same wherever runs train.

    Raises:
        SettingsError: seeds not distinct, an unknown metric, or ``last`` below 1.
    """

    learner: Learner
    min_episodes: int
    max_episodes: int
    eta: float = 2.0
    seeds: Sequence[int] = (0,)
    metric: str = "return"
    last: int = 10
    record: ProblemRecord = field(default_factory=ProblemRecord)
    execution: Execution = field(default_factory=Execution)

    def __post_init__(self) -> None:
        seeds = _seeds(self.seeds)
        if not seeds or len(set(seeds)) != len(seeds):
            raise SettingsError(f"give distinct seeds, got {list(seeds)}")
        object.__setattr__(self, "seeds", seeds)
        if self.metric not in HIGHER_IS_BETTER:
            raise SettingsError(
                f"metric must be one of {', '.join(HIGHER_IS_BETTER)}, got "
                f"{self.metric!r}"
            )
        if self.last < 1:
            raise SettingsError(f"last must be at least 1, got {self.last}")


@dataclass(frozen=True)
class Oneshot:
    """One mask-conditioned training scoring every mask (:mod:`tscobs.train.oneshot`).

    Attributes:
        learner: what learns (settings ``None``: the algorithm's defaults).
        episodes: the shared training's episodes.
        eval_episodes: greedy evaluation episodes per mask.
        seed: the run's seed (weights, exploration, the episodes' masks and seeds).
        metric: what ranks the masks (``return``, or an episode metric such as
            ``waiting_time``).
        higher_is_better: the metric's direction.
        record: how ``settings.json`` names the problem.
        execution: where the masks' evaluations run (executor: a name, ``serial``
            by default, or a runner; one task per mask, the same numbers on every
            executor), and the training's checkpoint interval.

    Raises:
        SettingsError: fewer than one episode or evaluation episode.
    """

    learner: Learner = field(default_factory=Learner)
    episodes: int = 200
    eval_episodes: int = 1
    seed: int = 0
    metric: str = "return"
    higher_is_better: bool = True
    record: ProblemRecord = field(default_factory=ProblemRecord)
    execution: Execution = field(default_factory=Execution)

    def __post_init__(self) -> None:
        if self.episodes < 1 or self.eval_episodes < 1:
            raise SettingsError("episodes and eval_episodes must be at least 1")
