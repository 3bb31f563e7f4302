"""Traffic signal control on SUMO, in the style of the RESCO benchmark.

``parallel_env(map="ingolstadt7", ...)`` makes the PettingZoo env (``env(...)`` and
``raw_env(...)`` the AEC one); SUMO is imported and started only when an env is made.

The traffic room: the env (:mod:`.network`, :mod:`.signals`, :mod:`.observations` with
each feature group and the sensors that can provide it, :mod:`.rewards`,
:mod:`.metrics`, :mod:`.controllers`, :mod:`.env`) and the traffic-only studies
(:mod:`.costs`: what a mask costs in sensors; :mod:`.literature`: the literature's
observation spaces side by side). Names are imported on first use, so that importing
a light module of this package (costs, observations) loads neither PettingZoo nor SUMO.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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

_HOMES = {
    "TrafficSignalEnv": "tscobs.envs.tsc.env",
    "env": "tscobs.envs.tsc.env",
    "parallel_env": "tscobs.envs.tsc.env",
    "raw_env": "tscobs.envs.tsc.env",
    "Scenario": "tscobs.envs.tsc.network",
    "custom": "tscobs.envs.tsc.network",
    "maps": "tscobs.envs.tsc.network",
    "scenario": "tscobs.envs.tsc.network",
}


def __getattr__(name: str) -> Any:
    """Import a public name on first use (PEP 562)."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


class _Package(types.ModuleType):
    """The package module: ``tscobs.envs.tsc.env`` stays the function.

    The import system sets a package's attribute to a submodule it loads, so loading
    the module :mod:`tscobs.envs.tsc.env` would hide the function of the same name.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _HOMES and isinstance(value, types.ModuleType):
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
