"""The settings of ``search --scorer train|oneshot``, read and checked once.

``search`` builds a :class:`HalvingSearch` or a :class:`OneshotSearch` from its
parameters (:class:`tscobs.cli.search_settings.SearchCommand`) and hands that object
down whole; nothing below reads click's parameter dict. Every refusal of the command
line is raised while it is built, before a run is trained or a file written: first
the checks that need no problem (a learner given, an executor that can train, the
robust objective's flags), then those that need it (its kind, the masks, the
metric, the schedule, the outputs and the run directory). The defaults that depend
on the problem's kind are the settings docs/validity.md validates there
(:data:`TRAIN_DEFAULTS`, :data:`ONESHOT_DEFAULTS`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tscobs.cli.common import check_output, load_sensor_costs, refuse_to_overwrite
from tscobs.cli.problem_args import ProblemArgs
from tscobs.cli.robust_objective import RobustSettings, robust_problem, robust_settings
from tscobs.cli.scorers import ScorerChoice, kind_of
from tscobs.errors import SettingsError
from tscobs.kinds import UNSTUDIED, oneshot_defaults, train_defaults

if TYPE_CHECKING:
    from tscobs.features import Mask

__all__ = [
    "ONESHOT_DEFAULTS",
    "TRAIN_DEFAULTS",
    "HalvingSearch",
    "LearnerSearch",
    "OneshotSearch",
    "Outputs",
    "halving_defaults",
    "oneshot_defaults_for",
]

TRAIN_DEFAULTS: dict[tuple[str, str], dict[str, Any]] = train_defaults()
"""(problem kind, learner) -> the halving docs/validity.md validates there (min, max,
eta, seeds), from :mod:`tscobs.kinds`'s files; elsewhere
:data:`tscobs.kinds.UNSTUDIED`'s (25, 200, eta 2, 1 seed)."""

ONESHOT_DEFAULTS: dict[tuple[str, str], dict[str, int]] = oneshot_defaults()
"""(problem kind, learner) -> the one-training scorer's validated episodes and
evaluation episodes; elsewhere :data:`tscobs.kinds.UNSTUDIED`'s (200, 5)."""


def halving_defaults(kind: str, algo: str) -> dict[str, Any]:
    """Halving's defaults for ``algo`` on ``kind`` (:data:`TRAIN_DEFAULTS`)."""
    found = TRAIN_DEFAULTS.get((kind, algo))
    return found if found is not None else UNSTUDIED.halving.budget(algo)


def oneshot_defaults_for(kind: str, algo: str) -> dict[str, int]:
    """The one-training scorer's defaults for ``algo`` on ``kind``."""
    found = ONESHOT_DEFAULTS.get((kind, algo))
    return found if found is not None else UNSTUDIED.oneshot[algo].budget()


@dataclass(frozen=True)
class Outputs:
    """The files a learner-aware search may write, and the costs file it reads."""

    csv: str | None
    pareto_csv: str | None
    pareto_plot: str | None
    costs: str | None

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Outputs:
        """From ``search``'s parameters."""
        return cls(
            params["csv_path"],
            params["pareto_csv"],
            params["pareto_plot"],
            params["costs_path"],
        )

    def flags(self) -> dict[str, str | None]:
        """Output flag -> path, for the overwrite check."""
        return {
            "--csv": self.csv,
            "--pareto-csv": self.pareto_csv,
            "--pareto-plot": self.pareto_plot,
        }


@dataclass(frozen=True)
class LearnerSearch:
    """What both learner-aware searches share, built and checked.

    The problem, the problem under sensor failures and the sensor costs are built
    from the other fields, so they take no part in comparing two settings.

    Attributes:
        args: the problem as the command line named it.
        problem: the problem built from ``args``.
        failing: the problem under ``robust``'s sensor failures (None: no robust).
        kind: the problem's kind (traffic, gridworld, ...), which picks defaults.
        algo: the learner (dqn or ppo).
        masks: the candidates given with --masks (none: the scorer's default).
        metric: what ranks masks (--metric, else waiting time on traffic).
        seed: the first seed.
        root: the run directory.
        objective: best, cheapest or robust.
        margin: --objective cheapest's and robust's slack.
        outputs: the files to write and the costs file.
        sensor_costs: the sensor costs, where the objective or an output needs them.
        executor, workers, address: where the runs train.
        as_json, quiet: what is printed.
        choice: which scorer runs, and why.
        robust: what --objective robust scores under (None: another objective).
    """

    args: ProblemArgs
    problem: Any = field(compare=False, repr=False)
    failing: Any = field(compare=False, repr=False)
    kind: str
    algo: str
    masks: tuple[Mask, ...]
    metric: str
    seed: int
    root: Path
    objective: str
    margin: float
    outputs: Outputs
    sensor_costs: Any = field(compare=False, repr=False)
    executor: str
    workers: int | None
    address: str | None
    as_json: bool
    quiet: bool
    choice: ScorerChoice
    robust: RobustSettings | None


def _learner_fields(
    params: Mapping[str, Any], choice: ScorerChoice, problem: Any, ray: bool
) -> dict[str, Any]:
    """The fields of both searches that need no default of the problem's kind.

    ``problem``: the problem where choosing the scorer built it (else None);
    ``ray``: whether this scorer trains on Ray.
    """
    scorer = choice.scorer
    if choice.algo is None:
        raise SettingsError(f"--scorer {scorer} needs --algo (dqn or ppo)")
    if params["executor"] == "stored":
        raise SettingsError(
            f"--scorer {scorer} trains, so --executor stored does not apply (use "
            + ("process, serial or ray)" if ray else "process or serial)")
        )
    if ray and params.get("address") and params["executor"] != "ray":
        raise SettingsError("--address needs --executor ray")
    robust = robust_settings(params, scorer)
    from tscobs.train import make_settings  # noqa: F401  without torch: one line, exit 2

    args = ProblemArgs.from_params(params)
    problem = args.build() if problem is None else problem
    kind = kind_of(problem)
    return {
        "args": args,
        "problem": problem,
        "failing": robust_problem(robust, args, kind),
        "kind": kind,
        "algo": choice.algo,
        "seed": int(params["seed"]),
        "objective": params["objective"],
        "margin": float(params["margin"]),
        "outputs": Outputs.from_params(params),
        "executor": params["executor"],
        "workers": params.get("workers"),
        "address": params.get("address"),
        "as_json": bool(params["as_json"]),
        "quiet": bool(params["quiet"]),
        "choice": choice,
        "robust": robust,
    }


def _metric(given: str | None, kind: str) -> str:
    """The metric asked for, else the kind's: waiting time on traffic."""
    return given or ("waiting_time" if kind == "traffic" else "return")


def _with_outputs(
    fields: Mapping[str, Any], run_dir: str | None, default_root: str
) -> dict[str, Any]:
    """``fields`` with the run directory and the sensor costs, the outputs checked.

    The sensor costs are loaded where the objective or an output needs them (else
    None); ``default_root``: the run directory where --run-dir is not given.
    """
    from tscobs.plots import check_plot_path

    out: Outputs = fields["outputs"]
    for path in (out.csv, out.pareto_csv):
        check_output(path)
    if out.pareto_plot:
        check_plot_path(out.pareto_plot)
    sensor_costs = None
    wanted = fields["objective"] in ("cheapest", "robust") or out.pareto_csv
    if wanted or out.pareto_plot or out.costs:
        sensor_costs = load_sensor_costs(out.costs)
        sensor_costs.check(fields["problem"].space)
    folder = Path(run_dir or default_root)
    refuse_to_overwrite(
        out.flags(),
        {"--costs": out.costs},
        {"the run directory (--run-dir)": folder},
    )
    return {**fields, "root": folder, "sensor_costs": sensor_costs}


@dataclass(frozen=True)
class HalvingSearch(LearnerSearch):
    """``--scorer train``: successive halving (unset budgets: the validated ones).

    Attributes:
        min_episodes, max_episodes, eta: the schedule (docs/halving.md).
        n_seeds: runs per mask.
        last: a rung scores the mean of its last ``last`` episodes.
        plan: each rung's (episodes, masks).
    """

    min_episodes: int
    max_episodes: int
    eta: float
    n_seeds: int
    last: int
    plan: tuple[tuple[int, int], ...]

    @classmethod
    def from_params(
        cls, params: Mapping[str, Any], choice: ScorerChoice, problem: Any = None
    ) -> HalvingSearch:
        """From ``search``'s parameters, every check made.

        ``problem``: the problem where choosing the scorer built it.

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        fields = _learner_fields(params, choice, problem, ray=True)
        from tscobs.train import halving

        problem, kind = fields["problem"], fields["kind"]
        defaults = halving_defaults(kind, fields["algo"])
        budget = (
            params["min_episodes"] or int(defaults["min"]),
            params["max_episodes"] or int(defaults["max"]),
            params["eta"] or float(defaults["eta"]),
        )
        masks = tuple(problem.space.mask(m) for m in params["masks"] or ())
        plan = halving.schedule(len(masks) or 2 ** len(problem.space), *budget)
        fields = _with_outputs(
            fields, params["run_dir"], f"results/halving/{problem.name}"
        )
        return cls(
            **fields,
            masks=masks,
            metric=_metric(params["metric"], kind),
            min_episodes=budget[0],
            max_episodes=budget[1],
            eta=budget[2],
            n_seeds=params["n_seeds"] or int(defaults["seeds"]),
            last=int(params["last"]),
            plan=tuple(plan),
        )

    @property
    def budget(self) -> tuple[int, int, float]:
        """(minimum episodes, maximum episodes, eta)."""
        return self.min_episodes, self.max_episodes, self.eta

    @property
    def seeds(self) -> list[int]:
        """The seeds of every mask: --seed, --seed + 1, ..."""
        return list(range(self.seed, self.seed + self.n_seeds))


@dataclass(frozen=True)
class OneshotSearch(LearnerSearch):
    """``--scorer oneshot``: one mask-conditioned training scores every mask.

    Attributes:
        shared_episodes: the shared training's episodes.
        eval_episodes: greedy evaluation episodes per mask.
        finalists: then successive halving of the best M (None: no halving).
        full: the episodes of one full training run (the unit of cost).
        finalist_seeds: the seeds of the finalists' halving.
    """

    shared_episodes: int
    eval_episodes: int
    finalists: int | None
    full: int
    finalist_seeds: int

    @classmethod
    def from_params(
        cls, params: Mapping[str, Any], choice: ScorerChoice, problem: Any = None
    ) -> OneshotSearch:
        """From ``search``'s parameters, every check made.

        ``problem``: the problem where choosing the scorer built it.

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        from tscobs.validity.runs import trainable

        fields = _learner_fields(params, choice, problem, ray=False)
        problem, kind = fields["problem"], fields["kind"]
        defaults = oneshot_defaults_for(kind, fields["algo"])
        metric = _metric(params["metric"], kind)
        if metric != "return" and kind != "traffic":
            raise SettingsError(
                f"--metric {metric} is for traffic problems; use return"
            )
        given = [problem.space.mask(m) for m in params["masks"] or ()]
        masks = tuple(given or trainable(problem))
        fields = _with_outputs(
            fields,
            params["run_dir"],
            f"results/oneshot/{problem.name}-{fields['algo']}",
        )
        full = halving_defaults(kind, fields["algo"])
        finalists = params["finalists"]
        return cls(
            **fields,
            masks=masks,
            metric=metric,
            shared_episodes=params["shared_episodes"] or int(defaults["episodes"]),
            eval_episodes=params["eval_episodes"] or int(defaults["eval"]),
            finalists=choice.default_finalists if finalists is None else finalists,
            full=int(full["max"]),
            finalist_seeds=int(full["seeds"]),
        )

    @property
    def halves(self) -> bool:
        """Whether a halving of the finalists chooses among the best scored."""
        return bool(self.finalists and self.finalists > 1)
