"""The RESCO-style multi-agent traffic-signal env, a native PettingZoo ParallelEnv.

Agents are the controlled signals. Each decision step lasts ``step_length`` simulated
seconds: a signal whose action changes its green shows the yellow (green links that turn
red get ``y``) for ``yellow_length`` seconds, then the new green for the rest of the
step; a signal that keeps its green keeps it all step. Signals that are not controlled
run their own programs. An episode runs from the scenario's start to its end time
(360 decisions on ingolstadt7) and then every agent is truncated; the last ``infos``
carry the episode's metrics (:mod:`.metrics`). PettingZoo's constructors for it
(``parallel_env``, ``env``, ``raw_env``) are in :mod:`.constructors`.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
import weakref
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv  # type: ignore[import-untyped]

from tscobs.envs.tsc import metrics as metrics_mod
from tscobs.envs.tsc import observations, rewards, sumo
from tscobs.envs.tsc.failures import (
    EpisodeFailures,
    failures_by_signal,
)
from tscobs.envs.tsc.network import Scenario, scenario
from tscobs.envs.tsc.observations import VEHICLES, Measurement, Tracker
from tscobs.envs.tsc.settings import EnvSettings
from tscobs.envs.tsc.signals import build_signal
from tscobs.envs.tsc.worker import Summary
from tscobs.errors import (
    EnvStateError,
    ProblemError,
    SignalError,
    SumoWorkerError,
    TscobsError,
    UnknownNameError,
)

__all__ = ["TrafficSignalEnv"]

_LIBSUMO_OWNER: weakref.ReferenceType[TrafficSignalEnv] | None = None


class TrafficSignalEnv(ParallelEnv):  # type: ignore[misc]
    """Traffic signal control on SUMO: one agent per controlled signal.

    Args:
        map: a RESCO map name (``ingolstadt7``, ...) or a :class:`Scenario`.
        controlled: the signals to control: ``None`` for the map's RESCO ``lights``
            (every signal where that list is empty), or any list of signal ids.
        features: a preset (``resco``, ``all``, ``drq``, ``drq_norm``), group names
            joined by ``+``, or a list of group names (:mod:`.observations`).
        settings: how it simulates, observes and rewards (:class:`.EnvSettings`:
            scale, reward, seed, end_time, max_green, keep_programs, backend, gui,
            distance, cells, cell_length, tripinfo, sumo_args, failures); the
            defaults are RESCO's.
        render_mode: ``None`` or ``"human"`` (SUMO's GUI, which needs traci).
        **options: any field of :class:`.EnvSettings` by name, applied over
            ``settings`` (``TrafficSignalEnv("ingolstadt7", max_green=60)``).
    """

    metadata = {"name": "tscobs_tsc_v0", "render_modes": ["human"]}  # noqa: RUF012

    def __init__(
        self,
        map: str | Scenario = "ingolstadt7",
        controlled: Sequence[str] | None = None,
        features: str | Sequence[str] = "resco",
        settings: EnvSettings | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        chosen = EnvSettings.of(settings, options)
        if render_mode not in (None, "human"):
            raise UnknownNameError(
                f"unknown render_mode {render_mode!r}; valid: None, 'human' (SUMO's "
                "GUI)"
            )
        self.render_mode = render_mode
        if render_mode == "human":
            # PettingZoo's convention for a GUI: SUMO's own, which needs traci.
            chosen = dataclasses.replace(chosen, gui=True, backend="traci")
        self.settings = chosen
        self.scenario = _scenario_of(map, chosen.end_time)
        self.groups, self.scale = observations.resolve(features, chosen.scale)
        self.reward_fn = rewards.resolve(chosen.reward)
        self._apply(chosen)
        self._start(self._next_seed)
        self._read_signals(controlled)

    def _apply(self, chosen: EnvSettings) -> None:
        """Take the settings' values, and set up what follows from them."""
        sc = self.scenario
        if chosen.max_green is not None and chosen.max_green < sc.step_length:
            raise ProblemError(
                f"max_green must be at least the step length ({sc.step_length} s), "
                f"got {chosen.max_green}"
            )
        self.max_green = chosen.max_green
        self.keep_programs = chosen.keep_programs
        self.backend = chosen.backend
        self.gui = chosen.gui
        self.distance = chosen.distance
        self.cells = chosen.cells
        self.cell_length = chosen.cell_length
        self._widths = [g.width(self.cells) for g in self.groups]
        self._starts = [int(x) for x in np.cumsum([0, *self._widths[:-1]])]
        self._per_lane = int(sum(self._widths))
        self.collect_tripinfo = chosen.tripinfo
        self.failures = chosen.failures
        self._episode_failures: dict[str, EpisodeFailures] = {}
        self._obs_index = 0
        self.sumo_args = list(chosen.sumo_args)
        self._next_seed = int(chosen.seed)
        self._needs = frozenset().union(
            *(g.needs for g in self.groups), self.reward_fn.needs, {VEHICLES}
        )
        norms = np.concatenate([g.norms(self.cells) for g in self.groups])
        self._inv_norms = (
            1.0 / norms if self.scale == "drq_norm" else np.ones_like(norms)
        ).astype(np.float32)
        self._conn: Any = None
        self.measurements: dict[str, Measurement] = {}
        """The last decision step's reads, per agent (for controllers and metrics)."""
        self._tmp: str | None = None
        self._closed = False
        self._running = False
        self._worker: sumo.Worker | None = None

    def _read_signals(self, controlled: Sequence[str] | None) -> None:
        """Read the signals from the network once, and the agents' spaces.

        The simulation started for it is never an episode's (every reset starts its
        own), so that an episode does not depend on whether it is the env's first;
        it stays up for ``env.sumo`` until then.
        """
        sc = self.scenario
        all_ids = list(self.sumo.trafficlight.getIDList())
        wanted = list(controlled) if controlled is not None else list(sc.lights)
        if controlled is None and not wanted:
            wanted = all_ids
        unknown_ids = [tl for tl in wanted if tl not in all_ids]
        if unknown_ids:
            shown = ", ".join(all_ids[:30]) + (" ..." if len(all_ids) > 30 else "")
            self.close()
            raise SignalError(
                f"unknown signal {unknown_ids[0]!r} on {sc.name}; valid: {shown}"
            )
        if len(set(wanted)) != len(wanted):
            self.close()
            raise SignalError(f"a signal is listed twice in {wanted}")
        try:
            self.signals = {
                tl: build_signal(self._conn, tl, sc.lane_sets.get(tl)) for tl in wanted
            }
        except TscobsError:
            self.close()
            raise
        self.possible_agents = list(wanted)
        self.agents: list[str] = []
        self._trackers = {
            tl: Tracker(s, self.distance, self.cells, self.cell_length)
            for tl, s in self.signals.items()
        }
        self._obs_spaces = {
            tl: spaces.Box(
                low=0.0,
                high=np.inf,
                shape=(len(s.lanes) * self._per_lane,),
                dtype=np.float32,
            )
            for tl, s in self.signals.items()
        }
        self._act_spaces = {
            tl: spaces.Discrete(s.n_actions) for tl, s in self.signals.items()
        }
        self._requests = [
            self._trackers[tl].request(self._needs) for tl in self.possible_agents
        ]

    # -- spaces and layout -------------------------------------------------------

    def observation_space(self, agent: str) -> spaces.Box:
        """The agent's observation space (the same object on every call)."""
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        """The agent's action space: one action per green phase."""
        return self._act_spaces[agent]

    @property
    def sumo(self) -> Any:
        """The running simulation, for controllers: used like the libsumo module.

        A :class:`~.sumo.Worker` (the default backend), a traci connection, or the
        libsumo module itself (``libsumo-inprocess``).
        """
        if not self._running:
            raise EnvStateError("no simulation is running: call reset() first")
        return self._conn

    def phase(self, agent: str) -> int:
        """The agent's current green phase index."""
        return self._phase[agent]

    @property
    def feature_names(self) -> tuple[str, ...]:
        """The observed feature groups, in observation order within a lane."""
        return tuple(g.name for g in self.groups)

    def layout(self, agent: str) -> dict[str, list[int]]:
        """Group name -> the indices of its entries in the agent's flat observation."""
        per_lane = self._per_lane
        n_lanes = len(self.signals[agent].lanes)
        return {
            g.name: [
                lane * per_lane + start + k
                for lane in range(n_lanes)
                for k in range(width)
            ]
            for g, start, width in zip(
                self.groups, self._starts, self._widths, strict=True
            )
        }

    # -- simulation --------------------------------------------------------------

    def _sumo_args(self, seed: int) -> list[str]:
        tripinfo = None
        if self.collect_tripinfo:
            if self._tmp is None:
                self._tmp = tempfile.mkdtemp(prefix="tscobs-")
            tripinfo = os.path.join(self._tmp, "tripinfo.xml")
        return sumo.scenario_args(self.scenario, seed, tripinfo) + self.sumo_args

    def _start(self, seed: int) -> None:
        global _LIBSUMO_OWNER
        if self._closed:
            raise EnvStateError("this env has been closed")
        self._stop()
        if self.backend == "libsumo" and sumo.ISOLATED and not self.gui:
            if self._worker is None:
                self._worker = sumo.Worker()
            cmd = [sumo.binary("sumo"), *self._sumo_args(seed)]
            self._conn = self._worker.start(cmd)
        else:
            if self.backend in ("libsumo", sumo.INPROCESS) and not self.gui:
                owner = _LIBSUMO_OWNER() if _LIBSUMO_OWNER is not None else None
                if owner is not None and owner is not self:
                    owner._taken_over()
                _LIBSUMO_OWNER = weakref.ref(self)
            name = sumo.INPROCESS if self.backend == "libsumo" else self.backend
            self._conn, _ = sumo.start(name, self._sumo_args(seed), gui=self.gui)
        self._sim_seed = seed
        self._running = True

    def _taken_over(self) -> None:
        # libsumo runs one simulation per process: another env has started its own.
        self._running = False
        self._conn = None
        self.agents = []

    def _stop(self) -> None:
        if self._running and self._conn is not None:
            self._conn.close()
        self._running = False

    def _phase_state(self, agent: str) -> str:
        return self.signals[agent].greens[self._phase[agent]]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode; ``seed`` is SUMO's seed (else the next one in turn)."""
        if seed is not None:
            self._next_seed = int(seed)
        sumo_seed = self._next_seed
        self._next_seed += 1
        self._start(sumo_seed)
        self._episode_seed = sumo_seed
        self.agents = list(self.possible_agents)
        self._time = float(self.scenario.start_time)
        self._phase = {tl: 0 for tl in self.agents}
        self._held = {tl: 0.0 for tl in self.agents}
        self._queue_sum = 0.0
        self._queue_steps = 0
        for tracker in self._trackers.values():
            tracker.reset()
        self._obs_index = 0
        # The episode's failure schedule, from its seed alone (:mod:`.failures`).
        lanes = {tl: len(self.signals[tl].lanes) for tl in self.possible_agents}
        self._episode_failures = failures_by_signal(
            self.failures, sumo_seed, self.groups, self._widths, lanes, self.scenario
        )
        ops = []
        if not self.keep_programs:
            ops.append(
                sumo.states_op([(tl, self._phase_state(tl)) for tl in self.agents])
            )
        measurements = self._measure(self._run_and_read(ops))
        self.measurements = measurements
        obs = {tl: self._observe(tl, m) for tl, m in measurements.items()}
        self._last_obs = obs
        return obs, {tl: {} for tl in self.agents}

    def _run_and_read(
        self, ops: list[tuple[Any, ...]]
    ) -> tuple[list[Summary], list[str] | None]:
        """Run ``ops`` (``many``/``call`` requests) in order, then measure every lane.

        With the worker all of it is one batch, one round trip, and the waiting
        counters stay in the simulation's process, which answers with per-lane sums;
        every agent's lanes are measured in one go, in agent order. Under
        ``keep_programs`` the signals' states are read last, in agent order (else
        None).
        """
        conn = self._conn
        step = float(self.scenario.step_length)
        read_states = (
            "many",
            "trafficlight",
            "getRedYellowGreenState",
            [(tl,) for tl in self.possible_agents],
        )
        if isinstance(conn, sumo.Worker):
            reads: list[tuple[Any, ...]] = [("measure", self._requests, step)]
            if self.keep_programs:
                reads.append(read_states)
            values = conn.batch([*ops, *reads])
            if self.keep_programs:
                return values[-2], values[-1]
            return values[-1], None
        for op, domain, name, args in ops:
            if op == "many":
                sumo.call_many(conn, domain, name, args)
            else:
                getattr(getattr(conn, domain) if domain else conn, name)(*args)
        summaries = observations.measure_lanes(
            conn,
            self._requests,
            [self._trackers[tl].counters for tl in self.possible_agents],
            step,
        )
        states = None
        if self.keep_programs:
            states = sumo.call_many(conn, *read_states[1:])
        return summaries, states

    def _measure(
        self, reads: tuple[list[Summary], list[str] | None]
    ) -> dict[str, Measurement]:
        # Each tracker's measurement from its signal's summary.
        summaries, states = reads
        out = {}
        for k, (tl, summary) in enumerate(
            zip(self.possible_agents, summaries, strict=True)
        ):
            phase = (
                self._program_phase(tl, states[k])
                if states is not None
                else self._phase[tl]
            )
            out[tl] = self._trackers[tl].measurement(summary, phase)
        return out

    def _program_phase(self, agent: str, state: str) -> int:
        # Under its own program a signal may be in yellow; report the green it matches
        # best (its lanes' green links), for the phase features.
        greens = self.signals[agent].greens
        if state in greens:
            return greens.index(state)
        scores = [sum(a == b for a, b in zip(state, g, strict=True)) for g in greens]
        return int(np.argmax(scores))

    def _observe(self, agent: str, m: Measurement) -> np.ndarray:
        signal = self.signals[agent]
        n_lanes = len(signal.lanes)
        out = np.empty((n_lanes, self._per_lane), dtype=np.float32)
        for group, start, width in zip(
            self.groups, self._starts, self._widths, strict=True
        ):
            out[:, start : start + width] = group.compute(m, signal).reshape(
                n_lanes, width
            )
        out *= self._inv_norms
        failures = self._episode_failures.get(agent)
        if failures is not None:
            failures.apply(out, self._obs_index)
        return out.reshape(-1)

    def failed_groups(self, agent: str) -> frozenset[str]:
        """The groups with a failed lane at ``agent`` in the last observation."""
        failures = self._episode_failures.get(agent)
        if failures is None:
            return frozenset()
        return failures.failed_groups(self._obs_index)

    def failure_schedule(self) -> dict[str, dict[str, np.ndarray]]:
        """This episode's failures: agent -> group -> (n_observations x n_lanes).

        True where that lane's input of the group is failed at that observation (the
        first is the reset's); empty without a failure model.
        """
        return {tl: f.schedule() for tl, f in self._episode_failures.items()}

    def step(
        self, actions: dict[str, int]
    ) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        """Apply one action per agent and advance one decision step."""
        if not self.agents:
            raise EnvStateError("the episode is over: call reset() first")
        if not self._running:
            raise EnvStateError(
                "this env's simulation was taken over by another env in this process "
                "(in-process libsumo runs one simulation per process): use "
                "backend='libsumo' or 'traci' to run several at once"
            )
        sc = self.scenario
        ops, changed = self._signal_ops(actions)
        end = self._time + sc.step_length
        if changed:
            ops.append(
                ("call", None, "simulationStep", (self._time + sc.yellow_length,))
            )
            ops.append(sumo.states_op([(tl, self._phase_state(tl)) for tl in changed]))
        ops.append(("call", None, "simulationStep", (end,)))
        self._time = end
        self._obs_index += 1
        measurements = self._measure(self._run_and_read(ops))
        self.measurements = measurements
        obs = {tl: self._observe(tl, m) for tl, m in measurements.items()}
        self._last_obs = obs
        rew = {tl: self.reward_fn.compute(m) for tl, m in measurements.items()}
        queued = [m.queue for m in measurements.values() if m.queue is not None]
        if queued:
            self._queue_sum += float(sum(q.sum() for q in queued))
            self._queue_steps += 1
        done = self._time >= sc.end_time
        terminations = {tl: False for tl in self.agents}
        truncations = {tl: done for tl in self.agents}
        infos: dict[str, dict[str, Any]] = {tl: {} for tl in self.agents}
        if done:
            episode = self._finish()
            infos = {
                tl: {"metrics": dict(episode), "seed": self._episode_seed}
                for tl in self.agents
            }
            self.agents = []
        return obs, rew, terminations, truncations, infos

    def _signal_ops(
        self, actions: dict[str, int]
    ) -> tuple[list[tuple[Any, ...]], list[str]]:
        """The step's first requests (the yellows) and the signals whose green changes.

        The step's requests run in order and then the lanes are read: one round trip
        to the SUMO worker per decision step. Every action is checked before any is
        applied.
        """
        ops: list[tuple[Any, ...]] = []
        changed: list[str] = []
        if self.keep_programs:
            return ops, changed
        step = self.scenario.step_length
        yellows = []
        for tl, action in self._checked(actions).items():
            current = self._phase[tl]
            n = self.signals[tl].n_actions
            if (
                self.max_green is not None
                and action == current
                and n > 1
                and self._held[tl] + step > self.max_green
            ):
                action = (current + 1) % n
            if action != current:
                yellows.append((tl, self.signals[tl].yellow(current, action)))
                self._phase[tl] = action
                self._held[tl] = 0.0
                changed.append(tl)
            self._held[tl] += step
        if yellows:
            ops.append(sumo.states_op(yellows))
        return ops, changed

    def _checked(self, actions: dict[str, int]) -> dict[str, int]:
        """Each agent's action, refused unless every agent has one in its range."""
        chosen = {}
        for tl in self.agents:
            if tl not in actions:
                raise ProblemError(f"no action given for signal {tl!r}")
            action = int(actions[tl])
            n = self.signals[tl].n_actions
            if not 0 <= action < n:
                raise ProblemError(
                    f"action {action} of signal {tl!r} is not in 0..{n - 1}"
                )
            chosen[tl] = action
        return chosen

    def _finish(self) -> dict[str, float]:
        """End the simulation (writing unfinished trips) and read the metrics."""
        self._stop()
        result: dict[str, float] = {}
        if self.collect_tripinfo and self._tmp is not None:
            path = Path(self._tmp) / "tripinfo.xml"
            if path.is_file():
                result.update(metrics_mod.read_tripinfo(path))
        result["queue"] = (
            self._queue_sum / self._queue_steps if self._queue_steps else float("nan")
        )
        return result

    def stop_episode(self) -> None:
        """End the running episode now (its simulation is stopped): no agent is left.

        For cutting an episode whose return can no longer matter
        (:meth:`tscobs.problems.traffic.TrafficProblem.rollout`); the next
        :meth:`reset` starts a fresh simulation as always.
        """
        self._stop()
        self.agents = []

    def close(self) -> None:
        """Stop SUMO and remove the env's temporary files.

        A simulation whose SUMO process has died has nothing left to stop: the env
        still closes, and its worker and files are cleaned up. (A SIGTERM sent to a
        process group kills SUMO's process as it interrupts the run; the run then
        ends as interrupted, not with this close's error.)
        """
        global _LIBSUMO_OWNER
        try:
            self._stop()
        except SumoWorkerError:
            self._running = False
        self._closed = True
        if self._worker is not None:
            self._worker.shutdown()
            self._worker = None
        if _LIBSUMO_OWNER is not None and _LIBSUMO_OWNER() is self:
            _LIBSUMO_OWNER = None
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self) -> None:
        try:
            if not self._closed:
                self.close()
        except Exception:
            pass

    @property
    def state_space(self) -> spaces.Box:
        """The space of :meth:`state`: every agent's observation, concatenated."""
        size = sum(
            int(np.prod(self._obs_spaces[a].shape)) for a in self.possible_agents
        )
        return spaces.Box(low=0.0, high=np.inf, shape=(size,), dtype=np.float32)

    def state(self) -> np.ndarray:
        """The last observations of every agent, concatenated in agent order.

        For centralised critics. Raises a TscobsError before the first reset.
        """
        last = getattr(self, "_last_obs", None)
        if not last:
            raise EnvStateError("no state yet: call reset() first")
        return np.concatenate([last[a] for a in self.possible_agents])

    def render(self) -> None:
        """SUMO's GUI draws itself (``render_mode="human"``); nothing to do here."""


def _scenario_of(map: str | Scenario, end_time: int | None) -> Scenario:
    """The scenario of ``map`` (a name or a Scenario) ending at ``end_time``."""
    if isinstance(map, Scenario):
        sc = map
        if end_time is not None:
            sc = dataclasses.replace(sc, end_time=int(end_time))
    else:
        sc = scenario(map, end_time=end_time)
    sc.check_files()
    return sc
