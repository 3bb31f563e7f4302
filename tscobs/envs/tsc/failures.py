"""Sensor failures: when a detector fails, and what its input shows while it is down.

Off by default. With a failure rate above zero, every (controlled signal, feature group
with a sensor, lane) is a detector of its own that alternates between working and
failed: failures start at ``rate`` per hour of simulated time while it works, and each
lasts an exponential time of mean ``minutes``. An episode starts in the process's
stationary state (a detector is down at the first decision with probability
``rate * d / (1 + rate * d)``, ``d`` the mean outage in hours), so every decision of an
episode sees the long-run share of failed detectors, however short the episode.
Groups the controller knows itself (``phase``: the groups with no ``sensors``) never
fail.

The schedule of an episode is a function of its env seed alone, drawn per (signal
index, group name, lane) from the stream :data:`FAILURES`
(:func:`tscobs.seeding.rng`), so the same seed gives the same failures in every
process, on every executor, and under every mask that observes the group. The same
uniform draws serve every rate: a higher rate shortens the same working spells.

What a failed input shows (``mode``), in the env's scaled units:

* ``zero``: 0, as a detector that reports nothing;
* ``hold``: the last value it showed before it failed (0 if it was down from the start);
* ``noise``: the true value plus Gaussian noise of standard deviation ``noise``,
  clipped at 0 (the observation space is non-negative); the noise is drawn at every
  decision from its own stream of the episode seed, failed or not, so the draws do not
  depend on the schedule.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tscobs import seeding
from tscobs.errors import ProblemError

__all__ = [
    "FAILURES",
    "MODES",
    "EpisodeFailures",
    "FailureSettings",
    "draw_failures",
    "failure_settings",
    "failures_by_signal",
    "outages",
]

FAILURES = 0xFA
"""The seeding stream of sensor failures, keyed by (purpose, signal, group, ...)."""

MODES = ("zero", "hold", "noise")
"""What a failed input can show."""

_SCHEDULE = 0
_NOISE = 1


@dataclass(frozen=True)
class FailureSettings:
    """A failure model for the traffic env's sensors, checked once.

    Attributes:
        rate: failures per hour of simulated time of one working detector (> 0).
        minutes: the mean outage, minutes (> 0).
        mode: what a failed input shows: ``zero``, ``hold`` or ``noise``.
        noise: with ``noise``, the standard deviation of the noise added to a failed
            input, in the env's scaled units (0 for the other modes).
        groups: the groups whose sensors fail (in the space's order); empty, the
            default: every group with a sensor.
    """

    rate: float
    minutes: float = 30.0
    mode: str = "zero"
    noise: float = 0.0
    groups: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not math.isfinite(self.rate) or self.rate <= 0:
            raise ProblemError(
                f"failure_rate must be a positive number of failures per hour, got "
                f"{self.rate}"
            )
        _check_common(self.minutes, self.mode, self.noise)

    @property
    def mean_outage_hours(self) -> float:
        """The mean outage in hours."""
        return self.minutes / 60.0

    @property
    def down_share(self) -> float:
        """The long-run share of time a detector is down."""
        d = self.rate * self.mean_outage_hours
        return d / (1.0 + d)

    def config(self) -> dict[str, Any]:
        """What the returns depend on: part of the problem's fingerprint."""
        out: dict[str, Any] = {
            "rate": float(self.rate),
            "minutes": float(self.minutes),
            "mode": self.mode,
        }
        if self.mode == "noise":
            out["noise"] = float(self.noise)
        if self.groups:
            out["groups"] = list(self.groups)
        return out

    def fails(self, group: str) -> bool:
        """Whether ``group``'s sensors can fail (given that it has sensors)."""
        return not self.groups or group in self.groups


def _check_common(minutes: float, mode: str, noise: float) -> None:
    if not math.isfinite(minutes) or minutes <= 0:
        raise ProblemError(
            f"failure_minutes (the mean outage) must be a positive number of "
            f"minutes, got {minutes}"
        )
    if mode not in MODES:
        raise ProblemError(f"unknown failure_mode {mode!r}; valid: {', '.join(MODES)}")
    if not math.isfinite(noise) or noise < 0:
        raise ProblemError(f"failure_noise must be at least 0, got {noise}")
    if mode == "noise" and noise == 0:
        raise ProblemError(
            "failure_mode=noise needs failure_noise > 0 (the noise's standard "
            "deviation, in the scaled units of the inputs)"
        )
    if mode != "noise" and noise != 0:
        raise ProblemError(f"failure_noise is for failure_mode=noise, not {mode}")


def failure_settings(
    rate: float,
    minutes: float = 30.0,
    mode: str = "zero",
    noise: float = 0.0,
    groups: Sequence[str] = (),
    known: Sequence[tuple[str, bool]] | None = None,
) -> FailureSettings | None:
    """The settings of the problem options, or ``None`` when failures are off (rate 0).

    Every value is checked, also with the rate at 0, so a typo is not silently off.
    ``known``: the problem's groups and whether each has a sensor, to check
    ``groups`` against (in the problem's order, which they are put in).

    Raises:
        ProblemError: a negative rate, a mean outage that is not positive, an unknown
            mode, a noise scale that does not fit the mode, or a failing group that
            is not the problem's or has no sensor (one line each).
    """
    rate = float(rate)
    if not math.isfinite(rate) or rate < 0:
        raise ProblemError(
            f"failure_rate must be at least 0 failures per hour, got {rate}"
        )
    _check_common(float(minutes), str(mode), float(noise))
    chosen = tuple(groups)
    if len(set(chosen)) != len(chosen):
        raise ProblemError("failure_groups: a group is listed twice")
    if known is not None and chosen:
        names = [n for n, _ in known]
        sensed = {n for n, has in known if has}
        for g in chosen:
            if g not in names:
                raise ProblemError(
                    f"failure_groups: unknown group {g!r}; valid: {', '.join(names)}"
                )
            if g not in sensed:
                raise ProblemError(
                    f"failure_groups: {g} has no sensor to fail (the controller "
                    "knows it)"
                )
        chosen = tuple(n for n in names if n in chosen)
    if rate == 0:
        return None
    return FailureSettings(rate, float(minutes), str(mode), float(noise), chosen)


def group_key(name: str) -> int:
    """A group's key in the failure streams: the CRC-32 of its name (not ``hash``)."""
    return zlib.crc32(name.encode("utf-8"))


def outages(
    settings: FailureSettings,
    rng: np.random.Generator,
    duration: float,
) -> list[tuple[float, float]]:
    """One detector's outages over ``duration`` seconds: (start, end) pairs, in order.

    Draws from ``rng`` one uniform for the starting state, then alternately an
    exponential working spell (mean ``1 / rate`` hours) and an outage (mean
    ``minutes``), all as standard exponentials scaled here, so the same draws serve
    every rate.
    """
    up_mean = 3600.0 / settings.rate
    down_mean = 60.0 * settings.minutes
    out: list[tuple[float, float]] = []
    t = 0.0
    if rng.random() < settings.down_share:
        end = down_mean * rng.standard_exponential()
        out.append((0.0, end))
        t = end
    while t < duration:
        start = t + up_mean * rng.standard_exponential()
        if start >= duration:
            break
        end = start + down_mean * rng.standard_exponential()
        out.append((start, end))
        t = end
    return out


class EpisodeFailures:
    """The failures of one episode at one signal: which inputs are down, and when.

    Args:
        settings: the failure model.
        seed: the episode's env seed.
        agent: the signal's index among the env's agents.
        groups: the env's groups, in observation order (name, has a sensor, width).
        n_lanes: the signal's observed lanes.
        times: seconds since the episode's start of each observation.
    """

    def __init__(
        self,
        settings: FailureSettings,
        seed: int,
        agent: int,
        groups: Sequence[tuple[str, bool, int]],
        n_lanes: int,
        times: np.ndarray,
    ) -> None:
        self.settings = settings
        self.names = [g[0] for g in groups]
        n_obs = len(times)
        duration = float(times[-1]) + 1.0 if n_obs else 0.0
        self.down = np.zeros((n_obs, n_lanes, len(groups)), dtype=bool)
        """(n_observations x n_lanes x n_groups): the input is failed then."""
        self._noise: list[np.random.Generator | None] = []
        self._widths = [g[2] for g in groups]
        for j, (name, has_sensor, _width) in enumerate(groups):
            key = group_key(name)
            if not (has_sensor and settings.fails(name)):
                self._noise.append(None)
                continue
            rng = seeding.rng(int(seed), FAILURES, _SCHEDULE, int(agent), key)
            for lane in range(n_lanes):
                for start, end in outages(settings, rng, duration):
                    self.down[(times >= start) & (times < end), lane, j] = True
            self._noise.append(
                seeding.rng(int(seed), FAILURES, _NOISE, int(agent), key)
                if settings.mode == "noise"
                else None
            )
        self._held = np.zeros((n_lanes, int(sum(self._widths))), dtype=np.float32)

    def schedule(self) -> dict[str, np.ndarray]:
        """Group -> (n_observations x n_lanes): True where that input is failed."""
        return {name: self.down[:, :, j].copy() for j, name in enumerate(self.names)}

    def failed_groups(self, index: int) -> frozenset[str]:
        """The groups with a failed lane at observation ``index``."""
        row = self.down[min(index, len(self.down) - 1)].any(axis=0)
        return frozenset(n for n, d in zip(self.names, row, strict=True) if d)

    def apply(self, out: np.ndarray, index: int) -> None:
        """Show observation ``index`` (n_lanes x per-lane width) as failed, in place."""
        down = self.down[min(index, len(self.down) - 1)]
        mode = self.settings.mode
        start = 0
        for j, width in enumerate(self._widths):
            cols = slice(start, start + width)
            start += width
            lanes = down[:, j]
            gen = self._noise[j]
            if mode == "noise" and gen is not None:
                z = gen.standard_normal((out.shape[0], width)).astype(np.float32)
                if lanes.any():
                    noisy = out[lanes, cols] + self.settings.noise * z[lanes]
                    out[lanes, cols] = np.maximum(noisy, 0.0)
            elif mode == "hold":
                self._held[~lanes, cols] = out[~lanes, cols]
                out[lanes, cols] = self._held[lanes, cols]
            elif lanes.any():
                out[lanes, cols] = 0.0


def draw_failures(
    settings: FailureSettings,
    seed: int,
    groups: Sequence[Any],
    widths: Sequence[int],
    lanes: Sequence[int],
    scenario: Any,
) -> list[EpisodeFailures]:
    """Every signal's failures of the episode of env seed ``seed``, in agent order.

    Args:
        settings: the failure model.
        seed: the episode's env seed.
        groups: the env's feature groups (:class:`~.observations.FeatureGroup`), in
            observation order.
        widths: each group's values per lane.
        lanes: each signal's observed lanes, in agent order.
        scenario: the scenario (its decisions and step length time the
            observations).
    """
    times = np.arange(scenario.n_decisions + 1, dtype=np.float64) * scenario.step_length
    described = [
        (g.name, bool(g.sensors), int(w)) for g, w in zip(groups, widths, strict=True)
    ]
    return [
        EpisodeFailures(settings, seed, i, described, n, times)
        for i, n in enumerate(lanes)
    ]


def failures_by_signal(
    settings: FailureSettings | None,
    seed: int,
    groups: Sequence[Any],
    widths: Sequence[int],
    lanes: Mapping[str, int],
    scenario: Any,
) -> dict[str, EpisodeFailures]:
    """:func:`draw_failures` keyed by signal; empty without a failure model.

    ``lanes`` maps each signal, in agent order, to its number of lanes.
    """
    if settings is None:
        return {}
    drawn = draw_failures(
        settings, seed, groups, widths, list(lanes.values()), scenario
    )
    return dict(zip(lanes, drawn, strict=True))
