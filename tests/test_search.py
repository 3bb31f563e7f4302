import dataclasses

import pytest

import tscobs
from tscobs import Budget, ClimbRule
from tscobs.engine.climb import ClimbHooks
from tscobs.errors import TscobsError, UnknownNameError
from tscobs.problems.options import PlantedOptions
from tscobs.testing import planted_problem

BUDGET = Budget(n_policies=200, n_rollouts=2, seed=0, batch_size=200)


def test_climbs_to_the_best_significant_neighbour_and_stops(landscape):
    problem = landscape(
        ["a", "b", "c"],
        {"a+b+c": 0.0, "a+b": 2.0, "a": 1.0, "b": 1.0, "b+c": 0.5, "a+c": 0.5},
    )
    result = tscobs.hill_climb(problem, "all", BUDGET)
    assert str(result.best) == "a+b"
    assert [str(s.mask) for s in result.path] == ["a+b+c", "a+b"]
    assert result.path[0].p_value is None
    assert result.path[1].p_value < 1e-6
    assert [str(t.mask) for t in result.path[0].trials] == ["b+c", "a+c", "a+b"]
    # From a+b, a+b+c (visited) is not tried again; a and b are worse.
    assert [str(t.mask) for t in result.path[1].trials] == ["b", "a"]
    assert all(t.p_value > 0.5 for t in result.path[1].trials)
    assert result.n_evaluated == 6
    assert set(problem.policy_calls.values()) == {1}  # no policy rolled out twice


def test_first_strategy_takes_the_first_significant_neighbour(landscape):
    scores = {"a+b+c": 0.0, "b+c": 1.0, "a+c": 3.0, "a+b": 0.0}
    best = tscobs.hill_climb(landscape(["a", "b", "c"], scores), "all", BUDGET)
    first = tscobs.hill_climb(
        landscape(["a", "b", "c"], scores),
        "all",
        BUDGET,
        ClimbRule(strategy="first", design="fixed"),
    )
    assert str(best.path[1].mask) == "a+c"
    assert str(first.path[1].mask) == "b+c"
    assert len(first.path[0].trials) == 1


def test_an_insignificant_gain_is_not_a_move(landscape):
    # Independent noise per mask: a gain of 0.01 is lost in it.
    problem = landscape(
        ["a", "b"], {"a+b": 0.0, "a": 0.01, "b": 0.0, "none": 0.0}, rho=0.0
    )
    result = tscobs.hill_climb(problem, "all", BUDGET)
    assert str(result.best) == "a+b" and len(result.path) == 1
    # b's tail is higher by chance, but not significantly.
    assert result.path[0].trials[0].tail_mean > result.path[0].tail_mean
    assert result.path[0].trials[0].p_value > 0.05


def test_every_start_shares_evaluations(landscape):
    problem = landscape(["a", "b", "c"], {"a+b": 2.0, "a": 1.0, "b": 1.0})
    result = tscobs.hill_climb(problem, "every", BUDGET)
    assert len(result.climbs) == 8
    assert [str(c.start) for c in result.climbs] == [
        str(m) for m in problem.space.masks()
    ]
    assert result.n_evaluated == 8
    assert set(problem.policy_calls.values()) == {1}  # no policy rolled out twice
    assert str(result.best) == "a+b"
    assert sum(result.counts.values()) == 8
    assert result.counts[problem.space.mask("a+b")] == max(result.counts.values())
    assert 4 <= result.mean_evaluated <= 8


def test_list_of_starts(landscape):
    problem = landscape(["a", "b"], {"a": 1.0})
    result = tscobs.hill_climb(problem, ["a+b", "none", "b"], BUDGET)
    assert [str(c.start) for c in result.climbs] == ["a+b", "none", "b"]
    # From b the neighbours are a+b and none: b is a local optimum.
    assert [str(m) for m in result.bests] == ["a", "a", "b"]


def test_frames(landscape):
    problem = landscape(["a", "b"], {"a": 1.0})
    result = tscobs.hill_climb(problem, "every", BUDGET)
    frame = result.to_frame()
    assert set(frame["mask"]) == {"none", "a", "b", "a+b"}
    assert frame.loc[frame["mask"] == "a", "returned_by"].item() == 3
    assert frame.loc[frame["mask"] == "b", "returned_by"].item() == 1
    path = result.path_frame()
    assert list(path.columns[:4]) == ["climb", "start", "step", "mask"]


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"alpha": 0.0}, TscobsError, "alpha must be in"),
        ({"alpha": 1.0}, TscobsError, "alpha must be in"),
        ({"strategy": "random"}, UnknownNameError, "unknown strategy 'random'"),
        ({"design": "racing"}, UnknownNameError, "unknown design 'racing'"),
        ({"strategy": "first"}, TscobsError, "use --strategy best"),
        ({"test": "welch"}, TscobsError, "uses a paired test; --test welch"),
        ({"test": "z"}, UnknownNameError, "unknown test 'z'"),
        ({"n_policies": 0}, TscobsError, "number of policies"),
    ],
)
def test_bad_settings(landscape, kwargs, error, match):
    numbers = {k: v for k, v in kwargs.items() if k == "n_policies"}
    with pytest.raises(error, match=match):
        budget = dataclasses.replace(BUDGET, **numbers)
        rule = ClimbRule(**{k: v for k, v in kwargs.items() if k not in numbers})
        tscobs.hill_climb(landscape(["a"], {}), "all", budget, rule)


def test_unknown_start_group(landscape):
    with pytest.raises(TscobsError, match="unknown feature group 'z'"):
        tscobs.hill_climb(landscape(["a"], {}), "z", BUDGET)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("start", ["all", "none"])
def test_sanity_keeps_informative_groups_and_drops_noise(seed, start):
    # Planted problem: a and b decide the reward; noise1 and noise2 are pure noise.
    problem = planted_problem()
    result = tscobs.hill_climb(
        problem, start, Budget(n_policies=1000, n_rollouts=2, seed=seed)
    )
    assert str(result.best) == "a+b"


@pytest.mark.parametrize(
    "test", ["mannwhitney", pytest.param("permutation", marks=pytest.mark.slow)]
)
def test_sanity_with_other_tests(test):
    result = tscobs.hill_climb(
        planted_problem(),
        "all",
        Budget(n_policies=1000, n_rollouts=2, seed=11),
        ClimbRule(test=test, design="fixed"),
    )
    assert str(result.best) == "a+b"


@pytest.mark.slow
def test_sanity_through_the_plain_gymnasium_loop_with_mlp_policies():
    problem = planted_problem(PlantedOptions(policy="mlp"), batched=False)
    result = tscobs.hill_climb(
        problem, "all", Budget(n_policies=500, n_rollouts=2, seed=3)
    )
    assert str(result.best) == "a+b"


def test_search_is_deterministic():
    budget = Budget(n_policies=300, n_rollouts=1, seed=4)
    a = tscobs.hill_climb(planted_problem(), "every", budget)
    b = tscobs.hill_climb(planted_problem(), "every", budget)
    assert a.path_frame().equals(b.path_frame())
    assert a.to_frame().equals(b.to_frame())


def test_search_reports_its_plan_steps_and_masks_as_it_goes(landscape):
    problem = landscape(
        ["a", "b", "c"],
        {"a+b+c": 0.0, "a+b": 2.0, "a": 1.0, "b": 1.0, "b+c": 0.5, "a+c": 0.5},
    )
    events = []
    result = tscobs.hill_climb(
        problem,
        "all",
        BUDGET,
        hooks=ClimbHooks(
            on_plan=lambda c, s, n: events.append(("plan", s, n)),
            on_evaluate=lambda c, s, m: events.append(("evaluate", s, str(m))),
            on_step=lambda c, s, step, nxt: events.append(("step", s, str(nxt))),
        ),
    )
    assert events == [
        ("plan", 0, 4),
        ("evaluate", 0, "a+b+c"),
        ("evaluate", 0, "b+c"),
        ("evaluate", 0, "a+c"),
        ("evaluate", 0, "a+b"),
        ("step", 0, "a+b"),
        ("plan", 1, 2),
        ("evaluate", 1, "b"),
        ("evaluate", 1, "a"),
        ("step", 1, "None"),
    ]
    assert result.n_evaluated == 6


def test_a_sequential_design_needs_a_first_look_with_a_tail(landscape):
    from tscobs.stats.sequential import SequentialDesign

    with pytest.raises(TscobsError, match="the first look needs 34 policies"):
        tscobs.hill_climb(
            landscape(["a"], {}),
            "all",
            BUDGET,
            ClimbRule(sequential=SequentialDesign(10)),
        )
    with pytest.raises(TscobsError, match="batch of a sequential design must be"):
        SequentialDesign(0)


def test_sequential_and_fixed_designs_agree_on_a_clear_landscape(landscape):
    scores = {"a+b+c": 0.0, "a+b": 2.0, "a": 1.0, "b": 1.0, "b+c": 0.5, "a+c": 0.5}
    fixed = tscobs.hill_climb(
        landscape(["a", "b", "c"], scores, rho=0.5),
        "all",
        BUDGET,
        ClimbRule(design="fixed"),
    )
    raced = tscobs.hill_climb(
        landscape(["a", "b", "c"], scores, rho=0.5), "all", BUDGET
    )
    assert [s.mask for s in raced.path] == [s.mask for s in fixed.path]
    assert raced.episodes < fixed.episodes == fixed.episodes_fixed == 6 * 200 * 2
    stops = {t.stop for s in raced.path for t in s.trials}
    assert "efficacy" in stops and stops <= {"efficacy", "futility", "end"}
