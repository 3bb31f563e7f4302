import json
import sqlite3
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

import tscobs
from tscobs import Budget, ClimbRule, Runtime
from tscobs.cli import main
from tscobs.executors import Processes, TaskFailedError, make_executor
from tscobs.store import Store, StoreError, fingerprint
from tscobs.testing.faults import Flaky


@pytest.fixture(scope="module")
def gridworld():
    return tscobs.make_problem("gridworld")


@pytest.fixture(scope="module")
def reference(gridworld):
    return tscobs.evaluate(
        gridworld, "x+y", Budget(n_policies=240, n_rollouts=3, seed=2)
    ).returns


def test_process_executor_gives_the_same_numbers(gridworld, reference):
    runner = Processes(workers=2)
    try:
        for batch_size in (7, 50):
            ev = tscobs.evaluate(
                gridworld,
                "x+y",
                Budget(n_policies=240, n_rollouts=3, seed=2, batch_size=batch_size),
                runtime=Runtime(executor=runner),
            )
            np.testing.assert_array_equal(ev.returns, reference)
    finally:
        runner.close()


def test_thread_pool_gives_the_same_numbers(gridworld, reference):
    with ThreadPoolExecutor(2) as pool:
        ev = tscobs.evaluate(
            gridworld,
            "x+y",
            Budget(n_policies=240, n_rollouts=3, seed=2, batch_size=20),
            runtime=Runtime(executor=pool),
        )
    np.testing.assert_array_equal(ev.returns, reference)


@pytest.mark.slow
def test_local_ray_cluster_gives_the_same_numbers(gridworld, reference):
    pytest.importorskip("ray")
    runner = make_executor("ray", workers=2)
    try:
        ev = tscobs.evaluate(
            gridworld,
            "x+y",
            Budget(n_policies=240, n_rollouts=3, seed=2, batch_size=40),
            runtime=Runtime(executor=runner),
        )
    finally:
        runner.close()
    np.testing.assert_array_equal(ev.returns, reference)


@pytest.mark.slow
def test_dask_local_cluster_executor_gives_the_same_numbers(gridworld, reference):
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ev = tscobs.evaluate(
            gridworld,
            "x+y",
            Budget(n_policies=240, n_rollouts=3, seed=2, batch_size=40),
            runtime=Runtime(executor=client.get_executor()),
        )
    np.testing.assert_array_equal(ev.returns, reference)


@pytest.mark.slow
def test_search_is_the_same_on_processes(gridworld):
    serial = tscobs.hill_climb(gridworld, "every", Budget(n_policies=200, n_rollouts=3))
    runner = Processes(workers=2)
    try:
        parallel = tscobs.hill_climb(
            gridworld,
            "every",
            Budget(n_policies=200, n_rollouts=3),
            runtime=Runtime(executor=runner),
        )
    finally:
        runner.close()
    assert serial.path_frame().equals(parallel.path_frame())


@pytest.mark.slow
def test_a_killed_worker_is_retried_and_the_search_finishes(gridworld, tmp_path):
    flaky = Flaky(gridworld, tmp_path / "marks", policy=60, failures=2, mode="exit")
    expected = tscobs.hill_climb(gridworld, "all", Budget(n_policies=120, n_rollouts=2))
    runner = Processes(workers=2)
    try:
        result = tscobs.hill_climb(
            flaky,
            "all",
            Budget(n_policies=120, n_rollouts=2, batch_size=20),
            runtime=Runtime(executor=runner),
        )
    finally:
        runner.close()
    assert len(list((tmp_path / "marks").glob("fail-*"))) == 2  # two workers died
    assert result.path_frame().equals(expected.path_frame())


def test_a_task_that_always_fails_names_mask_policy_and_seed(gridworld, tmp_path):
    flaky = Flaky(gridworld, tmp_path / "marks", policy=30, failures=-1, mode="raise")
    with pytest.raises(
        TaskFailedError,
        match=r"failed 4 times: mask x\+y \(110\), policies 20\.\.39, "
        r"seed 5: injected failure on policy 30",
    ):
        tscobs.evaluate(
            flaky, "x+y", Budget(n_policies=60, n_rollouts=1, seed=5, batch_size=20)
        )


def test_a_worker_that_always_dies_ends_the_run(gridworld, tmp_path):
    flaky = Flaky(gridworld, tmp_path / "marks", policy=10, failures=-1, mode="exit")
    runner = Processes(workers=1, retries=1)
    try:
        with pytest.raises(TaskFailedError, match="its worker died"):
            tscobs.evaluate(
                flaky,
                "x",
                Budget(n_policies=40, n_rollouts=1, seed=0, batch_size=20),
                runtime=Runtime(executor=runner),
            )
    finally:
        runner.close()


def test_store_reuses_everything_stored(gridworld, tmp_path):
    flaky = Flaky(gridworld, tmp_path / "marks", failures=0)
    db = tmp_path / "store.sqlite"
    first = tscobs.evaluate(
        flaky,
        "x+y",
        Budget(n_policies=100, n_rollouts=2, seed=1, batch_size=25),
        runtime=Runtime(store=db),
    )
    assert flaky.calls == 4
    again = tscobs.evaluate(
        flaky,
        "x+y",
        Budget(n_policies=100, n_rollouts=2, seed=1, batch_size=25),
        runtime=Runtime(store=db),
    )
    assert flaky.calls == 4  # nothing recomputed
    np.testing.assert_array_equal(again.returns, first.returns)
    more = tscobs.evaluate(
        flaky,
        "x+y",
        Budget(n_policies=150, n_rollouts=2, seed=1, batch_size=25),
        runtime=Runtime(store=db),
    )
    assert flaky.calls == 6  # only the 50 new policies
    np.testing.assert_array_equal(more.returns[:100], first.returns)
    with Store(db) as store:
        assert store.count(fingerprint(gridworld.config(), 1)) == 300
        assert store.count(fingerprint(gridworld.config(), 2)) == 0


def test_an_interrupted_search_resumes_without_recomputing(gridworld, tmp_path):
    db = tmp_path / "store.sqlite"
    expected = tscobs.hill_climb(
        gridworld,
        "every",
        Budget(n_policies=150, n_rollouts=2),
        ClimbRule(design="fixed"),
    )
    # The run dies in the middle of the search: after 11 tasks, the next task holding
    # policy 0 (the first task of the 5th mask, 3 tasks per mask) fails for good.
    crashing = Flaky(
        gridworld, tmp_path / "a", policy=0, failures=-1, mode="raise", after=11
    )
    with pytest.raises(TaskFailedError):
        tscobs.hill_climb(
            crashing,
            "every",
            Budget(n_policies=150, n_rollouts=2, batch_size=50),
            ClimbRule(design="fixed"),
            Runtime(store=db),
        )
    assert crashing.calls == 12
    resumed = Flaky(gridworld, tmp_path / "b", failures=0)
    result = tscobs.hill_climb(
        resumed,
        "every",
        Budget(n_policies=150, n_rollouts=2, batch_size=50),
        ClimbRule(design="fixed"),
        Runtime(store=db),
    )
    assert result.path_frame().equals(expected.path_frame())
    assert resumed.calls == 3 * result.n_evaluated - 12  # only what was missing
    rerun = Flaky(gridworld, tmp_path / "c", failures=0)
    tscobs.hill_climb(
        rerun,
        "every",
        Budget(n_policies=150, n_rollouts=2, batch_size=50),
        ClimbRule(design="fixed"),
        Runtime(store=db),
    )
    assert rerun.calls == 0


def test_foreign_and_damaged_files_are_refused_and_left_alone(tmp_path):
    garbage = tmp_path / "notes.txt"
    garbage.write_bytes(b"these are my notes, not a database\n" * 10)
    before = garbage.read_bytes()
    with pytest.raises(StoreError, match="not a tscobs store"):
        Store(garbage)
    assert garbage.read_bytes() == before
    other = tmp_path / "other.sqlite"
    con = sqlite3.connect(other)
    con.execute("CREATE TABLE invoices (id INTEGER)")
    con.commit()
    con.close()
    before = other.read_bytes()
    with pytest.raises(StoreError, match=r"another application.*invoices"):
        Store(other)
    assert other.read_bytes() == before
    ours = tmp_path / "ours.sqlite"
    Store(ours).close()
    damaged = ours.read_bytes()[:200] + b"\0" * 500
    ours.write_bytes(damaged)
    with pytest.raises(StoreError):
        Store(ours)


def test_cli_refuses_a_foreign_db_in_one_line(capsys, tmp_path):
    garbage = tmp_path / "x.db"
    garbage.write_text("hello")
    code = main(
        ["evaluate", "gridworld", "-m", "x", "--policies", "10", "--db", str(garbage)]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "not a tscobs store" in err
    assert garbage.read_text() == "hello"


def test_cli_resume_and_export(capsys, tmp_path):
    db = tmp_path / "s.sqlite"
    args = [
        "search",
        "--design",
        "fixed",
        "gridworld",
        "--start",
        "all",
        "--policies",
        "120",
        "--rollouts",
        "2",
        "--db",
        str(db),
        "--json",
        "-q",
    ]
    assert main(args) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out)["rows"] == first["rows"]
    assert main(["export", "--db", str(db), "--out", str(tmp_path)]) == 0
    rollouts = pd.read_csv(tmp_path / "rollouts.csv", dtype={"mask": str})
    assert len(rollouts) == first["n_evaluated"] * 240
    assert set(rollouts["problem"]) == {"gridworld"}
    searches = pd.read_csv(tmp_path / "searches.csv")
    assert len(searches) == 2
    assert json.loads(searches["result"][0])["best"] == first["best"]
    pytest.importorskip("pyarrow")
    assert (
        main(["export", "--db", str(db), "--out", str(tmp_path), "--format", "parquet"])
        == 0
    )
    assert len(pd.read_parquet(tmp_path / "rollouts.parquet")) == len(rollouts)


@pytest.mark.slow
def test_cli_process_executor(capsys):
    code = main(
        [
            "compare",
            "gridworld",
            "x+y",
            "x",
            "--policies",
            "100",
            "--rollouts",
            "2",
            "--executor",
            "process",
            "--workers",
            "2",
            "--no-store",
            "--json",
            "-q",
        ]
    )
    assert code == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    ev = tscobs.evaluate(
        tscobs.make_problem("gridworld"),
        "x",
        Budget(n_policies=100, n_rollouts=2, seed=0),
    )
    assert rows[1]["tail_mean"] == pytest.approx(ev.tail_mean)


def test_the_package_has_one_process_pool():
    """Every worker process of the package is started by executors.processes."""
    import ast
    from pathlib import Path

    root = Path(tscobs.__file__).parent
    starters = {"ProcessPoolExecutor", "Process", "Pool"}
    found = []
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call):
                name = getattr(node.func, "attr", getattr(node.func, "id", None))
                if name in starters:
                    found.append(f"{path.relative_to(root)}:{node.lineno}")
    assert found and all(f.startswith("executors/processes.py") for f in found), found


@pytest.mark.slow
def test_a_job_reports_progress_from_its_worker(gridworld):
    from tscobs.executors.base import Job

    jobs = [Counting(n) for n in (3, 5)]
    assert isinstance(jobs[0], Job)
    seen: list[tuple[int, int]] = []
    runner = Processes(workers=2)
    try:
        results = dict(
            runner.run(gridworld, jobs, lambda job, item: seen.append((job.n, item)))
        )
    finally:
        runner.close()
    assert {job.n: r for job, r in results.items()} == {3: 3, 5: 5}
    assert sorted(seen) == [(3, i) for i in range(3)] + [(5, i) for i in range(5)]


def test_progress_nobody_reads_does_not_stop_the_workers(gridworld):
    """Unread, a job's reports would fill the pipe and block its worker for good."""
    import threading

    runner = Processes(workers=1)
    done: list = []
    thread = threading.Thread(
        target=lambda: done.extend(runner.run(gridworld, [Counting(200_000)])),
        daemon=True,
    )
    try:
        thread.start()
        thread.join(60)
        assert [r for _, r in done] == [200_000]
    finally:
        runner.close()


class Counting:
    """A job that reports 0..n-1 and returns n (with its worker's problem's name)."""

    def __init__(self, n):
        self.n = n

    def describe(self):
        return f"counting to {self.n}"

    def run(self, problem, report):
        assert problem.name == "gridworld"
        for i in range(self.n):
            report(i)
        return self.n
