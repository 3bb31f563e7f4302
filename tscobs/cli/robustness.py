"""The ``robustness`` command: trained agents' waiting time under sensor failures.

The library is :mod:`tscobs.train.robustness`; this parses, checks every input and
output before any episode, runs it, and prints or writes the table. ``search
--objective robust`` is :mod:`tscobs.cli.robust_objective`.
"""

from __future__ import annotations

from typing import Any

import click

from tscobs.cli.common import check_output, refuse_to_overwrite
from tscobs.cli.format import fmt_number, print_json, text_table
from tscobs.errors import SettingsError

__all__ = ["robustness_command"]


@click.command("robustness")
@click.argument("run_dirs", metavar="RUN_DIR...", nargs=-1, required=True)
@click.option(
    "--failure-rate",
    "rates",
    type=float,
    multiple=True,
    required=True,
    metavar="P",
    help="Sensor failures per hour per detector (repeat for several; 0: none).",
)
@click.option(
    "--failure-minutes",
    type=float,
    default=30.0,
    show_default=True,
    help="The mean outage, minutes.",
)
@click.option(
    "--failure-mode",
    default="zero",
    show_default=True,
    metavar="zero|hold|noise",
    help="What a failed input shows: 0, its last value, or itself plus noise.",
)
@click.option(
    "--failure-noise",
    type=float,
    default=0.0,
    show_default=True,
    help="With --failure-mode noise: the noise's standard deviation (scaled units).",
)
@click.option(
    "--failure-groups",
    default="",
    metavar="G+G",
    help="The groups whose sensors fail, e.g. wait or approach+queue [default: every "
    "group with a sensor].",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=5,
    show_default=True,
    help="Greedy evaluation episodes per training seed, mask and rate.",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Seed of the evaluation episodes (their traffic and failure schedules).",
)
@click.option(
    "--mask",
    "-m",
    "masks",
    multiple=True,
    help="A one-training run's candidate to evaluate (repeat) [default: every "
    "candidate].",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
@click.option("--csv", "csv_path", metavar="PATH", help="Write the table as CSV.")
@click.option(
    "--plot",
    "plot_path",
    metavar="PATH",
    help="Draw waiting time against failure rate (.png, .pdf, .svg).",
)
def robustness_command(
    run_dirs: tuple[str, ...],
    rates: tuple[float, ...],
    failure_minutes: float,
    failure_mode: str,
    failure_noise: float,
    failure_groups: str,
    episodes: int,
    seed: int,
    masks: tuple[str, ...],
    as_json: bool,
    csv_path: str | None,
    plot_path: str | None,
) -> None:
    """Evaluate trained agents (run folders) under sensor failures.

    RUN_DIR is the --run-dir of `tscobs train` or of a one-training search (`search
    --scorer oneshot --run-dir`). Every run, mask and failure rate is evaluated
    greedily on the same episodes (the same traffic, the same failure schedules); a
    mask-conditioned network also with the fallback: a group whose sensor has failed
    is masked out while it is down. The table gives the mean waiting time per
    vehicle and its 95 % interval (over training seeds, else episodes).
    """
    from tscobs.train.robustness import (
        check_runs,
        evaluate_robustness,
        failure_options,
        input_files,
        read_run,
        rows_to_dicts,
    )

    if len(set(rates)) != len(rates):
        raise SettingsError(f"a --failure-rate is given twice in {list(rates)}")
    for rate in rates:  # bad failure options: one line, before anything
        failure_options(
            rate, failure_minutes, failure_mode, failure_noise, failure_groups
        )
    if len(set(run_dirs)) != len(run_dirs):
        raise SettingsError("a RUN_DIR is given twice")
    records = [read_run(d) for d in run_dirs]
    chosen = check_runs(records, masks)
    check_output(csv_path)
    if plot_path is not None:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    files = input_files(records)
    refuse_to_overwrite(
        {"--csv": csv_path, "--plot": plot_path},
        {f"the network or demand file {i + 1}": f for i, f in enumerate(files)},
        {f"run directory {i + 1}": d for i, d in enumerate(run_dirs)},
    )
    rows = evaluate_robustness(
        records,
        sorted(rates),
        minutes=failure_minutes,
        mode=failure_mode,
        noise=failure_noise,
        groups=failure_groups,
        episodes=episodes,
        seed=seed,
        masks=chosen,
    )
    model = {
        "failure_minutes": failure_minutes,
        "failure_mode": failure_mode,
        "failure_noise": failure_noise,
        "failure_groups": failure_groups or "all",
    }
    table = [{**r, **model} for r in rows_to_dicts(rows)]
    _write(table, csv_path, plot_path)
    if as_json:
        print_json(
            {
                "metric": "waiting_time",
                **model,
                "episodes": episodes,
                "seed": seed,
                "rows": table,
            }
        )
        return
    click.echo(
        f"waiting time per vehicle (s) under sensor failures (mean outage "
        f"{failure_minutes:g} min, failed inputs show {failure_mode}, failing "
        f"{failure_groups or 'every group with a sensor'}); {episodes} "
        f"episodes per seed, evaluation seed {seed}"
    )
    click.echo(
        text_table(
            [
                "run",
                "policy",
                "mask",
                "fallback",
                "rate/h",
                "waiting",
                "95% CI",
                "rise",
            ],
            [
                [
                    r["run"],
                    r["policy"],
                    r["mask"],
                    "yes" if r["fallback"] else "no",
                    f"{r['failure_rate']:g}",
                    fmt_number(r["waiting_time"], 2),
                    f"[{fmt_number(r['low'], 2)}, {fmt_number(r['high'], 2)}]",
                    f"{r['rise']:+.1%}" if "rise" in r else "-",
                ]
                for r in table
            ],
        )
    )
    for path in (csv_path, plot_path):
        if path:
            click.echo(f"written: {path}")


def _write(table: list[dict[str, Any]], csv_path: str | None, plot: str | None) -> None:
    """The CSV and the figure: both appear whole, or neither does."""
    if not csv_path and not plot:
        return
    import pandas as pd

    from tscobs.outputs import Outputs

    with Outputs() as out:
        if csv_path:
            frame = pd.DataFrame(
                [{k: v for k, v in r.items() if k != "per_episode"} for r in table]
            )
            frame["seeds"] = frame["seeds"].map(lambda s: " ".join(map(str, s)))
            frame.to_csv(out.temp(csv_path), index=False)
        if plot:
            from tscobs.plots import plot_robustness
            from tscobs.train.robustness import plot_lines

            plot_robustness(plot_lines(table), out.temp(plot))
