"""Standardized random policies: scale-free, deterministic, never mixed in a store."""

import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest

from tscobs import Budget, Runtime
from tscobs.engine.evaluation import evaluate
from tscobs.envs.gridworld import GROUPS, GridWorldEnv
from tscobs.errors import NotStoredError, ProblemError
from tscobs.fingerprint import problem_fingerprint
from tscobs.problems.gym import GymProblem
from tscobs.problems.options import GymOptions
from tscobs.problems.registry import make_problem
from tscobs.problems.standardize import (
    Standardizer,
    half_entropy_temperature,
    mean_entropy,
)


class Scaled(gym.ObservationWrapper):
    """The grid world with some observation entries multiplied by a factor."""

    def __init__(self, indices, factor):
        super().__init__(GridWorldEnv())
        self.indices = list(indices)
        self.factor = float(factor)
        low = self.env.observation_space.low.astype(np.float64)
        high = self.env.observation_space.high.astype(np.float64)
        low[self.indices] *= self.factor
        high[self.indices] *= self.factor
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float64)

    def observation(self, observation):
        x = np.asarray(observation, dtype=np.float64).copy()
        x[self.indices] *= self.factor
        return x


def _problem(factor=1.0, standardize=0, policy="linear"):
    return GymProblem(
        lambda: Scaled(GROUPS["x"], factor),
        GROUPS,
        policy,
        GymOptions(name="scaled", config={"factor": factor}, standardize=standardize),
    )


def test_a_group_a_thousand_times_wider_gives_the_same_standardized_returns():
    mask = _problem().space.mask("x+y+t")
    returns = {}
    for factor in (1.0, 1000.0):
        for standardize in (0, 4):
            problem = _problem(factor, standardize)
            returns[factor, standardize] = problem.rollout(
                mask, range(60), range(2), 0
            ).returns
    # Standardized: the scale of x is gone, bit for bit.
    np.testing.assert_array_equal(returns[1.0, 4], returns[1000.0, 4])
    # Raw: x, a thousand times wider, decides the actions alone.
    assert not np.array_equal(returns[1.0, 0], returns[1000.0, 0])


def test_standardized_pilot_inputs_have_mean_zero_and_unit_spread():
    problem = make_problem("gridworld", {"standardize": 6})
    pilot = problem.pilot_observations(6)[0]
    z = problem.standardizer.apply(0, pilot)
    np.testing.assert_allclose(z.mean(axis=0), 0.0, atol=1e-9)
    np.testing.assert_allclose(z.std(axis=0), 1.0, atol=0.05)  # clipping aside
    assert np.abs(z).max() <= 5.0


def test_a_constant_input_enters_as_zero_not_as_a_division_by_zero():
    s = Standardizer.from_observations([np.array([[1.0, 3.0], [3.0, 3.0]])], 1)
    np.testing.assert_array_equal(s.apply(0, np.array([2.0, 3.0])), [0.0, 0.0])
    np.testing.assert_array_equal(s.apply(0, np.array([3.0, 4.0])), [1.0, 1.0])


def test_balance_gives_every_group_the_same_input_variance():
    rng = np.random.default_rng(1)
    x = rng.normal(size=(5000, 5)) * [1, 10, 100, 1000, 3]
    groups = [{"wide": [0, 1, 2, 3], "narrow": [4]}]
    s = Standardizer.from_observations([x], 1, groups, balance=True)
    z = s.apply(0, x)
    wide, narrow = z[:, :4].var(axis=0).sum(), z[:, 4].var()
    assert wide == pytest.approx(narrow, rel=0.02)


@pytest.mark.slow
def test_the_same_seed_gives_the_same_pilot_in_any_process_and_executor(tmp_path):
    problem = make_problem("gridworld", {"standardize": 5})
    here = problem.standardizer.digest()
    code = (
        "from tscobs.problems.registry import make_problem;"
        "print(make_problem('gridworld', {'standardize': 5}).standardizer.digest())"
    )
    for hash_seed in ("0", "12345"):
        env = {
            **os.environ,
            "PYTHONHASHSEED": hash_seed,
            "TSCOBS_CACHE": str(tmp_path / hash_seed),  # made afresh there
        }
        out = subprocess.run(
            [sys.executable, "-c", code],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
        assert out.stdout.strip() == here
    serial = evaluate(
        problem,
        "x+y",
        Budget(n_policies=40, n_rollouts=2),
        runtime=Runtime(executor="serial", store=None),
    )
    fresh = make_problem("gridworld", {"standardize": 5})
    pooled = evaluate(
        fresh,
        "x+y",
        Budget(n_policies=40, n_rollouts=2, batch_size=10),
        runtime=Runtime(executor="process", store=None),
    )
    np.testing.assert_array_equal(serial.returns, pooled.returns)


def test_a_store_made_without_standardization_is_never_read_as_standardized(
    tmp_path,
):
    from tscobs.store import Store

    raw = make_problem("gridworld", {})
    std = make_problem("gridworld", {"standardize": 5})
    other_pilot = make_problem("gridworld", {"standardize": 6})
    balanced = make_problem("gridworld", {"standardize": 5, "balance": True})
    keys = {problem_fingerprint(p, 0) for p in (raw, std, other_pilot, balanced)}
    assert len(keys) == 4
    # and the raw problem's fingerprint is the one it always had
    assert "standardize" not in raw.config()
    store = Store(tmp_path / "s.sqlite")
    try:
        budget = Budget(n_policies=40, n_rollouts=1)
        stored = Runtime(executor="stored", store=store)
        evaluate(raw, "x+y", budget, runtime=Runtime(executor="serial", store=store))
        with pytest.raises(NotStoredError):
            evaluate(std, "x+y", budget, runtime=stored)
        again = evaluate(raw, "x+y", budget, runtime=stored)
        assert again.returns.shape == (40, 1)
    finally:
        store.close()


@pytest.mark.parametrize("bad", [-1, 1.5, "many"])
def test_a_bad_pilot_size_is_refused(bad):
    with pytest.raises(ProblemError, match=r"standardize.* must be"):
        make_problem("gridworld", {"standardize": bad})


def test_the_half_entropy_temperature_halves_the_entropy():
    rng = np.random.default_rng(0)
    scores = [rng.normal(size=(200, 4)) * 3.0, rng.normal(size=(100, 2))]
    t = half_entropy_temperature(scores)
    assert mean_entropy(scores, t) == pytest.approx(0.5, abs=1e-3)
    assert mean_entropy(scores, t / 2) < 0.5 < mean_entropy(scores, t * 2)


def test_cli_refuses_a_negative_pilot_in_one_line(capsys):
    from tscobs.cli import main

    code = main(["evaluate", "gridworld", "-o", "standardize=-2", "--mask", "x"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert "standardize must be" in err
