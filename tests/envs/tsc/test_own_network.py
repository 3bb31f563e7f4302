"""One's own network: a folder of SUMO files is a problem name, like a RESCO map."""

from __future__ import annotations

import json
import re
import shutil

import pytest

from tscobs.cli import main
from tscobs.problems.registry import make_problem


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def folder(grid, tmp_path):
    """A copy of the generated 2 x 2 grid, as a user's folder would be."""
    here = tmp_path / "my_grid"
    here.mkdir()
    shutil.copy(grid.net, here)
    for r in grid.routes if isinstance(grid.routes, (list, tuple)) else [grid.routes]:
        shutil.copy(r, here)
    return here


def test_a_folder_is_a_traffic_problem_named_after_it(folder):
    problem = make_problem(str(folder), {"end_time": "300"})
    assert problem.name == "my_grid"
    assert str(problem.space.all()) == "phase+approach+wait+queue+speed"
    first = problem.rollout(problem.space.mask("phase+queue"), [0, 1], [0], seed=3)
    again = make_problem(str(folder), {"end_time": "300"}).rollout(
        problem.space.mask("phase+queue"), [0, 1], [0], seed=3
    )
    assert (first.returns == again.returns).all() and (first.returns < 0).all()


@pytest.mark.slow
def test_compare_and_evaluate_take_the_folder(capsys, folder):
    code, out, err = run(
        capsys,
        "compare",
        folder,
        "phase",
        "phase+queue",
        "--policies",
        "10",
        "--rollouts",
        "1",
        "--tail",
        "0.5",
        "-o",
        "end_time=300",
        "--json",
    )
    assert code == 0, err
    report = json.loads(out)
    assert report["problem"] == "my_grid" and len(report["rows"]) == 2


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        ("no routes", "must hold one .net.xml and at least one .rou.xml"),
        ("not xml", "is not an XML file"),
        ("no lights", "has no traffic lights"),
    ],
)
def test_a_broken_folder_is_one_line_and_exit_2(capsys, folder, damage, message):
    net = next(folder.glob("*.net.xml"))
    if damage == "no routes":
        for r in folder.glob("*.rou.xml"):
            r.unlink()
    elif damage == "not xml":
        net.write_text("this is not a network\n")
    else:
        text = re.sub(r"<tlLogic .*?</tlLogic>", "", net.read_text(), flags=re.S)
        net.write_text(text)
    code, _, err = run(capsys, "evaluate", folder, "--mask", "phase")
    assert code == 2 and err.count("\n") == 1 and message in err, err
    assert "Traceback" not in err


def test_an_unknown_name_says_a_folder_would_do(capsys, tmp_path):
    code, _, err = run(capsys, "evaluate", tmp_path / "nowhere", "--mask", "phase")
    assert code == 2 and "a folder holding one .net.xml" in err, err


@pytest.mark.slow
def test_cheapest_adequate_sensors_on_ones_own_grid(capsys, folder, tmp_path):
    pytest.importorskip("torch")
    plot = tmp_path / "pareto.png"
    code, out, err = run(
        capsys,
        "search",
        folder,
        "--scorer",
        "train",
        "--algo",
        "dqn",
        "--masks",
        "phase",
        "--masks",
        "queue",
        "--masks",
        "phase+queue",
        "--min-episodes",
        "1",
        "--max-episodes",
        "2",
        "--eta",
        "3",
        "--seeds",
        "2",
        "-o",
        "end_time=300",
        "--objective",
        "cheapest",
        "--margin",
        "1",
        "--run-dir",
        tmp_path / "runs",
        "--pareto-plot",
        plot,
        "--json",
        "-q",
    )
    assert code == 0, err
    report = json.loads(out)
    assert report["problem"] == "my_grid"
    assert report["scorer_choice"]["scorer"] == "train"
    cheapest = report["objective"]["cheapest"]
    assert cheapest["seeds"] == 2 and cheapest["diff_low"] <= cheapest["diff_high"]
    pareto = report["objective"]["pareto"]
    assert {r["mask"] for r in pareto} == {"phase", "queue", "phase+queue"}
    assert any(r["front"] for r in pareto) and plot.stat().st_size > 1000
