"""The traffic Problem: one random policy per controlled intersection, on the SUMO env.

Each controlled signal gets its own random policy, sized to its own masked observation
(its lanes times the selected groups) and its own number of green phases. Policy k of
agent i is drawn from the experiment seed keyed by (k, i), for the agent's *full*
observation, and the rows of excluded groups are dropped: policy k has the same weights
for a group under every mask (common random numbers). Rollout r of policy k runs SUMO
with the seed keyed by (k, r). A rollout's return is the episode's summed reward over
all agents (minus the total wait, for RESCO's ``wait`` reward); the episode's metrics
(average delay, waiting time per vehicle, trip time, queue, trips) come with it.

The env lives in the process that rolls out (libsumo runs one simulation per process)
and is kept between tasks; it is made on first use.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tscobs import seeding
from tscobs.envs.tsc.observations import RESCO_GROUPS
from tscobs.errors import ProblemError
from tscobs.features import FeatureSpace, Mask, MaskLike
from tscobs.problems.base import CuttableProblem, Rollouts, TrainableProblem
from tscobs.problems.options import TrafficOptions
from tscobs.problems.policies import PolicyFamily, make_policy
from tscobs.problems.training import Step, TrainingEnv

__all__ = [
    "METRICS",
    "TrafficProblem",
    "TrafficTrainingEnv",
    "controlled_ids",
    "option_failures",
]

METRICS = ("delay", "waiting_time", "trip_time", "queue", "trips")
"""The episode metrics stored with each rollout."""

NONPOSITIVE_REWARDS = ("wait", "wait_norm")
"""The env's rewards that are never positive (minus waiting time)."""


def controlled_ids(text: str) -> list[str]:
    """The signal ids of ``controlled`` (ids separated by commas; "": none).

    Raises:
        ProblemError: an empty id (``a,,b``).
    """
    if not text.strip():
        return []
    ids = [c.strip() for c in text.split(",")]
    if not all(ids):
        raise ProblemError(
            f"controlled={text!r} has an empty signal id; give ids separated "
            "by commas, e.g. controlled=ID1,ID2"
        )
    return ids


def option_failures(options: TrafficOptions) -> Any:
    """The failure model of ``options`` (``None``: off), checked against its groups.

    Raises:
        ProblemError: a failure option that cannot be (one line).
    """
    from tscobs.envs.tsc.failures import failure_settings
    from tscobs.envs.tsc.observations import GROUPS

    names = _names(options.groups)
    return failure_settings(
        options.failure_rate,
        options.failure_minutes,
        options.failure_mode,
        options.failure_noise,
        _names(options.failure_groups),
        [(g, bool(GROUPS[g].sensors)) for g in names if g in GROUPS],
    )


def _names(joined: str) -> list[str]:
    """The group names of ``a+b``."""
    return [g.strip() for g in joined.split("+") if g.strip()]


@dataclass(frozen=True)
class _Settings:
    """What the constructor sets, in its old keywords' terms (``None``: the default).

    Built from :class:`~tscobs.problems.options.TrafficOptions` (:meth:`of`) or, for
    one more release, from the old keywords, as they were given.
    """

    groups: Sequence[str] = RESCO_GROUPS
    controlled: Sequence[str] | None = None
    policy: str | PolicyFamily = "linear"
    policy_options: Mapping[str, Any] | None = None
    end_time: int | None = None
    max_green: int | None = None
    scale: str | None = None
    cells: int | None = None
    cell_length: float | None = None
    standardize: int = 0
    balance: bool = False
    failures: Any = None

    @classmethod
    def of(cls, o: TrafficOptions) -> _Settings:
        """The settings of the problem options ``o`` (as ``tscobs -o`` gives them)."""
        return cls(
            _names(o.groups),
            controlled_ids(o.controlled) or None,
            o.policy,
            o.policy_options,
            o.end_time or None,
            o.max_green or None,
            o.scale,
            o.cells,
            o.cell_length,
            o.standardize,
            o.balance,
            option_failures(o),
        )


_POSITIONAL = ("groups", "controlled", "policy")
"""The constructor's old positional parameters after ``map``."""


def _settings(
    options: TrafficOptions | None, legacy: tuple[Any, ...], old: dict[str, Any]
) -> _Settings:
    """The settings of a call: from ``options``, else from the old form (warned)."""
    from tscobs.legacy import OldForm

    if options is not None and not isinstance(options, TrafficOptions):
        legacy, options = (options, *legacy), None  # the old form's groups
    form = OldForm(
        "TrafficProblem",
        {"options": tuple(f.name for f in dataclasses.fields(_Settings))},
        {"options": "TrafficProblem(map, TrafficOptions(...), reward=..., name=...)"},
        _POSITIONAL,
        before=1,
    )
    given = form.read(legacy, old, {"options": options}, stacklevel=4)["options"]
    return _Settings.of(options) if options is not None else _Settings(**given)


class TrafficProblem(CuttableProblem, TrainableProblem):
    """Random-policy rollouts on the traffic env.

    Args:
        map: a RESCO map name or a :class:`~tscobs.envs.tsc.network.Scenario`.
        options: the problem options
            (:class:`~tscobs.problems.options.TrafficOptions`: the groups searched
            over, the controlled signals, the random policy family and its options,
            the horizon, ``max_green``, the scaling, the cells, standardization and
            the sensor failure model), as ``make_problem`` takes them. ``None``: the
            defaults, with the scaling recorded as not given (the config, and so
            the stores' fingerprints, of the problems made so before).
        reward: the env's reward (``wait`` or ``wait_norm``).
        name: a short name for reports (default: the map's).
        *legacy: the old form's ``groups``, ``controlled`` and ``policy``.
        **old: the old form's keywords (``groups``, ``controlled``, ``policy``,
            ``policy_options``, ``end_time``, ``max_green``, ``scale``, ``cells``,
            ``cell_length``, ``standardize``, ``balance`` and ``failures``: a
            :class:`~tscobs.envs.tsc.failures.FailureSettings`), which work for one
            more release, with a DeprecationWarning.

    Example:
        >>> from tscobs.problems.options import TrafficOptions
        >>> problem = TrafficProblem("ingolstadt7", TrafficOptions(groups="phase+wait"))
        >>> problem.space.groups
        ('phase', 'wait')

    Attributes:
        version: the trajectory version of the traffic env, part of the store's
            fingerprint.
    """

    kind = "traffic"
    """The kind of problem (:func:`tscobs.problems.base.problem_kind`)."""
    episode_metrics = ("delay", "waiting_time", "trip_time", "queue")
    """The episode metrics its training logs hold besides the return."""

    trains_empty_mask = False
    """A traffic agent must observe some group (:meth:`training_env`)."""

    version = 1
    """Bump whenever a change to the env, observations, rewards or metrics changes
    what a seed gives; stored rollouts of the old version are then not reused
    (docs/reliability.md)."""

    def __init__(
        self,
        map: Any = "ingolstadt7",
        options: TrafficOptions | None = None,
        *legacy: Any,
        reward: str = "wait",
        name: str | None = None,
        **old: Any,
    ) -> None:
        from tscobs.envs.tsc.network import Scenario, scenario

        settings = _settings(options, legacy, old)
        self._set_inputs(settings)
        self._set_features(map, settings)
        self.controlled = (
            tuple(settings.controlled) if settings.controlled is not None else None
        )
        self.policy = make_policy(
            settings.policy, **dict(settings.policy_options or {})
        )
        self.end_time = settings.end_time
        self.max_green = settings.max_green
        self.scale = settings.scale
        self.reward = reward
        sc = map if isinstance(map, Scenario) else scenario(map, end_time=self.end_time)
        self._scenario_config = sc.config()
        self._files = (sc.net, *sc.routes)
        self._name = name or sc.name
        self._env: Any = None

    def _set_inputs(self, settings: _Settings) -> None:
        """The failure model and the random policies' standardization."""
        from tscobs.envs.tsc.failures import FailureSettings
        from tscobs.problems.standardize import check_pilot_episodes

        failures = settings.failures
        if failures is not None and not isinstance(failures, FailureSettings):
            raise ProblemError(
                f"failures must be a FailureSettings or None, got {failures!r}"
            )
        self.failures: FailureSettings | None = failures
        self.standardize = check_pilot_episodes(settings.standardize)
        self.balance = bool(settings.balance)
        self._standardizer: Any = None

    def _set_features(self, map: Any, settings: _Settings) -> None:
        """The groups (unknown ones refused, listing the valid) and the cells."""
        from tscobs.envs.tsc.observations import (
            DEFAULT_CELL_LENGTH,
            DEFAULT_CELLS,
            resolve,
        )

        self.map = map
        self.groups = tuple(settings.groups)
        resolved, _ = resolve(list(self.groups), settings.scale)
        self.uses_cells = any(g.per_cell for g in resolved)
        cells, cell_length = settings.cells, settings.cell_length
        self.cells = int(cells) if cells is not None else DEFAULT_CELLS
        self.cell_length = (
            float(cell_length) if cell_length is not None else DEFAULT_CELL_LENGTH
        )
        if self.cells < 1 or self.cell_length <= 0:
            raise ProblemError(
                f"cells must be at least 1 and cell_length positive, got "
                f"cells={self.cells}, cell_length={self.cell_length}"
            )
        self._space = FeatureSpace(list(self.groups))

    @property
    def name(self) -> str:
        """The problem's name (the map's, by default)."""
        return self._name

    def input_files(self) -> tuple[Path, ...]:
        """The files the simulations read: the network and its demand files.

        A command's outputs must not overwrite them (your own network's files lie
        where you may well point an output).
        """
        return self._files

    @property
    def space(self) -> FeatureSpace:
        """The feature groups masks select from."""
        return self._space

    def config(self) -> dict[str, Any]:
        """Everything that determines the returns besides mask and seeds.

        With standardization, also the pilot and a hash of its statistics (which
        this computes, on first use: a few SUMO episodes, or the pilot cache).
        """
        base = self._base_config()
        if self.standardize:
            base["standardize"] = self.standardizer.config()
        return base

    @property
    def standardizer(self) -> Any:
        """The :class:`~tscobs.problems.standardize.Standardizer` (``None``: off)."""
        if not self.standardize:
            return None
        if self._standardizer is None:
            from tscobs.problems.standardize import make_standardizer

            self._standardizer = make_standardizer(
                self,
                self._base_config(),
                lambda: [self.env.layout(a) for a in self.env.possible_agents],
            )
        return self._standardizer

    def pilot_observations(self, episodes: int) -> list[np.ndarray]:
        """Per signal, every observation of ``episodes`` uniform-random episodes.

        Episode e's SUMO seed and actions come from the pilot's own stream
        (:data:`tscobs.problems.standardize.PILOT`), the same in every process.
        """
        from tscobs.problems.standardize import PILOT

        env = self.env
        agents = list(env.possible_agents)
        seen: dict[str, list[np.ndarray]] = {a: [] for a in agents}
        for e in range(episodes):
            rng = seeding.rng(0, PILOT, e)
            obs, _ = env.reset(seed=int(rng.integers(2**31 - 1)))
            while env.agents:
                for a in env.agents:
                    seen[a].append(np.asarray(obs[a], dtype=np.float64))
                actions = {
                    a: int(rng.integers(int(env.action_space(a).n))) for a in env.agents
                }
                obs, _, _, _, _ = env.step(actions)
        return [np.stack(seen[a]) for a in agents]

    def _base_config(self) -> dict[str, Any]:
        return {
            "problem": "traffic",
            **self._scenario_config,
            "controlled": list(self.controlled)
            if self.controlled is not None
            else None,
            "groups": list(self.groups),
            "policy": self.policy.name,
            "policy_options": self.policy.options(),
            "max_green": self.max_green,
            "scale": self.scale,
            "reward": self.reward,
            # Only where a cell group is searched, so that stores of the other
            # studies keep their fingerprints.
            **(
                {"cells": self.cells, "cell_length": self.cell_length}
                if self.uses_cells
                else {}
            ),
            # Only when switched on, so that every store and run without failures
            # keeps its fingerprint.
            **(
                {"failures": self.failures.config()}
                if self.failures is not None
                else {}
            ),
        }

    def __getstate__(self) -> dict[str, Any]:
        # The env (and its SUMO) is rebuilt in the process that unpickles the problem.
        state = self.__dict__.copy()
        state["_env"] = None
        return state

    @property
    def rewards_at_most_zero(self) -> bool:
        """Whether every reward is <= 0, so that hopeless episodes can be cut.

        True for RESCO's rewards (minus waiting time, plain or normalised); a reward
        registered otherwise is not assumed to be.
        """
        return self.reward in NONPOSITIVE_REWARDS

    def _make_env(self, groups: Sequence[str], reward: str) -> Any:
        from tscobs.envs.tsc.traffic_env import TrafficSignalEnv

        return TrafficSignalEnv(
            self.map,
            self.controlled,
            list(groups),
            scale=self.scale,
            reward=reward,
            end_time=self.end_time,
            max_green=self.max_green,
            cells=self.cells,
            cell_length=self.cell_length,
            failures=self.failures,
        )

    @property
    def env(self) -> Any:
        """The env, made on first use (all groups of the space observed)."""
        if self._env is None:
            self._env = self._make_env(self.groups, self.reward)
        return self._env

    def training_env(self, mask: MaskLike, reward: str | None = None) -> TrainingEnv:
        """The env for a trainer: one agent per signal, the mask's groups observed.

        Args:
            mask: the mask (at least one group: an agent must observe something).
            reward: the env's reward (default ``wait_norm``, RESCO's choice for its
                learning agents).
        """
        m = self._space.mask(mask)
        if m.is_empty:
            raise ProblemError(
                "a traffic agent needs at least one feature group to observe; "
                f"choose a mask of {', '.join(self._space.groups)}"
            )
        return TrafficTrainingEnv(self._make_env(m.groups, reward or "wait_norm"))

    def agents(self) -> list[str]:
        """The controlled signals, in order."""
        return list(self.env.possible_agents)

    def shapes(self, mask: Mask | str) -> dict[str, tuple[int, int]]:
        """Per agent: (observed inputs under ``mask``, actions)."""
        m = self._space.mask(mask)
        env = self.env
        return {
            a: (len(self._observed(a, m)), int(env.action_space(a).n))
            for a in env.possible_agents
        }

    def _observed(self, agent: str, mask: Mask) -> np.ndarray:
        layout = self.env.layout(agent)
        return np.array(
            sorted(i for g in mask.groups for i in layout[g]), dtype=np.intp
        )

    def policy_params(
        self, mask: Mask | str, policy: int, seed: int
    ) -> dict[str, dict[str, np.ndarray]]:
        """Policy ``policy``'s parameters per agent under ``mask`` (no batch axis)."""
        m = self._space.mask(mask)
        env = self.env
        out = {}
        for i, agent in enumerate(env.possible_agents):
            n_inputs = int(np.prod(env.observation_space(agent).shape))
            full = self.policy.sample(
                seed, [policy], n_inputs, int(env.action_space(agent).n), key=(i,)
            )
            restricted = self.policy.restrict(full, self._observed(agent, m))
            out[agent] = {k: v[0] for k, v in restricted.items()}
        return out

    def rollout(
        self,
        mask: Mask,
        policies: Sequence[int],
        rollouts: Sequence[int],
        seed: int,
        *,
        cut_below: float | None = None,
    ) -> Rollouts:
        """Roll out each policy once per rollout index (one SUMO episode each).

        Args:
            mask: the observed groups.
            policies: policy indices.
            rollouts: rollout indices.
            seed: the experiment seed.
            cut_below: stop a policy's episodes once its mean return over
                ``rollouts`` is sure to end below this: rewards are never positive
                (:attr:`rewards_at_most_zero`), so the return so far bounds the final
                one from above. A cut policy's returns are those bounds (the
                rollouts not started count 0) and its metrics NaN; the ``cut``
                metric is 1 on its rows (0 on the others).
        """
        if mask.space != self._space:
            raise ProblemError(f"mask {mask} is not a mask of {self._space!r}")
        env = self.env
        agents = list(env.possible_agents)
        keep = {a: self._observed(a, mask) for a in agents}
        standardizer = self.standardizer
        index = {a: i for i, a in enumerate(agents)}

        def seen(a: str, x: np.ndarray) -> np.ndarray:
            if standardizer is None:
                return x[keep[a]]
            return standardizer.apply(index[a], x)[keep[a]]

        seeds = seeding.env_seeds(seed, policies, rollouts)
        returns = np.zeros(seeds.shape)
        metrics = {name: np.full(seeds.shape, np.nan) for name in METRICS}
        cut = np.zeros(seeds.shape)
        # The policy's mean is below cut_below once its summed return is below this.
        floor = None if cut_below is None else float(cut_below) * len(rollouts)
        for i, k in enumerate(policies):
            params = self.policy_params(mask, int(k), seed)
            batched = {a: {n: v[None] for n, v in params[a].items()} for a in agents}
            done = 0.0  # the policy's finished rollouts' returns
            for j, r in enumerate(rollouts):
                rng = (
                    seeding.rng(seed, seeding.ACTIONS, int(k), int(r))
                    if self.policy.stochastic
                    else None
                )
                act = functools.partial(self._actions, batched, seen, rng)
                limit = None if floor is None else (done, floor)
                total, episode, stopped = self._episode(int(seeds[i, j]), act, limit)
                returns[i, j] = total
                if stopped:
                    cut[i, :] = 1.0
                    break  # the rollouts not started keep 0, an upper bound
                done += total
                for name in METRICS:
                    if name in episode:
                        metrics[name][i, j] = episode[name]
        if floor is not None:
            metrics["cut"] = cut
        return Rollouts(returns=returns, metrics=metrics)

    def _actions(
        self,
        batched: Mapping[str, dict[str, np.ndarray]],
        seen: Callable[[str, np.ndarray], np.ndarray],
        rng: np.random.Generator | None,
        obs: Mapping[str, np.ndarray],
    ) -> dict[str, int]:
        """Every live agent's action under its policy, from what its mask shows."""
        act = self.policy.act
        return {
            a: int(act(batched[a], seen(a, obs[a]).reshape(1, -1), rng)[0])
            for a in self.env.agents
        }

    def _episode(
        self,
        env_seed: int,
        act: Callable[[Mapping[str, np.ndarray]], dict[str, int]],
        limit: tuple[float, float] | None,
    ) -> tuple[float, dict[str, Any], bool]:
        """One SUMO episode: its return, its metrics and whether it was stopped.

        ``limit`` is (the policy's finished returns, the floor): the episode stops
        once the two returns together fall below the floor.
        """
        env = self.env
        obs, _ = env.reset(seed=env_seed)
        total = 0.0
        infos: dict[str, dict[str, Any]] = {}
        while env.agents:
            obs, rewards, _, _, infos = env.step(act(obs))
            total += float(sum(rewards.values()))
            if limit is not None and limit[0] + total < limit[1] and env.agents:
                env.stop_episode()
                return total, {}, True
        return total, next(iter(infos.values()), {}).get("metrics", {}), False


class TrafficTrainingEnv(TrainingEnv):
    """The PettingZoo traffic env, one agent per controlled signal.

    Episodes end at the scenario's end time, a time limit: never terminal.
    """

    def __init__(self, env: Any) -> None:
        self.env = env
        self.agents = list(env.possible_agents)
        self.n_inputs = [
            int(np.prod(env.observation_space(a).shape)) for a in self.agents
        ]
        self.n_actions = [int(env.action_space(a).n) for a in self.agents]

    def reset(self, seed: int) -> list[np.ndarray]:
        """Start SUMO with ``seed``."""
        obs, _ = self.env.reset(seed=int(seed))
        return [np.asarray(obs[a], dtype=np.float32) for a in self.agents]

    def step(self, actions: list[int]) -> Step:
        """Advance one decision step."""
        obs, rewards, _, _, infos = self.env.step(
            {a: int(x) for a, x in zip(self.agents, actions, strict=True)}
        )
        done = not self.env.agents
        metrics: dict[str, float] = {}
        if done:
            first: dict[str, Any] = next(iter(infos.values()), {})
            metrics = dict(first.get("metrics", {}))
        return Step(
            [np.asarray(obs[a], dtype=np.float32) for a in self.agents],
            [float(rewards[a]) for a in self.agents],
            done,
            False,
            metrics,
        )

    def input_groups(self) -> list[dict[str, list[int]]]:
        """Per signal, each observed group's positions in its observation."""
        return [
            {g: list(v) for g, v in self.env.layout(a).items()} for a in self.agents
        ]

    def failed_groups(self) -> list[frozenset[str]]:
        """Per signal, the groups with a failed lane in the last observation."""
        return [self.env.failed_groups(a) for a in self.agents]

    def close(self) -> None:
        """Stop SUMO."""
        self.env.close()
