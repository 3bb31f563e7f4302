"""Which scorer ``search`` runs, and how far docs/validity.md says to trust it there."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import click

from tscobs.cli.common import setup_problem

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
    from tscobs.problems.kind import problem_kind

    return problem_kind(problem)


def resolve_scorer(ctx: Any, run: dict[str, Any]) -> None:
    """Fill in ``--scorer`` (and its learner) where the user named none.

    The default is the scorer docs/validity.md trusts most for the problem's kind
    (:func:`tscobs.validity.trust.default_scorer`); ``chosen_by`` says which rule
    chose it, for the output.
    """
    params = ctx.params
    if params["scorer"] is not None:
        params["chosen_by"] = "named with --scorer"
        return
    if not params.get("problem_name"):  # a --config file: the paper's method
        params["scorer"], params["chosen_by"] = "tail", "the default with --config"
        return
    from tscobs.validity.trust import DEFAULT_SCORER, default_scorer

    problem, _, _ = setup_problem(
        params["problem_name"],
        params["options"],
        None,
        None,
        params["variant"],
        run.get("controlled"),
    )
    kind = kind_of(problem)
    scorer, algo = default_scorer(kind)
    params["scorer"] = scorer
    studied = kind in DEFAULT_SCORER
    params["chosen_by"] = (
        f"the default on {kind} problems, the scorer docs/validity.md trusts most "
        "there (another: --scorer)"
        if studied
        else "the default where no study judged the problem: successive halving, "
        "which chose well on every kind of problem studied (another: --scorer)"
    )
    given = [
        p.opts[0]
        for p in ctx.command.params
        if p.name in TAIL_OPTIONS
        and ctx.get_parameter_source(p.name) == click.core.ParameterSource.COMMANDLINE
    ]
    if given and scorer != "tail":  # the paper's options name the paper's method
        params["scorer"] = "tail"
        params["chosen_by"] = "the random-policy tail, whose options " + (
            f"({', '.join(given)}) were given"
            + (
                f"; docs/validity.md trusts --scorer {scorer} most on {kind} problems"
                if studied
                else ""
            )
        )
        return
    if scorer != "tail" and params["algo"] is None:
        params["algo"] = algo
    if scorer == "oneshot" and params["finalists"] is None:
        params["finalists"] = 3  # the validated setting: + halving of 3 finalists


@dataclass(frozen=True)
class ScorerChoice:
    """Which scorer a search runs, with which learner, and why."""

    scorer: str
    algo: str | None
    chosen_by: str = "named with --scorer"

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> ScorerChoice:
        """From ``search``'s parameters, once :func:`resolve_scorer` filled them."""
        scorer = params["scorer"]
        return cls(
            scorer,
            None if scorer == "tail" else params.get("algo"),
            params.get("chosen_by", "named with --scorer"),
        )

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
