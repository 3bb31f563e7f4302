"""Which scorer ``search`` runs, and how far docs/validity.md says to trust it there."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

__all__ = [
    "TAIL_OPTIONS",
    "ScorerChoice",
    "kind_of",
    "resolve_scorer",
    "scorer_json",
    "scorer_line",
]


TAIL_OPTIONS = (
    *("starts", "alpha", "test", "correction", "design", "look_every", "strategy"),
    *("n_policies", "n_rollouts", "tail", "batch_size", "paths_csv", "db"),
    *("no_store",),
)
"""Options of the random-policy tail only (naming one implies --scorer tail)."""


def kind_of(problem: Any) -> str:
    """The kind of problem the validity studies group by: traffic, gridworld, ..."""
    from tscobs.problems.base import problem_kind

    return problem_kind(problem)


def resolve_scorer(
    named: str | None, problem: Any, given: Mapping[str, str], algo: str | None
) -> ScorerChoice:
    """The scorer ``search`` runs: the one named with ``--scorer``, else the default.

    The default is the scorer docs/validity.md trusts most for the problem's kind,
    with its learner and finalists (``default_scorer`` of :mod:`tscobs.kinds`'s
    files; :data:`tscobs.kinds.UNSTUDIED`'s where no study judged the kind), or the
    random-policy tail where one of its own options was given; ``chosen_by`` says
    which rule chose it, for the output.

    Args:
        named: ``--scorer`` (None: not given).
        problem: the problem, built only where no scorer is named (None with a
            --config file and no PROBLEM: the paper's method).
        given: the options typed on the command line, name -> flag, in the order
            of the command's options.
        algo: ``--algo`` (None: not given; the default scorer brings its own).
    """
    from tscobs.kinds import UNSTUDIED, judged
    from tscobs.validity.registry import scorer as registered

    if named is not None:
        return ScorerChoice(named, registered(named).learner(algo))
    if problem is None:
        return ScorerChoice("tail", None, "the default with --config")
    kind = kind_of(problem)
    found = judged(kind)
    scorer, default_algo = found.default_scorer
    studied = found is not UNSTUDIED
    tail_flags = [flag for name, flag in given.items() if name in TAIL_OPTIONS]
    if tail_flags and scorer != "tail":  # the paper's options name the paper's method
        return ScorerChoice(
            "tail",
            None,
            "the random-policy tail, whose options "
            f"({', '.join(tail_flags)}) were given"
            + (
                f"; docs/validity.md trusts --scorer {scorer} most on {kind} problems"
                if studied
                else ""
            ),
        )
    chosen_by = (
        f"the default on {kind} problems, the scorer docs/validity.md trusts most "
        "there (another: --scorer)"
        if studied
        else "the default where no study judged the problem: successive halving, "
        "which chose well on every kind of problem studied (another: --scorer)"
    )
    return ScorerChoice(
        scorer,
        registered(scorer).learner(algo or default_algo),
        chosen_by,
        found.finalists,  # the validated setting: traffic's oneshot halves 3
    )


@dataclass(frozen=True)
class ScorerChoice:
    """Which scorer a search runs, with which learner, and why.

    Attributes:
        scorer: tail, train, oneshot or prior.
        algo: the learner (None for the tail).
        chosen_by: the rule that chose the scorer, for the output.
        default_finalists: the finalists the scorer comes with where it was chosen
            by default (--finalists, if given, wins).
    """

    scorer: str
    algo: str | None
    chosen_by: str = "named with --scorer"
    default_finalists: int | None = None

    def as_scorer(self, scorer: str) -> ScorerChoice:
        """The same choice, looked up in the trust table under another key."""
        return replace(self, scorer=scorer)


def scorer_json(choice: ScorerChoice, problem: Any) -> dict[str, Any]:
    """Which scorer ran, why, and what docs/validity.md measured for it there."""
    from tscobs.validity.trust import trust

    return {
        "scorer": choice.scorer,
        "algo": choice.algo,
        "chosen_by": choice.chosen_by,
        "trust": trust(kind_of(problem), choice.scorer, choice.algo),
    }


def scorer_line(choice: ScorerChoice, problem: Any) -> str:
    """The same as one line of text."""
    from tscobs.validity.trust import trust_line

    return trust_line(kind_of(problem), choice.scorer, choice.algo, choice.chosen_by)
