"""The settings of ``search --scorer train|oneshot``, read once from the command line.

``search`` builds a :class:`HalvingSearch` or a :class:`OneshotSearch` from its
parameters and hands that object down whole; nothing below reads click's parameter
dict. The checks that need no problem (a learner given, an executor that can train)
run here; defaults that depend on the problem's kind (the validated schedules) are
filled in by :meth:`HalvingSearch.for_kind` and :meth:`OneshotSearch.for_kind`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from tscobs.cli.robust_objective import RobustSettings, robust_settings
from tscobs.cli.scorers import ScorerChoice
from tscobs.errors import SettingsError

__all__ = ["HalvingSearch", "LearnerSearch", "OneshotSearch", "Outputs"]


@dataclass(frozen=True)
class Outputs:
    """The files a learner-aware search may write, and the costs file it reads."""

    csv: str | None
    pareto_csv: str | None
    pareto_plot: str | None
    costs: str | None

    def flags(self) -> dict[str, str | None]:
        """Output flag -> path, for the overwrite check."""
        return {
            "--csv": self.csv,
            "--pareto-csv": self.pareto_csv,
            "--pareto-plot": self.pareto_plot,
        }


@dataclass(frozen=True)
class LearnerSearch:
    """What both learner-aware searches share: the problem, learner and where to run."""

    problem_name: str
    options: tuple[str, ...]
    variant: str | None
    controlled: str | None
    algo: str
    masks: tuple[str, ...]
    metric: str | None
    seed: int
    run_dir: str | None
    objective: str
    margin: float
    outputs: Outputs
    executor: str
    workers: int | None
    address: str | None
    as_json: bool
    quiet: bool
    choice: ScorerChoice
    robust: RobustSettings | None

    @staticmethod
    def _common(params: Mapping[str, Any], scorer: str, ray: bool) -> dict[str, Any]:
        """The shared fields, checked; ``ray``: whether this scorer runs on Ray."""
        if params["algo"] is None:
            raise SettingsError(f"--scorer {scorer} needs --algo (dqn or ppo)")
        if params["executor"] == "stored":
            raise SettingsError(
                f"--scorer {scorer} trains, so --executor stored does not apply (use "
                + ("process, serial or ray)" if ray else "process or serial)")
            )
        if ray and params.get("address") and params["executor"] != "ray":
            raise SettingsError("--address needs --executor ray")
        return {
            "problem_name": params["problem_name"],
            "options": tuple(params["options"]),
            "variant": params["variant"],
            "controlled": params["controlled"],
            "algo": params["algo"],
            "masks": tuple(params["masks"] or ()),
            "metric": params["metric"],
            "seed": int(params["seed"]),
            "run_dir": params["run_dir"],
            "objective": params["objective"],
            "margin": float(params["margin"]),
            "outputs": Outputs(
                params["csv_path"],
                params["pareto_csv"],
                params["pareto_plot"],
                params["costs_path"],
            ),
            "executor": params["executor"],
            "workers": params.get("workers"),
            "address": params.get("address"),
            "as_json": bool(params["as_json"]),
            "quiet": bool(params["quiet"]),
            "choice": ScorerChoice.from_params(params),
            "robust": robust_settings(params, scorer),
        }

    def metric_for(self, kind: str) -> str:
        """The metric asked for, else the kind's: waiting time on traffic."""
        return self.metric or ("waiting_time" if kind == "traffic" else "return")


@dataclass(frozen=True)
class HalvingSearch(LearnerSearch):
    """``--scorer train``: successive halving (unset budgets: the validated ones)."""

    min_episodes: int | None
    max_episodes: int | None
    eta: float | None
    n_seeds: int | None
    last: int

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> HalvingSearch:
        """From ``search``'s parameters.

        Raises:
            SettingsError: no learner, or an executor that cannot train.
        """
        return cls(
            **cls._common(params, "train", ray=True),
            min_episodes=params["min_episodes"],
            max_episodes=params["max_episodes"],
            eta=params["eta"],
            n_seeds=params["n_seeds"],
            last=int(params["last"]),
        )

    def for_kind(self, defaults: Mapping[str, Any]) -> HalvingSearch:
        """Every unset budget filled from ``defaults`` (the kind's validated one)."""
        return replace(
            self,
            min_episodes=self.min_episodes or int(defaults.get("min", 25)),
            max_episodes=self.max_episodes or int(defaults.get("max", 200)),
            eta=self.eta or float(defaults.get("eta", 2.0)),
            n_seeds=self.n_seeds or int(defaults.get("seeds", 1)),
        )

    @property
    def budget(self) -> tuple[int, int, float]:
        """(minimum episodes, maximum episodes, eta), once :meth:`for_kind` ran."""
        assert self.min_episodes and self.max_episodes and self.eta
        return self.min_episodes, self.max_episodes, self.eta

    @property
    def seeds(self) -> list[int]:
        """The seeds of every mask: --seed, --seed + 1, ..."""
        return list(range(self.seed, self.seed + (self.n_seeds or 1)))


@dataclass(frozen=True)
class OneshotSearch(LearnerSearch):
    """``--scorer oneshot``: one mask-conditioned training scores every mask."""

    shared_episodes: int | None
    eval_episodes: int | None
    finalists: int | None

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> OneshotSearch:
        """From ``search``'s parameters.

        Raises:
            SettingsError: no learner, or an executor that cannot train.
        """
        return cls(
            **cls._common(params, "oneshot", ray=False),
            shared_episodes=params["shared_episodes"],
            eval_episodes=params["eval_episodes"],
            finalists=params["finalists"],
        )

    def for_kind(self, defaults: Mapping[str, Any]) -> OneshotSearch:
        """The shared training's and evaluation's episodes filled from ``defaults``."""
        return replace(
            self,
            shared_episodes=self.shared_episodes or int(defaults.get("episodes", 200)),
            eval_episodes=self.eval_episodes or int(defaults.get("eval", 5)),
        )
