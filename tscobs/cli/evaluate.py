"""The commands that evaluate masks.

``problems`` (the named problems), ``evaluate`` (one mask), ``compare`` (masks on the
same policies, tested against the first) and ``power`` (sizing a budget from a pilot).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    alpha_option,
    budget_options,
    check_distinct,
    check_output,
    config_option,
    not_nan,
    plan_runtime,
    progress_reporter,
    runtime,
    setup_problem,
    test_option,
    write_csv,
    write_tails,
)
from tscobs.cli.format import (
    RolloutPlan,
    budget_header,
    fmt_number,
    mark_significant,
    mask_json,
    print_json,
    returns_frame,
    text_table,
)
from tscobs.errors import InvalidMaskError, SettingsError, TscobsError

if TYPE_CHECKING:
    import pandas as pd

    from tscobs.engine.evaluation import Comparison
    from tscobs.engine.evaluator import Evaluation
    from tscobs.features import Mask


@click.command("problems")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def problems_command(as_json: bool) -> None:
    """List the named problems, their feature groups and options."""
    from tscobs.problems.registry import (
        make_problem,
        problem_names,
        problem_options,
        spec,
    )

    rows: list[dict[str, Any]] = []
    for name in problem_names():
        about = spec(name)
        problem = make_problem(name)
        rows.append(
            {
                "name": name,
                "description": about.description,
                "groups": list(problem.space.groups),
                "options": problem_options(name),
                "n_policies": about.n_policies,
                "n_rollouts": about.n_rollouts,
            }
        )
    if as_json:
        print_json({"problems": rows})
        return
    import textwrap

    click.echo(
        text_table(
            ["problem", "groups", "policies x rollouts", "description"],
            [
                [
                    r["name"],
                    "+".join(r["groups"]),
                    f"{r['n_policies']} x {r['n_rollouts']}",
                    r["description"],
                ]
                for r in rows
            ],
        )
    )
    click.echo(
        "\nyour own network: a folder holding one .net.xml and .rou.xml files (as\n"
        "`tscobs networks generate` writes) is a problem like a RESCO map, named\n"
        "after the folder, with a map's options (end_time default 3600)."
    )
    click.echo("\noptions (-o KEY=VALUE), with their defaults:")
    shared: dict[str, list[str]] = {}
    for r in rows:
        text = " ".join(f"{k}={v}" for k, v in r["options"].items())
        shared.setdefault(text, []).append(r["name"])
    for text, names in shared.items():
        who = names[0] if len(names) == 1 else f"{names[0]} ... {names[-1]}"
        click.echo(
            textwrap.fill(
                text,
                width=88,
                initial_indent=f"  {who}: ",
                subsequent_indent=" " * 6,
            )
        )
    click.echo(
        "\nstandardize=N: random policies see every input as clip((x - mean) / std, "
        "-5, 5),\n  by the statistics of N uniform-random pilot episodes (0: raw); "
        "balance=true: then\n  every group carries the same input variance. "
        "See docs/features.md."
    )


@click.command("evaluate")
@click.argument("problem_name", metavar="PROBLEM")
@config_option
@click.option("--mask", "-m", required=True, help="The mask, e.g. x+y, 110, all.")
@budget_options
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write every rollout's return (policy, rollout, return) as CSV.",
)
# A click callback: one parameter per option.
def evaluate_command(  # noqa: PLR0913
    problem_name: str,
    mask: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Evaluate one mask: random-policy returns and their right tail.

    Example: tscobs evaluate gridworld --mask x+y --policies 1000 --rollouts 10 --seed 0
    """
    from tscobs.engine.evaluation import Budget, Runtime, check_budget, evaluate

    problem, n_policies, n_rollouts = setup_problem(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    m = problem.space.mask(mask)
    check_budget(n_policies, n_rollouts, tail, seed)
    check_output(csv_path)
    check_distinct(run, problem.name, csv=csv_path)
    with (
        runtime(run, problem.name) as (runner, db),
        progress_reporter(n_policies * n_rollouts, quiet) as progress,
    ):
        ev = evaluate(
            problem,
            m,
            Budget(n_policies, n_rollouts, seed, tail, batch_size),
            runtime=Runtime(runner, db, progress, run.get("cut")),
        )
    if csv_path:
        write_csv(returns_frame(ev), csv_path)
    summary = ev.summary()
    if as_json:
        print_json(
            {
                "command": "evaluate",
                "problem": problem.name,
                **summary,
                "p_value": None,
                "rows": [{**summary, "p_value": None}],
            }
        )
        return
    click.echo(budget_header(problem, n_policies, n_rollouts, seed, tail))
    click.echo(
        text_table(
            ["mask", "bits", "tail mean", "tail size", "mean", "best"],
            [
                [
                    str(ev.mask),
                    ev.mask.bitstring,
                    fmt_number(ev.tail_mean),
                    str(summary["tail_size"]),
                    fmt_number(summary["mean"]),
                    fmt_number(summary["best"]),
                ]
            ],
        )
    )


@click.command("compare")
@click.argument("problem_name", metavar="PROBLEM")
@config_option
@click.argument("masks", nargs=-1, required=True)
@budget_options
@test_option
@alpha_option("Significance level: rows with p < alpha are marked significant.")
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Write the right-tail histograms (Fig. 3 style) to a PNG/PDF/SVG.",
)
@click.option(
    "--csv", "csv_path", type=click.Path(dir_okay=False), help="Write the table as CSV."
)
# A click callback: one parameter per option.
def compare_command(  # noqa: PLR0913
    problem_name: str,
    masks: tuple[str, ...],
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    alpha: float,
    plot_path: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Compare masks on the same policies and seeds; test the first against each other.

    The p-value of each row is that of "the first mask's tail is greater than this
    mask's" under --test. Example: tscobs compare gridworld x+y x y none x+y+t
    """
    from tscobs.engine.evaluation import Budget, check_budget

    problem, n_policies, n_rollouts = setup_problem(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    parsed = [problem.space.mask(m) for m in masks]
    if len(parsed) < 2:
        raise InvalidMaskError("compare needs at least two masks, e.g. x+y x")
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    check_output(csv_path)
    check_distinct(run, problem.name, csv=csv_path, plot=plot_path)
    check_budget(n_policies, n_rollouts, tail, seed, test)
    plan = RolloutPlan(problem, Budget(n_policies, n_rollouts, seed, tail, batch_size))
    result = _compare(plan, parsed, test, run, quiet)
    frame = mark_significant(result.to_frame(), [r.p_value for r in result.rows], alpha)
    write_tails(
        [r.evaluation for r in result.rows],
        frame,
        plot_path,
        csv_path,
        f"{problem.name}: right tails ({tail:.0%} of {n_policies} "
        f"policies, {n_rollouts} rollouts, seed {seed})",
    )
    if as_json:
        print_json(_compare_json(plan, result, frame, (test, alpha)))
        return
    _print_comparison(plan, result, test, alpha)
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _compare(
    plan: RolloutPlan, masks: list[Mask], test: str, run: dict[str, Any], quiet: bool
) -> Comparison:
    """The masks' comparison on the same policies and seeds, with progress."""
    from tscobs.engine.evaluation import Runtime, TailTest, compare

    with plan_runtime(plan, len(set(masks)), run, quiet) as (runner, db, progress):
        return compare(
            plan.problem,
            masks,
            plan.budget,
            runtime=Runtime(runner, db, progress, run.get("cut")),
            tail_test=TailTest(test),
        )


def _compare_json(
    plan: RolloutPlan, result: Comparison, frame: pd.DataFrame, level: tuple[str, float]
) -> dict[str, Any]:
    test, alpha = level
    return {
        "command": "compare",
        "problem": plan.problem.name,
        "reference": str(result.reference),
        "test": test,
        "alternative": result.alternative,
        "alpha": alpha,
        **plan.as_json(),
        "rows": frame.astype(object).where(frame.notna(), None).to_dict("records"),
    }


def _print_comparison(
    plan: RolloutPlan, result: Comparison, test: str, alpha: float
) -> None:
    click.echo(
        plan.header()
        + f"; {test} test, H1: {result.reference} has the greater tail"
        + f" (* p < {alpha:g})"
    )
    click.echo(
        text_table(
            ["mask", "bits", "tail mean", "diff vs first", "95% CI", "p-value", "sig"],
            [
                [
                    str(r.mask),
                    r.mask.bitstring,
                    fmt_number(r.tail_mean),
                    "-" if r.test is None else fmt_number(r.test.difference),
                    "-"
                    if r.test is None
                    else f"[{fmt_number(r.test.ci_low)}, {fmt_number(r.test.ci_high)}]",
                    fmt_number(r.p_value, 4),
                    "*" if r.p_value is not None and r.p_value < alpha else "",
                ]
                for r in result.rows
            ],
        )
    )


@click.command("power")
@click.argument("problem_name", metavar="PROBLEM")
@config_option
@click.argument("masks", nargs=2)
@budget_options
@alpha_option("The paired test's level (one-sided).")
@click.option(
    "--power",
    "target",
    type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True),
    callback=not_nan,
    default=0.8,
    show_default=True,
    help="The power wanted.",
)
@click.option(
    "--effect",
    "effects",
    type=click.FloatRange(min=0.0, min_open=True),
    callback=not_nan,
    multiple=True,
    help="A tail-mean difference to size for, in return units (repeatable) "
    "[default: the observed one, and 1 %, 2 % and 5 % of the first mask's tail].",
)
# A click callback: one parameter per option.
def power_command(  # noqa: PLR0913
    problem_name: str,
    masks: tuple[str, str],
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    alpha: float,
    target: float,
    effects: tuple[float, ...],
    **run: Any,
) -> None:
    """Size a budget: policies the paired test needs, from a pilot of two masks.

    Evaluates the two masks on the same policies (from the store where they are
    there: --executor stored never computes), measures the spread of the paired
    differences and the masks' correlation, and prints the policies needed for each
    effect at --power. Example: tscobs power ingolstadt7 11111 11011 --config
    configs/resco_ingolstadt7_softmax50.yaml --db runs/ingolstadt7_softmax50.sqlite
    --executor stored
    """
    from tscobs.engine.evaluation import Budget, check_budget
    from tscobs.stats.power import measure

    problem, n_policies, n_rollouts = setup_problem(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    parsed = [problem.space.mask(m) for m in masks]
    if parsed[0] == parsed[1]:
        # A mask against itself: every paired difference is 0, and the power to
        # detect any effect came out 1.00 from a standard deviation of 0.
        raise SettingsError(
            f"{masks[0]} and {masks[1]} are one mask ({parsed[0].bitstring}): there "
            "is no difference to detect; give two different masks"
        )
    check_budget(n_policies, n_rollouts, tail, seed, "paired")
    plan = RolloutPlan(problem, Budget(n_policies, n_rollouts, seed, tail, batch_size))
    first, second = _pilot_means(plan, parsed, run, quiet)
    pilot = measure(first.policy_means, second.policy_means, tail)
    scale = abs(first.tail_mean)
    sizes = list(effects) or [
        *([abs(pilot.difference)] if pilot.difference != 0 else []),
        *(f * scale for f in (0.01, 0.02, 0.05) if scale > 0),
    ]
    rows = [_power_row(plan, pilot, effect, scale, (alpha, target)) for effect in sizes]
    report = {
        "command": "power",
        "problem": problem.name,
        "masks": [mask_json(m) for m in parsed],
        **plan.as_json(),
        "alpha": alpha,
        "power": target,
        "difference": pilot.difference,
        "sd": pilot.sd,
        "rho": pilot.rho,
        "spearman": pilot.spearman,
        "rows": rows,
    }
    if as_json:
        print_json(report)
        return
    _print_power(plan, parsed, report)


def _pilot_means(
    plan: RolloutPlan, masks: list[Mask], run: dict[str, Any], quiet: bool
) -> tuple[Evaluation, Evaluation]:
    """The two masks' evaluations on the same policies (every policy's return)."""
    from tscobs.engine.evaluation import Runtime, evaluate_many

    with plan_runtime(plan, len(set(masks)), run, quiet) as (runner, db, progress):
        done = evaluate_many(
            plan.problem,
            dict.fromkeys(masks, plan.budget.n_policies),
            plan.budget,
            # No cutting: the pilot's correlation reads every policy's return.
            runtime=Runtime(runner, db, progress, cut=False),
        )
    return done[masks[0]], done[masks[1]]


def _power_row(
    plan: RolloutPlan,
    pilot: Any,
    effect: float,
    scale: float,
    level: tuple[float, float],
) -> dict[str, Any]:
    """One effect's row: the power now and the policies needed, at (alpha, power)."""
    from tscobs.stats.power import paired_power, policies_needed

    alpha, target = level
    try:
        needed: int | None = policies_needed(
            effect, pilot.sd, plan.budget.tail, alpha, target
        )
    except TscobsError:
        needed = None
    return {
        "effect": effect,
        "relative": effect / scale if scale else None,
        "power_now": paired_power(
            plan.budget.n_policies, effect, pilot.sd, plan.budget.tail, alpha
        ),
        "policies_needed": needed,
    }


def _print_power(plan: RolloutPlan, masks: list[Mask], report: dict[str, Any]) -> None:
    a, b = masks
    click.echo(
        plan.header()
        + f"; paired test, alpha {report['alpha']:g} (one-sided), "
        + f"power {report['power']:g}"
    )
    click.echo(
        f"pilot: {a} [{a.bitstring}] - {b} [{b.bitstring}]: tail-mean difference "
        f"{fmt_number(report['difference'])}; paired sd {fmt_number(report['sd'])}; "
        f"correlation {fmt_number(report['rho'], 3)} (Spearman of the means "
        f"{fmt_number(report['spearman'], 3)})"
    )
    click.echo(
        text_table(
            [
                "effect",
                "of tail",
                f"power at {plan.budget.n_policies}",
                "policies needed",
            ],
            [
                [
                    fmt_number(r["effect"]),
                    "-" if r["relative"] is None else f"{r['relative']:.1%}",
                    f"{r['power_now']:.2f}",
                    "> 10,000,000"
                    if r["policies_needed"] is None
                    else f"{r['policies_needed']:,}",
                ]
                for r in report["rows"]
            ],
        )
    )
