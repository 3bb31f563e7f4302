"""What a mask costs in sensors, and the cheapest mask that is as good as the best.

Every traffic feature group is something a sensor has to measure: each group in
:mod:`tscobs.envs.tsc.observations` names the sensor kinds that can provide it
(``sensors``), and the default costs (:func:`default_costs`) derive from those. A
:class:`SensorCosts` lists sensor kinds, what each costs per intersection approach and
which groups it provides; groups listed as ``free`` cost nothing (the controller's own
phase). A mask's cost is that of the cheapest set of sensor kinds that together provide
all its groups: one camera that gives both ``wait`` and ``queue`` is paid once. A plain
cost per group is the special case of one sensor kind per group.

The default costs (:data:`DEFAULT_SENSORS`) are relative, illustrative units per
approach, not prices: an inductive loop 1, a radar 3, a video camera with vehicle
tracking 4. Give your own in a YAML file (``--costs FILE``)::

    free: [phase]
    sensors:
      loop:   {cost: 1, provides: [occupancy, queue]}
      radar:  {cost: 3, provides: [approach, queue, speed, occupancy]}
      camera: {cost: 4, provides: [approach, wait, queue, speed, occupancy,
                                   position, spatial]}

:func:`cheapest_adequate` picks, among evaluated masks, the cheapest whose right tail is
*not significantly worse* than the best one's: the one-sided test (the paired test by
default) of "the best mask's tail is greater than this mask's tail plus ``margin``"
does not reject at ``alpha``. A margin > 0 tolerates a loss of that many return
units; with few policies, failing to reject is weak evidence of equality, so read it
with the budget.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tscobs import stats
from tscobs.errors import CostsError, SettingsError
from tscobs.features import FeatureSpace, Mask

__all__ = [
    "DEFAULT_SENSORS",
    "SENSOR_PRICES",
    "Adequate",
    "SensorCosts",
    "cheapest_adequate",
    "default_costs",
    "load_costs",
]


@dataclass(frozen=True)
class SensorCosts:
    """Sensor kinds with their costs and the groups each provides.

    Attributes:
        sensors: sensor name -> (cost, groups it provides).
        free: groups that need no sensor.
    """

    sensors: Mapping[str, tuple[float, frozenset[str]]]
    free: frozenset[str] = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        """Refuse negative costs."""
        for name, (cost, _) in self.sensors.items():
            if not cost >= 0:
                raise CostsError(f"sensor {name!r} has a negative cost {cost}")

    def check(self, space: FeatureSpace) -> None:
        """Raise unless every group of ``space`` is free or provided by a sensor."""
        provided = set(self.free).union(*(g for _, g in self.sensors.values()))
        missing = [g for g in space.groups if g not in provided]
        if missing:
            raise CostsError(
                f"no sensor provides feature group {missing[0]!r}; add it to a "
                "sensor's 'provides' or to 'free' in the costs"
            )

    def cover(self, groups: Sequence[str]) -> tuple[float, tuple[str, ...]]:
        """The cheapest sensor set that provides ``groups``: (cost, sensor names).

        Ties go to fewer sensors, then to the names' order. Raises if no set does.
        """
        need = {g for g in groups if g not in self.free}
        if not need:
            return 0.0, ()
        names = list(self.sensors)
        best: tuple[float, int, tuple[str, ...]] | None = None
        for r in range(1, len(names) + 1):
            for combo in itertools.combinations(names, r):
                covered = set().union(*(self.sensors[n][1] for n in combo))
                if need <= covered:
                    cost = float(sum(self.sensors[n][0] for n in combo))
                    key = (cost, r, combo)
                    if best is None or key < best:
                        best = key
        if best is None:
            missing = sorted(need - set().union(*(g for _, g in self.sensors.values())))
            raise CostsError(f"no sensor provides feature group {missing[0]!r}")
        return best[0], best[2]

    def cost(self, mask: Mask) -> float:
        """The mask's sensor cost per approach."""
        return self.cover(mask.groups)[0]


SENSOR_PRICES: dict[str, float] = {"loop": 1.0, "radar": 3.0, "camera": 4.0}
"""Illustrative relative costs per approach: loop 1, radar 3, tracking camera 4."""


def default_costs() -> SensorCosts:
    """The default costs, from what each registered feature group declares.

    A group's ``sensors`` (:class:`~tscobs.envs.tsc.observations.FeatureGroup`) name
    the kinds that can provide it, priced by :data:`SENSOR_PRICES`; a group with none
    is free. A group registered later (``observations.register``) is covered too.

    Raises:
        CostsError: a group that names a sensor kind with no price.
    """
    from tscobs.envs.tsc.observations import GROUPS

    provides: dict[str, set[str]] = {kind: set() for kind in SENSOR_PRICES}
    free = set()
    for group in GROUPS.values():
        if not group.sensors:
            free.add(group.name)
        for kind in group.sensors:
            if kind not in provides:
                raise CostsError(
                    f"feature group {group.name!r} names sensor {kind!r}, which has "
                    f"no price; known: {', '.join(SENSOR_PRICES)}"
                )
            provides[kind].add(group.name)
    return SensorCosts(
        sensors={k: (SENSOR_PRICES[k], frozenset(v)) for k, v in provides.items()},
        free=frozenset(free),
    )


DEFAULT_SENSORS = default_costs()
"""The default costs of the built-in groups (:func:`default_costs` at import)."""


def load_costs(path: str | os.PathLike[str]) -> SensorCosts:
    """Read sensor costs from a YAML file (see the module's docstring).

    Raises:
        TscobsError: a missing or malformed file, naming what is wrong.
    """
    import yaml

    p = Path(path)
    if not p.is_file():
        raise CostsError(f"costs file {str(p)!r} does not exist")
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8")) or {}
    except (UnicodeDecodeError, OSError) as error:
        kind = "not text" if isinstance(error, UnicodeDecodeError) else str(error)
        raise CostsError(
            f"costs file {str(p)!r} cannot be read ({kind}): give a YAML file"
        ) from None
    except yaml.YAMLError as error:
        first = str(error).strip().splitlines()[0]
        raise CostsError(f"costs file {str(p)!r} is not valid YAML: {first}") from None
    if not isinstance(data, dict) or not isinstance(data.get("sensors"), dict):
        raise CostsError(
            f"costs file {str(p)!r} needs a 'sensors' mapping: name -> "
            "{cost: NUMBER, provides: [GROUP, ...]}"
        )
    unknown_keys = sorted(set(data) - {"sensors", "free"})
    if unknown_keys:
        raise CostsError(
            f"unknown key {unknown_keys[0]!r} in costs file {str(p)!r}; valid: "
            "free, sensors"
        )
    sensors = {
        str(name): _sensor(p, name, entry) for name, entry in data["sensors"].items()
    }
    free = data.get("free", [])
    if not isinstance(free, list):
        raise CostsError(f"'free' in {str(p)!r} must be a list of groups")
    return SensorCosts(sensors, frozenset(str(g) for g in free))


def _sensor(path: Path, name: Any, entry: Any) -> tuple[float, frozenset[str]]:
    """One sensor's (cost, groups it provides) from its entry in a costs file."""
    if not isinstance(entry, dict) or "cost" not in entry or "provides" not in entry:
        raise CostsError(
            f"sensor {name!r} in {str(path)!r} needs 'cost' and 'provides'"
        )
    try:
        cost = float(entry["cost"])
    except (TypeError, ValueError):
        raise CostsError(
            f"sensor {name!r} in {str(path)!r}: cost {entry['cost']!r} is not a number"
        ) from None
    provides = entry["provides"]
    if not isinstance(provides, list) or not all(isinstance(g, str) for g in provides):
        raise CostsError(
            f"sensor {name!r} in {str(path)!r}: 'provides' must be a list of groups"
        )
    return cost, frozenset(provides)


@dataclass(frozen=True)
class Adequate:
    """The outcome of a cost-aware choice.

    Attributes:
        best: the reference: the search's result, or the greatest tail mean.
        cheapest: the cheapest adequate mask (``best`` itself if none is cheaper).
        costs: cost of every evaluated mask.
        p_values: per evaluated mask, the p-value of "best's tail > mask's tail +
            margin" (``None`` for best).
        test, alpha, margin: the rule applied.
    """

    best: Mask
    cheapest: Mask
    costs: dict[Mask, float]
    p_values: dict[Mask, float | None]
    test: str
    alpha: float
    margin: float

    def adequate(self, mask: Mask) -> bool:
        """Whether ``mask`` is not significantly worse than the best."""
        return _not_worse(self.p_values[mask], self.alpha)


def _not_worse(p_value: float | None, alpha: float) -> bool:
    return p_value is None or p_value >= alpha


def cheapest_adequate(
    evaluations: Mapping[Mask, Any],
    costs: SensorCosts,
    *,
    test: str = stats.DEFAULT_TEST,
    alpha: float = 0.05,
    margin: float = 0.0,
    best: Mask | None = None,
) -> Adequate:
    """The cheapest evaluated mask whose tail is not significantly worse than the best.

    Args:
        evaluations: mask -> its :class:`~tscobs.engine.evaluation.Evaluation`
            (policy means and tail fraction are read from it).
        costs: the sensor costs.
        test: one of :data:`tscobs.stats.TESTS` (default ``paired``).
        alpha: significance level.
        margin: return units the best may exceed a mask by and still count as equal.
        best: the reference mask (a search's result); default: the evaluated mask
            with the greatest tail mean.

    Ties in cost go to the greater tail mean, then to fewer groups.
    """
    if not evaluations:
        raise SettingsError("no evaluated mask to choose from")
    if not 0.0 < alpha < 1.0:
        raise SettingsError(f"alpha must be in (0, 1), got {alpha}")
    if not (margin >= 0 and math.isfinite(margin)):
        raise SettingsError(f"margin must be a number >= 0, got {margin}")
    stats.check_test(test)
    masks = list(evaluations)
    costs.check(masks[0].space)
    if best is None:
        best = max(masks, key=lambda m: evaluations[m].tail_mean)
    elif best not in evaluations:
        raise SettingsError(f"the reference mask {best} was not evaluated")
    best_means = np.asarray(evaluations[best].policy_means)
    tail = evaluations[best].tail
    cost = {m: costs.cost(m) for m in masks}
    # A margin beyond every difference there is (each policy's mean by more than the
    # largest of them all) makes each mask adequate however large it is: the test
    # runs with it capped there, so that a huge one (1e308) cannot overflow its sums.
    largest = max(float(np.max(np.abs(evaluations[m].policy_means))) for m in masks)
    shift = min(margin, 2.0 * largest + 1.0)
    p_values: dict[Mask, float | None] = {}
    for m in masks:
        if m == best:
            p_values[m] = None
            continue
        shifted = np.asarray(evaluations[m].policy_means) + shift
        no_interval = stats.ComparisonOptions(n_bootstrap=0)
        result = stats.compare_tails(
            best_means, shifted, tail, test=test, options=no_interval
        )
        p_values[m] = float(result.p_value)
    adequate = [m for m in masks if _not_worse(p_values[m], alpha)]
    chosen = min(adequate, key=lambda m: (cost[m], -evaluations[m].tail_mean, len(m)))
    return Adequate(best, chosen, cost, p_values, test, alpha, margin)
