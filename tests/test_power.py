"""Sizing a budget: the paired test's power formula against simulation, and the CLI."""

import json

import numpy as np
import pytest

import tscobs
from tscobs import Budget, Runtime, stats
from tscobs.cli import main
from tscobs.executors import NotStoredError
from tscobs.stats import power


def test_predicted_power_matches_simulated_power():
    # Normal per-policy means at correlation 0.9, every policy of A 0.1 sd better.
    rng = np.random.default_rng(7)
    n, tail, effect = 300, 0.15, 0.1
    pilot_z = rng.standard_normal((2, 20_000))
    pilot = power.measure(
        0.9 * pilot_z[0] + np.sqrt(1 - 0.81) * pilot_z[1] + effect, pilot_z[0], tail
    )
    predicted = power.paired_power(n, effect, pilot.sd, tail)
    z = rng.standard_normal((1500, 2, n))
    a = 0.9 * z[:, 0] + np.sqrt(1 - 0.81) * z[:, 1] + effect
    hits = [
        stats.paired_tail_test(x, y, tail)[0].p_value < 0.05
        for x, y in zip(a, z[:, 0], strict=True)
    ]
    assert abs(predicted - float(np.mean(hits))) < 0.06, (predicted, np.mean(hits))


def test_policies_needed_is_the_first_budget_with_the_power():
    n = power.policies_needed(0.05, 1.0, 0.15, power=0.8)
    assert power.paired_power(n, 0.05, 1.0, 0.15) >= 0.8
    assert power.paired_power(n - 1, 0.05, 1.0, 0.15) < 0.8
    assert power.policies_needed(0.1, 1.0, 0.15) < n  # a larger effect needs fewer
    assert power.paired_power(20, 1.0, 1.0, 0.15) == 0.0  # 3 in the tail: refused
    assert power.difference_sd(2.0, 2.0, 1.0) == 0.0
    assert power.difference_sd(3.0, 4.0, 0.0) == pytest.approx(5.0)
    with pytest.raises(stats.StatsError, match="effect must be a positive number"):
        power.policies_needed(0.0, 1.0)


def test_stored_executor_replays_and_never_computes(tmp_path):
    gridworld = tscobs.make_problem("gridworld")
    db = tmp_path / "s.sqlite"
    budget, stored = (
        Budget(n_policies=50, n_rollouts=1),
        Runtime(executor="stored", store=db),
    )
    with pytest.raises(NotStoredError, match="does not hold mask x"):
        tscobs.evaluate(gridworld, "x", budget, runtime=stored)
    computed = tscobs.evaluate(gridworld, "x", budget, runtime=Runtime(store=db))
    replayed = tscobs.evaluate(gridworld, "x", budget, runtime=stored)
    np.testing.assert_array_equal(computed.returns, replayed.returns)


def test_power_command_from_a_store(capsys, tmp_path):
    db = str(tmp_path / "s.sqlite")
    args = ["power", "gridworld", "x+y", "x", "--policies", "200", "--db", db, "-q"]
    assert main([*args, "--executor", "stored"]) == 2
    # A replay reads only: a missing store is an error, not a new empty file.
    assert "no result store at" in capsys.readouterr().err
    assert not (tmp_path / "s.sqlite").exists()
    assert (
        main(
            ["compare", "gridworld", "x+y", "x", "--policies", "200", "--db", db, "-q"]
        )
        == 0
    )
    capsys.readouterr()
    assert main([*args, "--executor", "stored", "--json", "--effect", "0.5"]) == 0
    report = json.loads(capsys.readouterr().out)
    ev = [
        tscobs.evaluate(
            tscobs.make_problem("gridworld"),
            m,
            Budget(n_policies=200, n_rollouts=10),
            runtime=Runtime(store=db),
        )
        for m in ("x+y", "x")
    ]
    pilot = power.measure(ev[0].policy_means, ev[1].policy_means, 0.15)
    assert report["sd"] == pytest.approx(pilot.sd)
    assert report["rows"][0]["policies_needed"] == power.policies_needed(0.5, pilot.sd)


def test_a_config_file_serves_every_command(capsys, tmp_path):
    # A search's settings (test, start, strategy) are ignored by commands without them.
    config = tmp_path / "study.yaml"
    config.write_text(
        "problem: gridworld\npolicies: 60\nrollouts: 1\ntest: welch\nstart: all\n"
        "strategy: best\ncorrection: holm\n"
    )
    assert (
        main(
            [
                "evaluate",
                "--config",
                str(config),
                "-m",
                "x",
                "--no-store",
                "-q",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["n_policies"] == 60
