"""The validity study: train every mask, the ground truth that scorers are judged by.

A study folder holds one ordinary training run directory per (learner, mask)::

    ROOT/dqn-11011/settings.json, seed-0/log.csv, ...    (tscobs train's layout)

so ``tscobs train ... --run-dir ROOT/dqn-11011`` resumes the same run and
``tscobs curves`` reads it. Masks are trained in a fixed shuffled order, so a study
stopped part way has a sample of masks that is not biased towards any group.
"""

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
