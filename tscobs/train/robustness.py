"""Trained agents under sensor failures: waiting time against the failure rate.

Evaluates the finished runs of ``tscobs train`` (one mask, one or more seeds) and of
the one-training scorer (one mask-conditioned network for every candidate mask) under
each failure rate of :mod:`tscobs.envs.tsc.failures`, greedy, on evaluation episodes
whose env seeds are :func:`tscobs.train.oneshot.eval_seed` (``seed``, j): the same
traffic and the same failure schedules for every run, mask, policy and rate (a
schedule is a function of the env seed; the rates share its uniform draws). At rate 0
the problem is the run's own, without a failure model.

A mask-conditioned network is evaluated twice: as it is (a failed input shows what the
mode says), and with the *fallback*: a group with a failed lane at a signal is masked
out there while it is down (its inputs zeroed, its mask bit cleared), which that
network learnt to act under.

Each row's interval is Student's t over the training seeds' means where a run has
two seeds or more, else over its evaluation episodes (which leaves out the spread
between training seeds: one seed cannot show it).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import RunError, SettingsError
from tscobs.features import Mask
from tscobs.train.agents import (
    METRIC,
    greedy_episode,
    interval_samples,
    load_agent,
    seed_interval,
)
from tscobs.train.settings import Oneshot

__all__ = [
    "METRIC",
    "FailureModel",
    "RobustnessRow",
    "RobustnessStudy",
    "RunRecord",
    "evaluate_robustness",
    "failure_scores",
    "greedy_episode",
    "interval_samples",
    "load_agent",
    "plot_lines",
    "read_run",
    "seed_interval",
]


@dataclass(frozen=True)
class RunRecord:
    """A finished training run's study, as its ``settings.json`` records it.

    Attributes:
        folder: the run directory.
        kind: ``train`` (one mask) or ``oneshot`` (mask-conditioned).
        problem: the problem's registry name (or network folder).
        options: the problem options it was trained with.
        config: the problem's config at training (checked against the rebuilt one).
        algo: ``dqn`` or ``ppo``.
        episodes: training episodes.
        reward: the env's reward (``None``: the default).
        settings: the learner's settings, as recorded.
        seeds: the run's seeds.
        masks: the run's mask (train) or candidates (oneshot), as bit strings.
    """

    folder: Path
    kind: str
    problem: str
    options: dict[str, Any]
    config: dict[str, Any]
    algo: str
    episodes: int
    reward: str | None
    settings: dict[str, Any]
    seeds: tuple[int, ...]
    masks: tuple[str, ...]

    @property
    def policy(self) -> str:
        """The policy's name in the results: the learner, ``oneshot-`` if shared."""
        return f"oneshot-{self.algo}" if self.kind == "oneshot" else self.algo


def read_run(folder: str | Path) -> RunRecord:
    """The study of run directory ``folder`` (reads only).

    Raises:
        RunError: not a finished run of ``tscobs train`` or of the one-training
            scorer (no settings, or a seed without its model).
    """
    path = Path(folder)
    settings_path = path / "settings.json"
    if not settings_path.is_file():
        raise RunError(
            f"{str(path)!r} is not a training run's folder (no settings.json): give "
            "a --run-dir of `tscobs train` or of a one-training search"
        )
    try:
        raw = json.loads(settings_path.read_text())
        kind = "oneshot" if raw.get("scorer") == "oneshot" else "train"
        masks = (
            tuple(str(b) for b in raw["candidates"])
            if kind == "oneshot"
            else (str(raw["bits"]),)
        )
        record = RunRecord(
            folder=path,
            kind=kind,
            problem=str(raw["problem"]),
            options=dict(raw.get("options") or {}),
            config=dict(raw["config"]),
            algo=str(raw["algo"]),
            episodes=int(raw["episodes"]),
            reward=raw.get("reward"),
            settings=dict(raw["settings"]),
            seeds=tuple(int(s) for s in raw["seeds"]),
            masks=masks,
        )
    except (OSError, ValueError, KeyError, TypeError):
        raise RunError(
            f"{str(settings_path)!r} is not a tscobs run's settings file"
        ) from None
    if not record.seeds:
        raise RunError(f"{str(path)!r} lists no seed")
    for s in record.seeds:
        if not (path / f"seed-{s}" / "model.pt").is_file():
            raise RunError(
                f"seed {s} of {str(path)!r} has no model.pt: finish its training "
                "first (run its command again)"
            )
    return record


@dataclass(frozen=True)
class RobustnessRow:
    """One (run, mask, policy, fallback, failure rate): its waiting times.

    Attributes:
        run: the run directory.
        policy: the learner (``dqn``, ``ppo``; ``oneshot-dqn`` for a shared network).
        mask: the observed mask.
        bits: its bit string.
        fallback: whether failed groups were masked out (mask-conditioned only).
        failure_rate: failures per hour per detector.
        values: (n_seeds x n_episodes) the waiting time of each evaluation episode.
        seeds: the training seeds (the rows of ``values``).
    """

    run: str
    policy: str
    mask: str
    bits: str
    fallback: bool
    failure_rate: float
    values: np.ndarray
    seeds: tuple[int, ...] = field(default=())

    def interval(self) -> tuple[float, float, float, str]:
        """(mean, low, high, over): the 95 % t interval, over seeds or episodes."""
        return seed_interval(self.values)

    def to_dict(self, baseline: float | None = None) -> dict[str, Any]:
        """A JSON-able row; with the rate-0 mean, also the rise over it."""
        mean, low, high, over = self.interval()
        out: dict[str, Any] = {
            "run": self.run,
            "policy": self.policy,
            "mask": self.mask,
            "bits": self.bits,
            "fallback": self.fallback,
            "failure_rate": self.failure_rate,
            METRIC: mean,
            "low": low,
            "high": high,
            "interval_over": over,
            "n": int(np.asarray(self.values).size),
            "seeds": list(self.seeds),
            "per_episode": np.asarray(self.values).tolist(),
        }
        if baseline is not None and baseline > 0:
            out["rise"] = mean / baseline - 1.0
        return out


def _problem(record: RunRecord, failures: Mapping[str, str]) -> Any:
    from tscobs.problems.registry import make_problem

    options = {str(k): v for k, v in record.options.items()}
    return make_problem(record.problem, {**options, **failures})


def failure_options(
    rate: float, minutes: float, mode: str, noise: float, groups: str = ""
) -> dict[str, str]:
    """The problem options of a failure model (checked: one-line errors).

    ``groups``: the failing groups joined by ``+`` ("": every group with a sensor;
    checked against each run's problem when it is rebuilt).
    """
    from tscobs.envs.tsc.failures import failure_settings

    names = [g.strip() for g in groups.split("+") if g.strip()]
    failure_settings(rate, minutes, mode, noise, names)
    return {
        "failure_rate": repr(float(rate)),
        "failure_minutes": repr(float(minutes)),
        "failure_mode": str(mode),
        "failure_noise": repr(float(noise)),
        "failure_groups": "+".join(names),
    }


def check_runs(
    records: Sequence[RunRecord], masks: Sequence[str] = ()
) -> dict[Path, list[Mask]]:
    """Per run, the masks to evaluate; RunError where a run's problem has changed.

    Rebuilds each run's problem (cheap: no simulation) and checks that its config is
    the one the run was trained on (the same network files, groups, settings).
    ``masks`` restricts the one-training runs' candidates (default: all of them).
    """
    if masks and not any(r.kind == "oneshot" for r in records):
        raise SettingsError("--mask chooses among a one-training run's candidates")
    out: dict[Path, list[Mask]] = {}
    for record in records:
        problem = _problem(record, {})
        config = json.loads(json.dumps(problem.config(), default=str))
        if config != record.config:
            diff = sorted(
                k
                for k in {*config, *record.config}
                if config.get(k) != record.config.get(k)
            )
            raise RunError(
                f"{str(record.folder)!r} was trained on another problem than "
                f"{record.problem} is now (it differs in {', '.join(diff)})"
            )
        space = problem.space
        own = [space.mask(b) for b in record.masks]
        if record.kind == "oneshot" and masks:
            chosen = [space.mask(m) for m in masks]
            missing = [m for m in chosen if m not in own]
            if missing:
                raise SettingsError(
                    f"mask {missing[0]} is not a candidate of {str(record.folder)!r}"
                )
            own = chosen
        out[record.folder] = own
    return out


def input_files(records: Sequence[RunRecord]) -> list[Path]:
    """The network and demand files the evaluations read."""
    files: list[Path] = []
    for record in records:
        files.extend(_problem(record, {}).input_files())
    return files


def _learner(
    record: RunRecord, problem: Any, seed: int, fallback: bool
) -> tuple[Any, Any]:
    from tscobs.train.conditioned import MaskConditionedEnv
    from tscobs.train.runner import make_settings

    settings = make_settings(record.algo, record.settings)
    if record.kind == "oneshot":
        inner = problem.training_env(problem.space.all(), record.reward)
        env: Any = MaskConditionedEnv(inner, problem.space.groups, fallback=fallback)
    else:
        env = problem.training_env(problem.space.mask(record.masks[0]), record.reward)
    try:
        learner = load_agent(
            record.algo, settings, record.episodes, record.folder / f"seed-{seed}", env
        )
    except RunError:
        env.close()
        raise
    return learner, env


@dataclass(frozen=True)
class FailureModel:
    """A sensor failure model but for its rate: what the evaluation holds fixed.

    Attributes:
        minutes: the mean outage.
        mode: what a failed input shows (``zero``, ``hold``, ``noise``).
        noise: the noise's standard deviation with ``noise``.
        groups: the failing groups joined by ``+`` ("": every group with a sensor).
    """

    minutes: float = 30.0
    mode: str = "zero"
    noise: float = 0.0
    groups: str = ""

    def options(self, rate: float) -> dict[str, str]:
        """The problem options at failure rate ``rate`` (:func:`failure_options`)."""
        return failure_options(rate, self.minutes, self.mode, self.noise, self.groups)


@dataclass(frozen=True)
class RobustnessStudy:
    """What :func:`evaluate_robustness` measures, checked when built.

    Attributes:
        rates: failure rates per hour (0: no failure model), in the rows' order.
        failures: the rest of the failure model.
        episodes: evaluation episodes per (seed, mask, rate).
        seed: the seed of the evaluation episodes' env seeds (and so of the
            failure schedules): :func:`~tscobs.train.oneshot.eval_seed` (seed, j).

    Raises:
        SettingsError: fewer than one episode, or no rate.
        ProblemError: a failure model that cannot be (one line).
    """

    rates: Sequence[float]
    failures: FailureModel = field(default_factory=FailureModel)
    episodes: int = 5
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "rates", tuple(float(r) for r in self.rates))
        if self.episodes < 1:
            raise SettingsError(f"episodes must be at least 1, got {self.episodes}")
        if not self.rates:
            raise SettingsError("give at least one --failure-rate")
        self.options()

    def options(self) -> dict[float, dict[str, str]]:
        """Each rate's problem options (a rate given twice is measured once)."""
        return {rate: self.failures.options(rate) for rate in self.rates}


_OLD_KEYWORDS = ("minutes", "mode", "noise", "groups", "episodes", "seed")
"""The keywords :func:`evaluate_robustness` took before :class:`RobustnessStudy`."""


def _study(
    given: RobustnessStudy | Sequence[float], old: dict[str, Any]
) -> RobustnessStudy:
    """The study of a call, new form or old (rates and keywords, deprecated)."""
    from tscobs.legacy import OldForm

    form = OldForm(
        "evaluate_robustness",
        {"study": ("rates", *_OLD_KEYWORDS)},
        {
            "study": "evaluate_robustness(records, RobustnessStudy(rates, "
            "FailureModel(minutes, mode, noise, groups), episodes, seed))"
        },
        ("rates",),
        before=1,
    )
    if isinstance(given, RobustnessStudy):
        form.read((), old, {"study": given}, stacklevel=4)
        return given
    form.read((given,), old, {}, stacklevel=4)
    keys = ("minutes", "mode", "noise", "groups")
    failures = FailureModel(**{k: old[k] for k in keys if k in old})
    return RobustnessStudy(
        given, failures, int(old.get("episodes", 5)), int(old.get("seed", 0))
    )


def evaluate_robustness(
    records: Sequence[RunRecord],
    study: RobustnessStudy | Sequence[float],
    masks: Mapping[Path, Sequence[Mask]] | None = None,
    progress: Any = None,
    **old: Any,
) -> list[RobustnessRow]:
    """Every run's masks under every failure rate, greedy, on the same episodes.

    Args:
        records: the runs (:func:`read_run`).
        study: the rates, the failure model and the evaluation episodes (or, in
            the old form, the rates).
        masks: per run folder, the masks to evaluate (:func:`check_runs`; default
            the run's own).
        progress: called with 1 after each episode.
        **old: the old form's ``minutes``, ``mode``, ``noise``, ``groups``,
            ``episodes`` and ``seed``, which work for one more release, with a
            DeprecationWarning.

    Returns:
        One row per (run, mask, fallback, rate), in that order.
    """
    import torch

    from tscobs.train.oneshot import eval_seed

    chosen_study = _study(study, old)
    options = chosen_study.options()
    chosen = dict(masks) if masks is not None else check_runs(records)
    for record in records:  # a failing group the problem lacks: before any episode
        _problem(record, options[max(options)])
    seeds = [eval_seed(chosen_study.seed, j) for j in range(chosen_study.episodes)]
    torch.set_num_threads(1)
    rows: list[RobustnessRow] = []
    for record in records:
        run_masks = list(chosen[record.folder])
        values = _run_values(record, run_masks, options, seeds, progress)
        rows += _run_rows(record, run_masks, list(options), values)
    return rows


_Values = dict[tuple[str, bool, float], np.ndarray]
"""(mask's bits, fallback, rate) -> (n_seeds x n_episodes) waiting times."""


def _modes(record: RunRecord) -> tuple[bool, ...]:
    """The fallbacks a run is evaluated with: both for a mask-conditioned network."""
    return (False, True) if record.kind == "oneshot" else (False,)


def _run_values(
    record: RunRecord,
    run_masks: Sequence[Mask],
    options: Mapping[float, Mapping[str, str]],
    seeds: Sequence[int],
    progress: Any,
) -> _Values:
    """One run's waiting times: every rate, training seed, fallback and mask."""
    values: _Values = {}
    for rate in options:
        problem = _problem(record, options[rate])
        for i, s in enumerate(record.seeds):
            for fallback in _modes(record):
                learner, env = _learner(record, problem, s, fallback)
                try:
                    for m in run_masks:
                        if record.kind == "oneshot":
                            env.set_mask(m)
                        table = values.setdefault(
                            (m.bitstring, fallback, rate),
                            np.full((len(record.seeds), len(seeds)), np.nan),
                        )
                        for j, env_seed in enumerate(seeds):
                            table[i, j] = greedy_episode(env, learner, env_seed)
                            if progress is not None:
                                progress(1)
                finally:
                    env.close()
    return values


def _run_rows(
    record: RunRecord,
    run_masks: Sequence[Mask],
    rates: Sequence[float],
    values: _Values,
) -> list[RobustnessRow]:
    """One run's rows: per mask, fallback and rate."""
    return [
        RobustnessRow(
            run=str(record.folder),
            policy=record.policy,
            mask=str(m),
            bits=m.bitstring,
            fallback=fallback,
            failure_rate=rate,
            values=values[(m.bitstring, fallback, rate)],
            seeds=record.seeds,
        )
        for m in run_masks
        for fallback in _modes(record)
        for rate in rates
    ]


def rows_to_dicts(rows: Sequence[RobustnessRow]) -> list[dict[str, Any]]:
    """The rows as JSON-able dicts, each with its rise over the same rows' rate 0."""
    base: dict[tuple[str, str, bool], float] = {}
    for r in rows:
        if r.failure_rate == 0:
            base[(r.run, r.bits, r.fallback)] = r.interval()[0]
    return [r.to_dict(base.get((r.run, r.bits, r.fallback))) for r in rows]


def plot_lines(
    table: Sequence[Mapping[str, Any]],
) -> dict[str, list[tuple[float, float, float, float]]]:
    """The lines of :func:`tscobs.plots.plot_robustness` from rows' dicts.

    One line per (run, mask, policy, fallback): (failure rate, mean, low, high)
    points; the run is named only where the rows are of several runs.
    """
    several = len({r["run"] for r in table}) > 1
    lines: dict[str, list[tuple[float, float, float, float]]] = {}
    for r in table:
        label = f"{r['mask']} {r['policy']}"
        if r["fallback"]:
            label += " fallback"
        if several:
            label = f"{r['run']}: {label}"
        lines.setdefault(label, []).append(
            (r["failure_rate"], r["waiting_time"], r["low"], r["high"])
        )
    return lines


def failure_scores(
    problem: Any,
    candidates: Sequence[Mask],
    study: Oneshot,
    root: str | os.PathLike[str],
    progress: Callable[[int], None] | None = None,
) -> dict[Mask, list[float]]:
    """A finished one-training run's candidates scored under sensor failures.

    ``problem`` is the run's problem with a failure model switched on
    (``-o failure_rate=P``): the shared network trained without failures acts,
    greedy, on the same evaluation episodes as :func:`oneshot`'s (the same env
    seeds, now with that episode's failures; failed inputs show what the model's
    mode says, as they would to an agent trained on the mask). The scores are kept
    beside the run's, in a file of their own per failure model, and resumed.

    ``study`` is the run's (its learner, episodes, evaluation episodes, seed and
    metric), and says where the evaluations run.

    Raises:
        SettingsError: the problem has no failure model.
        RunError: the run has no trained network.
    """
    import hashlib

    from tscobs.train.oneshot import ScoresFile, SharedNetwork, evaluate_candidates
    from tscobs.train.runner import resolve
    from tscobs.train.settings import TrainRun

    failures = problem.config().get("failures")
    if not failures:
        raise SettingsError("failure_scores needs a problem with a failure model")
    seed, metric, k = int(study.seed), study.metric, int(study.eval_episodes)
    directory = Path(root) / f"seed-{seed}"
    if not any((directory / f).is_file() for f in ("model.pt", "checkpoint.pt")):
        raise RunError(f"{str(directory)!r} holds no trained one-training network")
    masks = sorted(candidates, key=lambda m: m.bitstring)
    digest = hashlib.sha256(json.dumps(failures, sort_keys=True).encode()).hexdigest()
    path = directory / f"scores-{metric}-k{k}-failures-{digest[:12]}.json"
    run = TrainRun(
        resolve(study.learner), study.episodes, seed, conditioned=tuple(masks)
    )
    shared = SharedNetwork(problem, run, directory, metric)
    scores = ScoresFile(path, k, failures)
    return evaluate_candidates(shared, scores, study.execution.executor, progress)
