"""Confirm the prior on the user's own network: train its top masks briefly, choose.

The design is the one docs/validity_protocol.md froze from the replay on the judged
maps (experiments/confirm_replay.py): the prior's top 5 masks, one seed, the first
20 episodes of a run planned for 100 (the exploration schedule of a full run, so a
run can later be continued to a truth), each scored by its mean waiting time over
episodes 11-20, the prior's first kept unless another is lower (a tie is the
prior's). Cost: 5 x 20 = 100 episodes, one training run.

The runs are those of successive halving with a single rung
(:func:`tscobs.train.halving.successive_halving`), so they resume, are checked
against the folder's settings, and run on the same executors.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tscobs.errors import SettingsError
from tscobs.train.settings import Execution, Halving, Learner, ProblemRecord

__all__ = [
    "CONFIRM",
    "ConfirmDesign",
    "ConfirmRun",
    "Confirmation",
    "confirm",
    "confirm_choice",
]


@dataclass(frozen=True)
class ConfirmDesign:
    """How a confirmation trains and chooses (lower ``metric`` is better)."""

    k: int = 5
    episodes: int = 20
    planned: int = 100
    window: int = 10
    margin: float = 0.0
    metric: str = "waiting_time"

    def __post_init__(self) -> None:
        if self.k < 1:
            raise SettingsError(f"--confirm needs at least 1 mask, got {self.k}")
        if not 1 <= self.window <= self.episodes <= self.planned:
            raise SettingsError(
                "a confirmation needs 1 <= window <= episodes <= planned episodes"
            )

    def cost(self, k: int | None = None) -> float:
        """In training runs (one mask, one seed, ``planned`` episodes)."""
        return (self.k if k is None else k) * self.episodes / self.planned


CONFIRM = ConfirmDesign()
"""The frozen design (docs/validity_protocol.md, "The prior and its confirmation")."""


@dataclass(frozen=True)
class Confirmation:
    """What the confirmation trained and chose."""

    order: tuple[str, ...]
    scores: Mapping[str, float]
    chosen: str
    seed: int
    design: ConfirmDesign
    episodes: int
    trained: int
    root: Path

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the masks, their scores, the choice and its cost."""
        return {
            "masks": list(self.order),
            "scores": dict(self.scores),
            "chosen": self.chosen,
            "kept_prior": self.chosen == self.order[0],
            "seed": self.seed,
            "episodes_per_mask": self.design.episodes,
            "planned_episodes": self.design.planned,
            "window": self.design.window,
            "margin": self.design.margin,
            "metric": self.design.metric,
            "episodes": self.episodes,
            "episodes_trained_now": self.trained,
            "cost_training_runs": self.design.cost(len(self.order)),
            "run_dir": str(self.root),
        }


@dataclass(frozen=True)
class ConfirmRun:
    """A confirmation to train: its design, the learner and seed, where it runs.

    Attributes:
        learner: what learns (settings ``None``: the algorithm's defaults).
        seed: the one seed of every mask.
        design: how it trains and chooses (default: the frozen :data:`CONFIRM`).
        record: how the runs' ``settings.json`` name the problem.
        execution: where the runs train (executor ``process``, the default, or
            ``ray``).
    """

    learner: Learner
    seed: int
    design: ConfirmDesign = CONFIRM
    record: ProblemRecord = field(default_factory=ProblemRecord)
    execution: Execution = field(default_factory=Execution)


def confirm(
    problem: Any,
    order: Sequence[str],
    run: ConfirmRun,
    root: str | os.PathLike[str],
    progress: Callable[[int], None] | None = None,
) -> Confirmation:
    """Train the masks of ``order`` (the prior's best first) and choose among them."""
    from tscobs.train.halving import successive_halving

    masks = list(order)
    design = run.design
    halving = Halving(
        run.learner,
        min_episodes=design.episodes,
        max_episodes=design.planned,
        eta=max(2.0, float(len(masks))),  # one rung: floor(k / eta) <= 1
        seeds=(run.seed,),
        metric=design.metric,
        last=design.window,
        record=run.record,
        execution=run.execution,
    )
    result = successive_halving(problem, masks, halving, root, progress)
    (rung,) = result.rungs
    space = problem.space
    scores = {m.bitstring: float(s) for m, s in rung.scores.items()}
    bits = [space.mask(m).bitstring for m in masks]
    return Confirmation(
        order=tuple(bits),
        scores={b: scores[b] for b in bits},
        chosen=confirm_choice(bits, scores, design.margin),
        seed=run.seed,
        design=design,
        episodes=result.episodes,
        trained=result.trained,
        root=result.root,
    )


def confirm_choice(
    order: Sequence[str], scores: Mapping[str, float], margin: float
) -> str:
    """The confirmed mask: the prior's first unless another beats it by ``margin``.

    ``order`` is the prior's top masks, best first; ``scores`` their confirmation
    scores, lower is better (waiting time). A challenger replaces the prior's first
    only if its score is below ``(1 - margin)`` times the first's; among those,
    the lowest score wins, then the prior's order. A tie is the prior's.
    """
    if not order:
        raise SettingsError("a confirmation needs at least one mask")
    first = order[0]
    bar = scores[first] * (1 - margin)
    better = [b for b in order[1:] if scores[b] < bar]
    if not better:
        return first
    return min(better, key=lambda b: (scores[b], order.index(b)))
