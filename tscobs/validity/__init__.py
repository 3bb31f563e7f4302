"""The validity study: train every mask, the ground truth that scorers are judged by.

A study folder holds one ordinary training run directory per (learner, mask)::

    ROOT/dqn-11011/settings.json, seed-0/log.csv, ...    (tscobs train's layout)

so ``tscobs train ... --run-dir ROOT/dqn-11011`` resumes the same run and
``tscobs curves`` reads it. Masks are trained in a fixed shuffled order, so a study
stopped part way has a sample of masks that is not biased towards any group.

The names below load on first use (:func:`tscobs.lazy.lazy_names`): their modules
import NumPy, pandas and SciPy, and the scorer registry and the trust figures
(:mod:`tscobs.validity.registry`, :mod:`tscobs.validity.trust`) are read where
those are not wanted, by the command line's help.
"""

from typing import TYPE_CHECKING

from tscobs.lazy import lazy_names

if TYPE_CHECKING:
    from tscobs.kinds import measured
    from tscobs.validity.runs import (
        HIGHER_IS_BETTER,
        Truth,
        check_runs,
        ground_truth,
        run_dir,
        short_training,
        study_order,
        train_study,
        trainable,
    )
    from tscobs.validity.scorers import (
        Judging,
        Scored,
        ScorerReport,
        greedy_climb,
        judge,
        observed_indices,
        relevance,
        uniform_rollouts,
    )
    from tscobs.validity.settings import (
        Family,
        OneshotScorer,
        StudyExecution,
        StudyRuns,
        StudySettings,
    )
    from tscobs.validity.study import (
        Study,
        prepare_study,
        run_study,
        score_random_policies,
    )
    from tscobs.validity.transfer import check_transfer

__all__ = [
    "HIGHER_IS_BETTER",
    "Family",
    "Judging",
    "OneshotScorer",
    "Scored",
    "ScorerReport",
    "Study",
    "StudyExecution",
    "StudyRuns",
    "StudySettings",
    "Truth",
    "check_runs",
    "check_transfer",
    "greedy_climb",
    "ground_truth",
    "judge",
    "measured",
    "observed_indices",
    "prepare_study",
    "relevance",
    "run_dir",
    "run_study",
    "score_random_policies",
    "short_training",
    "study_order",
    "train_study",
    "trainable",
    "uniform_rollouts",
]

_HOMES = {
    "Family": "tscobs.validity.settings",
    "HIGHER_IS_BETTER": "tscobs.validity.runs",
    "Judging": "tscobs.validity.scorers",
    "OneshotScorer": "tscobs.validity.settings",
    "Scored": "tscobs.validity.scorers",
    "ScorerReport": "tscobs.validity.scorers",
    "Study": "tscobs.validity.study",
    "StudyExecution": "tscobs.validity.settings",
    "StudyRuns": "tscobs.validity.settings",
    "StudySettings": "tscobs.validity.settings",
    "Truth": "tscobs.validity.runs",
    "check_runs": "tscobs.validity.runs",
    "check_transfer": "tscobs.validity.transfer",
    "greedy_climb": "tscobs.validity.scorers",
    "ground_truth": "tscobs.validity.runs",
    "judge": "tscobs.validity.scorers",
    "measured": "tscobs.kinds",
    "observed_indices": "tscobs.validity.scorers",
    "prepare_study": "tscobs.validity.study",
    "relevance": "tscobs.validity.scorers",
    "run_dir": "tscobs.validity.runs",
    "run_study": "tscobs.validity.study",
    "score_random_policies": "tscobs.validity.study",
    "short_training": "tscobs.validity.runs",
    "study_order": "tscobs.validity.runs",
    "train_study": "tscobs.validity.runs",
    "trainable": "tscobs.validity.runs",
    "uniform_rollouts": "tscobs.validity.scorers",
}
"""Each lazily imported public name -> the module it comes from."""

lazy_names(__name__, _HOMES)
