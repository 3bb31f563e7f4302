"""Small SUMO scenarios for the traffic tests: generated once per session."""

from __future__ import annotations

import pytest

from tscobs.envs.tsc.generate import generate

PLANTED_ROUTES = """<routes>
    <vType id="car" length="5" minGap="2.5" maxSpeed="13.89" accel="2.6" decel="4.5"
           sigma="0"/>
    <route id="west_east" edges="left0A0 A0right0"/>
    <vehicle id="w0" type="car" route="west_east" depart="0" departLane="0"
             departSpeed="max"/>
    <vehicle id="w1" type="car" route="west_east" depart="2" departLane="0"
             departSpeed="max"/>
    <vehicle id="w2" type="car" route="west_east" depart="4" departLane="0"
             departSpeed="max"/>
</routes>
"""


@pytest.fixture(scope="session")
def single(tmp_path_factory):
    """A generated single intersection with 5 minutes of random demand."""
    return generate("single", tmp_path_factory.mktemp("single"), end=300, demand=900)


@pytest.fixture(scope="session")
def grid(tmp_path_factory):
    """A generated 2 x 2 grid with 5 minutes of random demand."""
    return generate(
        "grid", tmp_path_factory.mktemp("grid"), size=2, end=300, demand=900
    )


@pytest.fixture(scope="session")
def planted(single, tmp_path_factory):
    """The single intersection with exactly three cars from the west, nothing else."""
    path = tmp_path_factory.mktemp("planted") / "planted.rou.xml"
    path.write_text(PLANTED_ROUTES)
    return single.net, path
