"""Any problem with a training_env trains: no special case in train/ (issue 15)."""

from __future__ import annotations

import numpy as np
import pytest

from tscobs.errors import ProblemError
from tscobs.features import FeatureSpace
from tscobs.problems.registry import make_problem
from tscobs.problems.training import Step, TrainingEnv
from tscobs.train import Learner, TrainRun, train, training_env


class Corridor(TrainingEnv):
    """Walk right to the end of a corridor: +1 there, -0.01 a step; 2 actions."""

    def __init__(self, see: bool, length: int = 5) -> None:
        self.see, self.length = see, length
        self.agents = ["walker"]
        self.n_inputs = [2]
        self.n_actions = [2]

    def _obs(self) -> list[np.ndarray]:
        x = self.position / self.length if self.see else 0.0
        return [np.array([x, 1.0], dtype=np.float32)]

    def reset(self, seed: int) -> list[np.ndarray]:
        self.position, self.t = 0, 0
        return self._obs()

    def step(self, actions: list[int]) -> Step:
        self.position = max(0, self.position + (1 if actions[0] == 1 else -1))
        self.t += 1
        at_end = self.position >= self.length
        done = at_end or self.t >= 20
        reward = 1.0 if at_end else -0.01
        return Step(self._obs(), [reward], done, at_end)


class CorridorProblem:
    """A problem that is not a Gymnasium one, with one group: the position."""

    name = "corridor"
    space = FeatureSpace(["position"])

    def config(self) -> dict[str, object]:
        return {"length": 5}

    def rollout(self, mask, policies, rollouts, seed):  # pragma: no cover - unused
        raise NotImplementedError

    def training_env(self, mask, reward=None):
        return Corridor(see="position" in mask.groups)


def test_a_problem_of_its_own_kind_is_trained_through_its_training_env():
    problem = CorridorProblem()
    log = train(problem, problem.space.all(), TrainRun(Learner("dqn"), 3, seed=0))
    assert list(log["episode"]) == [1, 2, 3]
    again = train(problem, problem.space.all(), TrainRun(Learner("dqn"), 3, seed=0))
    np.testing.assert_array_equal(log["return"], again["return"])


def test_the_planted_problem_trains():
    problem = make_problem("planted")
    log = train(problem, "a+b", TrainRun(Learner("ppo"), episodes=2, seed=0))
    assert list(log["episode"]) == [1, 2]


def test_a_problem_without_a_training_env_says_so(landscape):
    problem = landscape(["a", "b"], {"a": 1.0})
    with pytest.raises(ProblemError, match="no training_env"):
        training_env(problem, problem.space.all())


def test_a_gymnasium_problem_refuses_a_reward_of_its_own():
    problem = make_problem("gridworld")
    with pytest.raises(ProblemError, match="its env's own reward"):
        training_env(problem, problem.space.all(), reward="wait")


def test_tscobs_train_planted_from_the_command_line(tmp_path, capsys):
    from tscobs.cli import main

    run = tmp_path / "planted-run"
    args = ["train", "planted", "--mask", "a+b", "--algo", "dqn", "--episodes", "2"]
    assert main([*args, "--run-dir", str(run), "-q"]) == 0
    assert (run / "seed-0" / "log.csv").is_file()
