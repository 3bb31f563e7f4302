"""The Evaluator: one budget, one cache, each policy computed once (issue 15)."""

from __future__ import annotations

import numpy as np
import pytest

import tscobs
from tscobs.engine.budget import Budget
from tscobs.engine.evaluation import compare, evaluate
from tscobs.engine.evaluator import Evaluator
from tscobs.engine.search import hill_climb
from tscobs.engine.settings import ClimbRule, Runtime
from tscobs.errors import TscobsError
from tscobs.store import Store


@pytest.fixture
def gridworld():
    return tscobs.make_problem("gridworld")


def test_extending_a_mask_computes_only_the_new_policies(landscape):
    landscape = landscape(["a", "b", "c"], {"a+b": 1.0})
    mask = landscape.space.mask("a+b")
    with Evaluator(landscape, Budget(n_policies=300, n_rollouts=2, seed=3)) as ev:
        first = ev.evaluate(mask, 100)
        assert ev.held(mask) == 100
        more = ev.evaluate(mask, 250)
        again = ev.evaluate(mask, 120)  # already held: nothing new
        whole = ev.evaluate(mask)  # the budget's 300
    assert [first.n_policies, more.n_policies, again.n_policies] == [100, 250, 120]
    counts = [landscape.policy_calls[(mask, k)] for k in range(300)]
    assert counts == [1] * 300
    np.testing.assert_array_equal(more.returns[:100], first.returns)
    np.testing.assert_array_equal(again.returns, more.returns[:120])
    # The same numbers as one evaluation of 300 policies at once.
    fresh = evaluate(landscape, mask, Budget(n_policies=300, n_rollouts=2, seed=3))
    np.testing.assert_array_equal(whole.returns, fresh.returns)


def test_progress_counts_every_rollout_once(gridworld):
    done: list[int] = []
    budget = Budget(n_policies=60, n_rollouts=3, batch_size=25)
    with Evaluator(gridworld, budget, Runtime(progress=done.append)) as ev:
        ev.evaluate_many({"x": 20, "x+y": 60})
        ev.evaluate_many(["x", "x+y"])  # x from 20 to 60, x+y held
    assert sum(done) == 2 * 60 * 3


def test_a_store_serves_what_it_holds_and_the_rest_is_computed(gridworld, tmp_path):
    path = tmp_path / "s.sqlite"
    budget = Budget(n_policies=50, n_rollouts=2, seed=1)
    with Evaluator(gridworld, budget, Runtime(store=path)) as ev:
        part = ev.evaluate("x+y", 30)
    # Policies 0-29 are stored; 30-49 are new: the "stored" runner cannot make them.
    with (
        Evaluator(gridworld, budget, Runtime(store=path, executor="stored")) as ev,
        pytest.raises(TscobsError),
    ):
        ev.evaluate("x+y")
    with Evaluator(gridworld, budget, Runtime(store=path, executor="stored")) as ev:
        np.testing.assert_array_equal(ev.evaluate("x+y", 30).returns, part.returns)
    with Evaluator(gridworld, budget, Runtime(store=path)) as ev:
        whole = ev.evaluate("x+y")
    fresh = evaluate(gridworld, "x+y", Budget(n_policies=50, n_rollouts=2, seed=1))
    np.testing.assert_array_equal(whole.returns, fresh.returns)
    with Store(path) as db:
        assert db.count() == 50 * 2


def test_one_evaluator_serves_a_search_and_then_a_comparison(landscape):
    landscape = landscape(["a", "b", "c"], {"a+b": 1.0, "a": 0.5, "b": 0.5})
    budget = Budget(n_policies=200, n_rollouts=1, seed=0)
    by_arguments = hill_climb(landscape, "all", budget, ClimbRule(design="fixed"))
    calls_before = dict(landscape.calls)
    with Evaluator(landscape, budget) as ev:
        result = hill_climb(ev, "all", rule=ClimbRule(design="fixed"))
        assert result.best == by_arguments.best
        assert result.path == by_arguments.path
        calls_after_search = dict(landscape.calls)
        comparison = compare(ev, [result.best, landscape.space.all()])
    # The comparison's masks were evaluated by the search: nothing is rolled out again.
    assert landscape.calls == calls_after_search
    assert calls_after_search != calls_before
    assert comparison.rows[0].tail_mean == result.evaluations[result.best].tail_mean


def test_budget_numbers_belong_to_the_evaluator(gridworld):
    with Evaluator(gridworld, Budget(n_policies=20, n_rollouts=1)) as ev:
        with pytest.raises(TscobsError, match="a budget belongs to the Evaluator"):
            evaluate(ev, "x", Budget(n_policies=10))
        with pytest.raises(TscobsError, match="store belong to the Evaluator"):
            hill_climb(ev, "all", runtime=Runtime(store="elsewhere.sqlite"))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_policies": 0}, "number of policies must be a positive integer"),
        ({"n_rollouts": 2.5}, "number of rollouts must be a positive integer"),
        ({"tail": 1.5}, r"tail must be in \(0, 1\]"),
        ({"seed": -1}, "seed must be a non-negative integer"),
        ({"batch_size": 0}, "batch_size must be a positive integer"),
    ],
)
def test_a_budget_that_cannot_work_is_refused_when_made(kwargs, message):
    with pytest.raises(TscobsError, match=message):
        Budget(**kwargs)


def test_a_budget_too_small_for_its_test_says_so():
    with pytest.raises(TscobsError, match="tail"):
        Budget(n_policies=10, tail=0.15).check("paired")
    Budget(n_policies=100, tail=0.15).check("paired")


def test_evaluations_from_another_seed_are_refused(gridworld):
    other = evaluate(gridworld, "x", Budget(n_policies=10, n_rollouts=1, seed=1))
    with (
        Evaluator(gridworld, Budget(n_policies=10, n_rollouts=1, seed=0)) as ev,
        pytest.raises(TscobsError, match="cannot join"),
    ):
        ev.add(other)
