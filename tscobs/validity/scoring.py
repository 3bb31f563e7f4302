"""Every scorer's scores of a study's masks, and what each cost.

:func:`score_study` asks each kind of scorer in turn (random-policy families, short
training, relevance, mask size, another learner's and another study's trained
values, one training and its finalists' halving) and returns them in that order, the
order a study reports them in. :func:`prepare_scorers` runs what they need without
reading the truth.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.direction import Direction
from tscobs.errors import NotStoredError
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.validity.registry import (
    FEWER_GROUPS,
    MEAN,
    MORE_GROUPS,
    RELEVANCE,
    SHORT,
    TAIL,
    TRAINED,
)
from tscobs.validity.runs import Truth, run_dir, short_training, training_order
from tscobs.validity.scorers import (
    Scored,
    observed_indices,
    relevance,
    uniform_rollouts,
)
from tscobs.validity.settings import (
    Family,
    OneshotScorer,
    StudyExecution,
    StudySettings,
)
from tscobs.validity.transfer import transfer_scores

__all__ = [
    "RELEVANCE_VERSION",
    "evaluate_family",
    "one_training",
    "prepare_scorers",
    "relevance_scores",
    "score_random_policies",
    "score_study",
    "scored_masks",
]

Board = dict[str, Scored]
"""Scorer name -> its scores, in the order the scorers were asked."""


def score_study(
    problem: Any,
    study: StudySettings,
    execution: StudyExecution,
    truth: Mapping[str, Mapping[Mask, Truth]],
) -> Board:
    """Every scorer of ``study``, by name, in the order a study reports them."""
    board: Board = {}
    for family in study.families:
        _add(board, _random_policy_scorers(problem, study, execution, family))
    _add(board, _short_training_scorers(study))
    if study.relevance_episodes > 0:
        values = relevance_scores(
            problem, study.masks, study.relevance_episodes, study.seed, study.root
        )
        _add(board, [Scored(RELEVANCE.name(), values, study.relevance_episodes)])
    _add(board, _group_scorers(study.masks))
    _add(board, _trained_scorers(study, truth))
    for algo in study.algos:
        for name, values in transfer_scores(problem, study, algo).items():
            _add(board, [Scored(name, values, 0)])
    for algo in study.algos:
        for spec in study.oneshot:
            _add(board, _one_training_scorers(problem, study, execution, algo, spec))
    return board


def _add(board: Board, scored: Sequence[Scored]) -> None:
    for s in scored:
        board[s.name] = s


def prepare_scorers(
    problem: Any, study: StudySettings, execution: StudyExecution
) -> dict[str, int]:
    """What the scorers need, and no truth: returns scorer -> episodes spent.

    The random-policy rollouts (into the store), the relevance episodes and the
    one-training runs (into the study folder). The finalists' halving of a
    one-training scorer replays the study's runs, so it waits for the judgment.
    """
    scored = scored_masks(problem, study.masks)
    spent: dict[str, int] = {}
    for family in study.families:
        evaluate_family(family, scored, study, execution)
        spent[TAIL.name(label=family.label)] = len(scored) * family.budget
    if study.relevance_episodes > 0:
        relevance_scores(
            problem, study.masks, study.relevance_episodes, study.seed, study.root
        )
        spent[RELEVANCE.name()] = study.relevance_episodes
    for algo in study.algos:
        for spec in study.oneshot:
            result = one_training(problem, study, execution, algo, spec)
            spent[spec.name(algo)] = result.cost
    return spent


# -- random policies -------------------------------------------------------------------


def scored_masks(problem: Any, masks: Sequence[Mask]) -> list[Mask]:
    """The masks random policies score: the study's and their untrainable neighbours.

    Random policies need no training: their climb may also reach a mask the learners
    cannot train on (the empty mask of traffic), so every mask of the space that is
    a neighbour of the study's is scored.
    """
    return list(dict.fromkeys([*masks, *_untrainable_neighbours(problem, masks)]))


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


def evaluate_family(
    family: Family,
    masks: Sequence[Mask],
    study: StudySettings,
    execution: StudyExecution,
    *,
    quietly: bool = False,
) -> dict[Mask, Any]:
    """One family's evaluations of ``masks`` (from the store where it holds them).

    ``quietly``: without progress and at the default batch size, as the replay that
    checks the store before training does.
    """
    from tscobs.engine.budget import DEFAULT_BATCH, Budget
    from tscobs.engine.evaluation import evaluate_many
    from tscobs.engine.settings import Runtime

    batch = None if quietly else study.batch_size
    return evaluate_many(
        family.problem,
        dict.fromkeys(masks, family.n_policies),
        Budget(
            n_rollouts=family.n_rollouts,
            seed=study.seed,
            tail=family.tail,
            batch_size=DEFAULT_BATCH if batch is None else batch,
        ),
        runtime=Runtime(
            executor=execution.executor,
            store=execution.store,
            progress=None if quietly else execution.progress,
            cut=study.cut,  # off: the mean scorer needs every policy's whole return
        ),
    )


def score_random_policies(
    evaluations: Mapping[Mask, Any], label: str
) -> dict[str, dict[Mask, float]]:
    """The random-policy scorers of one family's evaluations: tail mean and mean."""
    return {
        TAIL.name(label=label): {
            m: float(ev.tail_mean) for m, ev in evaluations.items()
        },
        MEAN.name(label=label): {
            m: float(np.mean(ev.policy_means)) for m, ev in evaluations.items()
        },
    }


def _random_policy_scorers(
    problem: Any, study: StudySettings, execution: StudyExecution, family: Family
) -> list[Scored]:
    """One family's tail (with its own climb) and, unless cut, its mean scorer."""
    scored = scored_masks(problem, study.masks)
    evaluations = evaluate_family(family, scored, study, execution)
    # Every mask it scored, the untrainable neighbours too; a cut episode counts as
    # a whole one.
    cost = len(scored) * family.budget
    climb = _tail_climb(problem, family, study.seed, evaluations)
    tail, mean = TAIL.name(label=family.label), MEAN.name(label=family.label)
    return [
        Scored(name, values, cost, climb if name == tail else None)
        for name, values in score_random_policies(evaluations, family.label).items()
        if not (study.cut and name == mean)
    ]


def _tail_climb(
    problem: Any, family: Family, seed: int, evaluations: Mapping[Mask, Any]
) -> Mask | None:
    """The mask the paper's Hill Climbing returns on these evaluations, if any.

    ``None`` where the full space is not evaluated, or where the climb leaves the
    study's masks (a ``--masks`` subset): the tail is then judged by the greedy
    climb on its scores within them, as point scorers are.
    """
    from tscobs.engine.budget import Budget
    from tscobs.engine.evaluator import Evaluator
    from tscobs.engine.search import hill_climb
    from tscobs.engine.settings import Runtime

    if problem.space.all() not in evaluations:
        return None
    budget = Budget(family.n_policies, family.n_rollouts, seed, family.tail)
    try:
        with Evaluator(
            family.problem, budget, Runtime(executor="stored"), known=evaluations
        ) as ev:
            climb = hill_climb(ev, "all")
    except NotStoredError:
        return None
    return climb.best


# -- what the study's runs and other studies say ---------------------------------------


def _short_training_scorers(study: StudySettings) -> list[Scored]:
    """``short-K[LEARNER]``: the metric early in training, K <= the episodes."""
    sign = study.direction.sign
    out = []
    for k in study.short:
        if k > study.episodes:
            continue
        for algo in study.algos:
            values = short_training(
                study.root,
                algo,
                study.masks,
                metric=study.metric,
                k=k,
                episodes=study.episodes,
            )
            oriented = {m: sign * v for m, v in values.items()}
            cost = len(study.masks) * len(study.seeds) * k
            out.append(Scored(SHORT.name(k=k, learner=algo), oriented, cost))
    return out


def _group_scorers(masks: Sequence[Mask]) -> list[Scored]:
    """Mask size, both ways: free baselines."""
    return [
        Scored(FEWER_GROUPS.name(), {m: -float(len(m)) for m in masks}, 0),
        Scored(MORE_GROUPS.name(), {m: float(len(m)) for m in masks}, 0),
    ]


def _trained_scorers(
    study: StudySettings, truth: Mapping[str, Mapping[Mask, Truth]]
) -> list[Scored]:
    """``trained[LEARNER]``: another learner's trained ranking, as a scorer.

    How far one learner's answer carries to another bounds what any learner-blind
    score can do for both. Its cost: that learner's training.
    """
    sign = study.direction.sign
    return [
        Scored(
            TRAINED.name(learner=b),
            {m: sign * t.mean for m, t in truth[b].items()},
            study.training_episodes,
        )
        for b in (study.algos if len(study.algos) > 1 else ())
    ]


# -- relevance -------------------------------------------------------------------------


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
    kept = _kept_relevance(path, key, episodes)
    missing = [m for m in masks if m.bitstring not in kept]
    if missing:
        data = uniform_rollouts(problem, episodes, seed)
        for m in missing:
            kept[m.bitstring] = float(relevance(data, observed_indices(problem, m)))
        if path is not None:
            record = {
                "fingerprint": key,
                "version": RELEVANCE_VERSION,
                "problem": problem.name,
                "seed": seed,
                "episodes": episodes,
                "scores": dict(sorted(kept.items())),
            }
            path.parent.mkdir(parents=True, exist_ok=True)
            with Outputs() as out:  # whole or not at all
                out.temp(path).write_text(json.dumps(record, indent=2) + "\n")
    return {m: kept[m.bitstring] for m in masks}


def _kept_relevance(path: Path | None, key: str, episodes: int) -> dict[str, float]:
    """The scores a relevance file holds, bit string -> score (none: empty).

    A file of another fingerprint, budget or version, or one that cannot be read,
    holds none: they are made again.
    """
    if path is None or not path.is_file():
        return {}
    try:
        saved = json.loads(path.read_text())
        if (
            saved.get("fingerprint") == key
            and saved.get("episodes") == episodes
            and saved.get("version") == RELEVANCE_VERSION
        ):
            return {str(b): float(v) for b, v in saved["scores"].items()}
    except (ValueError, KeyError, TypeError, AttributeError):
        pass
    return {}


# -- one training, and its finalists' halving ------------------------------------------


def one_training(
    problem: Any,
    study: StudySettings,
    execution: StudyExecution,
    algo: str,
    spec: OneshotScorer,
) -> Any:
    """The one-training scorer's run, in ``root/oneshot/ALGO-E`` (resumed)."""
    from tscobs.executors import StoredOnly
    from tscobs.train.oneshot import oneshot
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Execution, Learner, Oneshot

    # Evaluations run on the study's runner; a replay (stored) runs them here.
    stored = isinstance(execution.executor, StoredOnly)
    run = Oneshot(
        Learner(algo, make_settings(algo)),
        episodes=spec.episodes,
        eval_episodes=spec.eval_episodes,
        seed=study.seed,
        metric=study.metric,
        higher_is_better=study.direction is Direction.HIGHER,
        record=study.record,
        execution=Execution(None if stored else execution.executor),
    )
    root = Path(study.root) / "oneshot" / f"{algo}-{spec.episodes}"
    return oneshot(problem, training_order(problem, study.masks), run, root)


def _one_training_scorers(
    problem: Any,
    study: StudySettings,
    execution: StudyExecution,
    algo: str,
    spec: OneshotScorer,
) -> list[Scored]:
    """``oneshot[LEARNER, E=.., k=..]``, and with finalists, their halving's choice."""
    result = one_training(problem, study, execution, algo, spec)
    out = [Scored(spec.name(algo), result.scores(), result.cost)]
    if spec.finalists:
        finalists = result.ranked()[: spec.finalists]
        chosen, spent = _halve_finalists(problem, study, algo, finalists)
        # A choice, not a ranking: the chosen mask first, the rest as the shared
        # network ranked them.
        values = dict(result.scores())
        values[chosen] = max(values.values()) + 1.0
        out.append(Scored(spec.halving_name(algo), values, result.cost + spent, chosen))
    return out


def _halve_finalists(
    problem: Any, study: StudySettings, algo: str, finalists: Sequence[Mask]
) -> tuple[Mask, int]:
    """Successive halving among the finalists, replayed on the study's own runs.

    The study's runs are the full runs a halving's rungs are prefixes of, so the
    halving is replayed on a copy of their logs (nothing is trained, the committed
    folder is not touched), with the schedule validated for the problem
    (:data:`tscobs.train.halving.VALIDATED`). Returns the chosen mask and the
    episodes the halving costs (what it would have trained).
    """
    from tscobs.train.halving import successive_halving, validated_schedule
    from tscobs.train.runner import make_settings
    from tscobs.train.settings import Halving, Learner

    if len(finalists) == 1:
        return finalists[0], 0
    min_episodes, eta = validated_schedule(problem, algo, study.episodes)
    halving = Halving(
        Learner(algo, make_settings(algo)),
        min_episodes=min_episodes,
        max_episodes=study.episodes,
        eta=eta,
        seeds=study.seeds,
        metric=study.metric,
        record=study.record,
    )
    with tempfile.TemporaryDirectory() as scratch:
        _copy_logs(study.root, algo, finalists, scratch)
        result = successive_halving(problem, list(finalists), halving, scratch)
    return result.best, result.episodes


def _copy_logs(
    root: str | os.PathLike[str], algo: str, masks: Sequence[Mask], scratch: str
) -> None:
    """Copy the runs' settings and seed logs (no checkpoint) into ``scratch``."""
    for m in masks:
        source = run_dir(root, algo, m)
        for path in [source / "settings.json", *sorted(source.glob("seed-*/log.csv"))]:
            if path.is_file():
                dest = Path(scratch) / path.relative_to(Path(root))
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, dest)
