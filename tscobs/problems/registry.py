"""The named problems that the command line and configs know.

One table maps each name to a factory and the dataclass of its options
(:mod:`tscobs.problems.options`), whose fields are the problem's options
(``tscobs ... -o size=8``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import json
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tscobs.errors import ProblemError, ScenarioError, UnknownNameError, unknown
from tscobs.problems.base import Problem
from tscobs.problems.gym import GymProblem
from tscobs.problems.options import (
    GridworldOptions,
    GymOptions,
    PaddleOptions,
    PlantedOptions,
    TrafficOptions,
    listed,
)

__all__ = [
    "PROBLEMS",
    "ProblemSpec",
    "make_problem",
    "problem_names",
    "problem_options",
    "recipe",
    "spec",
]


def gridworld(o: GridworldOptions) -> GymProblem:
    """The grid world of the method's Section 3.2 (groups x, y, t; sign policies).

    ``policy_options`` are the family's own (:attr:`PolicyFamily.OPTIONS`, e.g.
    ``hidden`` of ``mlp``, ``temperature`` of ``softmax``); every problem here takes
    them the same way, and ``standardize`` and ``balance`` too
    (:mod:`tscobs.problems.options`).
    """
    from tscobs.envs.gridworld import GROUPS, BatchedGridWorld, GridWorldEnv

    return GymProblem(
        functools.partial(GridWorldEnv, size=o.size, horizon=o.horizon),
        GROUPS,
        o.policy,
        GymOptions(
            policy_options=o.policy_options,
            name="gridworld",
            config={"size": o.size, "horizon": o.horizon},
            standardize=o.standardize,
            balance=o.balance,
            describe_env=False,  # the name and config say it all (fingerprints kept)
        ),
        batched_env_fn=functools.partial(
            BatchedGridWorld, size=o.size, horizon=o.horizon
        ),
    )


def planted(o: PlantedOptions) -> GymProblem:
    """A check problem: informative groups a, b and noise groups noise1, noise2, ..."""
    from tscobs.problems.planted import planted_problem

    return planted_problem(o)


def paddle(o: PaddleOptions) -> GymProblem:
    """Paddle, a single-player Pong (5 groups; two-layer MLP policies)."""
    from tscobs.envs.paddle import GROUPS, BatchedPaddle, PaddleEnv, settings

    settings(o.variant)  # an unknown variant fails here, naming the valid ones
    return GymProblem(
        functools.partial(PaddleEnv, variant=o.variant, max_steps=o.max_steps),
        GROUPS,
        o.policy,
        GymOptions(
            policy_options=o.policy_options,
            max_steps=o.max_steps,
            name="paddle" if o.variant == "baseline" else f"paddle-{o.variant}",
            config={"variant": o.variant, "max_steps": o.max_steps},
            standardize=o.standardize,
            balance=o.balance,
            describe_env=False,  # the name and config say it all (fingerprints kept)
        ),
        batched_env_fn=functools.partial(
            BatchedPaddle, variant=o.variant, max_steps=o.max_steps
        ),
    )


@dataclass(frozen=True)
class ProblemSpec:
    """A named problem: its factory and the budget its experiments use by default.

    Attributes:
        factory: its options (an instance of ``options``) -> Problem.
        description: one line for ``tscobs problems``.
        n_policies: default random policies per mask.
        n_rollouts: default episodes per policy.
        options: the dataclass of its options (:mod:`tscobs.problems.options`).
    """

    factory: Callable[[Any], Problem]
    description: str
    n_policies: int
    n_rollouts: int
    options: type


PROBLEMS: dict[str, ProblemSpec] = {
    "gridworld": ProblemSpec(
        gridworld, "grid world, Section 3.2", 1000, 10, GridworldOptions
    ),
    "paddle": ProblemSpec(paddle, "single-player Pong", 500, 5, PaddleOptions),
    "planted": ProblemSpec(
        planted, "known answer: a, b matter", 1000, 2, PlantedOptions
    ),
}
"""Every named problem."""


def traffic(map: str, o: TrafficOptions) -> Problem:
    """A RESCO map (or a folder of one's own) as a search problem.

    One random policy per controlled signal; the options are
    :class:`~tscobs.problems.options.TrafficOptions`. The ``controlled`` ids are
    checked against the map's net file.
    """
    from tscobs.envs.tsc.network import maps
    from tscobs.problems.traffic import TrafficProblem, option_failures

    option_failures(o)  # a failure option that cannot be: before any file is read
    where: Any = map
    if map not in maps():  # a folder of one's own: the problem is named after it
        where = _folder_scenario(map, o.end_time)
    _check_controlled(map, o.controlled)
    return TrafficProblem(where, o)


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


def _check_controlled(map_name: str, controlled: str) -> None:
    """Check the signal ids of ``controlled`` against the map's net file.

    The check reads the net file (a fraction of a second), so a typo is reported
    before SUMO spends seconds loading the network.
    """
    from tscobs.problems.traffic import controlled_ids

    ids = controlled_ids(controlled)
    if not ids:
        return
    from tscobs.envs.tsc.network import find_scenario, signal_ids

    known = signal_ids(find_scenario(map_name).net)
    unknown_ids = [i for i in ids if i not in known]
    if unknown_ids:
        shown = ", ".join(known[:30]) + (" ..." if len(known) > 30 else "")
        raise ProblemError(
            f"unknown signal {unknown_ids[0]!r} on {map_name}; valid: {shown}"
        )


def _traffic_spec(name: str) -> ProblemSpec:
    return ProblemSpec(
        functools.partial(traffic, name), "RESCO map (SUMO)", 500, 1, TrafficOptions
    )


def problem_names() -> list[str]:
    """Every named problem: the secondary ones and the RESCO maps."""
    from tscobs.envs.tsc.network import maps

    return [*PROBLEMS, *maps()]


def problem_options(name: str) -> dict[str, Any]:
    """The options of problem ``name`` and their defaults.

    The fields of its options class (:mod:`tscobs.problems.options`), with
    ``policy_options`` replaced by every policy family's options
    (:func:`tscobs.problems.policies.family_options`), right after ``policy``.
    """
    from tscobs.problems.policies import family_options

    options: dict[str, Any] = {}
    for key, default in listed(_spec(name).options).items():
        options[key] = default
        if key == "policy":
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
            functools.partial(traffic, name),
            "your SUMO network (a folder)",
            500,
            1,
            TrafficOptions,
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
    from tscobs.problems.policies import family_options, options_of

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
        problem = spec.factory(spec.options(**kwargs))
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
