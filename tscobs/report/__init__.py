"""One self-contained HTML page per recorded search (``tscobs report``).

:func:`~tscobs.engine.search.hill_climb` records each finished search in its store's
``searches`` table. :func:`build_report` picks one (the last by default), rebuilds its
problem from the store's record and replays it from the store alone
(:mod:`tscobs.report.records`), then writes the settings, each climb's path with its
tails, p-values, adjusted p-values and intervals, the tail histograms, the chosen
mask, the cheapest adequate mask with its sensor bill, and, where given, training runs
and a validity study's trained masks. Figures are embedded as base64 PNG and every
text is escaped. The store is opened read-only (an SQLite file in WAL mode may still
get empty ``-wal``/``-shm`` files). Searches recorded before issue 13 and 16 lack
``correction`` and ``design``: they are replayed as they ran, without correction, in
the fixed design.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tscobs.engine.search import SearchResult
from tscobs.errors import (
    NotStoredError,
    RunError,
    StoreError,
    TscobsError,
)
from tscobs.features import Mask
from tscobs.problems.base import Problem
from tscobs.report.records import (
    PathLike,
    RecordedSearch,
    pick,
    rebuild,
    recorded_searches,
    replay,
)
from tscobs.store import Store, problem_fingerprint

__all__ = [
    "RecordedSearch",
    "ReportInputs",
    "build_report",
    "recorded_searches",
    "replay",
]


# -- HTML ------------------------------------------------------------------------------

from tscobs.report.html import STYLE as _STYLE
from tscobs.report.html import ci as _ci
from tscobs.report.html import escape as _e
from tscobs.report.html import figure as _figure
from tscobs.report.html import number as _num
from tscobs.report.html import table as _table


def _tails(evaluations: Sequence[Any], title: str) -> str:
    from tscobs.plots import plot_tails

    shown = list(evaluations)[:12]
    return _figure(lambda p: plot_tails(shown, p, title=title), title)


# -- the sections ----------------------------------------------------------------------


def _settings(record: RecordedSearch, db: PathLike, result: SearchResult) -> str:
    s = result.settings
    starts = s["starts"] if len(s["starts"]) <= 4 else [f"{len(s['starts'])} masks"]
    looks = f" (looks every {s['batch']})" if "batch" in s else ""
    config = {k: v for k, v in record.config.items() if k not in ("groups", "version")}
    rows = [
        ("store", os.fspath(db)),
        ("search", f"{record.id}, finished {record.created} UTC"),
        ("problem", f"{s['problem']}: {json.dumps(config, sort_keys=True)}"),
        ("feature groups", ", ".join(result.best.space.groups)),
        ("budget", f"{s['n_policies']} policies x {s['n_rollouts']} rollouts a mask"),
        ("seed, tail", f"{s['seed']}, the best {float(s['tail']):.0%} of the policies"),
        ("test", f"{s['test']}, {s['correction']} correction, alpha {s['alpha']}"),
        ("design, strategy", f"{s['design']}{looks}, {s['strategy']}"),
        ("starts", ", ".join(starts)),
        ("masks evaluated", result.n_evaluated),
        ("episodes", f"{result.episodes:,} (fixed design: {result.episodes_fixed:,})"),
    ]
    out = "<h2>Settings</h2>" + _table("setting|value", rows)
    recorded = [[p[0] for p in path] for path in record.result.get("paths", [])]
    replayed = [[str(step.mask) for step in c.path] for c in result.climbs]
    if recorded and recorded != replayed:
        out += (
            '<p class="warning">The replay does not follow the recorded path '
            f"({_e(' -> '.join(recorded[0]))}): the code that judges the tails has "
            "changed since the search ran.</p>"
        )
    return out


def _steps(result: SearchResult, number: int, figures: bool) -> str:
    """One climb: its path, and each step's neighbours with their comparisons."""
    from tscobs import stats

    s, ev, climb = result.settings, result.evaluations, result.climbs[number]
    rows = [
        (j, str(st.mask), st.mask.bitstring, st.tail_mean, st.p_value, st.p_adjusted)
        for j, st in enumerate(climb.path)
    ]
    out = [_table("step|mask|bits|tail mean|p (moved in)|adjusted p", rows)]
    for j, st in enumerate(climb.path):
        trials: list[list[Any]] = []
        moved = set()
        for i, t in enumerate(st.trials):
            n = t.n_policies or int(s["n_policies"])
            a, b = ev[t.mask].first(n).policy_means, ev[st.mask].first(n).policy_means
            options = stats.ComparisonOptions(seed=int(s["seed"]))
            c = stats.compare_tails(
                a, b, float(s["tail"]), test=str(s["test"]), options=options
            )
            row = [str(t.mask), t.mask.bitstring, t.tail_mean, c.difference]
            row += [_ci(c.ci_low, c.ci_high), t.p_value, t.p_adjusted, n, t.stop]
            trials.append(row)
            if j + 1 < len(climb.path) and climb.path[j + 1].mask == t.mask:
                moved.add(i)
        out.append(f"<h4>Step {j}: the neighbours of {_e(st.mask)}</h4>")
        columns = "neighbour|bits|tail mean|difference|95% CI|p (better)|adjusted p"
        out.append(_table(columns + "|policies|stopped", trials, moved))
        if figures and len(result.climbs) == 1:
            shown = [ev[st.mask], *(ev[t.mask] for t in st.trials)]
            out.append(_tails(shown, f"step {j}: the current mask and its neighbours"))
    return "".join(out)


def _climbs(result: SearchResult, figures: bool) -> str:
    s = result.settings
    out = [
        "<h2>The climb</h2><p>p: the one-sided test that a neighbour's right tail is "
        "greater than the current mask's; difference: the neighbour's tail mean minus "
        f"the current one's, with the {_e(s['test'])} test's 95% interval. A move "
        f"needs the adjusted p below {_e(s['alpha'])}; the move made stands out.</p>"
    ]
    for number, climb in enumerate(result.climbs):
        body = _steps(result, number, figures)
        if len(result.climbs) == 1:
            out.append(body)
            continue
        title = f"Climb {number + 1} from {climb.start}: returns {climb.best}"
        out.append(f"<details><summary>{_e(title)}</summary>{body}</details>")
    return "".join(out)


def _chosen(result: SearchResult, figures: bool) -> str:
    best, ev, climbs = result.best, result.evaluations, len(result.climbs)
    out = f"<h2>The chosen mask</h2><p><b>{_e(best)}</b> [{best.bitstring}], tail "
    out += f"mean {_e(_num(ev[best].tail_mean))}"
    if climbs == 1:
        return out + ".</p>"
    out += f", returned by {result.counts[best]} of {climbs} climbs.</p>"
    rows = [(str(m), m.bitstring, c, ev[m].tail_mean) for m, c in result.counts.items()]
    out += _table("mask|bits|climbs returning it|tail mean", rows)
    if figures:
        out += _tails([ev[m] for m in result.counts], "the returned masks' tails")
    return out


def _costs(problem: Problem, result: SearchResult, store: Any, costs: Any) -> str:
    from tscobs.engine.budget import Budget
    from tscobs.engine.evaluator import Evaluator
    from tscobs.engine.settings import Runtime
    from tscobs.problems.traffic import TrafficProblem
    from tscobs.studies.costs import cheapest_adequate, default_costs

    if costs is None and not isinstance(problem, TrafficProblem):
        return ""
    costs = costs if costs is not None else default_costs()
    out, s = "<h2>The cheapest adequate mask</h2>", result.settings
    try:
        costs.check(problem.space)
    except TscobsError as error:
        return out + f'<p class="note">{_e(error)}</p>'
    # The candidates: every evaluated mask the store holds at the full budget.
    numbers = (s["n_policies"], s["n_rollouts"], s["seed"], s["tail"])
    held: dict[Mask, Any] = {}
    from tscobs.stats import EXACT_UNDER_CUTTING

    cut = None if s.get("test", "welch") in EXACT_UNDER_CUTTING else False
    budget = Budget(*numbers)
    with Evaluator(
        problem, budget, Runtime(executor="stored", store=store, cut=cut)
    ) as ev:
        for mask in result.evaluations:
            try:
                held[mask] = ev.evaluate(mask)
            except NotStoredError:
                continue
    if result.best not in held:
        return out + (
            '<p class="note">The store does not hold the chosen mask at the full '
            "budget: no mask can be judged against it.</p>"
        )
    test, alpha = str(s["test"]), float(s["alpha"])
    choice = cheapest_adequate(held, costs, test=test, alpha=alpha, best=result.best)

    def bill(m: Mask) -> str:
        cost, sensors = costs.cover(m.groups)
        return f"{', '.join(sensors) or 'no sensor'}, cost {cost:g} per approach"

    prices = ", ".join(f"{k} {c:g}" for k, (c, _) in costs.sensors.items())
    out += (
        f"<p>Of the {len(held)} masks the store holds at the full budget, the "
        "cheapest whose tail is not significantly worse than the chosen mask's "
        f"(one-sided {_e(test)} test at alpha {alpha:g}) is <b>{_e(choice.cheapest)}"
        f"</b> [{choice.cheapest.bitstring}]: {_e(bill(choice.cheapest))}. The "
        f"chosen mask {_e(choice.best)} needs {_e(bill(choice.best))}. Sensor costs "
        f"per approach: {_e(prices)}; free: {_e(', '.join(sorted(costs.free)))}.</p>"
    )
    order = sorted(held, key=lambda m: (choice.costs[m], -held[m].tail_mean))
    rows = []
    for m in order:
        row: list[Any] = [str(m), m.bitstring, ", ".join(costs.cover(m.groups)[1])]
        row += [f"{choice.costs[m]:g}", held[m].tail_mean, choice.p_values[m]]
        rows.append([*row, "yes" if choice.adequate(m) else "no"])
    columns = "mask|bits|sensors|cost|tail mean|p (the chosen is better)|adequate"
    return out + _table(columns, rows, {order.index(choice.cheapest)})


def _run_dirs(
    paths: Sequence[PathLike], problem: Problem
) -> tuple[list[Path], list[str]]:
    """Run directories: each path itself, or its subfolders of the same problem.

    The same problem is the same training configuration (its random-policy family
    aside): a run directory given itself is refused otherwise, a folder's runs of
    the same problem with another configuration are left out, and returned as the
    first entry each differs in.
    """
    from tscobs.train.logs import (
        check_training_config,
        first_difference,
        training_config,
    )

    config = training_config(problem.config())
    found: list[Path] = []
    left: list[str] = []
    for path in map(Path, paths):
        if (path / "settings.json").is_file():
            try:
                recorded = json.loads((path / "settings.json").read_text())["config"]
            except (OSError, ValueError, KeyError, TypeError):
                raise RunError(
                    f"{str(path / 'settings.json')!r} is not a run's settings file"
                ) from None
            check_training_config(recorded, config, path)
            found.append(path)
            continue
        if not path.is_dir():
            raise RunError(f"{str(path)!r} is neither a run directory nor a folder")
        for child in sorted(path.iterdir()):
            try:
                theirs = json.loads((child / "settings.json").read_text())["config"]
            except (OSError, ValueError, KeyError, TypeError):
                continue
            if not isinstance(theirs, dict) or theirs.get("groups") != config.get(
                "groups"
            ):
                continue  # another problem's run
            if training_config(theirs) == config:
                found.append(child)
            else:
                key, a, b = first_difference("config", training_config(theirs), config)
                left.append(f"{key} is {a!r}, not {b!r}")
    return found, left


def _training(
    paths: Sequence[PathLike], problem: Problem, best: Mask, figures: bool
) -> str:
    from scipy import stats as sps

    from tscobs.plots import plot_curves
    from tscobs.train.logs import load_logs
    from tscobs.train.summary import METRICS, curve_summary, run_summary

    out = "<h2>Training confirmation</h2>"
    frames, infos = {}, {}
    found, left = _run_dirs(paths, problem)
    for d in found:
        info = json.loads((d / "settings.json").read_text())
        label = f"{info.get('mask')} ({info.get('algo')}) [{d.name}]"
        frames[label], infos[label] = load_logs(d), info
    if left:
        out += (
            f'<p class="note">{len(left)} run(s) of this problem with another '
            f"configuration were left out (for example {_e(left[0])}).</p>"
        )
    if not frames:
        return out + '<p class="note">No training run of this problem was found.</p>'
    metric = "return"
    if all("waiting_time" in f for f in frames.values()):
        metric = "waiting_time"
    last = 10
    tables = {
        k: f.pivot(index="seed", columns="episode", values=metric)
        for k, f in frames.items()
    }
    finals = {k: t.iloc[:, -last:].mean(axis=1).to_numpy() for k, t in tables.items()}
    rows: list[list[Any]] = []
    marks = set()
    for label, frame in frames.items():
        r, algo = run_summary(frame, metric, last), infos[label].get("algo")
        chosen = (best.bitstring, algo)
        refs = [k for k, i in infos.items() if (i.get("bits"), i.get("algo")) == chosen]
        p: Any = None
        if label in refs:
            p = "(the chosen mask)"
            marks.add(len(rows))
        elif refs and min(len(finals[refs[0]]), len(finals[label])) > 1:
            test = sps.ttest_ind(finals[label], finals[refs[0]], equal_var=False)
            p = float(test.pvalue)
        row = [label, r["seeds"], r["episodes"], r["first_episode"], r["last_mean"]]
        rows.append([*row, _ci(r["ci_low"], r["ci_high"]), r["best"], p])
    out += (
        f"<p>{_e(METRICS[metric])}: each seed's mean over its last {last} episodes, "
        "averaged over seeds, with a 95% t-interval over seeds; p: Welch's two-sided "
        f"test over seeds against the same learner on the chosen mask {_e(best)}.</p>"
    )
    columns = f"run|seeds|episodes|episode 1|last {last}|95% CI|best episode"
    out += _table(columns + "|p against the chosen mask", rows, marks)
    names = [k for k in METRICS if all(k in f for f in frames.values())]
    summaries = {k: curve_summary(f, last) for k, f in frames.items()}
    rows = [
        [k, *(summaries[k].get(name, {}).get("last_mean") for name in names)]
        for k in frames
    ]
    out += _table(
        "|".join(["run", *(f"{METRICS[k]}, last {last}" for k in names)]), rows
    )
    if figures:
        curves = {k: t.to_numpy(dtype=float) for k, t in tables.items()}
        ylabel = METRICS[metric]
        out += _figure(lambda p: plot_curves(curves, p, ylabel=ylabel), ylabel)
    return out


def _validity(folder: PathLike, problem: Problem, result: SearchResult) -> str:
    from tscobs.direction import Direction
    from tscobs.train.logs import check_training_config
    from tscobs.train.summary import METRICS
    from tscobs.validity import HIGHER_IS_BETTER, Judging, Scored, ground_truth, judge

    root = Path(folder)
    if not root.is_dir():
        raise RunError(f"validity study folder {str(root)!r} does not exist")
    out = f"<h2>Validity: the trained masks of {_e(root)}</h2>"
    scores = {m: float(e.tail_mean) for m, e in result.evaluations.items()}
    learners: dict[str, list[dict[str, Any]]] = {}
    for path in sorted(root.glob("*-*/settings.json")):
        try:
            info = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError):
            raise RunError(
                f"{str(path)!r} is not a run's settings file (not JSON)"
            ) from None
        if not isinstance(info, dict):
            raise RunError(f"{str(path)!r} is not a run's settings file")
        check_training_config(info.get("config"), problem.config(), path.parent)
        learners.setdefault(str(info.get("algo")), []).append(info)
    if not learners:
        return out + '<p class="note">The folder holds no trained mask.</p>'
    for algo, infos in learners.items():
        episodes = [int(i.get("episodes", 0)) for i in infos]
        n = max(set(episodes), key=episodes.count)
        traffic = infos[0].get("config", {}).get("problem") == "traffic"
        metric = "waiting_time" if traffic else "return"
        higher, masks = HIGHER_IS_BETTER[metric], problem.space.masks()
        # report has no --last: the mean of the last 10 episodes, or of all of
        # them in a shorter study (ground_truth refused one of 3 with "last 10").
        truth = ground_truth(
            root, algo, masks, metric=metric, episodes=n, last=min(10, n)
        )
        both = {m: scores[m] for m in truth if m in scores}
        order = sorted(truth, key=lambda m: -truth[m].mean if higher else truth[m].mean)
        rank = order.index(result.best) + 1 if result.best in truth else "-"
        verdict = f"the chosen mask's trained rank: {rank} of {len(truth)}; "
        verdict += f"{len(both)} of the masks this search evaluated are trained"
        if len(both) >= 3:
            cost = n * sum(len(t.seeds) for t in truth.values())
            r = judge(
                Scored("tail", both, result.episodes, climb=result.best),
                truth,
                Judging(Direction.higher_if(higher), cost),
            )
            verdict += (
                f", and their tails rank them as training does with Spearman "
                f"{_num(r.spearman[0])} {_ci(*r.spearman[1:])} (Kendall "
                f"{_num(r.kendall[0])}); the one with the best tail, {r.top}, trained "
                f"{_num(r.regret)} worse than the best trained of them"
            )
        label = f"{algo}: {len(truth)} masks trained for {n} episodes"
        out += f"<h3>{_e(label)}</h3><p>{_e(verdict)}.</p>"
        rows = []
        for m in order:
            row = [str(m), m.bitstring, truth[m].mean, _ci(*truth[m].interval())]
            rows.append([*row, len(truth[m].seeds), scores.get(m)])
        columns = f"mask|bits|trained: {METRICS[metric]}|95% CI|seeds|search's tail"
        out += _table(columns, rows, {rank - 1} if isinstance(rank, int) else ())
    return out


@dataclass(frozen=True)
class ReportInputs:
    """What a report shows besides its store's search.

    Attributes:
        runs: training run directories, or folders of them (those of the same
            problem are taken), summarised as the choice's confirmation.
        validity: a validity study folder (``runs/validity/STUDY``).
        costs: :class:`~tscobs.studies.costs.SensorCosts` for the cheapest
            adequate mask (default: the default costs, for traffic problems).
    """

    runs: Sequence[PathLike] = ()
    validity: PathLike | None = None
    costs: Any = None


def build_report(
    db: PathLike,
    *,
    search: int | None = None,
    inputs: ReportInputs | None = None,
    problem: Problem | None = None,
    figures: bool = True,
    **old: Any,
) -> str:
    """The HTML page of one search recorded in the store ``db``.

    Args:
        db: the result store (read-only; nothing is simulated or written).
        search: the search's id in the store (default: the last recorded).
        inputs: the training runs, validity study and sensor costs it shows
            (:class:`ReportInputs`; default: none, and the default costs).
        problem: the problem, where the store's record cannot rebuild it (one
            defined in Python); its fingerprint must be the search's.
        figures: embed the figures (they need matplotlib).
        **old: the old form's ``runs``, ``validity`` and ``costs``, which work for
            one more release, with a DeprecationWarning.

    Raises:
        StoreError: no store, no recorded search, or a problem not rebuilt.
        SettingsError: no search ``search`` in the store.
        NotStoredError: the store lacks a rollout the replay needs.
    """
    shown = _inputs(inputs, old)
    record = pick(db, search)
    if problem is None:
        problem = rebuild(record)
    seed = int(record.settings["seed"])
    if problem_fingerprint(problem, seed) != record.fingerprint:
        raise StoreError(f"search {record.id} was not made on problem {problem.name}")
    with Store(db, readonly=True) as store:
        result = replay(problem, record, store)
        sections = [
            _settings(record, db, result),
            _chosen(result, figures),
            _climbs(result, figures),
            _costs(problem, result, store, shown.costs),
        ]
    if shown.runs:
        sections.append(_training(shown.runs, problem, result.best, figures))
    if shown.validity is not None:
        sections.append(_validity(shown.validity, problem, result))
    title = f"tscobs report: {result.settings['problem']}, search {record.id}"
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{_e(title)}</title><style>{_STYLE}</style></head><body>"
        f"<h1>{_e(title)}</h1>{''.join(sections)}</body></html>\n"
    )


def _inputs(inputs: ReportInputs | None, old: dict[str, Any]) -> ReportInputs:
    """:func:`build_report`'s inputs: as given, else from its old keywords (warned)."""
    from tscobs.legacy import OldForm

    new = "build_report(db, inputs=ReportInputs(runs=..., validity=..., costs=...))"
    form = OldForm(
        "build_report", {"inputs": ("runs", "validity", "costs")}, {"inputs": new}
    )
    given = form.read((), old, {"inputs": inputs}, stacklevel=4)["inputs"]
    return inputs if inputs is not None else ReportInputs(**given)
