"""The commands that search: ``search`` (Hill Climbing) and ``literature``.

``literature`` ranks the observation spaces of the traffic literature on a map.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    CORRECTIONS,
    STRATEGIES,
    alpha_option,
    budget_options,
    config_option,
    costs_option,
    not_nan,
    plan_runtime,
    progress_reporter,
    runtime,
    test_option,
    write_tails,
)
from tscobs.cli.format import (
    choice_json,
    fmt_number,
    mark_significant,
    mask_width,
    print_best,
    print_choice,
    print_json,
    print_multistart,
    search_json,
    step_lines,
    text_table,
)
from tscobs.cli.halving import train_options, train_search
from tscobs.cli.learner import HalvingSearch, OneshotSearch
from tscobs.cli.oneshot import oneshot_search
from tscobs.cli.prior import PriorSearch, prior_search
from tscobs.cli.scorers import scorer_json, scorer_line
from tscobs.cli.search_settings import (
    LiteratureCommand,
    SearchCommand,
    TailSearch,
    given_flags,
)
from tscobs.outputs import Outputs

if TYPE_CHECKING:
    from tscobs.engine.search import SearchResult, Step
    from tscobs.features import Mask


@click.command("search")
@click.argument("problem_name", metavar="PROBLEM", required=False)
@config_option
@click.option(
    "--start",
    "starts",
    multiple=True,
    default=("all",),
    show_default=True,
    help="Start mask (repeatable), 'all' (the full space) or 'every' "
    "(one climb from each mask).",
)
@alpha_option("Significance level of a move.")
@test_option
@click.option(
    "--correction",
    type=click.Choice(CORRECTIONS),
    default="holm",
    show_default=True,
    help="Multiple-comparison correction over the neighbours one step tests "
    "(holm: Holm's step-down; bonferroni; none).",
)
@click.option(
    "--design",
    type=click.Choice(["sequential", "fixed"]),
    default="sequential",
    show_default=True,
    help="sequential: race each step's neighbours in batches of --look-every "
    "policies and stop each comparison once decided (same error rates, a fraction "
    "of the episodes); fixed: every mask gets all --policies.",
)
@click.option(
    "--look-every",
    type=click.IntRange(min=1),
    default=50,
    show_default=True,
    help="With --design sequential: policies added between looks.",
)
@click.option(
    "--strategy",
    type=click.Choice(STRATEGIES),
    default="best",
    show_default=True,
    help="best: move to the best significant neighbour; first: to the first.",
)
@budget_options
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write the returned masks (mask, bits, starts, tail mean) as CSV "
    "(--scorer train: the rungs' table).",
)
@click.option(
    "--paths-csv",
    "paths_csv",
    type=click.Path(dir_okay=False),
    help="Write every climb's path (climb, step, mask, tail mean, p-value) as CSV.",
)
@click.option(
    "--objective",
    type=click.Choice(["best", "cheapest", "robust"]),
    default="best",
    show_default=True,
    help="cheapest: also report the cheapest mask not worse than the search's: "
    "with --scorer train/oneshot, on the interval over seeds of its trained "
    "difference (--margin); with tail, whose tail is not significantly worse "
    "(--test, --alpha, --margin). robust (traffic; --scorer oneshot, train or prior "
    "--confirm K): the same, with the masks' trained agents scored under "
    "--failure-rate P sensor failures per hour. Sensor costs from --costs.",
)
@costs_option
@click.option(
    "--margin",
    type=click.FloatRange(min=0.0),
    default=0.0,
    show_default=True,
    callback=not_nan,
    help="With --objective cheapest or robust: metric units (return for tail, "
    "--metric otherwise) the best may exceed a mask by and the mask still count as "
    "not worse (--scorer prior: a share of the best, default 0.05).",
)
@train_options
def search_command(**params: Any) -> None:
    """Choose a mask with the scorer docs/validity.md trusts most for the problem.

    With no --scorer: one shared training (oneshot, DQN, 3 finalists) on traffic,
    the random-policy tail on gridworld, successive halving (train, DQN) elsewhere;
    the output names the scorer and what docs/validity.md measured for it. --scorer
    tail is the paper's Hill Climbing: move to a significantly better neighbour
    until none is.

    Example: tscobs search gridworld --start all ; tscobs search gridworld --start every
    ; tscobs search ingolstadt7 --objective cheapest ; tscobs search gridworld
    --scorer train --algo dqn
    """
    given = given_flags(click.get_current_context())
    run_search(SearchCommand.from_params(params, given))


def run_search(command: SearchCommand) -> None:
    """Run the scorer the command chose, with its settings."""
    settings = command.settings
    if isinstance(settings, HalvingSearch):
        train_search(settings)
    elif isinstance(settings, OneshotSearch):
        oneshot_search(settings)
    elif isinstance(settings, PriorSearch):
        prior_search(settings)
    else:
        tail_search(settings)


def tail_search(settings: TailSearch) -> None:
    """The paper's Hill Climbing: climb, write the CSVs, choose, print."""
    result = _climb(settings)
    with Outputs() as out:
        if settings.csv:
            result.summary_frame().to_csv(out.temp(settings.csv), index=False)
        if settings.paths_csv:
            result.path_frame().to_csv(out.temp(settings.paths_csv), index=False)
    choice = None
    if settings.objective == "cheapest":
        from tscobs.studies.costs import cheapest_adequate

        assert settings.sensor_costs is not None
        choice = cheapest_adequate(
            result.evaluations,
            settings.sensor_costs,
            test=settings.climb.rule.test,
            alpha=settings.climb.rule.alpha,
            margin=settings.margin,
            best=result.best,
        )
    problem = settings.plan.problem
    if settings.as_json:
        report = search_json(problem, result)
        report["scorer_choice"] = scorer_json(settings.choice, problem)
        if choice is not None:
            report["objective"] = choice_json(choice, result)
        print_json(report)
        return
    click.echo(scorer_line(settings.choice, problem))
    if len(result.climbs) == 1:
        print_best(result)
    else:
        click.echo(settings.header())
        print_multistart(result)
    from tscobs.kinds import measured

    note = measured(problem.name)
    if note is not None:
        click.echo(note)
    if choice is not None:
        print_choice(choice, result)


def _climb(settings: TailSearch) -> SearchResult:
    """Run the climbs, a one-start climb's steps printed as they are taken."""
    from tscobs.engine.climb import ClimbHooks
    from tscobs.engine.search import hill_climb
    from tscobs.engine.settings import Runtime

    plan, climb = settings.plan, settings.climb
    start: Any = "every" if climb.starts is None else list(climb.starts)
    single = start != "every" and len(start) == 1
    live = not settings.as_json and single
    if live:
        click.echo(settings.header())
    width = mask_width(plan.problem.space)
    result_starts = plan.problem.space.masks() if start == "every" else start
    run = settings.backend.run_options()
    with (
        runtime(run, plan.problem.name) as (runner, db),
        progress_reporter(0, settings.quiet) as progress,
    ):
        bar = progress.bar  # type: ignore[attr-defined]

        def on_plan(climb: int, step: int, n_masks: int) -> None:
            bar.total += n_masks * plan.budget.n_policies * plan.budget.n_rollouts
            bar.refresh()

        def on_evaluate(climb: int, step: int, mask: Mask) -> None:
            where = f"climb {climb + 1}/{len(result_starts)}, " if not single else ""
            bar.set_postfix_str(f"{where}step {step}: {mask} [{mask.bitstring}]")
            bar.refresh()

        def on_step(climb: int, index: int, step: Step, nxt: Mask | None) -> None:
            if live:
                for line in step_lines(index, step, nxt, width):
                    bar.write(line, file=sys.stdout)

        return hill_climb(
            plan.problem,
            start,
            plan.budget,
            climb.rule,
            Runtime(executor=runner, store=db, progress=progress, cut=settings.cut),
            hooks=ClimbHooks(on_evaluate, on_step, on_plan),
        )


LITERATURE_COLUMNS = [
    "rank",
    "ref",
    "mask",
    "groups",
    "tail mean",
    "95% CI",
    "p vs best",
    "sig",
    "cost",
]


@click.command("literature")
@click.argument("map_name", metavar="MAP")
@config_option
@budget_options
@test_option
@alpha_option("Significance level: rows with p < alpha are marked significant.")
@costs_option
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Draw the right tails of the masks, best first (.png, .pdf, .svg).",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write the ranking as CSV.",
)
def literature_command(**params: Any) -> None:
    """Rank the literature's observation spaces (Table 1 (A)-(K), RESCO, the paper's).

    Every space is evaluated under the same random policies and seeds; the p-value of
    each row is that of "the best space's tail is greater than this one's".
    Example: tscobs literature ingolstadt7 --policies 100 -o end_time=58200
    """
    literature(LiteratureCommand.from_params(params))


def literature(command: LiteratureCommand) -> None:
    """Rank the catalogue, write the figure and the CSV, print the table or JSON."""
    plan, alpha = command.plan, command.alpha
    budget = plan.budget
    ranking = _rank_literature(command)
    p_values = [r.p_value for r in ranking.rows]
    frame = mark_significant(ranking.to_frame(), p_values, alpha)
    write_tails(
        [ranking.evaluations[r.mask] for r in ranking.rows],
        frame,
        command.plot,
        command.csv,
        f"{plan.problem.name}: the literature's observation spaces "
        f"({budget.tail:.0%} of {budget.n_policies} policies, seed {budget.seed})",
    )
    if command.as_json:
        print_json(
            {
                "command": "literature",
                "problem": plan.problem.name,
                "test": command.test,
                "alpha": alpha,
                **plan.as_json(),
                "rows": frame.astype(object)
                .where(frame.notna(), None)
                .to_dict("records"),
            }
        )
        return
    click.echo(
        plan.header()
        + f"; {command.test} test, H1: the best has the greater tail (* p < {alpha:g})"
    )
    click.echo(_literature_table(ranking, alpha))
    if command.plot:
        click.echo(f"figure written to {command.plot}")


def _rank_literature(command: LiteratureCommand) -> Any:
    """The catalogue ranked under the command's budget, test and sensor costs."""
    from tscobs.engine.settings import Runtime, TailTest
    from tscobs.studies.literature import CATALOGUE, rank

    plan, run = command.plan, command.backend.run_options()
    with plan_runtime(plan, command.n_masks, run, command.quiet) as (
        runner,
        db,
        progress,
    ):
        return rank(
            plan.problem,
            CATALOGUE,
            plan.budget,
            runtime=Runtime(
                executor=runner, store=db, progress=progress, cut=command.cut
            ),
            tail_test=TailTest(command.test),
            costs=command.sensor_costs,
        )


def _literature_table(ranking: Any, alpha: float) -> str:
    """The ranking as text: one row per space of the catalogue."""
    return text_table(
        LITERATURE_COLUMNS,
        [
            [
                str(i + 1),
                ",".join(r.keys),
                str(r.mask),
                str(r.n_groups),
                fmt_number(r.tail_mean),
                f"[{fmt_number(r.ci_low)}, {fmt_number(r.ci_high)}]",
                fmt_number(r.p_value, 4),
                "*" if r.p_value is not None and r.p_value < alpha else "",
                "-" if r.cost is None else f"{r.cost:g}",
            ]
            for i, r in enumerate(ranking.rows)
        ],
    )
