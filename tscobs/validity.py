"""The validity study: train every mask, the ground truth that scorers are judged by.

A study folder holds one ordinary training run directory per (learner, mask)::

    ROOT/dqn-11011/settings.json, seed-0/log.csv, ...    (tscobs train's layout)

so ``tscobs train ... --run-dir ROOT/dqn-11011`` resumes the same run and
``tscobs curves`` reads it. Masks are trained in a fixed shuffled order, so a study
stopped part way has a sample of masks that is not biased towards any group.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.features import Mask

__all__ = ["run_dir", "study_order", "train_study"]


def run_dir(root: str | os.PathLike[str], algo: str, mask: Mask) -> Path:
    """The run directory of ``algo`` on ``mask`` in the study folder ``root``."""
    return Path(root) / f"{algo}-{mask.bitstring}"


def study_order(masks: Sequence[Mask], seed: int = 0) -> list[Mask]:
    """``masks`` in the study's training order: a permutation fixed by ``seed``.

    The permutation is of the masks sorted by bit string, so it does not depend on
    the order they were given in.
    """
    ordered = sorted(masks, key=lambda m: m.bitstring)
    perm = np.random.default_rng(np.random.SeedSequence([seed, 0x7A11D])).permutation(
        len(ordered)
    )
    return [ordered[int(i)] for i in perm]


def train_study(
    problem: Any,
    masks: Sequence[Mask],
    algos: Sequence[str],
    root: str | os.PathLike[str],
    *,
    seeds: Sequence[int],
    episodes: int,
    problem_name: str | None = None,
    options: Mapping[str, Any] | None = None,
    workers: int = 1,
    on_run: Callable[[str, Mask], None] | None = None,
) -> None:
    """Train every (mask, learner) pair over ``seeds``; finished seeds are skipped.

    Masks go in :func:`study_order`; for each mask every learner in ``algos`` is
    trained before the next mask, so a partial study has whole masks.
    """
    from tscobs.train.runner import make_settings, run_seeds

    for mask in study_order(masks):
        for algo in algos:
            if on_run is not None:
                on_run(algo, mask)
            run_seeds(
                problem,
                mask,
                algo,
                directory=run_dir(root, algo, mask),
                seeds=seeds,
                episodes=episodes,
                settings=make_settings(algo),
                workers=workers,
                problem_name=problem_name,
                options=options,
            )
