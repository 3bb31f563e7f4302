from typing import Any, ClassVar

import numpy as np
import pytest

import tscobs
from tscobs import Budget, seeding
from tscobs.errors import ProblemError, UnknownNameError
from tscobs.problems.policies import (
    MLP,
    POLICY_FAMILIES,
    Linear,
    Sign,
    make_policy,
    repeat,
)
from tscobs.problems.registry import make_problem, problem_options


@pytest.mark.parametrize("family", [Linear(), Sign(), MLP(hidden=5)])
def test_policy_k_is_the_same_in_any_batch(family):
    alone = family.sample(7, [3], 6, 4)
    batch = family.sample(7, [0, 1, 2, 3, 4], 6, 4)
    reordered = family.sample(7, [3, 0], 6, 4)
    for name in alone:
        np.testing.assert_array_equal(alone[name][0], batch[name][3])
        np.testing.assert_array_equal(alone[name][0], reordered[name][0])


@pytest.mark.parametrize("family", [Linear(), Sign(), MLP(hidden=5)])
def test_weights_are_uniform_in_minus_one_one(family):
    params = family.sample(0, range(200), 5, 4)
    for value in params.values():
        assert value.min() >= -1.0 and value.max() <= 1.0
        assert value.min() < -0.9 and value.max() > 0.9


def test_different_seeds_and_keys_give_different_policies():
    a = Linear().sample(0, [0], 3, 2)["W"]
    assert not np.array_equal(a, Linear().sample(1, [0], 3, 2)["W"])
    assert not np.array_equal(a, Linear().sample(0, [0], 3, 2, key=(1,))["W"])


def test_restrict_drops_rows_and_keeps_the_bias():
    # Common random numbers: the rows kept are exactly the full-space rows.
    family = Linear()
    full = family.sample(0, [0, 1], 4, 3)
    part = family.restrict(full, np.array([1, 3]))
    assert part["W"].shape == (2, 3, 3)
    np.testing.assert_array_equal(part["W"][:, 0], full["W"][:, 1])
    np.testing.assert_array_equal(part["W"][:, 1], full["W"][:, 3])
    np.testing.assert_array_equal(part["W"][:, 2], full["W"][:, 4])
    assert family.restrict(full, np.array([], dtype=int))["W"].shape == (2, 1, 3)


def test_linear_is_argmax_of_w_times_s1():
    params = {"W": np.array([[[1.0, -1.0, 0.0], [0.0, 0.0, 0.5]]])}  # d=1, 3 actions
    # scores for s: [s, -s, 0.5]
    obs = np.array([[2.0], [-2.0], [0.1]])
    assert Linear().act(repeat(params, 3), obs).tolist() == [0, 1, 2]


def test_sign_maps_sign_patterns_to_actions():
    # f1 = s0, f2 = s1 (no bias)
    w = np.array([[[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]])
    obs = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
    assert Sign().act(repeat({"W": w}, 4), obs).tolist() == [0, 1, 2, 3]


def test_sign_needs_four_actions():
    with pytest.raises(ProblemError, match="exactly 4 actions"):
        Sign().sample(0, [0], 2, 3)


def test_mlp_computes_two_layers():
    rng = np.random.default_rng(0)
    params = MLP(hidden=3).sample(0, [0, 1], 2, 4)
    obs = rng.normal(size=(2, 2))
    for i in range(2):
        w1, w2 = params["W1"][i], params["W2"][i]
        h = np.tanh(np.append(obs[i], 1.0) @ w1)
        expected = int(np.argmax(np.append(h, 1.0) @ w2))
        assert (
            MLP().act({"W1": w1[None], "W2": w2[None]}, obs[i : i + 1])[0] == expected
        )


def test_make_policy_errors():
    with pytest.raises(
        UnknownNameError, match="unknown policy family 'tree'; valid: linear, mlp, sign"
    ):
        make_policy("tree")
    with pytest.raises(ProblemError, match="hidden width"):
        make_policy("mlp", hidden=0)
    assert make_policy("mlp", hidden=4).options() == {"hidden": 4}


def test_env_seeds_depend_only_on_policy_and_rollout():
    grid = seeding.env_seeds(3, [0, 1, 2], [0, 1])
    assert grid.shape == (3, 2)
    assert seeding.env_seeds(3, [2], [1])[0, 0] == grid[2, 1]
    assert seeding.env_seed(3, 1, 0) == grid[1, 0]
    assert len(np.unique(grid)) == 6
    assert (grid >= 0).all() and (grid < 2**31).all()
    assert not np.array_equal(grid, seeding.env_seeds(4, [0, 1, 2], [0, 1]))


@pytest.mark.parametrize("name", ["gridworld", "paddle", "planted"])
def test_softmax_works_on_every_problem_and_batches_replay_single_episodes(name):
    from tscobs.problems.gym import GymProblem
    from tscobs.problems.options import GymOptions
    from tscobs.problems.registry import make_problem

    problem = make_problem(name, {"policy": "softmax", "temperature": "2"})
    assert problem.config()["policy_options"] == {"temperature": 2.0}
    batched = tscobs.evaluate(
        problem, "all", Budget(n_policies=12, n_rollouts=2, seed=3, batch_size=5)
    )
    again = tscobs.evaluate(
        problem, "all", Budget(n_policies=12, n_rollouts=2, seed=3, batch_size=12)
    )
    np.testing.assert_array_equal(batched.returns, again.returns)
    assert isinstance(problem, GymProblem)
    single = GymProblem(
        problem.env_fn,
        problem.groups,
        "softmax",
        GymOptions(policy_options={"temperature": 2.0}, max_steps=problem.max_steps),
    )
    alone = tscobs.evaluate(single, "all", Budget(n_policies=12, n_rollouts=2, seed=3))
    np.testing.assert_array_equal(batched.returns, alone.returns)
    other = tscobs.evaluate(problem, "all", Budget(n_policies=12, n_rollouts=2, seed=4))
    assert not np.array_equal(batched.returns, other.returns)


def test_softmax_on_a_gymnasium_env():
    import gymnasium as gym

    from tscobs.problems.options import GymOptions

    problem = tscobs.GymProblem(
        lambda: gym.make("CartPole-v1"),
        {"cart": [0, 1], "pole": [2, 3]},
        "softmax",
        GymOptions(policy_options={"temperature": 2.0}),
    )
    first = tscobs.evaluate(problem, "pole", Budget(n_policies=6, n_rollouts=2, seed=0))
    assert first.returns.min() >= 1
    np.testing.assert_array_equal(
        first.returns,
        tscobs.evaluate(
            problem, "pole", Budget(n_policies=6, n_rollouts=2, seed=0)
        ).returns,
    )


class _Constant(Linear):
    """A test family with an option of its own: always the same action."""

    name = "constant"
    OPTIONS: ClassVar[dict[str, Any]] = {"action": 0}

    def __init__(self, action: int = 0) -> None:
        super().__init__()
        self.action = int(action)

    def options(self) -> dict[str, Any]:
        return {"action": self.action}

    def act(self, params, obs, rng=None):
        return np.full(len(obs), self.action, dtype=np.int64)


@pytest.mark.parametrize("name", ["gridworld", "paddle", "planted"])
def test_a_new_family_is_one_class_and_its_options_are_every_problems(
    name, monkeypatch
):
    monkeypatch.setitem(POLICY_FAMILIES, "constant", _Constant)
    assert problem_options(name)["action"] == 0
    problem = make_problem(name, {"policy": "constant", "action": "1"})
    assert problem.config()["policy_options"] == {"action": 1}
    # The family ignores what it observes: every mask gives the same returns.
    seen = tscobs.evaluate(problem, "all", Budget(n_policies=4, n_rollouts=2)).returns
    blind = tscobs.evaluate(
        problem, problem.space.mask([]), Budget(n_policies=4, n_rollouts=2)
    ).returns
    np.testing.assert_array_equal(seen, blind)
    # Another family's option is accepted and changes nothing for this one.
    again = make_problem(name, {"policy": "constant", "action": "1", "hidden": "3"})
    assert again.config() == problem.config()


def _stacked_scores(weights, obs):
    """The reference: ``[s; 1] @ W`` as a stack of row products, then the bias."""
    x = np.asarray(obs, dtype=np.float64)
    return np.matmul(x[:, None, :], weights[:, :-1, :])[:, 0, :] + weights[:, -1, :]


@pytest.mark.parametrize(
    ("family", "n_actions"),
    [(Linear(), 3), (Sign(), 4), (MLP(hidden=16), 3), (MLP(hidden=5), 3)],
)
def test_actions_are_the_stacked_products_and_do_not_depend_on_the_batch(
    family, n_actions
):
    from tscobs.problems.policies import linear_scores

    rng = np.random.default_rng(4)
    n, d = 61, 5
    params = family.sample(2, range(n), d, n_actions)
    obs = (rng.normal(size=(n, d)) * [0.5, 2.0, 2.0, 3.0, 3.0]).astype(np.float32)
    key = family.input_key
    prepared = family.prepare(params)
    # The scores, bit for bit those of the row-wise stacked products, whether the
    # weights are one array or prepared (split into contiguous inputs and bias).
    np.testing.assert_array_equal(
        linear_scores(params, key, obs), _stacked_scores(params[key], obs)
    )
    np.testing.assert_array_equal(
        linear_scores(prepared, key, obs), _stacked_scores(params[key], obs)
    )
    assert prepared[key + ":inputs"].flags.c_contiguous
    if isinstance(family, MLP):
        hidden = np.tanh(_stacked_scores(params["W1"], obs))
        expected = np.argmax(_stacked_scores(params["W2"], hidden), axis=1)
        np.testing.assert_array_equal(family.act(params, obs), expected)
    actions = family.act(params, obs)
    np.testing.assert_array_equal(family.act(prepared, obs), actions)
    # Any batch: alone, in slices of other sizes, shuffled; either form.
    for form in (params, prepared):
        for size in (1, 2, 7, 33):
            for start in range(0, n, size):
                part = {k: v[start : start + size] for k, v in form.items()}
                np.testing.assert_array_equal(
                    family.act(part, obs[start : start + size]),
                    actions[start : start + size],
                )
        order = rng.permutation(n)
        shuffled = {k: v[order] for k, v in form.items()}
        np.testing.assert_array_equal(family.act(shuffled, obs[order]), actions[order])
