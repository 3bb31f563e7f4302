"""A problem with a known answer: two informative feature groups and some of pure noise.

Each step shows a fresh context: ``a`` and ``b``, uniform in [-1, 1], and ``noise1``,
``noise2`` (``noise_groups`` of them, two by default), uniform in [-noise, noise] and
unrelated to anything. The right action is 1
when ``a + b > 0`` and 0 otherwise; it earns 1, the wrong one 0. An episode lasts
``length`` steps. A policy needs both ``a`` and ``b`` to be right every time, and the
noise groups can only disturb a random policy's choice, so a search must keep ``a+b``
and drop both noise groups.

Contexts are a counter-based hash of (reset seed, step), so the batched env replays the
single env exactly.
"""

from __future__ import annotations

import functools
from typing import Any

import gymnasium as gym
import numpy as np

from tscobs.problems.gym import GymProblem
from tscobs.problems.options import GymOptions, PlantedOptions
from tscobs.seeding import splitmix64

__all__ = ["GROUPS", "BatchedPlanted", "PlantedEnv", "groups", "planted_problem"]

GROUPS: dict[str, list[int]] = {"a": [0], "b": [1], "noise1": [2], "noise2": [3]}
"""The feature groups (with two noise groups); ``a`` and ``b`` are informative."""


def groups(noise_groups: int = 2) -> dict[str, list[int]]:
    """The feature groups with ``noise_groups`` noise groups."""
    return {"a": [0], "b": [1]} | {
        f"noise{i + 1}": [2 + i] for i in range(int(noise_groups))
    }


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def contexts(seeds: np.ndarray, step: int, noise: float, width: int = 4) -> np.ndarray:
    """The (n x width) contexts at ``step`` of the episodes reset with ``seeds``."""
    keys = splitmix64(np.asarray(seeds, dtype=np.int64).astype(np.uint64))
    with np.errstate(over="ignore"):
        counters = (
            np.uint64(step) * np.uint64(width)
            + np.arange(width, dtype=np.uint64)
            + np.uint64(1)
        ) * _GOLDEN
    bits = splitmix64(keys[:, None] ^ counters[None, :])
    uniform = (bits >> np.uint64(11)).astype(np.float64) * 2.0**-53 * 2.0 - 1.0
    uniform[:, 2:] *= noise
    return uniform.astype(np.float32)


class PlantedEnv(gym.Env[np.ndarray, np.int64]):
    """The planted problem as a Gymnasium env.

    Args:
        length: steps per episode.
        noise: half-width of the noise groups' uniform range.
        noise_groups: how many noise groups.
    """

    def __init__(
        self, length: int = 20, noise: float = 3.0, noise_groups: int = 2
    ) -> None:
        self.length = length
        self.noise = noise
        self.width = 2 + int(noise_groups)
        high = np.array([1.0, 1.0] + [noise] * int(noise_groups), dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.spaces.Discrete(2)
        self._key = 0
        self._t = 0
        self._obs = np.zeros(self.width, dtype=np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; its contexts are a function of ``seed`` when given."""
        super().reset(seed=seed)
        self._key = seed if seed is not None else int(self.np_random.integers(2**62))
        self._t = 0
        self._obs = contexts(np.array([self._key]), 0, self.noise, self.width)[0]
        return self._obs.copy(), {}

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Pay 1 for the right action, show the next context."""
        right = int(self._obs[0] + self._obs[1] > 0)
        reward = 1.0 if int(action) == right else 0.0
        self._t += 1
        self._obs = contexts(np.array([self._key]), self._t, self.noise, self.width)[0]
        return self._obs.copy(), reward, self._t >= self.length, False, {}


class BatchedPlanted:
    """Many planted episodes at once; episode i replays ``PlantedEnv`` from seeds[i].

    Args:
        length: steps per episode.
        noise: half-width of the noise groups' uniform range.
        noise_groups: how many noise groups.
    """

    def __init__(
        self, length: int = 20, noise: float = 3.0, noise_groups: int = 2
    ) -> None:
        self.length = length
        self.noise = noise
        self.width = 2 + int(noise_groups)
        self._seeds = np.zeros(0, dtype=np.int64)
        self._obs = np.zeros((0, self.width), dtype=np.float32)
        self._t = 0

    def reset(self, seeds: np.ndarray) -> np.ndarray:
        """Start one episode per seed."""
        self._seeds = np.asarray(seeds, dtype=np.int64)
        self._t = 0
        self._obs = contexts(self._seeds, 0, self.noise, self.width)
        return self._obs.copy()

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step every episode (they all last ``length`` steps)."""
        right = (self._obs[:, 0] + self._obs[:, 1] > 0).astype(np.int64)
        running = self._t < self.length
        rewards = (np.asarray(actions) == right).astype(np.float64) * running
        self._t += 1
        self._obs = contexts(self._seeds, self._t, self.noise, self.width)
        done = np.full(len(self._seeds), self._t >= self.length)
        return self._obs.copy(), rewards, done


_OLD = (
    "length",
    "noise",
    "policy",
    "batched",
    "hidden",
    "noise_groups",
    "policy_options",
    "standardize",
    "balance",
)
"""The parameters of :func:`planted_problem` before PlantedOptions, in order."""


def planted_problem(
    options: PlantedOptions | None = None,
    *legacy: Any,
    batched: bool = True,
    **old: Any,
) -> GymProblem:
    """The planted problem as a :class:`GymProblem` (batched by default).

    Args:
        options: its options (:class:`~tscobs.problems.options.PlantedOptions`: the
            episode length, the noise's scale, the random policy family and its
            options, the number of noise groups, standardization); an ``mlp``
            family without options has 16 hidden units.
        batched: step a whole task in one numpy pass (the same numbers).
        *legacy: the old form's parameters, in its order (``length``, ``noise``,
            ``policy``, ``batched``, ``hidden``, ...).
        **old: the old form's keywords (``PlantedOptions``' fields, and ``hidden``:
            the ``mlp`` family's hidden units), which work for one more release,
            with a DeprecationWarning.
    """
    o, batched = _options(options, legacy, old, batched)
    if int(o.noise_groups) < 0:
        raise ValueError(f"noise_groups must be >= 0, got {o.noise_groups}")
    n_noise = int(o.noise_groups)
    length, noise = o.length, o.noise
    config: dict[str, Any] = {"length": length, "noise": noise}
    if n_noise != 2:  # the fingerprint of the two-noise problem is kept
        config["noise_groups"] = n_noise
    policy_options = o.policy_options
    if policy_options is None and o.policy == "mlp":
        policy_options = {"hidden": 16}
    return GymProblem(
        functools.partial(PlantedEnv, length=length, noise=noise, noise_groups=n_noise),
        groups(n_noise),
        o.policy,
        GymOptions(
            policy_options=policy_options,
            name="planted",
            config=config,
            standardize=o.standardize,
            balance=o.balance,
            describe_env=False,  # the name and config say it all (fingerprints kept)
        ),
        batched_env_fn=(
            functools.partial(
                BatchedPlanted, length=length, noise=noise, noise_groups=n_noise
            )
            if batched
            else None
        ),
    )


def _options(
    options: PlantedOptions | None,
    legacy: tuple[Any, ...],
    old: dict[str, Any],
    batched: bool,
) -> tuple[PlantedOptions, bool]:
    """The options and ``batched`` of a call: new form, or old (warned)."""
    from tscobs.legacy import OldForm

    if options is not None and not isinstance(options, PlantedOptions):
        legacy, options = (options, *legacy), None  # the old form's length
    form = OldForm(
        "planted_problem",
        {"options": _OLD},
        {"options": "planted_problem(PlantedOptions(...), batched=...)"},
        _OLD,
    )
    given = form.read(legacy, old, {"options": options}, stacklevel=4)["options"]
    if options is not None:
        return options, batched
    batched = bool(given.pop("batched", batched))
    hidden = given.pop("hidden", 16)
    if given.get("policy_options") is None and given.get("policy") == "mlp":
        given["policy_options"] = {"hidden": hidden}
    return PlantedOptions(**given), batched
