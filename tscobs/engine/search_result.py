"""What a search found: its climbs, each climb's path and the neighbours it tested.

:func:`~tscobs.engine.search.hill_climb` returns a :class:`SearchResult`; these are
its parts (the names are :mod:`tscobs.engine.search`'s too).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

import pandas as pd

from tscobs.engine.evaluator import Evaluation
from tscobs.features import Mask

__all__ = ["Climb", "SearchResult", "Step", "Trial"]


@dataclass(frozen=True)
class Trial:
    """A neighbour tested against the current mask.

    Attributes:
        mask: the neighbour.
        tail_mean: its tail mean.
        p_value: p-value of "the neighbour's tail is greater than the current one's".
        p_adjusted: ``p_value`` corrected for the step's comparisons; a move needs
            it below alpha (in the sequential design: Bonferroni over the step, and
            the move needs the efficacy boundary crossed).
        n_policies: the policies the comparison used (the sequential design stops
            early; ``None``: all of them).
        stop: why a sequential comparison stopped: ``efficacy``, ``futility`` or
            ``end`` (the last look); ``None`` in the fixed design.
    """

    mask: Mask
    tail_mean: float
    p_value: float
    p_adjusted: float
    n_policies: int | None = None
    stop: str | None = None


@dataclass(frozen=True)
class Step:
    """One mask on a climb's path.

    Attributes:
        mask: the current mask at this step.
        tail_mean: its tail mean.
        p_value: the p-value of the move into this mask from the previous step
            (``None`` at the start).
        trials: the neighbours tested from this mask, in the order tested.
        p_adjusted: the move's corrected p-value (``None`` at the start).
    """

    mask: Mask
    tail_mean: float
    p_value: float | None
    trials: tuple[Trial, ...]
    p_adjusted: float | None = None


@dataclass(frozen=True)
class Climb:
    """One climb from one start.

    Attributes:
        start: the starting mask.
        path: the masks the climb stood on, in order; the last is where it stopped.
        n_evaluated: distinct masks this climb needed (evaluated or already known).
    """

    start: Mask
    path: tuple[Step, ...]
    n_evaluated: int

    @property
    def best(self) -> Mask:
        """The mask the climb returned."""
        return self.path[-1].mask

    @property
    def moved(self) -> bool:
        """Whether the climb left its start."""
        return len(self.path) > 1


@dataclass(frozen=True)
class SearchResult:
    """The outcome of :func:`hill_climb`.

    Attributes:
        climbs: one per start, in the order of the starts.
        evaluations: every mask evaluated, in the order evaluated.
        settings: the search's settings (budget, seed, tail, alpha, test, strategy).
    """

    climbs: tuple[Climb, ...]
    evaluations: dict[Mask, Evaluation]
    settings: dict[str, Any]

    @property
    def counts(self) -> dict[Mask, int]:
        """How many climbs returned each mask, most frequent first."""
        tally = Counter(c.best for c in self.climbs)
        return dict(
            sorted(tally.items(), key=lambda kv: (-kv[1], -self._score(kv[0]), kv[0]))
        )

    @property
    def bests(self) -> tuple[Mask, ...]:
        """The mask each climb returned, in the order of the starts."""
        return tuple(c.best for c in self.climbs)

    @property
    def best(self) -> Mask:
        """The mask returned; for several starts the most frequent (ties: tail)."""
        return next(iter(self.counts))

    @property
    def path(self) -> tuple[Step, ...]:
        """The path of the first climb (the only one for a single start)."""
        return self.climbs[0].path

    @property
    def n_evaluated(self) -> int:
        """Distinct masks evaluated over all climbs."""
        return len(self.evaluations)

    @property
    def n_moved(self) -> int:
        """How many climbs left their start."""
        return sum(c.moved for c in self.climbs)

    @property
    def episodes(self) -> int:
        """Episodes the search needed: each mask's evaluated policies x rollouts."""
        return sum(ev.n_policies * ev.n_rollouts for ev in self.evaluations.values())

    @property
    def episodes_fixed(self) -> int:
        """Episodes the fixed design needs for the same masks: all policies each."""
        s = self.settings
        return len(self.evaluations) * int(s["n_policies"]) * int(s["n_rollouts"])

    @property
    def mean_evaluated(self) -> float:
        """Average number of distinct masks a climb needed."""
        return sum(c.n_evaluated for c in self.climbs) / len(self.climbs)

    def _score(self, mask: Mask) -> float:
        return self.evaluations[mask].tail_mean

    def to_frame(self) -> pd.DataFrame:
        """One row per evaluated mask: its summary and how many climbs returned it."""
        counts = self.counts
        records = []
        for mask, ev in self.evaluations.items():
            record = ev.summary()
            record["returned_by"] = counts.get(mask, 0)
            records.append(record)
        return pd.DataFrame.from_records(records)

    def summary_frame(self) -> pd.DataFrame:
        """The returned masks (Table 2 style): mask, bits, starts, tail mean.

        The column ``mean_evaluated`` repeats the average number of distinct masks
        each start needed.
        """
        records = [
            {
                "mask": str(mask),
                "bits": mask.bitstring,
                "starts": count,
                "tail_mean": self.evaluations[mask].tail_mean,
                "mean_evaluated": self.mean_evaluated,
            }
            for mask, count in self.counts.items()
        ]
        return pd.DataFrame.from_records(records)

    def path_frame(self) -> pd.DataFrame:
        """One row per step of every climb: climb, step, mask, tail mean, p-value."""
        records = [
            {
                "climb": i,
                "start": str(climb.start),
                "step": j,
                "mask": str(step.mask),
                "bits": step.mask.bitstring,
                "tail_mean": step.tail_mean,
                "p_value": step.p_value,
                "p_adjusted": step.p_adjusted,
            }
            for i, climb in enumerate(self.climbs)
            for j, step in enumerate(climb.path)
        ]
        return pd.DataFrame.from_records(records)
