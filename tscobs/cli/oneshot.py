"""``tscobs search --scorer oneshot``: one mask-conditioned training scores every mask.

The library is :mod:`tscobs.train.oneshot`; with ``--finalists M`` a successive
halving of short runs of the M best-scored masks (the validated schedule) chooses
among them. ``search`` builds the settings once
(:class:`tscobs.cli.learner.OneshotSearch`); :func:`oneshot_search` trains, chooses,
writes and prints in turn.
"""

from __future__ import annotations

import contextlib
import sys
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import progress_reporter
from tscobs.cli.format import TRUTH_SEEDS, cost_json, print_json, runs_text
from tscobs.cli.halving import record_search, write_pareto
from tscobs.cli.learner import OneshotSearch
from tscobs.cli.robust_objective import finalist_choice
from tscobs.cli.scorers import scorer_json, scorer_line

if TYPE_CHECKING:
    from tscobs.train.failure_choice import UnderFailures
    from tscobs.train.oneshot import OneshotResult

__all__ = ["oneshot_search"]


def oneshot_search(search: OneshotSearch) -> None:
    """The search by one mask-conditioned training (tscobs.train.oneshot)."""
    result, under = _train_shared(search)
    summary = result.to_dict(full_episodes=search.full)
    if under is not None:  # the evaluations under failures are spent too
        summary["episodes_spent"] += search.eval_episodes * len(search.masks)
    if search.halves:
        _halve_finalists(search, result, summary)
    # One unit everywhere: training runs (one mask, one seed, `full` episodes), and
    # their share of a truth, every mask on two seeds (docs/validity.md's ratios).
    summary["cost"] = cost_json(
        summary["episodes_spent"] / search.full, len(result.values), search.full
    )
    summary["cost_share"] = summary["cost"]["share"]
    _objective(search, result, under, summary)
    summary["scorer_choice"] = scorer_json(search.choice, search.problem)
    if search.outputs.csv:
        _write_masks(summary["masks"], search.outputs.csv)
    summary = {"command": "search", "problem": search.problem.name, **summary}
    record_search(search.root, summary)
    if search.as_json:
        print_json(summary)
        return
    _print_text(search, summary)


def _train_shared(search: OneshotSearch) -> tuple[OneshotResult, UnderFailures | None]:
    """Train the shared learner and score every candidate (under failures too).

    With finalists, their trained agents are scored under the failures, not the
    shared network.
    """
    import torch

    from tscobs.cli.robust_objective import robust_scores
    from tscobs.executors import make_executor
    from tscobs.train import make_settings
    from tscobs.train.oneshot import oneshot
    from tscobs.train.settings import Execution, Learner, Oneshot
    from tscobs.validity.runs import HIGHER_IS_BETTER

    torch.set_num_threads(1)
    shared_failing = None if search.halves else search.failing
    episodes, k, masks = search.shared_episodes, search.eval_episodes, search.masks
    # The masks' evaluations run as tasks of the executor asked for (one per mask).
    runner = make_executor(
        search.executor, workers=search.workers, address=search.address
    )
    total = episodes + k * len(masks) * (2 if shared_failing is not None else 1)
    with (
        contextlib.closing(runner),
        progress_reporter(total, search.quiet, "episode") as progress,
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
            metric=search.metric,
            higher_is_better=HIGHER_IS_BETTER[search.metric],
            record=search.args.record(),
            execution=Execution(runner),
        )
        result = oneshot(
            search.problem, list(masks), study, search.root, progress, on_phase
        )
        plan = (episodes, k, search.metric)
        under = robust_scores(
            search, shared_failing, list(masks), search.root, plan, runner
        )
    return result, under


def _halve_finalists(
    search: OneshotSearch, result: OneshotResult, summary: dict[str, Any]
) -> None:
    """Successive halving among the best-scored masks chooses; into ``summary``."""
    from tscobs.train import make_settings
    from tscobs.train.halving import successive_halving, validated_schedule
    from tscobs.train.settings import Halving, Learner

    full = search.full
    low, eta = validated_schedule(search.problem, search.algo, full)
    finalists = Halving(
        Learner(search.algo, make_settings(search.algo)),
        min_episodes=low,
        max_episodes=full,
        eta=eta,
        seeds=range(search.seed, search.seed + search.finalist_seeds),
        metric=search.metric,
        record=search.args.record(),
    )
    halved = successive_halving(
        search.problem,
        result.ranked()[: search.finalists],
        finalists,
        search.root / "finalists",
    )
    summary["finalists"] = {**halved.to_dict(), "run_dir": str(halved.root)}
    costs = search.sensor_costs
    if costs is not None:
        objective = finalist_choice(search, halved, search.failing, costs)
        # Every mask as the shared network scored it, then the finalists' rungs.
        objective["pareto"] = [
            *_shared_front(result, costs, search.shared_episodes, search.metric),
            *objective["pareto"],
        ]
        summary["objective"] = objective
        summary["episodes_spent"] += objective.get("episodes_under_failures", 0)
    summary["best"], summary["best_bits"] = str(halved.best), halved.best.bitstring
    summary["episodes_spent"] += halved.episodes
    summary["cost_share"] = summary["episodes_spent"] / summary["episodes_full"]


def _objective(
    search: OneshotSearch,
    result: OneshotResult,
    under: UnderFailures | None,
    summary: dict[str, Any],
) -> None:
    """The objective's choice and the Pareto rows into ``summary``, their files written.

    Robust: the cheapest mask within the margin under the failures; else, where
    there are sensor costs, the cheapest adequate on the shared network's episodes
    (unless the finalists chose). Kept in the summary with --objective cheapest or
    robust only; the Pareto rows always.
    """
    from tscobs.cli.robust_objective import robust_choice
    from tscobs.train.choice import cheapest_adequate
    from tscobs.validity.runs import HIGHER_IS_BETTER

    costs, metric = search.sensor_costs, search.metric
    if under is not None and search.robust is not None:
        summary["objective"] = robust_choice(
            under, costs, search.margin, search.robust, "the shared network"
        )
    if costs is None:
        return
    if "objective" not in summary:
        summary["objective"] = {
            **cheapest_adequate(
                result.per_episode,
                result.best,
                costs,
                margin=search.margin,
                higher_is_better=HIGHER_IS_BETTER[metric],
            ),
            "pareto": _shared_front(result, costs, search.shared_episodes, metric),
        }
    write_pareto(search, summary["objective"], summary["best"])
    summary["pareto"] = summary["objective"]["pareto"]
    if search.objective not in ("cheapest", "robust"):
        summary.pop("objective")


def _shared_front(
    result: OneshotResult, costs: Any, episodes: int, metric: str
) -> list[dict[str, Any]]:
    """The Pareto rows of one training: every mask scored by the same network."""
    from tscobs.train.choice import pareto_stages
    from tscobs.train.summary import HIGHER_IS_BETTER

    points = {m: (float(costs.cost(m)), v) for m, v in result.values.items()}
    return pareto_stages(
        [("one training", episodes, points)], higher_is_better=HIGHER_IS_BETTER[metric]
    )


def _write_masks(masks: list[dict[str, Any]], path: str) -> None:
    """Every scored mask as a CSV row (its per-episode values left out)."""
    import pandas as pd

    from tscobs.cli.common import write_csv

    rows = [{k: v for k, v in m.items() if k != "per_episode"} for m in masks]
    write_csv(pd.DataFrame(rows), path)


def _print_text(search: OneshotSearch, summary: dict[str, Any]) -> None:
    """The scores, the finalists, the objective's choice and the cost, as text."""
    from tscobs.cli.format import text_table

    metric = search.metric
    click.echo(scorer_line(search.choice, search.problem))
    click.echo(
        f"{search.problem.name}: one {search.algo} learner trained "
        f"{search.shared_episodes} episodes with a random mask each, then every "
        f"mask scored by {search.eval_episodes} greedy episodes"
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
        from tscobs.cli.robust_objective import cheapest_line, robust_line

        if search.failing is not None:
            click.echo(robust_line(summary["objective"]))
        click.echo(cheapest_line(summary["objective"], metric))
    click.echo(
        f"best mask: {summary['best']} [{summary['best_bits']}]; episodes: "
        f"{summary['episodes_spent']:,}, {runs_text(summary['cost']['training_runs'])} "
        f"({summary['cost_share']:.3f} of training every mask to {search.full} on "
        f"{TRUTH_SEEDS} seeds)"
    )
