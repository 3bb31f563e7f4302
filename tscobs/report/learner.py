"""The report page of a learner-aware search (``tscobs report --run-dir``).

``search --scorer train|oneshot`` leaves its result in its run directory
(``search.json``); this page shows it with what it read: the scorer and how far
docs/validity.md trusts it, the rungs of successive halving (or the shared network's
score of every mask, then its finalists' rungs), the learning curves of the masks
trained longest, the Pareto front of sensor cost against trained value, and the chosen
and cheapest masks. Nothing is trained or simulated.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import RunError
from tscobs.report.html import escape, figure, page, table

__all__ = ["RECORD", "build_learner_report"]

RECORD = "search.json"
"""The file a learner-aware search writes in its run directory."""


def _load(root: Path) -> dict[str, Any]:
    path = root / RECORD
    if not path.is_file():
        raise RunError(
            f"{str(root)!r} holds no learner-aware search ({RECORD} is missing); "
            "give the --run-dir of a `tscobs search --scorer train|oneshot`"
        )
    try:
        found = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise RunError(f"{str(path)!r} is not a search's record") from None
    if not isinstance(found, dict) or found.get("command") != "search":
        raise RunError(f"{str(path)!r} is not a search's record")
    return found


def _about(found: dict[str, Any]) -> str:
    about = found.get("scorer_choice", {})
    trust = about.get("trust", {})
    algo = about.get("algo") or found.get("algo")
    lines = [
        f"<p>Scorer: <b>{escape(about.get('scorer', found.get('scorer')))}</b>"
        f" ({escape(algo)}), {escape(about.get('chosen_by', ''))}.</p>"
    ]
    if trust.get("validated"):
        rho = ", ".join(f"{r:+.2f}" for r in trust["spearman"])
        lines.append(
            f"<p>docs/validity.md measured it on {escape(trust['studies'])}: "
            f"Spearman {escape(rho)} with trained agents, the chosen mask's regret "
            f"{escape(', '.join(trust['regret']))}"
            + (
                f", cost {escape(trust['cost_share'])} of training every mask"
                if trust.get("cost_share") is not None
                else ""
            )
            + ".</p>"
        )
        if trust.get("warning"):
            lines.append(f'<p class="warning">{escape(trust["warning"])}</p>')
    elif trust:
        lines.append(f'<p class="note">{escape(trust.get("note", ""))}</p>')
    return "<h2>Method</h2>" + "".join(lines)


def _rungs(rungs: list[dict[str, Any]], metric: str) -> str:
    parts = []
    for r in rungs:
        rows = [
            [
                m["mask"],
                m["bits"],
                float(m["value"]),
                " ".join(f"{v:.4g}" for v in m.get("per_seed", [])),
                "kept" if m.get("kept") else "",
            ]
            for m in r["masks"]
        ]
        kept = {i for i, m in enumerate(r["masks"]) if m.get("kept")}
        parts.append(
            f"<h3>Rung {r['rung']}: {r['episodes']} episodes</h3>"
            + table(f"mask|bits|{metric}|per seed|", rows, kept)
        )
    return "".join(parts)


def _refuse_a_lost_seed(run: Path) -> None:
    """Refuse a run whose settings list a seed whose log is gone.

    The curves would silently leave that seed out, and with it part of what the
    search's choice rests on.
    """
    try:
        settings = json.loads((run / "settings.json").read_text())
        seeds = [int(s) for s in settings.get("seeds", [])]
    except (OSError, ValueError, TypeError, AttributeError):
        return  # no run here, or not ours: load_logs says so, or the run is skipped
    lost = [s for s in seeds if not (run / f"seed-{s}" / "log.csv").is_file()]
    if lost:
        raise RunError(
            f"{str(run)!r} lists seed {lost[0]} in its settings.json but its log.csv "
            "is gone, so the report would leave it out: restore it, or rerun the "
            "search to train it again"
        )


def _curves(root: Path, found: dict[str, Any], metric: str) -> str:
    """The learning curves of the masks of the last rung, from their run logs."""
    from tscobs.plots import plot_curves
    from tscobs.train.logs import load_logs

    halving = found.get("finalists", found)
    curves: dict[str, np.ndarray] = {}
    runs: dict[str, Path] = {}
    if "rungs" not in found:  # the one-training scorer: its shared run, in root
        runs["shared network (every mask)"] = root
    if "rungs" in halving:
        folder = Path(halving.get("run_dir", root))
        algo = found.get("algo") or halving["settings"]["algo"]
        for m in halving["rungs"][-1]["masks"]:
            runs[m["mask"]] = folder / f"{algo}-{m['bits']}"
    for label, run in runs.items():
        _refuse_a_lost_seed(run)
        try:
            logs = load_logs(run)
        except RunError:
            continue
        if metric in logs:
            curves[label] = logs.pivot(
                index="seed", columns="episode", values=metric
            ).to_numpy()
    if not curves:
        return ""
    return "<h2>Learning curves</h2>" + figure(
        lambda path: plot_curves(curves, path, ylabel=metric), "learning curves"
    )


def _pareto(found: dict[str, Any], metric: str) -> str:
    rows = found.get("pareto") or (found.get("objective") or {}).get("pareto")
    if not rows:
        return ""
    from tscobs.plots import plot_pareto

    marked = {found["best"]: "chosen"}
    objective = found.get("objective")
    if objective:
        marked.setdefault(objective["cheapest"]["mask"], "cheapest")
    front = {i for i, r in enumerate(rows) if r["front"]}
    return (
        "<h2>Sensor cost against trained value (Pareto front)</h2>"
        + figure(
            lambda path: plot_pareto(rows, path, ylabel=metric, marked=marked),
            "Pareto front",
        )
        + table(
            f"stage|mask|bits|cost|{metric}|episodes|on its stage's front",
            [
                [
                    r.get("stage", ""),
                    r["mask"],
                    r["bits"],
                    float(r["cost"]),
                    float(r["value"]),
                    r.get("episodes", ""),
                    "yes" if r["front"] else "",
                ]
                for r in rows
            ],
            front,
        )
    )


def _cheapest(found: dict[str, Any]) -> str:
    objective = found.get("objective")
    if not objective:
        return ""
    cheap, best = objective["cheapest"], objective["best"]
    return (
        "<h2>The cheapest adequate mask</h2>"
        f"<p><b>{escape(cheap['mask'])}</b> [{escape(cheap['bits'])}], cost "
        f"{cheap['cost']:g} against the chosen mask's {best['cost']:g}; its "
        f"difference {cheap['diff']:+.4g} [{cheap['diff_low']:+.4g}, "
        f"{cheap['diff_high']:+.4g}]. Rule: {escape(objective['rule'])}.</p>"
        + table(
            "mask|cost|value|difference|low|high|adequate",
            [
                [
                    r["mask"],
                    float(r["cost"]),
                    float(r["value"]),
                    float(r["diff"]),
                    float(r["diff_low"]),
                    float(r["diff_high"]),
                    "yes" if r["adequate"] else "",
                ]
                for r in objective["masks"]
            ],
        )
    )


def build_learner_report(root: str | Path) -> str:
    """The HTML page of the learner-aware search whose run directory is ``root``."""
    folder = Path(root)
    found = _load(folder)
    settings = found.get("settings", {})
    metric = str(found.get("metric") or settings.get("metric"))
    higher = found.get("higher_is_better", settings.get("higher_is_better"))
    sections = [_about(found)]
    sections.append(
        f"<h2>Chosen mask</h2><p><b>{escape(found['best'])}</b> "
        f"[{escape(found.get('best_bits', ''))}]; {escape(metric)} decides "
        f"({'higher' if higher else 'lower'} is better).</p>"
    )
    if "rungs" in found:
        sections.append("<h2>Successive halving</h2>" + _rungs(found["rungs"], metric))
    if "masks" in found and "rungs" not in found:  # the one-training scorer
        sections.append(
            "<h2>The shared network's scores</h2>"
            + table(
                f"rank|mask|bits|{metric}",
                [
                    [str(i + 1), m["mask"], m["bits"], float(m[metric])]
                    for i, m in enumerate(found["masks"])
                ],
            )
        )
        if "finalists" in found:
            sections.append(
                "<h2>Halving among the finalists</h2>"
                + _rungs(found["finalists"]["rungs"], metric)
            )
    sections += [_curves(folder, found, metric), _pareto(found, metric)]
    sections.append(_cheapest(found))
    return page(f"tscobs report: {found['problem']}, learner-aware search", sections)
