"""Independent learners on the traffic env: one network per intersection."""

import numpy as np
import pytest

import tscobs
from tscobs.envs.tsc.network import custom
from tscobs.errors import ProblemError
from tscobs.problems.traffic import TrafficProblem
from tscobs.train import Learner, TrainRun, make_settings, train, training_env

pytestmark = pytest.mark.sumo
pytest.importorskip("torch")


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["dqn", "ppo"])
def test_multi_agent_smoke_run_on_a_generated_grid(grid, algo):
    sc = custom(grid.net, grid.routes, end_time=200)
    problem = TrafficProblem(sc)
    settings = make_settings(
        algo,
        {"update_every": "16", "minibatch": "8"}
        if algo == "ppo"
        else {"batch_size": "8", "learning_starts": "8"},
    )
    log = train(problem, "phase+wait+queue", TrainRun(Learner(algo, settings), 2))
    assert list(log["episode"]) == [1, 2]
    assert (log["steps"] == (200 - sc.start_time) // sc.step_length).all()
    assert np.isfinite(log["loss"]).all()  # updates happened in both episodes
    for metric in ("delay", "waiting_time", "trips"):
        assert np.isfinite(log[metric]).all()
    assert (log["return"] <= 0).all()  # wait_norm is minus the (clipped) wait


def test_each_intersection_gets_its_own_network_size():
    problem = tscobs.make_problem("ingolstadt7", {"end_time": "57700"})
    env = training_env(problem, problem.space.mask("phase+wait+queue"))
    try:
        shapes = problem.shapes("phase+wait+queue")
        assert env.agents == list(shapes)
        assert env.n_inputs == [shapes[a][0] for a in env.agents]
        assert env.n_actions == [shapes[a][1] for a in env.agents]
        assert len(set(zip(env.n_inputs, env.n_actions, strict=True))) > 3
        assert env.env.reward_fn.name == "wait_norm"
    finally:
        env.close()
        problem.env.close()


def test_an_empty_mask_is_refused_on_traffic(grid):
    problem = TrafficProblem(custom(grid.net, grid.routes, end_time=100))
    with pytest.raises(ProblemError, match="needs at least one feature group"):
        training_env(problem, problem.space.mask("none"))
