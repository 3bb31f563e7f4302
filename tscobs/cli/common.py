"""What the commands share: options, the config file, problem setup, run and outputs.

The option decorators (:func:`budget_options`, :func:`alpha_option`,
``test_option``, ``costs_option``; ``config_option``, whose loader is
:mod:`tscobs.cli.config`'s), ``-o KEY=VALUE`` parsing, building a command's problem, its
executor and store (:func:`runtime`), the progress bar, and the checks and writes of
output files.

Only click and light modules are imported here: the choices that the options offer
are the library's, written out (tests/test_cli_imports.py checks that they match), so
that ``tscobs --help`` needs neither NumPy, pandas nor SciPy.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

import click

from tscobs.cli.config import config_option as config_option  # re-exported
from tscobs.errors import SettingsError
from tscobs.executors import EXECUTORS  # light: a new executor shows up here by itself
from tscobs.outputs import Outputs, check_writable

if TYPE_CHECKING:
    import pandas as pd

    from tscobs.cli.format import RolloutPlan
    from tscobs.engine.evaluation import Evaluation, Progress
    from tscobs.problems.base import Problem

F = TypeVar("F", bound=Callable[..., Any])


TESTS = ("paired", "paired-bootstrap", "welch", "mannwhitney", "permutation")
"""The tests' names (:data:`tscobs.stats.TESTS`)."""

DEFAULT_TEST = "paired"
"""The default test (:data:`tscobs.stats.DEFAULT_TEST`)."""

CORRECTIONS = ("holm", "bonferroni", "none")
"""The multiple-comparison corrections (:data:`tscobs.stats.CORRECTIONS`)."""

STRATEGIES = ("best", "first")
"""The search's move strategies (:data:`tscobs.engine.search.STRATEGIES`)."""


def not_nan(ctx: click.Context, param: click.Parameter, value: Any) -> Any:
    """Refuse NaN and infinity where a finite number is meant (every float option)."""
    for item in value if isinstance(value, tuple) else (value,):
        if isinstance(item, float) and not math.isfinite(item):
            raise click.BadParameter(
                f"{item} is not a finite number; give a number", ctx, param
            )
    return value


_BUDGET_OPTIONS = (
    click.option(
        "--policies",
        "n_policies",
        type=click.IntRange(min=1),
        help="Random policies per mask [default: the problem's, 1000 for gridworld].",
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
        callback=not_nan,
        help="Fraction of the best policies kept (the right tail), in (0, 1].",
    ),
)
"""What an evaluation spends: policies, rollouts, seed and tail."""


_PROBLEM_OPTIONS = (
    click.option(
        "--variant",
        metavar="NAME",
        help="The problem's variant, e.g. paddle --variant hard (= -o variant=NAME).",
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
)
"""The problem's variant, signals and options."""


_OUTPUT_OPTIONS = (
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
)
"""How the work is cut into tasks and what is printed."""


_RUNTIME_OPTIONS = (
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
        "interrupted run resumes [default: $TSCOBS_DB, else the study's own "
        "~/.cache/tscobs/PROBLEM.sqlite].",
    ),
    click.option(
        "--no-store", is_flag=True, help="Neither read nor write the result store."
    ),
    click.option(
        "--cut/--no-cut",
        default=None,
        help="Stop hopeless episodes early: exact for the tail mean and the "
        "paired, welch and mannwhitney tests [default: on where the problem's "
        "rewards are never positive (traffic) and the test allows it].",
    ),
)
"""Where rollouts run and where they are stored."""


def budget_options(func: F) -> F:
    """The options every evaluating command shares, in the order --help lists them."""
    decorators = (
        *_BUDGET_OPTIONS,
        *_PROBLEM_OPTIONS,
        *_OUTPUT_OPTIONS,
        *_RUNTIME_OPTIONS,
    )
    for decorator in reversed(decorators):
        func = decorator(func)
    return func


test_option = click.option(
    "--test",
    type=click.Choice(TESTS),
    default=DEFAULT_TEST,
    show_default=True,
    help="Test comparing two tails: paired (policies paired by index, calibrated), "
    "paired-bootstrap, welch (the paper's; liberal), mannwhitney, permutation "
    "(pooled); see docs/statistics.md.",
)


def alpha_option(help_text: str) -> Callable[[F], F]:
    """The ``--alpha`` option, with this help text."""
    return click.option(
        "--alpha",
        type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True),
        default=0.05,
        show_default=True,
        callback=not_nan,
        help=help_text,
    )


costs_option = click.option(
    "--costs",
    "costs_path",
    type=click.Path(dir_okay=False),
    help="Sensor costs (YAML: sensors with cost and provides, free groups) "
    "[default: loop 1, radar 3, camera 4 per approach; see tscobs/studies/costs.py].",
)


def parse_options(options: Sequence[str], flag: str = "-o") -> dict[str, str]:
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


def gather_problem_options(
    options: Sequence[str], variant: str | None, controlled: str | None
) -> dict[str, str]:
    """The problem options of a command: its --config file's, then -o, then flags."""
    ctx = click.get_current_context(silent=True)
    from_config = ctx.meta.get("config_options", ()) if ctx is not None else ()
    parsed = parse_options((*from_config, *options))
    if variant is not None:
        parsed["variant"] = variant
    if controlled is not None:
        parsed["controlled"] = controlled
    return parsed


def setup_problem(
    name: str,
    options: Sequence[str],
    n_policies: int | None,
    n_rollouts: int | None,
    variant: str | None = None,
    controlled: str | None = None,
) -> tuple[Problem, int, int]:
    """The named problem with the command's options, and its budget's numbers."""
    from tscobs.problems.registry import make_problem, spec

    if not name:
        raise SettingsError("give a PROBLEM (or a --config file that names one)")
    problem = make_problem(name, gather_problem_options(options, variant, controlled))
    files = getattr(problem, "input_files", None)
    ctx = click.get_current_context(silent=True)
    if files is not None and ctx is not None:
        # Inputs of the command, as its --config is (refuse_to_overwrite).
        ctx.meta["problem_files"] = tuple(files())
    defaults = spec(name)
    return (
        problem,
        n_policies if n_policies is not None else defaults.n_policies,
        n_rollouts if n_rollouts is not None else defaults.n_rollouts,
    )


@contextmanager
def runtime(run: dict[str, Any], study: str | None = None) -> Iterator[tuple[Any, Any]]:
    """The executor and the store that the run options ask for, closed afterwards.

    ``study`` (the problem's name) picks the default store when ``--db`` is not given
    (:func:`tscobs.store.default_path`).
    """
    from tscobs.executors import make_executor
    from tscobs.store import Store, default_path

    if run.get("address") and run.get("executor") != "ray":
        raise SettingsError("--address needs --executor ray")
    # The executor first: a cluster that cannot be reached leaves no store behind.
    runner = make_executor(
        run.get("executor", "process"),
        workers=run.get("workers"),
        address=run.get("address"),
    )
    try:
        # Replaying (--executor stored) reads only: a missing store is an error, not
        # a new file, and the file is left as it is (its journal mode too).
        db = (
            None
            if run.get("no_store")
            else Store(
                run.get("db") or default_path(study),
                readonly=run.get("executor") == "stored",
            )
        )
    except BaseException:
        runner.close()
        raise
    try:
        yield runner, db
    finally:
        runner.close()
        if db is not None:
            db.close()


PLAIN_PROGRESS_SECONDS = 60.0
"""Where stderr is not a terminal (a log file, nohup), a progress line this often."""


@contextmanager
def plan_runtime(
    plan: RolloutPlan, n_masks: int, run: dict[str, Any], quiet: bool
) -> Iterator[tuple[Any, Any, Progress]]:
    """The executor, store and progress bar for ``plan``'s rollouts of ``n_masks``."""
    total = n_masks * plan.budget.n_policies * plan.budget.n_rollouts
    with (
        runtime(run, plan.problem.name) as (runner, db),
        progress_reporter(total, quiet) as progress,
    ):
        yield runner, db, progress


@contextmanager
def progress_reporter(
    total: int | None, quiet: bool, unit: str = "rollout"
) -> Iterator[Progress]:
    """Progress on stderr: a tqdm bar on a terminal, else a plain line now and then.

    Nothing with --quiet. Where stderr is not a terminal (a background run writing a
    log), a line with the count, the share of the total and the time left is
    written every :data:`PLAIN_PROGRESS_SECONDS`.
    """
    from tqdm import tqdm

    plain = not quiet and not sys.stderr.isatty()
    bar = tqdm(
        total=total,
        unit=unit,
        disable=True if quiet or plain else None,
        file=sys.stderr,
        dynamic_ncols=True,
        leave=False,
    )
    started = last = time.monotonic()
    done = 0

    def line(now: float) -> None:
        elapsed = now - started
        text = f"tscobs: {done:,} {unit}s"
        if total:
            text += f" of {total:,} ({done / total:.0%})"
        text += f", {_duration(elapsed)}"
        if total and 0 < done < total:
            text += f", about {_duration(elapsed * (total - done) / done)} left"
        print(text, file=sys.stderr, flush=True)

    try:

        def advance(n: int) -> None:
            nonlocal done, last
            bar.update(n)
            done += n
            if plain:
                now = time.monotonic()
                if now - last >= PLAIN_PROGRESS_SECONDS:
                    last = now
                    line(now)

        advance.bar = bar  # type: ignore[attr-defined]
        yield advance
    finally:
        bar.close()


def _duration(seconds: float) -> str:
    """``42 s``, ``7 min`` or ``2.5 h``."""
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def check_output(path: str | None) -> None:
    """Refuse an output path that cannot be written (``None``: no output)."""
    if path is not None:
        check_writable(path)


def check_distinct(
    run: dict[str, Any] | None,
    study: str | None = None,
    inputs: dict[str, Any] | None = None,
    **outputs: str | None,
) -> None:
    """Refuse an output that names the result store or another output of the command.

    ``outputs`` maps each output flag (``csv``, ``paths_csv``, ``plot``) to its path.
    Written after the work, such an output would replace the store (or the other
    output) with itself. The command's other inputs (its --config, the problem's
    network files) count too (:func:`refuse_to_overwrite`).
    """
    db = None
    if run is not None and not run.get("no_store"):
        from tscobs.store import default_path

        db = str(run.get("db") or default_path(study))
    refuse_to_overwrite(
        {f"--{k.replace('_', '-')}": v for k, v in outputs.items() if v},
        {"the result store (--db)": db, **(inputs or {})},
    )


def write_csv(frame: pd.DataFrame, path: str) -> None:
    """Write a CSV whole or not at all."""
    with Outputs() as out:
        frame.to_csv(out.temp(path), index=False)


def write_tails(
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


def load_sensor_costs(path: str | None) -> Any:
    """The sensor costs of --costs FILE, else the defaults the groups declare."""
    from tscobs.studies.costs import default_costs, load_costs

    return load_costs(path) if path else default_costs()


def refuse_to_overwrite(
    outputs: dict[str, Any],
    inputs: dict[str, Any] | None = None,
    folders: dict[str, Any] | None = None,
) -> None:
    """:func:`tscobs.outputs.refuse_overwrite`, with more of the command's inputs.

    Its --config, and the problem's files (a traffic network and its demand), are
    inputs too.
    """
    from tscobs.outputs import refuse_overwrite

    ctx = click.get_current_context(silent=True)
    meta = ctx.meta if ctx is not None else {}
    net, *routes = meta.get("problem_files", ()) or (None,)
    files = {"the network": net} if net is not None else {}
    files.update(
        {
            f"the network's demand{f' ({i + 1})' if len(routes) > 1 else ''}": r
            for i, r in enumerate(routes)
        }
    )
    refuse_overwrite(
        outputs,
        {**(inputs or {}), "--config": meta.get("config_path"), **files},
        folders,
    )
