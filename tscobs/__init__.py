"""tscobs: choose an RL agent's observation space without training it.

For each candidate feature mask, sample many random policies, roll them out, keep the
right tail of their mean returns, and compare masks with a statistical test; Hill
Climbing moves from mask to mask while a neighbour is significantly better.

    >>> import tscobs
    >>> problem = tscobs.make_problem("gridworld")
    >>> budget = tscobs.Budget(n_policies=200, n_rollouts=5)
    >>> result = tscobs.hill_climb(problem, "all", budget)
    >>> str(result.best) in {str(m) for m in problem.space.masks()}
    True

The public names are imported when first used (``tscobs.hill_climb``, ``from tscobs
import evaluate``), so that ``import tscobs`` (and ``tscobs --help``) needs neither
NumPy, pandas, SciPy nor Gymnasium. Importing it registers the Gymnasium ids
``tscobs/GridWorld-v0``, ... (see :mod:`tscobs.envs`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import tscobs.envs  # noqa: F401  (registers the Gymnasium ids tscobs/GridWorld-v0, ...)
from tscobs.errors import TscobsError
from tscobs.lazy import lazy_names

if TYPE_CHECKING:
    from tscobs.engine.budget import Budget
    from tscobs.engine.evaluation import Comparison, Evaluation, compare, evaluate
    from tscobs.engine.evaluator import Evaluator
    from tscobs.engine.search import SearchResult, hill_climb
    from tscobs.engine.settings import ClimbRule, Runtime, TailTest
    from tscobs.features import FeatureSpace, Mask
    from tscobs.problems import GymProblem, Problem, make_problem

__version__ = "0.1.0"

__all__ = [
    "Budget",
    "ClimbRule",
    "Comparison",
    "Evaluation",
    "Evaluator",
    "FeatureSpace",
    "GymProblem",
    "Mask",
    "Problem",
    "Runtime",
    "SearchResult",
    "TailTest",
    "TscobsError",
    "__version__",
    "compare",
    "evaluate",
    "hill_climb",
    "make_problem",
]

_HOMES = {
    "Budget": "tscobs.engine.budget",
    "Evaluator": "tscobs.engine.evaluator",
    "Comparison": "tscobs.engine.evaluation",
    "Evaluation": "tscobs.engine.evaluation",
    "compare": "tscobs.engine.evaluation",
    "evaluate": "tscobs.engine.evaluation",
    "FeatureSpace": "tscobs.features",
    "Mask": "tscobs.features",
    "GymProblem": "tscobs.problems",
    "Problem": "tscobs.problems",
    "make_problem": "tscobs.problems",
    "SearchResult": "tscobs.engine.search",
    "hill_climb": "tscobs.engine.search",
    "ClimbRule": "tscobs.engine.settings",
    "Runtime": "tscobs.engine.settings",
    "TailTest": "tscobs.engine.settings",
}
"""Each lazily imported public name -> the module it comes from."""

lazy_names(__name__, _HOMES)
