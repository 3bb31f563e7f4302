"""The ``robustness`` command: trained agents' waiting time under sensor failures.

The library is :mod:`tscobs.train.robustness`; this parses, checks every input and
output before any episode, runs it, and prints or writes the table. ``search
--objective robust`` is :mod:`tscobs.cli.robust_objective`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import check_output, refuse_to_overwrite
from tscobs.cli.format import fmt_number, print_json, text_table
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    from tscobs.features import Mask
    from tscobs.train.robustness import FailureModel, RobustnessStudy, RunRecord

__all__ = ["RobustnessCommand", "robustness", "robustness_command"]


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
def robustness_command(**params: Any) -> None:
    """Evaluate trained agents (run folders) under sensor failures.

    RUN_DIR is the --run-dir of `tscobs train` or of a one-training search (`search
    --scorer oneshot --run-dir`). Every run, mask and failure rate is evaluated
    greedily on the same episodes (the same traffic, the same failure schedules); a
    mask-conditioned network also with the fallback: a group whose sensor has failed
    is masked out while it is down. The table gives the mean waiting time per
    vehicle and its 95 % interval (over training seeds, else episodes).
    """
    robustness(RobustnessCommand.from_params(params))


@dataclass(frozen=True)
class RobustnessCommand:
    """What ``tscobs robustness`` was asked to do, built and checked once.

    Every refusal of the command line is raised while it is built (:meth:`from_params`),
    before an episode runs or a file is written.

    Attributes:
        records: the runs (:func:`tscobs.train.robustness.read_run`).
        masks: per run folder, the masks to evaluate.
        study: the failure rates, the failure model and the evaluation episodes.
        csv: where the table goes as CSV, if anywhere.
        plot: where its figure goes, if anywhere.
        as_json: print JSON instead of the table.
    """

    records: tuple[RunRecord, ...]
    masks: Mapping[Path, Sequence[Mask]]
    study: RobustnessStudy
    csv: str | None
    plot: str | None
    as_json: bool

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> RobustnessCommand:
        """From the command's parameters, every check made (one line, exit code 2)."""
        from tscobs.train.robustness import (
            FailureModel,
            RobustnessStudy,
            check_runs,
            read_run,
        )

        rates: tuple[float, ...] = params["rates"]
        if len(set(rates)) != len(rates):
            raise SettingsError(f"a --failure-rate is given twice in {list(rates)}")
        failures = FailureModel(
            params["failure_minutes"],
            params["failure_mode"],
            params["failure_noise"],
            params["failure_groups"],
        )
        for rate in rates:  # bad failure options: one line, before anything
            failures.options(rate)
        run_dirs: tuple[str, ...] = params["run_dirs"]
        if len(set(run_dirs)) != len(run_dirs):
            raise SettingsError("a RUN_DIR is given twice")
        records = tuple(read_run(d) for d in run_dirs)
        command = cls(
            records,
            check_runs(records, params["masks"]),
            RobustnessStudy(
                sorted(rates), failures, params["episodes"], params["seed"]
            ),
            params["csv_path"],
            params["plot_path"],
            bool(params["as_json"]),
        )
        _check_outputs(command, run_dirs)
        return command


def _check_outputs(command: RobustnessCommand, run_dirs: Sequence[str]) -> None:
    """Refuse outputs that cannot be written or that would overwrite an input."""
    from tscobs.train.robustness import input_files

    csv_path, plot_path = command.csv, command.plot
    check_output(csv_path)
    if plot_path is not None:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    files = input_files(command.records)
    refuse_to_overwrite(
        {"--csv": csv_path, "--plot": plot_path},
        {f"the network or demand file {i + 1}": f for i, f in enumerate(files)},
        {f"run directory {i + 1}": d for i, d in enumerate(run_dirs)},
    )


def robustness(command: RobustnessCommand) -> None:
    """Evaluate, write the CSV and figure, and print the table or JSON."""
    from tscobs.train.robustness import evaluate_robustness, rows_to_dicts

    rows = evaluate_robustness(command.records, command.study, command.masks)
    model = _model(command.study.failures)
    table = [{**r, **model} for r in rows_to_dicts(rows)]
    _write(table, command.csv, command.plot)
    if command.as_json:
        study = command.study
        print_json(
            {
                "metric": "waiting_time",
                **model,
                "episodes": study.episodes,
                "seed": study.seed,
                "rows": table,
            }
        )
        return
    _print_table(table, command.study)
    for path in (command.csv, command.plot):
        if path:
            click.echo(f"written: {path}")


def _model(failures: FailureModel) -> dict[str, Any]:
    """The failure model as each row and the JSON record it."""
    return {
        "failure_minutes": failures.minutes,
        "failure_mode": failures.mode,
        "failure_noise": failures.noise,
        "failure_groups": failures.groups or "all",
    }


def _print_table(table: list[dict[str, Any]], study: RobustnessStudy) -> None:
    """The heading line and one row per (run, mask, fallback, rate)."""
    failures = study.failures
    click.echo(
        f"waiting time per vehicle (s) under sensor failures (mean outage "
        f"{failures.minutes:g} min, failed inputs show {failures.mode}, failing "
        f"{failures.groups or 'every group with a sensor'}); {study.episodes} "
        f"episodes per seed, evaluation seed {study.seed}"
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
