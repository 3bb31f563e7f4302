"""``tscobs search --scorer train``: the options and the run of successive halving.

The strategy itself is :mod:`tscobs.train.halving`; ``search`` (in
:mod:`tscobs.cli.search`) hands over to :func:`_train_search` when ``--scorer train``
is given.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    _check_output,
    _not_nan,
    _progress,
    _sensor_costs,
    _setup,
)
from tscobs.cli.format import (
    _json,
)
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    pass


def _count(flag: str, default: int, text: str, *name: str) -> Any:
    kind: dict[str, Any] = {"type": click.IntRange(min=1), "show_default": True}
    return click.option(flag, *name, default=default, help=text, **kind)


_TRAIN_OPTIONS = [
    click.option(
        "--scorer",
        type=click.Choice(["tail", "train"]),
        default="tail",
        show_default=True,
        help="tail: the climb on random policies' tails; train: successive halving "
        "of short training runs (docs/halving.md).",
    ),
    click.option("--algo", type=click.Choice(["dqn", "ppo"]), help="train: learner."),
    click.option("--masks", multiple=True, help="train: a candidate [default: all]."),
    _count("--min-episodes", 25, "train: every mask's episodes in the first rung."),
    _count("--max-episodes", 200, "train: the runs' length and the last rung's."),
    click.option(
        "--eta",
        type=click.FloatRange(min=1.0, min_open=True),
        default=2.0,
        callback=_not_nan,
        help="train: episodes grow, masks shrink by this factor per rung.",
        show_default=True,
    ),
    _count("--seeds", 1, "train: runs per mask: seeds --seed, --seed+1...", "n_seeds"),
    click.option(
        "--metric",
        type=click.Choice(["return", "waiting_time", "delay"]),
        default="return",
        show_default=True,
        help="train: what ranks masks (waiting_time, delay: traffic, lower wins).",
    ),
    _count("--last", 10, "train: a rung scores the mean of its last N episodes."),
    click.option(
        "--run-dir",
        type=click.Path(file_okay=False),
        help="train: where the runs go [default: results/halving/PROBLEM].",
    ),
]
TAIL_ONLY = (
    *("starts", "alpha", "test", "correction", "design", "look_every", "strategy"),
    *("n_policies", "n_rollouts", "tail", "batch_size", "paths_csv", "db"),
    *("no_store",),
)
TRAIN_ONLY = (
    *("algo", "masks", "min_episodes", "max_episodes", "eta", "n_seeds"),
    *("metric", "last", "run_dir"),
)


def _train_options(func: Any) -> Any:
    for decorator in reversed(_TRAIN_OPTIONS):
        func = decorator(func)
    return func


def _train_search(opts: dict[str, Any]) -> None:
    """The search by successive halving of training runs (docs/halving.md)."""
    import os
    from pathlib import Path

    from tscobs.cli.common import _problem_options
    from tscobs.train import make_settings  # without torch: one line, exit 2

    if opts["algo"] is None:
        raise SettingsError("--scorer train needs --algo (dqn or ppo)")
    if opts["executor"] == "stored":
        raise SettingsError(
            "--scorer train trains, so --executor stored does not apply (use "
            "process, serial or ray)"
        )
    if opts.get("address") and opts["executor"] != "ray":
        raise SettingsError("--address needs --executor ray")
    options, variant, controlled = opts["options"], opts["variant"], opts["controlled"]
    problem, _, _ = _setup(
        opts["problem_name"], options, None, None, variant, controlled
    )
    from tscobs.train import halving

    masks = [problem.space.mask(m) for m in opts["masks"]]
    budget = (opts["min_episodes"], opts["max_episodes"], opts["eta"])
    plan = halving.schedule(len(masks) or 2 ** len(problem.space), *budget)
    sensor_costs = None
    if opts["objective"] == "cheapest" or opts["costs_path"]:
        sensor_costs = _sensor_costs(opts["costs_path"])
        sensor_costs.check(problem.space)
    _check_output(opts["csv_path"])
    seeds = list(range(opts["seed"], opts["seed"] + opts["n_seeds"]))
    import torch

    torch.set_num_threads(1)
    serial = opts["executor"] == "serial"
    workers = 1 if serial else opts["workers"] or os.cpu_count() or 1
    cost = halving.halving_cost(plan[0][1], len(seeds), *budget)
    with _progress(cost, opts["quiet"], "episode") as progress:
        bar = progress.bar  # type: ignore[attr-defined]

        def on_rung(index: int, n_masks: int, episodes: int) -> None:
            line = f"rung {index + 1}/{len(plan)}: {n_masks} masks to {episodes} "
            bar.set_postfix_str(line)
            if not opts["quiet"]:
                bar.write(line + f"episodes x {len(seeds)} seeds", file=sys.stderr)

        result = halving.successive_halving(
            problem,
            masks,
            opts["algo"],
            root=Path(opts["run_dir"] or f"results/halving/{problem.name}"),
            min_episodes=opts["min_episodes"],
            max_episodes=opts["max_episodes"],
            eta=opts["eta"],
            seeds=seeds,
            metric=opts["metric"],
            last=opts["last"],
            settings=make_settings(opts["algo"]),
            problem_name=opts["problem_name"],
            options=_problem_options(options, variant, controlled),
            workers=workers,
            progress=progress,
            on_rung=on_rung,
            executor="ray" if opts["executor"] == "ray" else "process",
            address=opts.get("address"),
        )
    if opts["csv_path"]:
        halving.write_csv(result, opts["csv_path"])
    choice = None
    if sensor_costs is not None and opts["objective"] == "cheapest":
        choice = halving.cheapest_finalist(result, sensor_costs, opts["margin"])
    if opts["as_json"]:
        extra = {"objective": choice} if choice is not None else {}
        _json(
            {"command": "search", "problem": problem.name, **result.to_dict(), **extra}
        )
    else:
        click.echo(f"{problem.name}: " + halving.report(result, choice))
