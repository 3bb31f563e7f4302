"""The traffic env's settings: one checked object, the same from keywords or built."""

from __future__ import annotations

import pytest

from tscobs.envs.tsc import EnvSettings
from tscobs.envs.tsc.failures import failure_settings
from tscobs.errors import ProblemError, UnknownNameError


def test_keywords_and_a_settings_object_give_the_same_settings():
    built = EnvSettings(reward="wait_norm", max_green=60, sumo_args=["--a", "1"])
    assert (
        EnvSettings.of(
            None, {"reward": "wait_norm", "max_green": 60, "sumo_args": ("--a", "1")}
        )
        == built
    )
    # keywords apply over a given object, and leave it as it was
    over = EnvSettings.of(built, {"seed": 3})
    assert (over.seed, over.max_green, built.seed) == (3, 60, 0)
    assert over.sumo_args == ("--a", "1")  # normalised to a tuple
    assert EnvSettings.of(built, {}) is built


def test_an_unknown_option_is_refused_by_name_listing_the_valid_ones():
    with pytest.raises(UnknownNameError, match=r"no option 'max_gren'.*max_green"):
        EnvSettings.of(None, {"max_gren": 60})


def test_bad_cells_and_failures_are_refused_when_built():
    with pytest.raises(ProblemError, match="cells must be at least 1"):
        EnvSettings(cells=0)
    with pytest.raises(ProblemError, match="cell_length positive"):
        EnvSettings(cell_length=0.0)
    with pytest.raises(ProblemError, match="FailureSettings or None"):
        EnvSettings(failures={"rate": 0.1})  # type: ignore[arg-type]
    ok = failure_settings(0.3, 30.0, "zero", 0.0, [], [("queue", True)])
    assert EnvSettings(failures=ok).failures is ok
