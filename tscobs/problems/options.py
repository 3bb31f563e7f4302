"""The options of each named problem (``tscobs ... -o key=value``), one dataclass each.

A field is an option: its name, its type and its default are what ``tscobs problems``
lists and what :func:`tscobs.problems.registry.make_problem` converts a string to.
``policy_options`` is not an option of its own: it carries the chosen policy family's
options (``hidden``, ``temperature``, ...;
:func:`tscobs.problems.policies.family_options`), which are listed in its place.

Every problem takes ``policy``, ``standardize`` (random policies see each input
standardized by the statistics of that many uniform-random pilot episodes; 0: raw) and
``balance`` (with it, every group carries the same input variance).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tscobs.envs.tsc.observations import RESCO_GROUPS

__all__ = [
    "GridworldOptions",
    "GymOptions",
    "PaddleOptions",
    "PlantedOptions",
    "TrafficOptions",
    "gym_options",
    "listed",
]


@dataclass(frozen=True)
class GridworldOptions:
    """The grid world of the method's Section 3.2 (groups x, y, t; sign policies)."""

    size: int = 10
    horizon: int = 20
    policy: str = "sign"
    policy_options: Mapping[str, Any] | None = None
    standardize: int = 0
    balance: bool = False


@dataclass(frozen=True)
class PlantedOptions:
    """A check problem: informative groups a, b and noise groups noise1, noise2, ..."""

    length: int = 20
    noise: float = 3.0
    policy: str = "linear"
    noise_groups: int = 2
    policy_options: Mapping[str, Any] | None = None
    standardize: int = 0
    balance: bool = False


@dataclass(frozen=True)
class PaddleOptions:
    """Paddle, a single-player Pong (5 groups; two-layer MLP policies)."""

    variant: str = "baseline"
    max_steps: int = 1000
    policy: str = "mlp"
    policy_options: Mapping[str, Any] | None = None
    standardize: int = 0
    balance: bool = False


@dataclass(frozen=True)
class TrafficOptions:
    """A RESCO map, or a network of one's own, as a search problem.

    Attributes:
        groups: the feature groups searched over, joined by ``+``.
        controlled: signal ids separated by commas ("": the map's RESCO lights).
        policy: the random policy family (``linear``, ``mlp``, ``softmax``).
        policy_options: the family's own options (see the module's note).
        end_time: end episodes at this simulation second (0: the map's end).
        max_green: force a change after a green is held this long (0: no limit).
        scale: ``drq_norm`` (RESCO's) or ``raw``.
        cells: cells per lane of the cell groups (``position``, ``spatial``).
        cell_length: metres per cell of the cell groups.
        standardize: pilot episodes for standardized inputs (0: ``scale`` alone).
        balance: with ``standardize``, the same input variance for every group.
        failure_rate: sensor failures per hour (0: off;
            :mod:`tscobs.envs.tsc.failures`).
        failure_minutes: a failure's mean length.
        failure_mode: what a failed input shows: ``zero``, ``hold`` or ``noise``.
        failure_noise: the standard deviation of ``noise``.
        failure_groups: the groups that fail, joined by ``+`` ("": every group with
            a sensor).
    """

    groups: str = "+".join(RESCO_GROUPS)
    controlled: str = ""
    policy: str = "linear"
    policy_options: Mapping[str, Any] | None = None
    end_time: int = 0
    max_green: int = 0
    scale: str = "drq_norm"
    cells: int = 20
    cell_length: float = 10.0
    standardize: int = 0
    balance: bool = False
    failure_rate: float = 0.0
    failure_minutes: float = 30.0
    failure_mode: str = "zero"
    failure_noise: float = 0.0
    failure_groups: str = ""


@dataclass(frozen=True)
class GymOptions:
    """How :class:`~tscobs.problems.base.GymProblem` rolls out any Gymnasium env.

    Not a named problem's options: what a problem made in Python gives with its env
    and groups (the named problems' factories make theirs from their options).

    Attributes:
        policy_options: options for a policy family given by name (its
            ``OPTIONS``), e.g. ``{"hidden": 8}`` or ``{"temperature": 2.0}``.
        max_steps: an episode still running after this many steps is cut there.
        name: a short name for reports.
        config: what else determines the returns (env settings), for fingerprints.
        version: the trajectory version, part of the store's fingerprint: bump it
            whenever a change to the env's code changes what a seed gives, so that
            rollouts stored by the old code are not reused.
        standardize: random policies see standardized inputs, by the statistics of
            this many uniform-random pilot episodes (0: raw inputs;
            :mod:`tscobs.problems.standardize`).
        balance: with ``standardize``, each group's inputs scaled so that every
            group carries the same total input variance.
        describe_env: put the env's spec (id, kwargs, episode limit), class and
            spaces in the problem's config, so that two envs, or one env made with
            other arguments, never share stored rollouts. The named problems of the
            registry pass False: their name and config say all of it, and their
            stores keep the fingerprints they had.
    """

    policy_options: Mapping[str, Any] | None = None
    max_steps: int = 10_000
    name: str = "gym"
    config: Mapping[str, Any] | None = None
    version: int = 1
    standardize: int = 0
    balance: bool = False
    describe_env: bool = True


def gym_options(options: GymOptions | None, old: dict[str, Any]) -> GymOptions:
    """GymProblem's options: as given, else from its old keywords (warned).

    Raises:
        TypeError: a keyword it never had, or options and old keywords both.
    """
    from tscobs.legacy import OldForm

    form = OldForm(
        "GymProblem",
        {"options": tuple(f.name for f in dataclasses.fields(GymOptions))},
        {"options": "GymProblem(env_fn, groups, policy, GymOptions(...))"},
    )
    given = form.read((), old, {"options": options}, stacklevel=4)["options"]
    return options if options is not None else GymOptions(**given)


def listed(options: type) -> dict[str, Any]:
    """An options class's options and their defaults, in order (no policy_options)."""
    return {
        f.name: f.default
        for f in dataclasses.fields(options)
        if f.name != "policy_options"
    }
