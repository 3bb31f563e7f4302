import pytest

import tscobs
from tscobs import Budget
from tscobs.errors import TscobsError
from tscobs.features import FeatureSpace
from tscobs.studies.costs import (
    DEFAULT_SENSORS,
    SensorCosts,
    cheapest_adequate,
    load_costs,
)
from tscobs.studies.literature import GROUPS


def test_a_mask_costs_its_cheapest_sensor_set():
    space = FeatureSpace(list(GROUPS))
    cost = {
        m: DEFAULT_SENSORS.cost(space.mask(m))
        for m in [
            "phase",
            "phase+wait+queue",
            "occupancy+queue",
            "speed+occupancy",
            "wait+occupancy",
            "phase+approach+wait+queue+speed",
            "none",
        ]
    }
    assert cost == {
        "phase": 0.0,  # the controller's own state
        "phase+wait+queue": 4.0,  # one camera gives both
        "occupancy+queue": 1.0,  # loops
        "speed+occupancy": 3.0,  # a radar
        "wait+occupancy": 4.0,  # the camera alone, not camera + loop
        "phase+approach+wait+queue+speed": 4.0,
        "none": 0.0,
    }
    assert DEFAULT_SENSORS.cover(["speed", "queue"]) == (3.0, ("radar",))


def test_a_group_no_sensor_provides_is_named():
    costs = SensorCosts({"loop": (1.0, frozenset({"occupancy"}))})
    with pytest.raises(TscobsError, match="no sensor provides feature group 'wait'"):
        costs.check(FeatureSpace(["occupancy", "wait"]))


def test_cheapest_adequate_finds_the_known_answer(landscape):
    # Observing wait (camera, 4) or occupancy (loop, 1) is as good as everything;
    # the phase alone (free) is far worse.
    problem = landscape(
        ["phase", "wait", "occupancy", "speed"],
        {
            "phase+wait+occupancy+speed": 3.0,
            "phase+wait": 3.0,
            "phase+occupancy": 3.0,
            "phase": 0.0,
        },
    )
    masks = ["phase+wait+occupancy+speed", "phase+wait", "phase+occupancy", "phase"]
    evaluations = {
        problem.space.mask(m): tscobs.evaluate(
            problem, m, Budget(n_policies=400, n_rollouts=1, seed=0)
        )
        for m in masks
    }
    choice = cheapest_adequate(evaluations, DEFAULT_SENSORS)
    assert str(choice.cheapest) == "phase+occupancy"
    assert choice.costs[choice.cheapest] == 1.0
    assert choice.costs[choice.best] in (4.0, 1.0)
    assert not choice.adequate(problem.space.mask("phase"))  # free but worse
    assert choice.p_values[problem.space.mask("phase")] < 1e-6
    # A margin of 5 return units makes the free phase alone good enough.
    loose = cheapest_adequate(evaluations, DEFAULT_SENSORS, margin=5.0)
    assert str(loose.cheapest) == "phase"


def test_costs_files(tmp_path):
    good = tmp_path / "costs.yaml"
    good.write_text(
        "free: [phase]\nsensors:\n  cam: {cost: 2, provides: [wait, queue]}\n"
    )
    costs = load_costs(good)
    assert costs.cover(["phase", "wait", "queue"]) == (2.0, ("cam",))
    bad = {
        "sensors: 3\n": "needs a 'sensors' mapping",
        "sensors:\n  cam: {cost: x, provides: [wait]}\n": "cost 'x' is not a number",
        "sensors:\n  cam: {cost: 1}\n": "needs 'cost' and 'provides'",
        "sensors:\n  cam: {cost: -1, provides: [wait]}\n": "negative cost",
        "sensor: {}\n": "needs a 'sensors' mapping",
        "sensors: {}\nextra: 1\n": "unknown key 'extra'",
        "sensors: [\n": "is not valid YAML",
    }
    for text, message in bad.items():
        good.write_text(text)
        with pytest.raises(TscobsError, match=message):
            load_costs(good)
    with pytest.raises(TscobsError, match="does not exist"):
        load_costs(tmp_path / "none.yaml")


def test_default_costs_derive_from_what_each_group_declares(monkeypatch):
    import dataclasses

    from tscobs.envs.tsc import observations
    from tscobs.errors import CostsError
    from tscobs.studies.costs import default_costs

    # The built-in groups give the documented table.
    assert default_costs() == DEFAULT_SENSORS
    assert DEFAULT_SENSORS.sensors["loop"] == (1.0, frozenset({"occupancy", "queue"}))
    assert DEFAULT_SENSORS.free == frozenset({"phase", "drq_phase"})
    # A group registered later is priced by the sensors it names.
    counts = dataclasses.replace(
        observations.GROUPS["queue"], name="halting", sensors=("loop",)
    )
    monkeypatch.setitem(observations.GROUPS, "halting", counts)
    costs = default_costs()
    assert "halting" in costs.sensors["loop"][1]
    assert "halting" not in costs.sensors["camera"][1]
    space = FeatureSpace(["phase", "halting"])
    assert costs.cost(space.mask("phase+halting")) == 1.0
    # One that names a sensor kind with no price is refused, naming both.
    monkeypatch.setitem(
        observations.GROUPS, "halting", dataclasses.replace(counts, sensors=("lidar",))
    )
    with pytest.raises(CostsError, match="'halting' names sensor 'lidar'"):
        default_costs()
