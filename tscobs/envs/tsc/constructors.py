"""PettingZoo's constructors of the traffic env: ``parallel_env``, ``env``, ``raw_env``.

:func:`parallel_env` makes a :class:`~tscobs.envs.tsc.traffic_env.TrafficSignalEnv`
for a RESCO map or for any ``net`` + ``routes`` files; :func:`raw_env` and :func:`env`
make the AEC form of it (agents act one after another).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from tscobs.envs.tsc.network import Clock, Scenario, custom
from tscobs.envs.tsc.traffic_env import TrafficSignalEnv
from tscobs.errors import ScenarioError

__all__ = ["env", "parallel_env", "raw_env"]


def raw_env(**kwargs: Any) -> Any:
    """The traffic env as a PettingZoo AEC env (agents act one after another).

    Made from :func:`parallel_env` (same options) with PettingZoo's converter.
    """
    from pettingzoo.utils.conversions import (  # type: ignore[import-untyped]
        parallel_to_aec,
    )

    return parallel_to_aec(parallel_env(**kwargs))


def env(**kwargs: Any) -> Any:
    """PettingZoo's usual AEC constructor: :func:`raw_env` (order-enforced)."""
    return raw_env(**kwargs)


def parallel_env(
    map: str | Scenario = "ingolstadt7",
    controlled: Sequence[str] | None = None,
    features: str | Sequence[str] = "resco",
    *,
    net: str | os.PathLike[str] | None = None,
    routes: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None = None,
    **options: Any,
) -> TrafficSignalEnv:
    """Make the traffic env for a RESCO map, or for any ``net`` + ``routes`` files.

    Example:
        ``parallel_env(map="ingolstadt7", features="phase+wait+queue")``;
        ``parallel_env(net="my.net.xml", routes="my.rou.xml", end_time=1800)``.

    With ``net`` and ``routes``, the options ``step_length`` (10), ``yellow_length``
    (3), ``start_time`` (0) and ``end_time`` (3600) shape the scenario. Every other
    option is the env's (:class:`~.settings.EnvSettings`: ``reward``, ``seed``,
    ``max_green``, ...; see :class:`TrafficSignalEnv`).
    """
    if net is not None or routes is not None:
        map = _custom_scenario(net, routes, options)
    return TrafficSignalEnv(map, controlled, features, **options)


def _custom_scenario(
    net: str | os.PathLike[str] | None,
    routes: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None,
    options: dict[str, Any],
) -> Scenario:
    """The scenario of ``net`` and ``routes``; takes its own keys out of ``options``."""
    if net is None or routes is None:
        raise ScenarioError("give both net and routes for a custom scenario")
    route_list = [routes] if isinstance(routes, (str, os.PathLike)) else list(routes)
    end_time = options.pop("end_time", None)
    clock = Clock(
        step_length=options.pop("step_length", 10),
        yellow_length=options.pop("yellow_length", 3),
        start_time=options.pop("start_time", 0),
    )
    return custom(
        net,
        route_list,
        end_time=end_time if end_time is not None else 3600,
        clock=clock,
    )
