import numpy as np
import pytest

import tscobs
from tscobs import Budget, Runtime
from tscobs.envs.tsc.network import custom
from tscobs.problems.options import TrafficOptions
from tscobs.problems.traffic import TrafficProblem

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def ingolstadt7():
    problem = tscobs.make_problem("ingolstadt7", {"end_time": "57700"})
    yield problem
    problem.env.close()


def test_per_agent_shapes_for_heterogeneous_intersections(ingolstadt7):
    env = ingolstadt7.env
    full = ingolstadt7.shapes("all")
    part = ingolstadt7.shapes("phase+wait+queue")
    assert len(full) == 7
    for agent in env.possible_agents:
        lanes = len(env.signals[agent].lanes)
        assert full[agent] == (5 * lanes, env.signals[agent].n_actions)
        assert part[agent] == (3 * lanes, env.signals[agent].n_actions)
    assert len({shape for shape in full.values()}) > 3  # intersections differ
    params = ingolstadt7.policy_params("phase+wait+queue", 0, seed=0)
    for agent, (n_inputs, n_actions) in part.items():
        assert params[agent]["W"].shape == (n_inputs + 1, n_actions)


def test_common_random_numbers_across_masks(ingolstadt7):
    env = ingolstadt7.env
    agent = env.possible_agents[3]
    small = ingolstadt7.policy_params("wait+queue", 7, seed=3)[agent]["W"]
    large = ingolstadt7.policy_params("phase+wait+queue+speed", 7, seed=3)[agent]["W"]
    layout = env.layout(agent)
    rows_small = sorted(layout["wait"] + layout["queue"])
    rows_large = sorted(
        layout["phase"] + layout["wait"] + layout["queue"] + layout["speed"]
    )
    for pos, row in enumerate(rows_small):
        np.testing.assert_array_equal(small[pos], large[rows_large.index(row)])
    np.testing.assert_array_equal(small[-1], large[-1])  # bias
    other_agent = ingolstadt7.policy_params("wait+queue", 7, seed=3)
    assert not np.array_equal(other_agent[env.possible_agents[0]]["W"][:3], small[:3])


def test_returns_are_the_summed_wait_and_come_with_metrics(ingolstadt7):
    ev = tscobs.evaluate(
        ingolstadt7, "phase+wait+queue", Budget(n_policies=3, n_rollouts=1, seed=0)
    )
    assert ev.returns.shape == (3, 1) and (ev.returns < 0).all()
    assert set(ev.metrics) >= {"delay", "waiting_time", "trip_time", "queue", "trips"}
    assert np.isfinite(ev.metrics["delay"]).all()
    again = tscobs.evaluate(
        ingolstadt7,
        "phase+wait+queue",
        Budget(n_policies=3, n_rollouts=1, seed=0, batch_size=1),
    )
    np.testing.assert_array_equal(again.returns, ev.returns)


def test_softmax_policies_replay_exactly(ingolstadt7):
    problem = TrafficProblem(
        "ingolstadt7",
        TrafficOptions(
            policy="softmax", end_time=57700, policy_options={"temperature": 5.0}
        ),
    )
    try:
        a = tscobs.evaluate(
            problem, "all", Budget(n_policies=2, n_rollouts=1, seed=4)
        ).returns
        b = tscobs.evaluate(
            problem, "all", Budget(n_policies=2, n_rollouts=1, seed=4)
        ).returns
        np.testing.assert_array_equal(a, b)
        assert problem.config()["policy_options"] == {"temperature": 5.0}
    finally:
        problem.env.close()


@pytest.mark.slow
def test_end_to_end_search_on_a_generated_network(grid):
    sc = custom(grid.net, grid.routes, end_time=300)
    problem = TrafficProblem(sc, TrafficOptions(groups="phase+queue+speed"))
    try:
        result = tscobs.hill_climb(
            problem,
            "all",
            Budget(n_policies=12, n_rollouts=1, seed=0, tail=0.5),
            runtime=Runtime(store=None),
        )
        assert result.best in problem.space.masks()
        assert result.n_evaluated >= 4
        assert len(problem.env.possible_agents) == 4
    finally:
        problem.env.close()


@pytest.mark.slow
def test_traffic_problem_runs_in_worker_processes(grid):
    from tscobs.executors import Processes

    sc = custom(grid.net, grid.routes, end_time=200)
    problem = TrafficProblem(sc, TrafficOptions(groups="phase+queue"))
    serial = tscobs.evaluate(
        problem, "all", Budget(n_policies=4, n_rollouts=1, seed=1, batch_size=2)
    )
    problem.env.close()
    runner = Processes(workers=2)
    try:
        parallel = tscobs.evaluate(
            problem,
            "all",
            Budget(n_policies=4, n_rollouts=1, seed=1, batch_size=2),
            runtime=Runtime(executor=runner),
        )
    finally:
        runner.close()
    np.testing.assert_array_equal(serial.returns, parallel.returns)
    np.testing.assert_array_equal(serial.metrics["delay"], parallel.metrics["delay"])


@pytest.mark.slow
def test_cli_controlled_subset_of_ingolstadt21(capsys):
    import json

    from tscobs.cli import main

    two = "1863241632,2330725114"
    code = main(
        [
            "evaluate",
            "ingolstadt21",
            "-m",
            "phase+queue",
            "--controlled",
            two,
            "--policies",
            "2",
            "--rollouts",
            "1",
            "-o",
            "end_time=57630",
            "--no-store",
            "--json",
            "-q",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    assert data["mask"] == "phase+queue" and data["n_policies"] == 2
    problem = tscobs.make_problem(
        "ingolstadt21", {"controlled": two, "end_time": "57630"}
    )
    try:
        assert problem.agents() == two.split(",")
        ev = tscobs.evaluate(
            problem, "phase+queue", Budget(n_policies=2, n_rollouts=1, seed=0)
        )
        assert data["tail_mean"] == pytest.approx(ev.tail_mean)
    finally:
        problem.env.close()
    code = main(
        [
            "evaluate",
            "ingolstadt21",
            "-m",
            "phase",
            "--controlled",
            "nowhere",
            "--policies",
            "2",
            "--rollouts",
            "1",
            "--no-store",
            "-q",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "unknown signal 'nowhere' on ingolstadt21" in err


@pytest.mark.slow
def test_cut_traffic_episodes_leave_tails_and_tests_unchanged():
    # Traffic rewards are minus waiting time: a running return bounds the final one,
    # so episodes below every tail the budget can see stop early (issue 16).
    problem = tscobs.make_problem(
        "ingolstadt7", {"end_time": "58200", "policy": "softmax", "temperature": "50"}
    )
    budget = Budget(n_policies=20, n_rollouts=1, seed=0, tail=0.25, batch_size=5)
    masks = ["all", "phase+queue"]
    cut = tscobs.compare(problem, masks, budget, runtime=Runtime(cut=True))
    whole = tscobs.compare(problem, masks, budget, runtime=Runtime(cut=False))
    assert sum(row.evaluation.n_cut for row in cut.rows) > 0
    for a, b in zip(cut.rows, whole.rows, strict=True):
        assert a.evaluation.n_cut + b.evaluation.n_cut == a.evaluation.n_cut
        assert a.tail_mean == b.tail_mean
        np.testing.assert_array_equal(a.evaluation.right_tail, b.evaluation.right_tail)
    assert cut.rows[1].p_value == whole.rows[1].p_value
    # A cut episode's metrics are unknown, its "cut" flag says so.
    first = cut.rows[0].evaluation
    assert np.isnan(first.metrics["delay"][first.cut]).all()


@pytest.mark.slow
def test_standardized_traffic_policies_see_every_group_on_one_scale():
    # A real SUMO pilot (two short uniform-random episodes): after the transform the
    # pilot's inputs have mean 0 and spread 1 per input (constant ones 0), whatever
    # drq_norm made of them; rollouts replay exactly, and the raw problem's
    # fingerprint is untouched.
    from tscobs.fingerprint import problem_fingerprint

    options = {"end_time": "58200", "policy": "softmax", "temperature": "2"}
    std = tscobs.make_problem("ingolstadt7", {**options, "standardize": "2"})
    raw = tscobs.make_problem("ingolstadt7", options)
    try:
        pilot = std.pilot_observations(2)
        s = std.standardizer
        for i, x in enumerate(pilot):
            z = s.apply(i, x)
            moving = x.std(axis=0) > 1e-8
            np.testing.assert_allclose(z.mean(axis=0)[moving], 0.0, atol=0.35)
            assert (np.abs(z) <= 5.0).all()
            assert (z[:, ~moving] == 0).all()
        table = s.group_table([std.env.layout(a) for a in std.env.possible_agents])
        assert set(table) == set(std.space.groups)
        assert table["wait"]["std"] > 10 * table["speed"]["std"]  # drq_norm's scales
        one = tscobs.evaluate(
            std,
            "phase+wait+queue",
            Budget(n_policies=2, n_rollouts=1, seed=0),
            runtime=Runtime(store=None),
        )
        two = tscobs.evaluate(
            std,
            "phase+wait+queue",
            Budget(n_policies=2, n_rollouts=1, seed=0),
            runtime=Runtime(store=None),
        )
        np.testing.assert_array_equal(one.returns, two.returns)
        assert problem_fingerprint(std, 0) != problem_fingerprint(raw, 0)
        assert "standardize" not in raw.config()
    finally:
        std.env.close()
        raw.env.close()
