"""``tscobs search --scorer train``, and the options of the learner-aware searches.

``train`` is successive halving of short training runs (:mod:`tscobs.train.halving`);
``oneshot`` one mask-conditioned training that scores every mask
(:mod:`tscobs.cli.oneshot`). ``search`` (in :mod:`tscobs.cli.search`) builds their
settings (:mod:`tscobs.cli.learner`) and hands over to :func:`train_search` or
:func:`tscobs.cli.oneshot.oneshot_search`. Their defaults are the settings
docs/validity.md validates for each problem (:data:`TRAIN_DEFAULTS`,
:data:`ONESHOT_DEFAULTS`).
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import not_nan, progress_reporter
from tscobs.cli.format import TRUTH_SEEDS, cost_json, print_json, runs_text
from tscobs.cli.learner import (
    ONESHOT_DEFAULTS,
    TRAIN_DEFAULTS,
    HalvingSearch,
    LearnerSearch,
)
from tscobs.cli.robust_objective import SEARCH_FAILURE_OPTIONS, finalist_choice
from tscobs.cli.scorers import TAIL_OPTIONS, scorer_json, scorer_line
from tscobs.validity.registry import search_scorers

if TYPE_CHECKING:
    from tscobs.train.halving import HalvingResult

__all__ = [
    "METRIC_CHOICES",
    "ONESHOT_DEFAULTS",
    "ONLY_FOR",
    "TAIL_ONLY",
    "TRAIN_DEFAULTS",
    "TRAIN_ONLY",
    "record_search",
    "train_options",
    "train_search",
    "write_pareto",
]


def _count(flag: str, default: int, text: str, *name: str) -> Any:
    kind: dict[str, Any] = {"type": click.IntRange(min=1), "show_default": True}
    return click.option(flag, *name, default=default, help=text, **kind)


def _maybe(flag: str, text: str, *name: str) -> Any:
    return click.option(flag, *name, type=click.IntRange(min=1), help=text)


METRIC_CHOICES = ("return", "waiting_time", "delay", "trip_time", "queue")
"""--metric's choices: those of :data:`tscobs.train.summary.HIGHER_IS_BETTER` (kept
here so that the command line imports no pandas; a test checks they agree)."""

_TRAIN_OPTIONS = [
    click.option(
        "--scorer",
        type=click.Choice(search_scorers()),
        help="tail: the paper's climb on random policies' tails; train: successive "
        "halving of short training runs (docs/halving.md); oneshot: one "
        "mask-conditioned training scores every mask; prior: ranks masks by what "
        "the same learner needed on the maps already trained, free, in seconds "
        "(traffic; --confirm K then trains its top K briefly) [default: the one "
        "docs/validity.md trusts most for the problem: oneshot with DQN and 3 "
        "finalists on traffic, tail on gridworld, train with DQN on Paddle and "
        "elsewhere].",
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
        callback=not_nan,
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
        type=click.Choice(list(METRIC_CHOICES)),
        help="train, oneshot: what ranks masks [default: waiting_time on traffic, "
        "else return; every traffic metric but return: lower wins].",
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
        "on gridworld]; train, prior --confirm, with --objective robust: per "
        "trained agent under failures [default: 5].",
    ),
    *SEARCH_FAILURE_OPTIONS,
    click.option(
        "--atlas",
        type=click.Path(dir_okay=False),
        help="prior: an atlas written by `tscobs atlas build` [default: the shipped "
        "one, of the maps judged in docs/validity.md].",
    ),
    _maybe(
        "--confirm",
        "prior: then train the prior's top K masks with the frozen design (one "
        "seed, 20 episodes each of a 100-episode schedule) and keep the prior's "
        "first unless another waits less; K=5 is the design the replay measured "
        "(1 training run).",
    ),
    click.option(
        "--run-dir",
        type=click.Path(file_okay=False),
        help="train, oneshot, prior --confirm: where the runs go [default: "
        "results/halving/PROBLEM, results/oneshot/PROBLEM-ALGO, "
        "results/prior/PROBLEM-ALGO].",
    ),
    click.option(
        "--pareto-csv",
        type=click.Path(dir_okay=False),
        help="train, oneshot: write every scored mask's sensor cost and trained "
        "value, marking the Pareto front, as CSV (costs from --costs).",
    ),
    click.option(
        "--pareto-plot",
        type=click.Path(dir_okay=False),
        help="train, oneshot: plot cost against trained value with the Pareto "
        "front (.png, .pdf, .svg).",
    ),
]
TAIL_ONLY = TAIL_OPTIONS
TRAIN_ONLY = (
    *("algo", "masks", "min_episodes", "max_episodes", "eta", "n_seeds"),
    *("metric", "last", "run_dir", "shared_episodes", "eval_episodes", "finalists"),
    *("pareto_csv", "pareto_plot", "atlas", "confirm"),
    *("failure_rate", "failure_minutes"),
)
"""Options of the learner-aware scorers."""
ONLY_FOR = {
    "train": ("min_episodes", "max_episodes", "eta", "n_seeds", "last"),
    "oneshot": ("shared_episodes", "finalists"),
    "prior": ("atlas", "confirm"),
}
"""Options of one learner-aware scorer only (--eval-episodes and the failure flags
are every learner-aware scorer's: :func:`tscobs.cli.robust_objective.robust_settings`
checks them)."""


def train_options(func: Any) -> Any:
    """Add the learner-aware scorers' options to a command."""
    for decorator in reversed(_TRAIN_OPTIONS):
        func = decorator(func)
    return func


def train_search(search: HalvingSearch) -> None:
    """The search by successive halving of training runs (docs/halving.md)."""
    from tscobs.train import halving

    result = _halve(search)
    if search.outputs.csv:
        halving.write_csv(result, search.outputs.csv)
    choice, front = _halving_choice(search, result)
    extra = {"objective": choice} if choice is not None else {}
    # The greedy episodes under failures are spent too (in training runs' episodes).
    spent = result.episodes + (choice or {}).get("episodes_under_failures", 0)
    full = search.max_episodes
    summary = {
        "command": "search",
        "problem": search.problem.name,
        "scorer_choice": scorer_json(search.choice, search.problem),
        **result.to_dict(),
        "cost": cost_json(spent / full, search.plan[0][1], full),
        **extra,
    }
    record_search(search.root, {**summary, "pareto": front})
    if search.as_json:
        print_json(summary)
        return
    click.echo(scorer_line(search.choice, search.problem))
    click.echo(f"{search.problem.name}: " + halving.report(result, choice))
    if search.failing is not None and choice is not None:
        from tscobs.cli.robust_objective import robust_line

        click.echo(robust_line(choice))
    cost = summary["cost"]
    click.echo(
        f"cost: {runs_text(cost['training_runs'])} ({cost['share']:.3f} of "
        f"training every mask on {TRUTH_SEEDS} seeds)"
    )


def _halve(search: HalvingSearch) -> HalvingResult:
    """Successive halving of the candidates' training runs, with its progress."""
    import os

    import torch

    from tscobs.train import halving, make_settings
    from tscobs.train.settings import Execution, Halving, Learner

    torch.set_num_threads(1)
    serial = search.executor == "serial"
    workers = 1 if serial else search.workers or os.cpu_count() or 1
    plan, seeds = search.plan, search.seeds
    cost = halving.halving_cost(plan[0][1], len(seeds), *search.budget)
    with progress_reporter(cost, search.quiet, "episode") as progress:
        bar = progress.bar  # type: ignore[attr-defined]

        def on_rung(index: int, n_masks: int, episodes: int) -> None:
            line = f"rung {index + 1}/{len(plan)}: {n_masks} masks to {episodes} "
            bar.set_postfix_str(line)
            if not search.quiet:
                bar.write(line + f"episodes x {len(seeds)} seeds", file=sys.stderr)

        design = Halving(
            Learner(search.algo, make_settings(search.algo)),
            min_episodes=search.min_episodes,
            max_episodes=search.max_episodes,
            eta=search.eta,
            seeds=seeds,
            metric=search.metric,
            last=search.last,
            record=search.args.record(),
            execution=Execution(
                "ray" if search.executor == "ray" else "process",
                workers,
                search.address,
            ),
        )
        return halving.successive_halving(
            search.problem, list(search.masks), design, search.root, progress, on_rung
        )


def _halving_choice(
    search: HalvingSearch, result: HalvingResult
) -> tuple[dict[str, Any] | None, Any]:
    """The objective's choice among the finalists, and the Pareto rows.

    The choice is None with --objective best, both are None without sensor costs;
    the Pareto outputs are written.
    """
    if search.sensor_costs is None:
        return None, None
    choice = finalist_choice(search, result, search.failing, search.sensor_costs)
    write_pareto(search, choice, result.best)
    front = choice["pareto"]
    if search.objective not in ("cheapest", "robust"):
        return None, front
    return choice, front


def record_search(root: Any, summary: dict[str, Any]) -> None:
    """Write the search's JSON result into its run directory, whole or not at all.

    ``tscobs report --run-dir`` reads it (:mod:`tscobs.report.learner`).
    """
    import json
    from pathlib import Path

    from tscobs.outputs import Outputs
    from tscobs.report.learner import RECORD

    with Outputs() as out:
        out.temp(Path(root) / RECORD).write_text(json.dumps(summary, indent=1))


def write_pareto(search: LearnerSearch, choice: dict[str, Any], best: Any) -> None:
    """Write the Pareto front's CSV and plot, where asked for."""
    rows = choice["pareto"]
    out = search.outputs
    if out.pareto_csv:
        import pandas as pd

        from tscobs.cli.common import write_csv

        write_csv(pd.DataFrame(rows), out.pareto_csv)
    if out.pareto_plot:
        from tscobs.plots import plot_pareto

        marked = {str(best): "chosen"}
        cheap = choice["cheapest"]["mask"]
        if search.objective in ("cheapest", "robust") and cheap != str(best):
            marked[cheap] = "cheapest"
        plot_pareto(rows, out.pareto_plot, ylabel=search.metric, marked=marked)
