"""The named problems that the command line and configs know.

One table maps each name to a factory and its documented defaults; a factory's keyword
arguments are the problem's options (``tscobs ... -o size=8``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import inspect
import json
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tscobs.envs.tsc.observations import RESCO_GROUPS
from tscobs.errors import ProblemError, ScenarioError, UnknownNameError, unknown
from tscobs.problems.base import GymProblem, Problem

__all__ = [
    "PROBLEMS",
    "ProblemSpec",
    "make_problem",
    "problem_names",
    "problem_options",
    "recipe",
    "spec",
]


def gridworld(
    size: int = 10,
    horizon: int = 20,
    policy: str = "sign",
    policy_options: Mapping[str, Any] | None = None,
    standardize: int = 0,
    balance: bool = False,
) -> GymProblem:
    """The grid world of the method's Section 3.2 (groups x, y, t; sign policies).

    ``policy_options`` are the family's own (:attr:`PolicyFamily.OPTIONS`, e.g.
    ``hidden`` of ``mlp``, ``temperature`` of ``softmax``); every problem here takes
    them the same way. So do ``standardize`` (random policies see standardized
    inputs, by the statistics of that many uniform-random pilot episodes; 0: raw)
    and ``balance`` (with it, every group carries the same input variance).
    """
    from tscobs.envs.gridworld import GROUPS, BatchedGridWorld, GridWorldEnv

    return GymProblem(
        functools.partial(GridWorldEnv, size=size, horizon=horizon),
        GROUPS,
        policy=policy,
        policy_options=policy_options,
        batched_env_fn=functools.partial(BatchedGridWorld, size=size, horizon=horizon),
        name="gridworld",
        config={"size": size, "horizon": horizon},
        standardize=standardize,
        balance=balance,
        describe_env=False,  # the name and config say it all (fingerprints kept)
    )


def planted(
    length: int = 20,
    noise: float = 3.0,
    policy: str = "linear",
    noise_groups: int = 2,
    policy_options: Mapping[str, Any] | None = None,
    standardize: int = 0,
    balance: bool = False,
) -> GymProblem:
    """A check problem: informative groups a, b and noise groups noise1, noise2, ..."""
    from tscobs.problems.planted import planted_problem

    return planted_problem(
        length=length,
        noise=noise,
        policy=policy,
        noise_groups=noise_groups,
        policy_options=policy_options,
        standardize=standardize,
        balance=balance,
    )


def paddle(
    variant: str = "baseline",
    max_steps: int = 1000,
    policy: str = "mlp",
    policy_options: Mapping[str, Any] | None = None,
    standardize: int = 0,
    balance: bool = False,
) -> GymProblem:
    """Paddle, a single-player Pong (5 groups; two-layer MLP policies)."""
    from tscobs.envs.paddle import GROUPS, BatchedPaddle, PaddleEnv, settings

    settings(variant)  # an unknown variant fails here, naming the valid ones
    return GymProblem(
        functools.partial(PaddleEnv, variant=variant, max_steps=max_steps),
        GROUPS,
        policy=policy,
        policy_options=policy_options,
        batched_env_fn=functools.partial(
            BatchedPaddle, variant=variant, max_steps=max_steps
        ),
        max_steps=max_steps,
        name="paddle" if variant == "baseline" else f"paddle-{variant}",
        config={"variant": variant, "max_steps": max_steps},
        standardize=standardize,
        balance=balance,
        describe_env=False,  # the name and config say it all (fingerprints kept)
    )


@dataclass(frozen=True)
class ProblemSpec:
    """A named problem: its factory and the budget its experiments use by default.

    Attributes:
        factory: keyword options -> Problem.
        description: one line for ``tscobs problems``.
        n_policies: default random policies per mask.
        n_rollouts: default episodes per policy.
    """

    factory: Callable[..., Problem]
    description: str
    n_policies: int
    n_rollouts: int


PROBLEMS: dict[str, ProblemSpec] = {
    "gridworld": ProblemSpec(gridworld, "grid world, Section 3.2", 1000, 10),
    "paddle": ProblemSpec(paddle, "single-player Pong", 500, 5),
    "planted": ProblemSpec(
        planted,
        "known answer: a, b matter",
        1000,
        2,
    ),
}
"""Every named problem."""


def traffic(
    map: str = "ingolstadt7",
    groups: str = "+".join(RESCO_GROUPS),
    controlled: str = "",
    policy: str = "linear",
    policy_options: Mapping[str, Any] | None = None,
    end_time: int = 0,
    max_green: int = 0,
    scale: str = "drq_norm",
    cells: int = 20,
    cell_length: float = 10.0,
    standardize: int = 0,
    balance: bool = False,
    failure_rate: float = 0.0,
    failure_minutes: float = 30.0,
    failure_mode: str = "zero",
    failure_noise: float = 0.0,
    failure_groups: str = "",
) -> Problem:
    """A RESCO map as a search problem (one random policy per controlled signal).

    ``controlled`` is a comma-separated list of signal ids ("" for the map's RESCO
    lights); ``end_time`` 0 keeps the map's end; ``max_green`` 0 means no limit;
    ``cells`` and ``cell_length`` shape the cell groups (``position``, ``spatial``);
    ``standardize`` N: random policies see each input standardized by the statistics
    of N uniform-random pilot episodes (0: the ``scale`` alone); ``balance``: with
    it, every group carries the same input variance whatever its number of lanes.
    ``failure_rate`` P (per hour, 0: off) switches on sensor failures of mean
    ``failure_minutes``, a failed input showing ``failure_mode`` (``zero``, ``hold``
    or ``noise`` of standard deviation ``failure_noise``;
    :mod:`tscobs.envs.tsc.failures`), of the groups in ``failure_groups`` (joined by
    ``+``; "": every group with a sensor).
    """
    from tscobs.envs.tsc.failures import failure_settings
    from tscobs.envs.tsc.network import maps
    from tscobs.envs.tsc.observations import GROUPS

    names = [g.strip() for g in groups.split("+") if g.strip()]
    failures = failure_settings(
        failure_rate,
        failure_minutes,
        failure_mode,
        failure_noise,
        [g.strip() for g in failure_groups.split("+") if g.strip()],
        [(g, bool(GROUPS[g].sensors)) for g in names if g in GROUPS],
    )
    from tscobs.problems.traffic import TrafficProblem

    where: Any = map
    if map not in maps():  # a folder of one's own: the problem is named after it
        where = _folder_scenario(map, end_time)
    ids = _controlled_ids(map, controlled)
    return TrafficProblem(
        where,
        names,
        ids or None,
        policy,
        policy_options=policy_options,
        end_time=end_time or None,
        max_green=max_green or None,
        scale=scale,
        cells=cells,
        cell_length=cell_length,
        standardize=standardize,
        balance=balance,
        failures=failures,
    )


def _folder_scenario(folder: str, end_time: int) -> Any:
    """The scenario in ``folder``, checked: its files, and that it has signals."""
    import xml.etree.ElementTree as ET

    from tscobs.envs.tsc.network import find_scenario, signal_ids

    sc = find_scenario(folder, end_time=end_time or None)
    sc = dataclasses.replace(sc, name=Path(folder).resolve().name)
    try:
        lights = signal_ids(sc.net)
    except ET.ParseError as error:
        raise ScenarioError(f"cannot read net file {str(sc.net)!r}: {error}") from None
    if not lights:
        raise ScenarioError(
            f"net file {str(sc.net)!r} has no traffic lights (no tlLogic): there is "
            "no signal to control; build it with netconvert --tls.guess, or generate "
            "one with `tscobs networks generate`"
        )
    return sc


def _controlled_ids(map_name: str, controlled: str) -> list[str]:
    """The signal ids of ``controlled``, checked against the map's net file.

    The check reads the net file (a fraction of a second), so a typo is reported
    before SUMO spends seconds loading the network.
    """
    if not controlled.strip():
        return []
    ids = [c.strip() for c in controlled.split(",")]
    if not all(ids):
        raise ProblemError(
            f"controlled={controlled!r} has an empty signal id; give ids separated "
            "by commas, e.g. controlled=ID1,ID2"
        )
    from tscobs.envs.tsc.network import find_scenario, signal_ids

    known = signal_ids(find_scenario(map_name).net)
    unknown_ids = [i for i in ids if i not in known]
    if unknown_ids:
        shown = ", ".join(known[:30]) + (" ..." if len(known) > 30 else "")
        raise ProblemError(
            f"unknown signal {unknown_ids[0]!r} on {map_name}; valid: {shown}"
        )
    return ids


def _traffic_spec(name: str) -> ProblemSpec:
    return ProblemSpec(
        functools.partial(traffic, name),
        "RESCO map (SUMO)",
        500,
        1,
    )


def problem_names() -> list[str]:
    """Every named problem: the secondary ones and the RESCO maps."""
    from tscobs.envs.tsc.network import maps

    return [*PROBLEMS, *maps()]


def problem_options(name: str) -> dict[str, Any]:
    """The options of problem ``name`` and their defaults.

    A factory's keyword arguments, with ``policy_options`` replaced by every policy
    family's options (:func:`tscobs.policies.family_options`), right after
    ``policy``.
    """
    from tscobs.policies import family_options

    spec = _spec(name)
    options: dict[str, Any] = {}
    for p in inspect.signature(spec.factory).parameters.values():
        if p.default is inspect.Parameter.empty:
            continue
        if p.name == "policy_options":
            continue
        options[p.name] = p.default
        if p.name == "policy":
            options.update(family_options())
    return options


def _spec(name: str) -> ProblemSpec:
    if name in PROBLEMS:
        return PROBLEMS[name]
    from tscobs.envs.tsc.network import maps

    if name in maps():
        return _traffic_spec(name)
    if Path(name).is_dir():
        return ProblemSpec(
            functools.partial(traffic, name), "your SUMO network (a folder)", 500, 1
        )
    raise UnknownNameError(
        unknown("problem", name, problem_names())
        + " (or a folder holding one .net.xml and .rou.xml files: your own network, "
        "e.g. from `tscobs networks generate`)"
    )


def spec(name: str) -> ProblemSpec:
    """The named problem's factory, description and default budget."""
    return _spec(name)


_KINDS = {int: "an integer", float: "a number", bool: "true or false"}


def _coerce(name: str, key: str, value: Any, default: Any) -> Any:
    if not isinstance(value, str) or isinstance(default, str) or default is None:
        return value
    try:
        if isinstance(default, bool):
            lowered = value.lower()
            if lowered not in ("true", "false", "1", "0", "yes", "no"):
                raise ValueError(value)
            return lowered in ("true", "1", "yes")
        return type(default)(value)
    except ValueError:
        raise ProblemError(
            f"option {key}={value!r} of problem {name} must be "
            f"{_KINDS.get(type(default), type(default).__name__)}"
        ) from None


def make_problem(name: str, options: Mapping[str, Any] | None = None) -> Problem:
    """Build the named problem; string options are converted to the option's type.

    Raises:
        UnknownNameError: an unknown problem or option (the message lists the valid
            ones).
    """
    from tscobs.policies import family_options, options_of

    spec = _spec(name)
    defaults = problem_options(name)
    shared = family_options()
    kwargs: dict[str, Any] = {}
    chosen: dict[str, Any] = {}
    for key, value in (options or {}).items():
        if key not in defaults:
            raise UnknownNameError(
                f"problem {name} has no option {key!r}; "
                f"valid: {', '.join(sorted(defaults))}"
            )
        value = _coerce(name, key, value, defaults[key])
        if key in shared:
            chosen[key] = value
        else:
            kwargs[key] = value
    if "policy" in defaults:
        # The chosen family's options, at their defaults unless given; another
        # family's options are accepted and have no effect.
        family = str(kwargs.get("policy", defaults["policy"]))
        kwargs["policy_options"] = options_of(family, {**shared, **chosen})
    try:
        problem = spec.factory(**kwargs)
    except ValueError as error:
        if isinstance(error, ProblemError):
            raise
        raise ProblemError(f"problem {name}: {error}") from None
    given = {k: v for k, v in kwargs.items() if k != "policy_options"}
    _remember(problem, {"name": name, "options": {**given, **chosen}})
    return problem


_RECIPES: weakref.WeakKeyDictionary[Any, str] = weakref.WeakKeyDictionary()
"""Each problem :func:`make_problem` made -> its recipe, as JSON."""


def _remember(problem: Problem, made: dict[str, Any]) -> None:
    try:
        text = json.dumps(made, sort_keys=True, allow_nan=False)
    except (TypeError, ValueError):
        return  # an option that is not JSON (a Python object): no recipe
    with contextlib.suppress(TypeError):  # a problem that cannot be weakly referenced
        _RECIPES[problem] = text


def recipe(problem: Problem) -> dict[str, Any] | None:
    """How :func:`make_problem` made ``problem``: ``{"name": NAME, "options": {...}}``.

    ``make_problem(**recipe)`` makes it again (with the options as given, converted
    to their types). ``None`` for a problem made otherwise, or with an option that is
    not JSON. The store records it with each experiment (``tscobs report`` rebuilds
    the problem from it).
    """
    try:
        text = _RECIPES.get(problem)
    except TypeError:
        return None
    return None if text is None else dict(json.loads(text))
