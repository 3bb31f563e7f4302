"""Problems: a feature space plus a way to roll out random policies under a mask."""

from tscobs.problems.base import (
    BatchedEnv,
    CuttableProblem,
    Problem,
    Rollouts,
    TrainableProblem,
    can_cut,
)
from tscobs.problems.gym import GymProblem, MaskObservation
from tscobs.problems.options import GymOptions, PlantedOptions, TrafficOptions
from tscobs.problems.registry import PROBLEMS, make_problem

__all__ = [
    "PROBLEMS",
    "BatchedEnv",
    "CuttableProblem",
    "GymOptions",
    "GymProblem",
    "MaskObservation",
    "PlantedOptions",
    "Problem",
    "Rollouts",
    "TrafficOptions",
    "TrainableProblem",
    "can_cut",
    "make_problem",
]
