"""A whole validity study: train, score with every scorer, judge each."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import pandas as pd

from tscobs.features import Mask
from tscobs.validity.registry import TRAINED, study_name
from tscobs.validity.runs import Truth, check_runs, ground_truth, train_study
from tscobs.validity.scorers import Judging, Scored, ScorerReport, judge
from tscobs.validity.scoring import (
    Board,
    evaluate_family,
    prepare_scorers,
    relevance_scores,
    score_random_policies,
    score_study,
    scored_masks,
)
from tscobs.validity.settings import (
    Family,
    OneshotScorer,
    StudyExecution,
    StudySettings,
)
from tscobs.validity.transfer import check_transfer, study_groups, transfer_scores

__all__ = [
    "Family",
    "OneshotScorer",
    "Study",
    "StudyExecution",
    "StudySettings",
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


def prepare_study(
    problem: Any, study: StudySettings, execution: StudyExecution | None = None
) -> dict[str, int]:
    """What :func:`run_study` computes for its scorers, and no truth (a blind study).

    The same keys and folders, so a later :func:`run_study` replays it: the
    random-policy rollouts (into the store), the relevance episodes and the
    one-training runs (the metric ranks them; into the study folder). It neither
    trains nor reads the study's runs; the finalists' halving of a one-training
    scorer replays them, so it waits for the judgment. Returns scorer -> episodes
    spent.
    """
    return prepare_scorers(problem, study, execution or StudyExecution())


def run_study(
    problem: Any, study: StudySettings, execution: StudyExecution | None = None
) -> Study:
    """Train every mask (unless ``study.train`` is off), score them, judge every scorer.

    Args:
        problem: the problem trained on (its default family).
        study: the masks, learners, folder, training, truth and scorers
            (:class:`StudySettings`).
        execution: where the random-policy rollouts run and are kept, and who is
            told of the study's progress (:class:`StudyExecution`; default: here, kept
            nowhere).
    """
    execution = execution or StudyExecution()
    check_study(problem, study)  # before any training, as is
    skipped: list[tuple[str, Mask]] = []
    if study.train:
        if execution.replays:
            # A replay that would fail for a missing rollout fails before hours of
            # training, not after (the same reads again below cost nothing).
            scored = scored_masks(problem, study.masks)
            for family in study.families:
                evaluate_family(family, scored, study, execution, quietly=True)
        skipped = train_study(problem, study, on_run=execution.on_run)
    truth = read_truth(study)
    board = score_study(problem, study, execution, truth)
    reports = {
        a: judge_learner(problem, study, board, truth[a], a) for a in study.algos
    }
    return Study(
        study.metric,
        truth,
        {name: dict(s.scores) for name, s in board.items()},
        reports,
        {a: study.training_episodes for a in study.algos},
        tuple(skipped),
    )


def check_study(problem: Any, study: StudySettings) -> None:
    """Refuse transfer folders and study runs that are not this study's.

    Reads settings files only (:func:`check_transfer`, :func:`check_runs`).
    """
    check_transfer(problem, study.studies)
    check_runs(problem, study)


def read_truth(study: StudySettings) -> dict[str, dict[Mask, Truth]]:
    """Per learner, what each mask's finished seeds reached."""
    return {
        a: ground_truth(
            study.root,
            a,
            study.masks,
            metric=study.metric,
            episodes=study.episodes,
            last=study.last,
        )
        for a in study.algos
    }


# -- judging ---------------------------------------------------------------------------


def judge_learner(
    problem: Any,
    study: StudySettings,
    board: Board,
    truth: Mapping[Mask, Truth],
    algo: str,
) -> list[ScorerReport]:
    """Every scorer judged for ``algo`` against its truth (fewer than 3 masks: none)."""
    if len(truth) < 3:
        return []
    judging = Judging(study.direction, study.training_episodes, seed=study.seed)
    return [
        judge(scored, truth, judging)
        for scored in board.values()
        if _judged_for(problem, scored, truth, algo)
    ]


def _judged_for(
    problem: Any, scored: Scored, truth: Mapping[Mask, Truth], algo: str
) -> bool:
    """Whether ``scored`` is judged for ``algo``.

    As its name says (:meth:`tscobs.validity.registry.StudyName.judged_for`), and
    another learner's trained values only once they cover 3 of this one's masks and
    the full space (where its climb starts).
    """
    name = study_name(scored.name)
    if not name.judged_for(algo):
        return False
    if name.pattern is TRAINED:
        other = scored.scores
        return sum(m in other for m in truth) >= 3 and problem.space.all() in other
    return True
