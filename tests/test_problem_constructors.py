"""The problems' constructors take their options whole (issue 43).

``GymProblem(env_fn, groups, policy, GymOptions(...))``,
``TrafficProblem(map, TrafficOptions(...))``, ``planted_problem(PlantedOptions(...))``
and ``custom(net, routes, clock=Clock(...))``; the old keyword forms give the very same
problem (config and store fingerprint) for one more release, each use warning at the
caller's line and naming the new form.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import tscobs
from tscobs import Budget
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.envs.tsc.failures import failure_settings
from tscobs.envs.tsc.network import Clock, custom, scenario
from tscobs.errors import ProblemError, ScenarioError
from tscobs.fingerprint import problem_fingerprint
from tscobs.problems import GymOptions, GymProblem, PlantedOptions, TrafficOptions
from tscobs.problems.registry import make_problem
from tscobs.problems.traffic import TrafficProblem
from tscobs.testing import planted_problem


def _same(a, b):
    assert a.config() == b.config()
    assert problem_fingerprint(a, 0) == problem_fingerprint(b, 0)


def _old(match, make):
    """``make()`` under the old form: it warns once, at this test's line."""
    with pytest.warns(DeprecationWarning, match=match) as record:
        made = make()
    assert len(record) == 1 and record[0].filename == __file__
    assert "the old form goes in the next release" in str(record[0].message)
    return made


def test_gym_problem_old_keywords_give_the_same_problem():
    env = functools.partial(GridWorldEnv, size=6)
    options = GymOptions(
        policy_options={"hidden": 4},
        max_steps=30,
        name="grid6",
        config={"size": 6},
        version=2,
    )
    new = GymProblem(env, GROUPS, "mlp", options)
    old = _old(
        r"GymOptions\(",
        lambda: GymProblem(
            env,
            GROUPS,
            policy="mlp",
            policy_options={"hidden": 4},
            max_steps=30,
            name="grid6",
            config={"size": 6},
            version=2,
        ),
    )
    _same(new, old)
    assert new.max_steps == 30 and new.version == 2 and new.name == "grid6"
    a = tscobs.evaluate(new, "all", Budget(n_policies=8, n_rollouts=1, seed=2)).returns
    np.testing.assert_array_equal(
        a,
        tscobs.evaluate(old, "all", Budget(n_policies=8, n_rollouts=1, seed=2)).returns,
    )


def test_gym_problem_old_form_refusals():
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_step'"):
        GymProblem(GridWorldEnv, GROUPS, "sign", max_step=3)
    with pytest.raises(
        TypeError, match=r"give options= or its old keywords \(.*\), not both"
    ):
        GymProblem(GridWorldEnv, GROUPS, "sign", GymOptions(), max_steps=3)
    with pytest.raises(ProblemError, match="max_steps must be at least 1, got 0"):
        GymProblem(GridWorldEnv, GROUPS, "sign", GymOptions(max_steps=0))


def test_the_named_gym_problems_keep_their_fingerprints():
    # The registry's factories make their GymProblem with GymOptions now: what the
    # old keywords made, down to the key of every stored rollout.
    old = _old(
        "GymProblem",
        lambda: GymProblem(
            functools.partial(GridWorldEnv, size=10, horizon=20),
            GROUPS,
            policy="sign",
            name="gridworld",
            config={"size": 10, "horizon": 20},
            describe_env=False,
        ),
    )
    _same(make_problem("gridworld"), old)


def test_planted_problem_old_forms_give_the_same_problem():
    new = planted_problem(
        PlantedOptions(noise=2.0, policy="mlp", noise_groups=3), batched=False
    )
    keywords = _old(
        r"planted_problem\(PlantedOptions",
        lambda: planted_problem(
            noise=2.0, policy="mlp", noise_groups=3, batched=False, hidden=16
        ),
    )
    _same(new, keywords)
    assert new.batched_env_fn is None and keywords.batched_env_fn is None
    assert new.config()["policy_options"] == {"hidden": 16}  # mlp's default
    positional = _old(
        "planted_problem", lambda: planted_problem(20, 3.0, "mlp", True, 8)
    )
    assert positional.config()["policy_options"] == {"hidden": 8}
    assert positional.batched_env_fn is not None
    _same(
        positional,
        planted_problem(PlantedOptions(policy="mlp", policy_options={"hidden": 8})),
    )
    _same(planted_problem(), make_problem("planted"))


def test_planted_problem_old_form_refusals():
    with pytest.raises(TypeError, match="unexpected keyword argument 'noises'"):
        planted_problem(noises=2)
    with pytest.raises(TypeError, match="multiple values for argument 'length'"):
        planted_problem(20, length=20)
    with pytest.raises(ValueError, match="noise_groups must be >= 0, got -1"):
        planted_problem(PlantedOptions(noise_groups=-1))


def test_traffic_problem_old_keywords_give_the_same_problem():
    options = TrafficOptions(
        groups="phase+queue+position",
        policy="softmax",
        policy_options={"temperature": 5.0},
        end_time=57700,
        max_green=60,
        cells=4,
        cell_length=7.5,
        failure_rate=2.0,
        failure_groups="queue",
    )
    new = TrafficProblem("ingolstadt7", options, reward="wait_norm", name="short")
    old = _old(
        r"TrafficProblem\(map, TrafficOptions",
        lambda: TrafficProblem(
            "ingolstadt7",
            ("phase", "queue", "position"),
            policy="softmax",
            policy_options={"temperature": 5.0},
            end_time=57700,
            max_green=60,
            scale="drq_norm",
            cells=4,
            cell_length=7.5,
            failures=failure_settings(2.0, groups=["queue"]),
            reward="wait_norm",
            name="short",
        ),
    )
    _same(new, old)
    assert new.config()["failures"]["groups"] == ["queue"]
    assert (new.end_time, new.max_green, new.cells) == (57700, 60, 4)
    # make_problem builds it from the same options: the same problem.
    _same(
        make_problem("ingolstadt7", {"groups": "phase+queue", "end_time": "58200"}),
        TrafficProblem(
            "ingolstadt7", TrafficOptions(groups="phase+queue", end_time=58200)
        ),
    )


def test_a_traffic_problem_without_options_is_what_it_was():
    # No options: the old defaults, the scale recorded as not given (the config of
    # every problem made so before, and so its stores' keys).
    plain = TrafficProblem(scenario("ingolstadt7"))
    assert plain.config()["scale"] is None
    assert plain.groups == tuple(TrafficOptions().groups.split("+"))
    assert TrafficProblem("ingolstadt7", TrafficOptions()).config()["scale"] == (
        "drq_norm"
    )


def test_traffic_problem_refusals():
    with pytest.raises(ProblemError, match="has an empty signal id"):
        TrafficProblem("ingolstadt7", TrafficOptions(controlled="a,,b"))
    with pytest.raises(ProblemError, match="failure_rate must be at least 0"):
        TrafficProblem("ingolstadt7", TrafficOptions(failure_rate=-1.0))
    with pytest.raises(ProblemError, match="phase has no sensor"):
        TrafficProblem(
            "ingolstadt7", TrafficOptions(failure_rate=1.0, failure_groups="phase")
        )
    with pytest.raises(TypeError, match="unexpected keyword argument 'group'"):
        TrafficProblem("ingolstadt7", group=("phase",))
    with pytest.raises(TypeError, match="multiple values for argument 'groups'"):
        TrafficProblem("ingolstadt7", ("phase",), groups=("wait",))


def test_custom_old_keywords_give_the_same_scenario():
    root = scenario("cologne1")
    new = custom(root.net, list(root.routes), end_time=26000, clock=Clock(5, 2, 25200))
    old = _old(
        r"clock=Clock\(",
        lambda: custom(
            root.net,
            list(root.routes),
            end_time=26000,
            step_length=5,
            yellow_length=2,
            start_time=25200,
        ),
    )
    assert new == old and (new.step_length, new.yellow_length) == (5, 2)
    assert custom(root.net, list(root.routes), end_time=26000).step_length == 10
    with pytest.raises(ScenarioError, match="yellow length must be in"):
        custom(root.net, list(root.routes), end_time=26000, clock=Clock(5, 5))
