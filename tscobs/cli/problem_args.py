"""The problem as a command line names it, read once: :class:`ProblemArgs`.

A command's PROBLEM argument, its ``-o KEY=VALUE`` options, ``--variant`` and
``--controlled`` travel together from the command line to wherever the problem is
built or recorded; this object carries them, so that no function below a command
reads click's parameters for them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from tscobs.cli.common import gather_problem_options, setup_problem

if TYPE_CHECKING:
    from tscobs.problems.base import Problem
    from tscobs.train.settings import ProblemRecord

__all__ = ["ProblemArgs"]


@dataclass(frozen=True)
class ProblemArgs:
    """A command's problem: its name and the options given for it.

    Attributes:
        problem_name: the PROBLEM argument (a registered name or a network folder).
        options: the ``-o KEY=VALUE`` items, as given.
        variant: ``--variant``.
        controlled: ``--controlled``.
    """

    problem_name: str
    options: tuple[str, ...]
    variant: str | None
    controlled: str | None

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> ProblemArgs:
        """From a command's parameters."""
        return cls(
            params["problem_name"] or "",
            tuple(params["options"]),
            params["variant"],
            params["controlled"],
        )

    def build(self) -> Problem:
        """The problem (one clear line where the name or an option is wrong)."""
        problem, _, _ = self.with_budget(None, None)
        return problem

    def with_budget(
        self, n_policies: int | None, n_rollouts: int | None
    ) -> tuple[Problem, int, int]:
        """The problem, and the budget given or else the problem's own."""
        return setup_problem(
            self.problem_name,
            self.options,
            n_policies,
            n_rollouts,
            self.variant,
            self.controlled,
        )

    def given(self) -> dict[str, str]:
        """The problem options: the --config file's, then -o, then the flags."""
        return gather_problem_options(self.options, self.variant, self.controlled)

    def record(self) -> ProblemRecord:
        """How a training run records its problem, to rebuild it in a worker."""
        from tscobs.train.settings import ProblemRecord

        return ProblemRecord(self.problem_name, self.given())
