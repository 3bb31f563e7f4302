"""The settings of a robustness evaluation (issue 43): checked when built, no SUMO."""

from __future__ import annotations

import pytest

from tscobs.errors import ProblemError, SettingsError
from tscobs.train.robustness import FailureModel, RobustnessStudy, evaluate_robustness


def test_the_study_converts_and_keeps_the_rates_in_order():
    study = RobustnessStudy([6, 0], FailureModel(minutes=3), episodes=2, seed=4)
    assert study.rates == (6.0, 0.0)
    assert list(study.options()) == [6.0, 0.0]
    assert study.options()[6.0] == {
        "failure_rate": "6.0",
        "failure_minutes": "3.0",
        "failure_mode": "zero",
        "failure_noise": "0.0",
        "failure_groups": "",
    }


@pytest.mark.parametrize(
    ("make", "error", "message"),
    [
        (lambda: RobustnessStudy((1.0,), episodes=0), SettingsError, "episodes must"),
        (lambda: RobustnessStudy(()), SettingsError, "at least one --failure-rate"),
        (lambda: RobustnessStudy((-1.0,)), ProblemError, "failure_rate must be"),
        (
            lambda: RobustnessStudy((1.0,), FailureModel(mode="smoke")),
            ProblemError,
            "unknown failure_mode 'smoke'",
        ),
    ],
)
def test_a_study_that_cannot_be_is_refused_when_built(make, error, message):
    with pytest.raises(error, match=message):
        make()


def test_the_old_form_refuses_a_keyword_it_never_had():
    with pytest.raises(TypeError, match="unexpected keyword argument 'minute'"):
        evaluate_robustness([], [1.0], minute=3)
    with pytest.raises(TypeError, match="unexpected keyword argument 'minute'"):
        evaluate_robustness([], RobustnessStudy((1.0,)), minute=3)
    with pytest.raises(TypeError, match=r"give study= or its old keywords \(seed\)"):
        evaluate_robustness([], RobustnessStudy((1.0,)), seed=3)


def test_the_old_form_checks_what_the_study_checks():
    with (
        pytest.warns(DeprecationWarning),
        pytest.raises(SettingsError, match="episodes must be at least 1, got 0"),
    ):
        evaluate_robustness([], [1.0], episodes=0)
