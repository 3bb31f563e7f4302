"""What the validity studies judged on each kind of problem, one JSON file per kind.

``traffic.json``, ``gridworld.json`` and ``paddle.json`` beside this module each hold,
for their kind (:func:`tscobs.problems.base.problem_kind`):

- ``default_scorer``: the scorer (and learner, and for ``oneshot`` the finalists)
  ``tscobs search`` uses when none is named, the one docs/validity.md trusts most;
- ``halving``: the successive-halving schedule the studies validated, the kind's
  first rung and eta, and per learner the runs' length and seeds (``min_share``: the
  first rung is that share of the runs' length, grid world PPO's eighth);
- ``oneshot``: per learner, the one-training scorer's episodes and evaluation
  episodes the studies validated;
- ``trust``: per (scorer, learner) what docs/validity.md measured
  (:func:`tscobs.validity.trust.trust`);
- ``measured``: per problem, the one line ``search`` prints on how far its answer
  held against training.

They are data, not code, read by the train layer (:mod:`tscobs.train.halving`), the
validity layer (:mod:`tscobs.validity.trust`) and the command line, so they sit below
all three and import nothing heavy. ``tests/test_kinds.py`` checks them against the
committed judgment outputs.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Any

__all__ = [
    "KINDS",
    "UNSTUDIED",
    "Judged",
    "LearnerSchedule",
    "OneshotDefaults",
    "Schedule",
    "judged",
    "judged_kinds",
    "measured",
    "oneshot_defaults",
    "train_defaults",
]

KINDS = ("traffic", "gridworld", "paddle")
"""The kinds of problem a validity study judged, each with its file."""


@dataclass(frozen=True)
class LearnerSchedule:
    """One learner's validated halving on a kind: its runs' length and seeds."""

    max_episodes: int
    seeds: int
    min_share: float | None = None
    """The first rung as a share of the runs' length, where it scales with it."""


@dataclass(frozen=True)
class Schedule:
    """The halving schedule a kind's studies validated.

    Attributes:
        min_episodes: the first rung's episodes (capped at the runs' length).
        eta: the factor episodes multiply by (and masks divide by) per rung.
        learners: per learner, the runs' length and seeds the studies used.
    """

    min_episodes: int
    eta: float
    learners: Mapping[str, LearnerSchedule]

    def first_rung(self, algo: str, max_episodes: int) -> int:
        """The first rung's episodes for runs of ``max_episodes`` with ``algo``."""
        share = getattr(self.learners.get(algo), "min_share", None)
        if share is not None:
            return max(1, math.floor(max_episodes * share))
        return min(self.min_episodes, max_episodes)

    def budget(self, algo: str) -> dict[str, Any]:
        """``algo``'s whole validated budget: min, max, eta and seeds.

        Raises:
            KeyError: no study validated a halving of ``algo`` on the kind.
        """
        found = self.learners[algo]
        return {
            "min": self.first_rung(algo, found.max_episodes),
            "max": found.max_episodes,
            "eta": self.eta,
            "seeds": found.seeds,
        }


@dataclass(frozen=True)
class OneshotDefaults:
    """The one-training scorer's validated episodes for one learner on a kind."""

    episodes: int
    eval_episodes: int

    def budget(self) -> dict[str, int]:
        """The episodes and evaluation episodes, as ``search``'s defaults hold them."""
        return {"episodes": self.episodes, "eval": self.eval_episodes}


@dataclass(frozen=True)
class Judged:
    """What the validity studies judged on one kind of problem (its file, read)."""

    kind: str
    default_scorer: tuple[str, str | None]
    finalists: int | None
    halving: Schedule
    oneshot: Mapping[str, OneshotDefaults]
    trust: Mapping[tuple[str, str | None], Mapping[str, Any]]
    """(scorer, learner or None) -> docs/validity.md's figures for it."""
    measured: Mapping[str, str]
    """Problem name -> the line ``search`` prints on how far its answer held."""


_LEARNERS = ("dqn", "ppo")

UNSTUDIED = Judged(
    kind="",
    default_scorer=("train", "dqn"),
    finalists=None,
    halving=Schedule(
        25, 2.0, MappingProxyType(dict.fromkeys(_LEARNERS, LearnerSchedule(200, 1)))
    ),
    oneshot=MappingProxyType(dict.fromkeys(_LEARNERS, OneshotDefaults(200, 5))),
    trust=MappingProxyType({}),
    measured=MappingProxyType({}),
)
"""Where no study judged the kind, or the learner on it: successive halving with DQN
(the one scorer that chose well on every kind studied), from 25 episodes, eta 2, runs
of 200 episodes on 1 seed; one training of 200 episodes, 5 evaluation episodes a mask;
nothing measured. Not validated: what ``search`` falls back to."""


def _read(kind: str, text: str) -> Judged:
    raw = json.loads(text)
    default = raw["default_scorer"]
    halving = raw["halving"]
    return Judged(
        kind=kind,
        default_scorer=(default["scorer"], default["learner"]),
        finalists=default.get("finalists"),
        halving=Schedule(
            int(halving["min_episodes"]),
            float(halving["eta"]),
            MappingProxyType(
                {a: LearnerSchedule(**s) for a, s in halving["learners"].items()}
            ),
        ),
        oneshot=MappingProxyType(
            {a: OneshotDefaults(**o) for a, o in raw["oneshot"].items()}
        ),
        trust=MappingProxyType(
            {(t["scorer"], t["learner"]): t["figures"] for t in raw["trust"]}
        ),
        measured=MappingProxyType(dict(raw["measured"])),
    )


@cache
def judged_kinds() -> Mapping[str, Judged]:
    """Every judged kind's file, read (in :data:`KINDS`' order)."""
    folder = resources.files("tscobs.kinds")
    return MappingProxyType(
        {k: _read(k, folder.joinpath(f"{k}.json").read_text()) for k in KINDS}
    )


def judged(kind: str) -> Judged:
    """What the studies judged on ``kind`` (:data:`UNSTUDIED` where none did)."""
    return judged_kinds().get(kind, UNSTUDIED)


def measured(problem_name: str) -> str | None:
    """The line on how far ``problem_name``'s answer held, ``None`` where none is."""
    for found in judged_kinds().values():
        if problem_name in found.measured:
            return found.measured[problem_name]
    return None


def train_defaults() -> dict[tuple[str, str], dict[str, Any]]:
    """(kind, learner) -> halving's validated budget: min, max, eta and seeds."""
    return {
        (kind, algo): found.halving.budget(algo)
        for kind, found in judged_kinds().items()
        for algo in found.halving.learners
    }


def oneshot_defaults() -> dict[tuple[str, str], dict[str, int]]:
    """(kind, learner) -> the one-training scorer's validated episodes and eval."""
    return {
        (kind, algo): o.budget()
        for kind, found in judged_kinds().items()
        for algo, o in found.oneshot.items()
    }
