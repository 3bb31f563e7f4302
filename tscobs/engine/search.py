"""Hill Climbing over masks, from one start, several, or every mask.

From the current mask the climb evaluates every neighbour (one group flipped) that has
not been the current mask before, tests each neighbour's right tail against the current
one's (the paired test by default), corrects the step's p-values for the number of
neighbours tested (Holm's step-down by default), and moves to the best neighbour that
is significantly better (adjusted p < alpha); it stops when none is. The correction
keeps the chance that a step makes a false move at alpha, however many neighbours it
tests. A mask is evaluated at most once per :func:`hill_climb` call,
however many climbs and steps reach it: all climbs of a multi-start search share the
evaluations.

    >>> from tscobs import Budget, ClimbRule, make_problem
    >>> result = hill_climb(
    ...     make_problem("gridworld"), "all", Budget(n_policies=200, n_rollouts=3),
    ...     ClimbRule(alpha=0.05, test="paired"),
    ... )
    >>> result.settings["design"], result.n_evaluated >= 1
    ('sequential', True)

The climbing itself is :class:`~tscobs.engine.climb.Climber`'s; what a search found,
:mod:`~tscobs.engine.search_result`'s (whose names are this module's too).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from tscobs.engine.budget import Budget
from tscobs.engine.climb import Climber, ClimbHooks
from tscobs.engine.evaluation import (
    Evaluation,
    Evaluator,
    evaluator_for,
    old_settings,
)
from tscobs.engine.search_result import Climb, SearchResult, Step, Trial
from tscobs.engine.settings import (
    BUDGET_KEYWORDS,
    RUNTIME_KEYWORDS,
    STRATEGIES,
    ClimbRule,
    OldEvaluationKeywords,
    Runtime,
    Strategy,
    check_design,
    engine_form,
)
from tscobs.errors import InvalidMaskError
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from tscobs.stats.sequential import SequentialDesign

__all__ = [
    "STRATEGIES",
    "Climb",
    "ClimbHooks",
    "ClimbRule",
    "OldSearchKeywords",
    "SearchResult",
    "Step",
    "Strategy",
    "Trial",
    "check_design",
    "hill_climb",
]


class OldSearchKeywords(OldEvaluationKeywords, total=False):
    """The old keywords of :func:`hill_climb` (issue 43)."""

    alpha: float
    test: str
    correction: str
    strategy: Strategy
    design: str
    sequential: SequentialDesign | None
    known: Mapping[Mask, Evaluation] | None
    on_evaluate: Callable[[int, int, Mask], None] | None
    on_step: Callable[[int, int, Step, Mask | None], None] | None
    on_plan: Callable[[int, int, int], None] | None


_OLD_FORM = engine_form(
    "hill_climb",
    {
        "budget": BUDGET_KEYWORDS,
        "rule": ("alpha", "test", "correction", "strategy", "design", "sequential"),
        "runtime": RUNTIME_KEYWORDS,
        "hooks": ("on_evaluate", "on_step", "on_plan"),
        "known": ("known",),
    },
)


def _starts(problem: Problem, start: MaskLike | Sequence[MaskLike]) -> list[Mask]:
    space = problem.space
    if isinstance(start, str) and start.strip().lower() == "every":
        return space.masks()
    if isinstance(start, (str, Mask)):
        return [space.mask(start)]
    starts = list(start)
    if not starts:
        raise InvalidMaskError("no start mask given")
    return [space.mask(s) for s in starts]


def hill_climb(
    problem: Problem | Evaluator,
    start: MaskLike | Sequence[MaskLike] = "all",
    budget: Budget | None = None,
    rule: ClimbRule | None = None,
    runtime: Runtime | None = None,
    *,
    hooks: ClimbHooks | None = None,
    **old: Unpack[OldSearchKeywords],
) -> SearchResult:
    """Hill Climbing over the problem's masks.

    Args:
        problem: the problem to search, or an
            :class:`~tscobs.engine.evaluator.Evaluator` holding the budget, the
            runtime and the evaluations made so far (then give neither ``budget``
            nor ``runtime``).
        start: a mask (``"all"``, the default, is the full space), a list of masks
            (one climb from each), or ``"every"`` (one climb from every mask).
        budget: policies per mask, rollouts, seed (the same for every mask: common
            random numbers), tail and task size (default :class:`Budget`'s).
        rule: how a step decides a move: alpha, test, correction, strategy and
            design (:class:`~tscobs.engine.settings.ClimbRule`; default: paired
            test, Holm, best, sequential).
        runtime: where tasks run (one pool serves the whole search), the store
            (masks already stored are read, not rolled out again, so an interrupted
            search resumes; the finished search is recorded there too), progress
            and cutting (default: where the problem allows it and the test is exact
            under it); see :class:`~tscobs.engine.settings.Runtime`.
        hooks: what the search tells its caller as it goes
            (:class:`~tscobs.engine.climb.ClimbHooks`).
        **old: deprecated: the old form's keywords (``n_policies=``, ``alpha=``,
            ``store=``, ``on_step=``, ``known=``, ...), read into the settings with
            a DeprecationWarning. ``known`` (evaluations already made at this
            budget) is now an Evaluator's: ``Evaluator(problem, budget,
            known=...)`` given as the problem.

    Returns:
        A :class:`SearchResult`.
    """
    known: Mapping[Mask, Evaluation] = {}
    if old:
        given = {"budget": budget, "rule": rule, "runtime": runtime, "hooks": hooks}
        parts = _OLD_FORM.read((), old, given)
        rule = ClimbRule(**parts["rule"]) if parts["rule"] else rule
        budget, runtime = old_settings(problem, parts, budget, runtime)
        hooks = ClimbHooks(**parts["hooks"]) if parts["hooks"] else hooks
        known = parts["known"].get("known") or {}
    rule = rule if rule is not None else ClimbRule()
    with evaluator_for(problem, budget, runtime, rule.test) as ev:
        ev.budget.check(rule.test)
        race = rule.race(ev.budget)
        starts = _starts(ev.problem, start)
        for evaluation in known.values():
            ev.add(evaluation)
        climber = Climber(ev, rule, race, hooks if hooks is not None else ClimbHooks())
        result = climber.search(starts)
        if ev.store is not None:
            ev.store.save_search(ev.fingerprint, result.settings, _summary(result))
    return result


def _summary(result: SearchResult) -> dict[str, Any]:
    return {
        "best": str(result.best),
        "counts": {str(m): c for m, c in result.counts.items()},
        "n_evaluated": result.n_evaluated,
        "n_moved": result.n_moved,
        "paths": [
            [(str(s.mask), s.tail_mean, s.p_value, s.p_adjusted) for s in c.path]
            for c in result.climbs
        ],
    }
