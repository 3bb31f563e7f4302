import json
import re
import subprocess
import sys

import numpy as np
import pytest

from tscobs.cli import main
from tscobs.envs.tsc.controllers import CONTROLLERS, simulate
from tscobs.envs.tsc.generate import generate
from tscobs.errors import TscobsError, UnknownNameError

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def arterial(tmp_path_factory):
    return generate(
        "arterial",
        tmp_path_factory.mktemp("arterial"),
        size=3,
        end=600,
        demand=1200,
        seed=2,
    )


def scenario_of(g):
    from tscobs.envs.tsc.network import custom

    return custom(g.net, g.routes, end_time=g.end_time)


@pytest.mark.slow
@pytest.mark.parametrize("controller", list(CONTROLLERS))
def test_every_controller_runs_and_is_deterministic(arterial, controller):
    a = simulate(scenario_of(arterial), controller, seed=1)
    b = simulate(scenario_of(arterial), controller, seed=1)
    assert a == b
    assert a["trips"] > 50 and np.isfinite(a["delay"])


@pytest.mark.slow
def test_adaptive_controllers_beat_random_switching(arterial):
    sc = scenario_of(arterial)
    delay = {c: simulate(sc, c, seed=0)["delay"] for c in CONTROLLERS}
    assert delay["max-pressure"] < delay["random"]
    assert delay["greedy"] < delay["random"]


def test_fixed_runs_the_networks_own_programs(arterial):
    from tscobs.envs.tsc.traffic_env import TrafficSignalEnv

    env = TrafficSignalEnv(scenario_of(arterial), keep_programs=True, end_time=100)
    try:
        env.reset(seed=0)
        conn = env.sumo
        original = {tl: conn.trafficlight.getProgram(tl) for tl in env.agents}
        states = set()
        for _ in range(9):
            env.step({})
            # setRedYellowGreenState would switch a signal to the "online" program.
            assert {
                tl: conn.trafficlight.getProgram(tl) for tl in env.agents
            } == original
            states.add(conn.trafficlight.getRedYellowGreenState("A0"))
        assert len(states) > 1  # the program cycles on its own
    finally:
        env.close()


def test_unknown_controller():
    with pytest.raises(UnknownNameError, match="unknown controller 'smart'"):
        simulate("ingolstadt7", "smart")


@pytest.mark.slow
def test_generate_is_reproducible(tmp_path):
    a = generate("grid", tmp_path / "a", size=2, end=300, seed=5)
    b = generate("grid", tmp_path / "b", size=2, end=300, seed=5)
    c = generate("grid", tmp_path / "c", size=2, end=300, seed=6)
    assert a.net.read_bytes() == b.net.read_bytes()
    assert a.routes.read_bytes() == b.routes.read_bytes()
    assert a.routes.read_bytes() != c.routes.read_bytes()


@pytest.mark.slow
def test_generate_demand_level(tmp_path):
    low = generate("single", tmp_path / "low", end=600, demand=300)
    high = generate("single", tmp_path / "high", end=600, demand=1200)
    assert low.routes.read_text().count("<vehicle ") == 50
    assert high.routes.read_text().count("<vehicle ") == 200


def test_generate_bad_layout(tmp_path):
    with pytest.raises(UnknownNameError, match="unknown layout 'ring'"):
        generate("ring", tmp_path)
    with pytest.raises(TscobsError, match="must all be positive"):
        generate("grid", tmp_path, demand=0)


@pytest.mark.slow
def test_cli_simulate_and_networks(capsys, tmp_path):
    out_dir = tmp_path / "single"
    assert main(["networks", "generate", "single", str(out_dir), "--end", "300"]) == 0
    capsys.readouterr()
    assert main(["simulate", str(out_dir), "--controller", "greedy", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["controller"] == "greedy" and data["seed"] == 0
    assert {"delay", "trip_time", "waiting_time", "queue", "trips", "return"} <= set(
        data
    )
    assert main(["simulate", str(out_dir), "--controller", "max-pressure"]) == 0
    out = capsys.readouterr().out
    assert "average delay (s)" in out
    # Counts print as counts, not as floats.
    assert re.search(r"^  trips +\d+$", out, re.MULTILINE), out


@pytest.mark.slow
def test_cli_networks_list(capsys):
    assert main(["networks", "list", "--json"]) == 0
    rows = {r["map"]: r for r in json.loads(capsys.readouterr().out)["maps"]}
    assert len(rows) == 8
    assert rows["ingolstadt7"]["signals"] == 7
    assert rows["ingolstadt7"]["green_phases"] == [3, 3, 3, 4, 2, 3, 3]
    assert rows["ingolstadt7"]["decisions"] == 360
    assert rows["arterial4x4"]["step_length"] == 5


@pytest.mark.slow
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "atlantis"], "unknown map 'atlantis'"),
        (["simulate", "ingolstadt7", "--controlled", "nope"], "unknown signal 'nope'"),
        (["simulate", "ingolstadt7", "--controller", "smart"], "'--controller'"),
        (["networks", "generate", "ring", "x"], "'ring' is not one of"),
    ],
)
def test_cli_bad_traffic_input(args, message):
    done = subprocess.run(
        [sys.executable, "-m", "tscobs", *args],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert message in done.stderr and done.stderr.count("\n") == 1
    assert "Traceback" not in done.stderr
