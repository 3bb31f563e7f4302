"""The settings of ``tscobs search`` and ``tscobs literature``, read and checked once.

``search`` builds a :class:`SearchCommand` from its parameters before anything else
and hands the scorer's settings down whole (:class:`TailSearch`,
:class:`~tscobs.cli.learner.HalvingSearch`, :class:`~tscobs.cli.learner.OneshotSearch`
or :class:`~tscobs.cli.prior_settings.PriorSearch`); ``literature`` builds a
:class:`LiteratureCommand`. Nothing below them reads click's parameters. Every
refusal of the command line (one clear line, exit code 2) is raised while they are
built, so before a store is opened, a run trained or a file written.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    check_distinct,
    check_output,
    load_sensor_costs,
    refuse_to_overwrite,
)
from tscobs.cli.format import RolloutPlan
from tscobs.cli.halving import ONLY_FOR, TAIL_ONLY, TRAIN_ONLY
from tscobs.cli.learner import HalvingSearch, OneshotSearch
from tscobs.cli.prior_settings import PriorSearch
from tscobs.cli.problem_args import ProblemArgs
from tscobs.cli.scorers import ScorerChoice, resolve_scorer
from tscobs.cli.study_settings import Backend
from tscobs.errors import SettingsError, UnknownNameError

if TYPE_CHECKING:
    from tscobs.engine.settings import ClimbRule
    from tscobs.features import Mask

__all__ = [
    "Climb",
    "LiteratureCommand",
    "SearchCommand",
    "TailSearch",
    "given_flags",
]


def given_flags(ctx: click.Context) -> dict[str, str]:
    """The parameters typed on the command line (not defaults, nor a --config file's).

    Name -> the flag that names it (``--start``), in the order of the command's
    options.
    """
    typed = click.core.ParameterSource.COMMANDLINE
    return {
        p.name: p.opts[0]
        for p in ctx.command.params
        if p.name is not None and ctx.get_parameter_source(p.name) == typed
    }


@dataclass(frozen=True)
class Climb:
    """How Hill Climbing moves: where it starts, and how a step decides a move.

    Attributes:
        starts: the start masks (None: one climb from every mask, ``--start every``).
        rule: the test of a move, its level, the correction over a step's
            neighbours, the strategy and the design, with the sequential design's
            batches (``--look-every``) as ``rule.sequential``.
    """

    starts: tuple[Mask, ...] | None
    rule: ClimbRule

    def header(self) -> str:
        """The test, correction, strategy and design, as the output's header says."""
        rule = self.rule
        sequential = rule.sequential
        return (
            f"; {rule.test} test, {rule.correction} correction, alpha "
            f"{rule.alpha:g}, strategy {rule.strategy}, "
            + (
                f"sequential design (looks every {sequential.batch})"
                if rule.design == "sequential" and sequential is not None
                else "fixed design"
            )
        )


@dataclass(frozen=True)
class TailSearch:
    """``--scorer tail``: the paper's Hill Climbing on random policies' tails, checked.

    Attributes:
        args: the problem as the command line named it.
        plan: the problem and the random-policy budget.
        climb: how the climb moves.
        objective: best or cheapest.
        margin: --objective cheapest's slack, in return.
        sensor_costs: the sensor costs (None: neither the objective nor --costs
            needs them); built from --costs, so not compared.
        csv: --csv.
        paths_csv: --paths-csv.
        backend: where the rollouts run and are kept.
        cut: --cut/--no-cut (None: the problem's default).
        as_json, quiet: what is printed.
        choice: which scorer runs, and why.
    """

    args: ProblemArgs
    plan: RolloutPlan = field(compare=False)
    climb: Climb
    objective: str
    margin: float
    sensor_costs: Any = field(compare=False, repr=False)
    csv: str | None
    paths_csv: str | None
    backend: Backend
    cut: bool | None
    as_json: bool
    quiet: bool
    choice: ScorerChoice

    @classmethod
    def from_params(
        cls, params: Mapping[str, Any], given: Mapping[str, str], choice: ScorerChoice
    ) -> TailSearch:
        """From ``search``'s parameters, every check made.

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        from tscobs.engine.evaluation import Budget, check_budget

        args = ProblemArgs.from_params(params)
        problem, n_policies, n_rollouts = args.with_budget(
            params["n_policies"], params["n_rollouts"]
        )
        objective, costs_path = params["objective"], params["costs_path"]
        sensor_costs = None
        if objective == "cheapest" or costs_path:
            sensor_costs = load_sensor_costs(costs_path)
            sensor_costs.check(problem.space)
        starts = _starts(params["starts"], problem)
        backend = Backend.from_params(params)
        csv, paths_csv = params["csv_path"], params["paths_csv"]
        check_output(csv)
        check_output(paths_csv)
        check_distinct(
            backend.run_options(), problem.name, csv=csv, paths_csv=paths_csv
        )
        refuse_to_overwrite(
            {"--csv": csv, "--paths-csv": paths_csv}, {"--costs": costs_path}
        )
        tail, seed, test = params["tail"], params["seed"], params["test"]
        check_budget(n_policies, n_rollouts, tail, seed, test)
        budget = Budget(n_policies, n_rollouts, seed, tail, params["batch_size"])
        plan = RolloutPlan(problem, budget)
        return cls(
            args=args,
            plan=plan,
            climb=_climb(params, given, starts, plan),
            objective=objective,
            margin=float(params["margin"]),
            sensor_costs=sensor_costs,
            csv=csv,
            paths_csv=paths_csv,
            backend=backend,
            cut=params.get("cut"),
            as_json=bool(params["as_json"]),
            quiet=bool(params["quiet"]),
            choice=choice,
        )

    def header(self) -> str:
        """The line that heads the output: the budget, the test and the design."""
        return self.plan.header() + self.climb.header()


def _starts(given: tuple[str, ...], problem: Any) -> tuple[Mask, ...] | None:
    """The start masks of --start (None: ``every``, a climb from each mask)."""
    if any(s.strip().lower() == "every" for s in given):
        if len(given) > 1:
            raise SettingsError("--start every cannot be combined with other starts")
        return None
    return tuple(problem.space.mask(s) for s in given)


def _climb(
    params: Mapping[str, Any],
    given: Mapping[str, str],
    starts: tuple[Mask, ...] | None,
    plan: RolloutPlan,
) -> Climb:
    """How the climb moves, its design checked against the test and the budget."""
    from tscobs.engine.settings import ClimbRule
    from tscobs.stats.sequential import SequentialDesign

    design = params["design"]
    if params["objective"] == "cheapest" and design == "sequential":
        # "Not significantly worse" needs every mask at the full budget: a mask that
        # a race dropped early has too few policies to show that it is worse.
        if "design" in given:
            raise SettingsError(
                "--objective cheapest judges every mask at the full budget: use "
                "--design fixed with it"
            )
        design = "fixed"
    rule = ClimbRule(
        alpha=params["alpha"],
        test=params["test"],
        correction=params["correction"],
        strategy=params["strategy"],
        design=design,
        sequential=SequentialDesign(batch=params["look_every"]),
    )
    rule.race(plan.budget)
    return Climb(starts=starts, rule=rule)


@dataclass(frozen=True)
class SearchCommand:
    """What ``tscobs search`` was asked to do, built and checked once.

    Every refusal of the command line is raised while it is built, before a store
    is opened, a run trained or a file written (:meth:`from_params`).

    Attributes:
        settings: the settings of the scorer that runs, whole.
    """

    settings: TailSearch | HalvingSearch | OneshotSearch | PriorSearch

    @property
    def choice(self) -> ScorerChoice:
        """Which scorer runs, with which learner, and why."""
        return self.settings.choice

    @classmethod
    def from_params(
        cls, params: Mapping[str, Any], given: Mapping[str, str]
    ) -> SearchCommand:
        """From ``search``'s parameters, every check made.

        ``given``: the parameters typed on the command line (:func:`given_flags`).

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        objective = params["objective"]
        if "margin" in given and objective not in ("cheapest", "robust"):
            raise SettingsError(
                "--margin is the slack of --objective cheapest: add --objective "
                "cheapest, or leave --margin out"
            )
        named, problem = params["scorer"], None
        if named is None and params["problem_name"]:
            problem = ProblemArgs.from_params(params).build()
        choice = resolve_scorer(named, problem, given, params["algo"])
        _check_applies(choice.scorer, objective, given)
        if choice.scorer == "train":
            return cls(HalvingSearch.from_params(params, choice, problem))
        if choice.scorer == "oneshot":
            return cls(OneshotSearch.from_params(params, choice, problem))
        if choice.scorer == "prior":
            return cls(PriorSearch.from_params(params, given, choice, problem))
        return cls(TailSearch.from_params(params, given, choice))


def _check_applies(scorer: str, objective: str, given: Mapping[str, str]) -> None:
    """Refuse an objective or an option typed that the scorer has no use for."""
    from tscobs.validity.registry import scorer as registered

    learner = registered(scorer).per_learner
    if objective == "robust" and not learner:
        raise SettingsError(
            "--objective robust scores trained agents under sensor failures: use "
            f"--scorer oneshot, train or prior --confirm K, not --scorer {scorer}"
        )
    others = [n for s, names in ONLY_FOR.items() if s != scorer for n in names]
    for name in (*TAIL_ONLY, *others) if learner else TRAIN_ONLY:
        if name in given:
            needs = next(
                (s for s, names in ONLY_FOR.items() if name in names),
                "train, oneshot or prior",
            )
            raise SettingsError(
                f"{given[name]} "
                + (f"does not apply to --scorer {scorer}" if learner else "needs")
                + ("" if learner else f" --scorer {needs}")
            )


@dataclass(frozen=True)
class LiteratureCommand:
    """What ``tscobs literature`` was asked to do, built and checked once.

    Attributes:
        plan: the map's problem (with the catalogue's groups) and the budget.
        test: the test of each row against the best.
        alpha: rows with p < alpha are marked significant.
        sensor_costs: the sensor costs of --costs (else the defaults).
        n_masks: the catalogue's distinct masks on the map.
        plot: --plot.
        csv: --csv.
        backend: where the rollouts run and are kept.
        cut: --cut/--no-cut (None: the problem's default).
        as_json, quiet: what is printed.
    """

    plan: RolloutPlan
    test: str
    alpha: float
    sensor_costs: Any = field(repr=False)
    n_masks: int
    plot: str | None
    csv: str | None
    backend: Backend
    cut: bool | None
    as_json: bool
    quiet: bool

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> LiteratureCommand:
        """From ``literature``'s parameters, every check made.

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        from tscobs.engine.evaluation import Budget, check_budget
        from tscobs.studies.literature import CATALOGUE

        problem, n_policies, n_rollouts = _literature_problem(params)
        sensor_costs = load_sensor_costs(params["costs_path"])
        sensor_costs.check(problem.space)
        plot, csv = params["plot_path"], params["csv_path"]
        if plot:
            from tscobs.plots import check_plot_path

            check_plot_path(plot)
        check_output(csv)
        backend = Backend.from_params(params)
        inputs = {"--costs": params["costs_path"]}
        check_distinct(backend.run_options(), problem.name, inputs, csv=csv, plot=plot)
        tail, seed, test = params["tail"], params["seed"], params["test"]
        check_budget(n_policies, n_rollouts, tail, seed, test)
        return cls(
            plan=RolloutPlan(
                problem,
                Budget(n_policies, n_rollouts, seed, tail, params["batch_size"]),
            ),
            test=test,
            alpha=params["alpha"],
            sensor_costs=sensor_costs,
            n_masks=len({problem.space.mask(e.spec) for e in CATALOGUE}),
            plot=plot,
            csv=csv,
            backend=backend,
            cut=params.get("cut"),
            as_json=bool(params["as_json"]),
            quiet=bool(params["quiet"]),
        )


def _literature_problem(params: Mapping[str, Any]) -> tuple[Any, int, int]:
    """The map's problem observing the catalogue's groups, and the budget."""
    from tscobs.envs.tsc.network import maps
    from tscobs.problems.traffic import TrafficProblem
    from tscobs.studies.literature import GROUPS

    map_name, options = params["map_name"], tuple(params["options"])
    if map_name not in maps():
        raise UnknownNameError(
            f"tscobs literature needs a traffic map, not {map_name!r}; valid: "
            + ", ".join(maps())
        )
    if any(o.partition("=")[0].strip() == "groups" for o in options):
        raise SettingsError(
            "tscobs literature sets the groups itself (" + "+".join(GROUPS) + ")"
        )
    args = ProblemArgs(
        map_name,
        (*options, "groups=" + "+".join(GROUPS)),
        params["variant"],
        params["controlled"],
    )
    problem, n_policies, n_rollouts = args.with_budget(
        params["n_policies"], params["n_rollouts"]
    )
    assert isinstance(problem, TrafficProblem)
    return problem, n_policies, n_rollouts
