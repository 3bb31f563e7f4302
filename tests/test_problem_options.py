"""Each named problem's options are the fields of one dataclass (issue 43)."""

from __future__ import annotations

import dataclasses

import pytest

from tscobs.errors import ProblemError, UnknownNameError
from tscobs.problems.options import TrafficOptions
from tscobs.problems.policies import family_options
from tscobs.problems.registry import make_problem, problem_options, spec


@pytest.mark.parametrize("name", ["gridworld", "paddle", "planted", "ingolstadt7"])
def test_the_listed_options_are_the_fields_with_the_families_after_policy(name):
    fields = [f.name for f in dataclasses.fields(spec(name).options)]
    listed = list(problem_options(name))
    at = fields.index("policy") + 1
    expected = [*fields[:at], *family_options()]
    expected += [f for f in fields[at:] if f != "policy_options"]
    assert listed == expected
    defaults = {f.name: f.default for f in dataclasses.fields(spec(name).options)}
    assert all(problem_options(name)[k] == defaults[k] for k in defaults if k in listed)


def test_string_options_become_the_fields_types():
    problem = make_problem("gridworld", {"size": "8", "horizon": "12"})
    assert problem.config()["size"] == 8 and problem.config()["horizon"] == 12
    with pytest.raises(ProblemError, match="size='eight' of problem gridworld must be"):
        make_problem("gridworld", {"size": "eight"})
    with pytest.raises(UnknownNameError, match=r"no option 'sise'; valid: .*size"):
        make_problem("gridworld", {"sise": "8"})


def test_traffic_options_reach_the_problem():
    problem = make_problem("ingolstadt7", {"max_green": "60", "groups": "phase+queue"})
    assert problem.max_green == 60 and problem.groups == ("phase", "queue")
    assert TrafficOptions().max_green == 0  # 0 is "no limit", None on the problem
    assert make_problem("ingolstadt7").max_green is None
