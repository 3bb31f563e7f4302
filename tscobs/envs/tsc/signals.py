"""A controlled signal: its green phases (the actions), its lanes, its yellows.

Following RESCO, the actions of a signal are the phases of its program that contain no
``y`` and at least one ``g``/``G``. On a change from green i to green j, every link that
is green in i and red (``r``/``s``) in j shows ``y`` for the yellow time; the others
keep their state from i.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tscobs.errors import SignalError

__all__ = ["Signal", "SignalError", "build_signal", "yellow_state"]


def yellow_state(current: str, new: str) -> str:
    """The yellow shown between green states ``current`` and ``new`` (RESCO's rule)."""
    return "".join(
        "y" if a in "Gg" and b in "rs" else a for a, b in zip(current, new, strict=True)
    )


@dataclass(frozen=True)
class Signal:
    """One controlled traffic signal.

    Attributes:
        id: the SUMO traffic-light id.
        greens: the green phase states, in program order: action i sets greens[i].
        lanes: the observed inbound lanes, in RESCO's lane-set order (deduplicated),
            or in controlled-link order for signals without lane sets.
        links: per lane, the (link index, outgoing lane) pairs controlled from it.
        lane_green: (n_greens x n_lanes) whether a lane has a green link in phase i.
        movements: every controlled link as (link index, inbound lane, outbound lane).
    """

    id: str
    greens: tuple[str, ...]
    lanes: tuple[str, ...]
    links: tuple[tuple[tuple[int, str], ...], ...]
    lane_green: np.ndarray
    movements: tuple[tuple[int, str, str], ...] = ()

    @property
    def n_actions(self) -> int:
        """The number of green phases."""
        return len(self.greens)

    def yellow(self, i: int, j: int) -> str:
        """The yellow state from green ``i`` to green ``j``."""
        return yellow_state(self.greens[i], self.greens[j])


def build_signal(
    conn: Any, tl_id: str, lane_sets: dict[str, list[str]] | None = None
) -> Signal:
    """Read a signal's program and links from a running simulation.

    Args:
        conn: libsumo or a traci connection.
        tl_id: the traffic-light id.
        lane_sets: RESCO's movements -> lanes for this signal, if known.
    """
    program = conn.trafficlight.getProgram(tl_id)
    logics = conn.trafficlight.getAllProgramLogics(tl_id)
    logic = next((lg for lg in logics if lg.programID == program), logics[0])
    greens = tuple(
        p.state
        for p in logic.phases
        if "y" not in p.state and any(c in "gG" for c in p.state)
    )
    if not greens:
        raise SignalError(f"signal {tl_id!r} has no green phase to choose from")
    controlled = conn.trafficlight.getControlledLinks(tl_id)
    by_lane: dict[str, list[tuple[int, str]]] = {}
    movements = []
    for index, link_group in enumerate(controlled):
        for link in link_group:
            by_lane.setdefault(link[0], []).append((index, link[1]))
            movements.append((index, link[0], link[1]))
    if lane_sets:
        lanes = list(dict.fromkeys(lane for ls in lane_sets.values() for lane in ls))
        known = set(conn.lane.getIDList())
        missing = [lane for lane in lanes if lane not in known]
        if missing:
            raise SignalError(
                f"signal {tl_id!r}: lanes {', '.join(missing)} are not in the network"
            )
    else:
        lanes = list(by_lane)
    links = tuple(tuple(by_lane.get(lane, [])) for lane in lanes)
    lane_green = np.array(
        [
            [any(state[i] in "gG" for i, _ in lane_links) for lane_links in links]
            for state in greens
        ],
        dtype=bool,
    ).reshape(len(greens), len(lanes))
    return Signal(tl_id, greens, tuple(lanes), links, lane_green, tuple(movements))
