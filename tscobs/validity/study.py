"""A whole validity study: train, score with every scorer, judge each."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tscobs.direction import Direction
from tscobs.errors import NotStoredError, UnknownNameError
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.validity.runs import (
    HIGHER_IS_BETTER,
    Truth,
    check_runs,
    ground_truth,
    run_dir,
    short_training,
    train_study,
    training_order,
)
from tscobs.validity.scorers import (
    ScorerReport,
    judge,
    observed_indices,
    relevance,
    uniform_rollouts,
)
from tscobs.validity.transfer import check_transfer, study_groups, transfer_scores

__all__ = [
    "Family",
    "Study",
    "prepare_study",
    "relevance_scores",
    "run_study",
    "score_random_policies",
    "study_groups",
    "transfer_scores",
]


# -- a whole study ---------------------------------------------------------------------


@dataclass(frozen=True)
class Study:
    """A validity study's results: per learner, the truth and every scorer's report.

    Attributes:
        metric: the metric masks are judged by.
        truth: learner -> mask -> :class:`Truth`.
        scores: scorer -> mask -> score (higher = predicted better).
        reports: learner -> the scorers' :class:`ScorerReport` s.
        training_episodes: learner -> episodes of training every mask.
    """

    metric: str
    truth: dict[str, dict[Mask, Truth]]
    scores: dict[str, dict[Mask, float]]
    reports: dict[str, list[ScorerReport]]
    training_episodes: dict[str, int]
    skipped: tuple[tuple[str, Mask], ...] = ()
    """(learner, mask) runs left to another process training them (not judged)."""

    def to_frame(self) -> pd.DataFrame:
        """One row per (learner, scorer)."""
        return pd.DataFrame.from_records(
            [
                {"learner": algo, **r.to_dict()}
                for algo, rs in self.reports.items()
                for r in rs
            ]
        )

    def truth_frame(self) -> pd.DataFrame:
        """One row per (learner, mask): the trained mean, its interval and seeds."""
        rows = []
        for algo, masks in self.truth.items():
            for mask, t in sorted(masks.items(), key=lambda kv: kv[0].bitstring):
                low, high = t.interval()
                rows.append(
                    {
                        "learner": algo,
                        "mask": str(mask),
                        "bits": mask.bitstring,
                        self.metric: t.mean,
                        "ci_low": low,
                        "ci_high": high,
                        "seeds": len(t.seeds),
                    }
                )
        return pd.DataFrame.from_records(rows)


def score_random_policies(
    evaluations: Mapping[Mask, Any], label: str
) -> dict[str, dict[Mask, float]]:
    """The random-policy scorers of one family's evaluations: tail mean and mean."""
    return {
        f"tail[{label}]": {m: float(ev.tail_mean) for m, ev in evaluations.items()},
        f"mean[{label}]": {
            m: float(np.mean(ev.policy_means)) for m, ev in evaluations.items()
        },
    }


def _untrainable_neighbours(problem: Any, masks: Sequence[Mask]) -> list[Mask]:
    """The masks of the space the problem cannot train on next to one of ``masks``."""
    from tscobs.validity.runs import trainable

    every = problem.space.masks()
    can = set(trainable(problem, every))
    left_out = [m for m in every if m not in can]
    chosen = set(masks)
    return [
        m
        for m in left_out
        if any(len(set(m.groups) ^ set(n.groups)) == 1 for n in chosen)
    ]


RELEVANCE_VERSION = 1
"""Bumped when the relevance score or its rollouts change: older files are ignored."""


def relevance_scores(
    problem: Any,
    masks: Sequence[Mask],
    episodes: int,
    seed: int,
    root: str | os.PathLike[str] | None = None,
) -> dict[Mask, float]:
    """The relevance score of every mask, kept in the study folder ``root``.

    The uniform-random rollouts behind it cost ``episodes`` episodes (minutes on a
    traffic map), so the scores are written to ``root/relevance-FINGERPRINT.json``
    (the fingerprint of the problem, the seed and the episodes) and read back by a
    later study; the rollouts are made again only for a mask the file lacks.
    """
    from tscobs.fingerprint import problem_fingerprint

    key = problem_fingerprint(problem, seed)
    name = f"relevance-{key[:16]}-{episodes}.json"
    path = None if root is None else Path(root) / name
    kept: dict[str, float] = {}
    if path is not None and path.is_file():
        try:
            saved = json.loads(path.read_text())
            if (
                saved.get("fingerprint") == key
                and saved.get("episodes") == episodes
                and saved.get("version") == RELEVANCE_VERSION
            ):
                kept = {str(b): float(v) for b, v in saved["scores"].items()}
        except (ValueError, KeyError, TypeError, AttributeError):
            kept = {}  # unreadable: made again below
    missing = [m for m in masks if m.bitstring not in kept]
    if missing:
        data = uniform_rollouts(problem, episodes, seed)
        for m in missing:
            kept[m.bitstring] = float(relevance(data, observed_indices(problem, m)))
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            record = {
                "fingerprint": key,
                "version": RELEVANCE_VERSION,
                "problem": problem.name,
                "seed": seed,
                "episodes": episodes,
                "scores": dict(sorted(kept.items())),
            }
            with Outputs() as out:  # whole or not at all
                out.temp(path).write_text(json.dumps(record, indent=2) + "\n")
    return {m: kept[m.bitstring] for m in masks}


def _halve_finalists(
    problem: Any,
    finalists: Sequence[Mask],
    algo: str,
    root: str | os.PathLike[str],
    *,
    seeds: Sequence[int],
    episodes: int,
    metric: str,
    problem_name: str | None,
    options: Mapping[str, Any] | None,
) -> tuple[Mask, int]:
    """Successive halving among the finalists, replayed on the study's own runs.

    The study's runs are the full runs a halving's rungs are prefixes of, so the
    halving is replayed on a copy of their logs (nothing is trained, the committed
    folder is not touched), with the schedule validated for the problem
    (:data:`tscobs.train.halving.VALIDATED`). Returns the chosen mask and the
    episodes the halving costs (what it would have trained).
    """
    import shutil

    from tscobs.train.halving import successive_halving, validated_schedule
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Halving, Learner, ProblemRecord

    if len(finalists) == 1:
        return finalists[0], 0
    min_episodes, eta = validated_schedule(problem, algo, episodes)
    with tempfile.TemporaryDirectory() as scratch:
        for m in finalists:
            source = run_dir(root, algo, m)
            for path in [
                source / "settings.json",
                *sorted(source.glob("seed-*/log.csv")),
            ]:
                if path.is_file():
                    dest = Path(scratch) / path.relative_to(Path(root))
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(path, dest)
        halving = Halving(
            Learner(algo, make_settings(algo)),
            min_episodes=min_episodes,
            max_episodes=episodes,
            eta=eta,
            seeds=seeds,
            metric=metric,
            record=ProblemRecord(problem_name, options or {}),
        )
        result = successive_halving(problem, list(finalists), halving, scratch)
    return result.best, result.episodes


@dataclass(frozen=True)
class Family:
    """A random-policy family to score masks with: its problem and budget.

    Attributes:
        label: how the scorer is named, e.g. ``softmax T=50, 500 x 1``.
        problem: the problem with that family's options.
        n_policies: policies per mask.
        n_rollouts: rollouts per policy.
        tail: the tail fraction.
    """

    label: str
    problem: Any
    n_policies: int
    n_rollouts: int
    tail: float


def _one_training(
    problem: Any,
    masks: Sequence[Mask],
    algo: str,
    root: str | os.PathLike[str],
    episodes: int,
    eval_episodes: int,
    *,
    seed: int,
    metric: str,
    problem_name: str | None,
    options: Mapping[str, Any] | None,
    executor: Any,
) -> Any:
    """The one-training scorer's run, in ``root/oneshot/ALGO-E`` (resumed)."""
    from tscobs.executors import StoredOnly
    from tscobs.train.oneshot import oneshot as one_training
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Execution, Learner, Oneshot, ProblemRecord

    study = Oneshot(
        Learner(algo, make_settings(algo)),
        episodes=episodes,
        eval_episodes=eval_episodes,
        seed=seed,
        metric=metric,
        higher_is_better=HIGHER_IS_BETTER[metric],
        record=ProblemRecord(problem_name, options or {}),
        # Evaluations run on the study's runner; a replay (stored) runs them here.
        execution=Execution(None if isinstance(executor, StoredOnly) else executor),
    )
    return one_training(
        problem,
        training_order(problem, masks),
        study,
        Path(root) / "oneshot" / f"{algo}-{episodes}",
    )


def prepare_study(
    problem: Any,
    masks: Sequence[Mask],
    algos: Sequence[str],
    root: str | os.PathLike[str],
    *,
    families: Sequence[Family] = (),
    relevance_episodes: int = 100,
    seed: int = 0,
    executor: Any = None,
    store: Any = None,
    problem_name: str | None = None,
    options: Mapping[str, Any] | None = None,
    metric: str = "return",
    progress: Any = None,
    cut: bool = False,
    oneshot: Sequence[tuple[int, ...]] = (),
    batch_size: int | None = None,
) -> dict[str, int]:
    """What :func:`run_study` computes for its scorers, and no truth (a blind study).

    The same keys and folders, so a later :func:`run_study` replays it: the
    random-policy rollouts (into ``store``), the relevance episodes and the
    one-training runs (``metric`` ranks them; into ``root``). It neither trains nor
    reads the study's runs; the finalists' halving of a one-training scorer replays
    them, so it waits for the judgment. Returns scorer -> episodes spent.
    """
    from tscobs.engine.evaluation import evaluate_many

    scored = list(dict.fromkeys([*masks, *_untrainable_neighbours(problem, masks)]))
    spent: dict[str, int] = {}
    for family in families:
        evaluate_many(
            family.problem,
            dict.fromkeys(scored, family.n_policies),
            family.n_rollouts,
            seed,
            family.tail,
            executor=executor,
            store=store,
            progress=progress,
            cut=cut,
            batch_size=batch_size,
        )
        budget = family.n_policies * family.n_rollouts
        spent[f"tail[{family.label}]"] = len(scored) * budget
    if relevance_episodes > 0:
        relevance_scores(problem, masks, relevance_episodes, seed, root)
        spent["relevance"] = relevance_episodes
    for a in algos:
        for spec in oneshot:
            result = _one_training(
                problem,
                masks,
                a,
                root,
                spec[0],
                spec[1],
                seed=seed,
                metric=metric,
                problem_name=problem_name,
                options=options,
                executor=executor,
            )
            spent[f"oneshot[{a}, E={spec[0]}, k={spec[1]}]"] = result.cost
    return spent


def run_study(
    problem: Any,
    masks: Sequence[Mask],
    algos: Sequence[str],
    root: str | os.PathLike[str],
    *,
    seeds: Sequence[int],
    episodes: int,
    last: int,
    metric: str,
    families: Sequence[Family] = (),
    relevance_episodes: int = 100,
    short: Sequence[int] = (5, 10, 20),
    seed: int = 0,
    executor: Any = None,
    store: Any = None,
    train: bool = True,
    problem_name: str | None = None,
    options: Mapping[str, Any] | None = None,
    workers: int = 1,
    on_run: Callable[[str, Mask], None] | None = None,
    progress: Any = None,
    cut: bool = False,
    transfer: Mapping[str, str | os.PathLike[str]] | None = None,
    oneshot: Sequence[tuple[int, ...]] = (),
    batch_size: int | None = None,
) -> Study:
    """Train every mask (unless ``train`` is off), score them, judge every scorer.

    Args:
        problem: the problem trained on (its default family).
        masks: the masks of the study.
        algos: the learners.
        root: the study folder.
        seeds: the training seeds per mask and learner.
        episodes: the training episodes per seed.
        last: episodes at the end of training that the truth averages.
        metric: ``return``, or for traffic ``waiting_time`` or ``delay``.
        families: random-policy families to score with (their evaluations come from
            ``store`` where it holds them).
        relevance_episodes: uniform-random episodes of the relevance scorer (0: none).
        short: the k of the short-training scorers (k <= episodes).
        seed: the scorers' experiment seed.
        executor: where the random-policy rollouts run.
        store: the result store that keeps them.
        train: train what is missing first; off, only finished seeds count.
        problem_name: the name recorded in the run directories' settings.
        options: the problem options recorded there.
        workers: seeds trained at once.
        on_run: called with (learner, mask) before each training run.
        progress: called with the random-policy rollouts finished.
        cut: cut the random policies' hopeless episodes (for problems whose rewards
            are never positive). Their tails are exact under cutting but their
            means are not, so the families' ``mean[...]`` scorers are left out.
        transfer: other studies of the same feature groups, name -> study folder:
            each gives the scorer ``trained[LEARNER, NAME]``, the same learner's
            trained values there (free: already paid for), and with two or more,
            ``trained[LEARNER, NAME+NAME]``, the mean of their ranks
            (:func:`transfer_scores`).
        oneshot: (episodes, evaluation episodes[, finalists]): per learner, the
            scorer ``oneshot[LEARNER, E=.., k=..]``, one mask-conditioned training
            of E episodes that scores every mask (:mod:`tscobs.train.oneshot`), in
            ``root/oneshot/LEARNER-E``; its cost is E plus k per mask. With
            finalists M, also the choice of successive halving among its M best
            masks (:func:`_halve_finalists`), its cost added.
        batch_size: policies per rollout task (does not change the numbers; a
            smaller one loses less to a stop).
    """
    from tscobs.engine.evaluation import evaluate_many
    from tscobs.engine.search import hill_climb

    if metric not in HIGHER_IS_BETTER:
        raise UnknownNameError(
            f"unknown metric {metric!r}; valid: {', '.join(HIGHER_IS_BETTER)}"
        )
    check_transfer(problem, transfer or {})  # before any training, as is:
    check_runs(
        problem,
        masks,
        algos,
        root,
        episodes=episodes,
        problem_name=problem_name,
        options=options,
    )
    scored = list(dict.fromkeys([*masks, *_untrainable_neighbours(problem, masks)]))
    from tscobs.executors import StoredOnly

    if train and (executor == "stored" or isinstance(executor, StoredOnly)):
        # A replay that would fail for a missing rollout fails before hours of
        # training, not after (the same reads again below cost nothing).
        from tscobs.engine.evaluation import evaluate_many as replay

        for family in families:
            replay(
                family.problem,
                dict.fromkeys(scored, family.n_policies),
                family.n_rollouts,
                seed,
                family.tail,
                executor=executor,
                store=store,
                cut=cut,
            )
    skipped: list[tuple[str, Mask]] = []
    if train:
        skipped = train_study(
            problem,
            masks,
            algos,
            root,
            seeds=seeds,
            episodes=episodes,
            problem_name=problem_name,
            options=options,
            workers=workers,
            on_run=on_run,
        )
    truth = {
        a: ground_truth(root, a, masks, metric=metric, episodes=episodes, last=last)
        for a in algos
    }
    scores: dict[str, dict[Mask, float]] = {}
    cost: dict[str, int] = {}
    climbs: dict[str, Mask] = {}
    # Random policies need no training: their climb may also reach a mask the
    # learners cannot train on (the empty mask of traffic), so every mask of the
    # space that is a neighbour of the study's is scored.
    for family in families:
        evaluations = evaluate_many(
            family.problem,
            dict.fromkeys(scored, family.n_policies),
            family.n_rollouts,
            seed,
            family.tail,
            executor=executor,
            store=store,
            progress=progress,
            cut=cut,  # off: the mean scorer needs every policy's whole return
            batch_size=batch_size,
        )
        for name, values in score_random_policies(evaluations, family.label).items():
            if cut and name.startswith("mean["):
                continue
            scores[name] = values
            # Every mask it scored, the untrainable neighbours too; a cut episode
            # counts as a whole one.
            cost[name] = len(scored) * family.n_policies * family.n_rollouts
        if problem.space.all() in evaluations:
            try:
                climb = hill_climb(
                    family.problem,
                    "all",
                    n_policies=family.n_policies,
                    n_rollouts=family.n_rollouts,
                    seed=seed,
                    tail=family.tail,
                    executor="stored",
                    known=evaluations,
                )
            except NotStoredError:
                # It left the study's masks (a --masks subset): its climb is then
                # the greedy one on its scores within them, as for point scorers.
                pass
            else:
                climbs[f"tail[{family.label}]"] = climb.best
    for k in short:
        if k > episodes:
            continue
        for a in algos:
            name = f"short-{k}[{a}]"
            values = short_training(
                root, a, masks, metric=metric, k=k, episodes=episodes
            )
            sign = Direction.of(metric).sign
            scores[name] = {m: sign * v for m, v in values.items()}
            cost[name] = len(masks) * len(seeds) * k
    if relevance_episodes > 0:
        scores["relevance"] = relevance_scores(
            problem, masks, relevance_episodes, seed, root
        )
        cost["relevance"] = relevance_episodes
    scores["groups (fewer first)"] = {m: -float(len(m)) for m in masks}
    cost["groups (fewer first)"] = 0
    scores["groups (more first)"] = {m: float(len(m)) for m in masks}
    cost["groups (more first)"] = 0
    training = {a: len(masks) * len(seeds) * episodes for a in algos}
    # Another learner's trained ranking, as a scorer: how far one learner's answer
    # carries to another bounds what any learner-blind score can do for both.
    sign = Direction.of(metric).sign
    for b in algos if len(algos) > 1 else ():
        scores[f"trained[{b}]"] = {m: sign * t.mean for m, t in truth[b].items()}
        cost[f"trained[{b}]"] = training[b]

    for a in algos:
        for name, values in transfer_scores(
            problem,
            masks,
            a,
            transfer or {},
            metric=metric,
            episodes=episodes,
            last=last,
        ).items():
            scores[name] = values
            cost[name] = 0

    for a in algos:
        for spec in oneshot:
            e, k = spec[0], spec[1]
            finalists = spec[2] if len(spec) > 2 else 0
            result = _one_training(
                problem,
                masks,
                a,
                root,
                e,
                k,
                seed=seed,
                metric=metric,
                problem_name=problem_name,
                options=options,
                executor=executor,
            )
            scores[f"oneshot[{a}, E={e}, k={k}]"] = result.scores()
            cost[f"oneshot[{a}, E={e}, k={k}]"] = result.cost
            if finalists:
                name = f"oneshot[{a}, E={e}, k={k}] + halving of {finalists}"
                chosen, spent = _halve_finalists(
                    problem,
                    result.ranked()[:finalists],
                    a,
                    root,
                    seeds=seeds,
                    episodes=episodes,
                    metric=metric,
                    problem_name=problem_name,
                    options=options,
                )
                # A choice, not a ranking: the chosen mask first, the rest as the
                # shared network ranked them.
                values = dict(result.scores())
                values[chosen] = max(values.values()) + 1.0
                scores[name] = values
                cost[name] = result.cost + spent
                climbs[name] = chosen

    def judged(name: str, a: str) -> bool:
        if name.startswith("oneshot["):
            return name.startswith(f"oneshot[{a}, ")
        if name.startswith("short-"):
            return name.endswith(f"[{a}]")
        if name.startswith("trained[") and ", " in name:
            return name.startswith(f"trained[{a}, ")
        if name.startswith("trained["):
            # Another learner's, once it covers 3 of this one's masks and the full
            # space (where its climb starts).
            other = scores[name]
            return (
                name != f"trained[{a}]"
                and sum(m in other for m in truth[a]) >= 3
                and problem.space.all() in other
            )
        return True

    reports: dict[str, list[ScorerReport]] = {}
    for a in algos:
        if len(truth[a]) < 3:
            reports[a] = []
            continue
        reports[a] = [
            judge(
                name,
                values,
                truth[a],
                higher_is_better=HIGHER_IS_BETTER[metric],
                episodes=cost[name],
                training_episodes=training[a],
                climb=climbs.get(name),
                seed=seed,
            )
            for name, values in scores.items()
            if judged(name, a)
        ]
    return Study(metric, truth, scores, reports, training, tuple(skipped))
