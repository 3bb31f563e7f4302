"""The settings of ``tscobs validate``, read and checked once: :class:`ValidateCommand`.

``validate`` builds one from its parameters before anything else and hands it down
whole; nothing below reads click's parameters. Every refusal of the command line
(one clear line, exit code 2) is raised while it is built, so before a file is
written, a store opened or a run trained.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tscobs.cli.common import (
    check_distinct,
    check_output,
    gather_problem_options,
    parse_options,
    refuse_to_overwrite,
    setup_problem,
)
from tscobs.errors import RunError, SettingsError

if TYPE_CHECKING:
    from tscobs.features import Mask
    from tscobs.validity.settings import Family, StudySettings

__all__ = ["Backend", "Reporting", "ValidateCommand"]


@dataclass(frozen=True)
class Backend:
    """Where ``validate``'s rollouts run and are kept: its run options."""

    executor: str
    workers: int | None
    address: str | None
    db: str | None
    no_store: bool

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Backend:
        """From ``validate``'s parameters."""
        return cls(
            params["executor"],
            params.get("workers"),
            params.get("address"),
            params.get("db"),
            bool(params.get("no_store")),
        )

    def run_options(self) -> dict[str, Any]:
        """The options as :func:`tscobs.cli.common.runtime` reads them."""
        return {
            "executor": self.executor,
            "workers": self.workers,
            "address": self.address,
            "db": self.db,
            "no_store": self.no_store,
        }


@dataclass(frozen=True)
class Reporting:
    """What ``validate`` writes and prints: its files, JSON or tables, progress."""

    csv: str | None
    plot: str | None
    as_json: bool
    quiet: bool


@dataclass(frozen=True)
class ValidateCommand:
    """What ``tscobs validate`` was asked to do, built and checked once.

    Every refusal of the command line is raised while it is built, before a file is
    written or a store opened (:meth:`from_params`).

    Attributes:
        problem: the problem, built from its name and options.
        study: the study (:class:`tscobs.validity.StudySettings`).
        prepare: only run what the scorers need, without the truth.
        reporting: the outputs.
        backend: where the rollouts run and are kept.
    """

    problem: Any
    study: StudySettings
    prepare: bool
    reporting: Reporting
    backend: Backend

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> ValidateCommand:
        """From ``validate``'s parameters, every check made.

        Raises:
            TscobsError: one clear line, and nothing written.
        """
        from tscobs.engine.evaluation import check_budget
        from tscobs.validity.settings import OneshotScorer, StudySettings

        problem, n_policies, n_rollouts = setup_problem(
            params["problem_name"] or "",
            params["options"],
            params["n_policies"],
            params["n_rollouts"],
            params["variant"],
            params["controlled"],
        )
        metric = _metric(params, problem)
        masks = _masks(params, problem)
        check_budget(n_policies, n_rollouts, params["tail"], params["seed"], "paired")
        families = _families(params, problem, n_policies, n_rollouts)
        root = Path(params["run_dir"] or f"results/validity/{problem.name}")
        _refuse_a_training_run(root)
        oneshot = [OneshotScorer.parse(text) for text in params["oneshot_specs"]]
        transfer = _transfer(params["transfer_dirs"], root)
        study = StudySettings(
            masks,
            list(dict.fromkeys(params["algos"] or ("dqn",))),
            root,
            seeds=list(range(params["n_seeds"])),
            episodes=params["episodes"],
            problem_name=params["problem_name"],
            options=_base_options(params),
            workers=int(params.get("workers") or 1),
            last=params["last"],
            metric=metric,
            families=families,
            relevance_episodes=params["relevance_episodes"],
            seed=params["seed"],
            train=params["train"],
            cut=bool(params.get("cut")),
            transfer=transfer,
            oneshot=oneshot,
            batch_size=params["batch_size"],
        )
        reporting = Reporting(
            params["csv_path"],
            params["plot_path"],
            bool(params["as_json"]),
            bool(params["quiet"]),
        )
        command = cls(
            problem,
            study,
            bool(params["prepare"]),
            reporting,
            Backend.from_params(params),
        )
        _check_outputs(command)
        _check_cut(command)
        return command


def _base_options(params: Mapping[str, Any]) -> dict[str, str]:
    """The problem options given: the --config file's, -o, --variant, --controlled."""
    return gather_problem_options(
        params["options"], params["variant"], params["controlled"]
    )


def _metric(params: Mapping[str, Any], problem: Any) -> str:
    """The metric asked for (waiting time by default on traffic), checked."""
    from tscobs.problems.traffic import TrafficProblem

    is_traffic = isinstance(problem, TrafficProblem)
    metric = params["metric"] or ("waiting_time" if is_traffic else "return")
    if metric != "return" and not is_traffic:
        raise SettingsError(f"--metric {metric} is for traffic problems; use return")
    last, episodes = params["last"], params["episodes"]
    if last > episodes:
        raise SettingsError(f"--last {last} is more than --episodes {episodes}")
    return str(metric)


def _masks(params: Mapping[str, Any], problem: Any) -> list[Mask]:
    """The masks of --masks, else every mask the problem can train on (3 at least)."""
    from tscobs.validity import trainable

    masks = (
        [problem.space.mask(m) for m in params["mask_specs"]]
        if params["mask_specs"]
        else trainable(problem)  # a traffic agent must observe something
    )
    if len(set(masks)) < 3:
        raise SettingsError("a validity study needs at least 3 distinct masks")
    return masks


def _families(
    params: Mapping[str, Any], problem: Any, n_policies: int, n_rollouts: int
) -> list[Family]:
    """The random-policy families of --family (none: no family; default: its own)."""
    from tscobs.problems.registry import make_problem
    from tscobs.validity.settings import Family

    tail = params["tail"]
    given: tuple[str, ...] = params["families"]
    if not given:
        label = f"{problem.name}, {n_policies} x {n_rollouts}"
        return [Family(label, problem, n_policies, n_rollouts, tail)]
    if any(f.strip().lower() == "none" for f in given):
        if len(given) > 1:
            raise SettingsError("--family none cannot be combined with another family")
        return []
    base = _base_options(params)
    families = []
    for text in given:
        extra = parse_options(text.split(","), "--family")
        family_problem = make_problem(params["problem_name"], {**base, **extra})
        label = ",".join(f"{k}={v}" for k, v in extra.items())
        families.append(Family(label, family_problem, n_policies, n_rollouts, tail))
    return families


def _transfer(folders: tuple[str, ...], root: Path) -> dict[str, Path]:
    """The --transfer study folders by name: existing, not this study's, distinct."""
    transfer: dict[str, Path] = {}
    for folder in folders:
        path = Path(folder)
        if not path.is_dir():
            raise SettingsError(f"--transfer {folder!r}: no such study folder")
        if path.resolve() == root.resolve():
            raise SettingsError(
                f"--transfer {folder!r} is this study's own folder (--run-dir): give "
                "another study's"
            )
        name = path.resolve().name
        if name in transfer:
            raise SettingsError(f"--transfer: two study folders are named {name!r}")
        transfer[name] = path
    return transfer


def _check_outputs(command: ValidateCommand) -> None:
    """Refuse outputs that do not apply, cannot be written, or overwrite an input."""
    csv_path, plot_path = command.reporting.csv, command.reporting.plot
    if command.prepare and (csv_path or plot_path):
        raise SettingsError(
            "--prepare judges nothing, so --csv and --plot do not apply: leave them "
            "out (or leave out --prepare)"
        )
    check_output(csv_path)
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    name = command.problem.name
    check_distinct(command.backend.run_options(), name, csv=csv_path, plot=plot_path)
    transfer = command.study.studies
    refuse_to_overwrite(
        {"--csv": csv_path, "--plot": plot_path},
        {},
        {
            "the study folder (--run-dir)": command.study.root,
            **{f"--transfer {name}": path for name, path in transfer.items()},
        },
    )


def _check_cut(command: ValidateCommand) -> None:
    """Refuse --cut where the problem's episodes cannot be cut.

    Episodes run whole unless --cut is asked for: the mean scorer needs them.
    """
    from tscobs.problems.base import can_cut

    problem = command.problem
    if command.study.cut and not can_cut(problem):
        raise SettingsError(
            f"--cut: the episodes of {problem.name} cannot be cut (its rewards are not "
            "declared to be <= 0); leave out --cut"
        )


def _refuse_a_training_run(root: Path) -> None:
    """Refuse a ``--run-dir`` that is one training run (``tscobs train``'s folder).

    A study folder holds one run folder per learner and mask; a training run's
    settings file and seed folders at its top say it is a single run, and a study
    written beside them would mix the two.
    """
    if not root.is_dir():
        return
    found = sorted(
        entry.name
        for entry in root.iterdir()
        if entry.name in ("settings.json", "log.csv")
        or (entry.name.startswith("seed-") and entry.is_dir())
    )
    if found:
        raise RunError(
            f"--run-dir {str(root)!r} holds {' and '.join(found)}: it is a training "
            "run's folder (tscobs train), not a validity study's; give an empty or "
            "study folder"
        )
