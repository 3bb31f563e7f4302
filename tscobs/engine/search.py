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
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import pandas as pd

from tscobs import stats
from tscobs.engine.evaluation import Evaluation, Evaluator, Progress, evaluator_for
from tscobs.errors import (
    BudgetError,
    InvalidMaskError,
    SettingsError,
    UnknownNameError,
    unknown,
)
from tscobs.features import Mask, MaskLike
from tscobs.problems.base import Problem
from tscobs.stats.sequential import DESIGNS, SequentialDesign, z_of

__all__ = ["STRATEGIES", "Climb", "SearchResult", "Step", "Trial", "hill_climb"]

Strategy = Literal["best", "first"]
STRATEGIES = ("best", "first")
"""``best``: move to the best significant neighbour; ``first``: to the first found."""


@dataclass(frozen=True)
class Trial:
    """A neighbour tested against the current mask.

    Attributes:
        mask: the neighbour.
        tail_mean: its tail mean.
        p_value: p-value of "the neighbour's tail is greater than the current one's".
        p_adjusted: ``p_value`` corrected for the step's comparisons; a move needs
            it below alpha (in the sequential design: Bonferroni over the step, and
            the move needs the efficacy boundary crossed).
        n_policies: the policies the comparison used (the sequential design stops
            early; ``None``: all of them).
        stop: why a sequential comparison stopped: ``efficacy``, ``futility`` or
            ``end`` (the last look); ``None`` in the fixed design.
    """

    mask: Mask
    tail_mean: float
    p_value: float
    p_adjusted: float
    n_policies: int | None = None
    stop: str | None = None


@dataclass(frozen=True)
class Step:
    """One mask on a climb's path.

    Attributes:
        mask: the current mask at this step.
        tail_mean: its tail mean.
        p_value: the p-value of the move into this mask from the previous step
            (``None`` at the start).
        trials: the neighbours tested from this mask, in the order tested.
        p_adjusted: the move's corrected p-value (``None`` at the start).
    """

    mask: Mask
    tail_mean: float
    p_value: float | None
    trials: tuple[Trial, ...]
    p_adjusted: float | None = None


@dataclass(frozen=True)
class Climb:
    """One climb from one start.

    Attributes:
        start: the starting mask.
        path: the masks the climb stood on, in order; the last is where it stopped.
        n_evaluated: distinct masks this climb needed (evaluated or already known).
    """

    start: Mask
    path: tuple[Step, ...]
    n_evaluated: int

    @property
    def best(self) -> Mask:
        """The mask the climb returned."""
        return self.path[-1].mask

    @property
    def moved(self) -> bool:
        """Whether the climb left its start."""
        return len(self.path) > 1


@dataclass(frozen=True)
class SearchResult:
    """The outcome of :func:`hill_climb`.

    Attributes:
        climbs: one per start, in the order of the starts.
        evaluations: every mask evaluated, in the order evaluated.
        settings: the search's settings (budget, seed, tail, alpha, test, strategy).
    """

    climbs: tuple[Climb, ...]
    evaluations: dict[Mask, Evaluation]
    settings: dict[str, Any]

    @property
    def counts(self) -> dict[Mask, int]:
        """How many climbs returned each mask, most frequent first."""
        tally = Counter(c.best for c in self.climbs)
        return dict(
            sorted(tally.items(), key=lambda kv: (-kv[1], -self._score(kv[0]), kv[0]))
        )

    @property
    def bests(self) -> tuple[Mask, ...]:
        """The mask each climb returned, in the order of the starts."""
        return tuple(c.best for c in self.climbs)

    @property
    def best(self) -> Mask:
        """The mask returned; for several starts the most frequent (ties: tail)."""
        return next(iter(self.counts))

    @property
    def path(self) -> tuple[Step, ...]:
        """The path of the first climb (the only one for a single start)."""
        return self.climbs[0].path

    @property
    def n_evaluated(self) -> int:
        """Distinct masks evaluated over all climbs."""
        return len(self.evaluations)

    @property
    def n_moved(self) -> int:
        """How many climbs left their start."""
        return sum(c.moved for c in self.climbs)

    @property
    def episodes(self) -> int:
        """Episodes the search needed: each mask's evaluated policies x rollouts."""
        return sum(ev.n_policies * ev.n_rollouts for ev in self.evaluations.values())

    @property
    def episodes_fixed(self) -> int:
        """Episodes the fixed design needs for the same masks: all policies each."""
        s = self.settings
        return len(self.evaluations) * int(s["n_policies"]) * int(s["n_rollouts"])

    @property
    def mean_evaluated(self) -> float:
        """Average number of distinct masks a climb needed."""
        return sum(c.n_evaluated for c in self.climbs) / len(self.climbs)

    def _score(self, mask: Mask) -> float:
        return self.evaluations[mask].tail_mean

    def to_frame(self) -> pd.DataFrame:
        """One row per evaluated mask: its summary and how many climbs returned it."""
        counts = self.counts
        records = []
        for mask, ev in self.evaluations.items():
            record = ev.summary()
            record["returned_by"] = counts.get(mask, 0)
            records.append(record)
        return pd.DataFrame.from_records(records)

    def summary_frame(self) -> pd.DataFrame:
        """The returned masks (Table 2 style): mask, bits, starts, tail mean.

        The column ``mean_evaluated`` repeats the average number of distinct masks
        each start needed.
        """
        records = [
            {
                "mask": str(mask),
                "bits": mask.bitstring,
                "starts": count,
                "tail_mean": self.evaluations[mask].tail_mean,
                "mean_evaluated": self.mean_evaluated,
            }
            for mask, count in self.counts.items()
        ]
        return pd.DataFrame.from_records(records)

    def path_frame(self) -> pd.DataFrame:
        """One row per step of every climb: climb, step, mask, tail mean, p-value."""
        records = [
            {
                "climb": i,
                "start": str(climb.start),
                "step": j,
                "mask": str(step.mask),
                "bits": step.mask.bitstring,
                "tail_mean": step.tail_mean,
                "p_value": step.p_value,
                "p_adjusted": step.p_adjusted,
            }
            for i, climb in enumerate(self.climbs)
            for j, step in enumerate(climb.path)
        ]
        return pd.DataFrame.from_records(records)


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
    *,
    n_policies: int | None = None,
    n_rollouts: int | None = None,
    seed: int | None = None,
    tail: float | None = None,
    alpha: float = 0.05,
    test: str = stats.DEFAULT_TEST,
    correction: str = "holm",
    strategy: Strategy = "best",
    design: str = "sequential",
    sequential: SequentialDesign | None = None,
    batch_size: int | None = None,
    progress: Progress | None = None,
    executor: Any = None,
    store: Any = None,
    cut: bool | None = None,
    known: Mapping[Mask, Evaluation] | None = None,
    on_evaluate: Callable[[int, int, Mask], None] | None = None,
    on_step: Callable[[int, int, Step, Mask | None], None] | None = None,
    on_plan: Callable[[int, int, int], None] | None = None,
) -> SearchResult:
    """Hill Climbing over the problem's masks.

    Args:
        problem: the problem to search, or an
            :class:`~tscobs.engine.evaluator.Evaluator` holding the budget, runner,
            store and the evaluations made so far (then give none of ``n_policies`` ..
            ``tail``, ``batch_size``, ``progress``, ``executor``, ``store``).
        start: a mask (``"all"``, the default, is the full space), a list of masks
            (one climb from each), or ``"every"`` (one climb from every mask).
        n_policies: random policies per mask (default 1000).
        n_rollouts: episodes per policy (default 10).
        seed: the experiment seed (the same for every mask: common random numbers;
            default 0).
        tail: the right-tail fraction, in (0, 1] (default 0.15).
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
            and stops each comparison once decided (:mod:`tscobs.stats.sequential`; a
            paired test, strategy best); ``fixed``: every mask gets
            ``n_policies`` (needed for the unpaired tests and strategy first).
        sequential: the sequential design's batch and futility rule.
        batch_size: policies per task (default 100).
        progress: called with the number of rollouts finished after each task.
        executor: where tasks run (see :func:`tscobs.evaluate`); one pool serves
            the whole search.
        store: a result store or its path: masks already stored are read, not
            rolled out again, so an interrupted search resumes; the finished search
            is recorded there too.
        cut: cut hopeless episodes (default: where the problem allows it and the
            test is exact under it; :mod:`tscobs.engine.evaluator`).
        known: evaluations already made at this budget (same seed, policies and
            rollouts), used instead of evaluating those masks again.
        on_evaluate: called with (climb, step, mask) before a mask is evaluated
            (read from the store or rolled out), for progress displays.
        on_step: called with (climb, step index, the :class:`Step`, the mask it
            moves to or ``None``) as each step is decided.
        on_plan: called with (climb, step, n) when a step starts, n the masks it
            will evaluate at most (not yet evaluated), for a progress total.

    Returns:
        A :class:`SearchResult`.
    """
    stats.check_test(test)
    stats.check_correction(correction)
    if not 0.0 < alpha < 1.0:
        raise SettingsError(f"alpha must be in (0, 1), got {alpha}")
    if strategy not in STRATEGIES:
        raise UnknownNameError(unknown("strategy", strategy, STRATEGIES))
    with evaluator_for(
        problem,
        n_policies,
        n_rollouts,
        seed,
        tail,
        batch_size=batch_size,
        progress=progress,
        executor=executor,
        store=store,
        cut=cut,
        test=test,
    ) as ev:
        b = ev.budget
        b.check(test)
        race = check_design(design, sequential, test, strategy, b.n_policies, b.tail)
        starts = _starts(ev.problem, start)
        for evaluation in (known or {}).values():
            ev.add(evaluation)
        result = _climb_all(
            ev,
            starts,
            alpha,
            test,
            correction,
            strategy,
            on_evaluate,
            on_step,
            on_plan,
            race,
        )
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


def _climb_all(
    ev: Evaluator,
    starts: list[Mask],
    alpha: float,
    test: str,
    correction: str,
    strategy: str,
    on_evaluate: Callable[[int, int, Mask], None] | None = None,
    on_step: Callable[[int, int, Step, Mask | None], None] | None = None,
    on_plan: Callable[[int, int, int], None] | None = None,
    race: SequentialDesign | None = None,
) -> SearchResult:
    problem, b = ev.problem, ev.budget
    n_policies, tail, seed = b.n_policies, b.tail, b.seed
    reached: dict[Mask, int] = {}  # the policies this search used, per mask
    tested: dict[tuple[Mask, Mask, int], float] = {}
    where = [0, 0]  # the climb and step being decided, for on_evaluate

    def get(mask: Mask, n: int = n_policies) -> Evaluation:
        """The mask's evaluation on its first n policies (computing what is new)."""
        extend([mask], n)
        return ev.evaluate(mask, n)

    def extend(masks: Sequence[Mask], n: int) -> None:
        """Bring every mask to n policies in one batch of tasks (all workers busy)."""
        short = [m for m in masks if reached.get(m, 0) < n]
        if not short:
            return
        if on_evaluate is not None:
            for mask in short:
                if mask not in reached and ev.held(mask) < n:
                    on_evaluate(where[0], where[1], mask)
        ev.evaluate_many(dict.fromkeys(short, n))
        for mask in short:
            reached[mask] = n

    def p_better(candidate: Mask, current: Mask, n: int = n_policies) -> float:
        key = (candidate, current, n)
        if key not in tested:
            result = stats.compare_tails(
                get(candidate, n).policy_means,
                get(current, n).policy_means,
                tail,
                test=test,
                alternative="greater",
                seed=seed,
                n_bootstrap=0,
            )
            tested[key] = result.p_value
        return tested[key]

    def raced(current: Mask, untried: list[Mask]) -> list[Trial]:
        """Race the untried neighbours against the current mask (sequential)."""
        assert race is not None
        m = max(1, len(untried))
        level = alpha / m if correction != "none" else alpha
        points, bounds = race.plan(n_policies, level)
        alive = list(untried)
        done: dict[Mask, Trial] = {}
        for j, (n, bound) in enumerate(zip(points, bounds, strict=True)):
            last = j == len(points) - 1
            extend([current, *alive], n)
            for neighbour in list(alive):
                p = p_better(neighbour, current, n)
                z = z_of(p)
                stop = (
                    "efficacy"
                    if z >= bound
                    else "end"
                    if last
                    else "futility"
                    if j >= 1 and z <= race.futility
                    else None
                )
                if stop is not None:
                    adjusted = min(1.0, m * p) if correction != "none" else p
                    done[neighbour] = Trial(
                        neighbour, get(neighbour, n).tail_mean, p, adjusted, n, stop
                    )
                    alive.remove(neighbour)
            if not alive:
                break
        return [done[n] for n in untried]

    climbs = []
    for number, first in enumerate(starts):
        where[0], where[1] = number, 0
        used = {first}
        visited = {first}
        current = first
        moved_in: Trial | None = None
        path: list[Step] = []
        while True:
            untried = [n for n in current.neighbours() if n not in visited]
            if on_plan is not None:
                new = [
                    m
                    for m in (current, *untried)
                    if m not in reached and ev.held(m) < n_policies
                ]
                on_plan(number, len(path), len(new))
            tested_here: list[tuple[Mask, float]] = []
            chosen: Trial | None = None
            if race is not None:
                trials = raced(current, untried)
                used.update(untried)
                winners = [t for t in trials if t.stop == "efficacy"]
                if winners:
                    chosen = min(
                        winners, key=lambda t: (-t.tail_mean, t.p_value, t.mask)
                    )
            elif strategy == "first":
                level = alpha / len(untried) if correction != "none" else alpha
                for neighbour in untried:
                    p = p_better(neighbour, current)
                    tested_here.append((neighbour, p))
                    if p < level:
                        break
            else:
                tested_here = [(n, p_better(n, current)) for n in untried]
            if race is None:
                if strategy == "first" and correction != "none":
                    # Judged against alpha / m as found: Bonferroni over the m untried.
                    adjusted = [min(1.0, len(untried) * p) for _, p in tested_here]
                else:
                    adjusted = stats.adjust([p for _, p in tested_here], correction)
                used.update(n for n, _ in tested_here)
                trials = [
                    Trial(n, get(n).tail_mean, p, a)
                    for (n, p), a in zip(tested_here, adjusted, strict=True)
                ]
                significant = [t for t in trials if t.p_adjusted < alpha]
                if significant:
                    chosen = (
                        significant[0]
                        if strategy == "first"
                        else min(
                            significant,
                            key=lambda t: (-t.tail_mean, t.p_value, t.mask),
                        )
                    )
            stood = (
                ev.evaluate(current, reached[current])
                if current in reached
                else get(current)
            )
            path.append(
                Step(
                    current,
                    stood.tail_mean,
                    None if moved_in is None else moved_in.p_value,
                    tuple(trials),
                    None if moved_in is None else moved_in.p_adjusted,
                )
            )
            if on_step is not None:
                on_step(
                    number,
                    len(path) - 1,
                    path[-1],
                    None if chosen is None else chosen.mask,
                )
            where[1] = len(path)
            if chosen is None:
                break
            current, moved_in = chosen.mask, chosen
            visited.add(current)
        climbs.append(Climb(first, tuple(path), len(used)))
    settings = {
        "problem": problem.name,
        "n_policies": n_policies,
        "n_rollouts": b.n_rollouts,
        "seed": seed,
        "tail": tail,
        "alpha": alpha,
        "test": test,
        "correction": correction,
        "strategy": strategy,
        "design": "fixed" if race is None else "sequential",
        **(
            {"batch": race.batch, "futility": race.futility} if race is not None else {}
        ),
        "starts": [str(s) for s in starts],
    }
    evaluations = {m: ev.evaluate(m, n) for m, n in reached.items()}
    return SearchResult(tuple(climbs), evaluations, settings)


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
    from tscobs.stats.sequential import looks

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
