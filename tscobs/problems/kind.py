"""What kind a problem is, and what its episodes report besides the return.

The validity studies group problems by kind (traffic, gridworld, paddle, ...): the
default scorer and the trust figures of ``search`` are per kind
(:mod:`tscobs.validity.trust`).
"""

from __future__ import annotations

from typing import Any

__all__ = ["episode_metrics", "problem_kind"]


def problem_kind(problem: Any) -> str:
    """The kind of problem the validity studies are grouped by.

    A problem's ``kind`` where it declares one (every traffic problem: ``traffic``),
    else its name up to the first ``-`` (``gridworld``, ``paddle``, a Gym id's stem).
    """
    declared = getattr(problem, "kind", None)
    return str(declared) if declared else str(problem.name).split("-")[0]


def episode_metrics(problem: Any) -> tuple[str, ...]:
    """The episode metrics besides the return that the problem's training logs hold.

    Declared by the problem as ``episode_metrics`` (traffic: delay, waiting time, trip
    time, queue); none for a plain Gymnasium env.
    """
    return tuple(getattr(problem, "episode_metrics", ()))
