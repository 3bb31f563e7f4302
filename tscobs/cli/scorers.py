"""Which scorer ``search`` runs, and how far docs/validity.md says to trust it there."""

from __future__ import annotations

from typing import Any

import click

from tscobs.cli.common import setup_problem

__all__ = ["TAIL_OPTIONS", "kind_of", "resolve_scorer", "scorer_json", "scorer_line"]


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


def scorer_json(opts: dict[str, Any], problem: Any) -> dict[str, Any]:
    """Which scorer ran, why, and what docs/validity.md measured for it there."""
    from tscobs.validity.trust import trust

    scorer = opts["scorer"]
    algo = None if scorer == "tail" else opts.get("algo")
    return {
        "scorer": scorer,
        "algo": algo,
        "chosen_by": opts.get("chosen_by", "named with --scorer"),
        "trust": trust(kind_of(problem), scorer, algo),
    }


def scorer_line(opts: dict[str, Any], problem: Any) -> str:
    """The same as one line of text."""
    from tscobs.validity.trust import trust_line

    scorer = opts["scorer"]
    algo = None if scorer == "tail" else opts.get("algo")
    return trust_line(
        kind_of(problem), scorer, algo, opts.get("chosen_by", "named with --scorer")
    )
