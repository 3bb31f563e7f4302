"""Problems: a feature space plus a way to roll out random policies under a mask."""

from tscobs.problems.base import (
    BatchedEnv,
    GymProblem,
    MaskObservation,
    Problem,
    Rollouts,
)
from tscobs.problems.registry import PROBLEMS, make_problem

__all__ = [
    "PROBLEMS",
    "BatchedEnv",
    "GymProblem",
    "MaskObservation",
    "Problem",
    "Rollouts",
    "make_problem",
]
