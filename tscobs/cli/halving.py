"""``tscobs search --scorer train|oneshot``: the learner-aware searches.

``train`` is successive halving of short training runs (:mod:`tscobs.train.halving`);
``oneshot`` one mask-conditioned training that scores every mask
(:mod:`tscobs.train.oneshot`). ``search`` (in :mod:`tscobs.cli.search`) hands over to
:func:`train_search` or :func:`oneshot_search`. Their defaults are the settings
docs/validity.md validates for each problem (:data:`TRAIN_DEFAULTS`,
:data:`ONESHOT_DEFAULTS`).
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    check_output,
    load_sensor_costs,
    not_nan,
    progress_reporter,
    refuse_to_overwrite,
    setup_problem,
)
from tscobs.cli.format import TRUTH_SEEDS, cost_json, print_json, runs_text
from tscobs.cli.learner import HalvingSearch, LearnerSearch, OneshotSearch
from tscobs.cli.robust_objective import SEARCH_FAILURE_OPTIONS, finalist_choice
from tscobs.cli.scorers import TAIL_OPTIONS, scorer_json, scorer_line
from tscobs.cli.scorers import kind_of as _kind
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    pass


def _count(flag: str, default: int, text: str, *name: str) -> Any:
    kind: dict[str, Any] = {"type": click.IntRange(min=1), "show_default": True}
    return click.option(flag, *name, default=default, help=text, **kind)


def _maybe(flag: str, text: str, *name: str) -> Any:
    return click.option(flag, *name, type=click.IntRange(min=1), help=text)


METRIC_CHOICES = ("return", "waiting_time", "delay", "trip_time", "queue")
"""--metric's choices: those of :data:`tscobs.train.summary.HIGHER_IS_BETTER` (kept
here so that the command line imports no pandas; a test checks they agree)."""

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


_TRAIN_OPTIONS = [
    click.option(
        "--scorer",
        type=click.Choice(["tail", "train", "oneshot", "prior"]),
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
    import os
    from pathlib import Path

    from tscobs.cli.common import gather_problem_options
    from tscobs.cli.robust_objective import robust_problem
    from tscobs.train import make_settings  # without torch: one line, exit 2
    from tscobs.train.settings import Execution, Halving, Learner, ProblemRecord

    problem, _, _ = setup_problem(
        search.problem_name,
        search.options,
        None,
        None,
        search.variant,
        search.controlled,
    )
    from tscobs.train import halving

    kind = _kind(problem)
    failing = robust_problem(search.robust, search, kind)
    search = search.for_kind(TRAIN_DEFAULTS.get((kind, search.algo), {}))
    metric = search.metric_for(kind)
    masks = [problem.space.mask(m) for m in search.masks]
    budget = search.budget
    plan = halving.schedule(len(masks) or 2 ** len(problem.space), *budget)
    sensor_costs = _pareto_setup(search, problem)
    root = Path(search.run_dir or f"results/halving/{problem.name}")
    refuse_to_overwrite(
        search.outputs.flags(),
        {"--costs": search.outputs.costs},
        {"the run directory (--run-dir)": root},
    )
    seeds = search.seeds
    import torch

    torch.set_num_threads(1)
    serial = search.executor == "serial"
    workers = 1 if serial else search.workers or os.cpu_count() or 1
    cost = halving.halving_cost(plan[0][1], len(seeds), *budget)
    with progress_reporter(cost, search.quiet, "episode") as progress:
        bar = progress.bar  # type: ignore[attr-defined]

        def on_rung(index: int, n_masks: int, episodes: int) -> None:
            line = f"rung {index + 1}/{len(plan)}: {n_masks} masks to {episodes} "
            bar.set_postfix_str(line)
            if not search.quiet:
                bar.write(line + f"episodes x {len(seeds)} seeds", file=sys.stderr)

        design = Halving(
            Learner(search.algo, make_settings(search.algo)),
            min_episodes=budget[0],
            max_episodes=budget[1],
            eta=budget[2],
            seeds=seeds,
            metric=metric,
            last=search.last,
            record=ProblemRecord(
                search.problem_name,
                gather_problem_options(
                    search.options, search.variant, search.controlled
                ),
            ),
            execution=Execution(
                "ray" if search.executor == "ray" else "process",
                workers,
                search.address,
            ),
        )
        result = halving.successive_halving(
            problem, masks, design, root, progress, on_rung
        )
    if search.outputs.csv:
        halving.write_csv(result, search.outputs.csv)
    choice = None
    front = None
    if sensor_costs is not None:
        choice = finalist_choice(search, result, failing, sensor_costs)
        _write_pareto(search, metric, choice, result.best)
        front = choice["pareto"]
        if search.objective not in ("cheapest", "robust"):
            choice = None
    extra = {"objective": choice} if choice is not None else {}
    # The greedy episodes under failures are spent too (in training runs' episodes).
    spent = result.episodes + (choice or {}).get("episodes_under_failures", 0)
    summary = {
        "command": "search",
        "problem": problem.name,
        "scorer_choice": scorer_json(search.choice, problem),
        **result.to_dict(),
        "cost": cost_json(spent / budget[1], plan[0][1], budget[1]),
        **extra,
    }
    record_search(root, {**summary, "pareto": front})
    if search.as_json:
        print_json(summary)
    else:
        click.echo(scorer_line(search.choice, problem))
        click.echo(f"{problem.name}: " + halving.report(result, choice))
        if failing is not None and choice is not None:
            from tscobs.cli.robust_objective import robust_line

            click.echo(robust_line(choice))
        cost = summary["cost"]
        click.echo(
            f"cost: {runs_text(cost['training_runs'])} ({cost['share']:.3f} of "
            f"training every mask on {TRUTH_SEEDS} seeds)"
        )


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


def _pareto_setup(search: LearnerSearch, problem: Any) -> Any:
    """The sensor costs, where the objective or a Pareto output needs them."""
    from tscobs.plots import check_plot_path

    out = search.outputs
    for path in (out.csv, out.pareto_csv):
        check_output(path)
    if out.pareto_plot:
        check_plot_path(out.pareto_plot)
    wanted = search.objective in ("cheapest", "robust") or out.pareto_csv
    if not (wanted or out.pareto_plot or out.costs):
        return None
    sensor_costs = load_sensor_costs(out.costs)
    sensor_costs.check(problem.space)
    return sensor_costs


def _write_pareto(
    search: LearnerSearch, metric: str, choice: dict[str, Any], best: Any
) -> None:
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
        plot_pareto(rows, out.pareto_plot, ylabel=metric, marked=marked)


def _shared_front(
    result: Any, costs: Any, episodes: int, metric: str
) -> list[dict[str, Any]]:
    """The Pareto rows of one training: every mask scored by the same network."""
    from tscobs.train.choice import pareto_stages
    from tscobs.train.summary import HIGHER_IS_BETTER

    points = {m: (float(costs.cost(m)), v) for m, v in result.values.items()}
    return pareto_stages(
        [("one training", episodes, points)], higher_is_better=HIGHER_IS_BETTER[metric]
    )


def _closing(runner: Any) -> Any:
    import contextlib

    return contextlib.closing(runner)


def oneshot_search(search: OneshotSearch) -> None:
    """The search by one mask-conditioned training (tscobs.train.oneshot)."""
    from pathlib import Path

    from tscobs.cli.common import gather_problem_options
    from tscobs.cli.robust_objective import (
        robust_choice,
        robust_line,
        robust_problem,
        robust_scores,
    )
    from tscobs.train import make_settings  # without torch: one line, exit 2

    options, variant, controlled = search.options, search.variant, search.controlled
    problem, _, _ = setup_problem(
        search.problem_name, options, None, None, variant, controlled
    )
    from tscobs.train.oneshot import oneshot
    from tscobs.train.settings import (
        Execution,
        Halving,
        Learner,
        Oneshot,
        ProblemRecord,
    )
    from tscobs.validity.runs import HIGHER_IS_BETTER, trainable

    kind = _kind(problem)
    failing = robust_problem(search.robust, search, kind)
    halves = bool(search.finalists and search.finalists > 1)
    # Robust with finalists: their trained agents are scored, not the shared network.
    shared_failing = None if halves else failing
    search = search.for_kind(ONESHOT_DEFAULTS.get((kind, search.algo), {}))
    episodes, k = int(search.shared_episodes or 0), int(search.eval_episodes or 0)
    metric = search.metric_for(kind)
    if metric != "return" and kind != "traffic":
        raise SettingsError(f"--metric {metric} is for traffic problems; use return")
    masks = [problem.space.mask(m) for m in search.masks] or trainable(problem)
    record = ProblemRecord(
        search.problem_name, gather_problem_options(options, variant, controlled)
    )
    sensor_costs = _pareto_setup(search, problem)
    root = Path(search.run_dir or f"results/oneshot/{problem.name}-{search.algo}")
    refuse_to_overwrite(
        search.outputs.flags(),
        {"--costs": search.outputs.costs},
        {"the run directory (--run-dir)": root},
    )
    import torch

    torch.set_num_threads(1)
    full = TRAIN_DEFAULTS.get((kind, search.algo), {}).get("max", 200)
    from tscobs.executors import make_executor

    # The masks' evaluations run as tasks of the executor asked for (one per mask).
    runner = make_executor(
        search.executor, workers=search.workers, address=search.address
    )
    with (
        _closing(runner),
        progress_reporter(
            episodes + k * len(masks) * (2 if shared_failing is not None else 1),
            search.quiet,
            "episode",
        ) as progress,
    ):
        bar = progress.bar  # type: ignore[attr-defined]

        def on_phase(phase: str) -> None:
            line = (
                f"training one learner for every mask, {episodes} episodes"
                if phase == "train"
                else f"scoring {len(masks)} masks, {k} greedy episodes each"
            )
            bar.set_postfix_str(phase)
            if not search.quiet:
                bar.write(line, file=sys.stderr)

        study = Oneshot(
            Learner(search.algo, make_settings(search.algo)),
            episodes=episodes,
            eval_episodes=k,
            seed=search.seed,
            metric=metric,
            higher_is_better=HIGHER_IS_BETTER[metric],
            record=record,
            execution=Execution(runner),
        )
        result = oneshot(problem, masks, study, root, progress, on_phase)
        under = robust_scores(
            search, shared_failing, masks, root, (episodes, k, metric), runner
        )
    summary = result.to_dict(full_episodes=full)
    if under is not None:  # the evaluations under failures are spent too
        summary["episodes_spent"] += k * len(masks)
    if halves:
        from tscobs.train.halving import successive_halving, validated_schedule

        low, eta = validated_schedule(problem, search.algo, full)
        seeds = TRAIN_DEFAULTS.get((kind, search.algo), {}).get("seeds", 1)
        finalists = Halving(
            Learner(search.algo, make_settings(search.algo)),
            min_episodes=low,
            max_episodes=full,
            eta=eta,
            seeds=range(search.seed, search.seed + seeds),
            metric=metric,
            record=record,
        )
        halved = successive_halving(
            problem, result.ranked()[: search.finalists], finalists, root / "finalists"
        )
        summary["finalists"] = {
            **halved.to_dict(),
            "run_dir": str(halved.root),
        }
        if sensor_costs is not None:
            summary["objective"] = finalist_choice(
                search, halved, failing, sensor_costs
            )
            # Every mask as the shared network scored it, then the finalists' rungs.
            summary["objective"]["pareto"] = [
                *_shared_front(result, sensor_costs, episodes, metric),
                *summary["objective"]["pareto"],
            ]
            summary["episodes_spent"] += summary["objective"].get(
                "episodes_under_failures", 0
            )
        summary["best"], summary["best_bits"] = str(halved.best), halved.best.bitstring
        summary["episodes_spent"] += halved.episodes
        summary["cost_share"] = summary["episodes_spent"] / summary["episodes_full"]
    # One unit everywhere: training runs (one mask, one seed, `full` episodes), and
    # their share of a truth, every mask on two seeds (docs/validity.md's ratios).
    summary["cost"] = cost_json(
        summary["episodes_spent"] / full, len(result.values), full
    )
    summary["cost_share"] = summary["cost"]["share"]
    if under is not None and search.robust is not None:
        summary["objective"] = robust_choice(
            under, sensor_costs, search.margin, search.robust, "the shared network"
        )
    if sensor_costs is not None and "objective" not in summary:
        from tscobs.train.choice import cheapest_adequate

        summary["objective"] = {
            **cheapest_adequate(
                result.per_episode,
                result.best,
                sensor_costs,
                margin=search.margin,
                higher_is_better=HIGHER_IS_BETTER[metric],
            ),
            "pareto": _shared_front(result, sensor_costs, episodes, metric),
        }
    if sensor_costs is not None:
        _write_pareto(search, metric, summary["objective"], summary["best"])
        summary["pareto"] = summary["objective"]["pareto"]
        if search.objective not in ("cheapest", "robust"):
            summary.pop("objective")
    summary["scorer_choice"] = scorer_json(search.choice, problem)
    if search.outputs.csv:
        import pandas as pd

        from tscobs.cli.common import write_csv

        write_csv(
            pd.DataFrame(
                [
                    {k: v for k, v in m.items() if k != "per_episode"}
                    for m in summary["masks"]
                ]
            ),
            search.outputs.csv,
        )
    summary = {"command": "search", "problem": problem.name, **summary}
    record_search(root, summary)
    if search.as_json:
        print_json(summary)
        return
    from tscobs.cli.format import text_table

    click.echo(scorer_line(search.choice, problem))
    click.echo(
        f"{problem.name}: one {search.algo} learner trained {episodes} episodes "
        f"with a random mask each, then every mask scored by {k} greedy episodes"
    )
    click.echo(
        text_table(
            ["rank", "mask", "bits", metric],
            [
                [str(i + 1), m["mask"], m["bits"], f"{m[metric]:.4g}"]
                for i, m in enumerate(summary["masks"])
            ],
        )
    )
    if "finalists" in summary:
        click.echo(
            f"halving among the {search.finalists} best: "
            + ", ".join(
                f"{m['mask']} {m['value']:.4g}"
                for m in summary["finalists"]["rungs"][-1]["masks"]
            )
        )
    if "objective" in summary:
        cheap = summary["objective"]["cheapest"]
        if failing is not None:
            click.echo(robust_line(summary["objective"]))
        click.echo(
            f"cheapest mask: {cheap['mask']} [{cheap['bits']}] cost {cheap['cost']:g}, "
            f"{metric} {cheap['value']:.4g}, difference {cheap['diff']:+.4g} "
            f"[{cheap['diff_low']:+.4g}, {cheap['diff_high']:+.4g}]; rule: "
            f"{summary['objective']['rule']}"
        )
    click.echo(
        f"best mask: {summary['best']} [{summary['best_bits']}]; episodes: "
        f"{summary['episodes_spent']:,}, {runs_text(summary['cost']['training_runs'])} "
        f"({summary['cost_share']:.3f} of training every mask to {full} on "
        f"{TRUTH_SEEDS} seeds)"
    )
