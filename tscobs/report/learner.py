"""The report page of a learner-aware search (``tscobs report --run-dir``).

``search --scorer train|oneshot`` leaves its result in its run directory
(``search.json``); this page shows it with what it read: the scorer and how far
docs/validity.md trusts it, the rungs of successive halving (or the shared network's
score of every mask, then its finalists' rungs), the learning curves of the masks
trained longest, the Pareto front of sensor cost against trained value, the chosen
and cheapest masks, and what is known of them under sensor failures (the search's own
``--objective robust`` scores, and any results of ``tscobs robustness --json`` given
with ``--robustness``). Nothing is trained or simulated.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tscobs.errors import RunError
from tscobs.report.html import ci, escape, figure, page, table

__all__ = ["RECORD", "build_learner_report", "load_robustness"]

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
    under = (
        f" under {objective['failure_rate']:g} sensor failures per hour"
        if "failure_rate" in objective
        else ""
    )
    return (
        f"<h2>The cheapest adequate mask{escape(under)}</h2>"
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


ROBUSTNESS_KEYS = (
    *("run", "policy", "mask", "bits", "fallback", "failure_rate"),
    *("waiting_time", "low", "high", "interval_over"),
)
"""What each row of ``tscobs robustness --json`` holds that the report shows."""


def load_robustness(path: str | Path) -> dict[str, Any]:
    """The result ``tscobs robustness ... --json`` printed, from its file (checked).

    Raises:
        RunError: the file cannot be read or is not such a result.
    """
    where = str(path)
    try:
        found = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        raise RunError(
            f"{where!r} is not the JSON of `tscobs robustness ... --json`"
        ) from None
    rows = found.get("rows") if isinstance(found, dict) else None
    if (
        not isinstance(rows, list)
        or not rows
        or not all(isinstance(r, dict) and set(ROBUSTNESS_KEYS) <= set(r) for r in rows)
    ):
        raise RunError(
            f"{where!r} is not the JSON of `tscobs robustness ... --json` (it needs "
            f"rows with {', '.join(ROBUSTNESS_KEYS)})"
        )
    return dict(found)


def _nan(value: Any) -> float:
    """A number of the JSON (null: not a number, as --json writes NaN)."""
    return math.nan if value is None else float(value)


def _robust_choice(objective: dict[str, Any], metric: str) -> str:
    """The search's own scores under failures (--objective robust) and its choice."""
    rows = objective.get("masks_under_failures", [])
    judged = {r["bits"]: r for r in objective.get("masks", [])}
    cheap = objective["cheapest"]
    text = (
        f"<p>Scored by {escape(objective.get('evaluated', 'the search'))} under "
        f"{objective['failure_rate']:g} sensor failures per hour and detector (mean "
        f"outage {objective['failure_minutes']:g} min, a failed input shows 0), "
        f"{objective.get('eval_episodes', '?')} greedy episodes per agent on the same "
        "episodes, so the same failures, for every mask. The cheapest mask within the "
        f"margin of the best under them: <b>{escape(cheap['mask'])}</b> "
        f"[{escape(cheap['bits'])}], the best: {escape(objective['best']['mask'])}."
        "</p>"
    )
    return text + table(
        f"mask|bits|cost|{metric} under failures|95% CI|interval over|difference "
        "from the best|adequate",
        [
            [
                r["mask"],
                r["bits"],
                _nan(judged.get(r["bits"], {}).get("cost")),
                float(r[metric]),
                ci(r.get("low"), r.get("high")),
                r.get("interval_over", ""),
                _nan(judged.get(r["bits"], {}).get("diff")),
                "yes" if judged.get(r["bits"], {}).get("adequate") else "",
            ]
            for r in rows
        ],
        {i for i, r in enumerate(rows) if r["bits"] == cheap["bits"]},
    )


def _measured(name: str, found: dict[str, Any]) -> str:
    """One result of `tscobs robustness`: waiting against failure rate, a table."""
    from tscobs.plots import plot_robustness
    from tscobs.train.robustness import plot_lines

    rows = [
        {**r, "low": _nan(r["low"]), "high": _nan(r["high"])} for r in found["rows"]
    ]
    about = (
        f"mean outage {found.get('failure_minutes', '?')} min, a failed input shows "
        f"{found.get('failure_mode', '?')}, failing {found.get('failure_groups', '?')}"
        f"; {found.get('episodes', '?')} episodes per training seed, evaluation seed "
        f"{found.get('seed', '?')}"
    )
    return (
        f"<h3>tscobs robustness: {escape(name)}</h3><p>Waiting time per vehicle (s) "
        f"against the failure rate, 95 % intervals over training seeds (over "
        f"episodes where a run has one seed); {escape(about)}.</p>"
        + figure(
            lambda path: plot_robustness(plot_lines(rows), path),
            "waiting time against the failure rate",
        )
        + table(
            "run|policy|mask|fallback|rate/h|waiting|95% CI|over|rise",
            [
                [
                    r["run"],
                    r["policy"],
                    r["mask"],
                    "yes" if r["fallback"] else "no",
                    f"{float(r['failure_rate']):g}",
                    float(r["waiting_time"]),
                    ci(r["low"], r["high"]),
                    r["interval_over"],
                    f"{r['rise']:+.1%}" if r.get("rise") is not None else "-",
                ]
                for r in rows
            ],
        )
    )


def _under_failures(
    found: dict[str, Any], metric: str, measured: Sequence[tuple[str, dict[str, Any]]]
) -> str:
    """The section "Under sensor failures"; it says so plainly where none was."""
    parts = []
    objective = found.get("objective") or {}
    if "failure_rate" in objective:
        parts.append(_robust_choice(objective, metric))
    parts += [_measured(name, result) for name, result in measured]
    if not parts:
        parts.append(
            '<p class="note">None measured: this search scored its masks with every '
            "sensor working. To see them under detector failures, search with "
            "--objective robust --failure-rate P, or run `tscobs robustness RUN_DIR "
            "--failure-rate P --json` on its runs and give the file to `tscobs report "
            "--robustness`.</p>"
        )
    return "<h2>Under sensor failures</h2>" + "".join(parts)


def build_learner_report(
    root: str | Path, robustness: Sequence[str | Path] = ()
) -> str:
    """The HTML page of the learner-aware search whose run directory is ``root``.

    ``robustness``: files of ``tscobs robustness --json`` to show beside it.
    """
    folder = Path(root)
    measured = [(str(p), load_robustness(p)) for p in robustness]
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
    sections.append(_under_failures(found, metric, measured))
    return page(f"tscobs report: {found['problem']}, learner-aware search", sections)
