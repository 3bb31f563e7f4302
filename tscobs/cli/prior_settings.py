"""The settings of ``search --scorer prior``, read and checked once.

:class:`PriorSearch`: every refusal of the command line is raised while it is
built (the options the prior has no use for, the robust objective's flags, then the
problem against the atlas: its groups, its own map; the sensor costs and the
outputs), so before the prior ranks anything or a confirmation trains.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tscobs.cli.problem_args import ProblemArgs
from tscobs.cli.robust_objective import RobustSettings, robust_settings
from tscobs.cli.scorers import ScorerChoice
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    from tscobs.validity.atlas import Atlas

__all__ = [
    "CHEAPEST_MARGIN",
    "Objective",
    "PriorSearch",
    "atlas_map_of",
    "check_groups",
    "leave_out",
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
    """Everything ``search --scorer prior`` was asked for, checked once.

    The problem, the atlas, the problem under failures and the sensor costs are
    built from the other fields, so they take no part in comparing two settings.

    Attributes:
        args: the problem as the command line named it.
        problem: the problem built from ``args``.
        algo: the learner whose needs the atlas ranks by.
        atlas_file: --atlas (None: the shipped atlas).
        atlas: the atlas loaded.
        candidates: the bit strings of --masks (None: every mask).
        left_out: the atlas studies of the problem's own map.
        confirm: --confirm K (None: no confirmation).
        seed: the confirmation's seed.
        root: the confirmation's run directory (None: no confirmation).
        objective: best, cheapest or robust.
        margin: a share of the best (0.05 = 5 %).
        costs: --costs.
        sensor_costs: the sensor costs, where the objective or --costs needs them.
        csv: --csv.
        as_json, quiet: what is printed.
        executor, workers, address: where the confirmation trains.
        choice: which scorer runs, and why.
        robust: what --objective robust scores under (None: another objective).
        failing: the problem under ``robust``'s sensor failures (None: no robust).
    """

    args: ProblemArgs
    problem: Any = field(compare=False, repr=False)
    algo: str
    atlas_file: Path | None
    atlas: Atlas = field(compare=False, repr=False)
    candidates: tuple[str, ...] | None
    left_out: tuple[str, ...]
    confirm: int | None
    seed: int
    root: Path | None
    objective: Objective
    margin: float
    costs: Path | None
    sensor_costs: Any = field(compare=False, repr=False)
    csv: Path | None
    as_json: bool
    quiet: bool
    executor: str
    workers: int | None
    address: str | None
    choice: ScorerChoice
    robust: RobustSettings | None
    failing: Any = field(compare=False, repr=False)

    @classmethod
    def from_params(
        cls,
        params: Mapping[str, Any],
        given: Mapping[str, str],
        choice: ScorerChoice,
        problem: Any = None,
    ) -> PriorSearch:
        """From the command's parameters; ``given`` names those on the command line.

        ``problem``: the problem where choosing the scorer built it.

        Raises:
            TscobsError: an option the prior has no use for, a missing learner, a
                problem the atlas cannot judge, or an output that cannot be written:
                one clear line, and nothing written.
        """
        robust, margin = _options_checked(params, given, choice)
        args = ProblemArgs.from_params(params)
        problem = args.build() if problem is None else problem
        grounds = _grounds(params, problem, robust, args, str(choice.algo))
        return cls(
            args=args,
            problem=problem,
            algo=str(choice.algo),
            atlas_file=grounds["atlas_file"],
            atlas=grounds["atlas"],
            candidates=grounds["candidates"],
            left_out=grounds["left_out"],
            confirm=params.get("confirm"),
            seed=int(params["seed"]),
            root=grounds["root"],
            objective=Objective(params["objective"]),
            margin=float(margin),
            costs=grounds["costs"],
            sensor_costs=grounds["sensor_costs"],
            csv=grounds["csv"],
            as_json=bool(params["as_json"]),
            quiet=bool(params["quiet"]),
            executor=params["executor"],
            workers=params.get("workers"),
            address=params.get("address"),
            choice=choice,
            robust=robust,
            failing=grounds["failing"],
        )


def _options_checked(
    params: Mapping[str, Any], given: Mapping[str, str], choice: ScorerChoice
) -> tuple[RobustSettings | None, float]:
    """The robust objective's settings and the margin, the prior's options checked."""
    if choice.algo is None:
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
        raise SettingsError("--run-dir needs --confirm K (the prior trains nothing)")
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
    return robust, margin


def _grounds(
    params: Mapping[str, Any],
    problem: Any,
    robust: RobustSettings | None,
    args: ProblemArgs,
    algo: str,
) -> dict[str, Any]:
    """What the prior reads and writes, checked against the problem."""
    from tscobs.cli.common import (
        check_output,
        load_sensor_costs,
        refuse_to_overwrite,
    )
    from tscobs.cli.robust_objective import robust_problem
    from tscobs.cli.scorers import kind_of
    from tscobs.validity.atlas import load_atlas

    atlas_file = Path(params["atlas"]) if params.get("atlas") else None
    atlas = load_atlas(atlas_file)
    check_groups(problem, atlas)
    failing = robust_problem(robust, args, kind_of(problem))
    space = problem.space
    candidates = tuple(space.mask(m).bitstring for m in params.get("masks") or ())
    costs = Path(params["costs_path"]) if params.get("costs_path") else None
    sensor_costs = None
    if params["objective"] != Objective.BEST.value or costs:
        sensor_costs = load_sensor_costs(str(costs) if costs else None)
        sensor_costs.check(space)
    root = None
    if params.get("confirm") is not None:
        run_dir = params.get("run_dir")
        default = f"results/prior/{problem.name}-{algo}"
        root = Path(run_dir) if run_dir else Path(default)
    csv = Path(params["csv_path"]) if params.get("csv_path") else None
    check_output(str(csv) if csv else None)
    refuse_to_overwrite(
        {"--csv": csv},
        {"--costs": costs, "--atlas": atlas_file},
        {"the run directory (--run-dir)": root} if root is not None else None,
    )
    return {
        "atlas_file": atlas_file,
        "atlas": atlas,
        "failing": failing,
        "candidates": candidates or None,
        "costs": costs,
        "sensor_costs": sensor_costs,
        "root": root,
        "csv": csv,
        "left_out": leave_out(problem, atlas),
    }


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
