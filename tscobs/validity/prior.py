"""The prior: rank a new map's masks by what the same learner needed on trained maps.

Free (no SUMO, no training): every mask is scored by its truths in the atlas
(:mod:`tscobs.validity.atlas`), the problem's own map left out. How far such a ranking
holds on a map it did not see is measured the same way: leave each atlas map out in
turn, rank by the others, and see how far the top mask is behind that map's best.

A confirmation then trains the prior's top few masks briefly on the user's own
network and keeps the prior's first unless another is better by a margin
(:func:`tscobs.train.confirm.confirm_choice`); docs/validity_protocol.md says which
design was chosen and why (experiments/confirm_replay.py replays every variant on the
judged maps' logs).
"""

from __future__ import annotations

import enum
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from scipy.stats import rankdata

from tscobs.errors import SettingsError
from tscobs.validity.atlas import Atlas, AtlasStudy

__all__ = [
    "HeldOut",
    "PriorRanking",
    "PriorRow",
    "PriorRule",
    "rank_masks",
]


class PriorRule(enum.Enum):
    """How the atlas's maps are combined into one score per mask (lower is better)."""

    MEAN_RANK = "mean-rank"
    """The mean over maps of the mask's rank there (1 = that map's best)."""
    MIN_MAX = "min-max"
    """The mask's worst shortfall behind a map's best, over the maps."""


@dataclass(frozen=True)
class PriorRow:
    """One candidate: its score, and how far behind each map's best it was."""

    bits: str
    mask: str
    groups: int
    score: float
    behind: Mapping[str, float]

    @property
    def worst(self) -> float:
        """The largest shortfall behind a map's best, over the maps used."""
        return max(self.behind.values())

    @property
    def median(self) -> float:
        """The median shortfall over the maps used."""
        return float(statistics.median(self.behind.values()))


@dataclass(frozen=True)
class HeldOut:
    """The rule's check on one map it did not see: what it chose, how far behind."""

    study: str
    chosen: str
    behind: float


@dataclass(frozen=True)
class PriorRanking:
    """The prior's ranking of the candidates, best first, and its own record."""

    algo: str
    rule: PriorRule
    studies: tuple[str, ...]
    left_out: tuple[str, ...]
    rows: tuple[PriorRow, ...]
    held_out: tuple[HeldOut, ...]

    @property
    def best(self) -> PriorRow:
        """The first-ranked candidate."""
        return self.rows[0]

    def top(self, k: int) -> list[str]:
        """The bit strings of the ``k`` best-ranked masks, best first."""
        return [r.bits for r in self.rows[:k]]


def _scores(
    studies: Sequence[AtlasStudy], algo: str, candidates: Sequence[str], rule: PriorRule
) -> dict[str, float]:
    if rule is PriorRule.MIN_MAX:
        behind = [s.behind(algo) for s in studies]
        return {bits: max(b[bits] for b in behind) for bits in candidates}
    ranks: dict[str, list[float]] = {bits: [] for bits in candidates}
    for s in studies:
        values = [s.learners[algo][bits].mean for bits in candidates]
        for bits, r in zip(candidates, rankdata(values, method="average"), strict=True):
            ranks[bits].append(float(r))
    return {bits: sum(r) / len(r) for bits, r in ranks.items()}


def _ordered(scores: Mapping[str, float]) -> list[str]:
    """Best first; ties go to fewer groups (fewer sensors), then the lower bits."""
    return sorted(scores, key=lambda b: (scores[b], b.count("1"), b))


def rank_masks(
    atlas: Atlas,
    algo: str,
    *,
    rule: PriorRule = PriorRule.MIN_MAX,
    leave_out: Sequence[str] = (),
    candidates: Sequence[str] | None = None,
) -> PriorRanking:
    """Rank ``candidates`` (bit strings; default every mask the atlas trained).

    ``leave_out`` names atlas studies not to use (the problem's own map). The
    ranking's ``held_out`` is the rule's record: each map used, left out in turn,
    the mask chosen on the others, and how far behind that map's best it was.

    Raises:
        SettingsError: no atlas study trained ``algo`` once ``leave_out`` is
            applied, or a candidate that the atlas has no truth for.
    """
    studies = atlas.for_learner(algo, leave_out)
    if not studies:
        raise SettingsError(
            f"the atlas holds no study trained with {algo} "
            + (f"other than {', '.join(leave_out)}" if leave_out else "")
        )
    known = set.intersection(*(set(s.learners[algo]) for s in studies))
    chosen = sorted(known) if candidates is None else list(dict.fromkeys(candidates))
    missing = [bits for bits in chosen if bits not in known]
    if missing:
        space = atlas.space
        raise SettingsError(
            "the atlas has no truth for "
            + ", ".join(str(space.mask(b)) for b in missing)
            + f" with {algo}"
        )
    scores = _scores(studies, algo, chosen, rule)
    space = atlas.space
    behind = {s.name: s.behind(algo) for s in studies}
    rows = tuple(
        PriorRow(
            bits=b,
            mask=str(space.mask(b)),
            groups=b.count("1"),
            score=scores[b],
            behind={name: values[b] for name, values in behind.items()},
        )
        for b in _ordered(scores)
    )
    held = []
    if len(studies) > 1:
        for s in studies:
            others = [o for o in studies if o is not s]
            top = _ordered(_scores(others, algo, chosen, rule))[0]
            held.append(HeldOut(s.name, top, behind[s.name][top]))
    return PriorRanking(
        algo=algo,
        rule=rule,
        studies=tuple(s.name for s in studies),
        left_out=tuple(n for n in leave_out if n in atlas.names()),
        rows=rows,
        held_out=tuple(held),
    )
