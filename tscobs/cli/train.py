"""The training commands: ``train`` (DQN or PPO on a mask) and ``curves``.

``curves`` compares finished runs: a summary table (:mod:`tscobs.train.summary`) and
the mean curves with confidence bands.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    check_distinct,
    check_output,
    config_option,
    gather_problem_options,
    not_nan,
    parse_options,
    setup_problem,
)
from tscobs.cli.format import (
    episode_line,
    fmt_number,
    mask_json,
    print_curve_summary,
    print_json,
    text_table,
)
from tscobs.errors import OutputError, RunError, SettingsError
from tscobs.outputs import Outputs

if TYPE_CHECKING:
    from tscobs.features import Mask
    from tscobs.train.settings import TrainStudy

TRAIN_METRICS = (
    "return",
    "delay",
    "waiting_time",
    "trip_time",
    "queue",
    "steps",
    "loss",
)
"""The metrics ``curves`` offers (:data:`tscobs.train.summary.METRICS`)."""


@click.command("train")
@click.argument("problem_name", metavar="PROBLEM")
@config_option
@click.option(
    "--mask", "-m", required=True, help="The observed groups, e.g. phase+wait+queue."
)
@click.option(
    "--algo",
    type=click.Choice(["dqn", "ppo"]),
    default="dqn",
    show_default=True,
    help="dqn: double DQN (RESCO's IDQN); ppo: PPO (RESCO's IPPO).",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=100,
    show_default=True,
    help="Training episodes per seed.",
)
@click.option(
    "--seeds",
    "n_seeds",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Independent runs: seeds --seed, --seed+1, ...",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="The first run's seed.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    help="Seeds trained at once, one process each [default: seeds or cores, "
    "whichever is fewer].",
)
@click.option(
    "--executor",
    type=click.Choice(["serial", "process", "ray"]),
    help="Where the seeds train: here, in local worker processes, or as Ray tasks "
    "(a local cluster, or the one at --address; its workers must see --run-dir) "
    "[default: process with several workers, else serial].",
)
@click.option(
    "--address",
    metavar="HOST:PORT",
    help="The Ray cluster's address (with --executor ray) [default: start a local "
    "one].",
)
@click.option(
    "--run-dir",
    type=click.Path(file_okay=False),
    help="Where logs, checkpoints and models go; running the same command again "
    "resumes it [default: results/train/PROBLEM-BITS-ALGO].",
)
@click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="KEY=VALUE",
    help="An algorithm setting, e.g. --set lr=5e-4 --set hidden=128,128 "
    "(see docs/training.md).",
)
@click.option(
    "--reward",
    type=click.Choice(["wait", "wait_norm"]),
    help="Traffic problems: the reward learned from [default: wait_norm, RESCO's].",
)
@click.option(
    "--variant",
    metavar="NAME",
    help="The problem's variant, e.g. paddle --variant hard (= -o variant=NAME).",
)
@click.option(
    "--controlled",
    metavar="ID,ID,...",
    help="Traffic problems: the signals to control (= -o controlled=...).",
)
@click.option(
    "-o",
    "--option",
    "options",
    multiple=True,
    metavar="KEY=VALUE",
    help="A problem option, e.g. -o end_time=30600 (see `tscobs problems`).",
)
@click.option(
    "--checkpoint-seconds",
    type=click.FloatRange(min=0.0),
    callback=not_nan,
    default=30.0,
    show_default=True,
    help="Least time between checkpoints (one is always written at the end).",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--quiet", "-q", is_flag=True, help="No line per episode.")
def train_command(**params: Any) -> None:
    """Train DQN or PPO agents on a mask (one per intersection on traffic).

    Each seed's per-episode return and metrics go to RUN_DIR/seed-N/log.csv, with the
    resolved settings in RUN_DIR/settings.json; see `tscobs curves` for plots.

    Example: tscobs train ingolstadt7 --mask phase+wait+queue --algo dqn --seeds 5
    """
    train(TrainCommand.from_params(params))


@dataclass(frozen=True)
class TrainCommand:
    """What ``tscobs train`` was asked to do, built and checked once.

    Every refusal of the command line is raised while it is built (:meth:`from_params`),
    before a run directory is made or an episode trained.

    Attributes:
        problem: the problem, built from its name and options.
        mask: the mask trained on.
        study: the learner, episodes, seeds, problem record and execution.
        directory: the run directory.
        as_json: print one JSON object instead of the summary.
        quiet: no line per episode.
    """

    problem: Any
    mask: Mask
    study: TrainStudy
    directory: Path
    as_json: bool
    quiet: bool

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> TrainCommand:
        """From the command's parameters, every check made (one line, exit code 2)."""
        from tscobs.train import make_settings
        from tscobs.train.settings import Execution, Learner, ProblemRecord, TrainStudy

        executor, address = params["executor"], params["address"]
        if address is not None and executor != "ray":
            raise SettingsError("--address needs --executor ray")
        name, options = params["problem_name"], params["options"]
        variant, controlled = params["variant"], params["controlled"]
        problem, _, _ = setup_problem(name, options, None, None, variant, controlled)
        m = problem.space.mask(params["mask"])
        algo, reward = params["algo"], params["reward"]
        settings = make_settings(algo, parse_options(params["sets"], "--set"))
        _check_reward(reward, problem, name)
        directory = Path(
            params["run_dir"] or f"results/train/{problem.name}-{m.bitstring}-{algo}"
        )
        if directory.exists() and not directory.is_dir():
            raise RunError(f"cannot use {str(directory)!r} as a run directory: a file")
        seed, n_seeds = params["seed"], params["n_seeds"]
        n_workers = params["workers"] or min(n_seeds, os.cpu_count() or 1)
        study = TrainStudy(
            Learner(algo, settings, reward),
            params["episodes"],
            list(range(seed, seed + n_seeds)),
            ProblemRecord(name, gather_problem_options(options, variant, controlled)),
            Execution(executor, n_workers, address, params["checkpoint_seconds"]),
        )
        quiet = bool(params["quiet"])
        return cls(problem, m, study, directory, bool(params["as_json"]), quiet)


def _check_reward(reward: str | None, problem: Any, name: str) -> None:
    """Refuse --reward for a problem that is not traffic (its env has its own)."""
    from tscobs.problems.traffic import TrafficProblem

    if reward is not None and not isinstance(problem, TrafficProblem):
        raise SettingsError(
            f"--reward is for traffic problems; {name} has its env's own reward"
        )


def train(command: TrainCommand) -> None:
    """Train every seed (resuming), then print the summary or JSON."""
    import pandas as pd
    import torch

    from tscobs.train import run_seeds
    from tscobs.train.summary import curve_summary

    study, episodes = command.study, command.study.episodes

    def progress(s: int, row: dict[str, Any]) -> None:
        if not command.quiet:
            click.echo(episode_line(s, row, episodes), err=True)

    torch.set_num_threads(1)
    logs = run_seeds(command.problem, command.mask, study, command.directory, progress)
    frame = pd.concat(
        [log.assign(seed=s) for s, log in logs.items()], ignore_index=True
    )
    summary = curve_summary(frame, min(10, episodes))
    _print_train(command, summary)


def _print_train(command: TrainCommand, summary: Any) -> None:
    """The run's summary: one JSON object, or a heading and the summary table."""
    problem, m, study = command.problem, command.mask, command.study
    algo, episodes, seeds = study.learner.algo, study.episodes, list(study.seeds)
    if command.as_json:
        print_json(
            {
                "problem": problem.name,
                "mask": mask_json(m),
                "algo": algo,
                "episodes": episodes,
                "seeds": seeds,
                "run_dir": str(command.directory),
                "summary": summary,
            }
        )
        return
    click.echo(
        f"{problem.name}: {algo} on {m} [{m.bitstring}], {episodes} episodes x "
        f"{len(seeds)} seeds"
    )
    print_curve_summary(summary, min(10, episodes))
    click.echo(f"logs, checkpoints and models in {command.directory}")


@click.command("curves")
@click.argument("run_dirs", nargs=-1, required=True, type=click.Path(file_okay=False))
@click.option(
    "--metric",
    type=click.Choice(list(TRAIN_METRICS)),
    help="The curve to summarise and plot [default: waiting_time where the runs "
    "have it, else return].",
)
@click.option(
    "--label",
    "labels",
    multiple=True,
    help="A name per run directory, in order [default: mask (algo)].",
)
@click.option(
    "--last",
    type=click.IntRange(min=1),
    default=10,
    show_default=True,
    help="Summarise the mean of each seed's last N episodes.",
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Draw mean curves with 95% confidence bands over seeds (.png, .pdf, .svg).",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write every run's episode logs as one CSV (with run and seed columns).",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
# A click callback: one parameter per option.
def curves_command(  # noqa: PLR0913
    run_dirs: tuple[str, ...],
    metric: str | None,
    labels: tuple[str, ...],
    last: int,
    plot_path: str | None,
    csv_path: str | None,
    as_json: bool,
) -> None:
    """Compare training runs: a summary table, and curves with confidence bands.

    Example: tscobs curves runs/train/ingolstadt7-11111-dqn
    runs/train/ingolstadt7-10110-dqn --plot fig5c.png
    """
    import pandas as pd

    from tscobs.plots import plot_curves
    from tscobs.train.summary import METRICS, run_summary

    _check_curves_outputs(run_dirs, labels, plot_path, csv_path)
    frames = _load_runs(run_dirs, labels)
    if metric is None:
        metric = (
            "waiting_time"
            if all("waiting_time" in f for f in frames.values())
            else "return"
        )
    missing = [label for label, f in frames.items() if metric not in f]
    if missing:
        raise RunError(f"run {missing[0]!r} has no {metric!r} in its logs")
    report = {label: run_summary(f, metric, last) for label, f in frames.items()}
    curves = {
        label: f.pivot(index="seed", columns="episode", values=metric).to_numpy(
            dtype=float
        )
        for label, f in frames.items()
    }
    with Outputs() as out:
        if csv_path:
            pd.concat(
                [f.assign(run=label) for label, f in frames.items()], ignore_index=True
            ).to_csv(out.temp(csv_path), index=False)
    if plot_path:
        plot_curves(curves, plot_path, ylabel=METRICS[metric])
    if as_json:
        print_json({"metric": metric, "last": last, "runs": report})
        return
    click.echo(_curves_table(report, metric, last))
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _check_curves_outputs(
    run_dirs: tuple[str, ...],
    labels: tuple[str, ...],
    plot_path: str | None,
    csv_path: str | None,
) -> None:
    """Every refusal of ``curves`` before anything is read or written."""
    from tscobs.plots import check_plot_path

    if labels and len(labels) != len(run_dirs):
        raise SettingsError(
            f"give one --label per run directory ({len(run_dirs)}), got {len(labels)}"
        )
    if plot_path:
        check_plot_path(plot_path)
    check_output(csv_path)
    check_distinct(None, csv=csv_path, plot=plot_path)
    for flag, path in (("--csv", csv_path), ("--plot", plot_path)):
        target = Path(path).resolve() if path else None
        for directory in run_dirs:
            if target is not None and target.is_relative_to(Path(directory).resolve()):
                raise OutputError(
                    f"{flag} {path!r} is inside the run directory {directory!r}: "
                    "write it elsewhere"
                )


def _load_runs(run_dirs: tuple[str, ...], labels: tuple[str, ...]) -> dict[str, Any]:
    """Each run directory's episode logs, by its label (given, or mask (algo))."""
    from tscobs.train.logs import load_logs

    frames: dict[str, Any] = {}
    for i, directory in enumerate(run_dirs):
        frame = load_logs(directory)
        recorded = Path(directory) / "settings.json"
        try:
            info = json.loads(recorded.read_text())
        except (OSError, ValueError, UnicodeDecodeError):
            info = None
        if not isinstance(info, dict):
            raise RunError(
                f"{str(recorded)!r} is missing or is not a tscobs run's settings "
                "file: give run directories that tscobs train made"
            )
        label = labels[i] if labels else f"{info.get('mask')} ({info.get('algo')})"
        if label in frames:
            label = f"{label} [{directory}]"
        frames[label] = frame
    return frames


def _curves_table(report: dict[str, Any], metric: str, last: int) -> str:
    """The summary table: one row per run."""
    rows = [
        [
            label,
            str(r["seeds"]),
            str(r["episodes"]),
            fmt_number(r["first_episode"], 2),
            fmt_number(r["last_mean"], 2),
            f"[{fmt_number(r['ci_low'], 2)}, {fmt_number(r['ci_high'], 2)}]",
            fmt_number(r["best"], 2),
        ]
        for label, r in report.items()
    ]
    return text_table(
        [
            "run",
            "seeds",
            "episodes",
            f"{metric}: episode 1",
            f"last {last}",
            "95% CI over seeds",
            "best episode",
        ],
        rows,
    )
