"""Traffic signal control on SUMO, in the style of the RESCO benchmark.

``parallel_env(map="ingolstadt7", ...)`` makes the PettingZoo env; SUMO is imported and
started only when an env is made.
"""

from tscobs.envs.tsc.env import TrafficSignalEnv, parallel_env
from tscobs.envs.tsc.network import Scenario, custom, maps, scenario

__all__ = ["Scenario", "TrafficSignalEnv", "custom", "maps", "parallel_env", "scenario"]
