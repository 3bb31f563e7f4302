"""The ``validate`` command: how well each no-training score predicts trained agents."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    budget_options,
    config_option,
    progress_reporter,
    runtime,
)
from tscobs.cli.format import print_json, text_table
from tscobs.cli.study_settings import ValidateCommand
from tscobs.outputs import Outputs

if TYPE_CHECKING:
    from tscobs.features import Mask
    from tscobs.validity.scorers import ScorerReport
    from tscobs.validity.study import Study


@click.command("validate")
@click.argument("problem_name", metavar="PROBLEM", required=False)
@config_option
@click.option(
    "--masks",
    "mask_specs",
    multiple=True,
    help="A mask of the study (repeatable) [default: every mask of the problem].",
)
@click.option(
    "--algo",
    "algos",
    type=click.Choice(["dqn", "ppo"]),
    multiple=True,
    help="A learner (repeatable) [default: dqn].",
)
@click.option(
    "--seeds",
    "n_seeds",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Training seeds per mask and learner (seeds 0, 1, ...).",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=100,
    show_default=True,
    help="Training episodes per seed.",
)
@click.option(
    "--last",
    type=click.IntRange(min=1),
    default=10,
    show_default=True,
    help="A mask's trained performance: the mean of each seed's last episodes.",
)
@click.option(
    "--metric",
    type=click.Choice(["return", "waiting_time", "delay"]),
    help="What masks are judged by [default: waiting_time on traffic, else return].",
)
@click.option(
    "--run-dir",
    type=click.Path(file_okay=False),
    help="The study folder (one train run directory per learner and mask; a "
    "rerun resumes) [default: results/validity/PROBLEM].",
)
@click.option(
    "--family",
    "families",
    multiple=True,
    help="A random-policy family to score with, as problem options, e.g. "
    "policy=softmax,temperature=50 (repeatable), or none: no random-policy "
    "scorer (on traffic the tails were retired, docs/validity.md) [default: the "
    "problem's own].",
)
@click.option(
    "--relevance-episodes",
    type=click.IntRange(min=0),
    default=100,
    show_default=True,
    help="Uniform-random episodes of the relevance scorer (0: skip it).",
)
@click.option(
    "--transfer",
    "transfer_dirs",
    multiple=True,
    type=click.Path(file_okay=False),
    help="Another study folder of the same feature groups (repeatable), e.g. "
    "runs/validity/ingolstadt7: the scorer trained[LEARNER, NAME] is what the same "
    "learner reached there, free since it is already trained.",
)
@click.option(
    "--oneshot",
    "oneshot_specs",
    multiple=True,
    help="A one-training scorer, E, E:K or E:K:M (repeatable): per learner, one "
    "mask-conditioned training of E episodes scores every mask by K greedy "
    "episodes each [K: 1]; with M, also halving among its M best masks, replayed "
    "on the study's runs (docs/validity.md); kept in RUN_DIR/oneshot/.",
)
@click.option(
    "--train/--no-train",
    default=True,
    show_default=True,
    help="Train what is missing first, or judge only the finished seeds.",
)
@click.option(
    "--prepare",
    is_flag=True,
    help="Only run what the scorers need (random-policy rollouts, relevance "
    "episodes, one-training runs), and neither train nor read the study's runs: "
    "for a study judged blind while its truth is trained. The same command without "
    "--prepare then judges from what it stored.",
)
@click.option(
    "--csv", "csv_path", type=click.Path(dir_okay=False), help="Write the table."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Scatter plots of each score against trained performance (first learner).",
)
@budget_options
def validate_command(**params: Any) -> None:
    """How well does each no-training score predict what trained agents reach?

    Trains every mask with each learner over several seeds (resumable train run
    directories), then ranks the masks by each scorer (random-policy tails, short
    training, a relevance score from uniform-random rollouts, mask size) and reports
    rank correlations with bootstrap CIs, the regret of each scorer's top mask, the
    rank of its climb's mask, and its cost in episodes. Example: tscobs validate
    gridworld --algo dqn --episodes 200

    Random-policy episodes run whole here unless --cut is given (traffic only):
    cutting keeps the tails exact, but not the mean-return scorers, which are then
    left out.
    """
    validate(ValidateCommand.from_params(params))


# -- running it ------------------------------------------------------------------------


def validate(command: ValidateCommand) -> None:
    """Run the study (or prepare it), then write and print what it found."""
    import torch

    torch.set_num_threads(1)
    if command.prepare:
        _prepare(command)
        return
    _refuse_foreign_or_damaged_runs(command)
    study = _run(command)
    if study.skipped:
        held = ", ".join(f"{algo} on {mask.bitstring}" for algo, mask in study.skipped)
        click.echo(
            f"note: {len(study.skipped)} runs were being trained by another process "
            f"and count only with their finished seeds ({held})",
            err=True,
        )
    _write(command, study)
    if command.reporting.as_json:
        print_json(_study_json(command, study))
        return
    _print_tables(command, study)
    if command.reporting.plot:
        click.echo(f"figure written to {command.reporting.plot}")


def _prepare(command: ValidateCommand) -> None:
    """``validate --prepare``: the scorers' runs only, and what each spent."""
    from tscobs.validity import StudyExecution, prepare_study

    reporting = command.reporting
    with (
        runtime(command.backend.run_options(), command.problem.name) as (runner, db),
        progress_reporter(None, reporting.quiet) as progress,
    ):
        execution = StudyExecution(executor=runner, store=db, progress=progress)
        spent = prepare_study(command.problem, command.study, execution)
    _print_prepared(command, spent)


def _refuse_foreign_or_damaged_runs(command: ValidateCommand) -> None:
    """Check the study's runs, the transfer folders and the logs before any store.

    The checks :func:`tscobs.validity.run_study` makes again (for library callers),
    made here before a store is made or a run trained. An empty, binary or
    otherwise unreadable ``log.csv`` is refused by the truth's reader
    (:func:`tscobs.validity.runs.ground_truth`); reading it here, before
    :func:`runtime` opens the result store, means such a refusal leaves no store
    behind. Part-way logs are not an error: they count with their finished seeds.
    """
    from tscobs.validity.study import check_study, read_truth

    check_study(command.problem, command.study)
    read_truth(command.study)


def _run(command: ValidateCommand) -> Study:
    """The study, on the executor and store the run options ask for."""
    from tscobs.validity import StudyExecution, run_study

    quiet = command.reporting.quiet

    def on_run(algo: str, mask: Mask) -> None:
        if not quiet:
            click.echo(f"training {algo} on {mask} [{mask.bitstring}]", err=True)

    with (
        runtime(command.backend.run_options(), command.problem.name) as (runner, db),
        progress_reporter(None, quiet) as progress,
    ):
        execution = StudyExecution(runner, db, progress, on_run)
        return run_study(command.problem, command.study, execution)


# -- what it found ---------------------------------------------------------------------


def _write(command: ValidateCommand, study: Study) -> None:
    """The table's CSV (whole or not at all) and the first learner's scatter plots."""
    csv_path, plot_path = command.reporting.csv, command.reporting.plot
    with Outputs() as out:
        if csv_path:
            study.to_frame().to_csv(out.temp(csv_path), index=False)
    if plot_path:
        from tscobs.plots import plot_validity

        first = command.study.algos[0]
        # The scorers judged for this learner: not another learner's short
        # training, nor its own trained values against themselves.
        judged = {r.name for r in study.reports[first]}
        plot_validity(
            {name: v for name, v in study.scores.items() if name in judged},
            {m: t.mean for m, t in study.truth[first].items()},
            plot_path,
            ylabel=f"{study.metric} ({first})",
            title=f"{command.problem.name}: scores against trained {first}",
        )


def _study_json(command: ValidateCommand, study: Study) -> dict[str, Any]:
    """``validate --json``'s object: the truth, every report and every score."""
    from tscobs.validity import HIGHER_IS_BETTER

    return {
        "command": "validate",
        "problem": command.problem.name,
        "metric": study.metric,
        "higher_is_better": HIGHER_IS_BETTER[study.metric],
        "run_dir": str(command.study.root),
        "training_episodes": study.training_episodes,
        "truth": study.truth_frame().to_dict("records"),
        "scorers": study.to_frame().to_dict("records"),
        # Every scorer's score per mask (higher = predicted better), the points of
        # the scatter plots, for a user's own plots.
        "scores": {
            name: {
                m.bitstring: v
                for m, v in sorted(by_mask.items(), key=lambda kv: kv[0].bitstring)
            }
            for name, by_mask in study.scores.items()
        },
    }


TABLE_HEADER = (
    *("scorer", "Spearman [95% CI]", "Kendall", "top", "regret", "climb", "rank"),
    *("episodes", "cost"),
)
"""The columns of ``validate``'s table per learner."""


def _print_tables(command: ValidateCommand, study: Study) -> None:
    """Per learner, a line on its truth and the table of its scorers."""
    settings = command.study
    for algo in settings.algos:
        truth = study.truth[algo]
        click.echo(
            f"{command.problem.name}: {algo}, {len(truth)} of {len(settings.masks)} "
            f"masks trained ({len(settings.seeds)} seeds x {settings.episodes} "
            f"episodes; {settings.metric} over the last {settings.last}); training "
            f"every mask costs {study.training_episodes[algo]:,} episodes"
        )
        if not study.reports[algo]:
            click.echo("  fewer than 3 masks trained: nothing to judge yet")
            continue
        rows = [_table_row(r) for r in study.reports[algo]]
        click.echo(text_table(list(TABLE_HEADER), rows))


def _table_row(r: ScorerReport) -> list[str]:
    """One scorer's row of the table."""
    return [
        r.name,
        f"{r.spearman[0]:+.2f} [{r.spearman[1]:+.2f}, {r.spearman[2]:+.2f}]",
        f"{r.kendall[0]:+.2f}",
        r.top.bitstring,
        f"{r.regret:.3g} ({r.regret_share:.0%})",
        r.climb.bitstring if r.climb is not None else "-",
        str(r.climb_rank) if r.climb_rank is not None else "-",
        f"{r.episodes:,}",
        f"{r.cost_ratio:.2f}",
    ]


def _print_prepared(command: ValidateCommand, spent: dict[str, int]) -> None:
    """``validate --prepare``'s report: what each scorer spent, and no truth."""
    name, root = command.problem.name, command.study.root
    if command.reporting.as_json:
        print_json(
            {
                "command": "validate",
                "problem": name,
                "prepared": spent,
                "run_dir": str(root),
                "truth_read": False,
            }
        )
        return
    click.echo(
        f"{name}: prepared for judging, without reading {root}'s runs "
        "(episodes each scorer spent, a cut one counting whole):"
    )
    for scorer, episodes in spent.items():
        click.echo(f"  {scorer}: {episodes:,}")
    if any(spec.finalists for spec in command.study.oneshot):
        click.echo(
            "  the halving of a one-training scorer's finalists replays the study's "
            "runs, so it waits for the judgment"
        )
