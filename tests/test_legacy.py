"""The one mechanism for the old call forms of issue 43 (:mod:`tscobs.legacy`).

An :class:`~tscobs.legacy.OldForm` reads a call's old arguments into the new
parameters they belong to, refuses what Python would refuse and a setting given both
ways (before any warning), and warns once, naming the new form, at the caller's line.
Every public function with an old form uses it: the engine's (through
:func:`~tscobs.engine.settings.engine_form`) and the problems', the statistics' and the
studies'.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import tscobs
from tscobs import stats
from tscobs.engine.settings import NEW_FORMS, engine_form
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.legacy import OldForm, old_form
from tscobs.problems import GymProblem
from tscobs.testing import planted_problem
from tscobs.train.robustness import evaluate_robustness

TAIL = "(the old form goes in the next release)"

FORM = OldForm(
    "f",
    {"options": ("a", "b"), "clock": ("step",)},
    {"options": "options=Options({})", "clock": "clock=Clock({})"},
    ("a", "b"),
    before=1,
)


def f(x, options=None, *legacy, clock=None, **old):
    """A function with an old form: f(x, a, b, step=...) became f(x, Options, clock)."""
    return FORM.read(legacy, old, {"options": options, "clock": clock})


def g(x, options=None, **old):
    """The old form read one helper further down (stacklevel 4)."""
    return _read_for(options, old)


def _read_for(options, old):
    return FORM.read((), old, {"options": options}, stacklevel=4)


def _one(record) -> warnings.WarningMessage:
    assert len(record) == 1
    return record[0]


def test_the_old_arguments_go_to_their_new_parameters_with_one_warning():
    with pytest.warns(DeprecationWarning) as record:
        parts = f(0, None, 1, 2, step=3)
    assert parts == {"options": {"a": 1, "b": 2}, "clock": {"step": 3}}
    assert str(_one(record).message) == (
        "f(..., a=..., b=..., step=...) is deprecated: write "
        f"options=Options(a=..., b=...), clock=Clock(step=...) {TAIL}"
    )


def test_the_new_form_reads_nothing_and_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert f(0, "new", clock="new") == {"options": {}, "clock": {}}


def test_the_warning_points_at_the_callers_line():
    with pytest.warns(DeprecationWarning) as record:
        line = _line() + 1
        f(0, b=1)
    assert (_one(record).filename, record[0].lineno) == (__file__, line)
    with pytest.warns(DeprecationWarning) as record:
        line = _line() + 1
        g(0, a=1)  # through a helper: stacklevel 4
    assert (_one(record).filename, record[0].lineno) == (__file__, line)


def _line() -> int:
    import inspect

    frame = inspect.currentframe()
    assert frame is not None and frame.f_back is not None
    return frame.f_back.f_lineno


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: f(0, None, 1, 2, 3),
            "f() takes at most 3 positional arguments (4 given)",
        ),
        (lambda: f(0, None, 1, a=2), "f() got multiple values for argument 'a'"),
        (lambda: f(0, c=1), "f() got an unexpected keyword argument 'c'"),
        (
            lambda: f(0, "new", b=1),
            "f(): give options= or its old keywords (b), not both",
        ),
        (
            lambda: f(0, clock="new", step=1),
            "f(): give clock= or its old keywords (step), not both",
        ),
    ],
)
def test_a_refused_call_is_refused_before_any_warning(call, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning first would fail the match
        with pytest.raises(TypeError) as refused:
            call()
    assert str(refused.value) == message


def test_a_form_without_the_new_form_of_a_group_is_a_mistake():
    with pytest.raises(ValueError, match="no new form"):
        OldForm("f", {"options": ("a",)}, {})
    with pytest.raises(ValueError, match="positional parameters in no group"):
        OldForm("f", {"options": ("a",)}, {"options": "o"}, ("b",))


def test_old_form_warns_with_the_shared_message():
    with pytest.warns(DeprecationWarning) as record:
        old_form("h(1, 2)", "h(Options(1, 2))", stacklevel=2)
    assert (
        str(_one(record).message)
        == f"h(1, 2) is deprecated: write h(Options(1, 2)) {TAIL}"
    )
    assert record[0].filename == __file__


def test_the_engines_forms_write_each_new_parameter_as_the_engine_names_it():
    form = engine_form(
        "hill_climb",
        {"budget": ("n_policies",), "rule": ("alpha",), "known": ("known",)},
        ("n_policies",),
    )
    assert form.new == {k: NEW_FORMS[k] for k in ("budget", "rule", "known")}
    with pytest.warns(DeprecationWarning) as record:
        form.read((10,), {"known": {}, "alpha": 0.1}, {}, stacklevel=2)
    assert str(_one(record).message) == (
        "hill_climb(..., n_policies=..., known=..., alpha=...) is deprecated: write "
        "budget=Budget(n_policies=...), rule=ClimbRule(alpha=...), an "
        f"Evaluator(problem, budget, runtime, known=...) in place of the problem {TAIL}"
    )
    with pytest.raises(TypeError, match=r"takes at most 3 positional arguments \(4"):
        form.read((10, 1), {}, {})


# Each public function with an old form, called in it: one warning, at this file's
# line (each lambda's), in the shared words.
_ZEROS = np.zeros(50)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: tscobs.evaluate(tscobs.make_problem("gridworld"), "x", 4, 1),
            "evaluate(..., n_policies=..., n_rollouts=...) is deprecated: write "
            "budget=Budget(n_policies=..., n_rollouts=...)",
        ),
        (
            lambda: tscobs.Evaluator(tscobs.make_problem("gridworld"), cut=False),
            "Evaluator(..., cut=...) is deprecated: write runtime=Runtime(cut=...)",
        ),
        (
            lambda: stats.compare_tails(_ZEROS, _ZEROS, seed=3),
            "compare_tails(..., seed=...) is deprecated: write "
            "compare_tails(a, b, tail, ..., options=ComparisonOptions(...))",
        ),
        (
            lambda: GymProblem(GridWorldEnv, GROUPS, "sign", max_steps=3),
            "GymProblem(..., max_steps=...) is deprecated: write "
            "GymProblem(env_fn, groups, policy, GymOptions(...))",
        ),
        (
            lambda: planted_problem(20, 3.0),
            "planted_problem(..., length=..., noise=...) is deprecated: write "
            "planted_problem(PlantedOptions(...), batched=...)",
        ),
        (
            lambda: evaluate_robustness([], [1.0], episodes=1),
            "evaluate_robustness(..., rates=..., episodes=...) is deprecated: write "
            "evaluate_robustness(records, RobustnessStudy(rates, FailureModel("
            "minutes, mode, noise, groups), episodes, seed))",
        ),
    ],
)
def test_every_old_form_warns_once_at_the_callers_line(call, message):
    with pytest.warns(DeprecationWarning) as record:
        call()
    warned = _one(record)
    assert str(warned.message) == f"{message} {TAIL}"
    assert (warned.filename, warned.lineno) == (__file__, call.__code__.co_firstlineno)
