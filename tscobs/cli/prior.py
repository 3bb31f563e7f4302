"""``tscobs search --scorer prior``: the first answer, free, then a confirmation.

The prior ranks every mask by what the same learner needed on the maps already trained
(the atlas, :mod:`tscobs.validity.atlas`; the problem's own map left out), with no
SUMO and no training. ``--confirm K`` then trains the prior's top K masks briefly on
the user's network with the frozen design (:data:`tscobs.train.confirm.CONFIRM`) and
keeps the prior's first unless another does better; with ``--objective robust
--failure-rate P`` the K trained agents are then scored under sensor failures
(:mod:`tscobs.cli.robust_objective`). The settings are read and checked once from the
command line into a :class:`~tscobs.cli.prior_settings.PriorSearch`; the rest of the
module takes that object.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.format import TRUTH_SEEDS, cost_json, runs_text
from tscobs.cli.prior_settings import CHEAPEST_MARGIN, Objective, PriorSearch
from tscobs.cli.scorers import ScorerChoice
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    from tscobs.train.confirm import Confirmation
    from tscobs.validity.prior import PriorRanking, PriorRow

__all__ = [
    "CHEAPEST_MARGIN",
    "Objective",
    "PriorSearch",
    "prior_search",
]


def cheapest(
    ranking: PriorRanking, costs: Any, space: Any, margin: float
) -> dict[str, Any]:
    """The cheapest mask whose worst regret over the atlas maps is within ``margin``."""
    adequate = [r for r in ranking.rows if r.worst <= margin]
    if not adequate:
        return {
            "margin": margin,
            "found": False,
            "note": f"no mask was within {margin:.0%} of the best on every atlas map; "
            "the prior's best is the answer",
        }
    row = min(adequate, key=lambda r: (costs.cost(space.mask(r.bits)), r.worst, r.bits))
    return {
        "margin": margin,
        "found": True,
        "mask": row.mask,
        "bits": row.bits,
        "cost": costs.cost(space.mask(row.bits)),
        "worst": row.worst,
        "prior_best_cost": costs.cost(space.mask(ranking.best.bits)),
    }


def _row_json(row: PriorRow, rank: int) -> dict[str, Any]:
    return {
        "rank": rank,
        "mask": row.mask,
        "bits": row.bits,
        "groups": row.groups,
        "score": row.score,
        "behind": dict(row.behind),
        "worst": row.worst,
        "median": row.median,
    }


def ranking_json(ranking: PriorRanking) -> dict[str, Any]:
    """The ranking, its maps and its own leave-one-map-out record."""
    return {
        "rule": ranking.rule.value,
        "studies": list(ranking.studies),
        "left_out": list(ranking.left_out),
        "ranking": [_row_json(r, i + 1) for i, r in enumerate(ranking.rows)],
        "held_out": [
            {"study": h.study, "chosen": h.chosen, "behind": h.behind}
            for h in ranking.held_out
        ],
    }


def _about(choice: ScorerChoice, problem: Any, confirm: int | None) -> dict[str, Any]:
    from tscobs.cli.scorers import scorer_json
    from tscobs.train.confirm import CONFIRM

    key = "prior" if confirm is None else "prior-confirm"
    about = scorer_json(choice.as_scorer(key), problem)
    about["scorer"] = "prior"
    about["confirm"] = confirm
    if confirm is not None and confirm != CONFIRM.k:
        about["trust"] = {
            "validated": False,
            "note": f"the replay measured --confirm {CONFIRM.k} only "
            "(docs/validity.md)",
        }
    return about


def _trust_line(choice: ScorerChoice, problem: Any, confirm: int | None) -> str:
    from tscobs.cli.scorers import scorer_line
    from tscobs.train.confirm import CONFIRM

    if confirm is not None and confirm != CONFIRM.k:
        return (
            f"scorer: prior ({choice.algo}) with --confirm {confirm}; the replay "
            f"measured --confirm {CONFIRM.k} only (docs/validity.md)"
        )
    if confirm is None:
        return scorer_line(choice.as_scorer("prior"), problem)
    line = scorer_line(choice.as_scorer("prior-confirm"), problem)
    return line.replace(
        f"scorer: prior-confirm ({choice.algo})",
        f"scorer: prior ({choice.algo}) with --confirm {confirm}",
        1,
    )


def _confirm(settings: PriorSearch, ranking: PriorRanking, root: Path) -> Confirmation:
    """Train the prior's top K masks with the frozen design and choose."""
    import dataclasses
    import os

    from tscobs.cli.common import progress_reporter
    from tscobs.train import make_settings  # without torch: one line, exit 2
    from tscobs.train.confirm import CONFIRM, ConfirmRun, confirm
    from tscobs.train.settings import Execution, Learner

    k = int(settings.confirm or CONFIRM.k)
    design = dataclasses.replace(CONFIRM, k=k)
    order = ranking.top(k)
    learner = make_settings(settings.algo)
    import torch

    torch.set_num_threads(1)
    serial = settings.executor == "serial"
    workers = 1 if serial else settings.workers or os.cpu_count() or 1
    with progress_reporter(
        len(order) * design.episodes, settings.quiet, "episode"
    ) as progress:
        if not settings.quiet:
            click.echo(
                f"confirming the prior's top {len(order)} masks: "
                f"{design.episodes} episodes each, seed {settings.seed} "
                f"({runs_text(design.cost(len(order)))})",
                err=True,
            )
        run = ConfirmRun(
            Learner(settings.algo, learner),
            settings.seed,
            design,
            settings.args.record(),
            Execution(
                "ray" if settings.executor == "ray" else "process",
                workers,
                settings.address,
            ),
        )
        return confirm(settings.problem, order, run, root, progress)


def _csv_rows(
    ranking: PriorRanking, confirmation: Confirmation | None
) -> tuple[list[str], list[list[Any]]]:
    studies = list(ranking.studies)
    header = [
        "rank",
        "mask",
        "bits",
        "groups",
        "score",
        *(f"behind {s}" for s in studies),
        "worst",
        "median",
        "confirmation score",
    ]
    scores = dict(confirmation.scores) if confirmation is not None else {}
    rows = [
        [
            i + 1,
            r.mask,
            r.bits,
            r.groups,
            r.score,
            *(r.behind[s] for s in studies),
            r.worst,
            r.median,
            scores.get(r.bits, ""),
        ]
        for i, r in enumerate(ranking.rows)
    ]
    return header, rows


def _write_csv(path: Path, header: list[str], rows: list[list[Any]]) -> None:
    import csv

    from tscobs.outputs import Outputs

    with Outputs() as out, open(out.temp(path), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def _print_text(
    problem: Any,
    ranking: PriorRanking,
    confirmation: Confirmation | None,
    choice: dict[str, Any] | None,
    report: dict[str, Any],
) -> None:
    """The ranking, the confirmation, the best and its cost, the cheapest: as text."""
    for line in _ranking_lines(problem, ranking):
        click.echo(line)
    if confirmation is not None:
        click.echo(_confirmation_line(problem, confirmation))
    cost = report["cost"]
    click.echo(
        f"best: {report['best']}; cost {runs_text(cost['training_runs'])} "
        f"({cost['share']:.3f} of training every mask on {TRUTH_SEEDS} seeds)"
    )
    if choice is not None:
        if choice["found"]:
            click.echo(
                f"cheapest within {choice['margin']:.0%} on every atlas map: "
                f"{choice['mask']} (sensor cost {choice['cost']:g}, worst "
                f"{choice['worst']:.1%})"
            )
        else:
            click.echo(choice["note"])


def _ranking_lines(problem: Any, ranking: PriorRanking) -> list[str]:
    """The prior's maps, its first ten masks and its leave-one-map-out record."""
    from tscobs.cli.format import text_table

    studies = list(ranking.studies)
    out = f"{problem.name}: the prior of {', '.join(studies)}"
    if ranking.left_out:
        out += f" ({', '.join(ranking.left_out)} left out: the problem's own map)"
    lines = [out + f", rule {ranking.rule.value}; behind = that map's best"]
    shown = ranking.rows[:10]
    headers = ["rank", "mask", *(f"behind {s}" for s in studies), "worst", "median"]
    rows = [
        [
            str(i + 1),
            r.mask,
            *(f"{r.behind[s]:.1%}" for s in studies),
            f"{r.worst:.1%}",
            f"{r.median:.1%}",
        ]
        for i, r in enumerate(shown)
    ]
    lines.append(text_table(headers, rows))
    if len(ranking.rows) > len(shown):
        lines.append(f"({len(ranking.rows) - len(shown)} more in --csv or --json)")
    if ranking.held_out:
        held = ", ".join(f"{h.study} {h.behind:.1%}" for h in ranking.held_out)
        lines.append(
            f"this rule's first mask, each atlas map left out in turn: {held} "
            "behind that map's best"
        )
    return lines


def _confirmation_line(problem: Any, confirmation: Confirmation) -> str:
    """The confirmation's scores, and whether it kept the prior's first."""
    space = problem.space
    scores = ", ".join(
        f"{space.mask(b)} {s:.4g}" for b, s in confirmation.scores.items()
    )
    kept = (
        "kept the prior's first"
        if confirmation.chosen == confirmation.order[0]
        else "replaced the prior's first"
    )
    design = confirmation.design
    return (
        f"confirmation ({design.metric} over episodes "
        f"{design.episodes - design.window + 1}-"
        f"{design.episodes}, seed {confirmation.seed}): {scores}; "
        f"{kept}"
    )


def _robust(
    settings: PriorSearch, confirmation: Confirmation | None
) -> dict[str, Any] | None:
    """With --objective robust: the confirmation's agents scored under failures."""
    failing = settings.failing
    if confirmation is None or failing is None or settings.robust is None:
        return None
    from tscobs.cli.robust_objective import confirmation_objective

    return confirmation_objective(
        confirmation, failing, settings.robust, settings, settings.sensor_costs
    )


def prior_search(settings: PriorSearch) -> None:
    """``search --scorer prior``: rank by the atlas; with --confirm K, confirm."""
    from tscobs.validity.prior import rank_masks

    ranking = rank_masks(
        settings.atlas,
        settings.algo,
        leave_out=settings.left_out,
        candidates=list(settings.candidates) if settings.candidates else None,
    )
    if settings.confirm is not None and settings.confirm > len(ranking.rows):
        raise SettingsError(
            f"--confirm {settings.confirm} exceeds the {len(ranking.rows)} candidates"
        )
    choice = None
    if settings.objective is Objective.CHEAPEST:
        space, margin = settings.problem.space, settings.margin
        choice = cheapest(ranking, settings.sensor_costs, space, margin)
    confirmation = None
    if settings.root is not None:
        confirmation = _confirm(settings, ranking, settings.root)
    robust = _robust(settings, confirmation)
    report = _report(settings, ranking, confirmation, choice, robust)
    _write(settings, ranking, confirmation, report)
    if settings.as_json:
        from tscobs.cli.format import print_json

        print_json(report)
        return
    click.echo(_trust_line(settings.choice, settings.problem, settings.confirm))
    _print_text(settings.problem, ranking, confirmation, choice, report)
    if robust is not None and confirmation is not None:
        from tscobs.cli.robust_objective import cheapest_line, robust_line

        click.echo(robust_line(robust))
        click.echo(cheapest_line(robust, confirmation.design.metric))
    sys.stdout.flush()


def _report(
    settings: PriorSearch,
    ranking: PriorRanking,
    confirmation: Confirmation | None,
    choice: dict[str, Any] | None,
    robust: dict[str, Any] | None,
) -> dict[str, Any]:
    """The search's JSON result: the choice, the ranking, the confirmation, the cost.

    ``choice``: the cheapest mask within the margin; ``robust``: the robust choice.
    """
    space = settings.problem.space
    best_bits = confirmation.chosen if confirmation else ranking.best.bits
    runs = confirmation.design.cost(len(confirmation.order)) if confirmation else 0.0
    if robust is not None and confirmation is not None:  # its episodes are spent too
        runs += robust["episodes_under_failures"] / confirmation.design.planned
    report: dict[str, Any] = {
        "command": "search",
        "problem": settings.problem.name,
        "scorer_choice": _about(settings.choice, settings.problem, settings.confirm),
        "best": str(space.mask(best_bits)),
        "best_bits": best_bits,
        "prior": ranking_json(ranking),
        "confirmation": confirmation.to_dict() if confirmation else None,
        "cost": cost_json(runs, len(ranking.rows)),
    }
    if choice is not None or robust is not None:
        report["objective"] = choice or robust
    return report


def _write(
    settings: PriorSearch,
    ranking: PriorRanking,
    confirmation: Confirmation | None,
    report: dict[str, Any],
) -> None:
    """The ranking's CSV, and the search's record in the confirmation's folder."""
    if settings.csv:
        _write_csv(settings.csv, *_csv_rows(ranking, confirmation))
    if settings.root is not None:
        from tscobs.cli.halving import record_search

        record_search(settings.root, report)
