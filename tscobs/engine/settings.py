"""The settings of an evaluation and of a search, each a frozen dataclass checked once.

A one-call function takes its settings whole, grouped by what they are about:

- :class:`~tscobs.engine.budget.Budget`: what an evaluation spends (policies,
  rollouts, seed, tail, task size);
- :class:`Runtime`: where the work runs, where its rollouts are kept, who hears of
  its progress and whether hopeless episodes are cut (none of which changes a
  number);
- :class:`TailTest`: how :func:`~tscobs.engine.evaluation.compare` tests the first
  mask's tail against each other's;
- :class:`ClimbRule`: how a climb decides a move (alpha, test, correction, strategy,
  design).

    >>> from tscobs import Budget, make_problem
    >>> from tscobs.engine.search import hill_climb
    >>> result = hill_climb(
    ...     make_problem("gridworld"), "all", Budget(n_policies=60, n_rollouts=2),
    ...     ClimbRule(design="fixed"),
    ... )
    >>> result.settings["design"], result.settings["n_policies"]
    ('fixed', 60)

Each is checked when it is made, so that bad settings are refused before any work.
Like :mod:`~tscobs.engine.budget`, this module imports nothing heavy at first: the
command line can build settings before it loads the engine.

Until issue 43 the one-call functions took every setting as its own keyword
(``n_policies=``, ``store=``, ``alpha=``, ...). That form still works for one release:
:func:`engine_form` describes it (an :class:`~tscobs.legacy.OldForm`, which reads it
into these settings with a ``DeprecationWarning`` that names the new form).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, TypedDict

from tscobs.engine.budget import Budget
from tscobs.errors import BudgetError, SettingsError, UnknownNameError, unknown
from tscobs.legacy import OldForm

if TYPE_CHECKING:
    from tscobs.stats import Alternative
    from tscobs.stats.sequential import SequentialDesign

__all__ = [
    "BUDGET_KEYWORDS",
    "NEW_FORMS",
    "RUNTIME_KEYWORDS",
    "STRATEGIES",
    "TAIL_TEST_KEYWORDS",
    "ClimbRule",
    "OldBudgetKeywords",
    "OldComparisonKeywords",
    "OldEvaluationKeywords",
    "OldRuntimeKeywords",
    "Progress",
    "Runtime",
    "Strategy",
    "TailTest",
    "check_design",
    "engine_form",
    "old_budget",
]

Progress = Callable[[int], None]
"""Called with the number of rollouts just finished (or found stored)."""

Strategy = Literal["best", "first"]
STRATEGIES = ("best", "first")
"""``best``: move to the best significant neighbour; ``first``: to the first found."""


@dataclass(frozen=True)
class Runtime:
    """Where an evaluation's work runs and is kept; none of it changes a number.

    Attributes:
        executor: where tasks run: ``None``/``"serial"`` (here), ``"process"``,
            ``"ray"``, ``"stored"`` (nowhere: the store only), a
            :class:`concurrent.futures.Executor`, or a runner from
            :func:`tscobs.executors.make_executor` (kept open for its owner).
        store: a :class:`tscobs.store.Store` or a path to one: stored rollouts are
            read instead of rolled out, new ones saved task by task (so a stopped run
            resumes).
        progress: called with the number of rollouts finished (or found stored).
        cut: cut hopeless episodes (exact for the tail mean and the tail-only tests;
            :mod:`tscobs.engine.evaluator`). ``None``: where the problem allows it.
    """

    executor: Any = None
    store: Any = None
    progress: Progress | None = None
    cut: bool | None = None

    def given(self) -> list[str]:
        """The names of the fields that are set (not ``None``)."""
        return [
            f.name
            for f in dataclasses.fields(self)
            if getattr(self, f.name) is not None
        ]


@dataclass(frozen=True)
class TailTest:
    """How the first mask's tail is tested against another's.

    Attributes:
        test: one of :data:`tscobs.stats.TESTS` (default ``paired``).
        alternative: about the first mask's tail; ``greater`` asks whether it beats
            the other's.
        confidence: level of the interval of each tail-mean difference, in (0, 1).

    Raises:
        TscobsError: at construction, an unknown test or alternative, or a
            confidence outside (0, 1).
    """

    test: str = "paired"
    alternative: Alternative = "greater"
    confidence: float = 0.95

    def __post_init__(self) -> None:
        from tscobs import stats

        stats.check_test(self.test)
        choices = typing.get_args(stats.Alternative)
        if self.alternative not in choices:
            raise UnknownNameError(unknown("alternative", self.alternative, choices))
        if not 0.0 < self.confidence < 1.0:
            raise stats.StatsError(
                f"confidence must be in (0, 1), got {self.confidence}"
            )


@dataclass(frozen=True)
class ClimbRule:
    """How a climb decides a move: the test, its level and the design of a step.

    Attributes:
        alpha: significance level of a move, in (0, 1).
        test: one of :data:`tscobs.stats.TESTS` (default ``paired``).
        correction: the step's multiple-comparison correction, ``holm`` (default),
            ``bonferroni`` or ``none`` (:func:`tscobs.stats.adjust`).
        strategy: ``best`` evaluates every untried neighbour and moves to the best
            significant one after the correction (highest tail mean; ties: lower
            p-value, then bit order); ``first`` tests neighbours in space order and
            moves to the first significant one, each judged at alpha / m for the m
            untried neighbours (Bonferroni, the only correction that can judge a
            neighbour before the others are tested; ``none`` uses alpha).
        design: ``sequential`` (default): a step races its neighbours in batches
            and stops each comparison once decided (:mod:`tscobs.stats.sequential`;
            a paired test, strategy best); ``fixed``: every mask gets the budget's
            policies (needed for the unpaired tests and strategy first).
        sequential: the sequential design's batch and futility rule (default
            :class:`~tscobs.stats.sequential.SequentialDesign`'s).

    Raises:
        TscobsError: at construction, an unknown test, correction, strategy or
            design, or an alpha outside (0, 1).
    """

    alpha: float = 0.05
    test: str = "paired"
    correction: str = "holm"
    strategy: Strategy = "best"
    design: str = "sequential"
    sequential: SequentialDesign | None = None

    def __post_init__(self) -> None:
        from tscobs import stats
        from tscobs.stats.sequential import DESIGNS

        stats.check_test(self.test)
        stats.check_correction(self.correction)
        if not 0.0 < self.alpha < 1.0:
            raise SettingsError(f"alpha must be in (0, 1), got {self.alpha}")
        if self.strategy not in STRATEGIES:
            raise UnknownNameError(unknown("strategy", self.strategy, STRATEGIES))
        if self.design not in DESIGNS:
            raise UnknownNameError(unknown("design", self.design, DESIGNS))

    def race(self, budget: Budget) -> SequentialDesign | None:
        """The sequential design to race with at ``budget``, or ``None`` (fixed).

        Raises:
            TscobsError: as :func:`check_design`.
        """
        return check_design(
            self.design,
            self.sequential,
            self.test,
            self.strategy,
            budget.n_policies,
            budget.tail,
        )


def check_design(
    design: str,
    sequential: SequentialDesign | None,
    test: str,
    strategy: str,
    n_policies: int,
    tail: float,
) -> SequentialDesign | None:
    """The sequential design to race with, or ``None`` for the fixed one.

    Raises:
        UnknownNameError: an unknown design.
        TscobsError: a sequential design with a test or strategy it cannot use, or a
            first look whose tail is too small for the paired test.
    """
    from tscobs import stats
    from tscobs.stats.sequential import DESIGNS, SequentialDesign, looks

    if design not in DESIGNS:
        raise UnknownNameError(unknown("design", design, DESIGNS))
    if design == "fixed":
        return None
    race = sequential or SequentialDesign()
    if test not in stats.PAIRED_TESTS:
        raise SettingsError(
            f"the sequential design uses a paired test; --test {test} is not one "
            f"({', '.join(stats.PAIRED_TESTS)})"
        )
    if strategy != "best":
        raise SettingsError(
            "the sequential design races every neighbour at once: use --strategy best"
        )
    first = looks(n_policies, race.batch, race.first_look)[0]
    if stats.tail_size(first, tail) < stats.MIN_PAIRED_TAIL:
        need = math.ceil((stats.MIN_PAIRED_TAIL - 1e-9) / tail)
        raise BudgetError(
            f"the sequential design's first look ({first} policies, tail {tail}) "
            f"keeps fewer than {stats.MIN_PAIRED_TAIL} policies in the tail: the "
            f"first look needs {need} policies (--look-every {math.ceil(need / 2)} "
            "or more, or --design fixed)"
        )
    return race


# -- the keyword form of before issue 43 -----------------------------------------------


class OldBudgetKeywords(TypedDict, total=False):
    """The old keywords of a :class:`~tscobs.engine.budget.Budget` (None: default)."""

    n_policies: int | None
    n_rollouts: int | None
    seed: int | None
    tail: float | None
    batch_size: int | None


class OldRuntimeKeywords(TypedDict, total=False):
    """The old keywords of a :class:`Runtime`."""

    executor: Any
    store: Any
    progress: Progress | None
    cut: bool | None


class OldEvaluationKeywords(OldBudgetKeywords, OldRuntimeKeywords, total=False):
    """The old keywords of :func:`~tscobs.engine.evaluation.evaluate`."""


class OldComparisonKeywords(OldEvaluationKeywords, total=False):
    """The old keywords of :func:`~tscobs.engine.evaluation.compare`."""

    test: str
    alternative: Alternative
    confidence: float


BUDGET_KEYWORDS = tuple(OldBudgetKeywords.__annotations__)
"""The old keywords of a :class:`~tscobs.engine.budget.Budget`."""
RUNTIME_KEYWORDS = tuple(OldRuntimeKeywords.__annotations__)
"""The old keywords of a :class:`Runtime`."""
TAIL_TEST_KEYWORDS = ("test", "alternative", "confidence")
"""The old keywords of a :class:`TailTest`."""

NEW_FORMS = {
    "budget": "budget=Budget({})",
    "runtime": "runtime=Runtime({})",
    "rule": "rule=ClimbRule({})",
    "tail_test": "tail_test=TailTest({})",
    "hooks": "hooks=ClimbHooks({})",
    "known": "an Evaluator(problem, budget, runtime, {}) in place of the problem",
}
"""How an old form's warning writes each of the engine's new parameters."""


def engine_form(
    function: str,
    groups: Mapping[str, tuple[str, ...]],
    numbers: tuple[str, ...] = (),
) -> OldForm:
    """The old form of one of the engine's one-call functions.

    An :class:`~tscobs.legacy.OldForm` whose warning writes each new parameter as
    :data:`NEW_FORMS` does.

    Args:
        function: the function's name.
        groups: each new parameter (a key of :data:`NEW_FORMS`) -> the old keywords
            that are its fields.
        numbers: the old positional numbers after the first two arguments (the
            budget's, as ``evaluate(problem, mask, 1000, 10, 0, 0.15)`` gave them).
    """
    new = {name: NEW_FORMS[name] for name in groups}
    return OldForm(function, groups, new, numbers, before=2)


def old_budget(numbers: Mapping[str, Any], base: Budget | None) -> Budget:
    """``base`` (default :class:`Budget`'s) with the old keywords' numbers given.

    A number given as ``None`` keeps ``base``'s, as the old keywords did.
    """
    set_ = {k: v for k, v in numbers.items() if v is not None}
    return dataclasses.replace(base if base is not None else Budget(), **set_)
