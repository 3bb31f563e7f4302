"""The help path stays light: `tscobs --help` imports none of the heavy libraries.

Timed in benchmarks/cli_help.py; here only what gets imported is checked.
"""

import subprocess
import sys

import click

from tscobs import executors, stats
from tscobs.cli import cli, common
from tscobs.cli import train as train_cli
from tscobs.engine import search
from tscobs.stats import sequential
from tscobs.train import summary

HEAVY = ("pandas", "scipy", "numpy", "torch", "gymnasium")

# Every command's help text, built in a fresh interpreter, then the heavy modules that
# got imported.
HELP_ALL = f"""
import sys
import click
import tscobs.cli
from tscobs.cli import cli

def walk(group, ctx):
    for name in group.list_commands(ctx):
        command = group.get_command(ctx, name)
        sub = click.Context(command, info_name=name, parent=ctx)
        command.get_help(sub)
        if isinstance(command, click.Group):
            walk(command, sub)

root = click.Context(cli, info_name="tscobs")
cli.get_help(root)
walk(cli, root)
for args in (["--help"], ["search", "--help"], ["networks", "list", "--help"]):
    try:
        cli.main(args, prog_name="tscobs", standalone_mode=False)
    except SystemExit:
        pass
heavy = {set(HEAVY)!r}
print(sorted(m for m in sys.modules if m.split(".")[0] in heavy))
"""


def test_help_imports_no_heavy_library():
    done = subprocess.run(
        [sys.executable, "-c", HELP_ALL], capture_output=True, text=True, check=True
    )
    assert done.stdout.splitlines()[-1] == "[]"


def test_import_tscobs_imports_no_heavy_library_and_still_registers_the_ids():
    code = (
        "import sys, tscobs; "
        f"heavy = {set(HEAVY)!r}; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy)); "
        "import gymnasium as gym; "
        "print(gym.make('tscobs/GridWorld-v0').spec.id, tscobs.evaluate.__name__)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout.splitlines() == ["[]", "tscobs/GridWorld-v0 evaluate"]


def test_the_help_choices_are_the_librarys():
    assert common.EXECUTORS == executors.EXECUTORS
    assert common.TESTS == stats.TESTS
    assert common.DEFAULT_TEST == stats.DEFAULT_TEST
    assert common.CORRECTIONS == stats.CORRECTIONS
    assert common.STRATEGIES == search.STRATEGIES
    assert tuple(summary.METRICS) == train_cli.TRAIN_METRICS
    design = next(p for p in cli.commands["search"].params if p.name == "design")
    assert tuple(design.type.choices) == sequential.DESIGNS


def test_every_command_is_registered():
    ctx = click.Context(cli)
    assert cli.list_commands(ctx) == [
        "atlas",
        "compare",
        "curves",
        "evaluate",
        "export",
        "literature",
        "networks",
        "power",
        "problems",
        "report",
        "robustness",
        "search",
        "simulate",
        "train",
        "validate",
    ]
