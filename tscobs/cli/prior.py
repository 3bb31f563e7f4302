"""``tscobs search --scorer prior``: the first answer, free, then a confirmation.

The prior ranks every mask by what the same learner needed on the maps already trained
(the atlas, :mod:`tscobs.validity.atlas`; the problem's own map left out), with no
SUMO and no training. ``--confirm K`` then trains the prior's top K masks briefly on
the user's network with the frozen design (:data:`tscobs.train.confirm.CONFIRM`) and
keeps the prior's first unless another does better; with ``--objective robust
--failure-rate P`` the K trained agents are then scored under sensor failures
(:mod:`tscobs.cli.robust_objective`). The settings are read once from the command line
into :class:`PriorSearch`; the rest of the module takes that object.
"""

from __future__ import annotations

import enum
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.format import TRUTH_SEEDS, cost_json, runs_text
from tscobs.cli.robust_objective import RobustSettings, robust_settings
from tscobs.cli.scorers import ScorerChoice
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    from tscobs.train.confirm import Confirmation
    from tscobs.validity.atlas import Atlas
    from tscobs.validity.prior import PriorRanking, PriorRow

__all__ = [
    "CHEAPEST_MARGIN",
    "Objective",
    "PriorSearch",
    "given_on_command_line",
    "prior_search",
]

CHEAPEST_MARGIN = 0.05
"""--objective cheapest's default with the prior: a mask's worst regret over the atlas
maps may be at most 5 % (the margin the trust figures are read against)."""


class Objective(enum.Enum):
    """What --objective asks for: the prior's best, or the cheapest within a margin.

    Cheapest: over the atlas maps; robust: of the confirmation's agents under
    sensor failures.
    """

    BEST = "best"
    CHEAPEST = "cheapest"
    ROBUST = "robust"


@dataclass(frozen=True)
class PriorSearch:
    """Everything ``search --scorer prior`` was asked for, checked once."""

    problem_name: str
    algo: str
    atlas: Path | None
    candidates: tuple[str, ...]
    confirm: int | None
    seed: int
    run_dir: Path | None
    objective: Objective
    margin: float
    costs: Path | None
    csv: Path | None
    as_json: bool
    quiet: bool
    options: tuple[str, ...]
    variant: str | None
    controlled: str | None
    executor: str
    workers: int | None
    address: str | None
    choice: ScorerChoice
    robust: RobustSettings | None

    @classmethod
    def from_params(cls, params: dict[str, Any], given: set[str]) -> PriorSearch:
        """From the command's parameters; ``given`` names those on the command line.

        Raises:
            SettingsError: an option the prior has no use for, or a missing learner.
        """
        if params["algo"] is None:
            raise SettingsError(
                "--scorer prior needs --algo (dqn or ppo): the atlas holds what "
                "each learner needed"
            )
        for name, flag in (
            ("metric", "--metric"),
            ("pareto_csv", "--pareto-csv"),
            ("pareto_plot", "--pareto-plot"),
        ):
            if name in given:
                raise SettingsError(
                    f"{flag} does not apply to --scorer prior (it ranks by the "
                    "atlas's waiting time)"
                )
        confirm = params.get("confirm")
        if confirm is None and "run_dir" in given:
            raise SettingsError(
                "--run-dir needs --confirm K (the prior trains nothing)"
            )
        if confirm is not None and params["executor"] == "stored":
            raise SettingsError(
                "--confirm trains, so --executor stored does not apply (use "
                "process, serial or ray)"
            )
        if params.get("address") and params["executor"] != "ray":
            raise SettingsError("--address needs --executor ray")
        robust = robust_settings(params, "prior")
        margin = params["margin"] if "margin" in given else CHEAPEST_MARGIN
        if margin >= 1:
            raise SettingsError(
                f"--margin with --scorer prior is a share of the best (0.05 = 5 %), "
                f"below 1; got {margin:g}"
            )
        name = params["problem_name"]
        run_dir = params.get("run_dir")
        return cls(
            problem_name=name,
            algo=params["algo"],
            atlas=Path(params["atlas"]) if params.get("atlas") else None,
            candidates=tuple(params.get("masks") or ()),
            confirm=confirm,
            seed=int(params["seed"]),
            run_dir=Path(run_dir) if run_dir else None,
            objective=Objective(params["objective"]),
            margin=float(margin),
            costs=Path(params["costs_path"]) if params.get("costs_path") else None,
            csv=Path(params["csv_path"]) if params.get("csv_path") else None,
            as_json=bool(params["as_json"]),
            quiet=bool(params["quiet"]),
            options=tuple(params["options"]),
            variant=params["variant"],
            controlled=params["controlled"],
            executor=params["executor"],
            workers=params.get("workers"),
            address=params.get("address"),
            choice=ScorerChoice.from_params(params),
            robust=robust,
        )

    def root(self, problem_name: str) -> Path:
        """The confirmation's run directory."""
        return self.run_dir or Path(f"results/prior/{problem_name}-{self.algo}")


def given_on_command_line(ctx: click.Context) -> set[str]:
    """The names of the parameters the user typed (not defaults)."""
    source = click.core.ParameterSource.COMMANDLINE
    return {n for n in ctx.params if ctx.get_parameter_source(n) == source}


def atlas_map_of(problem: Any) -> str | None:
    """The RESCO map a problem runs, as the atlas names it (None for a folder's own)."""
    if getattr(problem, "standardize", False):
        raise SettingsError(
            "the atlas's truths were trained on raw observations: drop "
            "-o standardize=... for --scorer prior"
        )
    found = problem.config().get("map")
    return str(found) if found else None


def check_groups(problem: Any, atlas: Atlas) -> None:
    """Refuse a problem whose feature groups are not the atlas's."""
    groups = tuple(problem.space.groups)
    if groups != tuple(atlas.groups):
        raise SettingsError(
            f"{problem.name} observes the groups {', '.join(groups)}, the atlas "
            f"holds truths for {', '.join(atlas.groups)} only: use --scorer train "
            "or oneshot, or an atlas of such studies (tscobs atlas build)"
        )


def leave_out(problem: Any, atlas: Atlas) -> tuple[str, ...]:
    """The atlas studies of the problem's own map: a prior must not have seen it."""
    found = atlas_map_of(problem)
    return tuple(
        s.name
        for s in atlas.studies
        if s.name == problem.name
        or s.problem == problem.name
        or (found is not None and s.map == found)
    )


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


def _confirm(
    settings: PriorSearch, problem: Any, ranking: PriorRanking, root: Path
) -> Confirmation:
    """Train the prior's top K masks with the frozen design and choose."""
    import dataclasses
    import os

    from tscobs.cli.common import gather_problem_options, progress_reporter
    from tscobs.train import make_settings  # without torch: one line, exit 2
    from tscobs.train.confirm import CONFIRM, ConfirmRun, confirm
    from tscobs.train.settings import Execution, Learner, ProblemRecord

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
            ProblemRecord(
                settings.problem_name,
                gather_problem_options(
                    settings.options, settings.variant, settings.controlled
                ),
            ),
            Execution(
                "ray" if settings.executor == "ray" else "process",
                workers,
                settings.address,
            ),
        )
        return confirm(problem, order, run, root, progress)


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
    best: str,
    cost: dict[str, Any],
) -> None:
    from tscobs.cli.format import text_table

    studies = list(ranking.studies)
    out = f"{problem.name}: the prior of {', '.join(studies)}"
    if ranking.left_out:
        out += f" ({', '.join(ranking.left_out)} left out: the problem's own map)"
    click.echo(out + f", rule {ranking.rule.value}; behind = that map's best")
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
    click.echo(text_table(headers, rows))
    if len(ranking.rows) > len(shown):
        click.echo(f"({len(ranking.rows) - len(shown)} more in --csv or --json)")
    if ranking.held_out:
        held = ", ".join(f"{h.study} {h.behind:.1%}" for h in ranking.held_out)
        click.echo(
            f"this rule's first mask, each atlas map left out in turn: {held} "
            "behind that map's best"
        )
    if confirmation is not None:
        space = problem.space
        scores = ", ".join(
            f"{space.mask(b)} {s:.4g}" for b, s in confirmation.scores.items()
        )
        kept = (
            "kept the prior's first"
            if confirmation.chosen == confirmation.order[0]
            else "replaced the prior's first"
        )
        click.echo(
            f"confirmation ({confirmation.design.metric} over episodes "
            f"{confirmation.design.episodes - confirmation.design.window + 1}-"
            f"{confirmation.design.episodes}, seed {confirmation.seed}): {scores}; "
            f"{kept}"
        )
    click.echo(
        f"best: {best}; cost {runs_text(cost['training_runs'])} "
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


def _robust(
    settings: PriorSearch,
    confirmation: Confirmation | None,
    failing: Any,
    costs: Any,
) -> dict[str, Any] | None:
    """With --objective robust: the confirmation's agents scored under failures."""
    if confirmation is None or failing is None or settings.robust is None:
        return None
    from tscobs.cli.robust_objective import confirmation_objective

    return confirmation_objective(
        confirmation, failing, settings.robust, settings, costs
    )


def prior_search(settings: PriorSearch) -> None:
    """``search --scorer prior``: rank by the atlas; with --confirm K, confirm."""
    from tscobs.cli.common import (
        check_output,
        load_sensor_costs,
        refuse_to_overwrite,
        setup_problem,
    )
    from tscobs.cli.robust_objective import robust_problem
    from tscobs.cli.scorers import kind_of
    from tscobs.validity.atlas import load_atlas
    from tscobs.validity.prior import rank_masks

    problem, _, _ = setup_problem(
        settings.problem_name,
        settings.options,
        None,
        None,
        settings.variant,
        settings.controlled,
    )
    atlas = load_atlas(settings.atlas)
    check_groups(problem, atlas)
    failing = robust_problem(settings.robust, settings, kind_of(problem))
    space = problem.space
    candidates = [space.mask(m).bitstring for m in settings.candidates] or None
    sensor_costs = None
    if settings.objective is not Objective.BEST or settings.costs:
        sensor_costs = load_sensor_costs(
            str(settings.costs) if settings.costs else None
        )
        sensor_costs.check(space)
    root = settings.root(problem.name) if settings.confirm is not None else None
    check_output(str(settings.csv) if settings.csv else None)
    refuse_to_overwrite(
        {"--csv": settings.csv},
        {"--costs": settings.costs, "--atlas": settings.atlas},
        {"the run directory (--run-dir)": root} if root is not None else None,
    )
    ranking = rank_masks(
        atlas, settings.algo, leave_out=leave_out(problem, atlas), candidates=candidates
    )
    if settings.confirm is not None and settings.confirm > len(ranking.rows):
        raise SettingsError(
            f"--confirm {settings.confirm} exceeds the {len(ranking.rows)} candidates"
        )
    choice = (
        cheapest(ranking, sensor_costs, space, settings.margin)
        if settings.objective is Objective.CHEAPEST
        else None
    )
    confirmation = None
    if root is not None:
        confirmation = _confirm(settings, problem, ranking, root)
    best_bits = confirmation.chosen if confirmation else ranking.best.bits
    runs = confirmation.design.cost(len(confirmation.order)) if confirmation else 0.0
    robust = _robust(settings, confirmation, failing, sensor_costs)
    if robust is not None and confirmation is not None:  # its episodes are spent too
        runs += robust["episodes_under_failures"] / confirmation.design.planned
    cost = cost_json(runs, len(ranking.rows))
    report: dict[str, Any] = {
        "command": "search",
        "problem": problem.name,
        "scorer_choice": _about(settings.choice, problem, settings.confirm),
        "best": str(space.mask(best_bits)),
        "best_bits": best_bits,
        "prior": ranking_json(ranking),
        "confirmation": confirmation.to_dict() if confirmation else None,
        "cost": cost,
    }
    if choice is not None or robust is not None:
        report["objective"] = choice or robust
    if settings.csv:
        _write_csv(settings.csv, *_csv_rows(ranking, confirmation))
    if root is not None:
        from tscobs.cli.halving import record_search

        record_search(root, report)
    if settings.as_json:
        from tscobs.cli.format import print_json

        print_json(report)
        return
    click.echo(_trust_line(settings.choice, problem, settings.confirm))
    _print_text(problem, ranking, confirmation, choice, report["best"], cost)
    if robust is not None and confirmation is not None:
        from tscobs.cli.robust_objective import cheapest_line, robust_line

        click.echo(robust_line(robust))
        click.echo(cheapest_line(robust, confirmation.design.metric))
    sys.stdout.flush()
