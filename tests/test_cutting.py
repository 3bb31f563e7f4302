"""Exact cutting of hopeless episodes (issue 16, item 2).

A problem whose rewards are never positive may stop a policy's episodes once their
return is sure to end below a bound; the Evaluator sets the bound below every tail the
budget can look at, so the tail means and the tail tests are the same as uncut runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

import tscobs
from tscobs import seeding
from tscobs.engine.budget import Budget
from tscobs.engine.evaluation import compare, evaluate
from tscobs.engine.evaluator import Evaluator
from tscobs.engine.search import hill_climb
from tscobs.engine.settings import Runtime, TailTest
from tscobs.errors import SettingsError
from tscobs.features import FeatureSpace, Mask
from tscobs.problems.base import Rollouts
from tscobs.store import Store

STEPS = 40


class DrainProblem:
    """Each step costs a policy a rate of its own: rewards <= 0, like traffic's.

    Policy k's rate under a mask mixes a part shared by every mask (common random
    numbers) with the mask's own; masks with ``a`` drain slower. It counts the steps
    it simulates, to show what cutting saves.
    """

    rewards_at_most_zero = True
    name = "drain"

    def __init__(self) -> None:
        self.space = FeatureSpace(["a", "b", "c"])
        self.steps = 0

    def config(self) -> dict[str, Any]:
        return {"steps": STEPS}

    def _rate(self, mask: Mask, k: int, r: int, seed: int) -> float:
        shared = seeding.rng(seed, 1, k).standard_normal()
        own = seeding.rng(seed, 2, int(mask.bitstring, 2), k, r).standard_normal()
        skill = 0.4 if "a" in mask.groups else 0.0
        return float(np.exp(1.5 * shared + 0.4 * own - skill))

    def rollout(
        self,
        mask: Mask,
        policies: Sequence[int],
        rollouts: Sequence[int],
        seed: int,
        *,
        cut_below: float | None = None,
    ) -> Rollouts:
        returns = np.zeros((len(policies), len(rollouts)))
        cut = np.zeros_like(returns)
        floor = None if cut_below is None else cut_below * len(rollouts)
        for i, k in enumerate(policies):
            done = 0.0
            for j, r in enumerate(rollouts):
                rate = self._rate(mask, int(k), int(r), seed)
                noise = seeding.rng(seed, 3, int(k), int(r))
                total = 0.0
                for _ in range(STEPS):
                    self.steps += 1
                    total -= rate * (1.0 + 0.2 * noise.random())
                    if floor is not None and done + total < floor:
                        cut[i, :] = 1.0
                        break
                returns[i, j] = total
                if cut[i, j]:
                    break
                done += total
        metrics = {"cut": cut} if floor is not None else {}
        return Rollouts(returns=returns, metrics=metrics)


BUDGET = Budget(n_policies=200, n_rollouts=2, seed=4, tail=0.15, batch_size=20)


def _evaluations(cut: bool, masks=("a+b", "b", "a")) -> tuple[dict, int]:
    problem = DrainProblem()
    with Evaluator(problem, BUDGET, Runtime(cut=cut)) as ev:
        done = ev.evaluate_many(list(masks))
    return {str(m): e for m, e in done.items()}, problem.steps


def test_cut_evaluations_have_the_uncut_tails_and_cost_less():
    cut, cut_steps = _evaluations(True)
    whole, whole_steps = _evaluations(False)
    assert sum(e.n_cut for e in cut.values()) > 150  # of 3 x 200 policies
    assert all(e.n_cut == 0 for e in whole.values())
    assert cut_steps < 0.8 * whole_steps
    for name in whole:
        assert cut[name].tail_mean == whole[name].tail_mean
        np.testing.assert_array_equal(cut[name].right_tail, whole[name].right_tail)
        assert cut[name].cut_outside_tail().size == 0
        # A cut policy's value is a bound: never below its true mean.
        flags, bound, true = cut[name].cut, cut[name].policy_means, whole[name]
        assert (bound[flags] >= true.policy_means[flags]).all()
        assert (bound[~flags] == true.policy_means[~flags]).all()
        assert cut[name].summary()["mean"] is None
    for test in ("paired", "welch", "mannwhitney"):
        a = tscobs.stats.compare_tails(
            cut["a+b"].policy_means, cut["b"].policy_means, 0.15, test=test
        )
        b = tscobs.stats.compare_tails(
            whole["a+b"].policy_means, whole["b"].policy_means, 0.15, test=test
        )
        assert a.p_value == b.p_value and a.statistic == b.statistic


def test_every_look_of_a_race_is_exact_and_the_climb_decides_the_same():
    # The sequential design looks at 100, 150, ... policies: every look's tail must
    # be that of whole episodes, so every decision and p-value is the same.
    budget = Budget(n_policies=300, n_rollouts=1, seed=2, tail=0.15, batch_size=25)
    cut_problem, whole_problem = DrainProblem(), DrainProblem()
    cut = hill_climb(cut_problem, "none", budget, runtime=Runtime(cut=True))
    whole = hill_climb(whole_problem, "none", budget, runtime=Runtime(cut=False))
    assert cut.path == whole.path
    assert [c.best for c in cut.climbs] == [c.best for c in whole.climbs]
    assert str(cut.best) != "none"  # the climb moved: the race had something to see
    assert cut_problem.steps < whole_problem.steps


@pytest.mark.slow
def test_the_same_seed_cuts_the_same_episodes_on_any_runner():
    problem = DrainProblem()
    serial = evaluate(
        problem,
        "a+b",
        Budget(n_policies=120, n_rollouts=1, seed=1, batch_size=10),
        runtime=Runtime(cut=True),
    )
    pooled = evaluate(
        problem,
        "a+b",
        Budget(n_policies=120, n_rollouts=1, seed=1, batch_size=10),
        runtime=Runtime(cut=True, executor="process"),
    )
    again = evaluate(
        problem,
        "a+b",
        Budget(n_policies=120, n_rollouts=1, seed=1, batch_size=30),
        runtime=Runtime(cut=True),
    )
    np.testing.assert_array_equal(serial.returns, pooled.returns)
    np.testing.assert_array_equal(serial.cut, pooled.cut)
    assert serial.n_cut > 0
    # Another batch size cuts other episodes (the phases differ), the tail does not.
    assert again.tail_mean == serial.tail_mean


def test_a_store_keeps_cut_rows_marked_and_an_uncut_run_computes_them_again(tmp_path):
    path = tmp_path / "drain.sqlite"
    budget = Budget(n_policies=100, n_rollouts=1, seed=0)
    cutting, whole_runs = Runtime(cut=True, store=path), Runtime(cut=False, store=path)
    cut = evaluate(DrainProblem(), "b", budget, runtime=cutting)
    assert cut.n_cut > 0
    with Store(path) as db:
        rows = db.count()
    assert rows == 100
    problem = DrainProblem()
    whole = evaluate(problem, "b", budget, runtime=whole_runs)
    assert whole.n_cut == 0
    assert problem.steps == cut.n_cut * STEPS  # only the cut policies, whole
    fresh = evaluate(DrainProblem(), "b", budget, runtime=Runtime(cut=False))
    np.testing.assert_array_equal(whole.returns, fresh.returns)
    # Read back with cutting on, the whole rows serve as they are.
    replay = DrainProblem()
    again = evaluate(replay, "b", budget, runtime=cutting)
    assert replay.steps == 0 and again.n_cut == 0


def test_a_look_beyond_the_budget_recomputes_what_its_tail_reaches():
    problem = DrainProblem()
    with Evaluator(
        problem, Budget(n_policies=100, n_rollouts=1), Runtime(cut=True)
    ) as ev:
        small = ev.evaluate("b")
        assert small.n_cut > 0
        big = ev.evaluate("b", 400)  # a tail of 60: cut bounds may reach into it
        assert big.cut_outside_tail().size == 0
    whole = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=400, n_rollouts=1),
        runtime=Runtime(cut=False),
    )
    assert big.tail_mean == whole.tail_mean


def test_cutting_where_it_is_not_exact_is_refused():
    with pytest.raises(SettingsError, match="cannot be cut"):
        Evaluator(tscobs.make_problem("gridworld"), runtime=Runtime(cut=True))
    with pytest.raises(SettingsError, match="needs whole episodes"):
        compare(
            DrainProblem(),
            ["a", "b"],
            Budget(n_policies=50, n_rollouts=1),
            runtime=Runtime(cut=True),
            tail_test=TailTest(test="permutation"),
        )
    with Evaluator(DrainProblem(), Budget(n_policies=50, n_rollouts=1)) as ev:
        assert ev.cutting
        with pytest.raises(SettingsError, match="make it with cut=False"):
            compare(ev, ["a", "b"], tail_test=TailTest(test="paired-bootstrap"))
    # By default a test that needs whole episodes just gets them.
    result = compare(
        DrainProblem(),
        ["a", "b"],
        Budget(n_policies=50, n_rollouts=1),
        tail_test=TailTest(test="permutation"),
    )
    assert all(row.evaluation.n_cut == 0 for row in result.rows)


def test_the_capabilities_are_protocols_the_problems_satisfy(monkeypatch):
    from tscobs.envs.tsc import rewards
    from tscobs.problems import CuttableProblem, TrainableProblem, can_cut
    from tscobs.problems.traffic import TrafficProblem

    drain = DrainProblem()
    assert isinstance(drain, CuttableProblem) and can_cut(drain)
    assert not isinstance(drain, TrainableProblem)
    grid = tscobs.make_problem("gridworld")
    assert isinstance(grid, TrainableProblem) and not can_cut(grid)

    class Declined(DrainProblem):
        rewards_at_most_zero = False  # the capability, declared absent

    assert isinstance(Declined(), CuttableProblem) and not can_cut(Declined())
    # The traffic problem can be cut only under a reward that is never positive.
    served = rewards.Reward("served", lambda m: 1.0, frozenset())
    monkeypatch.setitem(rewards.REWARDS, "served", served)
    assert can_cut(TrafficProblem("ingolstadt7", reward="wait"))
    assert not can_cut(TrafficProblem("ingolstadt7", reward="served"))


CUT = ["--cut"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["evaluate", "gridworld", "-m", "x", "--cut"], "cannot be cut"),
        (
            ["compare", "ingolstadt7", "all", "phase", "--test", "permutation", *CUT],
            "needs whole episodes",
        ),
        (["validate", "gridworld", "--cut", "--no-train"], "cannot be cut"),
    ],
)
def test_cut_where_it_cannot_work_is_one_line_and_exit_2(capsys, args, message):
    from tscobs.cli import main

    assert main([*args, "--policies", "40", "--rollouts", "1", "-q"]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err


def test_an_evaluator_that_does_not_cut_recomputes_cut_rows_it_is_given():
    cut = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=100, n_rollouts=1, seed=0),
        runtime=Runtime(cut=True),
    )
    assert cut.n_cut > 0
    budget = Budget(n_policies=100, n_rollouts=1, seed=0)
    with Evaluator(
        DrainProblem(), budget, Runtime(cut=False), known={cut.mask: cut}
    ) as ev:
        whole = ev.evaluate("b")
    assert whole.n_cut == 0
    fresh = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=100, n_rollouts=1, seed=0),
        runtime=Runtime(cut=False),
    )
    np.testing.assert_array_equal(whole.returns, fresh.returns)


def test_rollouts_stored_whole_are_never_replaced_by_bounds(tmp_path):
    # A store holds one whole rollout per policy; a two-rollout run that cuts must
    # not overwrite them with bounds when it computes the second rollouts.
    path = tmp_path / "drain.sqlite"
    one = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=100, n_rollouts=1, seed=3),
        runtime=Runtime(cut=False, store=path),
    )
    two = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=100, n_rollouts=2, seed=3),
        runtime=Runtime(cut=True, store=path),
    )
    assert (
        two.tail_mean
        == evaluate(
            DrainProblem(), "b", Budget(n_policies=100, n_rollouts=2, seed=3)
        ).tail_mean
    )
    again = evaluate(
        DrainProblem(),
        "b",
        Budget(n_policies=100, n_rollouts=1, seed=3),
        runtime=Runtime(cut=False, store=path, executor="stored"),
    )
    np.testing.assert_array_equal(again.returns, one.returns)
    assert again.n_cut == 0


def test_a_validity_study_that_cuts_scores_tails_exactly_and_drops_the_means(tmp_path):
    # Cutting keeps every tail exact but not the means: a cutting study has the
    # same tail scores as a whole one, no mean scorer, and simulates fewer steps.
    from tscobs.validity import Family, StudySettings
    from tscobs.validity.study import run_study

    def study(cut):
        problem = DrainProblem()
        family = Family("drain", problem, 120, 1, 0.15)
        settings = StudySettings(
            problem.space.masks(),
            ["dqn"],
            tmp_path / "none-trained",
            seeds=[0],
            episodes=10,
            last=5,
            metric="return",
            families=[family],
            relevance_episodes=0,
            short=(),
            train=False,
            cut=cut,
        )
        result = run_study(problem, settings)
        return result.scores, problem.steps

    whole, whole_steps = study(False)
    cut, cut_steps = study(True)
    assert set(whole) - set(cut) == {"mean[drain]"}
    assert cut["tail[drain]"] == whole["tail[drain]"]
    assert cut_steps < whole_steps
