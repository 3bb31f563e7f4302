"""Group-sequential (racing) comparisons: stop a comparison as soon as it is decided.

A step of the search compares m neighbours with the current mask. With a fixed budget
every mask gets all ``n`` policies, though most comparisons are null or worse and
would be decided long before. The sequential design evaluates policies in batches
(looks at ``n_1 < n_2 < ... < n_K = n``) and, after each batch, applies the paired
test to every neighbour still racing:

* **efficacy**: the neighbour is better once its z statistic crosses an
  O'Brien-Fleming-type boundary ``c / sqrt(t_j)`` (``t_j = n_j / n``), with ``c``
  set so that the chance of ever crossing under the null is ``alpha / m`` (Bonferroni
  over the step's m neighbours, so the step's family-wise error stays at alpha);
* **futility** (non-binding): from the second look on, a neighbour whose estimate
  points the wrong way (z <= 0) is dropped. The first look comes after two batches:
  an earlier one dropped small real gains too often (docs/results.md). Dropping
  never makes a false move more likely, so the efficacy boundary ignores it.

z is the paired test's one-sided p-value turned into a normal quantile. The current
mask is evaluated as far as its longest-racing neighbour; every policy is computed
once, and a store keeps them for later steps and runs. The boundaries are computed by
simulating the z statistics' joint law at the looks (Brownian motion), seeded, so
they are the same on every run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import stats as sps

from tscobs.errors import SettingsError

__all__ = ["DESIGNS", "SequentialDesign", "efficacy_boundaries", "looks"]

DESIGNS = ("sequential", "fixed")
"""``sequential``: race the neighbours in batches; ``fixed``: every mask gets all."""


def looks(n_policies: int, batch: int, first: int | None = None) -> list[int]:
    """The policy counts at which a race looks: every ``batch`` policies, and ``n``.

    ``first`` is the size of the first look (default: ``batch``).
    """
    if batch < 1:
        raise SettingsError(
            f"the batch of a sequential design must be >= 1, got {batch}"
        )
    start = max(1, min(int(first or batch), n_policies))
    points = list(range(start, n_policies, batch))
    return [*points, n_policies] if not points or points[-1] != n_policies else points


@lru_cache(maxsize=256)
def _constant(fractions: tuple[float, ...], alpha: float) -> float:
    """The O'Brien-Fleming constant c: P(any Z_j > c / sqrt(t_j)) = alpha under H0."""
    rng = np.random.default_rng(0x0BF)
    t = np.asarray(fractions)
    steps = np.diff(np.concatenate([[0.0], t]))
    paths = 200_000
    brownian = np.cumsum(rng.standard_normal((paths, len(t))) * np.sqrt(steps), axis=1)
    # Z_j sqrt(t_j) = B(t_j): crossing c / sqrt(t_j) is B(t_j) > c.
    peak = brownian.max(axis=1)
    return float(np.quantile(peak, 1.0 - alpha))


def efficacy_boundaries(fractions: Sequence[float], alpha: float) -> np.ndarray:
    """The z boundaries ``c / sqrt(t_j)`` at information fractions ``t_j``.

    With one look this is the fixed test's one-sided critical value.
    """
    t = tuple(float(f) for f in fractions)
    if len(t) == 1:
        return np.array([float(sps.norm.ppf(1.0 - alpha))])
    return _constant(t, float(alpha)) / np.sqrt(np.asarray(t))


@dataclass(frozen=True)
class SequentialDesign:
    """How a step races its neighbours.

    Attributes:
        batch: policies added per look.
        futility: a neighbour with z at or below this, from the second look on, is
            dropped (non-binding).
        first: the first look's policies (default: two batches); at least the
            tail must hold enough policies for the paired test there.
    """

    batch: int = 50
    futility: float = 0.0
    first: int | None = None

    def __post_init__(self) -> None:
        if int(self.batch) < 1:
            raise SettingsError(
                f"the batch of a sequential design must be >= 1, got {self.batch}"
            )
        if not math.isfinite(self.futility):
            raise SettingsError(f"futility must be a number, got {self.futility}")

    @property
    def first_look(self) -> int:
        """The first look's policies: ``first``, else two batches."""
        return int(self.first) if self.first is not None else 2 * int(self.batch)

    def plan(self, n_policies: int, alpha: float) -> tuple[list[int], np.ndarray]:
        """The looks and their efficacy boundaries (for one comparison at alpha)."""
        points = looks(n_policies, self.batch, self.first_look)
        return points, efficacy_boundaries([p / n_policies for p in points], alpha)


def z_of(p_value: float) -> float:
    """The normal quantile of a one-sided p-value (large z: strong evidence)."""
    return float(sps.norm.isf(min(max(p_value, 1e-300), 1.0)))
