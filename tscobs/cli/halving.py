"""``tscobs search --scorer train|oneshot``: the learner-aware searches.

``train`` is successive halving of short training runs (:mod:`tscobs.train.halving`);
``oneshot`` one mask-conditioned training that scores every mask
(:mod:`tscobs.train.oneshot`). ``search`` (in :mod:`tscobs.cli.search`) hands over to
:func:`_train_search` or :func:`_oneshot_search`. Their defaults are the settings
docs/validity.md validates for each problem (:data:`TRAIN_DEFAULTS`,
:data:`ONESHOT_DEFAULTS`).
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    _check_output,
    _not_nan,
    _progress,
    _refuse_overwrite,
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


def _maybe(flag: str, text: str, *name: str) -> Any:
    return click.option(flag, *name, type=click.IntRange(min=1), help=text)


TRAIN_DEFAULTS: dict[tuple[str, str], dict[str, Any]] = {
    # (problem kind, learner): the halving docs/validity.md validates there.
    ("gridworld", "dqn"): {"min": 25, "max": 200, "eta": 2.0, "seeds": 5},
    ("gridworld", "ppo"): {"min": 125, "max": 1000, "eta": 2.0, "seeds": 5},
    ("paddle", "dqn"): {"min": 33, "max": 300, "eta": 3.0, "seeds": 3},
    ("traffic", "dqn"): {"min": 11, "max": 100, "eta": 3.0, "seeds": 2},
    ("traffic", "ppo"): {"min": 11, "max": 100, "eta": 3.0, "seeds": 2},
}
"""Halving's defaults where a study validated them (else 25, 200, eta 2, 1 seed)."""

ONESHOT_DEFAULTS: dict[tuple[str, str], dict[str, int]] = {
    ("gridworld", "dqn"): {"episodes": 400, "eval": 20},
    ("gridworld", "ppo"): {"episodes": 1000, "eval": 20},
    ("paddle", "dqn"): {"episodes": 600, "eval": 5},
    ("traffic", "dqn"): {"episodes": 200, "eval": 1},
    ("traffic", "ppo"): {"episodes": 200, "eval": 1},
}
"""The one-training scorer's defaults (else 200 episodes, 5 evaluation episodes)."""


def _kind(problem: Any) -> str:
    from tscobs.problems.traffic import TrafficProblem

    if isinstance(problem, TrafficProblem):
        return "traffic"
    return str(problem.name).split("-")[0]


_TRAIN_OPTIONS = [
    click.option(
        "--scorer",
        type=click.Choice(["tail", "train", "oneshot"]),
        default="tail",
        show_default=True,
        help="tail: the climb on random policies' tails; train: successive halving "
        "of short training runs (docs/halving.md); oneshot: one mask-conditioned "
        "training scores every mask.",
    ),
    click.option(
        "--algo", type=click.Choice(["dqn", "ppo"]), help="train, oneshot: learner."
    ),
    click.option(
        "--masks", multiple=True, help="train, oneshot: a candidate [default: all]."
    ),
    _maybe(
        "--min-episodes",
        "train: every mask's episodes in the first rung [default: the validated "
        "one, e.g. 11 on traffic, 25 on gridworld; else 25].",
    ),
    _maybe(
        "--max-episodes",
        "train: the runs' length and the last rung's [default: 100 on traffic, "
        "else the validated one or 200].",
    ),
    click.option(
        "--eta",
        type=click.FloatRange(min=1.0, min_open=True),
        callback=_not_nan,
        help="train: episodes grow, masks shrink by this factor per rung "
        "[default: 3 on traffic and Paddle, else 2].",
    ),
    _maybe(
        "--seeds",
        "train: runs per mask: seeds --seed, --seed+1... [default: 2 on traffic, 5 "
        "on gridworld, 3 on Paddle, else 1].",
        "n_seeds",
    ),
    click.option(
        "--metric",
        type=click.Choice(["return", "waiting_time", "delay"]),
        help="train, oneshot: what ranks masks [default: waiting_time on traffic, "
        "else return; waiting_time and delay: lower wins].",
    ),
    _count("--last", 10, "train: a rung scores the mean of its last N episodes."),
    _maybe(
        "--shared-episodes",
        "oneshot: the shared training's episodes [default: 200 on traffic, 400 on "
        "gridworld DQN].",
    ),
    _maybe(
        "--finalists",
        "oneshot: then successive halving of short runs of the M best-scored masks "
        "(the validated schedule) chooses among them [default: none].",
    ),
    _maybe(
        "--eval-episodes",
        "oneshot: greedy evaluation episodes per mask [default: 1 on traffic, 20 "
        "on gridworld].",
    ),
    click.option(
        "--run-dir",
        type=click.Path(file_okay=False),
        help="train, oneshot: where the runs go [default: results/halving/PROBLEM, "
        "results/oneshot/PROBLEM-ALGO].",
    ),
]
TAIL_ONLY = (
    *("starts", "alpha", "test", "correction", "design", "look_every", "strategy"),
    *("n_policies", "n_rollouts", "tail", "batch_size", "paths_csv", "db"),
    *("no_store",),
)
TRAIN_ONLY = (
    *("algo", "masks", "min_episodes", "max_episodes", "eta", "n_seeds"),
    *("metric", "last", "run_dir", "shared_episodes", "eval_episodes", "finalists"),
)
"""Options of the learner-aware scorers."""
ONLY_FOR = {
    "train": ("min_episodes", "max_episodes", "eta", "n_seeds", "last"),
    "oneshot": ("shared_episodes", "eval_episodes", "finalists"),
}
"""Options of one learner-aware scorer only."""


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

    found = TRAIN_DEFAULTS.get((_kind(problem), opts["algo"]), {})
    for key, name, fallback in (
        ("min_episodes", "min", 25),
        ("max_episodes", "max", 200),
        ("eta", "eta", 2.0),
        ("n_seeds", "seeds", 1),
    ):
        if opts[key] is None:
            opts[key] = found.get(name, fallback)
    if opts["metric"] is None:
        opts["metric"] = "waiting_time" if _kind(problem) == "traffic" else "return"
    masks = [problem.space.mask(m) for m in opts["masks"]]
    budget = (opts["min_episodes"], opts["max_episodes"], opts["eta"])
    plan = halving.schedule(len(masks) or 2 ** len(problem.space), *budget)
    sensor_costs = None
    if opts["objective"] == "cheapest" or opts["costs_path"]:
        sensor_costs = _sensor_costs(opts["costs_path"])
        sensor_costs.check(problem.space)
    _check_output(opts["csv_path"])
    root = Path(opts["run_dir"] or f"results/halving/{problem.name}")
    _refuse_overwrite(
        {"--csv": opts["csv_path"]},
        {"--costs": opts["costs_path"]},
        {"the run directory (--run-dir)": root},
    )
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
            root=root,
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


def _closing(runner: Any) -> Any:
    import contextlib

    return contextlib.closing(runner)


def _oneshot_search(opts: dict[str, Any]) -> None:
    """The search by one mask-conditioned training (tscobs.train.oneshot)."""
    from pathlib import Path

    from tscobs.cli.common import _problem_options
    from tscobs.train import make_settings  # without torch: one line, exit 2

    if opts["algo"] is None:
        raise SettingsError("--scorer oneshot needs --algo (dqn or ppo)")
    if opts["executor"] == "stored":
        raise SettingsError(
            "--scorer oneshot trains, so --executor stored does not apply (use "
            "process or serial)"
        )
    options, variant, controlled = opts["options"], opts["variant"], opts["controlled"]
    problem, _, _ = _setup(
        opts["problem_name"], options, None, None, variant, controlled
    )
    from tscobs.train.oneshot import oneshot
    from tscobs.validity.runs import HIGHER_IS_BETTER, trainable

    kind = _kind(problem)
    found = ONESHOT_DEFAULTS.get((kind, opts["algo"]), {})
    episodes = opts["shared_episodes"] or found.get("episodes", 200)
    k = opts["eval_episodes"] or found.get("eval", 5)
    metric = opts["metric"] or ("waiting_time" if kind == "traffic" else "return")
    if metric != "return" and kind != "traffic":
        raise SettingsError(f"--metric {metric} is for traffic problems; use return")
    masks = [problem.space.mask(m) for m in opts["masks"]] or trainable(problem)
    _check_output(opts["csv_path"])
    root = Path(opts["run_dir"] or f"results/oneshot/{problem.name}-{opts['algo']}")
    _refuse_overwrite(
        {"--csv": opts["csv_path"]}, {}, {"the run directory (--run-dir)": root}
    )
    import torch

    torch.set_num_threads(1)
    full = TRAIN_DEFAULTS.get((kind, opts["algo"]), {}).get("max", 200)
    from tscobs.executors import make_executor

    # The masks' evaluations run as tasks of the executor asked for (one per mask).
    runner = make_executor(
        opts["executor"], workers=opts["workers"], address=opts.get("address")
    )
    with (
        _closing(runner),
        _progress(episodes + k * len(masks), opts["quiet"], "episode") as progress,
    ):
        bar = progress.bar  # type: ignore[attr-defined]

        def on_phase(phase: str) -> None:
            line = (
                f"training one learner for every mask, {episodes} episodes"
                if phase == "train"
                else f"scoring {len(masks)} masks, {k} greedy episodes each"
            )
            bar.set_postfix_str(phase)
            if not opts["quiet"]:
                bar.write(line, file=sys.stderr)

        result = oneshot(
            problem,
            masks,
            opts["algo"],
            root=root,
            episodes=episodes,
            eval_episodes=k,
            seed=opts["seed"],
            metric=metric,
            higher_is_better=HIGHER_IS_BETTER[metric],
            settings=make_settings(opts["algo"]),
            problem_name=opts["problem_name"],
            options=_problem_options(options, variant, controlled),
            progress=progress,
            on_phase=on_phase,
            executor=runner,
        )
    summary = result.to_dict(full_episodes=full)
    if opts["finalists"] and opts["finalists"] > 1:
        from tscobs.train.halving import successive_halving, validated_schedule

        low, eta = validated_schedule(problem, opts["algo"], full)
        seeds = TRAIN_DEFAULTS.get((kind, opts["algo"]), {}).get("seeds", 1)
        halved = successive_halving(
            problem,
            result.ranked()[: opts["finalists"]],
            opts["algo"],
            root=root / "finalists",
            min_episodes=low,
            max_episodes=full,
            eta=eta,
            seeds=range(opts["seed"], opts["seed"] + seeds),
            metric=metric,
            settings=make_settings(opts["algo"]),
            problem_name=opts["problem_name"],
            options=_problem_options(options, variant, controlled),
        )
        summary["finalists"] = {
            **halved.to_dict(),
            "run_dir": str(halved.root),
        }
        summary["best"], summary["best_bits"] = str(halved.best), halved.best.bitstring
        summary["episodes_spent"] += halved.episodes
        summary["cost_share"] = summary["episodes_spent"] / summary["episodes_full"]
    if opts["csv_path"]:
        import pandas as pd

        from tscobs.cli.common import _write_csv

        _write_csv(
            pd.DataFrame(
                [{k: v for k, v in m.items() if k != "per_episode"}
                 for m in summary["masks"]]
            ),
            opts["csv_path"],
        )  # fmt: skip
    if opts["as_json"]:
        _json({"command": "search", "problem": problem.name, **summary})
        return
    from tscobs.cli.format import _table

    click.echo(
        f"{problem.name}: one {opts['algo']} learner trained {episodes} episodes "
        f"with a random mask each, then every mask scored by {k} greedy episodes"
    )
    click.echo(
        _table(
            ["rank", "mask", "bits", metric],
            [
                [str(i + 1), m["mask"], m["bits"], f"{m[metric]:.4g}"]
                for i, m in enumerate(summary["masks"])
            ],
        )
    )
    if "finalists" in summary:
        click.echo(
            f"halving among the {opts['finalists']} best: "
            + ", ".join(
                f"{m['mask']} {m['value']:.4g}"
                for m in summary["finalists"]["rungs"][-1]["masks"]
            )
        )
    click.echo(
        f"best mask: {summary['best']} [{summary['best_bits']}]; episodes: "
        f"{summary['episodes_spent']:,} ({summary['cost_share']:.2f} of training "
        f"every mask to {full})"
    )
