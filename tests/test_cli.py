import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import tscobs
from tscobs import Budget
from tscobs.cli import main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def _commands():
    """Every command and subcommand the CLI has, found from the click group."""
    import click

    from tscobs.cli import cli

    found = [[]]

    def walk(group, prefix):
        for name, command in group.commands.items():
            found.append([*prefix, name])
            if isinstance(command, click.Group):
                walk(command, [*prefix, name])

    walk(cli, [])
    return found


@pytest.mark.parametrize("command", _commands(), ids=lambda c: " ".join(c) or "tscobs")
def test_help_on_every_command(capsys, command):
    code, out, _ = run(capsys, *command, "--help")
    assert code == 0
    assert "Usage: tscobs" in out
    assert len(_commands()) >= 15  # 13 commands and the networks subcommands


def test_evaluate_json_matches_the_library(capsys):
    code, out, _ = run(
        capsys,
        "evaluate",
        "gridworld",
        "--mask",
        "x+y",
        "--policies",
        "200",
        "--rollouts",
        "3",
        "--seed",
        "4",
        "--json",
        "-q",
    )
    assert code == 0
    data = json.loads(out)
    ev = tscobs.evaluate(
        tscobs.make_problem("gridworld"),
        "x+y",
        Budget(n_policies=200, n_rollouts=3, seed=4),
    )
    assert data["mask"] == "x+y" and data["bits"] == "110"
    assert data["tail_mean"] == pytest.approx(ev.tail_mean)
    assert data["rows"][0]["p_value"] is None
    assert data["tail_size"] == 30


def test_evaluate_table_and_csv(capsys, tmp_path):
    path = tmp_path / "returns.csv"
    code, out, _ = run(
        capsys,
        "evaluate",
        "gridworld",
        "-m",
        "110",
        "--policies",
        "20",
        "--rollouts",
        "2",
        "--csv",
        str(path),
        "-q",
    )
    assert code == 0 and "x+y" in out and "tail mean" in out
    frame = pd.read_csv(path)
    assert list(frame.columns) == ["mask", "policy", "rollout", "return"]
    assert len(frame) == 40


def test_compare_json_plot_and_csv(capsys, tmp_path):
    plot, csv = tmp_path / "fig3.png", tmp_path / "table.csv"
    code, out, _ = run(
        capsys,
        "compare",
        "gridworld",
        "x+y",
        "x",
        "none",
        "--policies",
        "300",
        "--rollouts",
        "5",
        "--json",
        "-q",
        "--plot",
        str(plot),
        "--csv",
        str(csv),
    )
    assert code == 0
    data = json.loads(out)
    assert [r["mask"] for r in data["rows"]] == ["x+y", "x", "none"]
    assert data["rows"][0]["p_value"] is None
    assert all(0.0 <= r["p_value"] <= 1.0 for r in data["rows"][1:])
    assert data["rows"][2]["p_value"] < 0.01
    assert data["rows"][2]["significant"] is True and data["alpha"] == 0.05
    assert data["rows"][0]["significant"] is None
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list(pd.read_csv(csv)["mask"]) == ["x+y", "x", "none"]


def test_compare_table_marks_the_reference(capsys):
    code, out, _ = run(
        capsys,
        "compare",
        "gridworld",
        "x+y",
        "x",
        "--policies",
        "100",
        "--rollouts",
        "2",
        "-q",
        "--test",
        "permutation",
    )
    assert code == 0
    assert "permutation test, H1: x+y has the greater tail" in out


def test_search_json(capsys):
    code, out, _ = run(capsys, "search", "gridworld", "--start", "all", "--json", "-q")
    assert code == 0
    data = json.loads(out)
    assert data["best"] == "x+y" and data["best_bits"] == "110"
    assert data["n_evaluated"] == 6
    assert [s["mask"] for s in data["climbs"][0]["path"]] == ["x+y+t", "x+y"]
    moved = [r for r in data["rows"] if r["moved"]]
    assert [r["mask"] for r in moved] == ["x+y"] and moved[0]["p_value"] < 0.01
    assert all({"mask", "tail_mean", "p_value"} <= set(r) for r in data["rows"])


def test_search_every_table(capsys, tmp_path):
    csv = tmp_path / "path.csv"
    code, out, _ = run(
        capsys,
        "search",
        "gridworld",
        "--start",
        "every",
        "--policies",
        "300",
        "--rollouts",
        "5",
        "-q",
        "--paths-csv",
        str(csv),
    )
    assert code == 0
    assert "returned mask" in out and "8 starts" in out
    assert set(pd.read_csv(csv)["climb"]) == set(range(8))


def test_problem_options(capsys):
    code, out, _ = run(
        capsys,
        "evaluate",
        "gridworld",
        "-m",
        "x+y",
        "-o",
        "size=4",
        "-o",
        "horizon=6",
        "--policies",
        "50",
        "--rollouts",
        "2",
        "--json",
        "-q",
    )
    assert code == 0
    problem = tscobs.make_problem("gridworld", {"size": "4", "horizon": "6"})
    ev = tscobs.evaluate(problem, "x+y", Budget(n_policies=50, n_rollouts=2, seed=0))
    assert json.loads(out)["tail_mean"] == pytest.approx(ev.tail_mean)


def test_problems_lists_groups(capsys):
    code, out, _ = run(capsys, "problems", "--json")
    assert code == 0
    first = json.loads(out)["problems"][0]
    assert first["name"] == "gridworld" and first["groups"] == ["x", "y", "t"]


BAD = [
    (
        ["evaluate", "nope", "-m", "x"],
        "unknown problem 'nope'; valid: gridworld, paddle, planted",
    ),
    (
        ["evaluate", "gridworld", "-m", "x+z"],
        "unknown feature group 'z'; valid: x, y, t",
    ),
    (["evaluate", "gridworld", "-m", ""], "empty mask"),
    (["evaluate", "gridworld"], "Missing option '--mask'"),
    (
        ["evaluate", "gridworld", "-m", "x", "--tail", "0"],
        "'--tail': 0.0 is not in the range",
    ),
    (["evaluate", "gridworld", "-m", "x", "--tail", "1.01"], "'--tail'"),
    (["evaluate", "gridworld", "-m", "x", "--policies", "0"], "'--policies': 0 is not"),
    (["evaluate", "gridworld", "-m", "x", "--rollouts", "-3"], "'--rollouts'"),
    (["evaluate", "gridworld", "-m", "x", "-o", "size"], "'size' is not KEY=VALUE"),
    (["evaluate", "gridworld", "-m", "x", "-o", "size=big"], "must be an integer"),
    (
        ["evaluate", "gridworld", "-m", "x", "-o", "colour=red"],
        "has no option 'colour'",
    ),
    (["compare", "gridworld", "x+y"], "at least two masks"),
    (["compare", "gridworld", "x", "q"], "unknown feature group 'q'"),
    (["compare", "gridworld", "x", "y", "--test", "ttest"], "'--test'"),
    (["search", "gridworld", "--start", "every", "--start", "x"], "cannot be combined"),
    (["search", "gridworld", "--alpha", "1"], "'--alpha'"),
    (["search", "gridworld", "--start", "010101"], "bit string '010101' has 6 digits"),
    (
        ["evaluate", "gridworld", "-m", "x", "--seed", "-1"],
        "'--seed': -1 is not in the range",
    ),
    (
        ["compare", "gridworld", "x", "y", "--policies", "6", "--test", "welch"],
        "at least 2 policies in each tail",
    ),
    (
        ["search", "gridworld", "--policies", "20"],
        "paired test needs at least 5 policies in each tail; 20 policies with tail "
        "0.15 give 3: use at least 34 policies",
    ),
    (["search", "gridworld", "--correction", "sidak"], "'--correction'"),
    (["compare", "gridworld", "x", "y", "--test", "paired-t"], "'--test'"),
    (
        ["evaluate", "gridworld", "-m", "x", "--test", "welch"],
        "No such option '--test'",
    ),
    (["compare", "gridworld", "x", "y", "--csv", "/proc/tscobs.csv"], "cannot write"),
]


@pytest.mark.parametrize(("args", "message"), BAD)
def test_bad_input_is_one_line_and_exit_2(capsys, args, message):
    code, out, err = run(capsys, *args)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and message in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "args",
    [
        ["search", "gridworld", "--policies", "20"],
        ["compare", "gridworld", "x", "y", "--policies", "1"],
        ["search", "gridworld", "--tail", "0.001"],
        ["search", "gridworld", "--correction", "sidak"],
    ],
)
def test_a_refused_budget_or_test_creates_no_store(capsys, tmp_path, args):
    db = tmp_path / "new.sqlite"
    code, _, _ = run(capsys, *args, "--db", str(db))
    assert code == 2
    assert list(tmp_path.iterdir()) == []


def test_bad_input_writes_nothing(capsys, tmp_path):
    plot, csv = tmp_path / "fig.png", tmp_path / "t.csv"
    code, _, _ = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "zz",
        "--plot",
        str(plot),
        "--csv",
        str(csv),
    )
    assert code == 2
    code, _, err = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--plot",
        str(tmp_path / "fig.txt"),
        "--csv",
        str(csv),
    )
    assert code == 2 and "use a name ending in .png" in err
    code, _, err = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--csv",
        str(tmp_path / "missing" / "t.csv"),
    )
    assert code == 2 and "does not exist" in err
    assert list(tmp_path.iterdir()) == []
    # A failure after the work (an output that cannot be written) leaves no plot.
    code, _, err = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "-q",
        "--plot",
        str(plot),
        "--csv",
        "/proc/tscobs-test.csv",
    )
    assert code == 2 and "cannot write" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_outputs_respect_the_umask(capsys, tmp_path):
    csv = tmp_path / "t.csv"
    code, _, _ = run(
        capsys,
        "compare",
        "gridworld",
        "x",
        "y",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "-q",
        "--csv",
        str(csv),
    )
    assert code == 0
    assert csv.stat().st_mode & 0o044  # readable by others, unlike a bare mkstemp file


@pytest.mark.slow
def test_console_script_exit_code_and_stderr():
    done = subprocess.run(
        [sys.executable, "-m", "tscobs", "evaluate", "gridworld", "-m", "w"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert done.stderr == "tscobs: error: unknown feature group 'w'; valid: x, y, t\n"
    assert done.stdout == ""


def test_same_seed_same_output(capsys):
    args = [
        "compare",
        "gridworld",
        "x+y",
        "t",
        "--policies",
        "100",
        "--rollouts",
        "2",
        "--json",
        "-q",
        "--seed",
        "9",
    ]
    first = run(capsys, *args)[1]
    assert run(capsys, *args)[1] == first
    assert np.isfinite(json.loads(first)["rows"][1]["p_value"])


def test_paddle_every_start_table_two(capsys, tmp_path):
    table, paths = tmp_path / "table2.csv", tmp_path / "paths.csv"
    args = [
        "search",
        "paddle",
        "--start",
        "every",
        "--policies",
        "60",
        "--rollouts",
        "2",
        "-o",
        "max_steps=300",
        "-q",
        "--csv",
        str(table),
        "--paths-csv",
        str(paths),
    ]
    code, out, _ = run(capsys, *args, "--json")
    assert code == 0
    data = json.loads(out)
    assert len(data["climbs"]) == 32
    assert sum(c["count"] for c in data["counts"]) == 32
    assert all(len(c["bits"]) == 5 for c in data["counts"])
    frame = pd.read_csv(table, dtype={"bits": str})
    assert list(frame.columns) == [
        "mask",
        "bits",
        "starts",
        "tail_mean",
        "mean_evaluated",
    ]
    assert frame["starts"].sum() == 32
    assert frame["mean_evaluated"].iloc[0] == pytest.approx(data["mean_evaluated"])
    assert set(pd.read_csv(paths)["climb"]) == set(range(32))
    code, out, _ = run(capsys, *args[:-4], "--variant", "hard")
    assert code == 0
    assert "paddle-hard" in out and "32 starts" in out


def test_variant_on_a_problem_without_variants(capsys):
    code, _, err = run(capsys, "evaluate", "gridworld", "-m", "x", "--variant", "hard")
    assert code == 2 and "problem gridworld has no option 'variant'" in err


def test_config_file_and_flags_that_override_it(capsys, tmp_path):
    config = tmp_path / "grid.yaml"
    config.write_text(
        "problem: gridworld\noptions:\n  size: 6\n  horizon: 12\npolicies: 120\n"
        "rollouts: 2\ntail: 0.2\nstart: all\n"
    )
    code, out, _ = run(capsys, "search", "--config", str(config), "--json", "-q")
    assert code == 0
    data = json.loads(out)
    assert data["settings"]["n_policies"] == 120 and data["settings"]["tail"] == 0.2
    problem = tscobs.make_problem("gridworld", {"size": "6", "horizon": "12"})
    ev = tscobs.evaluate(
        problem, "all", Budget(n_policies=120, n_rollouts=2, seed=0, tail=0.2)
    )
    assert data["climbs"][0]["path"][0]["tail_mean"] == pytest.approx(ev.tail_mean)
    # A flag wins over the file; an -o flag wins for its own key only.
    code, out, _ = run(
        capsys,
        "search",
        "--config",
        str(config),
        "--policies",
        "60",
        "-o",
        "horizon=8",
        "--json",
        "-q",
    )
    data = json.loads(out)
    assert data["settings"]["n_policies"] == 60
    problem = tscobs.make_problem("gridworld", {"size": "6", "horizon": "8"})
    ev = tscobs.evaluate(
        problem, "all", Budget(n_policies=60, n_rollouts=2, seed=0, tail=0.2)
    )
    assert data["climbs"][0]["path"][0]["tail_mean"] == pytest.approx(ev.tail_mean)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("problem: gridworld\nspeed: 3\n", "unknown setting 'speed'"),
        ("problem: [gridworld\n", "is not valid YAML"),
        ("- a\n- b\n", "must hold a mapping"),
        ("policies: 10\n", "give a PROBLEM"),
    ],
)
def test_bad_config_files(capsys, tmp_path, text, message):
    config = tmp_path / "bad.yaml"
    config.write_text(text)
    code, out, err = run(capsys, "search", "--config", str(config))
    assert code == 2 and out == "" and message in err and err.count("\n") == 1


def test_shipped_configs_parse(capsys):
    from pathlib import Path

    import yaml

    root = Path(__file__).resolve().parents[1] / "configs"
    for path in sorted(root.glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        assert data["problem"] == "ingolstadt7", path
        assert {"policies", "rollouts", "tail", "alpha", "seed"} <= set(data)
    full = yaml.safe_load((root / "resco_ingolstadt7.yaml").read_text())
    assert (full["policies"], full["rollouts"], full["tail"], full["alpha"]) == (
        500,
        1,
        0.15,
        0.05,
    )


PLANTED_COSTS = """
sensors:
  sa: {cost: 1, provides: [a]}
  sb: {cost: 2, provides: [b]}
  sn: {cost: 5, provides: [noise1, noise2]}
"""


@pytest.mark.parametrize("scorer", ["tail", "train", "oneshot", "prior"])
def test_a_margin_without_the_cheapest_objective_is_refused(capsys, tmp_path, scorer):
    # It was accepted without a word and changed nothing (issue 44, 9).
    args = ["search", "grid4x4", "--scorer", scorer, "--margin", "0.1"]
    if scorer in ("train", "oneshot"):
        args += ["--algo", "dqn", "--run-dir", str(tmp_path / "r")]
    elif scorer == "prior":
        args += ["--algo", "dqn"]
    code, out, err = run(capsys, *args)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert "add --objective cheapest" in err
    assert not (tmp_path / "r").exists()


def test_search_cheapest_objective(capsys, tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text(PLANTED_COSTS)
    base = ["search", "planted", "--start", "a+b", "--policies", "300", "--no-store"]
    base += ["--objective", "cheapest", "--costs", str(costs)]
    code, out, err = run(capsys, *base)
    assert code == 0, err
    assert "search's mask: a+b [1100] cost 3" in out
    assert "cheapest mask: a+b [1100] cost 3" in out  # dropping a or b costs return
    code, out, _ = run(capsys, *base, "--margin", "100", "--json")
    report = json.loads(out)["objective"]
    assert report["best"]["bits"] == "1100" and report["cheapest"]["bits"] == "1000"
    assert report["cheapest"]["cost"] == 1.0 and "+ 100" in report["rule"]
    rows = {m["bits"]: m for m in report["masks"]}
    assert rows["0100"]["adequate"] and rows["0100"]["cost"] == 2.0
    # Adequacy needs every mask at the full budget: not with a race's early stops.
    assert json.loads(out)["settings"]["design"] == "fixed"
    code, _, err = run(capsys, *base, "--design", "sequential")
    assert code == 2 and "use --design fixed with it" in err


def test_search_cheapest_needs_a_cost_for_every_group(capsys, tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text("sensors:\n  sa: {cost: 1, provides: [a]}\n")
    code, out, err = run(
        capsys, "search", "planted", "--objective", "cheapest", "--costs", str(costs)
    )
    assert code == 2 and out == ""
    assert "no sensor provides feature group 'b'" in err and err.count("\n") == 1


@pytest.mark.slow
@pytest.mark.sumo
def test_literature_ranks_the_catalogue_on_sumo(capsys, tmp_path):
    csv = tmp_path / "lit.csv"
    code, out, err = run(
        capsys,
        "literature",
        "ingolstadt7",
        "--policies",
        "4",
        "--tail",
        "0.5",
        "--test",
        "welch",
        "-o",
        "end_time=57700",
        "--csv",
        str(csv),
        "--no-store",
    )
    assert code == 0, err
    frame = pd.read_csv(csv)
    assert len(frame) == 12  # 13 entries, C and K share a mask
    assert frame["tail_mean"].is_monotonic_decreasing
    assert set(frame["keys"]) >= {"C,K", "RESCO", "paper", "D"}
    assert "p vs best" in out and "cost" in out
    code, _, err = run(capsys, "literature", "ingolstadt7", "-o", "groups=phase")
    assert code == 2 and "sets the groups itself" in err
    code, _, err = run(capsys, "literature", "gridworld")
    assert code == 2 and "needs a traffic map" in err


def test_search_prints_each_step_and_keeps_long_mask_names_aligned(capsys):
    code, out, _ = run(
        capsys,
        "search",
        "paddle",
        "--policies",
        "40",
        "--rollouts",
        "1",
        "--tail",
        "0.25",
        "--no-store",
        "-q",
    )
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("paddle: 40 policies") and lines[1].startswith("step 0")
    assert lines[-3].startswith("best: ")
    assert lines[-2].startswith("episodes: ") and "for the fixed design" in lines[-2]
    # Paddle has a validity study: its one-line reminder comes last.
    assert lines[-1].startswith("validity (docs/validity.md): on paddle")
    trials = [line for line in lines if line.startswith("    ")]
    # Every neighbour's "tail mean" column starts at the same place, even for
    # names longer than 24 characters (ball_x+ball_y+ball_dx+ball_dy is 29).
    assert len({line.index("tail mean") for line in trials}) == 1


def test_problems_fits_a_terminal_and_lists_each_problems_options(capsys):
    code, out, _ = run(capsys, "problems")
    assert code == 0
    assert max(len(line) for line in out.splitlines()) <= 100
    assert "planted" in out and "known answer" in out
    assert "  paddle: variant=baseline" in out
    assert "cologne1 ... arterial4x4: groups=" in out  # the maps share one line


@pytest.mark.slow
def test_train_writes_outside_the_committed_runs_by_default(
    capsys, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    code, _, _ = run(
        capsys, "train", "gridworld", "--mask", "x+y", "--episodes", "2", "-q"
    )
    assert code == 0
    assert (
        tmp_path / "results" / "train" / "gridworld-110-dqn" / "seed-0" / "log.csv"
    ).is_file()
    assert not (tmp_path / "runs").exists()


def test_a_command_group_without_a_command_shows_its_help(capsys):
    # Its help as --help shows it, not wrapped in an error line.
    assert main(["networks"]) == 2
    out, err = capsys.readouterr()
    assert err.startswith("Usage: tscobs networks") and "Commands:" in err
    assert "error:" not in err and out == ""


def test_progress_off_a_terminal_is_a_plain_line_now_and_then(capsys, monkeypatch):
    # A background run (stderr a log file) gets lines with the count, the share and
    # the time left, not a bar; --quiet gets nothing.
    from tscobs.cli import common

    monkeypatch.setattr(common, "PLAIN_PROGRESS_SECONDS", 0.0)
    code = main(
        [
            "evaluate",
            "gridworld",
            "-m",
            "x+y",
            "--policies",
            "40",
            "--rollouts",
            "2",
            "--executor",
            "serial",
            "--batch-size",
            "10",
            "--no-store",
        ]
    )
    err = capsys.readouterr().err
    assert code == 0
    lines = [x for x in err.splitlines() if x.startswith("tscobs: ")]
    assert lines[0].startswith("tscobs: 20 rollouts of 80 (25%)")
    assert "left" in lines[0] and lines[-1].startswith("tscobs: 80 rollouts of 80")
    assert "\r" not in err  # no bar
    code = main(
        [
            "evaluate",
            "gridworld",
            "-m",
            "x+y",
            "--policies",
            "40",
            "--rollouts",
            "2",
            "--executor",
            "serial",
            "--no-store",
            "-q",
        ]
    )
    assert code == 0 and capsys.readouterr().err == ""
