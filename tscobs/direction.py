"""Whether a metric is better high or low: the package's one definition.

Every place that ranks masks by a metric (training summaries, halving, the
one-training scorer, the validity studies, transfer) asks :class:`Direction`
instead of recomputing a sign from a table.
"""

from __future__ import annotations

import enum

__all__ = ["HIGHER_IS_BETTER", "Direction"]

HIGHER_IS_BETTER: dict[str, bool] = {
    "return": True,
    "delay": False,
    "waiting_time": False,
    "trip_time": False,
    "queue": False,
}
"""The metrics a mask can be judged by, and their direction."""


class Direction(enum.Enum):
    """A metric's direction; its value is the sign that makes larger better."""

    HIGHER = 1.0
    LOWER = -1.0

    @classmethod
    def of(cls, metric: str) -> Direction:
        """The direction of one of :data:`HIGHER_IS_BETTER`'s metrics.

        Raises:
            KeyError: a metric with no direction (steps, loss).
        """
        return cls.HIGHER if HIGHER_IS_BETTER[metric] else cls.LOWER

    @classmethod
    def higher_if(cls, higher_is_better: bool) -> Direction:
        """From a ``higher_is_better`` flag."""
        return cls.HIGHER if higher_is_better else cls.LOWER

    @property
    def sign(self) -> float:
        """+1 where higher is better, -1 where lower is.

        ``sign * value`` is then larger for a better value.
        """
        return self.value
