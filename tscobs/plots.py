"""Figures: the right-tail histograms of the method's Fig. 3, and training curves.

matplotlib is the ``plot`` extra (``pip install 'tscobs[plot]'``); it is imported only
when a figure is drawn.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.engine.evaluation import Evaluation
from tscobs.errors import MissingExtraError, OutputError, SettingsError
from tscobs.outputs import Outputs

__all__ = [
    "FORMATS",
    "check_plot_path",
    "plot_curves",
    "plot_pareto",
    "plot_robustness",
    "plot_tails",
    "plot_validity",
]

FORMATS = ("png", "pdf", "svg")
"""File types a figure can be written as (by the path's suffix)."""


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingExtraError(
            "plotting needs matplotlib: pip install 'tscobs[plot]'"
        ) from None
    return plt


def _save(plt: Any, fig: Any, target: Path) -> Path:
    """Write the figure whole or not at all, and close it."""
    fig.tight_layout()
    try:
        with Outputs() as out:
            fig.savefig(out.temp(target), format=target.suffix.lstrip(".").lower())
    finally:
        plt.close(fig)
    return target


def check_plot_path(path: str | os.PathLike[str]) -> Path:
    """Check before any work that a figure can be written at ``path``."""
    p = Path(path)
    suffix = p.suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise OutputError(
            f"cannot write a figure to {str(p)!r}: use a name ending in "
            f"{', '.join('.' + f for f in FORMATS)}"
        )
    if not p.parent.is_dir():
        raise OutputError(
            f"cannot write {str(p)!r}: folder {str(p.parent)!r} does not exist"
        )
    return p


def plot_tails(
    evaluations: Sequence[Evaluation],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    bins: int = 20,
) -> Path:
    """Draw the right tails of several masks: one histogram each, the mean dashed.

    Args:
        evaluations: the masks' evaluations (drawn in this order).
        path: where to write the figure (``.png``, ``.pdf`` or ``.svg``); the file
            appears whole or not at all.
        title: the figure's title.
        bins: histogram bins over the common range of the tails (returns that take
            at most ``2 * bins`` distinct values get one bar per value).

    Returns:
        The path written.
    """
    target = check_plot_path(path)
    if not evaluations:
        raise SettingsError("nothing to plot: no evaluations given")
    plt = _pyplot()
    tails = [ev.right_tail for ev in evaluations]
    pooled = np.concatenate(tails)
    low, high = float(pooled.min()), float(pooled.max())
    values = np.unique(pooled)
    if len(values) <= 2 * bins:
        # Returns on a lattice (e.g. +-10 rewards): one bar per value, centred on it.
        step = float(np.min(np.diff(values))) if len(values) > 1 else 1.0
        edges = np.append(values - step / 2, values[-1] + step / 2)
    else:
        edges = np.linspace(low, high, bins + 1)
    fig, axes = plt.subplots(
        len(evaluations),
        1,
        sharex=True,
        squeeze=False,
        figsize=(7.0, 1.2 + 1.1 * len(evaluations)),
        dpi=120,
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (ev, tail_values) in enumerate(zip(evaluations, tails, strict=True)):
        ax = axes[i, 0]
        colour = colours[i % len(colours)]
        ax.hist(tail_values, bins=edges, color=colour, alpha=0.75)
        ax.axvline(ev.tail_mean, color="black", linestyle="--", linewidth=1.2)
        ax.set_title(
            f"{ev.mask}: tail mean {ev.tail_mean:.2f}", loc="left", fontsize="small"
        )
        ax.set_ylabel("policies", fontsize="small")
    first = evaluations[0]
    axes[-1, 0].set_xlabel(
        f"mean return of the best {first.tail:.0%} of random policies"
    )
    fig.suptitle(
        title
        or f"right tails ({first.n_policies} policies x "
        f"{first.n_rollouts} rollouts, seed {first.seed})",
        fontsize="medium",
    )
    return _save(plt, fig, target)


def plot_curves(
    curves: Mapping[str, np.ndarray],
    path: str | os.PathLike[str],
    *,
    ylabel: str,
    title: str | None = None,
    confidence: float = 0.95,
) -> Path:
    """Training curves: per label, the mean over seeds and a confidence band.

    Args:
        curves: label -> values (n_seeds x n_episodes); NaN where a seed has no such
            episode yet.
        path: where to write the figure (``.png``, ``.pdf`` or ``.svg``).
        ylabel: the quantity plotted.
        title: the figure's title.
        confidence: the band's coverage (Student-t over seeds; none for one seed).

    Returns:
        The path written.
    """
    from tscobs.stats.intervals import t_interval

    target = check_plot_path(path)
    if not curves:
        raise SettingsError("nothing to plot: no curves given")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=120)
    for label, values in curves.items():
        mean, low, high = t_interval(np.atleast_2d(values), confidence)
        episodes = np.arange(1, len(mean) + 1)
        n = np.atleast_2d(values).shape[0]
        (line,) = ax.plot(episodes, mean, label=f"{label} ({n} seeds)", linewidth=1.4)
        if n >= 2:
            ax.fill_between(episodes, low, high, color=line.get_color(), alpha=0.2)
    ax.set_xlabel("episode")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title, fontsize="medium")
    return _save(plt, fig, target)


def plot_validity(
    scores: Mapping[str, Mapping[Any, float]],
    truth: Mapping[Any, float],
    path: str | os.PathLike[str],
    *,
    ylabel: str,
    title: str = "",
) -> Path:
    """One scatter per scorer: each mask's score against its trained performance.

    Args:
        scores: scorer -> mask -> score.
        truth: mask -> the trained metric (mean over seeds).
        path: where to write it (.png, .pdf or .svg).
        ylabel: the trained metric's label.
        title: the figure's title.
    """
    target = check_plot_path(path)
    plt = _pyplot()
    names = [n for n in scores if any(m in truth for m in scores[n])]
    if not names:
        raise SettingsError("no scorer has a mask with a trained value to plot")
    cols = min(4, len(names))
    rows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(
        rows, cols, figsize=(3.2 * cols, 2.8 * rows), squeeze=False
    )
    for ax, name in zip(axes.flat, names, strict=False):
        masks = [m for m in scores[name] if m in truth]
        ax.scatter([scores[name][m] for m in masks], [truth[m] for m in masks], s=14)
        ax.set_title(name, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(names) :]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel(ylabel, fontsize=8)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return _save(plt, fig, target)


def plot_pareto(
    rows: Sequence[Mapping[str, Any]],
    path: str | os.PathLike[str],
    *,
    ylabel: str,
    title: str = "",
    marked: Mapping[str, str] | None = None,
) -> Path:
    """Cost against trained value of every mask, each stage's Pareto front joined.

    Args:
        rows: dicts with ``mask``, ``cost``, ``value`` and ``front``, and where a
            search has stages (rungs), ``stage`` and ``episodes``
            (:func:`tscobs.train.choice.pareto_stages`): each stage gets its colour
            and its front, and the masks of the last stage's front are named.
        path: where to write it (.png, .pdf or .svg).
        ylabel: the metric's label.
        title: the figure's title.
        marked: mask -> a label to circle it with (e.g. "chosen", "cheapest"), at
            the last stage that has it.
    """
    target = check_plot_path(path)
    plt = _pyplot()
    if not rows:
        raise SettingsError("no mask to plot")
    stages = list(dict.fromkeys(r.get("stage") for r in rows))
    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    for i, stage in enumerate(stages):
        _pareto_stage(
            ax,
            [r for r in rows if r.get("stage") == stage],
            (i, len(stages)),
            stage,
            named_front=stage == stages[-1],
        )
    for mask, label in (marked or {}).items():
        hit = [r for r in rows if r["mask"] == mask]
        if hit:
            _circle(ax, hit[-1], label)
    ax.set_xlabel("sensor cost", fontsize=8)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    return _save(plt, fig, target)


def _pareto_stage(
    ax: Any,
    mine: Sequence[Mapping[str, Any]],
    place: tuple[int, int],
    stage: Any,
    *,
    named_front: bool,
) -> None:
    """One stage's masks and its front (``place``: its index and the stages' count)."""
    i, n_stages = place
    colour = f"C{i % 10}"
    named = "mask" if stage is None else f"{stage}, {mine[0]['episodes']} episodes"
    ax.scatter(
        [r["cost"] for r in mine],
        [r["value"] for r in mine],
        s=14,
        color="0.6" if n_stages == 1 else colour,
        alpha=1.0 if n_stages == 1 else 0.5,
        label=named,
    )
    front = [r for r in mine if r["front"]]
    ax.plot(
        [r["cost"] for r in front],
        [r["value"] for r in front],
        "o-",
        ms=5,
        color=colour,
        label="Pareto front" if n_stages == 1 else None,
    )
    if not named_front:
        return
    for r in front:
        ax.annotate(
            r["mask"],
            (r["cost"], r["value"]),
            fontsize=7,
            textcoords="offset points",
            xytext=(4, 4),
        )


def _circle(ax: Any, row: Mapping[str, Any], label: str) -> None:
    """Circle one mask's point and label it."""
    ax.scatter([row["cost"]], [row["value"]], s=120, facecolors="none", edgecolors="C3")
    ax.annotate(
        label,
        (row["cost"], row["value"]),
        fontsize=7,
        color="C3",
        textcoords="offset points",
        xytext=(4, -10),
    )


def plot_robustness(
    lines: Mapping[str, Sequence[tuple[float, float, float, float]]],
    path: str | os.PathLike[str],
    *,
    ylabel: str = "waiting time per vehicle (s)",
    title: str | None = None,
) -> Path:
    """Waiting time against the failure rate: one line per (mask, policy).

    Args:
        lines: label -> points (failure rate, mean, low, high), drawn in rate order;
            the interval as an error bar where it is finite.
        path: where to write the figure (``.png``, ``.pdf`` or ``.svg``).
        ylabel: the quantity plotted.
        title: the figure's title.

    Returns:
        The path written.
    """
    target = check_plot_path(path)
    if not lines:
        raise SettingsError("nothing to plot: no rows given")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=120)
    for label, points in lines.items():
        ordered = sorted(points)
        x = np.array([p[0] for p in ordered], dtype=np.float64)
        mean = np.array([p[1] for p in ordered], dtype=np.float64)
        low = np.array([p[2] for p in ordered], dtype=np.float64)
        high = np.array([p[3] for p in ordered], dtype=np.float64)
        err = np.vstack([mean - low, high - mean])
        err = np.where(np.isfinite(err), err, 0.0)
        linestyle = "--" if "fallback" in label else "-"
        ax.errorbar(
            x,
            mean,
            yerr=err,
            label=label,
            linestyle=linestyle,
            marker="o",
            capsize=3,
            linewidth=1.3,
        )
    ax.set_xlabel("sensor failures per hour per detector")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title, fontsize="medium")
    return _save(plt, fig, target)
