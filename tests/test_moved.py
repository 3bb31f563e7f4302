"""The old module paths (issue 43) still work for one release, and each use warns.

The engine moved to ``tscobs/engine/``, the statistics to ``tscobs/stats/``, the unit
of work to ``tscobs/executors/tasks.py``, and the policy families and the
standardization to ``tscobs/problems/``, a problem's kind to what a problem is
(``problems/base.py``); the old paths forward every name to the very
object of the new module, with a DeprecationWarning that names the new path at the
caller's line. Nothing in the project uses them (tests/test_architecture.py).
"""

import importlib
import pickle
import subprocess
import sys

import pytest

from tscobs.executors.tasks import Task
from tscobs.features import FeatureSpace

MOVED = {
    "tscobs.budget": "tscobs.engine.budget",
    "tscobs.evaluation": "tscobs.engine.evaluation",
    "tscobs.evaluator": "tscobs.engine.evaluator",
    "tscobs.search": "tscobs.engine.search",
    "tscobs.tasks": "tscobs.executors.tasks",
    "tscobs.policies": "tscobs.problems.policies",
    "tscobs.standardize": "tscobs.problems.standardize",
    "tscobs.intervals": "tscobs.stats.intervals",
    "tscobs.power": "tscobs.stats.power",
    "tscobs.sequential": "tscobs.stats.sequential",
    "tscobs.tails": "tscobs.stats.tails",
    "tscobs.problems.kind": "tscobs.problems.base",
}


@pytest.mark.parametrize(("old", "new"), sorted(MOVED.items()))
def test_each_old_path_warns_and_gives_the_same_objects(old, new):
    module, target = importlib.import_module(old), importlib.import_module(new)
    assert target.__all__
    for name in target.__all__:
        with pytest.warns(DeprecationWarning) as record:
            value = getattr(module, name)
        assert value is getattr(target, name)
        [warning] = record
        assert str(warning.message) == (
            f"{old} has moved to {new}: import {name} from {new} "
            f"({old} goes in the next release)"
        )
        assert warning.filename == __file__  # the caller's line, not the shim's


def test_a_from_import_of_an_old_path_warns_at_the_importing_line():
    import tscobs.engine.search

    moved = r"import hill_climb from tscobs\.engine\.search"
    with pytest.warns(DeprecationWarning, match=moved):
        from tscobs.search import hill_climb
    assert hill_climb is tscobs.engine.search.hill_climb


def test_an_old_path_refuses_a_name_its_new_module_lacks():
    module = importlib.import_module("tscobs.stats.power")
    assert not hasattr(module, "no_such_name")
    old = importlib.import_module("tscobs.power")
    with pytest.raises(AttributeError, match=r"'tscobs\.power' has no attribute"):
        old.no_such_name  # noqa: B018


def test_a_pickle_that_names_an_old_path_still_loads():
    task = Task(FeatureSpace(["x", "y"]).mask("x"), (0, 1), (0,), seed=7)
    # Protocols below 4 name a class in plain text (module, newline, name).
    old = pickle.dumps(task, protocol=2).replace(
        b"tscobs.executors.tasks", b"tscobs.tasks"
    )
    assert b"tscobs.tasks\n" in old
    with pytest.warns(DeprecationWarning, match=r"tscobs\.executors\.tasks"):
        loaded = pickle.loads(old)
    assert type(loaded) is Task and loaded == task


def test_an_old_path_warns_by_default_in_a_script():
    # Python shows a DeprecationWarning by default only when it is attributed to
    # __main__: so the warning must point at the user's line.
    code = "from tscobs.tails import tail_size\nprint(tail_size(10, 0.2))"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout == "2\n"
    assert "DeprecationWarning: tscobs.tails has moved to tscobs.stats.tails" in (
        done.stderr
    )
    assert '"<string>", line 1' in done.stderr or "<string>:1" in done.stderr
