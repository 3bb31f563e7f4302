"""Nothing is written before a refusal, and no typo sizes endless work (issue 44).

Each case was found by a probe against main: the command refused in one line, or ran
for minutes, but had already changed a file (a store's bytes, a run folder's settings)
or left a folder behind.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from tscobs.cli import main


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code, out, err, *words):
    assert code == 2 and out == "" and err.count("\n") == 1, (code, out, err)
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


def files(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file under ``folder``: its bytes and modification time (ns)."""
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


EVALUATE = [
    "evaluate",
    "gridworld",
    "--mask",
    "x+y",
    "--policies",
    "60",
    "--rollouts",
    "2",
    "-q",
]


@pytest.mark.parametrize(
    ("column", "value"),
    [("return", "abc"), ("metrics", "{bad"), ("metrics", '{"wait": "x"}')],
)
def test_a_store_with_a_damaged_rollout_is_refused_before_it_is_changed(
    capsys, tmp_path, column, value
):
    db = tmp_path / "s.db"
    assert main([*EVALUATE, "--db", str(db)]) == 0
    with sqlite3.connect(db) as con:
        con.execute("PRAGMA journal_mode=DELETE")
        con.execute(
            f"UPDATE rollouts SET {column}=? WHERE policy=3 AND rollout=1", (value,)
        )
    con.close()
    capsys.readouterr()
    before = files(tmp_path)
    one_line(*run(capsys, *EVALUATE, "--db", db), "is damaged", "policy 3, rollout 1")
    assert files(tmp_path) == before
    with sqlite3.connect(db) as con:
        assert con.execute("PRAGMA journal_mode").fetchone()[0] == "delete"
    con.close()


def test_a_store_with_nan_metrics_still_opens(tmp_path):
    import numpy as np

    from tscobs.store import Store

    db = tmp_path / "s.db"
    with Store(db) as s:
        s.save(
            "fp", "110", [0], [0], np.ones((1, 1)), {"wait": np.full((1, 1), np.nan)}
        )
    with Store(db) as s:
        returns, metrics = s.load("fp", "110", 1, 1)
    assert returns[0, 0] == 1.0 and metrics["wait"][0, 0] != metrics["wait"][0, 0]


def test_an_unreachable_ray_cluster_leaves_the_run_folder_free(capsys, tmp_path):
    pytest.importorskip("ray")
    train = ["train", "gridworld", "--mask", "x+y", "-q", "--run-dir", tmp_path / "run"]
    one_line(
        *run(
            capsys,
            *train,
            "--episodes",
            2,
            "--executor",
            "ray",
            "--address",
            "127.0.0.1:1",
        ),
        "cannot reach a Ray cluster",
    )
    assert list(tmp_path.iterdir()) == []
    # The folder is not locked to the refused study: another trains there.
    assert main([str(a) for a in train] + ["--episodes", "3"]) == 0


def test_validate_refuses_a_training_run_folder_and_leaves_it(capsys, tmp_path):
    run1 = tmp_path / "run1"
    assert (
        main(
            [
                "train",
                "gridworld",
                "--mask",
                "x+y",
                "--episodes",
                "2",
                "-q",
                "--run-dir",
                str(run1),
            ]
        )
        == 0
    )
    capsys.readouterr()
    before = files(tmp_path)
    one_line(
        *run(
            capsys,
            "validate",
            "gridworld",
            "--episodes",
            2,
            "--last",
            1,
            "--seeds",
            1,
            "--relevance-episodes",
            0,
            "--policies",
            40,
            "--rollouts",
            1,
            "--no-store",
            "--run-dir",
            run1,
            "-q",
        ),
        "training run's folder",
        "settings.json",
    )
    assert files(tmp_path) == before
    assert sorted(p.name for p in run1.iterdir()) == ["seed-0", "settings.json"]


@pytest.mark.sumo
@pytest.mark.parametrize(
    ("layout", "signals"), [("grid", 4), ("arterial", 3), ("single", 1)]
)
def test_a_generated_one_lane_network_has_a_signal_at_every_junction(
    capsys, tmp_path, layout, signals
):
    from tscobs.envs.tsc.network import signal_ids

    out = tmp_path / "g"
    assert (
        main(
            [
                "networks",
                "generate",
                layout,
                str(out),
                "--size",
                "2" if layout == "grid" else "3",
                "--lanes",
                "1",
            ]
        )
        == 0
    )
    assert len(signal_ids(out / f"{layout}.net.xml")) == signals
    capsys.readouterr()
    if layout == "grid":  # and the tool uses it, where it refused it before
        assert main(["simulate", str(out), "--end-time", "300", "--json"]) == 0


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--size", "100000"], ["--size 100000", "at most 20"]),
        (["--lanes", "10000"], ["--lanes 10000", "at most 6"]),
        (["--end", "99999999"], ["--end 99999999", "at most 86400"]),
        (["--length", "1e9"], ["--length 1e+09", "at most 10000"]),
        (["--demand", "1e9"], ["vehicles", "lower --demand or --end"]),
    ],
)
def test_generate_refuses_a_size_beyond_its_limit_at_once(
    capsys, tmp_path, extra, words
):
    out = tmp_path / "out"
    one_line(*run(capsys, "networks", "generate", "grid", out, *extra), *words)
    assert not out.exists()


@pytest.mark.sumo
def test_a_failed_generation_leaves_no_files(capsys, tmp_path):
    out = tmp_path / "out"
    (out / "grid.rou.xml").mkdir(parents=True)  # randomTrips cannot write its routes
    one_line(*run(capsys, "networks", "generate", "grid", out), "randomTrips failed")
    assert [p.name for p in out.iterdir()] == ["grid.rou.xml"]


@pytest.fixture
def net_folder(tmp_path):
    """A generated 2 x 2 grid with five minutes of demand, in its own folder."""
    from tscobs.envs.tsc.generate import generate

    generate("grid", tmp_path / "net", size=2, end=300, demand=900)
    return tmp_path / "net"


@pytest.mark.sumo
@pytest.mark.parametrize(
    "args",
    [
        [
            "evaluate",
            "NET",
            "--mask",
            "all",
            "--policies",
            "4",
            "--rollouts",
            "1",
            "-q",
            "--db",
            "DB",
            "-o",
            "end_time=99999999999",
        ],
        ["simulate", "NET", "--end-time", "99999999999"],
        ["simulate", "ingolstadt7", "--end-time", "99999999999"],
    ],
)
def test_an_end_time_past_the_demand_is_refused_at_once(
    capsys, tmp_path, net_folder, args
):
    import time

    before = files(tmp_path)
    args = [{"NET": net_folder, "DB": tmp_path / "s.db"}.get(a, a) for a in args]
    started = time.monotonic()
    one_line(*run(capsys, *args), "past the last departure", "at most")
    assert time.monotonic() - started < 10
    assert files(tmp_path) == before


@pytest.mark.sumo
def test_the_end_time_bound_leaves_an_hour_for_the_network_to_empty(capsys, net_folder):
    from tscobs.envs.tsc.network import MAX_DRAIN, demand, find_scenario

    last = demand(net_folder / "grid.rou.xml").last_departure
    assert last is not None and 200 < last <= 300
    find_scenario(net_folder, end_time=int(last) + MAX_DRAIN)  # accepted
    with pytest.raises(Exception, match="past the last departure"):
        find_scenario(net_folder, end_time=int(last) + MAX_DRAIN + 1)


@pytest.mark.sumo
@pytest.mark.parametrize(
    ("routes", "words"),
    [
        ("<routes/>", ["hold no vehicles"]),
        ('<routes><vType id="car"/></routes>', ["hold no vehicles"]),
        (
            '<routes><route id="r" edges="nowhere"/><vehicle id="v" route="r" '
            'depart="0"/></routes>',
            ["grid.rou.xml' names edge 'nowhere'"],
        ),
        (
            '<routes><trip id="t" depart="0" from="A0B0" to="gone"/></routes>',
            ["names edge 'gone'"],
        ),
    ],
)
def test_routes_without_vehicles_or_on_unknown_edges_are_refused(
    capsys, tmp_path, net_folder, routes, words
):
    (net_folder / "grid.rou.xml").write_text(routes)
    before = files(tmp_path)
    db = tmp_path / "s.db"
    one_line(
        *run(
            capsys,
            "evaluate",
            net_folder,
            "--mask",
            "all",
            "--policies",
            4,
            "--rollouts",
            1,
            "-q",
            "--db",
            db,
        ),
        *words,
    )
    assert files(tmp_path) == before


def test_generate_refuses_a_negative_seed_before_writing(capsys, tmp_path):
    from tscobs.envs.tsc.generate import generate
    from tscobs.errors import SettingsError

    out = tmp_path / "out"
    one_line(
        *run(capsys, "networks", "generate", "grid", out, "--seed", -1),
        "--seed",
        "x>=0",
    )
    with pytest.raises(SettingsError, match="--seed -1 must be 0 or more"):
        generate("grid", out, seed=-1)
    assert not out.exists()


@pytest.mark.parametrize("masks", [("x+y", "x+y"), ("x+y", "110")])
def test_power_of_a_mask_against_itself_is_refused(capsys, tmp_path, masks):
    one_line(
        *run(
            capsys,
            "power",
            "gridworld",
            *masks,
            "--policies",
            40,
            "--db",
            tmp_path / "s.db",
        ),
        "no difference to detect",
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_a_huge_margin_makes_every_mask_adequate_without_an_overflow(capsys, tmp_path):
    import json

    costs = tmp_path / "costs.yaml"
    costs.write_text(
        "sensors:\n  sa: {cost: 1, provides: [a]}\n  sb: {cost: 2, provides: [b]}\n"
        "  sn: {cost: 5, provides: [noise1, noise2]}\n"
    )
    code, out, err = run(
        capsys,
        "search",
        "planted",
        "--start",
        "a+b",
        "--policies",
        300,
        "--no-store",
        "--objective",
        "cheapest",
        "--costs",
        costs,
        "--margin",
        "1e308",
        "--json",
    )
    assert code == 0 and err == "", err
    rows = json.loads(out)["objective"]["masks"]
    assert all(m["adequate"] for m in rows if m["p_value"] is not None)


def test_report_on_a_short_validity_study_needs_no_last_option(capsys, tmp_path):
    from tscobs.problems.registry import make_problem
    from tscobs.validity import StudyRuns, train_study

    problem = make_problem("gridworld")
    masks = [problem.space.mask(m) for m in ("x", "y", "x+y")]
    train_study(
        problem,
        StudyRuns(
            masks,
            ["dqn"],
            tmp_path / "study",
            seeds=(0,),
            episodes=3,
            problem_name="gridworld",
        ),
    )
    db = tmp_path / "s.db"
    assert (
        main(
            [
                "search",
                "gridworld",
                "--policies",
                "40",
                "--rollouts",
                "1",
                "--db",
                str(db),
                "-q",
            ]
        )
        == 0
    )
    capsys.readouterr()
    out = tmp_path / "r.html"
    code, _, err = run(
        capsys, "report", "--db", db, "--validity", tmp_path / "study", "--out", out
    )
    assert code == 0, err
    assert "trained rank" in out.read_text()


@pytest.mark.slow
@pytest.mark.parametrize(
    "damage, words", [(b"", "is empty"), (b"\x00\xff\xfe", "is unreadable")]
)
def test_validate_with_a_damaged_log_makes_no_store(capsys, tmp_path, damage, words):
    # The store was created before the log was read and refused (issue 44, 9).
    study = [
        "validate",
        "gridworld",
        "--masks",
        "x",
        "--masks",
        "y",
        "--masks",
        "x+y",
        "--episodes",
        "2",
        "--last",
        "1",
        "--seeds",
        "1",
        "--relevance-episodes",
        "0",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--run-dir",
        str(tmp_path / "study"),
    ]
    code, _, err = run(capsys, *study, "--no-store", "-q")
    assert code == 0, err
    (tmp_path / "study" / "dqn-100" / "seed-0" / "log.csv").write_bytes(damage)
    db = tmp_path / "new.db"
    one_line(*run(capsys, *study, "--db", str(db), "--no-train"), words)
    assert not any(tmp_path.glob("new.db*"))


@pytest.mark.slow
def test_report_refuses_a_search_whose_seed_log_was_deleted(capsys, tmp_path):
    # It drew the curves without that seed, saying nothing (issue 44, 9).
    root = tmp_path / "halving"
    code, _, err = run(
        capsys,
        "search",
        "gridworld",
        "--scorer",
        "train",
        "--algo",
        "dqn",
        "--masks",
        "x",
        "--masks",
        "x+y",
        "--min-episodes",
        "2",
        "--max-episodes",
        "4",
        "--eta",
        "2",
        "--seeds",
        "2",
        "--run-dir",
        str(root),
        "-q",
        "--json",
    )
    assert code == 0, err
    page = tmp_path / "page.html"
    assert run(capsys, "report", "--run-dir", str(root), "--out", str(page))[0] == 0
    page.unlink()
    for log in root.glob("dqn-*/seed-1/log.csv"):  # the chosen mask's among them
        log.unlink()
    one_line(
        *run(capsys, "report", "--run-dir", str(root), "--out", str(page)),
        "seed 1",
        "is gone",
    )
    assert not page.exists()
