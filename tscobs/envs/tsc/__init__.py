"""Traffic signal control on SUMO, in the style of the RESCO benchmark.

``parallel_env(map="ingolstadt7", ...)`` makes the PettingZoo env (``env(...)`` and
``raw_env(...)`` the AEC one); SUMO is imported and
started only when an env is made.
"""

from tscobs.envs.tsc.env import TrafficSignalEnv, env, parallel_env, raw_env
from tscobs.envs.tsc.network import Scenario, custom, maps, scenario

__all__ = [
    "Scenario",
    "TrafficSignalEnv",
    "custom",
    "env",
    "maps",
    "parallel_env",
    "raw_env",
    "scenario",
]
