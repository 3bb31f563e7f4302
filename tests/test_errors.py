"""One exception module; every raise uses the class that fits (issue 15, item 6)."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

import tscobs
from tscobs import Budget, ClimbRule, errors

PACKAGE = Path(tscobs.__file__).parent
BUILTINS = (ValueError, OSError, ImportError, RuntimeError, LookupError)


def _raises_of_the_base() -> list[str]:
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Raise) and node.exc is not None:
                called = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                if isinstance(called, ast.Name) and called.id == "TscobsError":
                    found.append(f"{path.relative_to(PACKAGE)}:{node.lineno}")
    return found


def test_nothing_raises_the_bare_base_class():
    assert _raises_of_the_base() == []


def test_every_exception_class_lives_in_the_errors_module():
    elsewhere = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "errors.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ClassDef) and node.name.endswith("Error"):
                elsewhere.append(f"{path.relative_to(PACKAGE)}:{node.name}")
    assert elsewhere == []


@pytest.mark.parametrize("name", [n for n in errors.__all__ if n[0].isupper()])
def test_each_class_is_also_the_builtin_a_caller_expects(name):
    cls = getattr(errors, name)
    assert inspect.isclass(cls) and issubclass(cls, Exception)
    if name == "TscobsError":
        return
    assert issubclass(cls, BUILTINS), f"{name} derives from no builtin error type"
    if name != "SumoWorkerError":  # internal: the env handles it
        assert issubclass(cls, errors.TscobsError)


def test_a_bad_budget_is_a_value_error_for_a_python_caller():
    problem = tscobs.make_problem("gridworld")
    with pytest.raises(ValueError, match="number of policies"):
        tscobs.evaluate(problem, "x", Budget(n_policies=0))
    with pytest.raises(ValueError, match="alpha"):
        tscobs.hill_climb(problem, "all", Budget(n_policies=50), ClimbRule(alpha=2.0))


def test_an_output_that_cannot_be_written_is_an_os_error(tmp_path):
    from tscobs.outputs import check_writable

    with pytest.raises(OSError, match="does not exist"):
        check_writable(tmp_path / "missing" / "out.csv")
