"""Baseline controllers, and ``simulate``: one episode under a controller, its metrics.

* ``fixed``: every signal runs the network's own program (fixed time);
* ``max-pressure``: each step, the green whose served movements have the largest total
  pressure, pressure being vehicles on the inbound lane minus vehicles on the outbound
  lane of each green link (Varaiya's max-pressure over SUMO's lane counts);
* ``greedy``: the green serving the most queued vehicles (RESCO's queue: observed
  vehicles with a waiting counter);
* ``random``: a uniformly random green each step (seeded).

Ties keep the current green.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from tscobs.envs.tsc import sumo
from tscobs.envs.tsc.traffic_env import TrafficSignalEnv
from tscobs.errors import UnknownNameError, unknown

__all__ = ["CONTROLLERS", "simulate"]

Controller = Callable[[TrafficSignalEnv, np.random.Generator], dict[str, int]]


def _prefer_current(scores: np.ndarray, current: int) -> int:
    best = float(np.max(scores))
    return current if scores[current] >= best else int(np.argmax(scores))


def _max_pressure(env: TrafficSignalEnv, rng: np.random.Generator) -> dict[str, int]:
    conn = env.sumo
    actions = {}
    for tl in env.agents:
        signal = env.signals[tl]
        # The lanes in first-seen order: the reads are made in a fixed order.
        lanes = list(
            dict.fromkeys(lane for _, a, b in signal.movements for lane in (a, b))
        )
        counts = sumo.call_many(
            conn, "lane", "getLastStepVehicleNumber", [(lane,) for lane in lanes]
        )
        n = dict(zip(lanes, counts, strict=True))
        pressure = np.array(
            [
                sum(n[a] - n[b] for i, a, b in signal.movements if state[i] in "gG")
                for state in signal.greens
            ],
            dtype=np.float64,
        )
        actions[tl] = _prefer_current(pressure, env.phase(tl))
    return actions


def _greedy(env: TrafficSignalEnv, rng: np.random.Generator) -> dict[str, int]:
    actions = {}
    for tl in env.agents:
        queue = env.measurements[tl].queue
        assert queue is not None
        served = env.signals[tl].lane_green.astype(np.float64) @ queue
        actions[tl] = _prefer_current(served, env.phase(tl))
    return actions


def _random(env: TrafficSignalEnv, rng: np.random.Generator) -> dict[str, int]:
    return {tl: int(rng.integers(env.signals[tl].n_actions)) for tl in env.agents}


def _fixed(env: TrafficSignalEnv, rng: np.random.Generator) -> dict[str, int]:
    return {}


CONTROLLERS: dict[str, Controller] = {
    "fixed": _fixed,
    "max-pressure": _max_pressure,
    "greedy": _greedy,
    "random": _random,
}
"""The baseline controllers by name."""


def simulate(
    map: str = "ingolstadt7",
    controller: str = "fixed",
    seed: int = 0,
    *,
    controlled: Sequence[str] | None = None,
    end_time: int | None = None,
    **env_options: Any,
) -> dict[str, float]:
    """Run one episode under a baseline controller.

    Args:
        map: a RESCO map name (or a Scenario).
        controller: ``fixed``, ``max-pressure``, ``greedy`` or ``random``.
        seed: SUMO's seed (and the random controller's).
        controlled: the signals to control (default: the map's RESCO lights).
        end_time: override the episode's end.
        env_options: further :class:`TrafficSignalEnv` options.

    Returns:
        The episode's metrics (:mod:`.metrics`) and ``return``, the summed reward of
        all controlled signals.
    """
    if controller not in CONTROLLERS:
        raise UnknownNameError(unknown("controller", controller, list(CONTROLLERS)))
    act = CONTROLLERS[controller]
    env = TrafficSignalEnv(
        map,
        controlled,
        seed=seed,
        end_time=end_time,
        keep_programs=controller == "fixed",
        **env_options,
    )
    rng = np.random.default_rng(seed)
    try:
        env.reset(seed=seed)
        total = 0.0
        infos: dict[str, dict[str, Any]] = {}
        while env.agents:
            _, rewards, _, _, infos = env.step(act(env, rng))
            total += sum(rewards.values())
        result = dict(next(iter(infos.values()))["metrics"]) if infos else {}
        result["return"] = total
        return result
    finally:
        env.close()
