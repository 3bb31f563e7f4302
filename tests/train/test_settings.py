"""The settings of training runs (tscobs.train.settings): checked when built."""

import pytest

from tscobs.errors import SettingsError
from tscobs.train import conditioned
from tscobs.train.settings import Halving, Learner, Oneshot, TrainRun, TrainStudy


def test_a_run_refuses_counts_outside_its_episodes():
    with pytest.raises(SettingsError, match="episodes must be at least 1, got 0"):
        TrainRun(episodes=0)
    with pytest.raises(SettingsError, match=r"until must be in \[1, 5\], got 6"):
        TrainRun(episodes=5, until=6)
    assert TrainRun(episodes=5, until=3).stop == 3
    assert TrainRun(episodes=5).stop == 5


def test_studies_refuse_their_seeds_given_twice_or_none():
    with pytest.raises(SettingsError, match=r"a seed is listed twice in \[0, 0\]"):
        TrainStudy(seeds=[0, 0])
    with pytest.raises(SettingsError, match="give at least one seed"):
        TrainStudy(seeds=[])
    assert TrainStudy(seeds=range(2, 4)).seeds == (2, 3)
    with pytest.raises(SettingsError, match=r"give distinct seeds, got \[1, 1\]"):
        Halving(Learner(), 2, 8, seeds=[1, 1])


def test_halving_and_one_training_refuse_what_they_cannot_score():
    with pytest.raises(SettingsError, match="metric must be one of return, delay"):
        Halving(Learner(), 2, 8, metric="steps")
    with pytest.raises(SettingsError, match="last must be at least 1, got 0"):
        Halving(Learner(), 2, 8, last=0)
    with pytest.raises(SettingsError, match="eval_episodes must be at least 1"):
        Oneshot(eval_episodes=0)


def test_the_conditioned_env_s_old_home_still_works_for_a_release():
    with pytest.warns(DeprecationWarning, match="moved to tscobs.train.conditioned"):
        from tscobs.train.oneshot import MaskConditionedEnv, draw_mask
    assert MaskConditionedEnv is conditioned.MaskConditionedEnv
    assert draw_mask is conditioned.draw_mask
