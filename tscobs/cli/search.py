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
    check_distinct,
    check_output,
    config_option,
    costs_option,
    load_sensor_costs,
    not_nan,
    plan_runtime,
    progress_reporter,
    refuse_to_overwrite,
    runtime,
    setup_problem,
    test_option,
    write_tails,
)
from tscobs.cli.format import (
    RolloutPlan,
    budget_header,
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
from tscobs.cli.halving import (
    ONLY_FOR,
    TAIL_ONLY,
    TRAIN_ONLY,
    oneshot_search,
    train_options,
    train_search,
)
from tscobs.cli.learner import HalvingSearch, OneshotSearch
from tscobs.cli.scorers import ScorerChoice, resolve_scorer, scorer_json, scorer_line
from tscobs.errors import SettingsError, UnknownNameError
from tscobs.outputs import Outputs

if TYPE_CHECKING:
    from tscobs.engine.search import Step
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
def search_command(
    problem_name: str,
    starts: tuple[str, ...],
    alpha: float,
    strategy: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    correction: str,
    design: str,
    look_every: int,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    csv_path: str | None,
    paths_csv: str | None,
    objective: str,
    costs_path: str | None,
    margin: float,
    **run: Any,
) -> None:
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
    for key in (*TRAIN_ONLY, "scorer"):
        run.pop(key)
    ctx = click.get_current_context()
    typed = ctx.get_parameter_source("margin") == click.core.ParameterSource.COMMANDLINE
    if typed and objective not in ("cheapest", "robust"):
        raise SettingsError(
            "--margin is the slack of --objective cheapest: add --objective cheapest, "
            "or leave --margin out"
        )
    resolve_scorer(ctx, run)
    scorer = ctx.params["scorer"]
    if objective == "robust" and scorer not in ONLY_FOR:
        raise SettingsError(
            "--objective robust scores trained agents under sensor failures: use "
            f"--scorer oneshot, train or prior --confirm K, not --scorer {scorer}"
        )
    learner = scorer in ONLY_FOR
    others = [n for s, names in ONLY_FOR.items() if s != scorer for n in names]
    for name in (*TAIL_ONLY, *others) if learner else TRAIN_ONLY:
        if ctx.get_parameter_source(name) == click.core.ParameterSource.COMMANDLINE:
            param = next(p for p in ctx.command.params if p.name == name)
            needs = next(
                (s for s, names in ONLY_FOR.items() if name in names),
                "train, oneshot or prior",
            )
            raise SettingsError(
                f"{param.opts[0]} "
                + (f"does not apply to --scorer {scorer}" if learner else "needs")
                + ("" if learner else f" --scorer {needs}")
            )
    if scorer == "train":
        return train_search(HalvingSearch.from_params(ctx.params))
    if scorer == "oneshot":
        return oneshot_search(OneshotSearch.from_params(ctx.params))
    if scorer == "prior":
        from tscobs.cli.prior import PriorSearch, given_on_command_line, prior_search

        given = given_on_command_line(ctx)
        return prior_search(PriorSearch.from_params(ctx.params, given))
    from tscobs.engine.evaluation import check_budget
    from tscobs.engine.search import hill_climb

    problem, n_policies, n_rollouts = setup_problem(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    sensor_costs = None
    if objective == "cheapest" or costs_path:
        sensor_costs = load_sensor_costs(costs_path)
        sensor_costs.check(problem.space)
    start: Any
    if any(s.strip().lower() == "every" for s in starts):
        if len(starts) > 1:
            raise SettingsError("--start every cannot be combined with other starts")
        start = "every"
    else:
        start = [problem.space.mask(s) for s in starts]
    check_output(csv_path)
    check_output(paths_csv)
    check_distinct(run, problem.name, csv=csv_path, paths_csv=paths_csv)
    refuse_to_overwrite(
        {"--csv": csv_path, "--paths-csv": paths_csv}, {"--costs": costs_path}
    )
    check_budget(n_policies, n_rollouts, tail, seed, test)
    from tscobs.engine.search import check_design
    from tscobs.stats.sequential import SequentialDesign

    if objective == "cheapest" and design == "sequential":
        # "Not significantly worse" needs every mask at the full budget: a mask that
        # a race dropped early has too few policies to show that it is worse.
        ctx = click.get_current_context()
        if ctx.get_parameter_source("design") == click.core.ParameterSource.COMMANDLINE:
            raise SettingsError(
                "--objective cheapest judges every mask at the full budget: use "
                "--design fixed with it"
            )
        design = "fixed"
    race = SequentialDesign(batch=look_every)
    check_design(design, race, test, strategy, n_policies, tail)
    header = (
        budget_header(problem, n_policies, n_rollouts, seed, tail)
        + f"; {test} test, {correction} correction, alpha {alpha:g}, "
        f"strategy {strategy}, "
        + (
            f"sequential design (looks every {look_every})"
            if design == "sequential"
            else "fixed design"
        )
    )
    single = start != "every" and len(start) == 1
    live = not as_json and single
    if live:
        click.echo(header)
    width = mask_width(problem.space)
    with (
        runtime(run, problem.name) as (runner, db),
        progress_reporter(0, quiet) as progress,
    ):
        bar = progress.bar  # type: ignore[attr-defined]

        def on_plan(climb: int, step: int, n_masks: int) -> None:
            bar.total += n_masks * n_policies * n_rollouts
            bar.refresh()

        def on_evaluate(climb: int, step: int, mask: Mask) -> None:
            where = f"climb {climb + 1}/{len(result_starts)}, " if not single else ""
            bar.set_postfix_str(f"{where}step {step}: {mask} [{mask.bitstring}]")
            bar.refresh()

        def on_step(climb: int, index: int, step: Step, nxt: Mask | None) -> None:
            if live:
                for line in step_lines(index, step, nxt, width):
                    bar.write(line, file=sys.stdout)

        result_starts = problem.space.masks() if start == "every" else start
        result = hill_climb(
            problem,
            start,
            n_policies=n_policies,
            n_rollouts=n_rollouts,
            seed=seed,
            tail=tail,
            alpha=alpha,
            test=test,
            correction=correction,
            strategy=strategy,  # type: ignore[arg-type]
            design=design,
            sequential=race,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
            cut=run.get("cut"),
            on_evaluate=on_evaluate,
            on_step=on_step,
            on_plan=on_plan,
        )
    with Outputs() as out:
        if csv_path:
            result.summary_frame().to_csv(out.temp(csv_path), index=False)
        if paths_csv:
            result.path_frame().to_csv(out.temp(paths_csv), index=False)
    choice = None
    if objective == "cheapest":
        from tscobs.studies.costs import cheapest_adequate

        assert sensor_costs is not None
        choice = cheapest_adequate(
            result.evaluations,
            sensor_costs,
            test=test,
            alpha=alpha,
            margin=margin,
            best=result.best,
        )
    if as_json:
        report = search_json(problem, result)
        report["scorer_choice"] = scorer_json(
            ScorerChoice.from_params(ctx.params), problem
        )
        if choice is not None:
            report["objective"] = choice_json(choice, result)
        print_json(report)
        return
    click.echo(scorer_line(ScorerChoice.from_params(ctx.params), problem))
    if len(result.climbs) == 1:
        print_best(result)
    else:
        click.echo(header)
        print_multistart(result)
    from tscobs.validity import measured

    note = measured(problem.name)
    if note is not None:
        click.echo(note)
    if choice is not None:
        print_choice(choice, result)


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
def literature_command(
    map_name: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    alpha: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    costs_path: str | None,
    plot_path: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Rank the literature's observation spaces (Table 1 (A)-(K), RESCO, the paper's).

    Every space is evaluated under the same random policies and seeds; the p-value of
    each row is that of "the best space's tail is greater than this one's".
    Example: tscobs literature ingolstadt7 --policies 100 -o end_time=58200
    """
    from tscobs.engine.evaluation import check_budget
    from tscobs.envs.tsc.network import maps
    from tscobs.problems.traffic import TrafficProblem
    from tscobs.studies.literature import CATALOGUE, GROUPS

    if map_name not in maps():
        raise UnknownNameError(
            f"tscobs literature needs a traffic map, not {map_name!r}; valid: "
            + ", ".join(maps())
        )
    if any(o.partition("=")[0].strip() == "groups" for o in options):
        raise SettingsError(
            "tscobs literature sets the groups itself (" + "+".join(GROUPS) + ")"
        )
    problem, n_policies, n_rollouts = setup_problem(
        map_name,
        (*options, "groups=" + "+".join(GROUPS)),
        n_policies,
        n_rollouts,
        variant,
        run.pop("controlled"),
    )
    assert isinstance(problem, TrafficProblem)
    sensor_costs = load_sensor_costs(costs_path)
    sensor_costs.check(problem.space)
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    check_output(csv_path)
    check_distinct(
        run, problem.name, {"--costs": costs_path}, csv=csv_path, plot=plot_path
    )
    n_masks = len({problem.space.mask(e.spec) for e in CATALOGUE})
    check_budget(n_policies, n_rollouts, tail, seed, test)
    plan = RolloutPlan(problem, n_policies, n_rollouts, seed, tail, batch_size)
    ranking = _rank_literature(plan, (test, sensor_costs, n_masks), run, quiet)
    p_values = [r.p_value for r in ranking.rows]
    frame = mark_significant(ranking.to_frame(), p_values, alpha)
    write_tails(
        [ranking.evaluations[r.mask] for r in ranking.rows],
        frame,
        plot_path,
        csv_path,
        f"{problem.name}: the literature's observation spaces "
        f"({tail:.0%} of {n_policies} policies, seed {seed})",
    )
    if as_json:
        print_json(
            {
                "command": "literature",
                "problem": problem.name,
                "test": test,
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
        + f"; {test} test, H1: the best has the greater tail (* p < {alpha:g})"
    )
    click.echo(_literature_table(ranking, alpha))
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _rank_literature(
    plan: RolloutPlan,
    how: tuple[str, Any, int],
    run: dict[str, Any],
    quiet: bool,
) -> Any:
    """The catalogue ranked (``how``: test, sensor costs, distinct masks)."""
    from tscobs.studies.literature import CATALOGUE, rank

    test, sensor_costs, n_masks = how
    with plan_runtime(plan, n_masks, run, quiet) as (runner, db, progress):
        return rank(
            plan.problem,
            CATALOGUE,
            plan.n_policies,
            plan.n_rollouts,
            plan.seed,
            plan.tail,
            test=test,
            costs=sensor_costs,
            batch_size=plan.batch_size,
            progress=progress,
            executor=runner,
            store=db,
            cut=run.get("cut"),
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
