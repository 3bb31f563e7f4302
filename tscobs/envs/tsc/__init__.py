"""Traffic signal control on SUMO, in the style of the RESCO benchmark.

``parallel_env(map="ingolstadt7", ...)`` makes the PettingZoo env (``env(...)`` and
``raw_env(...)`` the AEC one); SUMO is imported and started only when an env is made.

The traffic room: the env (:mod:`.network`, :mod:`.signals`, :mod:`.observations` with
each feature group and the sensors that can provide it, :mod:`.rewards`,
:mod:`.metrics`, :mod:`.controllers`, :mod:`.traffic_env` and PettingZoo's
:mod:`.constructors`). It knows nothing of the engine; the studies that use both
(sensor costs, the literature's spaces) are in :mod:`tscobs.studies`. Names are
imported on first use, so that importing a light module of this package
(observations) loads neither PettingZoo nor SUMO.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tscobs.lazy import lazy_names

if TYPE_CHECKING:
    from tscobs.envs.tsc.constructors import env, parallel_env, raw_env
    from tscobs.envs.tsc.network import Clock, Scenario, custom, maps, scenario
    from tscobs.envs.tsc.settings import EnvSettings
    from tscobs.envs.tsc.traffic_env import TrafficSignalEnv

__all__ = [
    "Clock",
    "EnvSettings",
    "Scenario",
    "TrafficSignalEnv",
    "custom",
    "env",
    "maps",
    "parallel_env",
    "raw_env",
    "scenario",
]

_HOMES = {
    "EnvSettings": "tscobs.envs.tsc.settings",
    "TrafficSignalEnv": "tscobs.envs.tsc.traffic_env",
    "env": "tscobs.envs.tsc.constructors",
    "parallel_env": "tscobs.envs.tsc.constructors",
    "raw_env": "tscobs.envs.tsc.constructors",
    "Clock": "tscobs.envs.tsc.network",
    "Scenario": "tscobs.envs.tsc.network",
    "custom": "tscobs.envs.tsc.network",
    "maps": "tscobs.envs.tsc.network",
    "scenario": "tscobs.envs.tsc.network",
}

lazy_names(__name__, _HOMES)
