"""The command line calls the library in its new form (issue 43): no DeprecationWarning.

The engine's one-call functions (``hill_climb``, ``compare``, ``evaluate``,
``evaluate_many``, ``rank``, ``Evaluator``) still take the keywords of before issue 43
for one release, with a DeprecationWarning, and the old import paths still work the
same way. tscobs' own code must use neither: a call in the old form would work
unnoticed until the release that drops it, then fail. These tests run representative
commands in this process and fail on any DeprecationWarning raised from a line of
tscobs' own code (where each warning points: the old-form call itself), naming it.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

import tscobs
from tscobs.cli import main

PACKAGE = Path(tscobs.__file__).resolve().parent

COSTS = (
    "sensors:\n  gps: {cost: 5, provides: [x, y]}\n  clock: {cost: 1, provides: [t]}\n"
)


def deprecated_in_tscobs(capsys, *args: str) -> tuple[int, list[str]]:
    """Run ``tscobs ARGS``: its exit code and the DeprecationWarnings tscobs raised."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main(list(args))
    capsys.readouterr()
    found = [
        f"{Path(w.filename).resolve().relative_to(PACKAGE.parent)}:{w.lineno}: "
        f"{w.message}"
        for w in caught
        if issubclass(w.category, DeprecationWarning)
        and Path(w.filename).resolve().is_relative_to(PACKAGE)
    ]
    return code, found


TAIL = ["search", "gridworld", "--scorer", "tail", "--policies", "60"]
EVERY = ["--start", "every", "--design", "fixed", "--test", "welch"]
RANDOM_POLICIES = [
    # The paper's climb, sequential and paired; one climb from every mask, fixed.
    [*TAIL, "--rollouts", "2", "--no-store", "-q"],
    [*TAIL, "--rollouts", "1", *EVERY, "--correction", "none", "--no-store", "-q"],
    ["compare", "gridworld", "x+y", "x", "--policies", "40", "--no-store", "-q"],
    ["power", "gridworld", "x+y", "x", "--policies", "40", "--no-store", "-q"],
    ["evaluate", "gridworld", "--mask", "x+y", "--policies", "40", "--no-store", "-q"],
]


@pytest.mark.parametrize(
    "args", RANDOM_POLICIES, ids=["climb", "every", "compare", "power", "evaluate"]
)
def test_the_random_policy_commands_use_no_deprecated_form(capsys, args):
    code, found = deprecated_in_tscobs(capsys, *args)
    assert code == 0
    assert found == []


def test_the_cheapest_objective_uses_no_deprecated_form(capsys, tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text(COSTS)
    args = [*TAIL, "--rollouts", "2", "--objective", "cheapest", "--costs"]
    code, found = deprecated_in_tscobs(capsys, *args, str(costs), "--no-store", "-q")
    assert code == 0
    assert found == []


@pytest.mark.sumo
def test_literature_and_the_prior_use_no_deprecated_form(capsys):
    literature = ["literature", "ingolstadt7", "--policies", "4", "--tail", "0.5"]
    literature += ["--test", "welch", "-o", "end_time=57620", "--no-store", "-q"]
    prior = ["search", "ingolstadt7", "--scorer", "prior", "--algo", "dqn", "--json"]
    for args in (literature, prior):
        code, found = deprecated_in_tscobs(capsys, *args)
        assert code == 0, args
        assert found == [], args
