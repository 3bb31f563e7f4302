"""The ``report`` command: one self-contained HTML page of a recorded search."""

from __future__ import annotations

from pathlib import Path

import click

from tscobs.cli.common import check_output, costs_option, load_sensor_costs
from tscobs.errors import RunError, SettingsError, StoreError
from tscobs.outputs import Outputs


@click.command("report")
@click.option(
    "--db",
    type=click.Path(dir_okay=False),
    help="The result store holding a random-policy search (read only; nothing is "
    "simulated).",
)
@click.option(
    "--run-dir",
    "search_dir",
    type=click.Path(file_okay=False),
    help="Instead of --db: the run directory of a learner-aware search (search "
    "--scorer train|oneshot): its rungs or scores, curves, Pareto front and choice.",
)
@click.option(
    "--search",
    "search_id",
    type=click.IntRange(min=1),
    help="The search's id in the store (tscobs export lists them) [default: the "
    "last recorded].",
)
@click.option(
    "--runs",
    "run_dirs",
    multiple=True,
    type=click.Path(file_okay=False),
    help="A training run directory, or a folder of them (those of the search's "
    "problem are taken), to confirm the choice with (repeatable).",
)
@click.option(
    "--validity",
    "validity_dir",
    type=click.Path(file_okay=False),
    help="A validity study folder (runs/validity/STUDY): how its trained masks rank.",
)
@click.option(
    "--robustness",
    "robustness",
    multiple=True,
    type=click.Path(dir_okay=False),
    help="With --run-dir: a file of `tscobs robustness ... --json` to show in its "
    "section Under sensor failures (repeatable).",
)
@costs_option
@click.option(
    "--out",
    "out_path",
    required=True,
    type=click.Path(dir_okay=False),
    help="The HTML file to write (whole or not at all).",
)
# A click callback: one parameter per option.
def report_command(  # noqa: PLR0913
    db: str | None,
    search_dir: str | None,
    search_id: int | None,
    run_dirs: tuple[str, ...],
    validity_dir: str | None,
    robustness: tuple[str, ...],
    costs_path: str | None,
    out_path: str,
) -> None:
    """Write one self-contained HTML page of a search recorded in a store.

    The search is replayed from the store (--executor stored: no rollout is
    computed): its settings, each step's tails, p-values, adjusted p-values and
    intervals, the tail histograms, the chosen mask, the cheapest adequate mask and
    its sensor bill (traffic problems), and the training runs given with --runs.
    With --run-dir instead, the page of a learner-aware search (search --scorer
    train|oneshot) from its run directory.

    Example: tscobs report --db runs/ingolstadt7_softmax50.sqlite --runs runs/train
    --out report.html ; tscobs report --run-dir results/halving/gridworld --out
    halving.html
    """
    if (db is None) == (search_dir is None):
        raise SettingsError(
            "give --db (a random-policy search) or --run-dir (a "
            "learner-aware one), not both"
        )
    check_output(out_path)
    if search_dir is not None:
        return _learner_report(search_dir, out_path, run_dirs, validity_dir, robustness)
    assert db is not None
    if robustness:
        raise SettingsError("--robustness goes with --run-dir (a learner-aware search)")
    if not Path(db).is_file():
        raise StoreError(f"no result store at {db!r}")
    for folder in (*run_dirs, *([validity_dir] if validity_dir else [])):
        if not Path(folder).is_dir():
            raise RunError(f"folder {folder!r} does not exist")
    from tscobs.outputs import refuse_overwrite

    refuse_overwrite(
        {"--out": out_path},
        {"the result store (--db)": db, "--costs": costs_path},
        {
            **{f"--runs folder {i + 1}": d for i, d in enumerate(run_dirs)},
            "--validity": validity_dir,
        },
    )
    from tscobs.report import ReportInputs, build_report

    costs = load_sensor_costs(costs_path) if costs_path else None
    inputs = ReportInputs(run_dirs, validity_dir, costs)
    page = build_report(db, search=search_id, inputs=inputs)
    with Outputs() as out:
        out.temp(out_path).write_text(page, encoding="utf-8")
    click.echo(f"report written to {out_path}")


def _learner_report(
    search_dir: str,
    out_path: str,
    run_dirs: tuple[str, ...],
    validity: str | None,
    robustness: tuple[str, ...],
) -> None:
    from tscobs.outputs import refuse_overwrite
    from tscobs.report.learner import RECORD, build_learner_report, load_robustness

    if run_dirs or validity:
        raise SettingsError("--runs and --validity go with --db")
    if not Path(search_dir).is_dir():
        raise RunError(f"folder {search_dir!r} does not exist")
    for path in robustness:
        load_robustness(path)  # unreadable or not one: one line, before writing
    refuse_overwrite(
        {"--out": out_path},
        {
            "the search's record": str(Path(search_dir) / RECORD),
            **{f"--robustness file {i + 1}": p for i, p in enumerate(robustness)},
        },
        {"the run directory (--run-dir)": search_dir},
    )
    page = build_learner_report(search_dir, robustness)
    with Outputs() as out:
        out.temp(out_path).write_text(page, encoding="utf-8")
    click.echo(f"report written to {out_path}")
