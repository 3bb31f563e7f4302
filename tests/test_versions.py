"""Problem versions in the store's fingerprint: stale rollouts are not reused."""

import numpy as np
import pytest

import tscobs
from tscobs import Budget, Runtime
from tscobs.executors import NotStoredError
from tscobs.problems.registry import make_problem
from tscobs.store import Store, fingerprint, problem_fingerprint


def test_version_1_keeps_the_fingerprints_of_the_committed_stores():
    # runs/ingolstadt7_softmax50.sqlite was written before versions existed; its
    # experiment's fingerprint is still what the problem's config gives.
    problem = make_problem(
        "ingolstadt7",
        {
            "groups": "phase+approach+wait+queue+speed",
            "policy": "softmax",
            "temperature": "50",
        },
    )
    with Store("runs/ingolstadt7_softmax50.sqlite") as store:
        stored = set(store.tables()["rollouts"]["fingerprint"].unique())
    assert problem_fingerprint(problem, 0) in stored
    assert fingerprint(problem.config(), 0, 2) != fingerprint(problem.config(), 0)


def test_a_new_version_does_not_reuse_old_rollouts(tmp_path):
    db = tmp_path / "s.sqlite"
    old = make_problem("gridworld")
    budget, kept = Budget(n_policies=30, n_rollouts=2), Runtime(store=db)
    stored = Runtime(store=db, executor="stored")
    first = tscobs.evaluate(old, "x", budget, runtime=kept)
    new = make_problem("gridworld")
    new.version = 2
    with pytest.raises(NotStoredError):  # version 1's rollouts are not version 2's
        tscobs.evaluate(new, "x", budget, runtime=stored)
    tscobs.evaluate(old, "x", budget, runtime=stored)  # still there
    again = tscobs.evaluate(new, "x", budget, runtime=kept)
    np.testing.assert_array_equal(first.returns, again.returns)
    with Store(db) as store:
        rollouts = store.tables()["rollouts"]
    assert sorted(rollouts["version"].unique()) == [1, 2]
    assert (rollouts.groupby("version").size() == 60).all()
