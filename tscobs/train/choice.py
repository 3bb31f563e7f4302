"""What a learner-aware search's trained scores say about sensors: cost against value.

:func:`cheapest_adequate` is the buyer's question, the cheapest mask whose trained
metric is not worse than the chosen mask's by more than a margin. It is judged on an
interval over seeds (or evaluation episodes), paired by index: seed ``s`` of every
mask trains on the same environment seeds. A mask is *adequate* when the whole
confidence interval of its difference from the chosen mask lies above ``-margin``
(in the better direction): the data show it no worse by more than the margin. With
one seed there is no interval, and the point difference decides (said in the rule).

:func:`pareto_front` marks the masks whose value no cheaper-or-equal mask beats;
:func:`pareto_stages` does so within each stage of a search (a rung of successive
halving, the shared network of one training), so that a mask is only ever compared
with masks trained as long.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from tscobs.direction import Direction
from tscobs.errors import SettingsError
from tscobs.features import Mask
from tscobs.stats.intervals import t_interval

__all__ = [
    "CONFIDENCE",
    "cheapest_adequate",
    "last_front",
    "pareto_front",
    "pareto_stages",
]


CONFIDENCE = 0.95
"""The coverage of the interval a mask's adequacy is judged on."""


def _row(
    mask: Mask, values: np.ndarray, ref: np.ndarray, sign: float, costs: Any
) -> dict[str, Any]:
    """One mask's row: its cost, value and interval of its difference from ``ref``."""
    d = sign * (values - ref)
    if len(d) >= 2:
        mean, low, high = (float(a[0]) for a in t_interval(d[:, None], CONFIDENCE))
    else:
        mean = low = high = float(d[0])
    return {
        "mask": str(mask),
        "bits": mask.bitstring,
        "cost": float(costs.cost(mask)),
        "value": float(np.mean(values)),
        "diff": mean,
        "diff_low": low,
        "diff_high": high,
        "seeds": len(d),
    }


def _rule(
    n_masks: int, chosen: Mask, margin: float, n: int, episodes: int | None
) -> str:
    """The rule of :func:`cheapest_adequate`, in words."""
    judged = (
        f"the {CONFIDENCE:.0%} interval over {n} seeds of its difference"
        if n >= 2
        else "its difference (one seed: no interval, the point decides)"
    )
    at = f" after {episodes} episodes" if episodes else ""
    return (
        f"the cheapest of {n_masks} masks whose trained value{at} is not worse than "
        f"{chosen}'s by more than {margin:g}: {judged} from it lies above -{margin:g}"
    )


def cheapest_adequate(
    values: Mapping[Mask, Sequence[float]],
    chosen: Mask,
    costs: Any,
    *,
    margin: float = 0.0,
    higher_is_better: bool = True,
    episodes: int | None = None,
) -> dict[str, Any]:
    """The cheapest of ``values``' masks that is adequate next to ``chosen``.

    Args:
        values: mask -> its scores, one per seed (the same seeds, in the same order,
            for every mask).
        chosen: the search's mask (a key of ``values``).
        costs: anything with ``cost(mask)`` (the sensor costs).
        margin: metric units a mask may be worse than ``chosen`` by.
        higher_is_better: the metric's direction.
        episodes: the episodes the scores were trained for (reported).

    Returns:
        A JSON-ready dict: ``rule``, ``confidence`` (:data:`CONFIDENCE`), ``best``
        (the chosen mask's row), ``cheapest`` and every mask's row (``cost``,
        ``value``, ``diff`` = its mean minus the chosen mask's, in the better
        direction, ``diff_low``/``diff_high``, ``seeds``, ``adequate``). Ties in cost
        go to the better value.
    """
    if not (margin >= 0 and math.isfinite(margin)):
        raise SettingsError(f"margin must be a number >= 0, got {margin}")
    if chosen not in values:
        raise SettingsError(f"the chosen mask {chosen} has no scores")
    sign = Direction.higher_if(higher_is_better).sign
    ref = np.asarray(values[chosen], dtype=float)
    rows: dict[Mask, dict[str, Any]] = {}
    for m, v in values.items():
        x = np.asarray(v, dtype=float)
        if x.shape != ref.shape:
            raise SettingsError(
                f"{m} has {x.size} scores and {chosen} {ref.size}: the masks must "
                "share their seeds"
            )
        rows[m] = _row(m, x, ref, sign, costs)
        rows[m]["adequate"] = bool(m == chosen or rows[m]["diff_low"] >= -margin)
    order = sorted(values, key=lambda m: (-sign * rows[m]["value"], m.bitstring))
    cheapest = min(
        (m for m in order if rows[m]["adequate"]),
        key=lambda m: (rows[m]["cost"], order.index(m)),
    )
    return {
        "objective": "cheapest",
        "rule": _rule(len(values), chosen, margin, rows[chosen]["seeds"], episodes),
        "confidence": CONFIDENCE,
        "margin": margin,
        "best": rows[chosen],
        "cheapest": rows[cheapest],
        "masks": [rows[m] for m in order],
    }


def pareto_front(
    points: Mapping[Mask, tuple[float, float]], *, higher_is_better: bool = True
) -> list[dict[str, Any]]:
    """Every mask's (cost, value), marked ``front`` where no other dominates it.

    A mask is dominated when another costs no more and is at least as good, and is
    cheaper or better. Rows come in order of cost, then value.
    """
    sign = Direction.higher_if(higher_is_better).sign
    items = [(m, float(c), float(v)) for m, (c, v) in points.items()]
    rows: list[dict[str, Any]] = []
    for m, c, v in items:
        dominated = any(
            c2 <= c and sign * v2 >= sign * v and (c2 < c or sign * v2 > sign * v)
            for m2, c2, v2 in items
            if m2 != m
        )
        rows.append(
            {
                "mask": str(m),
                "bits": m.bitstring,
                "cost": c,
                "value": v,
                "front": not dominated,
            }
        )
    rows.sort(
        key=lambda r: (float(r["cost"]), -sign * float(r["value"]), str(r["bits"]))
    )
    return rows


def pareto_stages(
    stages: Sequence[tuple[str, int, Mapping[Mask, tuple[float, float]]]],
    *,
    higher_is_better: bool = True,
) -> list[dict[str, Any]]:
    """:func:`pareto_front` within each stage: (label, episodes, mask -> (cost, value)).

    A successive halving trains masks for unequal episodes (those dropped early for
    fewer), so one front over every mask would set a mask trained for 6 episodes
    against one trained for 100. Each row carries its stage's ``stage`` label and
    ``episodes`` (per mask), and ``front`` says whether it is on its stage's front.
    Rows come stage by stage, in the order given.
    """
    rows: list[dict[str, Any]] = []
    for label, episodes, points in stages:
        for row in pareto_front(points, higher_is_better=higher_is_better):
            rows.append({**row, "stage": label, "episodes": int(episodes)})
    return rows


def last_front(rows: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The front of the last stage of :func:`pareto_stages`' rows (all, if unstaged)."""
    if not rows:
        return []
    last = rows[-1].get("stage")
    return [r for r in rows if r["front"] and r.get("stage") == last]
