"""Per-lane feature groups: a registry, RESCO's definitions, and the reads they need.

Most groups give one number per observed lane of a signal; the cell groups
(``position``, ``spatial``) give one or two numbers per cell of the lane. An agent's
observation is the flat concatenation, lane by lane, of the selected groups: for lanes
l1, l2 and groups (phase, queue) it is ``[phase(l1), queue(l1), phase(l2), queue(l2)]``;
:meth:`TrafficSignalEnv.layout` gives each group's indices.

RESCO's definitions (``Signal.observe`` and ``states.drq`` in its sources):

* a vehicle is *observed* when it is on one of the signal's lanes and its next traffic
  light (``vehicle.getNextTLS``) is at most 200 m ahead;
* each signal keeps its own waiting counter per vehicle: when SUMO first reports an
  observed vehicle waiting (its waiting time > 0, i.e. it went below 0.1 m/s) the
  counter starts at SUMO's waiting time; after that it grows by the step length at every
  observation, moving or not, until the vehicle is no longer observed by the signal;
* ``queue`` = observed vehicles with a counter > 0, ``approach`` = those with none,
  ``wait`` = the sum of the counters, ``speed`` = the sum of the observed speeds;
* ``drq_norm`` scaling divides approach, wait and queue by 28 and speed by 20 * 28.

``phase`` here is an indicator that the lane has a green link now. RESCO's own drq state
instead sets 1 on the lane whose *index in the lane list* equals the current phase index
(a quirk: it is not a one-hot of the phase and it says nothing about the lane); that
quirk is the group ``drq_phase``, used by the ``drq`` and ``drq_norm`` presets that
reproduce RESCO's state exactly.

The cell groups cut the lane's last ``cells * cell_length`` metres before the stop line
into cells (by default 20 cells of 10 m, the 200 m detection range), cell 0 nearest the
line, and place each observed vehicle by its front's distance to the line:

* ``position``: vehicles per cell (the DTSE-style discretised positions of the
  literature's "position" features);
* ``spatial``: an image-like lane x cell matrix of presence (0/1 per cell) and the mean
  speed in the cell (m/s; divided by 20 under ``drq_norm``), flattened per lane as
  ``[presence(c0..), speed(c0..)]``.

A new group is a new :class:`FeatureGroup` passed to :func:`register`; the env needs no
change.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tscobs.envs.tsc.signals import Signal
from tscobs.envs.tsc.worker import MeasureRequest, Summary, measure_lanes, read_lanes
from tscobs.errors import UnknownNameError, unknown

__all__ = [
    "DETECTION_DISTANCE",
    "GROUPS",
    "PRESETS",
    "FeatureGroup",
    "Measurement",
    "Tracker",
    "measure_lanes",
    "read_lanes",
    "register",
    "resolve",
]

DETECTION_DISTANCE = 200.0
"""Metres to the next traffic light within which a vehicle is observed (RESCO)."""

VEHICLES = "vehicles"
SPEED = "speed"
OCCUPANCY = "occupancy"
CELLS = "cells"

DEFAULT_CELLS = 20
"""Cells per lane of the cell groups."""
DEFAULT_CELL_LENGTH = 10.0
"""Metres per cell of the cell groups."""


@dataclass
class Measurement:
    """What was read for one signal at one decision step: per-lane arrays (n_lanes,).

    Only the arrays the selected groups and the reward need are filled; the others
    stay ``None``.
    """

    phase: int
    approach: np.ndarray | None = None
    queue: np.ndarray | None = None
    wait: np.ndarray | None = None
    speed: np.ndarray | None = None
    occupancy: np.ndarray | None = None
    cells: np.ndarray | None = None
    """(n_lanes x n_cells) observed vehicles per cell."""
    cell_speed: np.ndarray | None = None
    """(n_lanes x n_cells) summed speed of the vehicles per cell (m/s)."""
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class FeatureGroup:
    """A per-lane feature group.

    Attributes:
        name: the group's name (a mask token).
        compute: (measurement, signal) -> raw values, (n_lanes,) for a group of one
            value per lane, else (n_lanes x width).
        needs: the reads it needs: ``vehicles`` (observed vehicles and their waiting
            counters), ``speed``, ``occupancy``, ``cells`` (vehicles per cell).
        norm: the ``drq_norm`` divisor (1 for none); for a cell group, one divisor
            per channel.
        sensor: what a real sensor would have to measure to provide it.
        per_cell: 0 for one value per lane, else the channels per cell (the group
            gives ``per_cell * cells`` values per lane).
        sensors: the kinds of sensor that can provide it (names of
            :data:`tscobs.studies.costs.SENSOR_PRICES`); none for a group the
            controller knows itself (free). The default sensor costs derive from
            these.
    """

    name: str
    compute: Callable[[Measurement, Signal], np.ndarray]
    needs: frozenset[str]
    norm: float | tuple[float, ...]
    sensor: str
    per_cell: int = 0
    sensors: tuple[str, ...] = ()

    def width(self, cells: int = DEFAULT_CELLS) -> int:
        """Values per lane."""
        return self.per_cell * cells if self.per_cell else 1

    def norms(self, cells: int = DEFAULT_CELLS) -> np.ndarray:
        """The ``drq_norm`` divisor of each of the group's values in a lane."""
        channels = self.norm if isinstance(self.norm, tuple) else (self.norm,)
        if self.per_cell:
            if len(channels) == 1:
                channels = channels * self.per_cell
            return np.repeat(np.asarray(channels, dtype=np.float64), cells)
        return np.asarray(channels[:1], dtype=np.float64)


def _get(m: Measurement, attr: str) -> np.ndarray:
    value = getattr(m, attr)
    assert value is not None, f"{attr} was not read"
    return np.asarray(value, dtype=np.float64)


GROUPS: dict[str, FeatureGroup] = {}
"""The registry: group name -> definition."""


def register(group: FeatureGroup) -> FeatureGroup:
    """Add a feature group to the registry (replacing one of the same name)."""
    GROUPS[group.name] = group
    return group


register(
    FeatureGroup(
        "phase",
        lambda m, s: s.lane_green[m.phase].astype(np.float64),
        frozenset(),
        1.0,
        "the controller's own state: which lanes have green (no sensor)",
    )
)
register(
    FeatureGroup(
        "drq_phase",
        lambda m, s: (np.arange(len(s.lanes)) == m.phase).astype(np.float64),
        frozenset(),
        1.0,
        "RESCO's drq phase quirk: 1 on the lane whose index is the phase index",
    )
)
register(
    FeatureGroup(
        "approach",
        lambda m, s: _get(m, "approach"),
        frozenset({VEHICLES}),
        28.0,
        "moving vehicles within 200 m of the stop line (camera, radar or probe data)",
        sensors=("radar", "camera"),
    )
)
register(
    FeatureGroup(
        "wait",
        lambda m, s: _get(m, "wait"),
        frozenset({VEHICLES}),
        28.0,
        "accumulated waiting time of stopped vehicles within 200 m (camera tracking)",
        sensors=("camera",),
    )
)
register(
    FeatureGroup(
        "queue",
        lambda m, s: _get(m, "queue"),
        frozenset({VEHICLES}),
        28.0,
        "stopped (waiting) vehicles within 200 m (camera, radar or a chain of loops)",
        sensors=("loop", "radar", "camera"),
    )
)
register(
    FeatureGroup(
        "speed",
        lambda m, s: _get(m, "speed"),
        frozenset({VEHICLES, SPEED}),
        20.0 * 28.0,
        "sum of the speeds of vehicles within 200 m (radar or camera)",
        sensors=("radar", "camera"),
    )
)
register(
    FeatureGroup(
        "occupancy",
        lambda m, s: _get(m, "occupancy"),
        frozenset({OCCUPANCY}),
        1.0,
        "share of the lane's length covered by vehicles (SUMO's lane occupancy, 0..1; "
        "a long loop detector or a camera)",
        sensors=("loop", "radar", "camera"),
    )
)


def _spatial(m: Measurement, s: Signal) -> np.ndarray:
    count = _get(m, "cells")
    total = _get(m, "cell_speed")
    mean = np.divide(total, count, out=np.zeros_like(total), where=count > 0)
    return np.concatenate([(count > 0).astype(np.float64), mean], axis=1)


register(
    FeatureGroup(
        "position",
        lambda m, s: _get(m, "cells"),
        frozenset({VEHICLES, CELLS}),
        1.0,
        "each vehicle's position along the lane, per cell from the stop line "
        "(a camera that tracks vehicles, or connected-vehicle data)",
        per_cell=1,
        sensors=("camera",),
    )
)
register(
    FeatureGroup(
        "spatial",
        _spatial,
        frozenset({VEHICLES, CELLS, SPEED}),
        (1.0, 20.0),
        "an image of the approach: presence and speed per cell (a camera that "
        "tracks each vehicle's position and speed)",
        per_cell=2,
        sensors=("camera",),
    )
)

RESCO_GROUPS = ("phase", "approach", "wait", "queue", "speed")
"""RESCO's five groups: the default feature space of the traffic problems."""
PRESETS: dict[str, tuple[tuple[str, ...], str]] = {
    "resco": (RESCO_GROUPS, "drq_norm"),
    "all": ((*RESCO_GROUPS, "occupancy"), "drq_norm"),
    "drq": (("drq_phase", "approach", "wait", "queue", "speed"), "raw"),
    "drq_norm": (("drq_phase", "approach", "wait", "queue", "speed"), "drq_norm"),
}
"""Named feature sets: groups and their scaling."""

SCALES = ("drq_norm", "raw")


def resolve(
    features: str | Sequence[str], scale: str | None = None
) -> tuple[tuple[FeatureGroup, ...], str]:
    """The feature groups and scaling for a preset name or a list of group names.

    Raises:
        UnknownNameError: an unknown preset, group or scale (listing the valid ones).
    """
    if isinstance(features, str):
        if features in PRESETS:
            names, default_scale = PRESETS[features]
        else:
            names, default_scale = (
                tuple(p.strip() for p in features.split("+")),
                "drq_norm",
            )
    else:
        names, default_scale = tuple(features), "drq_norm"
    chosen = scale or default_scale
    if chosen not in SCALES:
        raise UnknownNameError(unknown("scale", chosen, SCALES))
    groups = []
    for name in names:
        if name not in GROUPS:
            raise UnknownNameError(
                unknown(
                    "feature group",
                    name,
                    [*GROUPS, *(f"{p} (preset)" for p in PRESETS)],
                )
            )
        groups.append(GROUPS[name])
    if not groups:
        raise UnknownNameError("no feature group selected")
    if len({g.name for g in groups}) != len(groups):
        raise UnknownNameError(f"feature groups listed twice in {list(names)}")
    return tuple(groups), chosen


class Tracker:
    """One signal's lanes and RESCO's waiting counters (:func:`measure_lanes`).

    The isolated backend keeps the counters in the simulation's process and sends a
    :data:`Summary` per step; in-process backends keep them here, in
    :attr:`counters`. Either way :meth:`measurement` turns the summary into a
    :class:`Measurement`.

    Args:
        signal: the signal.
        distance: detection distance to the next traffic light, metres.
        cells: cells per lane of the cell groups.
        cell_length: metres per cell.
    """

    def __init__(
        self,
        signal: Signal,
        distance: float = DETECTION_DISTANCE,
        cells: int = DEFAULT_CELLS,
        cell_length: float = DEFAULT_CELL_LENGTH,
    ) -> None:
        self.signal = signal
        self.distance = distance
        self.cells = int(cells)
        self.cell_length = float(cell_length)
        self.counters: dict[str, float] = {}

    def reset(self) -> None:
        """Forget every vehicle (a new episode)."""
        self.counters = {}

    def request(self, needs: frozenset[str]) -> MeasureRequest:
        """What :func:`measure_lanes` must measure for ``needs`` on the lanes."""
        return (
            tuple(self.signal.lanes),
            float(self.distance),
            VEHICLES in needs,
            SPEED in needs,
            OCCUPANCY in needs,
            self.cells if CELLS in needs else 0,
            self.cell_length,
        )

    def measure(
        self, conn: Any, phase: int, step_length: float, needs: frozenset[str]
    ) -> Measurement:
        """Read what ``needs`` asks for, here; update :attr:`counters`."""
        request = self.request(needs)
        summary = measure_lanes(conn, [request], [self.counters], step_length)[0]
        return self.measurement(summary, phase)

    def measurement(self, summary: Summary, phase: int) -> Measurement:
        """The :class:`Measurement` of one step's :data:`Summary` of these lanes."""
        occupancy, approach, queue, wait, speed, cells, cell_speed = summary
        m = Measurement(phase=phase)
        if occupancy is not None:
            m.occupancy = np.array(occupancy, dtype=np.float64)
        if approach is None:
            return m
        m.approach = np.array(approach)
        m.queue = np.array(queue)
        m.wait = np.array(wait)
        if speed is not None:
            m.speed = np.array(speed)
        if cells is not None:
            shape = (len(self.signal.lanes), self.cells)
            m.cells = np.array(cells).reshape(shape)
            m.cell_speed = np.array(cell_speed).reshape(shape)
        return m
