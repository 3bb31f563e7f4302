"""Learner-aware search: choose a mask by successive halving of short training runs.

Every candidate mask is trained with the learner for ``min_episodes`` episodes on
each seed; the best ``1/eta`` of the masks (by the metric's mean over the rung's last
``last`` episodes, averaged over seeds) go on, for ``eta`` times as many episodes;
and so on until one mask is left or the masks have ``max_episodes`` episodes.

Every run is configured as a whole ``max_episodes`` run (DQN's epsilon decays over
``max_episodes`` whatever the rung) and a rung trains it only *until* its episodes
(``until`` of :class:`~tscobs.train.settings.TrainRun`); the next rung resumes it
from its checkpoint. So a rung's run is the prefix of the whole run of the same
seed, no rung is trained twice, and each run is an ordinary run directory,
``ROOT/ALGO-BITS/seed-S`` (the validity study's layout). Cost, in training
episodes: :func:`halving_cost`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.direction import Direction
from tscobs.errors import RunError, SettingsError
from tscobs.features import Mask
from tscobs.kinds import judged, judged_kinds
from tscobs.outputs import Outputs
from tscobs.train.jobs import TrainJob, run_jobs
from tscobs.train.logs import (
    check_study,
    describe_study,
    run_dir,
    trainable,
    write_settings,
)
from tscobs.train.runner import resolve
from tscobs.train.settings import Execution, Halving, TrainRun
from tscobs.train.summary import HIGHER_IS_BETTER

__all__ = [
    "HalvingResult",
    "Rung",
    "cheapest_finalist",
    "halving_cost",
    "report",
    "rung_episodes",
    "schedule",
    "successive_halving",
    "validated_schedule",
    "write_csv",
]


VALIDATED = {
    kind: (j.halving.min_episodes, j.halving.eta) for kind, j in judged_kinds().items()
}
"""(min episodes, eta) of the halving schedule the validity studies judged, per kind of
problem (``halving`` of :mod:`tscobs.kinds`'s files; kept for the callers
of this name)."""


def validated_schedule(problem: Any, algo: str, max_episodes: int) -> tuple[int, float]:
    """(min episodes, eta) of the schedule validated for ``problem``'s kind.

    The kind's first rung, capped at ``max_episodes``; where the learner's first rung
    is a share of its runs' length (grid world PPO starts at an eighth: 125 of
    1,000), that share of ``max_episodes``. Unstudied kinds: 25, eta 2
    (:data:`tscobs.kinds.UNSTUDIED`).
    """
    from tscobs.problems.base import problem_kind

    schedule = judged(problem_kind(problem)).halving
    return schedule.first_rung(algo, max_episodes), schedule.eta


def rung_episodes(min_episodes: int, max_episodes: int, eta: float) -> list[int]:
    """The episodes each rung trains to: ``ceil(min * eta**r)``, capped at ``max``."""
    if not eta > 1:
        raise SettingsError(f"eta must be greater than 1, got {eta}")
    if not 1 <= min_episodes <= max_episodes:
        raise SettingsError(
            f"the min episodes ({min_episodes}) must be in [1, the max episodes "
            f"({max_episodes})]"
        )
    out = [int(min_episodes)]
    while out[-1] < max_episodes:
        try:
            nxt = math.ceil(min_episodes * eta ** len(out) - 1e-9)
        except OverflowError:  # a huge eta: the next rung is the last
            nxt = int(max_episodes)
        out.append(min(int(max_episodes), max(nxt, out[-1] + 1)))
    return out


def _n_kept(n: int, eta: float) -> int:
    return max(1, math.floor(n / eta + 1e-9))


def schedule(
    n_masks: int, min_episodes: int, max_episodes: int, eta: float
) -> list[tuple[int, int]]:
    """Each rung's (episodes, masks) of a halving of ``n_masks`` masks.

    ``n_0 = n_masks`` and ``n_{r+1} = max(1, floor(n_r / eta))``; the last rung is
    the one at ``max_episodes`` or the one that leaves a single mask.
    """
    out: list[tuple[int, int]] = []
    n = int(n_masks)
    for until in rung_episodes(min_episodes, max_episodes, eta):
        out.append((until, n))
        if _n_kept(n, eta) == 1:
            break
        n = _n_kept(n, eta)
    return out


def halving_cost(
    n_masks: int, n_seeds: int, min_episodes: int, max_episodes: int, eta: float
) -> int:
    """Training episodes of a halving from scratch: seeds x sum of n_r (e_r - e_r-1)."""
    plan = schedule(n_masks, min_episodes, max_episodes, eta)
    starts = [0] + [e for e, _ in plan[:-1]]
    return n_seeds * sum(n * (e - s) for (e, n), s in zip(plan, starts, strict=True))


@dataclass(frozen=True)
class Rung:
    """One rung: every mask in it trained to ``episodes`` on every seed.

    Attributes:
        index: 0 for the first rung.
        episodes: the episodes each run has after the rung.
        window: how many of the last episodes a score averages.
        scores: mask -> mean over seeds of the metric's mean over the window, best
            first (see :func:`successive_halving` for ties).
        per_seed: mask -> each seed's value, in the order of the seeds.
        kept: the masks promoted to the next rung; at the last rung, the chosen one.
    """

    index: int
    episodes: int
    window: int
    scores: dict[Mask, float]
    per_seed: dict[Mask, tuple[float, ...]]
    kept: tuple[Mask, ...]


@dataclass(frozen=True)
class HalvingResult:
    """The outcome of :func:`successive_halving`.

    Attributes:
        best: the chosen mask, best of the last rung.
        tied: the last rung's masks whose score equals the best's (best first).
        rungs: every rung, in order.
        settings: what was run (algorithm, budgets, eta, seeds, metric...).
        episodes: training episodes the halving takes from scratch.
        episodes_full: those of training every mask to ``max_episodes``.
        trained: the episodes this call trained (0 when every rung was on disk).
        root: the folder of the run directories.
    """

    best: Mask
    tied: tuple[Mask, ...]
    rungs: tuple[Rung, ...]
    settings: dict[str, Any]
    episodes: int
    episodes_full: int
    trained: int
    root: Path

    def frame(self) -> pd.DataFrame:
        """One row per rung and mask: episodes, score, rank and whether it was kept."""
        rows = [
            {
                "rung": r.index + 1,
                "episodes": r.episodes,
                "mask": str(m),
                "bits": m.bitstring,
                self.settings["metric"]: score,
                "rank": rank + 1,
                "kept": m in r.kept,
            }
            for r in self.rungs
            for rank, (m, score) in enumerate(r.scores.items())
        ]
        return pd.DataFrame(rows)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (as ``tscobs search --scorer train --json`` prints)."""
        return {
            "settings": self.settings,
            "best": str(self.best),
            "best_bits": self.best.bitstring,
            "tied": [str(m) for m in self.tied],
            "episodes": self.episodes,
            "episodes_full": self.episodes_full,
            "ratio": self.episodes / self.episodes_full,
            "trained": self.trained,
            "run_dir": str(self.root),
            "rungs": [
                {
                    "rung": r.index + 1,
                    "episodes": r.episodes,
                    "window": r.window,
                    "masks": [
                        {
                            "mask": str(m),
                            "bits": m.bitstring,
                            "value": score,
                            "per_seed": list(r.per_seed[m]),
                            "kept": m in r.kept,
                        }
                        for m, score in r.scores.items()
                    ],
                }
                for r in self.rungs
            ],
        }


def _rank_key(metric: str) -> Callable[[tuple[Mask, float]], tuple[Any, ...]]:
    sign = -Direction.of(metric).sign  # a sort key: the best first

    def key(item: tuple[Mask, float]) -> tuple[Any, ...]:
        mask, score = item
        value = sign * score if np.isfinite(score) else math.inf
        # Ties: fewer groups first, then the bit string (never the input order).
        return (value, len(mask), mask.bitstring)

    return key


def _candidates(
    problem: Any, masks: Sequence[Mask | str] | None, metric: str
) -> list[Mask]:
    """The candidate masks, checked against the problem (and its metrics)."""
    space = problem.space
    candidates = [space.mask(m) for m in masks] if masks else trainable(problem)
    if len(set(candidates)) != len(candidates):
        raise SettingsError("a mask is listed twice in the candidates")
    from tscobs.problems.base import episode_metrics

    if metric != "return" and metric not in episode_metrics(problem):
        raise SettingsError(
            f"problem {problem.name} logs no {metric} (it has: "
            f"{', '.join(('return', *episode_metrics(problem)))})"
        )
    return candidates


def _executor(execution: Execution) -> str:
    """The executor's name: ``process`` (the default) or ``ray``, checked."""
    executor = execution.executor or "process"
    if executor not in ("process", "ray"):
        raise SettingsError(f"unknown executor {executor!r}; valid: process, ray")
    if execution.address is not None and executor != "ray":
        raise SettingsError("an address is for the ray executor")
    return str(executor)


def _runner(execution: Execution) -> Any:
    """One runner for every rung: its workers live as long as the halving.

    A local pool, or Ray tasks on a cluster or a local one; here with one worker.
    """
    from tscobs.executors import make_executor

    if _executor(execution) == "ray":
        workers = max(1, execution.workers)
        return make_executor("ray", workers=workers, address=execution.address)
    if execution.workers > 1:
        return make_executor("process", workers=execution.workers)
    return make_executor("serial")


def _folder(root: str | os.PathLike[str]) -> Path:
    """The folder of the run directories, absolute (a Ray worker's is not ours)."""
    folder = Path(root).resolve()
    if folder.exists() and not folder.is_dir():
        raise RunError(f"cannot use {str(folder)!r} as a run directory: a file")
    if (folder / "settings.json").is_file():
        raise RunError(
            f"{str(folder)!r} is one training run, not a folder of runs; give "
            "another run directory (--run-dir)"
        )
    return folder


def _record_runs(
    problem: Any, candidates: Sequence[Mask], halving: Halving, folder: Path
) -> None:
    """Check every candidate's run directory, then write each one's settings."""
    learner, episodes = halving.learner, halving.max_episodes
    described = {
        m: describe_study(problem, m, learner, episodes, halving.record)
        for m in candidates
    }
    known = {
        m: check_study(run_dir(folder, learner.algo, m), d)
        for m, d in described.items()
    }
    for m, d in described.items():  # every check passed: now write
        path = run_dir(folder, learner.algo, m)
        path.mkdir(parents=True, exist_ok=True)
        write_settings(path, {**d, "seeds": sorted({*known[m], *halving.seeds})})


def _rung_jobs(
    halving: Halving, folder: Path, alive: Sequence[Mask], until: int
) -> list[TrainJob]:
    """Every (mask, seed) run of a rung, trained until ``until`` episodes."""
    run = TrainRun(
        halving.learner,
        int(halving.max_episodes),
        until=until,
        checkpoint_seconds=halving.execution.checkpoint_seconds,
    )
    return [
        TrainJob(
            m,
            dataclasses.replace(run, seed=seed),
            str(run_dir(folder, halving.learner.algo, m) / f"seed-{seed}"),
        )
        for m in alive
        for seed in halving.seeds
    ]


def _rung(
    halving: Halving,
    folder: Path,
    plan: Sequence[tuple[int, int]],
    index: int,
    alive: Sequence[Mask],
) -> Rung:
    """Rung ``index`` of ``plan`` scored from its runs' logs, and the masks it keeps.

    A rung whose scores do not separate the masks at its cut must not choose among
    them by the tie-break: every mask tied with the last one kept goes on too (the
    later rungs then hold more). The last rung keeps one, the chosen mask.
    """
    until = plan[index][0]
    window = min(halving.last, until)
    algo, metric = halving.learner.algo, halving.metric
    per_seed = {
        m: tuple(
            _score(run_dir(folder, algo, m) / f"seed-{s}", metric, until, window)
            for s in halving.seeds
        )
        for m in alive
    }
    ranked = sorted(
        ((m, float(np.mean(v))) for m, v in per_seed.items()), key=_rank_key(metric)
    )
    final = index == len(plan) - 1
    n_keep = 1 if final else plan[index + 1][1]
    if not final:
        edge = ranked[n_keep - 1][1]
        while n_keep < len(ranked) and _same(ranked[n_keep][1], edge):
            n_keep += 1
    kept = tuple(m for m, _ in ranked[:n_keep])
    return Rung(index, until, window, dict(ranked), per_seed, kept)


def _result(
    halving: Halving,
    candidates: Sequence[Mask],
    plan: Sequence[tuple[int, int]],
    rungs: Sequence[Rung],
    trained: int,
    folder: Path,
) -> HalvingResult:
    """The halving's outcome: the last rung's best, what was run, and its cost."""
    last_rung = rungs[-1]
    best = last_rung.kept[0]
    best_score = last_rung.scores[best]
    seeds = list(halving.seeds)
    settings = {
        "scorer": "train",
        "algo": halving.learner.algo,
        "masks": [str(m) for m in candidates],
        "min_episodes": int(halving.min_episodes),
        "max_episodes": int(halving.max_episodes),
        "eta": float(halving.eta),
        "seeds": seeds,
        "metric": halving.metric,
        "higher_is_better": HIGHER_IS_BETTER[halving.metric],
        "last": int(halving.last),
        "rungs": [{"episodes": e, "masks": n} for e, n in plan],
        "reward": halving.learner.reward,
        "learner": json.loads(json.dumps(dataclasses.asdict(halving.learner.settings))),
    }
    return HalvingResult(
        best=best,
        tied=tuple(m for m, s in last_rung.scores.items() if s == best_score),
        rungs=tuple(rungs),
        settings=settings,
        episodes=len(seeds)
        * sum(
            len(r.scores) * (r.episodes - (rungs[i - 1].episodes if i else 0))
            for i, r in enumerate(rungs)
        ),
        episodes_full=len(candidates) * len(seeds) * int(halving.max_episodes),
        trained=trained,
        root=folder,
    )


def successive_halving(
    problem: Any,
    masks: Sequence[Mask | str] | None,
    halving: Halving,
    root: str | os.PathLike[str],
    progress: Callable[[int], None] | None = None,
    on_rung: Callable[[int, int, int], None] | None = None,
) -> HalvingResult:
    """Choose a mask by successive halving of training runs (see the module's doc).

    Args:
        problem: the problem; its space gives the masks.
        masks: the candidates (default: every mask of the space it can train on).
        halving: the learner, the schedule (min and max episodes, eta), the seeds,
            metric and score window, how the runs' ``settings.json`` name the
            problem, and where the runs train.
        root: the run directories' folder (``ROOT/ALGO-BITS/seed-S``); finished
            rungs found there are read, not trained.
        progress: called with 1 per episode trained.
        on_rung: called at each rung's start with (index, masks, episodes).

    Ties in score go to the mask with fewer groups, then to the lower bit string.
    """
    candidates = _candidates(problem, masks, halving.metric)
    plan = schedule(
        len(candidates), halving.min_episodes, halving.max_episodes, halving.eta
    )
    halving = dataclasses.replace(halving, learner=resolve(halving.learner))
    folder = _folder(root)
    _executor(halving.execution)  # refused before any folder is written
    _record_runs(problem, candidates, halving, folder)

    def count(*_: Any) -> None:
        if progress is not None:
            progress(1)

    trained = 0
    alive: list[Mask] = sorted(candidates, key=lambda m: m.bitstring)
    rungs: list[Rung] = []
    with contextlib.closing(_runner(halving.execution)) as runner:
        for index, (until, _) in enumerate(plan):
            if on_rung is not None:
                on_rung(index, len(alive), until)
            jobs = _rung_jobs(halving, folder, alive, until)
            trained += sum(run_jobs(problem, jobs, Execution(runner), count))
            rungs.append(_rung(halving, folder, plan, index, alive))
            alive = list(rungs[-1].kept)
    return _result(halving, candidates, plan, rungs, trained, folder)


def _same(a: float, b: float) -> bool:
    """Whether two rung scores are tied (equal, or both not a number)."""
    return a == b or (not np.isfinite(a) and not np.isfinite(b))


def _score(seed_dir: Path, metric: str, until: int, window: int) -> float:
    """The metric's mean over episodes ``until - window + 1 .. until`` of one run."""
    log = pd.read_csv(seed_dir / "log.csv")
    if metric not in log:
        raise RunError(
            f"{str(seed_dir / 'log.csv')!r} has no {metric!r}; the problem's "
            "metrics are in its logs' columns"
        )
    if len(log) < until:
        raise RunError(f"{str(seed_dir)!r} has {len(log)} of {until} episodes")
    return float(log[metric].iloc[until - window : until].mean())


# -- the cheapest adequate mask, and the report -----------------------------------


def cheapest_finalist(
    result: HalvingResult, costs: Any, margin: float = 0.0
) -> dict[str, Any]:
    """The cheapest mask of the last rung not worse than the best by over ``margin``.

    Judged on the interval over seeds of each mask's difference from the best
    (:func:`tscobs.train.choice.cheapest_adequate`), among the masks trained to the
    last rung. Also every rung's Pareto front (:func:`pareto`), under ``pareto``.
    """
    from tscobs.train.choice import cheapest_adequate

    last = result.rungs[-1]
    choice = cheapest_adequate(
        {m: last.per_seed[m] for m in last.scores},
        result.best,
        costs,
        margin=margin,
        higher_is_better=result.settings["higher_is_better"],
        episodes=last.episodes,
    )
    return {**choice, "pareto": pareto(result, costs)}


def pareto(result: HalvingResult, costs: Any) -> list[dict[str, Any]]:
    """Cost against value of every mask at every rung it reached, a front per rung.

    Within a rung every mask was trained as long (``episodes``), so each rung has
    its own front (:func:`tscobs.train.choice.pareto_stages`): the first over every
    candidate, trained briefly; the last over the finalists, trained longest.
    """
    from tscobs.train.choice import pareto_stages

    return pareto_stages(
        [
            (
                f"rung {r.index + 1}",
                r.episodes,
                {m: (float(costs.cost(m)), v) for m, v in r.scores.items()},
            )
            for r in result.rungs
        ],
        higher_is_better=result.settings["higher_is_better"],
    )


def report(result: HalvingResult, choice: Mapping[str, Any] | None = None) -> str:
    """The result as text: a table per rung, the choice and the cost."""
    s = result.settings
    metric = s["metric"]
    lines = [
        f"successive halving of {s['algo']} runs: {len(s['masks'])} masks x "
        f"{len(s['seeds'])} seeds, episodes {s['min_episodes']} to "
        f"{s['max_episodes']}, eta {s['eta']:g}; {metric} over a rung's last "
        f"{s['last']} episodes, {'higher' if s['higher_is_better'] else 'lower'} "
        "is better"
    ]
    for r in result.rungs:
        lines.append(f"rung {r.index + 1}: {r.episodes} episodes (last {r.window})")
        cells = [["mask", "bits", str(metric), ""]] + [
            [str(m), m.bitstring, f"{v:.2f}", "kept" if m in r.kept else ""]
            for m, v in r.scores.items()
        ]
        widths = [max(len(c[i]) for c in cells) for i in range(4)]
        cells.insert(1, ["-" * w for w in widths])
        lines += [
            "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
            for row in cells
        ]
    best = result.best
    tied = ", ".join(str(m) for m in result.tied[1:])
    lines.append(
        f"best mask: {best} [{best.bitstring}], {metric} "
        f"{result.rungs[-1].scores[best]:.2f} at {result.rungs[-1].episodes} "
        "episodes" + (f" (tied with {tied})" if tied else "")
    )
    lines.append(
        f"training episodes: {result.episodes:,} of {result.episodes_full:,} to train "
        f"every mask to {s['max_episodes']} "
        f"({result.episodes / result.episodes_full:.2f}); this run trained "
        f"{result.trained:,}; runs in {result.root}"
    )
    if choice is not None:
        cheap, ref = choice["cheapest"], choice["best"]
        lines.append(
            f"cheapest mask: {cheap['mask']} [{cheap['bits']}] cost "
            f"{cheap['cost']:g}, {metric} {cheap['value']:.2f}, difference "
            f"{cheap['diff']:+.2f} [{cheap['diff_low']:+.2f}, "
            f"{cheap['diff_high']:+.2f}] (best's cost {ref['cost']:g}); "
            f"rule: {choice['rule']}"
        )
        from tscobs.train.choice import last_front

        front = last_front(choice.get("pareto", []))
        if front:
            lines.append(
                f"Pareto front at {front[0].get('stage', 'the end')} (cost: value): "
                + ", ".join(
                    f"{r['mask']} {r['cost']:g}: {r['value']:.2f}" for r in front
                )
            )
    return "\n".join(lines)


def write_csv(result: HalvingResult, path: str) -> None:
    """The rung table (:meth:`HalvingResult.frame`) as CSV, whole or not at all."""
    with Outputs() as out:
        result.frame().to_csv(out.temp(path), index=False)
