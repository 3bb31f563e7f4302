"""The ``tscobs`` command: parse, call the library, print.

Bad input (an unknown problem, group or option, an empty mask where one is needed, a
tail outside (0, 1], a non-positive count) gives one line on stderr and exit code 2, and
nothing is written.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

import click
import pandas as pd

from tscobs import stats
from tscobs.errors import TscobsError
from tscobs.evaluate import Evaluation, Progress, check_budget, compare, evaluate
from tscobs.executors import EXECUTORS
from tscobs.features import Mask
from tscobs.outputs import Outputs, check_writable
from tscobs.problems.base import Problem
from tscobs.problems.registry import (
    make_problem,
    problem_names,
    problem_options,
    spec,
)
from tscobs.search import STRATEGIES, SearchResult, Step, hill_climb

__all__ = ["cli", "main"]

F = TypeVar("F", bound=Callable[..., Any])


def _not_nan(ctx: click.Context, param: click.Parameter, value: Any) -> Any:
    if isinstance(value, float) and math.isnan(value):
        raise click.BadParameter("nan is not a number in the range", ctx, param)
    return value


def _budget_options(func: F) -> F:
    """The options every evaluating command shares."""
    decorators = [
        click.option(
            "--policies",
            "n_policies",
            type=click.IntRange(min=1),
            help="Random policies per mask [default: the problem's, "
            "1000 for gridworld].",
        ),
        click.option(
            "--rollouts",
            "n_rollouts",
            type=click.IntRange(min=1),
            help="Episodes per policy [default: the problem's, 10 for gridworld].",
        ),
        click.option(
            "--seed",
            type=click.IntRange(min=0),
            default=0,
            show_default=True,
            help="Experiment seed: the same seed gives the same numbers.",
        ),
        click.option(
            "--tail",
            type=click.FloatRange(0.0, 1.0, min_open=True),
            default=0.15,
            show_default=True,
            callback=_not_nan,
            help="Fraction of the best policies kept (the right tail), in (0, 1].",
        ),
        click.option(
            "--variant",
            metavar="NAME",
            help="The problem's variant, e.g. paddle --variant hard "
            "(= -o variant=NAME).",
        ),
        click.option(
            "--controlled",
            metavar="ID,ID,...",
            help="Traffic problems: the signals to control (= -o controlled=...).",
        ),
        click.option(
            "-o",
            "--option",
            "options",
            multiple=True,
            metavar="KEY=VALUE",
            help="A problem option, e.g. -o size=8 (see `tscobs problems`).",
        ),
        click.option(
            "--batch-size",
            type=click.IntRange(min=1),
            default=100,
            show_default=True,
            help="Policies per task (does not change the numbers).",
        ),
        click.option(
            "--json",
            "as_json",
            is_flag=True,
            help="Print one JSON object instead of a table.",
        ),
        click.option("--quiet", "-q", is_flag=True, help="No progress bar."),
        click.option(
            "--executor",
            type=click.Choice(list(EXECUTORS)),
            default="process",
            show_default=True,
            envvar="TSCOBS_EXECUTOR",
            help="Where rollouts run: here, local worker processes, or Ray; stored: "
            "nowhere, replay from the store only (env TSCOBS_EXECUTOR).",
        ),
        click.option(
            "--workers",
            type=click.IntRange(min=1),
            help="Worker processes (process) or CPUs of a local Ray cluster "
            "[default: the number of cores].",
        ),
        click.option(
            "--address",
            help="The Ray cluster's address (with --executor ray) [default: start a "
            "local cluster].",
        ),
        click.option(
            "--db",
            type=click.Path(dir_okay=False),
            help="The result store (SQLite): stored rollouts are reused, so an "
            "interrupted run resumes [default: $TSCOBS_DB, else "
            "~/.cache/tscobs/results.sqlite].",
        ),
        click.option(
            "--no-store", is_flag=True, help="Neither read nor write the result store."
        ),
    ]
    for decorator in reversed(decorators):
        func = decorator(func)
    return func


_test_option = click.option(
    "--test",
    type=click.Choice(stats.TESTS),
    default=stats.DEFAULT_TEST,
    show_default=True,
    help="Test comparing two tails: paired (policies paired by index, calibrated), "
    "paired-bootstrap, welch (the paper's; liberal), mannwhitney, permutation "
    "(pooled); see docs/statistics.md.",
)


def _alpha_option(help_text: str) -> Callable[[F], F]:
    return click.option(
        "--alpha",
        type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True),
        default=0.05,
        show_default=True,
        callback=_not_nan,
        help=help_text,
    )


CONFIG_KEYS = {
    "problem": "problem_name",
    "options": "options",
    "controlled": "controlled",
    "variant": "variant",
    "policies": "n_policies",
    "rollouts": "n_rollouts",
    "seed": "seed",
    "tail": "tail",
    "alpha": "alpha",
    "test": "test",
    "correction": "correction",
    "design": "design",
    "look_every": "look_every",
    "start": "starts",
    "strategy": "strategy",
    "batch_size": "batch_size",
    "executor": "executor",
    "workers": "workers",
    "db": "db",
    "objective": "objective",
    "costs": "costs_path",
    "margin": "margin",
}
"""Config-file keys -> the command's parameters."""


def _load_config(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    """Read a YAML config into the command's defaults: flags given still win."""
    if value is None:
        return
    import yaml

    path = Path(value)
    if not path.is_file():
        raise click.BadParameter(f"{value!r} does not exist", ctx, param)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except (UnicodeDecodeError, ValueError):
        raise click.BadParameter(
            f"{value!r} is not a text (YAML) file", ctx, param
        ) from None
    except OSError as error:
        raise click.BadParameter(
            f"cannot read {value!r}: {error.strerror}", ctx, param
        ) from None
    except yaml.YAMLError as error:
        first = str(error).strip().splitlines()[0]
        raise click.BadParameter(
            f"{value!r} is not valid YAML: {first}", ctx, param
        ) from None
    if not isinstance(data, dict):
        raise click.BadParameter(
            f"{value!r} must hold a mapping of settings", ctx, param
        )
    names = {p.name for p in ctx.command.params}
    defaults: dict[str, Any] = {}
    for key, item in data.items():
        target = CONFIG_KEYS.get(str(key))
        if target is None:
            raise click.BadParameter(
                f"unknown setting {key!r} in {value!r}; valid: "
                f"{', '.join(sorted(CONFIG_KEYS))}",
                ctx,
                param,
            )
        if target not in names:
            # A study's file serves every command: each takes the settings it has.
            continue
        if target == "options":
            if not isinstance(item, dict):
                raise click.BadParameter(
                    f"'options' in {value!r} must be a mapping", ctx, param
                )
            # Merged with -o flags in _setup (a flag wins for its own key).
            ctx.meta["config_options"] = tuple(f"{k}={v}" for k, v in item.items())
            continue
        kind = next(p.type for p in ctx.command.params if p.name == target)
        if isinstance(kind, click.types.IntParamType) and (
            isinstance(item, bool)
            or not isinstance(item, (int, str))
            or (isinstance(item, str) and not item.strip().lstrip("-").isdigit())
        ):
            raise click.BadParameter(
                f"{key!r} in {value!r} must be a whole number, got {item!r}", ctx, param
            )
        if target == "starts":
            item = tuple(item) if isinstance(item, list) else (str(item),)
        elif target == "controlled" and isinstance(item, list):
            item = ",".join(str(i) for i in item)
        defaults[target] = item
    ctx.default_map = {**(ctx.default_map or {}), **defaults}


_costs_option = click.option(
    "--costs",
    "costs_path",
    type=click.Path(dir_okay=False),
    help="Sensor costs (YAML: sensors with cost and provides, free groups) "
    "[default: loop 1, radar 3, camera 4 per approach; see tscobs/costs.py].",
)

_config_option = click.option(
    "--config",
    type=click.Path(dir_okay=False),
    callback=_load_config,
    is_eager=True,
    expose_value=False,
    help="A YAML file of settings (see configs/); flags given here override it.",
)


def _parse_options(options: Sequence[str], flag: str = "-o") -> dict[str, str]:
    """KEY=VALUE items (of ``flag``) as a mapping; a malformed item is a usage error."""
    parsed: dict[str, str] = {}
    for item in options:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise click.BadParameter(
                f"{item!r} is not KEY=VALUE", param_hint=f"'{flag}'"
            )
        parsed[key.strip()] = value.strip()
    return parsed


def _problem_options(
    options: Sequence[str], variant: str | None, controlled: str | None
) -> dict[str, str]:
    """The problem options of a command: its --config file's, then -o, then flags."""
    ctx = click.get_current_context(silent=True)
    from_config = ctx.meta.get("config_options", ()) if ctx is not None else ()
    parsed = _parse_options((*from_config, *options))
    if variant is not None:
        parsed["variant"] = variant
    if controlled is not None:
        parsed["controlled"] = controlled
    return parsed


def _setup(
    name: str,
    options: Sequence[str],
    n_policies: int | None,
    n_rollouts: int | None,
    variant: str | None = None,
    controlled: str | None = None,
) -> tuple[Problem, int, int]:
    if not name:
        raise TscobsError("give a PROBLEM (or a --config file that names one)")
    problem = make_problem(name, _problem_options(options, variant, controlled))
    defaults = spec(name)
    return (
        problem,
        n_policies if n_policies is not None else defaults.n_policies,
        n_rollouts if n_rollouts is not None else defaults.n_rollouts,
    )


@contextmanager
def _runtime(run: dict[str, Any]) -> Iterator[tuple[Any, Any]]:
    """The executor and the store that the run options ask for, closed afterwards."""
    from tscobs.executors import make_executor
    from tscobs.store import Store

    if run.get("address") and run.get("executor") != "ray":
        raise TscobsError("--address needs --executor ray")
    # The executor first: a cluster that cannot be reached leaves no store behind.
    runner = make_executor(
        run.get("executor", "process"),
        workers=run.get("workers"),
        address=run.get("address"),
    )
    try:
        db = None if run.get("no_store") else Store(run.get("db"))
    except BaseException:
        runner.close()
        raise
    try:
        yield runner, db
    finally:
        runner.close()
        if db is not None:
            db.close()


@contextmanager
def _progress(
    total: int | None, quiet: bool, unit: str = "rollout"
) -> Iterator[Progress]:
    """A tqdm bar on stderr (hidden with --quiet or when stderr is not a terminal)."""
    from tqdm import tqdm

    bar = tqdm(
        total=total,
        unit=unit,
        disable=True if quiet else None,
        file=sys.stderr,
        dynamic_ncols=True,
        leave=False,
    )
    try:

        def advance(n: int) -> None:
            bar.update(n)

        advance.bar = bar  # type: ignore[attr-defined]
        yield advance
    finally:
        bar.close()


def _check_output(path: str | None) -> None:
    if path is not None:
        check_writable(path)


def _same_file(a: str, b: str) -> bool:
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _check_distinct(run: dict[str, Any] | None, **outputs: str | None) -> None:
    """Refuse an output that names the result store or another output of the command.

    ``outputs`` maps each output flag (``csv``, ``paths_csv``, ``plot``) to its path.
    Written after the work, such an output would replace the store (or the other
    output) with itself.
    """
    named = [(f"--{k.replace('_', '-')}", v) for k, v in outputs.items() if v]
    if run is not None and not run.get("no_store"):
        from tscobs.store import default_path

        db = str(run.get("db") or default_path())
        for flag, path in named:
            if _same_file(path, db):
                raise TscobsError(
                    f"{flag} {path!r} is the result store (--db); writing it would "
                    "destroy the stored rollouts: give another path"
                )
    for i, (flag, path) in enumerate(named):
        for other, other_path in named[i + 1 :]:
            if _same_file(path, other_path):
                raise TscobsError(
                    f"{flag} and {other} both name {path!r}: give each its own path"
                )


def _write_csv(frame: pd.DataFrame, path: str) -> None:
    """Write a CSV whole or not at all."""
    with Outputs() as out:
        frame.to_csv(out.temp(path), index=False)


def _fmt(value: float | None, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if abs(value) < 10.0 ** (-digits) and value != 0.0:
        return f"{value:.1e}"
    return f"{value:.{digits}f}"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += [
        "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows
    ]
    return "\n".join(line.rstrip() for line in lines)


def _json(obj: dict[str, Any]) -> None:
    def clean(x: Any) -> Any:
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    click.echo(json.dumps(clean(obj), indent=2))


def _header(
    problem: Problem, n_policies: int, n_rollouts: int, seed: int, tail: float
) -> str:
    return (
        f"{problem.name}: {n_policies} policies x {n_rollouts} rollouts, "
        f"seed {seed}, tail {tail:g}"
    )


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="tscobs")
def cli() -> None:
    """Choose an RL agent's observation space without training it.

    For each feature mask, tscobs samples random policies, rolls them out, keeps the
    right tail (best --tail fraction) of their mean returns, and compares masks with a
    statistical test. Masks are written x+y, as bits (110), none or all.
    """


@cli.command("problems")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def problems_command(as_json: bool) -> None:
    """List the named problems, their feature groups and options."""
    rows: list[dict[str, Any]] = []
    for name in problem_names():
        about = spec(name)
        problem = make_problem(name)
        rows.append(
            {
                "name": name,
                "description": about.description,
                "groups": list(problem.space.groups),
                "options": problem_options(name),
                "n_policies": about.n_policies,
                "n_rollouts": about.n_rollouts,
            }
        )
    if as_json:
        _json({"problems": rows})
        return
    import textwrap

    click.echo(
        _table(
            ["problem", "groups", "policies x rollouts", "description"],
            [
                [
                    r["name"],
                    "+".join(r["groups"]),
                    f"{r['n_policies']} x {r['n_rollouts']}",
                    r["description"],
                ]
                for r in rows
            ],
        )
    )
    click.echo("\noptions (-o KEY=VALUE), with their defaults:")
    shared: dict[str, list[str]] = {}
    for r in rows:
        text = " ".join(f"{k}={v}" for k, v in r["options"].items())
        shared.setdefault(text, []).append(r["name"])
    for text, names in shared.items():
        who = names[0] if len(names) == 1 else f"{names[0]} ... {names[-1]}"
        click.echo(
            textwrap.fill(
                text,
                width=88,
                initial_indent=f"  {who}: ",
                subsequent_indent=" " * 6,
            )
        )


@cli.command("evaluate")
@click.argument("problem_name", metavar="PROBLEM")
@_config_option
@click.option("--mask", "-m", required=True, help="The mask, e.g. x+y, 110, all.")
@_budget_options
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write every rollout's return (policy, rollout, return) as CSV.",
)
def evaluate_command(
    problem_name: str,
    mask: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Evaluate one mask: random-policy returns and their right tail.

    Example: tscobs evaluate gridworld --mask x+y --policies 1000 --rollouts 10 --seed 0
    """
    problem, n_policies, n_rollouts = _setup(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    m = problem.space.mask(mask)
    check_budget(n_policies, n_rollouts, tail, seed)
    _check_output(csv_path)
    _check_distinct(run, csv=csv_path)
    with (
        _runtime(run) as (runner, db),
        _progress(n_policies * n_rollouts, quiet) as progress,
    ):
        ev = evaluate(
            problem,
            m,
            n_policies,
            n_rollouts,
            seed,
            tail,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
        )
    if csv_path:
        _write_csv(_returns_frame(ev), csv_path)
    summary = ev.summary()
    if as_json:
        _json(
            {
                "command": "evaluate",
                "problem": problem.name,
                **summary,
                "p_value": None,
                "rows": [{**summary, "p_value": None}],
            }
        )
        return
    click.echo(_header(problem, n_policies, n_rollouts, seed, tail))
    click.echo(
        _table(
            ["mask", "bits", "tail mean", "tail size", "mean", "best"],
            [
                [
                    str(ev.mask),
                    ev.mask.bitstring,
                    _fmt(ev.tail_mean),
                    str(summary["tail_size"]),
                    _fmt(summary["mean"]),
                    _fmt(summary["best"]),
                ]
            ],
        )
    )


def _returns_frame(ev: Evaluation) -> pd.DataFrame:
    n_p, n_r = ev.returns.shape
    return pd.DataFrame(
        {
            "mask": str(ev.mask),
            "policy": [k for k in range(n_p) for _ in range(n_r)],
            "rollout": [r for _ in range(n_p) for r in range(n_r)],
            "return": ev.returns.reshape(-1),
        }
    )


@cli.command("compare")
@click.argument("problem_name", metavar="PROBLEM")
@_config_option
@click.argument("masks", nargs=-1, required=True)
@_budget_options
@_test_option
@_alpha_option("Significance level: rows with p < alpha are marked significant.")
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Write the right-tail histograms (Fig. 3 style) to a PNG/PDF/SVG.",
)
@click.option(
    "--csv", "csv_path", type=click.Path(dir_okay=False), help="Write the table as CSV."
)
def compare_command(
    problem_name: str,
    masks: tuple[str, ...],
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    alpha: float,
    plot_path: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Compare masks on the same policies and seeds; test the first against each other.

    The p-value of each row is that of "the first mask's tail is greater than this
    mask's" under --test. Example: tscobs compare gridworld x+y x y none x+y+t
    """
    problem, n_policies, n_rollouts = _setup(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    parsed = [problem.space.mask(m) for m in masks]
    if len(parsed) < 2:
        raise TscobsError("compare needs at least two masks, e.g. x+y x")
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    _check_output(csv_path)
    _check_distinct(run, csv=csv_path, plot=plot_path)
    check_budget(n_policies, n_rollouts, tail, seed, test)
    total = len(set(parsed)) * n_policies * n_rollouts
    with _runtime(run) as (runner, db), _progress(total, quiet) as progress:
        result = compare(
            problem,
            parsed,
            n_policies,
            n_rollouts,
            seed,
            tail,
            test=test,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
        )
    frame = _marked(result.to_frame(), [r.p_value for r in result.rows], alpha)
    _write_tails(
        [r.evaluation for r in result.rows],
        frame,
        plot_path,
        csv_path,
        f"{problem.name}: right tails ({tail:.0%} of {n_policies} "
        f"policies, {n_rollouts} rollouts, seed {seed})",
    )
    if as_json:
        _json(
            {
                "command": "compare",
                "problem": problem.name,
                "reference": str(result.reference),
                "test": test,
                "alternative": result.alternative,
                "alpha": alpha,
                "n_policies": n_policies,
                "n_rollouts": n_rollouts,
                "seed": seed,
                "tail": tail,
                "rows": frame.astype(object)
                .where(frame.notna(), None)
                .to_dict("records"),
            }
        )
        return
    click.echo(
        _header(problem, n_policies, n_rollouts, seed, tail)
        + f"; {test} test, H1: {result.reference} has the greater tail"
        + f" (* p < {alpha:g})"
    )
    click.echo(
        _table(
            ["mask", "bits", "tail mean", "diff vs first", "95% CI", "p-value", "sig"],
            [
                [
                    str(r.mask),
                    r.mask.bitstring,
                    _fmt(r.tail_mean),
                    "-" if r.test is None else _fmt(r.test.difference),
                    "-"
                    if r.test is None
                    else f"[{_fmt(r.test.ci_low)}, {_fmt(r.test.ci_high)}]",
                    _fmt(r.p_value, 4),
                    "*" if r.p_value is not None and r.p_value < alpha else "",
                ]
                for r in result.rows
            ],
        )
    )
    if plot_path:
        click.echo(f"figure written to {plot_path}")


@cli.command("power")
@click.argument("problem_name", metavar="PROBLEM")
@_config_option
@click.argument("masks", nargs=2)
@_budget_options
@_alpha_option("The paired test's level (one-sided).")
@click.option(
    "--power",
    "target",
    type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True),
    default=0.8,
    show_default=True,
    help="The power wanted.",
)
@click.option(
    "--effect",
    "effects",
    type=click.FloatRange(min=0.0, min_open=True),
    multiple=True,
    help="A tail-mean difference to size for, in return units (repeatable) "
    "[default: the observed one, and 1 %, 2 % and 5 % of the first mask's tail].",
)
def power_command(
    problem_name: str,
    masks: tuple[str, str],
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    alpha: float,
    target: float,
    effects: tuple[float, ...],
    **run: Any,
) -> None:
    """Size a budget: policies the paired test needs, from a pilot of two masks.

    Evaluates the two masks on the same policies (from the store where they are
    there: --executor stored never computes), measures the spread of the paired
    differences and the masks' correlation, and prints the policies needed for each
    effect at --power. Example: tscobs power ingolstadt7 11111 11011 --config
    configs/resco_ingolstadt7_softmax50.yaml --db runs/ingolstadt7_softmax50.sqlite
    --executor stored
    """
    from tscobs.power import measure, paired_power, policies_needed

    problem, n_policies, n_rollouts = _setup(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    parsed = [problem.space.mask(m) for m in masks]
    check_budget(n_policies, n_rollouts, tail, seed, "paired")
    total = len(set(parsed)) * n_policies * n_rollouts
    from tscobs.evaluate import evaluate_many

    with _runtime(run) as (runner, db), _progress(total, quiet) as progress:
        done = evaluate_many(
            problem,
            dict.fromkeys(parsed, n_policies),
            n_rollouts,
            seed,
            tail,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
        )
    evs = [done[m] for m in parsed]
    pilot = measure(evs[0].policy_means, evs[1].policy_means, tail)
    scale = abs(evs[0].tail_mean)
    sizes = list(effects) or [
        *([abs(pilot.difference)] if pilot.difference != 0 else []),
        *(f * scale for f in (0.01, 0.02, 0.05) if scale > 0),
    ]
    rows = []
    for effect in sizes:
        try:
            needed: int | None = policies_needed(effect, pilot.sd, tail, alpha, target)
        except TscobsError:
            needed = None
        rows.append(
            {
                "effect": effect,
                "relative": effect / scale if scale else None,
                "power_now": paired_power(n_policies, effect, pilot.sd, tail, alpha),
                "policies_needed": needed,
            }
        )
    report = {
        "command": "power",
        "problem": problem.name,
        "masks": [_mask_json(m) for m in parsed],
        "n_policies": n_policies,
        "n_rollouts": n_rollouts,
        "seed": seed,
        "tail": tail,
        "alpha": alpha,
        "power": target,
        "difference": pilot.difference,
        "sd": pilot.sd,
        "rho": pilot.rho,
        "spearman": pilot.spearman,
        "rows": rows,
    }
    if as_json:
        _json(report)
        return
    a, b = parsed
    click.echo(
        _header(problem, n_policies, n_rollouts, seed, tail)
        + f"; paired test, alpha {alpha:g} (one-sided), power {target:g}"
    )
    click.echo(
        f"pilot: {a} [{a.bitstring}] - {b} [{b.bitstring}]: tail-mean difference "
        f"{_fmt(pilot.difference)}; paired sd {_fmt(pilot.sd)}; correlation "
        f"{_fmt(pilot.rho, 3)} (Spearman of the means {_fmt(pilot.spearman, 3)})"
    )
    click.echo(
        _table(
            ["effect", "of tail", f"power at {n_policies}", "policies needed"],
            [
                [
                    _fmt(r["effect"]),
                    "-" if r["relative"] is None else f"{r['relative']:.1%}",
                    f"{r['power_now']:.2f}",
                    "> 10,000,000"
                    if r["policies_needed"] is None
                    else f"{r['policies_needed']:,}",
                ]
                for r in rows
            ],
        )
    )


def _marked(
    frame: pd.DataFrame, p_values: Sequence[float | None], alpha: float
) -> pd.DataFrame:
    """The table with a ``significant`` column (``None`` for the reference row)."""
    frame["significant"] = [None if p is None else bool(p < alpha) for p in p_values]
    return frame


def _write_tails(
    evaluations: Sequence[Evaluation],
    frame: pd.DataFrame,
    plot_path: str | None,
    csv_path: str | None,
    title: str,
) -> None:
    """The tails' figure and the table's CSV: both appear together or neither does."""
    with Outputs() as out:
        if plot_path:
            from tscobs.plots import plot_tails

            plot_tails(evaluations, out.temp(plot_path), title=title)
        if csv_path:
            frame.to_csv(out.temp(csv_path), index=False)


@cli.command("search")
@click.argument("problem_name", metavar="PROBLEM", required=False)
@_config_option
@click.option(
    "--start",
    "starts",
    multiple=True,
    default=("all",),
    show_default=True,
    help="Start mask (repeatable), 'all' (the full space) or 'every' "
    "(one climb from each mask).",
)
@_alpha_option("Significance level of a move.")
@_test_option
@click.option(
    "--correction",
    type=click.Choice(stats.CORRECTIONS),
    default="holm",
    show_default=True,
    help="Multiple-comparison correction over the neighbours one step tests "
    "(holm: Holm's step-down; bonferroni; none).",
)
@click.option(
    "--design",
    type=click.Choice(["sequential", "fixed"]),
    default="sequential",
    show_default=True,
    help="sequential: race each step's neighbours in batches of --look-every "
    "policies and stop each comparison once decided (same error rates, a fraction "
    "of the episodes); fixed: every mask gets all --policies.",
)
@click.option(
    "--look-every",
    type=click.IntRange(min=1),
    default=50,
    show_default=True,
    help="With --design sequential: policies added between looks.",
)
@click.option(
    "--strategy",
    type=click.Choice(STRATEGIES),
    default="best",
    show_default=True,
    help="best: move to the best significant neighbour; first: to the first.",
)
@_budget_options
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write the returned masks (mask, bits, starts, tail mean) as CSV.",
)
@click.option(
    "--paths-csv",
    "paths_csv",
    type=click.Path(dir_okay=False),
    help="Write every climb's path (climb, step, mask, tail mean, p-value) as CSV.",
)
@click.option(
    "--objective",
    type=click.Choice(["best", "cheapest"]),
    default="best",
    show_default=True,
    help="cheapest: also report the cheapest evaluated mask whose tail is not "
    "significantly worse than the search's mask (--test, --alpha, --margin; sensor "
    "costs from --costs).",
)
@_costs_option
@click.option(
    "--margin",
    type=click.FloatRange(min=0.0),
    default=0.0,
    show_default=True,
    callback=_not_nan,
    help="With --objective cheapest: return units the best may exceed a mask by and "
    "the mask still count as not worse.",
)
def search_command(
    problem_name: str,
    starts: tuple[str, ...],
    alpha: float,
    strategy: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    correction: str,
    design: str,
    look_every: int,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    csv_path: str | None,
    paths_csv: str | None,
    objective: str,
    costs_path: str | None,
    margin: float,
    **run: Any,
) -> None:
    """Hill Climbing over masks: move to a significantly better neighbour until none is.

    Example: tscobs search gridworld --start all ; tscobs search gridworld --start every
    ; tscobs search ingolstadt7 --objective cheapest
    """
    problem, n_policies, n_rollouts = _setup(
        problem_name, options, n_policies, n_rollouts, variant, run.pop("controlled")
    )
    sensor_costs = None
    if objective == "cheapest" or costs_path:
        sensor_costs = _sensor_costs(costs_path)
        sensor_costs.check(problem.space)
    start: Any
    if any(s.strip().lower() == "every" for s in starts):
        if len(starts) > 1:
            raise TscobsError("--start every cannot be combined with other starts")
        start = "every"
    else:
        start = [problem.space.mask(s) for s in starts]
    _check_output(csv_path)
    _check_output(paths_csv)
    _check_distinct(run, csv=csv_path, paths_csv=paths_csv)
    check_budget(n_policies, n_rollouts, tail, seed, test)
    from tscobs.search import check_design
    from tscobs.sequential import SequentialDesign

    if objective == "cheapest" and design == "sequential":
        # "Not significantly worse" needs every mask at the full budget: a mask that
        # a race dropped early has too few policies to show that it is worse.
        ctx = click.get_current_context()
        if ctx.get_parameter_source("design") == click.core.ParameterSource.COMMANDLINE:
            raise TscobsError(
                "--objective cheapest judges every mask at the full budget: use "
                "--design fixed with it"
            )
        design = "fixed"
    race = SequentialDesign(batch=look_every)
    check_design(design, race, test, strategy, n_policies, tail)
    header = (
        _header(problem, n_policies, n_rollouts, seed, tail)
        + f"; {test} test, {correction} correction, alpha {alpha:g}, "
        f"strategy {strategy}, "
        + (
            f"sequential design (looks every {look_every})"
            if design == "sequential"
            else "fixed design"
        )
    )
    single = start != "every" and len(start) == 1
    live = not as_json and single
    if live:
        click.echo(header)
    width = _mask_width(problem.space)
    with _runtime(run) as (runner, db), _progress(0, quiet) as progress:
        bar = progress.bar  # type: ignore[attr-defined]

        def on_plan(climb: int, step: int, n_masks: int) -> None:
            bar.total += n_masks * n_policies * n_rollouts
            bar.refresh()

        def on_evaluate(climb: int, step: int, mask: Mask) -> None:
            where = f"climb {climb + 1}/{len(result_starts)}, " if not single else ""
            bar.set_postfix_str(f"{where}step {step}: {mask} [{mask.bitstring}]")
            bar.refresh()

        def on_step(climb: int, index: int, step: Step, nxt: Mask | None) -> None:
            if live:
                for line in _step_lines(index, step, nxt, width):
                    bar.write(line, file=sys.stdout)

        result_starts = problem.space.masks() if start == "every" else start
        result = hill_climb(
            problem,
            start,
            n_policies=n_policies,
            n_rollouts=n_rollouts,
            seed=seed,
            tail=tail,
            alpha=alpha,
            test=test,
            correction=correction,
            strategy=strategy,  # type: ignore[arg-type]
            design=design,
            sequential=race,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
            on_evaluate=on_evaluate,
            on_step=on_step,
            on_plan=on_plan,
        )
    with Outputs() as out:
        if csv_path:
            result.summary_frame().to_csv(out.temp(csv_path), index=False)
        if paths_csv:
            result.path_frame().to_csv(out.temp(paths_csv), index=False)
    choice = None
    if objective == "cheapest":
        from tscobs.costs import cheapest_adequate

        assert sensor_costs is not None
        choice = cheapest_adequate(
            result.evaluations,
            sensor_costs,
            test=test,
            alpha=alpha,
            margin=margin,
            best=result.best,
        )
    if as_json:
        report = _search_json(problem, result)
        if choice is not None:
            report["objective"] = _choice_json(choice, result)
        _json(report)
        return
    if len(result.climbs) == 1:
        _print_best(result)
    else:
        click.echo(header)
        _print_multistart(result)
    from tscobs.validity import measured

    note = measured(problem.name)
    if note is not None:
        click.echo(note)
    if choice is not None:
        _print_choice(choice, result)


def _sensor_costs(path: str | None) -> Any:
    from tscobs.costs import DEFAULT_SENSORS, load_costs

    return load_costs(path) if path else DEFAULT_SENSORS


def _choice_json(choice: Any, result: SearchResult) -> dict[str, Any]:
    return {
        "objective": "cheapest",
        "rule": _choice_rule(choice),
        "best": {
            **_mask_json(choice.best),
            "cost": choice.costs[choice.best],
            "tail_mean": result.evaluations[choice.best].tail_mean,
        },
        "cheapest": {
            **_mask_json(choice.cheapest),
            "cost": choice.costs[choice.cheapest],
            "tail_mean": result.evaluations[choice.cheapest].tail_mean,
            "p_value": choice.p_values[choice.cheapest],
        },
        "masks": [
            {
                **_mask_json(m),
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


def _print_choice(choice: Any, result: SearchResult) -> None:
    best, cheap = choice.best, choice.cheapest
    click.echo(
        f"search's mask: {best} [{best.bitstring}] cost {choice.costs[best]:g}, "
        f"tail mean {_fmt(result.evaluations[best].tail_mean)}"
    )
    p = choice.p_values[cheap]
    click.echo(
        f"cheapest mask: {cheap} [{cheap.bitstring}] cost {choice.costs[cheap]:g}, "
        f"tail mean {_fmt(result.evaluations[cheap].tail_mean)}"
        + (f", p = {_fmt(p, 4)} against it" if p is not None else " (the same)")
    )
    click.echo(f"  rule: {_choice_rule(choice)}; among {len(choice.costs)} masks")


def _mask_width(space: Any) -> int:
    """Column width for mask names: the longest mask of the space, at least 24."""
    return max(24, len("+".join(space.groups)))


def _step_lines(index: int, step: Step, nxt: Mask | None, width: int) -> list[str]:
    """The lines of one step of a climb: the mask stood on and its neighbours."""
    moved = (
        f" (moved in, p = {_fmt(step.p_value, 4)}, adjusted {_fmt(step.p_adjusted, 4)})"
        if step.p_value is not None
        else " (start)"
    )
    lines = [
        f"step {index}: {step.mask} [{step.mask.bitstring}] "
        f"tail mean {_fmt(step.tail_mean)}{moved}"
    ]
    for trial in step.trials:
        mark = "  <- move" if trial.mask == nxt else ""
        raced = (
            f"  [{trial.stop} at {trial.n_policies}]" if trial.stop is not None else ""
        )
        lines.append(
            f"    {trial.mask!s:<{width}} tail mean {_fmt(trial.tail_mean):>8}"
            f"  p = {_fmt(trial.p_value, 4)}  adjusted "
            f"{_fmt(trial.p_adjusted, 4)}{raced}{mark}"
        )
    return lines


def _print_best(result: SearchResult) -> None:
    ev = result.evaluations[result.best]
    click.echo(
        f"best: {result.best} [{result.best.bitstring}] tail mean "
        f"{_fmt(ev.tail_mean)}; {result.n_evaluated} masks evaluated"
    )
    _print_episodes(result)


def _print_episodes(result: SearchResult) -> None:
    click.echo(
        f"episodes: {result.episodes:,}, against {result.episodes_fixed:,} for the "
        f"fixed design ({result.episodes / result.episodes_fixed:.2f})"
    )


def _print_multistart(result: SearchResult) -> None:
    rows = [
        [
            str(mask),
            mask.bitstring,
            str(count),
            _fmt(result.evaluations[mask].tail_mean),
        ]
        for mask, count in result.counts.items()
    ]
    click.echo(_table(["returned mask", "bits", "starts", "tail mean"], rows))
    click.echo(
        f"{len(result.climbs)} starts, {result.n_moved} of them moved; "
        f"{result.mean_evaluated:.2f} distinct masks evaluated per start on "
        f"average; {result.n_evaluated} in all"
    )
    click.echo(f"best (most often returned): {result.best} [{result.best.bitstring}]")
    _print_episodes(result)


def _mask_json(mask: Mask) -> dict[str, str]:
    return {"mask": str(mask), "bits": mask.bitstring}


LITERATURE_COLUMNS = [
    "rank",
    "ref",
    "mask",
    "groups",
    "tail mean",
    "95% CI",
    "p vs best",
    "sig",
    "cost",
]


@cli.command("literature")
@click.argument("map_name", metavar="MAP")
@_config_option
@_budget_options
@_test_option
@_alpha_option("Significance level: rows with p < alpha are marked significant.")
@_costs_option
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Draw the right tails of the masks, best first (.png, .pdf, .svg).",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write the ranking as CSV.",
)
def literature_command(
    map_name: str,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    test: str,
    alpha: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    costs_path: str | None,
    plot_path: str | None,
    csv_path: str | None,
    **run: Any,
) -> None:
    """Rank the literature's observation spaces (Table 1 (A)-(K), RESCO, the paper's).

    Every space is evaluated under the same random policies and seeds; the p-value of
    each row is that of "the best space's tail is greater than this one's".
    Example: tscobs literature ingolstadt7 --policies 100 -o end_time=58200
    """
    from tscobs.envs.tsc.network import maps
    from tscobs.literature import CATALOGUE, GROUPS, rank
    from tscobs.problems.traffic import TrafficProblem

    if map_name not in maps():
        raise TscobsError(
            f"tscobs literature needs a traffic map, not {map_name!r}; valid: "
            + ", ".join(maps())
        )
    if any(o.partition("=")[0].strip() == "groups" for o in options):
        raise TscobsError(
            "tscobs literature sets the groups itself (" + "+".join(GROUPS) + ")"
        )
    problem, n_policies, n_rollouts = _setup(
        map_name,
        (*options, "groups=" + "+".join(GROUPS)),
        n_policies,
        n_rollouts,
        variant,
        run.pop("controlled"),
    )
    assert isinstance(problem, TrafficProblem)
    sensor_costs = _sensor_costs(costs_path)
    sensor_costs.check(problem.space)
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    _check_output(csv_path)
    _check_distinct(run, csv=csv_path, plot=plot_path)
    n_masks = len({problem.space.mask(e.spec) for e in CATALOGUE})
    check_budget(n_policies, n_rollouts, tail, seed, test)
    total = n_masks * n_policies * n_rollouts
    with _runtime(run) as (runner, db), _progress(total, quiet) as progress:
        ranking = rank(
            problem,
            CATALOGUE,
            n_policies,
            n_rollouts,
            seed,
            tail,
            test=test,
            costs=sensor_costs,
            batch_size=batch_size,
            progress=progress,
            executor=runner,
            store=db,
        )
    frame = _marked(ranking.to_frame(), [r.p_value for r in ranking.rows], alpha)
    _write_tails(
        [ranking.evaluations[r.mask] for r in ranking.rows],
        frame,
        plot_path,
        csv_path,
        f"{problem.name}: the literature's observation spaces "
        f"({tail:.0%} of {n_policies} policies, seed {seed})",
    )
    if as_json:
        _json(
            {
                "command": "literature",
                "problem": problem.name,
                "test": test,
                "alpha": alpha,
                "n_policies": n_policies,
                "n_rollouts": n_rollouts,
                "seed": seed,
                "tail": tail,
                "rows": frame.astype(object)
                .where(frame.notna(), None)
                .to_dict("records"),
            }
        )
        return
    click.echo(
        _header(problem, n_policies, n_rollouts, seed, tail)
        + f"; {test} test, H1: the best has the greater tail (* p < {alpha:g})"
    )
    click.echo(
        _table(
            LITERATURE_COLUMNS,
            [
                [
                    str(i + 1),
                    ",".join(r.keys),
                    str(r.mask),
                    str(r.n_groups),
                    _fmt(r.tail_mean),
                    f"[{_fmt(r.ci_low)}, {_fmt(r.ci_high)}]",
                    _fmt(r.p_value, 4),
                    "*" if r.p_value is not None and r.p_value < alpha else "",
                    "-" if r.cost is None else f"{r.cost:g}",
                ]
                for i, r in enumerate(ranking.rows)
            ],
        )
    )
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _search_json(problem: Problem, result: SearchResult) -> dict[str, Any]:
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
                        **_mask_json(trial.mask),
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
            {**_mask_json(m), "count": c, "tail_mean": result.evaluations[m].tail_mean}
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
                        **_mask_json(s.mask),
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


TRAIN_METRICS = {
    "return": "return",
    "delay": "average delay (s)",
    "waiting_time": "waiting time per vehicle (s)",
    "trip_time": "average trip time (s)",
    "queue": "average queue (vehicles)",
    "steps": "steps",
    "loss": "loss",
}
"""Episode-log columns the training commands summarise, with their labels."""


def _episode_line(seed: int, row: dict[str, Any], episodes: int) -> str:
    parts = [f"seed {seed}: episode {row['episode']}/{episodes}"]
    parts.append(f"return {_fmt(row['return'], 2)}")
    for key in ("delay", "waiting_time"):
        if key in row:
            parts.append(f"{key} {_fmt(row[key], 1)} s")
    if "epsilon" in row:
        parts.append(f"epsilon {_fmt(row['epsilon'], 2)}")
    return ", ".join(parts) + f" ({row['seconds']:.1f} s)"


@cli.command("validate")
@click.argument("problem_name", metavar="PROBLEM", required=False)
@_config_option
@click.option(
    "--masks",
    "mask_specs",
    multiple=True,
    help="A mask of the study (repeatable) [default: every mask of the problem].",
)
@click.option(
    "--algo",
    "algos",
    type=click.Choice(["dqn", "ppo"]),
    multiple=True,
    help="A learner (repeatable) [default: dqn].",
)
@click.option(
    "--seeds",
    "n_seeds",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Training seeds per mask and learner (seeds 0, 1, ...).",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=100,
    show_default=True,
    help="Training episodes per seed.",
)
@click.option(
    "--last",
    type=click.IntRange(min=1),
    default=10,
    show_default=True,
    help="A mask's trained performance: the mean of each seed's last episodes.",
)
@click.option(
    "--metric",
    type=click.Choice(["return", "waiting_time", "delay"]),
    help="What masks are judged by [default: waiting_time on traffic, else return].",
)
@click.option(
    "--run-dir",
    type=click.Path(file_okay=False),
    help="The study folder (one train run directory per learner and mask; a "
    "rerun resumes) [default: results/validity/PROBLEM].",
)
@click.option(
    "--family",
    "families",
    multiple=True,
    help="A random-policy family to score with, as problem options, e.g. "
    "policy=softmax,temperature=50 (repeatable) [default: the problem's own].",
)
@click.option(
    "--relevance-episodes",
    type=click.IntRange(min=0),
    default=100,
    show_default=True,
    help="Uniform-random episodes of the relevance scorer (0: skip it).",
)
@click.option(
    "--train/--no-train",
    default=True,
    show_default=True,
    help="Train what is missing first, or judge only the finished seeds.",
)
@click.option(
    "--csv", "csv_path", type=click.Path(dir_okay=False), help="Write the table."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Scatter plots of each score against trained performance (first learner).",
)
@_budget_options
def validate_command(
    problem_name: str | None,
    mask_specs: tuple[str, ...],
    algos: tuple[str, ...],
    n_seeds: int,
    episodes: int,
    last: int,
    metric: str | None,
    run_dir: str | None,
    families: tuple[str, ...],
    relevance_episodes: int,
    train: bool,
    csv_path: str | None,
    plot_path: str | None,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    **run: Any,
) -> None:
    """How well does each no-training score predict what trained agents reach?

    Trains every mask with each learner over several seeds (resumable train run
    directories), then ranks the masks by each scorer (random-policy tails, short
    training, a relevance score from uniform-random rollouts, mask size) and reports
    rank correlations with bootstrap CIs, the regret of each scorer's top mask, the
    rank of its climb's mask, and its cost in episodes. Example: tscobs validate
    gridworld --algo dqn --episodes 200
    """
    from tscobs.validity import HIGHER_IS_BETTER, Family, run_study

    controlled = run.pop("controlled")
    problem, n_policies, n_rollouts = _setup(
        problem_name or "", options, n_policies, n_rollouts, variant, controlled
    )
    assert problem_name is not None
    from tscobs.problems.traffic import TrafficProblem

    is_traffic = isinstance(problem, TrafficProblem)
    metric = metric or ("waiting_time" if is_traffic else "return")
    if metric != "return" and not is_traffic:
        raise TscobsError(f"--metric {metric} is for traffic problems; use return")
    if last > episodes:
        raise TscobsError(f"--last {last} is more than --episodes {episodes}")
    masks = (
        [problem.space.mask(m) for m in mask_specs]
        if mask_specs
        else problem.space.masks()
    )
    if len(set(masks)) < 3:
        raise TscobsError("a validity study needs at least 3 distinct masks")
    learners = list(dict.fromkeys(algos or ("dqn",)))
    check_budget(n_policies, n_rollouts, tail, seed, "paired")
    base = _problem_options(options, variant, controlled)
    fams = [
        Family(
            f"{problem.name}, {n_policies} x {n_rollouts}",
            problem,
            n_policies,
            n_rollouts,
            tail,
        )
    ]
    for spec_text in families:
        extra = _parse_options(spec_text.split(","), "--family")
        fam_problem = make_problem(problem_name, {**base, **extra})
        label = ",".join(f"{k}={v}" for k, v in extra.items())
        fams.append(Family(label, fam_problem, n_policies, n_rollouts, tail))
    if families:
        fams = fams[1:]
    root = Path(run_dir or f"results/validity/{problem.name}")
    _check_output(csv_path)
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    _check_distinct(run, csv=csv_path, plot=plot_path)
    import torch

    torch.set_num_threads(1)

    def on_run(algo: str, mask: Mask) -> None:
        if not quiet:
            click.echo(f"training {algo} on {mask} [{mask.bitstring}]", err=True)

    with _runtime(run) as (runner, db), _progress(None, quiet) as progress:
        study = run_study(
            problem,
            masks,
            learners,
            root,
            seeds=list(range(n_seeds)),
            episodes=episodes,
            last=last,
            metric=metric,
            families=fams,
            relevance_episodes=relevance_episodes,
            seed=seed,
            executor=runner,
            store=db,
            train=train,
            problem_name=problem_name,
            options=base,
            workers=int(run.get("workers") or 1),
            on_run=on_run,
            progress=progress,
        )
    frame = study.to_frame()
    with Outputs() as out:
        if csv_path:
            frame.to_csv(out.temp(csv_path), index=False)
    if plot_path:
        from tscobs.plots import plot_validity

        first = learners[0]
        plot_validity(
            study.scores,
            {m: t.mean for m, t in study.truth[first].items()},
            plot_path,
            ylabel=f"{metric} ({first})",
            title=f"{problem.name}: scores against trained {first}",
        )
    if as_json:
        _json(
            {
                "command": "validate",
                "problem": problem.name,
                "metric": metric,
                "higher_is_better": HIGHER_IS_BETTER[metric],
                "run_dir": str(root),
                "training_episodes": study.training_episodes,
                "truth": study.truth_frame().to_dict("records"),
                "scorers": frame.to_dict("records"),
            }
        )
        return
    for algo in learners:
        truth = study.truth[algo]
        click.echo(
            f"{problem.name}: {algo}, {len(truth)} of {len(masks)} masks trained "
            f"({n_seeds} seeds x {episodes} episodes; {metric} over the last {last}); "
            f"training every mask costs {study.training_episodes[algo]:,} episodes"
        )
        if not study.reports[algo]:
            click.echo("  fewer than 3 masks trained: nothing to judge yet")
            continue
        click.echo(
            _table(
                [
                    "scorer",
                    "Spearman [95% CI]",
                    "Kendall",
                    "top",
                    "regret",
                    "climb",
                    "rank",
                    "episodes",
                    "cost",
                ],
                [
                    [
                        r.name,
                        f"{r.spearman[0]:+.2f} [{r.spearman[1]:+.2f}, "
                        f"{r.spearman[2]:+.2f}]",
                        f"{r.kendall[0]:+.2f}",
                        r.top.bitstring,
                        f"{r.regret:.3g} ({r.regret_share:.0%})",
                        r.climb.bitstring,
                        str(r.climb_rank),
                        f"{r.episodes:,}",
                        f"{r.cost_ratio:.2f}",
                    ]
                    for r in study.reports[algo]
                ],
            )
        )
    if plot_path:
        click.echo(f"figure written to {plot_path}")


@cli.command("train")
@click.argument("problem_name", metavar="PROBLEM")
@_config_option
@click.option(
    "--mask", "-m", required=True, help="The observed groups, e.g. phase+wait+queue."
)
@click.option(
    "--algo",
    type=click.Choice(["dqn", "ppo"]),
    default="dqn",
    show_default=True,
    help="dqn: double DQN (RESCO's IDQN); ppo: PPO (RESCO's IPPO).",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=100,
    show_default=True,
    help="Training episodes per seed.",
)
@click.option(
    "--seeds",
    "n_seeds",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Independent runs: seeds --seed, --seed+1, ...",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="The first run's seed.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    help="Seeds trained at once, one process each [default: seeds or cores, "
    "whichever is fewer].",
)
@click.option(
    "--run-dir",
    type=click.Path(file_okay=False),
    help="Where logs, checkpoints and models go; running the same command again "
    "resumes it [default: results/train/PROBLEM-BITS-ALGO].",
)
@click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="KEY=VALUE",
    help="An algorithm setting, e.g. --set lr=5e-4 --set hidden=128,128 "
    "(see docs/training.md).",
)
@click.option(
    "--reward",
    type=click.Choice(["wait", "wait_norm"]),
    help="Traffic problems: the reward learned from [default: wait_norm, RESCO's].",
)
@click.option(
    "--variant",
    metavar="NAME",
    help="The problem's variant, e.g. paddle --variant hard (= -o variant=NAME).",
)
@click.option(
    "--controlled",
    metavar="ID,ID,...",
    help="Traffic problems: the signals to control (= -o controlled=...).",
)
@click.option(
    "-o",
    "--option",
    "options",
    multiple=True,
    metavar="KEY=VALUE",
    help="A problem option, e.g. -o end_time=30600 (see `tscobs problems`).",
)
@click.option(
    "--checkpoint-seconds",
    type=click.FloatRange(min=0.0),
    default=30.0,
    show_default=True,
    help="Least time between checkpoints (one is always written at the end).",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--quiet", "-q", is_flag=True, help="No line per episode.")
def train_command(
    problem_name: str,
    mask: str,
    algo: str,
    episodes: int,
    n_seeds: int,
    seed: int,
    workers: int | None,
    run_dir: str | None,
    sets: tuple[str, ...],
    reward: str | None,
    variant: str | None,
    controlled: str | None,
    options: tuple[str, ...],
    checkpoint_seconds: float,
    as_json: bool,
    quiet: bool,
) -> None:
    """Train DQN or PPO agents on a mask (one per intersection on traffic).

    Each seed's per-episode return and metrics go to RUN_DIR/seed-N/log.csv, with the
    resolved settings in RUN_DIR/settings.json; see `tscobs curves` for plots.

    Example: tscobs train ingolstadt7 --mask phase+wait+queue --algo dqn --seeds 5
    """
    import os

    from tscobs.train import make_settings, run_seeds

    problem, _, _ = _setup(problem_name, options, None, None, variant, controlled)
    m = problem.space.mask(mask)
    settings = make_settings(algo, _parse_options(sets, "--set"))
    from tscobs.problems.traffic import TrafficProblem

    if reward is not None and not isinstance(problem, TrafficProblem):
        raise TscobsError(
            f"--reward is for traffic problems; {problem_name} has its env's own reward"
        )
    directory = Path(run_dir or f"results/train/{problem.name}-{m.bitstring}-{algo}")
    if directory.exists() and not directory.is_dir():
        raise TscobsError(f"cannot use {str(directory)!r} as a run directory: a file")
    seeds = list(range(seed, seed + n_seeds))
    n_workers = workers or min(n_seeds, os.cpu_count() or 1)
    parsed = _problem_options(options, variant, controlled)

    def progress(s: int, row: dict[str, Any]) -> None:
        if not quiet:
            click.echo(_episode_line(s, row, episodes), err=True)

    import torch

    torch.set_num_threads(1)
    logs = run_seeds(
        problem,
        m,
        algo,
        directory=directory,
        seeds=seeds,
        episodes=episodes,
        settings=settings,
        reward=reward,
        workers=n_workers,
        problem_name=problem_name,
        options=parsed,
        checkpoint_seconds=checkpoint_seconds,
        progress=progress,
    )
    frame = pd.concat(
        [log.assign(seed=s) for s, log in logs.items()], ignore_index=True
    )
    summary = _curve_summary(frame, min(10, episodes))
    if as_json:
        _json(
            {
                "problem": problem.name,
                "mask": _mask_json(m),
                "algo": algo,
                "episodes": episodes,
                "seeds": seeds,
                "run_dir": str(directory),
                "summary": summary,
            }
        )
        return
    click.echo(
        f"{problem.name}: {algo} on {m} [{m.bitstring}], {episodes} episodes x "
        f"{len(seeds)} seeds"
    )
    _print_curve_summary(summary, min(10, episodes))
    click.echo(f"logs, checkpoints and models in {directory}")


BETTER = {
    "return": max,
    "delay": min,
    "waiting_time": min,
    "trip_time": min,
    "queue": min,
}
"""How a metric's best episode is chosen (none for steps and loss)."""


def _run_summary(frame: pd.DataFrame, metric: str, last: int) -> dict[str, Any]:
    """One run's metric over seeds: episode 1, each seed's last episodes and best.

    ``last_mean`` is the mean over seeds of each seed's mean over its last ``last``
    episodes (with a 95% t-interval over seeds); ``best`` the mean over seeds of each
    seed's best episode (the smallest delay, the greatest return).
    """
    from tscobs.stats import t_interval

    table = frame.pivot(index="seed", columns="episode", values=metric)
    n_done = int(frame.groupby("seed")["episode"].max().min())
    final = table.loc[:, max(1, n_done - last + 1) : n_done].mean(axis=1)
    mean, low, high = t_interval(final.to_numpy().reshape(-1, 1))
    pick = BETTER.get(metric)
    best = float(table.agg(pick, axis=1).mean()) if pick is not None else float("nan")
    return {
        "seeds": int(table.shape[0]),
        "episodes": n_done,
        "first_episode": float(table[1].mean()) if 1 in table else float("nan"),
        "last_mean": float(mean[0]),
        "ci_low": float(low[0]),
        "ci_high": float(high[0]),
        "best": best,
    }


def _curve_summary(frame: pd.DataFrame, last: int) -> dict[str, dict[str, Any]]:
    """Per logged metric, the run's summary (:func:`_run_summary`)."""
    return {
        key: _run_summary(frame, key, last)
        for key in TRAIN_METRICS
        if key in frame and not frame[key].isna().all()
    }


def _print_curve_summary(summary: dict[str, dict[str, float]], last: int) -> None:
    rows = [
        [
            TRAIN_METRICS[key],
            _fmt(v["first_episode"], 2),
            _fmt(v["last_mean"], 2),
            f"[{_fmt(v['ci_low'], 2)}, {_fmt(v['ci_high'], 2)}]",
            _fmt(v["best"], 2),
        ]
        for key, v in summary.items()
    ]
    click.echo(
        _table(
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


@cli.command("curves")
@click.argument("run_dirs", nargs=-1, required=True, type=click.Path(file_okay=False))
@click.option(
    "--metric",
    type=click.Choice(list(TRAIN_METRICS)),
    help="The curve to summarise and plot [default: waiting_time where the runs "
    "have it, else return].",
)
@click.option(
    "--label",
    "labels",
    multiple=True,
    help="A name per run directory, in order [default: mask (algo)].",
)
@click.option(
    "--last",
    type=click.IntRange(min=1),
    default=10,
    show_default=True,
    help="Summarise the mean of each seed's last N episodes.",
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Draw mean curves with 95% confidence bands over seeds (.png, .pdf, .svg).",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="Write every run's episode logs as one CSV (with run and seed columns).",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def curves_command(
    run_dirs: tuple[str, ...],
    metric: str | None,
    labels: tuple[str, ...],
    last: int,
    plot_path: str | None,
    csv_path: str | None,
    as_json: bool,
) -> None:
    """Compare training runs: a summary table, and curves with confidence bands.

    Example: tscobs curves runs/train/ingolstadt7-11111-dqn
    runs/train/ingolstadt7-10110-dqn --plot fig5c.png
    """
    from tscobs.plots import check_plot_path, plot_curves

    if labels and len(labels) != len(run_dirs):
        raise TscobsError(
            f"give one --label per run directory ({len(run_dirs)}), got {len(labels)}"
        )
    if plot_path:
        check_plot_path(plot_path)
    _check_output(csv_path)
    _check_distinct(None, csv=csv_path, plot=plot_path)
    for flag, path in (("--csv", csv_path), ("--plot", plot_path)):
        target = Path(path).resolve() if path else None
        for directory in run_dirs:
            if target is not None and target.is_relative_to(Path(directory).resolve()):
                raise TscobsError(
                    f"{flag} {path!r} is inside the run directory {directory!r}: "
                    "write it elsewhere"
                )
    frames: dict[str, pd.DataFrame] = {}
    for i, directory in enumerate(run_dirs):
        frame = _load_training_logs(directory)
        info = json.loads((Path(directory) / "settings.json").read_text())
        label = labels[i] if labels else f"{info.get('mask')} ({info.get('algo')})"
        if label in frames:
            label = f"{label} [{directory}]"
        frames[label] = frame
    if metric is None:
        metric = (
            "waiting_time"
            if all("waiting_time" in f for f in frames.values())
            else "return"
        )
    missing = [label for label, f in frames.items() if metric not in f]
    if missing:
        raise TscobsError(f"run {missing[0]!r} has no {metric!r} in its logs")
    rows = []
    report: dict[str, Any] = {}
    curves: dict[str, Any] = {}
    for label, frame in frames.items():
        table = frame.pivot(index="seed", columns="episode", values=metric)
        curves[label] = table.to_numpy(dtype=float)
        report[label] = r = _run_summary(frame, metric, last)
        rows.append(
            [
                label,
                str(r["seeds"]),
                str(r["episodes"]),
                _fmt(r["first_episode"], 2),
                _fmt(r["last_mean"], 2),
                f"[{_fmt(r['ci_low'], 2)}, {_fmt(r['ci_high'], 2)}]",
                _fmt(r["best"], 2),
            ]
        )
    with Outputs() as out:
        if csv_path:
            pd.concat(
                [f.assign(run=label) for label, f in frames.items()], ignore_index=True
            ).to_csv(out.temp(csv_path), index=False)
    if plot_path:
        plot_curves(curves, plot_path, ylabel=TRAIN_METRICS[metric])
    if as_json:
        _json({"metric": metric, "last": last, "runs": report})
        return
    click.echo(
        _table(
            [
                "run",
                "seeds",
                "episodes",
                f"{metric}: episode 1",
                f"last {last}",
                "95% CI over seeds",
                "best episode",
            ],
            rows,
        )
    )
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _load_training_logs(directory: str) -> pd.DataFrame:
    from tscobs.train.logs import load_logs

    return load_logs(directory)


@cli.command("export")
@click.option(
    "--db",
    type=click.Path(dir_okay=False),
    help="The result store [default: $TSCOBS_DB, else ~/.cache/tscobs/results.sqlite].",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["csv", "parquet"]),
    default="csv",
    show_default=True,
    help="The table format (parquet needs pyarrow).",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=".",
    show_default=True,
    help="The folder for rollouts.EXT and searches.EXT.",
)
def export_command(db: str | None, fmt: str, out_dir: str) -> None:
    """Write the store's rollouts and searches as tables (CSV or Parquet)."""
    from tscobs.store import Store, default_path

    path = Path(db) if db else default_path()
    if not path.is_file():
        raise TscobsError(f"no result store at {str(path)!r}")
    if fmt == "parquet":
        import importlib.util

        if importlib.util.find_spec("pyarrow") is None:
            raise TscobsError("Parquet export needs pyarrow: pip install pyarrow")
    folder = Path(out_dir)
    if not folder.is_dir():
        raise TscobsError(f"folder {out_dir!r} does not exist")
    with Store(path) as store:
        tables = store.tables()
    with Outputs() as out:
        for name, frame in tables.items():
            target = out.temp(folder / f"{name}.{fmt}")
            if fmt == "csv":
                frame.to_csv(target, index=False)
            else:
                frame.to_parquet(target, index=False)
    for name, frame in tables.items():
        click.echo(f"{folder / f'{name}.{fmt}'}: {len(frame)} rows")


# -- traffic: networks and baseline controllers -------------------------------------


def _traffic_map(spec: str, end_time: int | None) -> Any:
    """A RESCO map name, or a folder holding one .net.xml and its .rou.xml files."""
    from tscobs.envs.tsc.network import custom, maps, scenario

    path = Path(spec)
    if spec not in maps() and path.is_dir():
        nets = sorted(path.glob("*.net.xml"))
        routes = sorted(path.glob("*.rou.xml"))
        if len(nets) != 1 or not routes:
            raise TscobsError(
                f"folder {spec!r} must hold one .net.xml and at least one .rou.xml file"
            )
        return custom(nets[0], list(routes), end_time=end_time or 3600)
    return scenario(spec, end_time=end_time)


def _split_ids(text: str | None) -> list[str] | None:
    if text is None:
        return None
    ids = [part.strip() for part in text.split(",") if part.strip()]
    if not ids:
        raise TscobsError("--controlled needs at least one signal id")
    return ids


@cli.group("networks")
def networks_group() -> None:
    """The RESCO maps, and synthetic scenarios made with SUMO's tools."""


@networks_group.command("list")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def networks_list(as_json: bool) -> None:
    """List the RESCO maps: controlled signals, lanes, green phases and timing."""
    from tscobs.envs.tsc.env import TrafficSignalEnv
    from tscobs.envs.tsc.network import maps, scenario

    rows: list[dict[str, Any]] = []
    for name in maps():
        sc = scenario(name)
        env = TrafficSignalEnv(sc, tripinfo=False)
        try:
            rows.append(
                {
                    "map": name,
                    "signals": len(env.possible_agents),
                    "lanes": sum(
                        len(env.signals[a].lanes) for a in env.possible_agents
                    ),
                    "green_phases": [
                        env.signals[a].n_actions for a in env.possible_agents
                    ],
                    "step_length": sc.step_length,
                    "yellow_length": sc.yellow_length,
                    "start_time": sc.start_time,
                    "end_time": sc.end_time,
                    "decisions": sc.n_decisions,
                    "resco_lights": bool(sc.lights),
                }
            )
        finally:
            env.close()
    if as_json:
        _json({"maps": rows})
        return
    click.echo(
        _table(
            [
                "map",
                "signals",
                "lanes",
                "green phases",
                "step/yellow s",
                "time",
                "decisions",
            ],
            [
                [
                    r["map"],
                    str(r["signals"]) + ("" if r["resco_lights"] else " (all)"),
                    str(r["lanes"]),
                    ",".join(str(g) for g in r["green_phases"]),
                    f"{r['step_length']}/{r['yellow_length']}",
                    f"{r['start_time']}-{r['end_time']}",
                    str(r["decisions"]),
                ]
                for r in rows
            ],
        )
    )


@networks_group.command("generate")
@click.argument("layout", type=click.Choice(["single", "arterial", "grid"]))
@click.argument("out_dir", type=click.Path(file_okay=False))
@click.option(
    "--size",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Signals per row (arterial) or per side (grid).",
)
@click.option(
    "--lanes",
    type=click.IntRange(min=1),
    default=2,
    show_default=True,
    help="Lanes per direction.",
)
@click.option(
    "--length",
    type=click.FloatRange(min=1.0),
    default=200.0,
    show_default=True,
    help="Metres between junctions.",
)
@click.option(
    "--demand",
    type=click.FloatRange(min=0.0, min_open=True),
    default=600.0,
    show_default=True,
    help="Vehicles per hour.",
)
@click.option(
    "--end",
    type=click.IntRange(min=1),
    default=3600,
    show_default=True,
    help="Seconds of demand (the episode's length).",
)
@click.option(
    "--seed",
    type=int,
    default=0,
    show_default=True,
    help="Seed of netgenerate and randomTrips.",
)
@click.option("--name", help="File stem [default: the layout].")
def networks_generate(
    layout: str,
    out_dir: str,
    size: int,
    lanes: int,
    length: float,
    demand: float,
    end: int,
    seed: int,
    name: str | None,
) -> None:
    """Make a synthetic scenario (net + routes) with SUMO's netgenerate and randomTrips.

    Example: tscobs networks generate grid results/grid3 --size 3 --demand 900
    """
    from tscobs.envs.tsc.generate import generate

    made = generate(
        layout,
        out_dir,
        name=name,
        size=size,
        length=length,
        lanes=lanes,
        demand=demand,
        end=end,
        seed=seed,
    )
    click.echo(
        f"net:    {made.net}\nroutes: {made.routes}\n"
        f"run it: tscobs simulate {out_dir} --controller max-pressure"
    )


@cli.command("simulate")
@click.argument("map_name", metavar="MAP")
@click.option(
    "--controller",
    type=click.Choice(["fixed", "max-pressure", "greedy", "random"]),
    default="fixed",
    show_default=True,
    help="The baseline controller.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="SUMO's seed.")
@click.option("--controlled", help="Comma-separated signal ids [default: the map's].")
@click.option(
    "--end-time",
    type=click.IntRange(min=1),
    help="End the episode at this simulation second.",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def simulate_command(
    map_name: str,
    controller: str,
    seed: int,
    controlled: str | None,
    end_time: int | None,
    as_json: bool,
) -> None:
    """Run one episode under a baseline controller and print its metrics.

    MAP is a RESCO map (see `tscobs networks list`) or a folder with a .net.xml and
    .rou.xml (e.g. from `tscobs networks generate`).
    Example: tscobs simulate ingolstadt7 --controller max-pressure --seed 0
    """
    from tscobs.envs.tsc.controllers import simulate

    sc = _traffic_map(map_name, end_time)
    result = simulate(sc, controller, seed, controlled=_split_ids(controlled))
    if as_json:
        _json(
            {
                "command": "simulate",
                "map": sc.name,
                "controller": controller,
                "seed": seed,
                **result,
            }
        )
        return
    click.echo(f"{sc.name}, {controller} control, seed {seed}")
    labels = {
        "delay": "average delay (s)",
        "trip_time": "average trip time (s)",
        "waiting_time": "waiting time per vehicle (s)",
        "queue": "average queue (vehicles)",
        "trips": "trips",
        "unfinished": "unfinished trips",
        "return": "return (summed reward)",
    }
    counts = ("trips", "unfinished")
    for key, label in labels.items():
        if key in result:
            value = result[key]
            shown = f"{value:.0f}" if key in counts else f"{value:.2f}"
            click.echo(f"  {label:<30} {shown}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; bad input is one line on stderr and exit code 2."""
    from tscobs.interrupts import sigterm_as_interrupt

    try:
        # SIGTERM (kill, a scheduler, a container) stops a run as Ctrl-C does.
        with sigterm_as_interrupt():
            code = cli.main(
                args=list(argv) if argv is not None else None,
                prog_name="tscobs",
                standalone_mode=False,
            )
    except click.exceptions.UsageError as error:
        name = error.ctx.command_path if error.ctx is not None else "tscobs"
        click.echo(f"{name}: error: {error.format_message()}", err=True)
        return 2
    except click.exceptions.Abort:
        click.echo("tscobs: interrupted", err=True)
        return 130
    except TscobsError as error:
        click.echo(f"tscobs: error: {error}", err=True)
        return 2
    except KeyboardInterrupt:
        click.echo("tscobs: interrupted", err=True)
        return 130
    return code if isinstance(code, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
