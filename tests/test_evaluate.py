import functools
import pickle
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tscobs
from tscobs import Budget, Runtime, TailTest
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.errors import ProblemError, TscobsError
from tscobs.problems.gym import GymProblem, MaskObservation
from tscobs.problems.options import GymOptions


@pytest.fixture
def gridworld():
    return tscobs.make_problem("gridworld")


def test_the_module_and_the_function_have_different_names():
    # The module is tscobs.engine.evaluation; tscobs.evaluate is its function,
    # whichever is imported first (a fresh interpreter, so that nothing is loaded yet).
    code = (
        "import tscobs.engine.evaluation as ev; import tscobs; "
        "assert callable(ev.compare) and callable(ev.evaluate); "
        "assert tscobs.evaluate is ev.evaluate and tscobs.compare is ev.compare; "
        "print('ok')"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "ok"


def test_evaluation_shapes_and_tail(gridworld):
    ev = tscobs.evaluate(gridworld, "x+y", Budget(n_policies=40, n_rollouts=5, seed=0))
    assert ev.returns.shape == (40, 5)
    assert set(np.unique(ev.returns)) <= {-10.0, 10.0}
    np.testing.assert_array_equal(ev.policy_means, ev.returns.mean(axis=1))
    assert len(ev.right_tail) == 6  # ceil(0.15 * 40)
    np.testing.assert_array_equal(ev.right_tail, np.sort(ev.policy_means)[::-1][:6])
    assert ev.tail_mean == pytest.approx(ev.right_tail.mean())
    assert str(ev.mask) == "x+y"


def test_same_seed_identical_arrays_whatever_the_batch_size(gridworld):
    ref = tscobs.evaluate(gridworld, "all", Budget(97, 3, 5, batch_size=1000)).returns
    for batch_size in (1, 7, 50):
        again = tscobs.evaluate(
            gridworld, "all", Budget(97, 3, 5, batch_size=batch_size)
        )
        np.testing.assert_array_equal(again.returns, ref)
    other = tscobs.evaluate(gridworld, "all", Budget(97, 3, seed=6)).returns
    assert not np.array_equal(other, ref)


def test_policy_k_is_policy_k_in_any_budget(gridworld):
    small = tscobs.evaluate(gridworld, "x+y", Budget(30, 4, seed=2)).returns
    large = tscobs.evaluate(gridworld, "x+y", Budget(120, 4, seed=2)).returns
    np.testing.assert_array_equal(small, large[:30])


def test_plain_loop_is_the_same_whatever_the_batch_size():
    single = GymProblem(
        functools.partial(GridWorldEnv),
        GROUPS,
        "mlp",
        GymOptions(policy_options={"hidden": 4}),
    )
    ref = tscobs.evaluate(single, "all", Budget(23, 2, 3, batch_size=23)).returns
    np.testing.assert_array_equal(
        tscobs.evaluate(single, "all", Budget(23, 2, 3, batch_size=5)).returns, ref
    )


def test_mlp_common_random_numbers_share_first_layer_rows():
    problem = tscobs.make_problem("gridworld", {"policy": "mlp", "hidden": "6"})
    family = problem.policy
    assert family.options() == {"hidden": 6}
    full = family.sample(1, [2], problem.n_inputs, problem.n_actions)
    y_only = family.restrict(full, problem.observed("y"))
    both = family.restrict(full, problem.observed("y+t"))
    np.testing.assert_array_equal(y_only["W1"][0, 0], both["W1"][0, 0])  # y's row
    np.testing.assert_array_equal(y_only["W1"][0, -1], both["W1"][0, -1])  # bias
    np.testing.assert_array_equal(y_only["W2"], both["W2"])


def test_batched_and_single_env_give_the_same_returns():
    batched = tscobs.make_problem("gridworld")
    single = GymProblem(functools.partial(GridWorldEnv), GROUPS, policy="sign")
    for mask in ("x+y", "t", "none"):
        a = tscobs.evaluate(batched, mask, Budget(60, 3, seed=1)).returns
        b = tscobs.evaluate(single, mask, Budget(60, 3, seed=1)).returns
        np.testing.assert_array_equal(a, b)


def test_common_random_numbers_share_group_weights(gridworld):
    family = gridworld.policy
    full = family.sample(0, [4], gridworld.n_inputs, gridworld.n_actions)
    xy = family.restrict(full, gridworld.observed("x+y"))["W"][0]
    xyt = family.restrict(full, gridworld.observed("x+y+t"))["W"][0]
    np.testing.assert_array_equal(xy[:2], xyt[:2])  # rows of x and y
    np.testing.assert_array_equal(xy[-1], xyt[-1])  # bias


def test_gym_problem_on_a_gymnasium_env():
    problem = GymProblem(
        lambda: gym.make("CartPole-v1"),
        {"cart": [0, 1], "pole": [2, 3]},
        options=GymOptions(max_steps=200),
    )
    assert problem.space.groups == ("cart", "pole")
    np.testing.assert_array_equal(problem.observed("pole"), [2, 3])
    np.testing.assert_array_equal(problem.observed("none"), [])
    budget = Budget(n_policies=30, n_rollouts=2, seed=0)
    ev = tscobs.evaluate(problem, "pole", budget)
    blind = tscobs.evaluate(problem, "none", budget)
    assert ev.returns.min() >= 8 and ev.returns.max() <= 200
    # Watching the pole keeps it up longer than acting blind.
    assert ev.tail_mean > blind.tail_mean + 20


def test_ungrouped_indices_are_always_observed():
    problem = GymProblem(GridWorldEnv, {"x": [0], "y": [1]}, policy="sign")
    np.testing.assert_array_equal(problem.observed("none"), [2])
    np.testing.assert_array_equal(problem.observed("x"), [0, 2])


@pytest.mark.parametrize(
    ("env_fn", "groups", "match"),
    [
        (lambda: gym.make("FrozenLake-v1"), {"s": [0]}, "Box observation space"),
        (lambda: gym.make("Pendulum-v1"), {"s": [0]}, "Discrete action space"),
        (GridWorldEnv, {"x": [0], "y": [3]}, "index 3, outside the observation's 3"),
        (GridWorldEnv, {"x": [0, 1], "y": [1]}, "index 1 is in groups 'x' and 'y'"),
        (GridWorldEnv, {"x": [], "y": [1]}, "'x' has no observation index"),
    ],
)
def test_gym_problem_rejects_what_it_cannot_use(env_fn, groups, match):
    with pytest.raises(ProblemError, match=match):
        GymProblem(env_fn, groups, policy="linear")


def test_sign_family_on_a_two_action_env_is_refused():
    with pytest.raises(ProblemError, match="exactly 4 actions"):
        GymProblem(lambda: gym.make("CartPole-v1"), {"a": [0]}, policy="sign")


@pytest.mark.filterwarnings("ignore:.*different from the unwrapped")
def test_mask_observation_wrapper():
    env = MaskObservation(GridWorldEnv(), [0, 2])
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=3)
    full, _ = GridWorldEnv().reset(seed=3)
    np.testing.assert_array_equal(obs, full[[0, 2]])


def test_problem_pickles_and_gives_the_same_numbers(gridworld):
    clone = pickle.loads(pickle.dumps(gridworld))
    budget = Budget(20, 2, seed=0)
    a = tscobs.evaluate(gridworld, "x", budget).returns
    np.testing.assert_array_equal(a, tscobs.evaluate(clone, "x", budget).returns)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_policies": 0}, "number of policies"),
        ({"n_rollouts": -1}, "number of rollouts"),
        ({"tail": 0.0}, "tail must be in"),
        ({"tail": 1.2}, "tail must be in"),
        ({"n_policies": 10.0}, "number of policies must be a positive integer"),
        ({"seed": -1}, "seed must be a non-negative integer"),
    ],
)
def test_bad_budgets(gridworld, kwargs, match):
    args = {"n_policies": 10, "n_rollouts": 1, "seed": 0, **kwargs}
    with pytest.raises(TscobsError, match=match):
        tscobs.evaluate(gridworld, "x", Budget(**args))


def test_progress_reports_every_rollout(gridworld):
    seen = []
    tscobs.evaluate(
        gridworld,
        "x",
        Budget(250, 3, seed=0, batch_size=100),
        runtime=Runtime(progress=seen.append),
    )
    assert seen == [300, 300, 150]


def test_a_tail_too_small_for_the_test_says_so_before_work(gridworld):
    paired = "paired test needs at least 5 policies in each tail; 6 policies with "
    paired += "tail 0.15 give 1: use at least 34 policies or a tail of at least 0.84"
    six = Budget(n_policies=6, n_rollouts=1)
    with pytest.raises(TscobsError, match=paired):
        tscobs.compare(gridworld, ["x", "y"], six)
    with pytest.raises(TscobsError, match=paired):
        tscobs.hill_climb(gridworld, "all", six)
    with pytest.raises(TscobsError, match="at least 2 policies in each tail"):
        tscobs.compare(gridworld, ["x", "y"], six, tail_test=TailTest(test="welch"))
    # Other tests can work with a tail of one.
    tscobs.compare(gridworld, ["x", "y"], six, tail_test=TailTest(test="mannwhitney"))


def test_compare_needs_two_masks(gridworld):
    with pytest.raises(TscobsError, match="at least two masks"):
        tscobs.compare(gridworld, ["x"])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fig3_x_plus_y_beats_every_other_mask(gridworld, seed):
    # The paper's Fig. 3 at its budget: 1000 policies x 10 rollouts, tail 15%.
    result = tscobs.compare(
        gridworld, ["x+y", "x", "y", "none", "x+y+t"], Budget(1000, 10, seed)
    )
    assert result.reference == gridworld.space.mask("x+y")
    for row in result.rows[1:]:
        assert row.tail_mean < result.rows[0].tail_mean
        assert row.p_value is not None and row.p_value < 0.01, str(row.mask)
    frame = result.to_frame()
    assert list(frame["mask"]) == ["x+y", "x", "y", "none", "x+y+t"]
    assert frame["p_value"].iloc[0] is None or np.isnan(frame["p_value"].iloc[0])


def test_evaluate_many_gives_what_evaluate_gives_mask_by_mask(gridworld, tmp_path):
    from tscobs.engine.evaluation import evaluate_many

    db = tmp_path / "s.sqlite"
    both = evaluate_many(
        gridworld,
        {gridworld.space.mask("x"): 40, gridworld.space.mask("y"): 70},
        Budget(n_rollouts=3, seed=2, batch_size=25),
        runtime=Runtime(store=db),
    )
    for mask, n in (("x", 40), ("y", 70)):
        alone = tscobs.evaluate(gridworld, mask, Budget(n, 3, seed=2))
        np.testing.assert_array_equal(
            both[gridworld.space.mask(mask)].returns, alone.returns
        )
    # Extending one mask computes only its new policies, the rest is read.
    calls = []
    more = evaluate_many(
        gridworld,
        {gridworld.space.mask("x"): 60},
        Budget(n_rollouts=3, seed=2),
        runtime=Runtime(store=db, progress=calls.append),
    )
    assert calls == [40 * 3, 20 * 3]
    np.testing.assert_array_equal(
        more[gridworld.space.mask("x")].returns,
        tscobs.evaluate(gridworld, "x", Budget(60, 3, seed=2)).returns,
    )
