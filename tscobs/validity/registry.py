"""Every scorer by name: those ``search`` runs and those a validity study judges.

Two kinds of name, one registry:

- a :class:`Scorer` is what ``tscobs search --scorer`` runs and what the trust table
  and the blind record are keyed by (``tail``, ``train``, ``oneshot``, ``prior``, and
  ``prior-confirm`` and ``transfer``, which ``search`` reaches through ``prior
  --confirm`` and ``validate --transfer``): whether it is judged for one learner,
  and how its cost in training runs is counted (:data:`SCORERS`, :func:`scorer`);
- a :class:`NamePattern` is a pattern of the names a validity study writes
  (``tail[LABEL]``, ``short-20[dqn]``, ``trained[ppo]``, ``oneshot[dqn, E=200,
  k=1] + halving of 3``, ...): it builds them (:meth:`NamePattern.name`) and reads them
  back (:func:`study_name`), and says for which learners the study judges them
  (:meth:`StudyName.judged_for`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from functools import cached_property
from types import MappingProxyType

from tscobs.errors import SettingsError

__all__ = [
    "EPISODES_PER_RUN",
    "FEWER_GROUPS",
    "FINALISTS",
    "MEAN",
    "MORE_GROUPS",
    "ONESHOT",
    "PATTERNS",
    "RELEVANCE",
    "SCORERS",
    "SHORT",
    "TAIL",
    "TRAINED",
    "TRANSFER",
    "Cost",
    "Learner",
    "NamePattern",
    "Scorer",
    "StudyName",
    "scorer",
    "search_scorers",
    "study_name",
]

EPISODES_PER_RUN = 100
"""A training run's episodes: one mask, one seed, the traffic studies' 100 episodes."""


class Cost(Enum):
    """How a scorer's cost in training runs is counted."""

    NONE = "none"
    """It trains nothing (random policies, other maps' truths): 0 runs."""
    EPISODES = "episodes"
    """Its training episodes over :data:`EPISODES_PER_RUN`."""
    RUNS = "runs"
    """The runs it reports itself (the prior's confirmation counts its own)."""


@dataclass(frozen=True)
class Scorer:
    """A scorer as ``search``, the trust table and the blind record name it.

    Attributes:
        name: its name there (``--scorer NAME``, the trust table's key).
        per_learner: judged for the learner it runs with (``--algo``), else for
            every learner (the random-policy tail).
        cost: how its cost in training runs is counted (:meth:`training_runs`).
        record: its column in the blind record, ``None`` where the record has none.
        searched: whether ``tscobs search --scorer`` names it.
    """

    name: str
    per_learner: bool
    cost: Cost
    record: str | None = None
    searched: bool = False

    def learner(self, algo: str | None) -> str | None:
        """The learner it is judged for when run with ``algo`` (None: every one)."""
        return algo if self.per_learner else None

    def training_runs(self, spent: float) -> float:
        """Its cost in training runs, from what it spent (episodes, or runs)."""
        if self.cost is Cost.EPISODES:
            return spent / EPISODES_PER_RUN
        return float(spent) if self.cost is Cost.RUNS else 0.0


SCORERS: Mapping[str, Scorer] = MappingProxyType(
    {
        s.name: s
        for s in (
            Scorer("tail", per_learner=False, cost=Cost.NONE, searched=True),
            Scorer(
                "train",
                per_learner=True,
                cost=Cost.EPISODES,
                record="halving 11/eta 3 (about 15 runs)",
                searched=True,
            ),
            Scorer(
                "oneshot",
                per_learner=True,
                cost=Cost.EPISODES,
                record="one training + 3 finalists (about 3 runs)",
                searched=True,
            ),
            Scorer(
                "prior",
                per_learner=True,
                cost=Cost.RUNS,
                record="the prior (0 runs)",
                searched=True,
            ),
            Scorer(
                "prior-confirm",
                per_learner=True,
                cost=Cost.RUNS,
                record="prior + confirmation (1 run)",
            ),
            Scorer(
                "transfer", per_learner=True, cost=Cost.NONE, record="transfer (0 runs)"
            ),
        )
    }
)
"""Every scorer by its name, those ``search`` names first, in ``--scorer``'s order."""


def scorer(name: str) -> Scorer:
    """The scorer called ``name``.

    Raises:
        SettingsError: no scorer is called so.
    """
    found = SCORERS.get(name)
    if found is None:
        raise SettingsError(
            f"no scorer is called {name!r}; the scorers: {', '.join(SCORERS)}"
        )
    return found


def search_scorers() -> tuple[str, ...]:
    """The names ``tscobs search --scorer`` takes."""
    return tuple(name for name, s in SCORERS.items() if s.searched)


# -- the names a validity study writes ---------------------------------------------


class Learner(Enum):
    """Which learner a study name names, and so which learners it is judged for."""

    NONE = "none"
    """It names none: judged for every learner."""
    OWN = "own"
    """Its own learner (short training, one training, transfer): judged for it only."""
    OTHER = "other"
    """Another learner's trained values: judged for every learner but that one."""


_NUMBERS = ("k", "episodes", "eval", "finalists")
_FIELDS = {"learner": r"[^,\]]+", **dict.fromkeys(_NUMBERS, r"\d+")}
"""What each field of a name may hold; any other field (a label, the studies): any
text, so that a name built from any label reads back."""


@dataclass(frozen=True)
class NamePattern:
    """One pattern of scorer names a validity study writes.

    Attributes:
        key: the pattern's own name.
        template: its names, with ``{field}`` for each part
            (``short-{k}[{learner}]``).
        learner: which learner the ``learner`` field names (:class:`Learner`).
        scorer: the :class:`Scorer` whose judged rows it holds, if one's
            (the blind record reads those).
    """

    key: str
    template: str
    learner: Learner
    scorer: str | None = None

    def name(self, **parts: object) -> str:
        """The name of the scorer with these parts."""
        return self.template.format(**parts)

    @cached_property
    def _pattern(self) -> re.Pattern[str]:
        pieces = re.split(r"\{(\w+)\}", self.template)
        text = "".join(
            re.escape(p) if i % 2 == 0 else f"(?P<{p}>{_FIELDS.get(p, '.*')})"
            for i, p in enumerate(pieces)
        )
        return re.compile(text)

    def read(self, name: str) -> StudyName | None:
        """``name`` read by this pattern, ``None`` where it is not one of its names."""
        found = self._pattern.fullmatch(name)
        if found is None:
            return None
        return StudyName(name, self, MappingProxyType(found.groupdict()))


@dataclass(frozen=True)
class StudyName:
    """A scorer's name as a validity study wrote it, read back into its parts."""

    name: str
    pattern: NamePattern
    parts: Mapping[str, str]

    @property
    def learner(self) -> str | None:
        """The learner the name names, if it names one."""
        return self.parts.get("learner")

    def judged_for(self, algo: str) -> bool:
        """Whether a study judges this scorer for ``algo``.

        A learner's own scorers only for it; another learner's trained values never
        for that learner (:func:`tscobs.validity.study.judge_learner` also asks
        them to cover this learner's masks); every other scorer for all.
        """
        if self.pattern.learner is Learner.OWN:
            return self.learner == algo
        if self.pattern.learner is Learner.OTHER:
            return self.learner != algo
        return True


TAIL = NamePattern("tail", "tail[{label}]", Learner.NONE, "tail")
"""The random-policy tail of one policy family (``label``: the family's)."""
MEAN = NamePattern("mean", "mean[{label}]", Learner.NONE)
"""The mean return of the same random policies."""
SHORT = NamePattern("short", "short-{k}[{learner}]", Learner.OWN)
"""The metric after ``k`` episodes of the study's own training."""
RELEVANCE = NamePattern("relevance", "relevance", Learner.NONE)
"""Mutual information with the return-to-go under uniform-random actions."""
FEWER_GROUPS = NamePattern("fewer groups", "groups (fewer first)", Learner.NONE)
"""Mask size, smallest first: a free baseline."""
MORE_GROUPS = NamePattern("more groups", "groups (more first)", Learner.NONE)
"""Mask size, largest first: a free baseline."""
TRAINED = NamePattern("trained", "trained[{learner}]", Learner.OTHER)
"""Another learner's trained values on this study's masks."""
TRANSFER = NamePattern(
    "transfer", "trained[{learner}, {studies}]", Learner.OWN, "transfer"
)
"""The same learner's trained values on other studies (``studies``: ``a+b``)."""
ONESHOT = NamePattern(
    "oneshot", "oneshot[{learner}, E={episodes}, k={eval}]", Learner.OWN
)
"""One mask-conditioned training of ``episodes``, ``eval`` greedy episodes a mask."""
FINALISTS = NamePattern(
    "oneshot finalists",
    ONESHOT.template + " + halving of {finalists}",
    Learner.OWN,
    "oneshot",
)
"""The same, then successive halving of its ``finalists`` best masks."""

PATTERNS = (
    TAIL,
    MEAN,
    SHORT,
    RELEVANCE,
    FEWER_GROUPS,
    MORE_GROUPS,
    TRAINED,
    TRANSFER,
    ONESHOT,
    FINALISTS,
)
"""Every pattern of names; no name is read by two of them."""


def study_name(name: str) -> StudyName:
    """A validity study's scorer name, read.

    Raises:
        SettingsError: no pattern reads such a name.
    """
    for pattern in PATTERNS:
        found = pattern.read(name)
        if found is not None:
            return found
    raise SettingsError(f"{name!r} is not the name of a validity study's scorer")
