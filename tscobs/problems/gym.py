"""GymProblem: any Gymnasium env with named feature groups, as a Problem.

The adapter between Gymnasium and the :class:`~tscobs.problems.base.Problem`
protocol: the masked observation wrapper, what identifies an env in a fingerprint,
and the problem itself (one plain or batched env, random policies of a family).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from tscobs import seeding
from tscobs.errors import ProblemError
from tscobs.features import FeatureSpace, Mask, MaskLike
from tscobs.problems.base import BatchedEnv, Rollouts, RunningEnv, TrainableProblem
from tscobs.problems.options import GymOptions, gym_options
from tscobs.problems.policies import PolicyFamily, make_policy, repeat

if TYPE_CHECKING:
    from tscobs.problems.training import TrainingEnv

__all__ = ["GymProblem", "MaskObservation"]


class MaskObservation(gym.ObservationWrapper[np.ndarray, Any, np.ndarray]):
    """Keep only some entries of a (flattened) Box observation.

    Args:
        env: an env with a Box observation space.
        keep: the flat indices to keep, in the order given.
    """

    def __init__(self, env: gym.Env[np.ndarray, Any], keep: Sequence[int]) -> None:
        super().__init__(env)
        space = env.observation_space
        if not isinstance(space, gym.spaces.Box):
            raise ProblemError(f"expected a Box observation space, got {space}")
        self.keep = np.asarray(keep, dtype=np.intp)
        low = space.low.reshape(-1)[self.keep]
        high = space.high.reshape(-1)[self.keep]
        self.observation_space = gym.spaces.Box(low, high, dtype=space.dtype)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        """Return the kept entries."""
        return np.asarray(observation).reshape(-1)[self.keep]


def _space(space: Any) -> Any:
    """A space as plain numbers (not its repr, which a numpy release may change)."""
    if isinstance(space, gym.spaces.Box):
        return {
            "Box": list(space.shape),
            "dtype": str(space.dtype),
            "low": np.asarray(space.low, dtype=np.float64).ravel().tolist(),
            "high": np.asarray(space.high, dtype=np.float64).ravel().tolist(),
        }
    if isinstance(space, gym.spaces.Discrete):
        return {"Discrete": int(space.n), "start": int(space.start)}
    return repr(space)


def _describe(env: Any) -> dict[str, Any]:
    """What identifies an env beyond its name: spec, class and spaces (JSON-able)."""
    inner = getattr(env, "unwrapped", env)
    out: dict[str, Any] = {
        "class": f"{type(inner).__module__}.{type(inner).__qualname__}",
        "observation_space": _space(env.observation_space),
        "action_space": _space(env.action_space),
    }
    spec = getattr(env, "spec", None)
    if spec is not None:
        out["id"] = spec.id
        out["kwargs"] = {str(k): repr(v) for k, v in sorted(spec.kwargs.items())}
        out["max_episode_steps"] = spec.max_episode_steps
    return out


def _fixed(groups: Mapping[str, Sequence[int]], n_inputs: int) -> list[int]:
    """The indices in no group (always observed); the groups checked against them.

    Raises:
        ProblemError: an empty group, an index outside the observation, or one in
            two groups.
    """
    seen: dict[int, str] = {}
    for group, indices in groups.items():
        if not indices:
            raise ProblemError(f"feature group {group!r} has no observation index")
        for i in indices:
            if not 0 <= i < n_inputs:
                raise ProblemError(
                    f"feature group {group!r} has index {i}, outside the "
                    f"observation's {n_inputs} entries"
                )
            if i in seen:
                raise ProblemError(
                    f"observation index {i} is in groups {seen[i]!r} and {group!r}"
                )
            seen[i] = group
    return [i for i in range(n_inputs) if i not in seen]


class GymProblem(TrainableProblem):
    """Any Gymnasium env with a Box observation and a Discrete action, as a Problem.

    Args:
        env_fn: makes the env (called once here to read its spaces, and kept).
        groups: group name -> flat observation indices. Groups may not overlap;
            indices in no group are always observed.
        policy: a policy family name (:data:`tscobs.problems.policies.POLICY_FAMILIES`:
            ``linear``, ``sign``, ``mlp``, ``softmax``) or instance.
        options: the family's options, the episode limit, the name, config and
            version that fingerprint the stores, standardization
            (:class:`~tscobs.problems.options.GymOptions`; default: its defaults).
        batched_env_fn: optionally makes a :class:`BatchedEnv` of the same env; then a
            whole task (every policy and rollout) is stepped in one numpy pass.
        **old: the old form's keywords (the fields of ``GymOptions``), which work
            for one more release, with a DeprecationWarning.

    Example:
        >>> import gymnasium as gym
        >>> problem = GymProblem(lambda: gym.make("CartPole-v1"),
        ...                      {"cart": [0, 1], "pole": [2, 3]})
        >>> str(problem.space.all())
        'cart+pole'
    """

    def __init__(
        self,
        env_fn: Callable[[], gym.Env[Any, Any]],
        groups: Mapping[str, Sequence[int]],
        policy: str | PolicyFamily = "linear",
        options: GymOptions | None = None,
        *,
        batched_env_fn: Callable[[], BatchedEnv] | None = None,
        **old: Any,
    ) -> None:
        from tscobs.problems.standardize import check_pilot_episodes

        o = gym_options(options, old)
        self.standardize = check_pilot_episodes(o.standardize)
        self.balance = bool(o.balance)
        self._standardizer: Any = None
        self.env_fn = env_fn
        self.version = int(o.version)
        self.groups = {g: [int(i) for i in idx] for g, idx in groups.items()}
        self.policy = make_policy(policy, **dict(o.policy_options or {}))
        self.batched_env_fn = batched_env_fn
        self.max_steps = int(o.max_steps)
        self._name = o.name
        self._config = dict(o.config or {})
        if self.max_steps < 1:
            raise ProblemError(f"max_steps must be at least 1, got {o.max_steps}")
        self._space = FeatureSpace(list(self.groups))
        env = env_fn()
        self._read_spaces(env)
        self.fixed = _fixed(self.groups, self.n_inputs)
        self._env_description = _describe(env) if o.describe_env else None
        self._env: gym.Env[Any, Any] | None = env
        self._batched: BatchedEnv | None = None

    def _read_spaces(self, env: gym.Env[Any, Any]) -> None:
        """The inputs and actions of ``env``: a Box and a Discrete space, checked."""
        obs_space, act_space = env.observation_space, env.action_space
        if not isinstance(obs_space, gym.spaces.Box):
            raise ProblemError(
                f"GymProblem needs a Box observation space, the env has {obs_space}"
            )
        if not isinstance(act_space, gym.spaces.Discrete):
            raise ProblemError(
                f"GymProblem needs a Discrete action space, the env has {act_space}"
            )
        self.n_inputs = int(np.prod(obs_space.shape))
        self.n_actions = int(act_space.n)
        self.policy.check(self.n_actions)

    @property
    def name(self) -> str:
        """The problem's name."""
        return self._name

    @property
    def space(self) -> FeatureSpace:
        """The feature groups, in the order they were given."""
        return self._space

    def config(self) -> dict[str, Any]:
        """The problem's settings: env config, groups, policy family and options.

        With standardization, also the pilot and a hash of its statistics (which
        this computes, on first use).
        """
        base = self._base_config()
        if self.standardize:
            base["standardize"] = self.standardizer.config()
        return base

    def _base_config(self) -> dict[str, Any]:
        out = {
            "name": self._name,
            **self._config,
            "groups": self.groups,
            "policy": self.policy.name,
            "policy_options": self.policy.options(),
            "max_steps": self.max_steps,
        }
        if self._env_description is not None:
            out["env"] = self._env_description
        return out

    @property
    def standardizer(self) -> Any:
        """The :class:`~tscobs.problems.standardize.Standardizer` (``None``: off)."""
        if not self.standardize:
            return None
        if self._standardizer is None:
            from tscobs.problems.standardize import make_standardizer

            self._standardizer = make_standardizer(
                self, self._base_config(), lambda: [self.groups]
            )
        return self._standardizer

    def pilot_observations(self, episodes: int) -> list[np.ndarray]:
        """Every observation of ``episodes`` uniform-random episodes (one agent).

        Episode e's env seed and actions come from the pilot's own stream
        (:data:`tscobs.problems.standardize.PILOT`), the same in every process.
        """
        from tscobs.problems.standardize import PILOT

        env = self.env_fn()
        seen: list[np.ndarray] = []
        try:
            for e in range(episodes):
                rng = seeding.rng(0, PILOT, e)
                obs, _ = env.reset(seed=int(rng.integers(2**31 - 1)))
                seen.append(np.asarray(obs, dtype=np.float64).reshape(-1))
                for _ in range(self.max_steps):
                    obs, _, terminated, truncated, _ = env.step(
                        int(rng.integers(self.n_actions))
                    )
                    seen.append(np.asarray(obs, dtype=np.float64).reshape(-1))
                    if terminated or truncated:
                        break
        finally:
            env.close()
        return [np.stack(seen)]

    def _z(self, obs: np.ndarray) -> np.ndarray:
        """What the random policies see of full observations: standardized, or raw."""
        if not self.standardize:
            return obs
        return self.standardizer.apply(0, obs)

    def observed(self, mask: MaskLike) -> np.ndarray:
        """The sorted flat observation indices seen under ``mask``."""
        m = self._space.mask(mask)
        chosen = [i for g in m.groups for i in self.groups[g]]
        return np.array(sorted(self.fixed + chosen), dtype=np.intp)

    def training_env(self, mask: MaskLike, reward: str | None = None) -> TrainingEnv:
        """The env for a trainer: one agent that observes the mask's indices.

        Raises:
            ProblemError: a ``reward`` (a Gymnasium env has its own).
        """
        from tscobs.problems.training import GymTrainingEnv

        if reward is not None:
            raise ProblemError(
                f"problem {self.name} has its env's own reward; --reward is for "
                "traffic problems"
            )
        return GymTrainingEnv(
            self.env_fn(), self.observed(mask), self.max_steps, self.groups
        )

    def __getstate__(self) -> dict[str, Any]:
        # Envs are rebuilt where the problem is unpickled (e.g. in a worker process).
        state = self.__dict__.copy()
        state["_env"] = None
        state["_batched"] = None
        return state

    def rollout(
        self,
        mask: Mask,
        policies: Sequence[int],
        rollouts: Sequence[int],
        seed: int,
    ) -> Rollouts:
        """Roll out each policy once per rollout index; see :class:`Problem`."""
        keep = self.observed(mask)
        full = self.policy.sample(seed, policies, self.n_inputs, self.n_actions)
        params = self.policy.restrict(full, keep)
        seeds = seeding.env_seeds(seed, policies, rollouts)
        # A stochastic family draws from one stream per (policy, rollout), the same
        # streams as on traffic, so batched and single episodes replay each other.
        streams = (
            [
                seeding.rng(seed, seeding.ACTIONS, int(k), int(r))
                for k in policies
                for r in rollouts
            ]
            if self.policy.stochastic
            else None
        )
        if self.standardize:
            self.standardizer  # noqa: B018 - made once, before any episode
        if self.batched_env_fn is not None:
            returns = self._run_batched(params, keep, seeds, streams)
        else:
            returns = self._run_single(params, keep, seeds, streams)
        return Rollouts(returns=returns)

    def _run_batched(
        self,
        params: dict[str, np.ndarray],
        keep: np.ndarray,
        seeds: np.ndarray,
        streams: list[np.random.Generator] | None = None,
    ) -> np.ndarray:
        if self._batched is None:
            assert self.batched_env_fn is not None
            self._batched = self.batched_env_fn()
        env = self._batched
        n_policies, n_rollouts = seeds.shape
        # Episode order is policy-major, matching seeds.ravel(); the weights are
        # split once here, not copied at every step (the same actions).
        per_episode = self.policy.prepare(repeat(params, n_rollouts))
        obs = env.reset(seeds.ravel())
        if isinstance(env, RunningEnv):
            total = self._run_rows(env, per_episode, keep, obs, streams)
        else:
            total = self._run_lockstep(env, per_episode, keep, obs, streams)
        return total.reshape(n_policies, n_rollouts)

    def _run_lockstep(
        self,
        env: BatchedEnv,
        params: dict[str, np.ndarray],
        keep: np.ndarray,
        obs: np.ndarray,
        streams: list[np.random.Generator] | None,
    ) -> np.ndarray:
        n = len(obs)
        total = np.zeros(n)
        actions = np.zeros(n, dtype=np.int64)
        running = np.arange(n)
        for _ in range(self.max_steps):
            # Act only for the episodes still running (ended ones ignore actions).
            rng = None if streams is None else [streams[i] for i in running]
            actions[running] = self.policy.act(
                params, self._z(obs[running])[:, keep], rng
            )
            obs, rewards, done = env.step(actions)
            total += rewards
            if done.all():
                break
            still = ~done[running]
            # Re-index the parameters only when half the rows have ended since the
            # last time: a few copies per task instead of one per step.
            if 2 * int(still.sum()) <= len(running):
                running = running[still]
                params = {k: v[still] for k, v in params.items()}
        return total

    def _run_rows(
        self,
        env: RunningEnv,
        params: dict[str, np.ndarray],
        keep: np.ndarray,
        obs: np.ndarray,
        streams: list[np.random.Generator] | None,
    ) -> np.ndarray:
        """Step a :class:`RunningEnv`: its rows are the episodes not yet dropped.

        Each row's return is summed step by step as in the single loop (the rewards
        of a step, then the next), and stored when its episode ends. Ended rows are
        dropped (with their parameters) once a tenth of the rows have ended.
        """
        act = self.policy.act
        whole = len(keep) == obs.shape[1]  # keep is sorted: every index
        episode = np.arange(len(obs))  # the episode of each row
        total = np.zeros(len(obs))  # by episode
        running = np.zeros(len(obs))  # by row
        live = np.ones(len(obs), dtype=bool)
        n_live = len(obs)
        for _ in range(self.max_steps if n_live else 0):
            rng = None if streams is None else [streams[i] for i in episode]
            seen = self._z(obs)
            obs, rewards, ended = env.advance(
                act(params, seen if whole else seen[:, keep], rng)
            )
            running += rewards
            if ended is None:
                continue
            total[episode[ended]] = running[ended]
            live[ended] = False
            n_live -= len(ended)
            if n_live == 0:
                return total
            if 10 * n_live <= 9 * len(live):
                rows = np.flatnonzero(live)
                obs = env.keep(rows)
                params = {k: v[rows] for k, v in params.items()}
                episode, running, live = episode[rows], running[rows], live[rows]
        total[episode[live]] = running[live]
        return total

    def _run_single(
        self,
        params: dict[str, np.ndarray],
        keep: np.ndarray,
        seeds: np.ndarray,
        streams: list[np.random.Generator] | None = None,
    ) -> np.ndarray:
        if self._env is None:
            self._env = self.env_fn()
        env = self._env
        returns = np.zeros(seeds.shape)
        for i in range(seeds.shape[0]):
            policy = {name: value[i : i + 1] for name, value in params.items()}
            for j in range(seeds.shape[1]):
                obs, _ = env.reset(seed=int(seeds[i, j]))
                rng = None if streams is None else streams[i * seeds.shape[1] + j]
                total = 0.0
                for _ in range(self.max_steps):
                    x = self._z(np.asarray(obs, dtype=np.float64).reshape(1, -1))
                    x = x[:, keep]
                    action = int(self.policy.act(policy, x, rng)[0])
                    obs, reward, terminated, truncated, _ = env.step(action)
                    total += float(reward)
                    if terminated or truncated:
                        break
                returns[i, j] = total
        return returns
