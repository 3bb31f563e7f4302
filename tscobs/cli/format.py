"""How the commands print: tables, numbers, JSON, and the lines of a search.

:func:`text_table` and :func:`fmt_number` make the text tables, :func:`print_json` the
``--json`` objects (non-finite numbers as null); the rest turn the library's results (an
evaluation's returns, a search's climbs, a cheapest-mask choice, a training run's
summary) into rows, lines or JSON. Heavy modules are imported only where used.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import click

if TYPE_CHECKING:
    import pandas as pd

    from tscobs.engine.budget import Budget
    from tscobs.engine.evaluation import Evaluation
    from tscobs.engine.search import SearchResult, Step
    from tscobs.features import Mask
    from tscobs.problems.base import Problem


def fmt_number(value: float | None, digits: int = 3) -> str:
    """A number with ``digits`` decimals (``-`` for none or NaN; tiny ones as 1e-5)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if abs(value) < 10.0 ** (-digits) and value != 0.0:
        return f"{value:.1e}"
    return f"{value:.{digits}f}"


TRUTH_SEEDS = 2
"""A truth trains every mask on two seeds: a cost share's denominator counts both."""


def cost_json(runs: float, n_masks: int, full: int = 100) -> dict[str, Any]:
    """A cost in training runs and as a share of a truth's training.

    A training run is one mask, one seed, ``full`` episodes; the share is of
    training every one of ``n_masks`` candidates on :data:`TRUTH_SEEDS` seeds, the
    unit of docs/validity.md's cost ratios.
    """
    return {
        "training_runs": runs,
        "share": runs / (n_masks * TRUTH_SEEDS),
        "unit": f"a training run is one mask, one seed, {full} episodes; the share is "
        f"of training every candidate ({n_masks}) on {TRUTH_SEEDS} seeds",
    }


def runs_text(runs: float) -> str:
    """``1 training run``, ``0.4 training runs``."""
    return f"{runs:.3g} training run" + ("" if runs == 1 else "s")


def text_table(headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A plain text table: the headers, a rule, the rows, in padded columns."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += [
        "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows
    ]
    return "\n".join(line.rstrip() for line in lines)


def print_json(obj: dict[str, Any]) -> None:
    """Print ``obj`` as indented JSON (``--json``), infinities and NaN as null."""

    def clean(x: Any) -> Any:
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    click.echo(json.dumps(clean(obj), indent=2))


def budget_header(
    problem: Problem, n_policies: int, n_rollouts: int, seed: int, tail: float
) -> str:
    """The line that heads a command's output: the problem and the budget."""
    return (
        f"{problem.name}: {n_policies} policies x {n_rollouts} rollouts, "
        f"seed {seed}, tail {tail:g}"
    )


@dataclass(frozen=True)
class RolloutPlan:
    """The problem and the random-policy budget of compare, power, search, literature.

    Attributes:
        problem: the problem whose masks are evaluated.
        budget: policies, rollouts, seed, tail and task size, checked when made.
    """

    problem: Problem
    budget: Budget

    def header(self) -> str:
        """The line that heads the output."""
        b = self.budget
        return budget_header(self.problem, b.n_policies, b.n_rollouts, b.seed, b.tail)

    def as_json(self) -> dict[str, Any]:
        """The budget's fields of a JSON report."""
        b = self.budget
        return {
            "n_policies": b.n_policies,
            "n_rollouts": b.n_rollouts,
            "seed": b.seed,
            "tail": b.tail,
        }


def returns_frame(ev: Evaluation) -> pd.DataFrame:
    """Every rollout's return of an evaluation, one row each (``--returns-csv``)."""
    import pandas as pd

    n_p, n_r = ev.returns.shape
    frame = pd.DataFrame(
        {
            "mask": str(ev.mask),
            "policy": [k for k in range(n_p) for _ in range(n_r)],
            "rollout": [r for _ in range(n_p) for r in range(n_r)],
            "return": ev.returns.reshape(-1),
        }
    )
    if ev.n_cut:  # 1: the policy was cut short below every tail; its return a bound
        frame["cut"] = [int(c) for c in ev.cut for _ in range(n_r)]
    return frame


def mark_significant(
    frame: pd.DataFrame, p_values: Sequence[float | None], alpha: float
) -> pd.DataFrame:
    """The table with a ``significant`` column (``None`` for the reference row)."""
    frame["significant"] = [None if p is None else bool(p < alpha) for p in p_values]
    return frame


def mask_json(mask: Mask) -> dict[str, str]:
    """A mask for JSON: its name and its bits."""
    return {"mask": str(mask), "bits": mask.bitstring}


def choice_json(choice: Any, result: SearchResult) -> dict[str, Any]:
    """The cheapest adequate mask of a search, for JSON (``--objective cheapest``)."""
    return {
        "objective": "cheapest",
        "rule": _choice_rule(choice),
        "best": {
            **mask_json(choice.best),
            "cost": choice.costs[choice.best],
            "tail_mean": result.evaluations[choice.best].tail_mean,
        },
        "cheapest": {
            **mask_json(choice.cheapest),
            "cost": choice.costs[choice.cheapest],
            "tail_mean": result.evaluations[choice.cheapest].tail_mean,
            "p_value": choice.p_values[choice.cheapest],
        },
        "masks": [
            {
                **mask_json(m),
                "cost": choice.costs[m],
                "tail_mean": result.evaluations[m].tail_mean,
                "p_value": choice.p_values[m],
                "adequate": choice.adequate(m),
            }
            for m in result.evaluations
        ],
    }


def _choice_rule(choice: Any) -> str:
    return (
        f"not significantly worse than the search's mask: one-sided {choice.test} "
        f"test of 'its tail > mask tail + {choice.margin:g}' not rejected at alpha "
        f"{choice.alpha:g}"
    )


def print_choice(choice: Any, result: SearchResult) -> None:
    """Print the cheapest adequate mask against the search's best."""
    best, cheap = choice.best, choice.cheapest
    click.echo(
        f"search's mask: {best} [{best.bitstring}] cost {choice.costs[best]:g}, "
        f"tail mean {fmt_number(result.evaluations[best].tail_mean)}"
    )
    p = choice.p_values[cheap]
    click.echo(
        f"cheapest mask: {cheap} [{cheap.bitstring}] cost {choice.costs[cheap]:g}, "
        f"tail mean {fmt_number(result.evaluations[cheap].tail_mean)}"
        + (f", p = {fmt_number(p, 4)} against it" if p is not None else " (the same)")
    )
    click.echo(f"  rule: {_choice_rule(choice)}; among {len(choice.costs)} masks")


def mask_width(space: Any) -> int:
    """Column width for mask names: the longest mask of the space, at least 24."""
    return max(24, len("+".join(space.groups)))


def step_lines(index: int, step: Step, nxt: Mask | None, width: int) -> list[str]:
    """The lines of one step of a climb: the mask stood on and its neighbours."""
    moved = (
        f" (moved in, p = {fmt_number(step.p_value, 4)}, "
        f"adjusted {fmt_number(step.p_adjusted, 4)})"
        if step.p_value is not None
        else " (start)"
    )
    lines = [
        f"step {index}: {step.mask} [{step.mask.bitstring}] "
        f"tail mean {fmt_number(step.tail_mean)}{moved}"
    ]
    for trial in step.trials:
        mark = "  <- move" if trial.mask == nxt else ""
        raced = (
            f"  [{trial.stop} at {trial.n_policies}]" if trial.stop is not None else ""
        )
        lines.append(
            f"    {trial.mask!s:<{width}} tail mean {fmt_number(trial.tail_mean):>8}"
            f"  p = {fmt_number(trial.p_value, 4)}  adjusted "
            f"{fmt_number(trial.p_adjusted, 4)}{raced}{mark}"
        )
    return lines


def print_best(result: SearchResult) -> None:
    """Print a single climb's mask, its tail mean and the episodes it took."""
    ev = result.evaluations[result.best]
    click.echo(
        f"best: {result.best} [{result.best.bitstring}] tail mean "
        f"{fmt_number(ev.tail_mean)}; {result.n_evaluated} masks evaluated"
    )
    _print_episodes(result)


def _print_episodes(result: SearchResult) -> None:
    cut = _n_cut(result)
    click.echo(
        f"episodes: {result.episodes:,}, against {result.episodes_fixed:,} for the "
        f"fixed design ({result.episodes / result.episodes_fixed:.2f})"
        + (f"; {cut:,} policies cut short (below every tail)" if cut else "")
    )


def _n_cut(result: SearchResult) -> int:
    return sum(ev.n_cut for ev in result.evaluations.values())


def print_multistart(result: SearchResult) -> None:
    """Print a multi-start search: each returned mask, how often, and the best."""
    rows = [
        [
            str(mask),
            mask.bitstring,
            str(count),
            fmt_number(result.evaluations[mask].tail_mean),
        ]
        for mask, count in result.counts.items()
    ]
    click.echo(text_table(["returned mask", "bits", "starts", "tail mean"], rows))
    click.echo(
        f"{len(result.climbs)} starts, {result.n_moved} of them moved; "
        f"{result.mean_evaluated:.2f} distinct masks evaluated per start on "
        f"average; {result.n_evaluated} in all"
    )
    click.echo(f"best (most often returned): {result.best} [{result.best.bitstring}]")
    _print_episodes(result)


def search_json(problem: Problem, result: SearchResult) -> dict[str, Any]:
    """A search for JSON: its settings, every trial of every step, the result."""
    rows = []
    for i, climb in enumerate(result.climbs):
        for j, step in enumerate(climb.path):
            nxt = climb.path[j + 1].mask if j + 1 < len(climb.path) else None
            for trial in step.trials:
                rows.append(
                    {
                        "climb": i,
                        "step": j,
                        "from": str(step.mask),
                        **mask_json(trial.mask),
                        "tail_mean": trial.tail_mean,
                        "p_value": trial.p_value,
                        "p_adjusted": trial.p_adjusted,
                        "n_policies": trial.n_policies,
                        "stop": trial.stop,
                        "moved": trial.mask == nxt,
                    }
                )
    return {
        "command": "search",
        "problem": problem.name,
        "settings": result.settings,
        **{"best": str(result.best), "best_bits": result.best.bitstring},
        "n_evaluated": result.n_evaluated,
        "mean_evaluated": result.mean_evaluated,
        "n_moved": result.n_moved,
        "episodes": result.episodes,
        "episodes_fixed": result.episodes_fixed,
        "cut": _n_cut(result),
        "steps": [
            {
                "climb": i,
                "step": j,
                "mask": s.mask.bitstring,
                "episodes": sum(
                    (t.n_policies or result.settings["n_policies"])
                    * result.settings["n_rollouts"]
                    for t in s.trials
                ),
                "episodes_fixed": len(s.trials)
                * result.settings["n_policies"]
                * result.settings["n_rollouts"],
            }
            for i, c in enumerate(result.climbs)
            for j, s in enumerate(c.path)
        ],
        "counts": [
            {**mask_json(m), "count": c, "tail_mean": result.evaluations[m].tail_mean}
            for m, c in result.counts.items()
        ],
        "climbs": [
            {
                "start": str(c.start),
                "best": str(c.best),
                "n_evaluated": c.n_evaluated,
                "moved": c.moved,
                "path": [
                    {
                        **mask_json(s.mask),
                        "tail_mean": s.tail_mean,
                        "p_value": s.p_value,
                        "p_adjusted": s.p_adjusted,
                    }
                    for s in c.path
                ],
            }
            for c in result.climbs
        ],
        "evaluations": [ev.summary() for ev in result.evaluations.values()],
        "rows": rows,
    }


def episode_line(seed: int, row: dict[str, Any], episodes: int) -> str:
    """One training episode's progress line (return, delay, waiting time, ...)."""
    parts = [f"seed {seed}: episode {row['episode']}/{episodes}"]
    parts.append(f"return {fmt_number(row['return'], 2)}")
    for key in ("delay", "waiting_time"):
        if key in row:
            parts.append(f"{key} {fmt_number(row[key], 1)} s")
    if "epsilon" in row:
        parts.append(f"epsilon {fmt_number(row['epsilon'], 2)}")
    return ", ".join(parts) + f" ({row['seconds']:.1f} s)"


def print_curve_summary(summary: dict[str, dict[str, float]], last: int) -> None:
    """Print each metric's first episode, last episodes' mean with its CI, best."""
    from tscobs.train.summary import METRICS

    rows = [
        [
            METRICS[key],
            fmt_number(v["first_episode"], 2),
            fmt_number(v["last_mean"], 2),
            f"[{fmt_number(v['ci_low'], 2)}, {fmt_number(v['ci_high'], 2)}]",
            fmt_number(v["best"], 2),
        ]
        for key, v in summary.items()
    ]
    click.echo(
        text_table(
            [
                "metric",
                "episode 1",
                f"last {last} episodes",
                "95% CI over seeds",
                "best episode",
            ],
            rows,
        )
    )
