"""The climbs of one search: a :class:`Climber` climbs from each start on one Evaluator.

From the current mask a step tests every untried neighbour against it (raced in the
sequential design, all at once or one by one in the fixed one) and moves to the best
(or first) significant one; a climb stops where none is. All climbs of a search share
the Evaluator, so a mask is evaluated once however many climbs reach it, and each
comparison is tested once. :func:`~tscobs.engine.search.hill_climb` is the public
face of this module.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from tscobs import stats
from tscobs.engine.evaluator import Evaluation, Evaluator
from tscobs.engine.search_result import Climb, SearchResult, Step, Trial
from tscobs.engine.settings import ClimbRule
from tscobs.features import Mask
from tscobs.stats.sequential import z_of

if TYPE_CHECKING:
    from tscobs.stats.sequential import SequentialDesign

__all__ = ["ClimbHooks", "Climber"]


@dataclass(frozen=True)
class ClimbHooks:
    """What a search tells its caller as it goes, for progress displays.

    Attributes:
        on_evaluate: called with (climb, step, mask) before a mask is evaluated
            (read from the store or rolled out).
        on_step: called with (climb, step index, the :class:`Step`, the mask it
            moves to or ``None``) as each step is decided.
        on_plan: called with (climb, step, n) when a step starts, n the masks it
            will evaluate at most (not yet evaluated), for a progress total.
    """

    on_evaluate: Callable[[int, int, Mask], None] | None = None
    on_step: Callable[[int, int, Step, Mask | None], None] | None = None
    on_plan: Callable[[int, int, int], None] | None = None


def _best(trials: Sequence[Trial]) -> Trial:
    """The best of significant trials: highest tail mean, then lower p, then bits."""
    return min(trials, key=lambda t: (-t.tail_mean, t.p_value, t.mask))


class Climber:
    """The climbs of one search: what it evaluated, on how many policies, and tested.

    Args:
        ev: the Evaluator every climb evaluates through (its budget is the search's).
        rule: how a step decides a move.
        race: the sequential design to race with (``rule.race(budget)``), or
            ``None`` for the fixed design.
        hooks: what to tell the caller as the search goes.
    """

    def __init__(
        self,
        ev: Evaluator,
        rule: ClimbRule,
        race: SequentialDesign | None,
        hooks: ClimbHooks,
    ) -> None:
        self.ev, self.rule, self.race, self.hooks = ev, rule, race, hooks
        self.n_policies = ev.budget.n_policies
        self.reached: dict[Mask, int] = {}  # the policies this search used, per mask
        self._tested: dict[tuple[Mask, Mask, int], float] = {}
        self._where = (0, 0)  # the climb and step being decided, for on_evaluate

    # -- evaluations and tests, each once ----------------------------------------------

    def get(self, mask: Mask, n: int | None = None) -> Evaluation:
        """The mask's evaluation on its first n policies (computing what is new)."""
        n = self.n_policies if n is None else n
        self.extend([mask], n)
        return self.ev.evaluate(mask, n)

    def extend(self, masks: Sequence[Mask], n: int) -> None:
        """Bring every mask to n policies in one batch of tasks (all workers busy)."""
        short = [m for m in masks if self.reached.get(m, 0) < n]
        if not short:
            return
        on_evaluate = self.hooks.on_evaluate
        if on_evaluate is not None:
            for mask in short:
                if mask not in self.reached and self.ev.held(mask) < n:
                    on_evaluate(*self._where, mask)
        self.ev.evaluate_many(dict.fromkeys(short, n))
        for mask in short:
            self.reached[mask] = n

    def p_better(self, candidate: Mask, current: Mask, n: int | None = None) -> float:
        """p-value of "the candidate's tail is greater than the current one's"."""
        n = self.n_policies if n is None else n
        key = (candidate, current, n)
        if key not in self._tested:
            b = self.ev.budget
            result = stats.compare_tails(
                self.get(candidate, n).policy_means,
                self.get(current, n).policy_means,
                b.tail,
                test=self.rule.test,
                alternative="greater",
                options=stats.ComparisonOptions(n_bootstrap=0, seed=b.seed),
            )
            self._tested[key] = result.p_value
        return self._tested[key]

    # -- one step ----------------------------------------------------------------------

    def raced(self, current: Mask, untried: list[Mask]) -> list[Trial]:
        """Race the untried neighbours against the current mask (sequential)."""
        race, correction = self.race, self.rule.correction
        assert race is not None
        m = max(1, len(untried))
        level = self.rule.alpha / m if correction != "none" else self.rule.alpha
        points, bounds = race.plan(self.n_policies, level)
        alive = list(untried)
        done: dict[Mask, Trial] = {}
        for j, (n, bound) in enumerate(zip(points, bounds, strict=True)):
            last = j == len(points) - 1
            self.extend([current, *alive], n)
            for neighbour in list(alive):
                p = self.p_better(neighbour, current, n)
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
                    tail_mean = self.get(neighbour, n).tail_mean
                    done[neighbour] = Trial(neighbour, tail_mean, p, adjusted, n, stop)
                    alive.remove(neighbour)
            if not alive:
                break
        return [done[n] for n in untried]

    def tested(self, current: Mask, untried: list[Mask]) -> list[tuple[Mask, float]]:
        """The neighbours tested in the fixed design, with their p-values, in order.

        Strategy ``first`` stops at the first significant at alpha / m (alpha with
        correction ``none``); ``best`` tests them all.
        """
        if self.rule.strategy != "first":
            return [(n, self.p_better(n, current)) for n in untried]
        alpha = self.rule.alpha
        m = max(1, len(untried))  # none untried: nothing tested, no division
        level = alpha / m if self.rule.correction != "none" else alpha
        found = []
        for neighbour in untried:
            p = self.p_better(neighbour, current)
            found.append((neighbour, p))
            if p < level:
                break
        return found

    def judged(self, tested: list[tuple[Mask, float]], m: int) -> list[Trial]:
        """The fixed design's trials: each p-value corrected over the step's m."""
        rule = self.rule
        if rule.strategy == "first" and rule.correction != "none":
            # Judged against alpha / m as found: Bonferroni over the m untried.
            adjusted = [min(1.0, m * p) for _, p in tested]
        else:
            adjusted = stats.adjust([p for _, p in tested], rule.correction)
        return [
            Trial(n, self.get(n).tail_mean, p, a)
            for (n, p), a in zip(tested, adjusted, strict=True)
        ]

    def step(
        self, current: Mask, untried: list[Mask], used: set[Mask]
    ) -> tuple[list[Trial], Trial | None]:
        """One step's trials and the move it makes (``None``: the climb stops).

        ``used`` gains the neighbours the step needed.
        """
        if self.race is not None:
            trials = self.raced(current, untried)
            used.update(untried)
            winners = [t for t in trials if t.stop == "efficacy"]
            return trials, _best(winners) if winners else None
        tested = self.tested(current, untried)
        used.update(n for n, _ in tested)
        trials = self.judged(tested, len(untried))
        significant = [t for t in trials if t.p_adjusted < self.rule.alpha]
        if not significant:
            return trials, None
        first = self.rule.strategy == "first"
        return trials, significant[0] if first else _best(significant)

    # -- climbs ------------------------------------------------------------------------

    def _plan(self, number: int, index: int, masks: Sequence[Mask]) -> None:
        """Tell on_plan how many of the step's masks are not evaluated yet."""
        if self.hooks.on_plan is not None:
            new = [
                m
                for m in masks
                if m not in self.reached and self.ev.held(m) < self.n_policies
            ]
            self.hooks.on_plan(number, index, len(new))

    def climb(self, number: int, first: Mask) -> Climb:
        """Climb number ``number`` from ``first``, until no neighbour is better."""
        self._where = (number, 0)
        used, visited = {first}, {first}
        current, moved_in = first, None
        path: list[Step] = []
        while True:
            untried = [n for n in current.neighbours() if n not in visited]
            self._plan(number, len(path), (current, *untried))
            trials, chosen = self.step(current, untried, used)
            stood = (
                self.ev.evaluate(current, self.reached[current])
                if current in self.reached
                else self.get(current)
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
            if self.hooks.on_step is not None:
                to = None if chosen is None else chosen.mask
                self.hooks.on_step(number, len(path) - 1, path[-1], to)
            self._where = (number, len(path))
            if chosen is None:
                return Climb(first, tuple(path), len(used))
            current, moved_in = chosen.mask, chosen
            visited.add(current)

    def settings(self, starts: Sequence[Mask]) -> dict[str, Any]:
        """The search's settings as it records them (its store's key order)."""
        b, rule, race = self.ev.budget, self.rule, self.race
        return {
            "problem": self.ev.problem.name,
            "n_policies": b.n_policies,
            "n_rollouts": b.n_rollouts,
            "seed": b.seed,
            "tail": b.tail,
            "alpha": rule.alpha,
            "test": rule.test,
            "correction": rule.correction,
            "strategy": rule.strategy,
            "design": "fixed" if race is None else "sequential",
            **(
                {"batch": race.batch, "futility": race.futility}
                if race is not None
                else {}
            ),
            "starts": [str(s) for s in starts],
        }

    def search(self, starts: Sequence[Mask]) -> SearchResult:
        """One climb from each start, in order, sharing every evaluation."""
        climbs = tuple(self.climb(number, first) for number, first in enumerate(starts))
        evaluations = {m: self.ev.evaluate(m, n) for m, n in self.reached.items()}
        return SearchResult(climbs, evaluations, self.settings(starts))
