import subprocess
import sys

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from tscobs.envs.tsc import parallel_env, scenario
from tscobs.envs.tsc.network import ScenarioError
from tscobs.envs.tsc.signals import SignalError, yellow_state
from tscobs.errors import TscobsError, UnknownNameError

pytestmark = pytest.mark.sumo

WEST = ["left0A0_0", "left0A0_1"]


@pytest.fixture
def make(request):
    envs = []

    def factory(*args, **kwargs):
        env = parallel_env(*args, **kwargs)
        envs.append(env)
        return env

    yield factory
    for env in envs:
        env.close()


def run(env, policy, seed=0):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    rewards, infos = [], {}
    while env.agents:
        obs, rew, _, _, infos = env.step(policy(env))
        trace.append(obs)
        rewards.append(rew)
    return trace, rewards, infos


def hold(phase):
    return lambda env: {a: phase for a in env.agents}


@pytest.mark.slow
def test_parallel_api(make, grid):
    parallel_api_test(
        make(net=grid.net, routes=grid.routes, end_time=300), num_cycles=40
    )


@pytest.mark.slow
def test_parallel_seed(grid):
    def fn():
        return parallel_env(net=grid.net, routes=grid.routes, end_time=200)

    parallel_seed_test(fn, num_cycles=20)


@pytest.mark.slow
def test_same_seed_same_episode(make, grid):
    rng_policy = lambda env: {  # noqa: E731
        a: (env._time // 10) % env.action_space(a).n for a in env.agents
    }
    a = run(
        make(net=grid.net, routes=grid.routes, end_time=300, features="all"),
        rng_policy,
        seed=3,
    )
    b = run(
        make(net=grid.net, routes=grid.routes, end_time=300, features="all"),
        rng_policy,
        seed=3,
    )
    for oa, ob in zip(a[0], b[0], strict=True):
        for agent in oa:
            np.testing.assert_array_equal(oa[agent], ob[agent])
    assert a[1] == b[1]
    assert a[2] == b[2]
    c = run(
        make(
            net=grid.net,
            routes=grid.routes,
            end_time=300,
            features="all",
            sumo_args=["--random-depart-offset", "5"],
        ),
        rng_policy,
        seed=4,
    )
    assert c[2] != a[2]


def test_planted_counts_on_the_red_approach(make, planted):
    """Three cars from the west, whose approach stays red: counts worked out by hand."""
    net, routes = planted
    env = make(net=net, routes=routes, end_time=120, features="all", scale="raw")
    env.reset(seed=0)
    signal = env.signals["A0"]
    assert signal.lanes[6:] == tuple(WEST)
    layout = env.layout("A0")
    west = [6, 7]

    def groups(obs):
        o = obs["A0"]
        return {g: o[np.array(idx)][west] for g, idx in layout.items()}

    conn = env.sumo
    # 10 s: the three cars are driving in at full speed, none has waited.
    obs, rew, *_ = env.step({"A0": 0})
    g = groups(obs)
    assert g["approach"].sum() == 3 and g["queue"].sum() == 0 and g["wait"].sum() == 0
    expected_speed = sum(conn.vehicle.getSpeed(v) for v in ("w0", "w1", "w2"))
    assert g["speed"].sum() == pytest.approx(expected_speed)
    assert g["speed"].sum() == pytest.approx(3 * 13.89, abs=0.01)
    assert rew["A0"] == 0.0
    # 20 s: stopped at the red light; the counters start at SUMO's waiting times.
    obs, rew, *_ = env.step({"A0": 0})
    g = groups(obs)
    assert g["queue"].sum() == 3 and g["approach"].sum() == 0
    sumo_wait = sum(conn.vehicle.getWaitingTime(v) for v in ("w0", "w1", "w2"))
    assert g["wait"].sum() == pytest.approx(sumo_wait) and sumo_wait > 0
    assert rew["A0"] == pytest.approx(-sumo_wait)
    occupancy = [conn.lane.getLastStepOccupancy(lane) for lane in WEST]
    np.testing.assert_allclose(g["occupancy"], occupancy)
    assert g["phase"].tolist() == [0.0, 0.0]
    # Each further red step adds 10 s per queued car: +30.
    previous = g["wait"].sum()
    for _ in range(3):
        obs, rew, *_ = env.step({"A0": 0})
        g = groups(obs)
        assert g["wait"].sum() == pytest.approx(previous + 30.0)
        assert g["queue"].sum() == 3
        previous = g["wait"].sum()
    # Green for the west: the cars leave, the lane empties, counters are dropped.
    obs, rew, *_ = env.step({"A0": 1})
    g = groups(obs)
    assert g["phase"].tolist() == [1.0, 1.0]
    assert g["queue"].sum() == 0 and g["wait"].sum() == 0
    assert env._trackers["A0"].counters == {}


def test_phase_group_matches_the_lights(make, single):
    env = make(net=single.net, routes=single.routes, end_time=60, features="phase")
    env.reset(seed=0)
    conn = env.sumo
    for action in (1, 1, 0):
        obs, *_ = env.step({"A0": action})
        state = conn.trafficlight.getRedYellowGreenState("A0")
        links = conn.trafficlight.getControlledLinks("A0")
        green_lanes = {
            link[0]
            for i, group in enumerate(links)
            for link in group
            if state[i] in "gG"
        }
        expected = [float(lane in green_lanes) for lane in env.signals["A0"].lanes]
        assert obs["A0"].tolist() == expected


def test_drq_preset_reproduces_the_phase_quirk(make, single):
    env = make(net=single.net, routes=single.routes, end_time=60, features="drq")
    env.reset(seed=0)
    obs, *_ = env.step({"A0": 1})
    per_lane = obs["A0"].reshape(len(env.signals["A0"].lanes), 5)
    # 1 on the lane whose index is the phase index (lane 1), not the green lanes.
    assert per_lane[:, 0].tolist() == [0, 1, 0, 0, 0, 0, 0, 0]
    assert env.feature_names == ("drq_phase", "approach", "wait", "queue", "speed")


@pytest.mark.slow
def test_drq_norm_scaling(make, planted):
    net, routes = planted
    raw = make(net=net, routes=routes, end_time=60, features="drq")
    r = run(raw, hold(0))[0][3]["A0"].reshape(8, 5)
    raw.close()
    norm = make(net=net, routes=routes, end_time=60, features="drq_norm")
    n = run(norm, hold(0))[0][3]["A0"].reshape(8, 5)
    np.testing.assert_allclose(n[:, 1:4], r[:, 1:4] / 28, rtol=1e-6)
    np.testing.assert_allclose(n[:, 4], r[:, 4] / (20 * 28), rtol=1e-6)
    np.testing.assert_array_equal(n[:, 0], r[:, 0])


def test_layout_and_spaces(make, single):
    env = make(
        net=single.net, routes=single.routes, end_time=60, features="phase+wait+queue"
    )
    assert env.layout("A0") == {
        "phase": list(range(0, 24, 3)),
        "wait": list(range(1, 24, 3)),
        "queue": list(range(2, 24, 3)),
    }
    assert env.observation_space("A0") is env.observation_space("A0")
    assert env.observation_space("A0").shape == (24,)
    assert env.action_space("A0").n == 2


@pytest.mark.parametrize("backend", ["libsumo", "libsumo-inprocess"])
def test_yellow_on_a_change_only(make, planted, monkeypatch, backend):
    # The signal's state at each simulation step of two decision steps: yellow for
    # the yellow time when the phase changes, green straight away when it does not.
    # With the worker a decision step is one batch of requests: the state is read
    # inside it, just before each simulation step.
    net, routes = planted
    env = make(net=net, routes=routes, end_time=60, backend=backend)
    env.reset(seed=0)
    conn = env.sumo
    env.step({"A0": 0})
    seen = []
    if backend == "libsumo":
        original = conn.batch

        def spy(requests):
            asked, times, probes = [], [], set()
            for r in requests:
                if r[:3] == ("call", None, "simulationStep"):
                    probes.add(len(asked))
                    times.append(r[3][0])
                    asked.append(
                        ("call", "trafficlight", "getRedYellowGreenState", ("A0",))
                    )
                asked.append(r)
            values = original(asked)
            seen.extend(zip(times, [values[i] for i in sorted(probes)], strict=True))
            return [v for i, v in enumerate(values) if i not in probes]

        monkeypatch.setattr(conn, "batch", spy)
    else:
        original = conn.simulationStep

        def spy(t=0.0):
            seen.append((t, conn.trafficlight.getRedYellowGreenState("A0")))
            return original(t)

        monkeypatch.setattr(conn, "simulationStep", spy)
    env.step({"A0": 1})
    env.step({"A0": 1})
    monkeypatch.undo()
    greens = env.signals["A0"].greens
    assert seen == [
        (13.0, yellow_state(greens[0], greens[1])),
        (20.0, greens[1]),
        (30.0, greens[1]),
    ]


def test_yellow_state_rule():
    assert yellow_state("GGrr", "rrGG") == "yyrr"
    assert yellow_state("GgrG", "GrGs") == "Gyry"


def test_max_green_forces_a_change(make, single):
    env = make(net=single.net, routes=single.routes, end_time=100, max_green=30)
    # Holding whatever is green: each green lasts 30 s, then the next is forced.
    env.reset(seed=0)
    phases = []
    for _ in range(7):
        env.step({"A0": env.phase("A0")})
        phases.append(env.phase("A0"))
    assert phases == [0, 0, 0, 1, 1, 1, 0]
    # Asking for green 0 all along: forced away once, then allowed back.
    env.reset(seed=0)
    phases = []
    for _ in range(7):
        env.step({"A0": 0})
        phases.append(env.phase("A0"))
    assert phases == [0, 0, 0, 1, 0, 0, 0]


def test_episode_length_and_metrics(make, planted):
    net, routes = planted
    env = make(net=net, routes=routes, end_time=200)
    _, rewards, infos = run(env, hold(1))
    assert len(rewards) == 20
    metrics = infos["A0"]["metrics"]
    assert metrics["trips"] == 3 and metrics["unfinished"] == 0
    assert metrics["delay"] >= 0 and metrics["trip_time"] > 200 / 13.89


def test_unfinished_trips_count(make, planted):
    net, routes = planted
    env = make(net=net, routes=routes, end_time=60)
    _, _, infos = run(env, hold(0))  # the west stays red: nobody arrives
    metrics = infos["A0"]["metrics"]
    assert metrics["trips"] == 3 and metrics["unfinished"] == 3
    assert metrics["waiting_time"] > 30


def test_ingolstadt7_resco_setup(make):
    env = make("ingolstadt7", end_time=57700)
    sc = scenario("ingolstadt7")
    assert sc.n_decisions == 360 and sc.step_length == 10 and sc.yellow_length == 3
    assert env.possible_agents == list(sc.lights)
    assert [env.action_space(a).n for a in env.possible_agents] == [3, 3, 3, 4, 2, 3, 3]
    # Lanes in RESCO's lane-set order, deduplicated.
    first = env.signals["cluster_1757124350_1757124352"]
    assert first.lanes == (
        "201956819#0_1",
        "201956819#0_2",
        "124812856#1_1",
        "124812856#1_2",
        "-173169611#0_1",
    )
    _, rewards, _ = run(env, hold(0))
    assert len(rewards) == 10


@pytest.mark.slow
def test_subset_of_ingolstadt21(make):
    seven = list(scenario("ingolstadt21").lights)[:7]
    env = make("ingolstadt21", controlled=seven, end_time=57630)
    assert env.possible_agents == seven
    assert len(env.sumo.trafficlight.getIDList()) == 21
    run(env, hold(0))


def test_bad_input(make, single, tmp_path):
    with pytest.raises(
        UnknownNameError, match="unknown map 'nowhere'; valid: cologne1"
    ):
        parallel_env("nowhere")
    with pytest.raises(SignalError, match="unknown signal 'Z9' on single; valid: A0"):
        make(net=single.net, routes=single.routes, controlled=["Z9"])
    with pytest.raises(UnknownNameError, match="unknown feature group 'colour'"):
        make(net=single.net, routes=single.routes, features="phase+colour")
    with pytest.raises(UnknownNameError, match="unknown reward 'speed'"):
        make(net=single.net, routes=single.routes, reward="speed")
    with pytest.raises(ScenarioError, match=r"net file .* does not exist"):
        parallel_env(net=tmp_path / "missing.net.xml", routes=single.routes)
    bad = tmp_path / "bad.rou.xml"
    bad.write_text("this is not xml")
    with pytest.raises(ScenarioError, match="is not an XML file"):
        parallel_env(net=single.net, routes=bad)
    broken = tmp_path / "broken.net.xml"
    broken.write_text("<net><edge id='x'")
    with pytest.raises(ScenarioError, match=r"broken\.net\.xml' is malformed XML"):
        parallel_env(net=broken, routes=single.routes)
    with pytest.raises(ScenarioError, match="has root <routes>, expected <net>"):
        parallel_env(net=single.routes, routes=single.routes)
    # Well-formed but wrong for SUMO: a route over an edge the net lacks. SUMO's
    # own message named neither the file nor the edge.
    wrong = tmp_path / "wrong.rou.xml"
    wrong.write_text(
        '<routes><route id="r" edges="nowhere"/>'
        '<vehicle id="v" route="r" depart="0"/></routes>'
    )
    with pytest.raises(ScenarioError, match=r"wrong\.rou\.xml' names edge 'nowhere'"):
        parallel_env(net=single.net, routes=wrong)


def test_actions_are_checked(make, single):
    env = make(net=single.net, routes=single.routes, end_time=60)
    env.reset(seed=0)
    with pytest.raises(TscobsError, match=r"action 2 of signal 'A0' is not in 0\.\.1"):
        env.step({"A0": 2})
    with pytest.raises(TscobsError, match="no action given for signal 'A0'"):
        env.step({})


@pytest.mark.slow
def test_traci_backend_gives_the_same_episode(make, grid):
    policy = lambda env: {  # noqa: E731
        a: (env._time // 20) % env.action_space(a).n for a in env.agents
    }
    lib = run(make(net=grid.net, routes=grid.routes, end_time=200), policy, seed=2)
    traci = run(
        make(net=grid.net, routes=grid.routes, end_time=200, backend="traci"),
        policy,
        seed=2,
    )
    assert lib[1] == traci[1]
    assert lib[2] == traci[2]


def test_missing_sumo_says_what_to_install(monkeypatch):
    from tscobs.envs.tsc import sumo

    # None in sys.modules makes the import fail as if the wheel were not installed.
    monkeypatch.setitem(sys.modules, "libsumo", None)
    with pytest.raises(sumo.SumoNotFoundError, match=r"pip install 'tscobs\[sumo\]'"):
        sumo.backend("libsumo")
    with pytest.raises(TscobsError, match="unknown SUMO backend 'sumo-gui'"):
        sumo.backend("sumo-gui")


def test_nothing_is_started_at_import():
    code = (
        "import sys, tscobs, tscobs.envs.tsc; "
        "print('libsumo' in sys.modules, 'traci' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert done.stdout.split() == ["False", "False"]


def _cells_by_hand(conn, lanes, cells, cell_length):
    """Vehicles per cell and their speeds, from SUMO's own lane positions."""
    count = np.zeros((len(lanes), cells))
    speed = np.zeros((len(lanes), cells))
    for i, lane in enumerate(lanes):
        length = conn.lane.getLength(lane)
        for v in conn.lane.getLastStepVehicleIDs(lane):
            to_line = length - conn.vehicle.getLanePosition(v)
            k = int(to_line // cell_length)
            if k < cells:
                count[i, k] += 1
                speed[i, k] += conn.vehicle.getSpeed(v)
    return count, speed


def test_position_and_spatial_cells_against_libsumo(make, planted):
    net, routes = planted
    cells, cell_length = 8, 7.5
    env = make(
        net=net,
        routes=routes,
        end_time=120,
        features="phase+position+spatial",
        scale="raw",
        cells=cells,
        cell_length=cell_length,
    )
    env.reset(seed=0)
    signal = env.signals["A0"]
    n_lanes = len(signal.lanes)
    assert env.observation_space("A0").shape == (n_lanes * (1 + cells + 2 * cells),)
    layout = env.layout("A0")
    assert len(layout["position"]) == n_lanes * cells
    assert layout["spatial"][:3] == [1 + cells, 2 + cells, 3 + cells]
    conn = env.sumo
    seen_moving = seen_stopped = False
    for _ in range(4):
        obs, *_ = env.step({"A0": 0})  # the west stays red: cars drive in, then stop
        o = obs["A0"]
        position = o[layout["position"]].reshape(n_lanes, cells)
        spatial = o[layout["spatial"]].reshape(n_lanes, 2 * cells)
        count, speed = _cells_by_hand(conn, signal.lanes, cells, cell_length)
        np.testing.assert_array_equal(position, count)
        np.testing.assert_array_equal(spatial[:, :cells], (count > 0).astype(float))
        mean = np.divide(speed, count, out=np.zeros_like(speed), where=count > 0)
        np.testing.assert_allclose(spatial[:, cells:], mean, rtol=1e-5, atol=1e-6)
        seen_moving |= bool((mean > 1).any())
        seen_stopped |= bool(position[:, 0].sum() >= 1 and mean[:, 0].max() < 0.1)
    assert position.sum() == 3  # all three cars within the 60 m of cells
    assert seen_moving and seen_stopped


@pytest.mark.slow
def test_spatial_speed_is_scaled_under_drq_norm(make, planted):
    net, routes = planted
    kwargs = dict(net=net, routes=routes, end_time=30, features="spatial")
    raw = make(**kwargs, scale="raw")
    r = run(raw, hold(0))[0][1]["A0"].reshape(-1, 40)  # 10 s: cars driving in
    raw.close()
    norm = make(**kwargs, scale="drq_norm")
    n = run(norm, hold(0))[0][1]["A0"].reshape(-1, 40)
    np.testing.assert_array_equal(n[:, :20], r[:, :20])
    np.testing.assert_allclose(n[:, 20:], r[:, 20:] / 20, rtol=1e-6)
    assert r[:, 20:].max() > 1  # speeds were seen


def test_bad_cell_settings_are_refused(make, planted):
    net, routes = planted
    with pytest.raises(TscobsError, match="cells must be at least 1"):
        make(net=net, routes=routes, end_time=30, features="position", cells=0)


def test_aec_constructor_passes_the_api_test(grid):
    from pettingzoo.test import api_test

    from tscobs.envs.tsc import env as aec_env

    aec = aec_env(net=grid.net, routes=grid.routes, end_time=200)
    try:
        api_test(aec, num_cycles=30)
    finally:
        aec.close()


def test_state_is_every_agents_observation_and_render_mode_human_is_the_gui(make, grid):
    env = make(net=grid.net, routes=grid.routes, end_time=200)
    with pytest.raises(TscobsError, match="call reset"):
        env.state()
    obs, _ = env.reset(seed=0)
    state = env.state()
    assert env.state_space.contains(state)
    np.testing.assert_array_equal(
        state, np.concatenate([obs[a] for a in env.possible_agents])
    )
    with pytest.raises(TscobsError, match="unknown render_mode 'rgb_array'"):
        parallel_env(net=grid.net, routes=grid.routes, render_mode="rgb_array")


@pytest.mark.slow
def test_worker_and_traci_count_alike(make, grid):
    # With the worker RESCO's waiting counters live in the simulation's process; with
    # traci (a SUMO process of its own too, so no heap effects), in the env's trackers
    # (worker.measure_lanes both times). The same episode, every per-lane group.
    policy = lambda env: {  # noqa: E731
        a: (env._time // 30) % env.action_space(a).n for a in env.agents
    }
    features = "phase+approach+wait+queue+speed+occupancy+position+spatial"
    episodes = []
    for backend in ("libsumo", "traci"):
        env = make(net=grid.net, routes=grid.routes, features=features, backend=backend)
        episodes.append(run(env, policy, seed=1))
    (obs_a, rew_a, info_a), (obs_b, rew_b, info_b) = episodes
    for a, b in zip(obs_a, obs_b, strict=True):
        assert a.keys() == b.keys()
        for agent in a:
            np.testing.assert_array_equal(a[agent], b[agent])
    assert rew_a == rew_b
    assert any(r < 0 for step in rew_a for r in step.values())  # vehicles waited
    assert info_a == info_b
