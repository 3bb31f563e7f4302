"""Multiple-comparison corrections of the p-values one search step makes.

:func:`adjust` corrects a family of p-values (Holm's step-down by default), so that
rejecting where the adjusted value is below alpha keeps the family-wise error rate at
alpha.
"""

from __future__ import annotations

from collections.abc import Sequence

from tscobs.errors import UnknownNameError, unknown

__all__ = ["CORRECTIONS", "adjust", "check_correction"]

CORRECTIONS = ("holm", "bonferroni", "none")
"""Multiple-comparison corrections for one search step's p-values."""


def check_correction(correction: str) -> None:
    """Raise an UnknownNameError unless ``correction`` is in :data:`CORRECTIONS`."""
    if correction not in CORRECTIONS:
        raise UnknownNameError(unknown("correction", correction, CORRECTIONS))


def adjust(p_values: Sequence[float], correction: str = "holm") -> list[float]:
    """Adjusted p-values of one family of comparisons (e.g. one search step's).

    ``holm``: Holm's step-down (sorted p_(1) <= ... <= p_(m) get
    ``max_{j <= i} min(1, (m - j + 1) p_(j))``); ``bonferroni``: ``min(1, m p)``;
    ``none``: as given. Rejecting where the adjusted value is below alpha keeps the
    family-wise error rate at alpha. Ties keep their given order.
    """
    check_correction(correction)
    p = [float(v) for v in p_values]
    m = len(p)
    if correction == "none" or m == 0:
        return p
    if correction == "bonferroni":
        return [min(1.0, m * v) for v in p]
    order = sorted(range(m), key=lambda i: (p[i], i))
    out = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out
