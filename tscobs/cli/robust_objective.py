"""``search --objective robust --failure-rate P``: a mask chosen to survive failures.

Every learner-aware scorer scores what it trained under ``P`` sensor failures per
hour and detector (mean outage ``--failure-minutes``, failed inputs 0), on the same
evaluation episodes for every agent, and reports the cheapest mask whose metric under
them stays within ``--margin`` of the best, with the intervals of ``--objective
cheapest``:

- ``oneshot``: the shared network scores every candidate; with ``--finalists M``,
  the finalists' halving runs are scored instead (their agents are the trained ones);
- ``train``: the agents of successive halving's last rung, every seed;
- ``prior --confirm K``: the confirmation's K agents (the prior alone trains none, so
  ``--objective robust`` needs ``--confirm``).

The settings are read once from the command line (:func:`robust_settings`, before
any problem is built or file written); the library is
:mod:`tscobs.train.failure_choice`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import click

from tscobs.cli.common import not_nan
from tscobs.errors import SettingsError

if TYPE_CHECKING:
    from tscobs.train.confirm import Confirmation
    from tscobs.train.failure_choice import TrainedRuns, UnderFailures
    from tscobs.train.halving import HalvingResult

__all__ = [
    "EVAL_EPISODES",
    "SEARCH_FAILURE_OPTIONS",
    "RobustSettings",
    "cheapest_line",
    "confirmation_objective",
    "finalist_choice",
    "halving_objective",
    "robust_choice",
    "robust_line",
    "robust_problem",
    "robust_scores",
    "robust_settings",
    "total_episodes",
]

EVAL_EPISODES = 5
"""Greedy episodes per trained agent under failures where the scorer has no own
evaluation (halving's and the confirmation's agents; `tscobs robustness`'s default)."""

SEARCH_FAILURE_OPTIONS = [
    click.option(
        "--failure-rate",
        type=click.FloatRange(min=0.0, min_open=True),
        callback=not_nan,
        help="With --objective robust: sensor failures per hour and detector under "
        "which the trained masks are scored (docs/training.md, issue 42).",
    ),
    click.option(
        "--failure-minutes",
        type=click.FloatRange(min=0.0, min_open=True),
        callback=not_nan,
        help="With --objective robust: the mean outage [default: 30].",
    ),
]
"""``search``'s options of ``--objective robust`` (with ``--eval-episodes``)."""


@dataclass(frozen=True)
class RobustSettings:
    """What ``--objective robust`` scores under, checked once.

    Attributes:
        rate: sensor failures per hour and detector (above 0).
        minutes: the mean outage.
        episodes: greedy evaluation episodes per trained agent of a halving or a
            confirmation (``--eval-episodes``, else :data:`EVAL_EPISODES`; the
            shared network of one training is scored with its own).
    """

    rate: float
    minutes: float
    episodes: int

    def options(self) -> dict[str, str]:
        """The problem options of this failure model (failed inputs show 0)."""
        from tscobs.train.robustness import failure_options

        return failure_options(self.rate, self.minutes, "zero", 0.0)

    def stage(self, who: str) -> str:
        """A Pareto stage's label: who was scored, under which failures."""
        return f"{who}, {self.rate:g} failures per hour"


def robust_settings(params: Mapping[str, Any], scorer: str) -> RobustSettings | None:
    """The robust objective's settings from ``search``'s parameters (None: another).

    Raises:
        SettingsError: a failure flag without ``--objective robust``, robust without
            ``--failure-rate``, or the prior without ``--confirm`` (one line each).
    """
    rate, minutes = params.get("failure_rate"), params.get("failure_minutes")
    episodes = params.get("eval_episodes")
    if params.get("objective") != "robust":
        for flag, value in (("--failure-rate", rate), ("--failure-minutes", minutes)):
            if value is not None:
                raise SettingsError(f"{flag} needs --objective robust")
        if episodes is not None and scorer != "oneshot":  # oneshot: its own scores
            raise SettingsError(
                f"--eval-episodes with --scorer {scorer} is the evaluation under "
                "sensor failures: it needs --objective robust"
            )
        return None
    if scorer == "prior" and params.get("confirm") is None:
        raise SettingsError(
            "--objective robust with --scorer prior needs --confirm K: the prior "
            "alone trains no agent to score under sensor failures"
        )
    if rate is None:
        raise SettingsError("--objective robust needs --failure-rate P (per hour)")
    return RobustSettings(
        rate=float(rate),
        minutes=float(minutes if minutes is not None else 30.0),
        episodes=int(episodes or EVAL_EPISODES),
    )


class _Named(Protocol):
    """A search's problem as the command line gave it (a ``ProblemArgs``)."""

    @property
    def problem_name(self) -> str: ...
    @property
    def options(self) -> tuple[str, ...]: ...
    @property
    def variant(self) -> str | None: ...
    @property
    def controlled(self) -> str | None: ...


class _Runs(Protocol):
    """A learner-aware search (or the prior's confirmation) as these functions read it.

    :class:`~tscobs.cli.learner.LearnerSearch` and
    :class:`~tscobs.cli.prior_settings.PriorSearch` are; a protocol, so that neither
    module is imported here (they import this one).
    """

    @property
    def algo(self) -> str: ...
    @property
    def margin(self) -> float: ...
    @property
    def robust(self) -> RobustSettings | None: ...
    @property
    def seed(self) -> int: ...
    @property
    def executor(self) -> str: ...
    @property
    def workers(self) -> int | None: ...
    @property
    def address(self) -> str | None: ...
    @property
    def quiet(self) -> bool: ...


def robust_problem(robust: RobustSettings | None, search: _Named, kind: str) -> Any:
    """The search's problem with the failure model switched on (None: no robust)."""
    if robust is None:
        return None
    if kind != "traffic":
        raise SettingsError("--objective robust is for traffic problems (sensors)")
    from tscobs.cli.common import gather_problem_options
    from tscobs.problems.registry import make_problem

    given = gather_problem_options(search.options, search.variant, search.controlled)
    return make_problem(search.problem_name, {**given, **robust.options()})


def robust_choice(
    under: UnderFailures, costs: Any, margin: float, robust: RobustSettings, who: str
) -> dict[str, Any]:
    """The cheapest mask within the margin of the best under the failures, and why."""
    k = int(next(iter(under.values.values())).shape[1])
    return {
        **under.choice(costs, margin),
        "failure_rate": robust.rate,
        "failure_minutes": robust.minutes,
        "failure_mode": "zero",
        "eval_episodes": k,
        "evaluated": who,
    }


def robust_scores(
    search: _Runs,
    failing: Any,
    masks: list[Any],
    root: Any,
    plan: tuple[int, int, str],
    runner: Any,
) -> UnderFailures | None:
    """Every candidate scored by the trained shared network under the failures.

    ``plan``: (the shared training's episodes, evaluation episodes, metric).
    """
    if failing is None:
        return None
    import numpy as np

    from tscobs.train import Execution, Learner, Oneshot, make_settings
    from tscobs.train.failure_choice import UnderFailures
    from tscobs.train.robustness import failure_scores

    episodes, k, metric = plan
    assert search.robust is not None
    if not search.quiet:
        click.echo(
            f"scoring {len(masks)} masks under {search.robust.rate:g} sensor failures "
            "per hour",
            err=True,
        )
    study = Oneshot(
        Learner(search.algo, make_settings(search.algo)),
        episodes=episodes,
        eval_episodes=k,
        seed=search.seed,
        metric=metric,
        execution=Execution(runner),
    )
    failed = failure_scores(failing, masks, study, root)
    return UnderFailures(
        {m: np.array([v], dtype=np.float64) for m, v in failed.items()},
        (int(search.seed),),
        metric,
        search.robust.stage("one training"),
        episodes,
    )


def _evaluate(
    failing: Any, runs: TrainedRuns, robust: RobustSettings, search: _Runs, metric: str
) -> dict[Any, Any]:
    """Each run's agent under the failures, on the search's executor."""
    from tscobs.cli.common import progress_reporter
    from tscobs.executors import make_executor
    from tscobs.train.failure_choice import Evaluation, runs_under_failures

    plan = Evaluation(metric, robust.episodes, int(search.seed))
    total = len(runs.masks) * len(runs.seeds) * plan.episodes
    if not search.quiet:
        click.echo(
            f"scoring {len(runs.masks)} masks' trained agents ({len(runs.seeds)} "
            f"seed{'s' if len(runs.seeds) > 1 else ''}) under {robust.rate:g} sensor "
            f"failures per hour, {plan.episodes} greedy episodes each",
            err=True,
        )
    runner = make_executor(
        search.executor, workers=search.workers, address=search.address
    )
    try:
        with progress_reporter(total, search.quiet, "episode") as progress:
            return runs_under_failures(
                failing, runs, plan, executor=runner, progress=progress
            )
    finally:
        runner.close()


def finalist_choice(
    search: _Runs, result: HalvingResult, failing: Any, costs: Any
) -> dict[str, Any]:
    """The cheapest adequate finalist of a halving: without failures, or under them."""
    if failing is None or search.robust is None:
        from tscobs.train.halving import cheapest_finalist

        return cheapest_finalist(result, costs, search.margin)
    return halving_objective(
        result, failing, search.robust, search, costs, search.margin
    )


def halving_objective(
    result: HalvingResult,
    failing: Any,
    robust: RobustSettings,
    search: _Runs,
    costs: Any,
    margin: float,
) -> dict[str, Any]:
    """The robust choice among successive halving's last rung (every seed's agent).

    Its Pareto rows: every rung's front without failures, then the last rung's
    under them. ``episodes_under_failures`` says what the evaluation cost.
    """
    from tscobs.train.failure_choice import TrainedRuns, UnderFailures
    from tscobs.train.halving import pareto
    from tscobs.train.runner import make_settings

    s = result.settings
    last = result.rungs[-1]
    runs = TrainedRuns(
        root=result.root,
        algo=s["algo"],
        episodes=int(s["max_episodes"]),
        trained=last.episodes,
        settings=make_settings(s["algo"], s["learner"]),
        reward=s["reward"],
        masks=tuple(last.scores),
        seeds=tuple(int(x) for x in s["seeds"]),
    )
    values = _evaluate(failing, runs, robust, search, s["metric"])
    stage = robust.stage(f"rung {last.index + 1}")
    under = UnderFailures(values, runs.seeds, s["metric"], stage, last.episodes)
    who = f"the last rung's trained agents ({last.episodes} episodes each)"
    choice = robust_choice(under, costs, margin, robust, who)
    choice["pareto"] = [*pareto(result, costs), *choice["pareto"]]
    choice["episodes_under_failures"] = total_episodes(runs, robust)
    return choice


def confirmation_objective(
    confirmation: Confirmation,
    failing: Any,
    robust: RobustSettings,
    search: _Runs,
    costs: Any,
) -> dict[str, Any]:
    """The robust choice among the confirmation's agents (one seed each).

    The prior's ``--margin`` is a share of the best (0.05 = 5 %): here of the best
    mean under the failures, in the metric's units.
    """
    from tscobs.train.failure_choice import TrainedRuns, UnderFailures
    from tscobs.train.runner import make_settings

    design = confirmation.design
    runs = TrainedRuns(
        root=confirmation.root,
        algo=search.algo,
        episodes=design.planned,
        trained=design.episodes,
        settings=make_settings(search.algo),
        reward=None,
        masks=tuple(failing.space.mask(b) for b in confirmation.order),
        seeds=(int(confirmation.seed),),
    )
    values = _evaluate(failing, runs, robust, search, design.metric)
    stage = robust.stage("confirmation")
    under = UnderFailures(values, runs.seeds, design.metric, stage, design.episodes)
    best = under.means()[under.best()]
    who = f"the confirmation's trained agents ({design.episodes} episodes each)"
    choice = robust_choice(under, costs, search.margin * abs(best), robust, who)
    choice["margin_share"] = search.margin
    choice["episodes_under_failures"] = total_episodes(runs, robust)
    return choice


def total_episodes(runs: TrainedRuns, robust: RobustSettings) -> int:
    """The greedy episodes the evaluation of ``runs`` takes."""
    return len(runs.masks) * len(runs.seeds) * robust.episodes


def robust_line(objective: dict[str, Any]) -> str:
    """The text line that says under which failures the robust choice was made."""
    return (
        f"under {objective['failure_rate']:g} sensor failures per hour (mean outage "
        f"{objective['failure_minutes']:g} min, failed inputs 0), scored by "
        f"{objective['evaluated']}: the best is {objective['best']['mask']}"
    )


def cheapest_line(objective: dict[str, Any], metric: str) -> str:
    """The cheapest adequate mask, its difference and interval, and the rule."""
    cheap = objective["cheapest"]
    return (
        f"cheapest mask: {cheap['mask']} [{cheap['bits']}] cost {cheap['cost']:g}, "
        f"{metric} {cheap['value']:.4g}, difference {cheap['diff']:+.4g} "
        f"[{cheap['diff_low']:+.4g}, {cheap['diff_high']:+.4g}]; rule: "
        f"{objective['rule']}"
    )
