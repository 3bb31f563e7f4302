"""The transfer scorers: what the same learner reached on other studies of the groups.

A mask's score is its trained value in another study folder whose runs observe the
same feature groups (another map, another size of the same env): free where such a
study exists, and a check of how far a mask's value carries from one setting to
another.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import SettingsError
from tscobs.features import Mask
from tscobs.validity.registry import TRANSFER
from tscobs.validity.runs import check_runs, ground_truth
from tscobs.validity.settings import StudyRuns, StudySettings

__all__ = ["check_transfer", "study_groups", "transfer_scores"]


def study_groups(root: str | os.PathLike[str]) -> list[str] | None:
    """The feature groups a study folder's runs observe from (their settings.json).

    ``None`` when no run there has readable settings.
    """
    for settings in sorted(Path(root).glob("*/settings.json")):
        try:
            groups = json.loads(settings.read_text())["config"]["groups"]
        except (OSError, ValueError, KeyError, TypeError):
            continue
        if isinstance(
            groups, (list, dict)
        ):  # traffic: names; GymProblem: name -> indices
            return [str(g) for g in groups]
    return None


def check_transfer(problem: Any, studies: Mapping[str, str | os.PathLike[str]]) -> None:
    """Refuse a transfer study folder that is missing or observes other groups.

    Raises:
        SettingsError: naming the folder and what is wrong with it.
    """
    groups = list(problem.space.groups)
    for root in studies.values():
        if not Path(root).is_dir():
            raise SettingsError(f"--transfer {str(root)!r}: no such study folder")
        theirs = study_groups(root)
        if theirs is not None and theirs != groups:
            raise SettingsError(
                f"--transfer {str(root)!r} observes {'+'.join(theirs)}, not "
                f"{'+'.join(groups)}: its masks are not this problem's"
            )


def transfer_scores(
    problem: Any, study: StudySettings, algo: str
) -> dict[str, dict[Mask, float]]:
    """The transfer scorers: what the same learner reached on other studies' masks.

    ``study.transfer`` maps a name to another study folder whose runs observe the
    same feature groups as ``problem`` (checked from their settings), trained as
    long as this study's and read with its metric and last episodes. Per study, the
    scorer ``trained[ALGO, NAME]`` is the learner's trained value there (oriented so
    that higher is better), over the masks it has trained. With two studies or
    more, ``trained[ALGO, NAME+NAME]`` combines them: per study the masks' ranks
    (average ranks for ties, over the masks every study has), averaged. Ranks, not
    values, so that a map with longer waits does not outvote the others. A study
    with fewer than 3 of the masks trained gives no scorer.

    Raises:
        SettingsError: a study folder does not exist or observes other groups.
    """
    from scipy.stats import rankdata

    sign = study.direction.sign
    masks = study.masks
    check_transfer(problem, study.studies)
    per_study: dict[str, dict[Mask, float]] = {}
    for name, root in study.studies.items():
        theirs = StudyRuns(masks, [algo], root, seeds=(), episodes=study.episodes)
        check_runs(problem, theirs, same_problem=False)
        truth = ground_truth(
            root,
            algo,
            masks,
            metric=study.metric,
            episodes=study.episodes,
            last=study.last,
        )
        if len(truth) >= 3:
            per_study[name] = {m: sign * t.mean for m, t in truth.items()}
    out = {
        TRANSFER.name(learner=algo, studies=name): v for name, v in per_study.items()
    }
    if len(per_study) >= 2:
        common = [m for m in masks if all(m in v for v in per_study.values())]
        if len(common) >= 3:
            ranks = np.mean(
                [rankdata([v[m] for m in common]) for v in per_study.values()],
                axis=0,
            )
            out[TRANSFER.name(learner=algo, studies="+".join(per_study))] = {
                m: float(r) for m, r in zip(common, ranks, strict=True)
            }
    return out
