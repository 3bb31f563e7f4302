"""How the traffic env simulates, observes and rewards: one typed, checked object.

:class:`EnvSettings` holds every option of :class:`~.traffic_env.TrafficSignalEnv`
beside the map, the controlled signals and the observed groups. It is built (and
checked) once, where the options enter: ``TrafficSignalEnv(map, settings=...)``, or the
same options as keywords (``TrafficSignalEnv(map, max_green=60)``), which are turned
into one here, with an unknown keyword refused by name.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from tscobs.envs.tsc import observations
from tscobs.envs.tsc.failures import FailureSettings
from tscobs.errors import ProblemError, UnknownNameError

__all__ = ["BACKENDS", "EnvSettings"]

BACKENDS = ("libsumo", "traci", "libsumo-inprocess")
"""How the env runs SUMO (:mod:`.sumo`)."""


@dataclass(frozen=True)
class EnvSettings:
    """The traffic env's options besides the map, the signals and the groups.

    Attributes:
        scale: ``drq_norm`` (RESCO's scaling) or ``raw``; ``None``: the preset's.
        reward: ``wait`` (minus the total wait, RESCO) or ``wait_norm``.
        seed: SUMO's seed for the first reset without a seed.
        end_time: override the scenario's end time (a shorter episode).
        max_green: seconds after which a held green is forced to the next green
            phase (a standard controller constraint; ``None``, the default, is
            RESCO's behaviour: no limit).
        keep_programs: observe but do not act: every signal runs its own program
            (the fixed-time baseline).
        backend: ``libsumo`` (default: libsumo in a fresh process per simulation,
            so that an episode depends only on its seed and actions), ``traci`` (a
            SUMO program per simulation, over a socket) or ``libsumo-inprocess`` (in
            this process, fastest, but not reproducible: see :mod:`.sumo`).
        gui: show ``sumo-gui`` (needs ``backend="traci"``).
        distance: detection distance to the next signal, metres (RESCO: 200).
        cells: cells per lane of the cell groups (``position``, ``spatial``).
        cell_length: metres per cell of the cell groups.
        tripinfo: collect the episode metrics from SUMO's tripinfo output.
        sumo_args: extra SUMO command-line arguments.
        failures: a sensor failure model (:mod:`.failures`); ``None``, the default:
            every sensor always works.
    """

    scale: str | None = None
    reward: str = "wait"
    seed: int = 0
    end_time: int | None = None
    max_green: int | None = None
    keep_programs: bool = False
    backend: str = "libsumo"
    gui: bool = False
    distance: float = observations.DETECTION_DISTANCE
    cells: int = observations.DEFAULT_CELLS
    cell_length: float = observations.DEFAULT_CELL_LENGTH
    tripinfo: bool = True
    sumo_args: tuple[str, ...] = field(default=())
    failures: FailureSettings | None = None

    def __post_init__(self) -> None:
        # Normalised once, so that every reader sees the types documented above.
        object.__setattr__(self, "sumo_args", tuple(self.sumo_args))
        object.__setattr__(self, "distance", float(self.distance))
        if int(self.cells) < 1 or float(self.cell_length) <= 0:
            raise ProblemError(
                "cells must be at least 1 and cell_length positive, got "
                f"cells={self.cells}, cell_length={self.cell_length}"
            )
        object.__setattr__(self, "cells", int(self.cells))
        object.__setattr__(self, "cell_length", float(self.cell_length))
        if self.failures is not None and not isinstance(self.failures, FailureSettings):
            raise ProblemError(
                f"failures must be a FailureSettings or None, got {self.failures!r}"
            )

    @classmethod
    def of(
        cls, settings: EnvSettings | None, options: Mapping[str, Any]
    ) -> EnvSettings:
        """``settings`` (or the defaults) with the keyword ``options`` applied.

        Raises:
            UnknownNameError: an option that is not a field, naming the valid ones.
        """
        names = [f.name for f in dataclasses.fields(cls)]
        wrong = [key for key in options if key not in names]
        if wrong:
            raise UnknownNameError(
                f"the traffic env has no option {wrong[0]!r}; valid: {', '.join(names)}"
            )
        base = settings if settings is not None else cls()
        return dataclasses.replace(base, **options) if options else base
