"""The ``tscobs`` command: parse, call the library, print.

Bad input (an unknown problem, group or option, an empty mask where one is needed, a
tail outside (0, 1], a non-positive count) gives one line on stderr and exit code 2, and
nothing is written.

This package holds the click group :func:`cli` and :func:`main`; the commands are in
:mod:`~tscobs.cli.evaluate` (problems, evaluate, compare, power),
:mod:`~tscobs.cli.search` (search, literature), :mod:`~tscobs.cli.validate`,
:mod:`~tscobs.cli.train` (train, curves), :mod:`~tscobs.cli.robustness`,
:mod:`~tscobs.cli.export`,
:mod:`~tscobs.cli.traffic` (networks, simulate) and :mod:`~tscobs.cli.atlas`, with what
they share in :mod:`~tscobs.cli.common` and :mod:`~tscobs.cli.format`. The modules
import only click and light modules at the top; the library (NumPy, pandas, SciPy,
torch) is imported by the command that runs, so that ``tscobs --help`` is quick.
"""

from __future__ import annotations

from collections.abc import Sequence

import click

from tscobs.cli.atlas import atlas_group
from tscobs.cli.evaluate import (
    compare_command,
    evaluate_command,
    power_command,
    problems_command,
)
from tscobs.cli.export import export_command
from tscobs.cli.report import report_command
from tscobs.cli.robustness import robustness_command
from tscobs.cli.search import literature_command, search_command
from tscobs.cli.traffic import networks_group, simulate_command
from tscobs.cli.train import curves_command, train_command
from tscobs.cli.validate import validate_command
from tscobs.errors import TscobsError

__all__ = ["cli", "main"]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="tscobs")
def cli() -> None:
    """Choose which observations (sensors) an RL agent needs; measure the trust.

    Masks are scored by random-policy tails (search --scorer tail: the paper's
    method, no training), by the learner's own short training (--scorer train:
    successive halving), or by one mask-conditioned training (--scorer oneshot), and
    validate judges each against fully trained agents: on the traffic maps only the
    learner-aware ones predict them (docs/validity.md). `search PROBLEM` with no
    --scorer uses the one measured best for the problem (oneshot on traffic) and
    says how far to trust it. Masks are written x+y, as bits (110), none or all.
    """


for _command in (
    problems_command,
    evaluate_command,
    compare_command,
    power_command,
    search_command,
    literature_command,
    validate_command,
    train_command,
    curves_command,
    robustness_command,
    export_command,
    report_command,
    networks_group,
    simulate_command,
    atlas_group,
):
    cli.add_command(_command)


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
    except click.exceptions.NoArgsIsHelpError as error:
        # A command group given no command: its help, as `--help` shows it.
        click.echo(error.format_message(), err=True)
        return 2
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
