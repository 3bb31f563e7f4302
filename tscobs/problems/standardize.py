"""Standardized features for random policies: the same scale for every feature.

A random policy weighs its inputs at random, so a feature 1,000 times wider than the
others decides its actions alone: under RESCO's ``drq_norm`` scaling ``wait`` is 80 to
2,600 times wider than ``approach``, ``queue`` and ``speed`` (docs/features.md). A
:class:`Standardizer` puts every input on one scale before a random policy sees it,
``clip((x - mean) / std, -5, 5)``, with each input's mean and standard deviation
measured on a *pilot*: a fixed number of episodes under uniform-random actions, seeded
by their own stream (:data:`PILOT`), so the same problem always gets the same
statistics, in every process. Optionally (``balance``) each group's inputs are then
divided by the square root of the group's width, so every group carries the same
total input variance whatever its number of lanes.

The statistics belong to the experiment: a standardized problem's config holds a hash
of them (:meth:`Standardizer.config`), so the store never mixes scales, and a problem
without standardization keeps the fingerprint it always had.

Only random policies see standardized features; trainers keep their own inputs.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import ProblemError

__all__ = [
    "CLIP",
    "FLOOR",
    "PILOT",
    "Standardizer",
    "cached_pilot",
    "check_pilot_episodes",
    "half_entropy_temperature",
    "make_standardizer",
    "mean_entropy",
]

PILOT = 0x5D
"""The seeding stream of pilot episodes (their env seeds and uniform actions)."""

CLIP = 5.0
"""Standardized inputs are clipped to [-CLIP, CLIP]."""

FLOOR = 1e-8
"""An input whose pilot standard deviation is below this is constant: its std is taken
as 1, so it enters as ``x - mean`` (0 wherever it kept its pilot value)."""

VERSION = 1
"""Bumped when the pilot or the transform changes: cached pilots of another version
are made again, and the fingerprints change with it."""


@dataclass(frozen=True)
class Standardizer:
    """Per agent, each input's pilot mean and standard deviation, and the transform.

    Attributes:
        episodes: the pilot's uniform-random episodes.
        mean: per agent, (n_inputs,) means over every pilot step.
        std: per agent, (n_inputs,) standard deviations (a constant input's is 0;
            the transform divides by 1 there, :data:`FLOOR`).
        gain: per agent, (n_inputs,) factors applied after clipping: 1, or with
            ``balance`` 1 / sqrt(width of the input's group).
        balance: whether ``gain`` balances the groups.
    """

    episodes: int
    mean: tuple[np.ndarray, ...]
    std: tuple[np.ndarray, ...]
    gain: tuple[np.ndarray, ...]
    balance: bool = False

    @classmethod
    def from_observations(
        cls,
        observations: Sequence[np.ndarray],
        episodes: int,
        groups: Sequence[Mapping[str, Sequence[int]]] | None = None,
        balance: bool = False,
    ) -> Standardizer:
        """The statistics of pilot observations, per agent (steps x inputs).

        ``groups`` gives, per agent, each group's input indices (needed for
        ``balance``).
        """
        means, stds, gains = [], [], []
        for i, x in enumerate(observations):
            x = np.asarray(x, dtype=np.float64)
            if x.ndim != 2 or len(x) == 0:
                raise ProblemError("the pilot gave no observation to standardize by")
            mean = x.mean(axis=0)
            std = x.std(axis=0)
            gain = np.ones(x.shape[1])
            if balance:
                if groups is None:
                    raise ProblemError("balance needs the inputs of each group")
                for indices in groups[i].values():
                    idx = np.asarray(list(indices), dtype=np.intp)
                    if len(idx):
                        gain[idx] = 1.0 / np.sqrt(len(idx))
            means.append(mean)
            stds.append(std)
            gains.append(gain)
        return cls(int(episodes), tuple(means), tuple(stds), tuple(gains), balance)

    def __post_init__(self) -> None:
        divisors = tuple(np.where(s < FLOOR, 1.0, s) for s in self.std)
        object.__setattr__(self, "_divisors", divisors)

    def apply(self, agent: int, x: np.ndarray) -> np.ndarray:
        """Agent ``agent``'s full observations (n x inputs, or inputs), standardized."""
        divisor = self._divisors[agent]  # type: ignore[attr-defined]
        z = (np.asarray(x, dtype=np.float64) - self.mean[agent]) / divisor
        np.clip(z, -CLIP, CLIP, out=z)
        if self.balance:
            z *= self.gain[agent]
        return z

    def digest(self) -> str:
        """A hash of the statistics: equal exactly when every number is."""
        h = hashlib.sha256()
        for arrays in (self.mean, self.std, self.gain):
            for a in arrays:
                h.update(np.ascontiguousarray(a, dtype="<f8").tobytes())
                h.update(b"|")
        return h.hexdigest()[:32]

    def config(self) -> dict[str, Any]:
        """What enters the problem's fingerprint: the pilot, the transform, the hash."""
        return {
            "episodes": self.episodes,
            "clip": CLIP,
            "floor": FLOOR,
            "balance": self.balance,
            "version": VERSION,
            "statistics": self.digest(),
        }

    def to_json(self) -> dict[str, Any]:
        """Every number, for the pilot cache and reports (floats round-trip exactly)."""
        return {
            "version": VERSION,
            "episodes": self.episodes,
            "balance": self.balance,
            "mean": [a.tolist() for a in self.mean],
            "std": [a.tolist() for a in self.std],
            "gain": [a.tolist() for a in self.gain],
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Standardizer:
        """The inverse of :meth:`to_json`."""
        return cls(
            int(data["episodes"]),
            tuple(np.asarray(a, dtype=np.float64) for a in data["mean"]),
            tuple(np.asarray(a, dtype=np.float64) for a in data["std"]),
            tuple(np.asarray(a, dtype=np.float64) for a in data["gain"]),
            bool(data["balance"]),
        )

    def group_table(
        self, groups: Sequence[Mapping[str, Sequence[int]]]
    ) -> dict[str, dict[str, float]]:
        """Per group: the pilot's mean and standard deviation over all its inputs.

        Pooled over every input of every agent (as docs/features.md reports them):
        the standard deviation is that of all the pilot values together, from each
        input's mean and variance (each input weighted equally).
        """
        out: dict[str, dict[str, float]] = {}
        names = list(dict.fromkeys(g for agent in groups for g in agent))
        for name in names:
            means: list[float] = []
            variances: list[float] = []
            for i, agent in enumerate(groups):
                idx = np.asarray(list(agent.get(name, [])), dtype=np.intp)
                if len(idx) == 0:
                    continue
                std = self.std[i][idx]
                means.extend(self.mean[i][idx])
                variances.extend(std**2)
            m = np.asarray(means)
            v = np.asarray(variances)
            pooled = float(np.sqrt(np.mean(v + m**2) - np.mean(m) ** 2))
            out[name] = {"mean": float(np.mean(m)), "std": pooled, "inputs": len(m)}
        return out


def check_pilot_episodes(episodes: Any) -> int:
    """The pilot's episodes as a count: 0 (off) or more."""
    try:
        n = int(episodes)
    except (TypeError, ValueError):
        raise ProblemError(
            f"standardize must be a number of pilot episodes (0: off), got {episodes!r}"
        ) from None
    if n < 0 or n != episodes:
        raise ProblemError(
            f"standardize must be a whole number of pilot episodes, 0 (off) or more; "
            f"got {episodes!r}"
        )
    return n


def _cache_dir() -> Path:
    root = os.environ.get("TSCOBS_CACHE")
    if root:
        return Path(root) / "pilots"
    return Path.home() / ".cache" / "tscobs" / "pilots"


def cached_pilot(
    key: Mapping[str, Any], compute: Callable[[], Standardizer]
) -> Standardizer:
    """A pilot's statistics, from the cache where a pilot of ``key`` was made before.

    ``key`` must hold everything that determines the pilot (the problem's config
    without its standardization, its version, the episodes, the balance): the pilot
    is deterministic, so a cached one is the one :func:`compute` would give. The
    cache (``$TSCOBS_CACHE/pilots``, default ``~/.cache/tscobs/pilots``) only saves
    time: an unreadable or unwritable one is ignored.
    """
    from tscobs.fingerprint import canonical

    text = json.dumps(
        {"pilot": canonical(key), "version": VERSION}, sort_keys=True, default=str
    )
    name = hashlib.sha256(text.encode()).hexdigest()[:32] + ".json"
    path = _cache_dir() / name
    try:
        data = json.loads(path.read_text())
        if data.get("version") == VERSION:
            return Standardizer.from_json(data)
    except (OSError, ValueError, KeyError, TypeError):
        pass
    made = compute()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temp = tempfile.mkstemp(dir=path.parent, prefix=name, suffix=".tmp")
        with os.fdopen(handle, "w") as out:
            json.dump(made.to_json(), out)
        os.replace(temp, path)
    except OSError:
        pass
    return made


def make_standardizer(
    problem: Any,
    base_config: Mapping[str, Any],
    groups: Callable[[], Sequence[Mapping[str, Sequence[int]]]],
) -> Standardizer:
    """A problem's :class:`Standardizer`: its pilot, from the cache where it was made.

    ``problem`` has ``standardize`` (the pilot's episodes), ``balance``, ``version``
    and ``pilot_observations(episodes)``; ``base_config`` is its config without the
    standardization; ``groups`` gives, per agent, each group's inputs (for balance).
    """
    # The pilot's actions are uniform: the policy family plays no part in it.
    pilot_config = {
        k: v for k, v in base_config.items() if k not in ("policy", "policy_options")
    }
    key = {
        "config": pilot_config,
        "version": int(getattr(problem, "version", 1)),
        "episodes": problem.standardize,
        "balance": problem.balance,
    }

    def compute() -> Standardizer:
        return Standardizer.from_observations(
            problem.pilot_observations(problem.standardize),
            problem.standardize,
            groups(),
            problem.balance,
        )

    return cached_pilot(key, compute)


# -- a temperature chosen without looking at any result --------------------------------


def mean_entropy(scores: Sequence[np.ndarray], temperature: float) -> float:
    """The mean normalized entropy of ``softmax(scores / temperature)``.

    ``scores`` holds arrays (... x n_actions), one per agent; each row's entropy is
    divided by log(n_actions), so 1 is uniform choice and 0 a deterministic one.
    Agents with a single action are left out.
    """
    values = []
    for s in scores:
        n = s.shape[-1]
        if n < 2:
            continue
        z = s / temperature
        z = z - z.max(axis=-1, keepdims=True)
        p = np.exp(z)
        p /= p.sum(axis=-1, keepdims=True)
        h = -np.sum(np.where(p > 0, p * np.log(np.where(p > 0, p, 1.0)), 0.0), axis=-1)
        values.append((h / np.log(n)).ravel())
    if not values:
        raise ProblemError("no agent has two actions: a temperature means nothing")
    return float(np.mean(np.concatenate(values)))


def half_entropy_temperature(
    scores: Sequence[np.ndarray], target: float = 0.5, tol: float = 1e-4
) -> float:
    """The temperature at which :func:`mean_entropy` is ``target`` (of its maximum).

    The rule of docs/validity_protocol.md: it looks at the pilot's inputs and the
    policies' weights only, never at a return. Entropy grows with the temperature,
    so a bisection on its logarithm finds it.
    """
    lo, hi = -12.0, 12.0  # log temperatures
    if mean_entropy(scores, float(np.exp(lo))) > target:
        return float(np.exp(lo))
    if mean_entropy(scores, float(np.exp(hi))) < target:
        return float(np.exp(hi))
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if mean_entropy(scores, float(np.exp(mid))) < target:
            lo = mid
        else:
            hi = mid
    return float(np.exp(0.5 * (lo + hi)))
