"""The engine's typed settings (issue 43) and the old keyword form they replace.

Each one-call function takes its settings whole (Budget, Runtime, TailTest, ClimbRule,
ClimbHooks); the old form, a number or keyword per setting, still works for one
release: the same numbers, with a DeprecationWarning at the caller's line that names
the new form.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

import tscobs
from tscobs import Budget, ClimbRule, Evaluator, Runtime, TailTest, stats
from tscobs.engine import evaluator as evaluator_module
from tscobs.engine import search, settings
from tscobs.engine.evaluation import evaluate_many
from tscobs.engine.search import ClimbHooks
from tscobs.errors import SettingsError, TscobsError, UnknownNameError
from tscobs.stats.sequential import DESIGNS, SequentialDesign
from tscobs.store import Store
from tscobs.studies.literature import CATALOGUE, GROUPS, rank


@pytest.fixture
def gridworld():
    return tscobs.make_problem("gridworld")


@pytest.fixture
def new_form_only():
    """Any DeprecationWarning is an error: the new form must not use the old one."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        yield


def _old(match: str = "is deprecated: write"):
    return pytest.warns(DeprecationWarning, match=match)


def _paths(result):
    return _paths_of(result.climbs[0])


def _paths_of(climb):
    return [(str(s.mask), s.tail_mean, s.p_value, s.p_adjusted) for s in climb.path]


# -- the same numbers either way ------------------------------------------------------


def test_hill_climb_gives_the_same_search_in_both_forms(gridworld):
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        new = tscobs.hill_climb(
            gridworld,
            ["x", "all"],
            Budget(n_policies=120, n_rollouts=2, seed=3, tail=0.2, batch_size=30),
            ClimbRule(alpha=0.1, correction="bonferroni", design="fixed"),
        )
    with _old("budget=Budget\\(n_policies=..., n_rollouts=..., seed=...") as record:
        old = tscobs.hill_climb(
            gridworld,
            ["x", "all"],
            n_policies=120,
            n_rollouts=2,
            seed=3,
            tail=0.2,
            batch_size=30,
            alpha=0.1,
            correction="bonferroni",
            design="fixed",
        )
    assert len(record) == 1
    assert record[0].filename == __file__  # the user's line, not the library's
    assert "rule=ClimbRule(alpha=..., correction=..., design=...)" in str(
        record[0].message
    )
    assert new.settings == old.settings
    assert [_paths_of(c) for c in new.climbs] == [_paths_of(c) for c in old.climbs]
    assert list(new.evaluations) == list(old.evaluations)
    for mask, ev in new.evaluations.items():
        assert np.array_equal(ev.returns, old.evaluations[mask].returns)


def test_the_sequential_search_with_hooks_is_the_same_in_both_forms(gridworld):
    def hooks_into(calls):
        return {
            "on_evaluate": lambda c, s, m: calls.append(("evaluate", c, s, str(m))),
            "on_step": lambda c, i, step, to: calls.append(("step", c, i, str(to))),
            "on_plan": lambda c, s, n: calls.append(("plan", c, s, n)),
        }

    new_calls: list = []
    old_calls: list = []
    budget = Budget(n_policies=200, n_rollouts=2)
    new = tscobs.hill_climb(
        gridworld, "all", budget, hooks=ClimbHooks(**hooks_into(new_calls))
    )
    with _old("hooks=ClimbHooks\\(on_evaluate=..., on_step=..., on_plan=...\\)"):
        old = tscobs.hill_climb(
            gridworld, "all", n_policies=200, n_rollouts=2, **hooks_into(old_calls)
        )
    assert new.settings["design"] == "sequential"
    assert _paths(new) == _paths(old) and new.episodes == old.episodes
    assert new_calls == old_calls
    assert {c[0] for c in new_calls} == {"evaluate", "step", "plan"}


def test_compare_gives_the_same_table_in_both_forms(gridworld, new_form_only):
    masks = ["x+y", "x", "none"]
    new = tscobs.compare(
        gridworld,
        masks,
        Budget(n_policies=150, n_rollouts=2, seed=1, tail=0.2),
        tail_test=TailTest(test="welch", alternative="two-sided", confidence=0.9),
    )
    with _old("tail_test=TailTest\\(test=..., alternative=..., confidence=...\\)"):
        old = tscobs.compare(  # the old positional numbers
            gridworld,
            masks,
            150,
            2,
            1,
            0.2,
            test="welch",
            alternative="two-sided",
            confidence=0.9,
        )
    assert new.to_frame().equals(old.to_frame())
    assert (new.test, new.alternative) == (old.test, old.alternative)


def test_evaluate_and_evaluate_many_are_the_same_in_both_forms(gridworld):
    seen: list[int] = []
    new = tscobs.evaluate(
        gridworld,
        "x+y",
        Budget(n_policies=60, n_rollouts=2, seed=5, batch_size=7),
        runtime=Runtime(executor="serial", progress=seen.append),
    )
    with _old("runtime=Runtime\\(executor=...\\)"):
        old = tscobs.evaluate(
            gridworld, "x+y", 60, 2, 5, batch_size=7, executor="serial"
        )
    assert new.summary() == old.summary()
    assert np.array_equal(new.returns, old.returns) and sum(seen) == 120
    budgets = {gridworld.space.mask("x"): 30, gridworld.space.mask("y"): 50}
    many = evaluate_many(gridworld, budgets, Budget(n_rollouts=2, seed=5))
    with _old("budget=Budget\\(n_rollouts=..., seed=...\\)"):
        many_old = evaluate_many(gridworld, budgets, 2, 5)
    for mask in budgets:
        assert np.array_equal(many[mask].returns, many_old[mask].returns)
        assert many[mask].n_policies == budgets[mask]


def test_an_evaluator_takes_its_runtime_whole_or_as_the_old_keywords(
    gridworld, tmp_path
):
    budget = Budget(n_policies=40, n_rollouts=1)
    with Evaluator(gridworld, budget, Runtime(store=tmp_path / "new.sqlite")) as ev:
        new = ev.evaluate("x")
        assert ev.runtime.store == tmp_path / "new.sqlite"
    with _old("runtime=Runtime\\(store=...\\)"):
        ev = Evaluator(gridworld, budget, store=tmp_path / "old.sqlite")
    with ev:
        old = ev.evaluate("x")
    assert np.array_equal(new.returns, old.returns)
    with Store(tmp_path / "new.sqlite") as a, Store(tmp_path / "old.sqlite") as b:
        fp = ev.fingerprint
        assert np.array_equal(
            a.load(fp, new.mask.bitstring, 40, 1)[0],
            b.load(fp, new.mask.bitstring, 40, 1)[0],
        )


def test_a_search_records_the_same_in_its_store_in_both_forms(gridworld, tmp_path):
    rule = ClimbRule(design="fixed")
    budget = Budget(n_policies=80, n_rollouts=1)
    tscobs.hill_climb(gridworld, "all", budget, rule, Runtime(store=tmp_path / "n.db"))
    with _old():
        tscobs.hill_climb(
            gridworld,
            "all",
            n_policies=80,
            n_rollouts=1,
            design="fixed",
            store=tmp_path / "o.db",
        )
    with Store(tmp_path / "n.db") as a, Store(tmp_path / "o.db") as b:
        new, old = a.searches(), b.searches()
    assert len(new) == len(old) == 1
    assert new[0].fingerprint == old[0].fingerprint  # the store's key
    assert new[0].settings == old[0].settings
    assert new[0].result == old[0].result


def test_known_evaluations_go_to_the_evaluator(gridworld):
    budget = Budget(n_policies=100, n_rollouts=1)
    full = tscobs.hill_climb(gridworld, "all", budget, ClimbRule(design="fixed"))
    known = full.evaluations
    with Evaluator(gridworld, budget, Runtime(executor="stored"), known=known) as ev:
        new = tscobs.hill_climb(ev, "all", rule=ClimbRule(design="fixed"))
    with _old("an Evaluator\\(problem, budget, runtime, known=...\\)"):
        old = tscobs.hill_climb(
            gridworld,
            "all",
            n_policies=100,
            n_rollouts=1,
            design="fixed",
            executor="stored",
            known=known,
        )
    assert _paths(new) == _paths(old) == _paths(full)


def test_rank_gives_the_same_ranking_in_both_forms(landscape, new_form_only):
    scores = {"phase+wait+queue": 2.0, "occupancy": 1.0}
    new = rank(
        landscape(list(GROUPS), scores),
        CATALOGUE,
        Budget(n_policies=60, n_rollouts=1, batch_size=10),
        tail_test=TailTest(test="welch", confidence=0.9),
    )
    with _old("budget=Budget\\(n_policies=...\\)"):
        old = rank(
            landscape(list(GROUPS), scores), CATALOGUE, 60, test="welch", confidence=0.9
        )
    assert new.to_frame().equals(old.to_frame())
    with pytest.raises(SettingsError, match="leave the alternative greater"):
        rank(landscape(list(GROUPS), scores), tail_test=TailTest(alternative="less"))


# -- refusals -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("make", "error", "message"),
    [
        (lambda: ClimbRule(alpha=1.0), SettingsError, r"alpha must be in \(0, 1\)"),
        (lambda: ClimbRule(test="t"), UnknownNameError, "test"),
        (lambda: ClimbRule(correction="sidak"), UnknownNameError, "correction"),
        (lambda: ClimbRule(strategy="worst"), UnknownNameError, "strategy"),
        (lambda: ClimbRule(design="adaptive"), UnknownNameError, "design"),
        (lambda: TailTest(test="t"), UnknownNameError, "test"),
        (lambda: TailTest(alternative="bigger"), UnknownNameError, "alternative"),
        (lambda: TailTest(confidence=1.0), TscobsError, r"confidence must be in"),
    ],
)
def test_bad_settings_are_refused_when_made(make, error, message):
    with pytest.raises(error, match=message):
        make()


def test_a_sequential_rule_is_checked_against_the_budget():
    rule = ClimbRule(sequential=SequentialDesign(batch=10))
    with pytest.raises(TscobsError, match="first look"):
        rule.race(Budget(n_policies=200))
    assert ClimbRule(design="fixed").race(Budget()) is None
    with pytest.raises(TscobsError, match="uses a paired test"):
        ClimbRule(test="welch").race(Budget())


def test_an_old_call_that_python_would_refuse_is_refused_as_python_would(gridworld):
    with pytest.raises(TypeError, match="unexpected keyword argument 'npolicies'"):
        tscobs.hill_climb(gridworld, "all", npolicies=10)
    with pytest.raises(TypeError, match="multiple values for argument 'n_policies'"):
        tscobs.evaluate(gridworld, "x", 10, n_policies=10)
    with pytest.raises(TypeError, match="at most 6 positional arguments"):
        tscobs.evaluate(gridworld, "x", 10, 1, 0, 0.2, 5)
    with pytest.raises(TypeError, match="a Budget or the old numbers"):
        tscobs.evaluate(gridworld, "x", Budget(), 1)
    # evaluate_many's policies were always the mapping's, never a keyword
    with pytest.raises(TypeError, match="unexpected keyword argument 'n_policies'"):
        evaluate_many(gridworld, {gridworld.space.mask("x"): 10}, n_policies=10)


def test_a_setting_given_in_both_forms_is_refused(gridworld):
    with pytest.raises(TypeError, match="give budget= or its old keywords"):
        tscobs.hill_climb(gridworld, "all", Budget(n_policies=10), n_rollouts=1)
    with pytest.raises(TypeError, match="give rule= or its old keywords"):
        tscobs.hill_climb(gridworld, "all", rule=ClimbRule(), alpha=0.1)


def test_an_evaluator_keeps_its_budget_and_runtime(gridworld):
    with Evaluator(gridworld, Budget(n_policies=20, n_rollouts=1)) as ev:
        with pytest.raises(SettingsError, match="a budget belongs to the Evaluator"):
            tscobs.evaluate(ev, "x", Budget(n_policies=10))
        with pytest.raises(SettingsError, match="store belong to the Evaluator"):
            tscobs.compare(ev, ["x", "y"], runtime=Runtime(store="elsewhere.sqlite"))
        with (
            _old(),
            pytest.raises(SettingsError, match="n_policies belong to the Evaluator"),
        ):
            tscobs.compare(ev, ["x", "y"], 10)


# -- what the settings are ------------------------------------------------------------


def test_the_defaults_are_the_librarys():
    assert TailTest() == TailTest(stats.DEFAULT_TEST, "greater", 0.95)
    rule = ClimbRule()
    assert rule.test == stats.DEFAULT_TEST and rule.correction == stats.CORRECTIONS[0]
    assert rule.design == DESIGNS[0] and rule.strategy == settings.STRATEGIES[0]
    assert search.STRATEGIES is settings.STRATEGIES
    assert search.check_design is settings.check_design
    assert evaluator_module.Progress is settings.Progress
    assert Runtime().given() == []
    assert Runtime(store="a.sqlite", cut=False).given() == ["store", "cut"]


def test_the_old_keywords_are_the_settings_fields():
    fields = {f for f in Budget.__dataclass_fields__}
    assert set(settings.BUDGET_KEYWORDS) == fields
    assert set(settings.RUNTIME_KEYWORDS) == set(Runtime.__dataclass_fields__)
    assert set(settings.TAIL_TEST_KEYWORDS) == set(TailTest.__dataclass_fields__)
    assert set(search.OldSearchKeywords.__annotations__) == (
        fields
        | set(Runtime.__dataclass_fields__)
        | set(ClimbRule.__dataclass_fields__)
        | set(ClimbHooks.__dataclass_fields__)
        | {"known"}
    )


def test_a_climb_with_no_untried_neighbour_stops_under_strategy_first(landscape):
    # One group: from a the climb moves to none, whose only neighbour is visited.
    problem = landscape(["a"], {"a": 0.0, "none": 3.0})
    rule = ClimbRule(design="fixed", strategy="first")
    result = tscobs.hill_climb(problem, "a", Budget(n_policies=100, n_rollouts=1), rule)
    assert [str(s.mask) for s in result.path] == ["a", "none"]
    assert result.path[-1].trials == ()


def test_the_settings_module_is_light():
    # The command line may build settings before it loads the engine.
    code = (
        "import sys; from tscobs.engine.settings import ClimbRule, Runtime, TailTest; "
        "Runtime(store='a.sqlite'); "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in "
        "{'numpy', 'scipy', 'pandas', 'gymnasium', 'torch'}))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "[]"
