"""tscobs: choose an RL agent's observation space without training it.

For each candidate feature mask, sample many random policies, roll them out, keep the
right tail of their mean returns, and compare masks with a statistical test; Hill
Climbing moves from mask to mask while a neighbour is significantly better.

    >>> import tscobs
    >>> problem = tscobs.make_problem("gridworld")
    >>> result = tscobs.hill_climb(problem, "all", n_policies=200, n_rollouts=5)
    >>> str(result.best) in {str(m) for m in problem.space.masks()}
    True
"""

import tscobs.envs  # noqa: F401  (registers the Gymnasium ids tscobs/GridWorld-v0, ...)
from tscobs.errors import TscobsError
from tscobs.evaluate import Comparison, Evaluation, compare, evaluate
from tscobs.features import FeatureSpace, Mask
from tscobs.problems import GymProblem, Problem, make_problem
from tscobs.search import SearchResult, hill_climb

__version__ = "0.1.0"

__all__ = [
    "Comparison",
    "Evaluation",
    "FeatureSpace",
    "GymProblem",
    "Mask",
    "Problem",
    "SearchResult",
    "TscobsError",
    "__version__",
    "compare",
    "evaluate",
    "hill_climb",
    "make_problem",
]
