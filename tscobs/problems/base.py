"""What a problem is: the Problem protocol, its optional capabilities, its kind.

A *problem* is what the engine searches over: a :class:`~tscobs.features.FeatureSpace`
and a way to roll out random policies under a mask. :func:`tscobs.evaluate` cuts the
work into (mask, policy indices, rollout indices, seed) tasks and calls
:meth:`Problem.rollout` on each. :mod:`tscobs.problems.gym` adapts any Gymnasium env
to it (:class:`~tscobs.problems.gym.GymProblem`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from tscobs.features import FeatureSpace, Mask, MaskLike

if TYPE_CHECKING:
    from tscobs.problems.training import TrainingEnv

__all__ = [
    "BatchedEnv",
    "CuttableProblem",
    "Problem",
    "Rollouts",
    "RunningEnv",
    "TrainableProblem",
    "can_cut",
    "episode_metrics",
    "problem_kind",
]


@dataclass(frozen=True)
class Rollouts:
    """The outcome of one task: returns and optional per-episode metrics.

    Attributes:
        returns: (n_policies x n_rollouts) undiscounted episode returns.
        metrics: name -> (n_policies x n_rollouts) episode metric (may be empty).
    """

    returns: np.ndarray
    metrics: dict[str, np.ndarray] = field(default_factory=dict)


@runtime_checkable
class Problem(Protocol):
    """What the engine needs: a feature space and a way to roll out random policies."""

    @property
    def name(self) -> str:
        """A short name for reports."""
        ...

    @property
    def space(self) -> FeatureSpace:
        """The feature groups masks select from."""
        ...

    def config(self) -> dict[str, Any]:
        """Everything that determines the returns besides mask and seeds (JSON-able)."""
        ...

    def rollout(
        self,
        mask: Mask,
        policies: Sequence[int],
        rollouts: Sequence[int],
        seed: int,
    ) -> Rollouts:
        """Roll out each policy index once per rollout index under ``mask``.

        Must depend only on its arguments: policy ``k``'s parameters and rollout ``r``'s
        environment seed derive from ``seed``, ``k`` and ``r``
        (:mod:`tscobs.seeding`), whatever else is in the batch.
        """
        ...


@runtime_checkable
class CuttableProblem(Problem, Protocol):
    """A problem whose episodes the Evaluator may cut: its rewards are never positive.

    Where ``rewards_at_most_zero`` is true (a class attribute or a property),
    ``rollout(..., cut_below=VALUE)`` may stop a policy's episodes once its mean return
    is sure to end below ``VALUE``, return those upper bounds, and mark the policy's
    rows with a ``cut`` metric of 1 (0 on the others). The Evaluator uses this to skip
    episodes that cannot change a tail (:mod:`tscobs.engine.evaluator`); :func:`can_cut`
    says whether a problem allows it.
    """

    @property
    def rewards_at_most_zero(self) -> bool:
        """Whether every reward is <= 0 (the return so far bounds the final one)."""
        ...

    def rollout(
        self,
        mask: Mask,
        policies: Sequence[int],
        rollouts: Sequence[int],
        seed: int,
        *,
        cut_below: float | None = None,
    ) -> Rollouts:
        """As :meth:`Problem.rollout`; with ``cut_below``, hopeless policies are cut."""
        ...


def can_cut(problem: Problem) -> bool:
    """Whether the Evaluator may cut the problem's episodes (a CuttableProblem)."""
    return isinstance(problem, CuttableProblem) and bool(problem.rewards_at_most_zero)


@runtime_checkable
class TrainableProblem(Problem, Protocol):
    """A problem that can also be trained (``tscobs train``, the validity studies).

    It is not part of :class:`Problem`: a problem that is only searched needs none.
    """

    def training_env(self, mask: MaskLike, reward: str | None = None) -> TrainingEnv:
        """Its env observing the mask's groups only, as a trainer steps it.

        ``reward`` names the env's reward where the problem offers several; ``None``
        for the problem's own (:func:`tscobs.train.training_env` asks for this).
        """
        ...


class BatchedEnv(Protocol):
    """Many episodes of one environment stepped in lockstep (e.g. in numpy).

    Episode i started from ``seeds[i]`` must follow the single env's trajectory from
    the same seed; episodes that have ended ignore their actions and earn 0.
    """

    def reset(self, seeds: np.ndarray) -> np.ndarray:
        """Start one episode per seed; return (n x obs_dim) observations."""
        ...

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step all episodes; return observations, (n,) rewards, (n,) done flags."""
        ...


@runtime_checkable
class RunningEnv(BatchedEnv, Protocol):
    """A batched env that can also step only the episodes still running (faster).

    After :meth:`~BatchedEnv.reset`, its *rows* are the episodes, in order;
    :meth:`keep` drops some. GymProblem uses this protocol when the env has it.
    """

    def advance(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Step the rows; return their observations and rewards, and the ended rows.

        The third value holds the indices of the rows that ended at this step (or is
        ``None``); rows that ended before may return anything.
        """
        ...

    def keep(self, rows: np.ndarray) -> np.ndarray:
        """Keep only the rows ``rows``, in that order; return their observations."""
        ...


def problem_kind(problem: Any) -> str:
    """The kind of problem the validity studies are grouped by.

    A problem's ``kind`` where it declares one (every traffic problem: ``traffic``),
    else its name up to the first ``-`` (``gridworld``, ``paddle``, a Gym id's stem).
    """
    declared = getattr(problem, "kind", None)
    return str(declared) if declared else str(problem.name).split("-")[0]


def episode_metrics(problem: Any) -> tuple[str, ...]:
    """The episode metrics besides the return that the problem's training logs hold.

    Declared by the problem as ``episode_metrics`` (traffic: delay, waiting time, trip
    time, queue); none for a plain Gymnasium env.
    """
    return tuple(getattr(problem, "episode_metrics", ()))
