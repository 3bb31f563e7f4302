"""No worker outlives its run: real processes, real signals (issue 14, item 3).

A run is started as its own process (in its own session, as a shell would), its worker
processes are found in /proc, the run is signalled, and every process it had started
must be gone within seconds: after SIGKILL because each worker notices that its
parent has died, after SIGTERM and Ctrl-C because the run stops them as it ends
("tscobs: interrupted" with exit code 130, or SIGTERM's 143; what was stored kept,
nothing leaked).
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from tscobs.store import Store

pytestmark = pytest.mark.skipif(
    not Path("/proc/self/task").is_dir(), reason="finds processes in Linux's /proc"
)

# The command line, with SIGTERM turned into Ctrl-C as ``tscobs.cli.main`` is to do it
# itself (interrupts.sigterm_as_interrupt); once it does, this changes nothing.
CLI = [
    sys.executable,
    "-c",
    "import sys; from tscobs.interrupts import interrupt_on_sigterm; "
    "interrupt_on_sigterm(); from tscobs.cli import main; sys.exit(main())",
]


def _command(words: str, *args: str) -> list[str]:
    """CLI with the arguments: ``words`` separated by spaces, then ``args`` as given."""
    return [*CLI, *words.split(), *args]


GONE_WITHIN = 10.0  # seconds for every process of a run to go once it is signalled

# A search of some seconds; it keeps one worker or both busy, depending on its design.
# (The tests' conftest sets TSCOBS_EXECUTOR=serial: the runs here ask for processes.)
SEARCH = (
    "search gridworld --start every --policies 3000 --rollouts 4 --workers 2 -q "
    "--executor process"
)


# -- processes -------------------------------------------------------------------------

Proc = tuple[int, str]  # (pid, start time): a pid that is reused is another process


def _stat(pid: int) -> list[str] | None:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return None


def _alive(proc: Proc) -> bool:
    fields = _stat(proc[0])
    return fields is not None and fields[0] != "Z" and fields[19] == proc[1]


def _tree(pid: int) -> set[Proc]:
    """Every live descendant of ``pid``."""
    found: set[Proc] = set()
    todo = [pid]
    while todo:
        parent = todo.pop()
        try:
            threads = os.listdir(f"/proc/{parent}/task")
        except (FileNotFoundError, ProcessLookupError):
            continue
        for thread in threads:
            try:
                with open(f"/proc/{parent}/task/{thread}/children") as f:
                    children = [int(c) for c in f.read().split()]
            except (FileNotFoundError, ProcessLookupError):
                continue
            for child in children:
                fields = _stat(child)
                if fields is not None and fields[0] != "Z":
                    found.add((child, fields[19]))
                    todo.append(child)
    return found


def _cmdline(proc: Proc) -> str:
    try:
        with open(f"/proc/{proc[0]}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except (FileNotFoundError, ProcessLookupError):
        return ""


def _workers(tree: set[Proc]) -> set[Proc]:
    return {p for p in tree if "multiprocessing.spawn" in _cmdline(p)}


def _cpu_seconds(proc: Proc) -> float:
    fields = _stat(proc[0])
    if fields is None:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _until(what: str, check: Callable[[], bool], timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while not check():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


class Run:
    """A command line run in its own session, its output kept in files."""

    def __init__(self, args: list[str], folder: Path) -> None:
        self.out = folder / "stdout.txt"
        self.err = folder / "stderr.txt"
        with open(self.out, "w") as out, open(self.err, "w") as err:
            self.process = subprocess.Popen(
                args, stdout=out, stderr=err, start_new_session=True
            )
        self.pid = self.process.pid

    def stderr(self) -> str:
        return self.err.read_text()

    def wait_for_workers(self, n: int) -> set[Proc]:
        def ready() -> bool:
            assert self.process.poll() is None, f"the run ended: {self.stderr()}"
            return len(_workers(_tree(self.pid))) >= n

        _until(f"{n} workers", ready)
        return _workers(_tree(self.pid))

    def signal(self, signum: int, group: bool = False) -> tuple[set[Proc], float]:
        """Send ``signum``; the run's processes then, and when the last had gone."""
        tree = _tree(self.pid)
        started = time.monotonic()
        if group:  # as a terminal's Ctrl-C: to the whole foreground group
            os.killpg(self.pid, signum)
        else:
            os.kill(self.pid, signum)
        try:
            _until(
                "the run and every process it had started to end",
                lambda: (
                    self.process.poll() is not None and not any(_alive(p) for p in tree)
                ),
                GONE_WITHIN,
            )
        finally:
            for proc in tree:  # never leave one behind, even on failure
                if _alive(proc):
                    os.kill(proc[0], signal.SIGKILL)
            if self.process.poll() is None:
                self.process.kill()
            self.process.wait()
        return tree, time.monotonic() - started


def _rows(db: Path) -> int:
    """Rollouts stored so far (read while the run writes)."""
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as con:
            return int(con.execute("SELECT COUNT(*) FROM rollouts").fetchone()[0])
    except sqlite3.Error:
        return 0


def _stored(db: Path) -> int:
    store = Store(db)
    try:
        return store.count()
    finally:
        store.close()


# -- searches ------------------------------------------------------------------------


def test_search_workers_end_when_the_run_is_killed(tmp_path):
    db = tmp_path / "runs.db"
    run = Run(_command(SEARCH, "--db", str(db)), tmp_path)
    workers = run.wait_for_workers(1)
    _until("stored rollouts", lambda: _rows(db) > 0)
    tree, seconds = run.signal(signal.SIGKILL)
    assert run.process.returncode == -signal.SIGKILL
    # Its workers and multiprocessing's resource tracker: all gone.
    assert workers < tree, tree
    assert seconds < GONE_WITHIN


@pytest.mark.slow
@pytest.mark.parametrize(
    "signum, group",
    [(signal.SIGTERM, False), (signal.SIGINT, True)],
    ids=["sigterm", "ctrl-c"],
)
def test_an_interrupted_search_keeps_its_rollouts_and_stops_its_workers(
    tmp_path, signum, group
):
    db = tmp_path / "runs.db"
    run = Run(_command(SEARCH, "--db", str(db)), tmp_path)
    run.wait_for_workers(1)
    _until("stored rollouts", lambda: _rows(db) > 0)
    before = _rows(db)
    _, seconds = run.signal(signum, group=group)
    assert run.process.returncode == 128 + signum  # 143 after SIGTERM, 130 Ctrl-C
    # Only the message: no traceback from a worker, no leaked semaphore warning.
    assert run.stderr().strip() == "tscobs: interrupted"
    assert _stored(db) >= before > 0
    assert seconds < GONE_WITHIN


@pytest.mark.slow
def test_sigterm_stops_busy_workers_without_waiting_for_their_tasks(tmp_path):
    # Two tasks of 200000 policies each: each takes far longer than GONE_WITHIN.
    run = Run(
        _command(
            "evaluate gridworld --mask x+y --policies 400000 --rollouts 4 "
            "--batch-size 200000 --workers 2 --no-store -q --executor process"
        ),
        tmp_path,
    )
    workers = run.wait_for_workers(2)
    # Past their start-up (about a second of CPU), into their tasks.
    _until("busy workers", lambda: all(_cpu_seconds(w) > 2.0 for w in workers))
    _, seconds = run.signal(signal.SIGTERM)
    assert run.process.returncode == 143
    assert run.stderr().strip() == "tscobs: interrupted"
    assert seconds < 5.0


@pytest.mark.slow
def test_the_tscobs_command_stops_on_sigterm_as_on_ctrl_c(tmp_path):
    db = tmp_path / "runs.db"
    run = Run(
        [sys.executable, "-m", "tscobs", *SEARCH.split(), "--db", str(db)], tmp_path
    )
    run.wait_for_workers(1)
    # A running search: its workers past start-up, with results in. (A SIGTERM during
    # a worker's start-up can still make that worker print its start-up traceback:
    # docs/reliability.md.)
    _until("stored rollouts", lambda: _rows(db) > 0)
    run.signal(signal.SIGTERM)
    assert run.process.returncode == 143
    assert run.stderr().strip() == "tscobs: interrupted"


# -- training ------------------------------------------------------------------------


@pytest.mark.slow
def test_training_seeds_end_when_the_run_is_killed(tmp_path):
    folder = tmp_path / "run"
    run = Run(
        _command(
            "train gridworld --mask x+y --algo dqn --episodes 300 --seeds 2 "
            "--workers 2 -q --run-dir",
            str(folder),
        ),
        tmp_path,
    )
    run.wait_for_workers(2)
    _until(
        "both seeds training",
        lambda: all((folder / f"seed-{s}" / "log.csv").is_file() for s in (0, 1)),
    )
    tree, seconds = run.signal(signal.SIGKILL)
    assert run.process.returncode == -signal.SIGKILL
    assert len(tree) >= 3, tree  # two seeds and the resource tracker
    assert seconds < GONE_WITHIN


# -- traffic -------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.sumo
@pytest.mark.parametrize(
    "signum", [signal.SIGKILL, signal.SIGTERM], ids=["sigkill", "sigterm"]
)
def test_traffic_workers_and_their_simulations_end_with_their_run(tmp_path, signum):
    pytest.importorskip("libsumo")
    run = Run(
        _command(
            "search ingolstadt7 --policies 40 --rollouts 1 -o end_time=58200 "
            "--no-store -q --workers 2 --executor process"
        ),
        tmp_path,
    )
    run.wait_for_workers(1)
    # A simulation running: a pool worker's SUMO process, and that one's child.
    _until(
        "a running simulation",
        lambda: any("runpy" in _cmdline(p) and _tree(p[0]) for p in _tree(run.pid)),
    )
    tree, seconds = run.signal(signum)
    assert len(tree) >= 4, tree  # tracker, worker, SUMO worker, simulation
    assert seconds < GONE_WITHIN
    if signum == signal.SIGTERM:
        assert run.process.returncode == 143
        err = run.stderr()
        assert err.strip().splitlines()[-1] == "tscobs: interrupted", err
        assert "Traceback" not in err and "leaked" not in err, err


@pytest.mark.slow
@pytest.mark.sumo
def test_sigterm_to_the_group_of_the_default_traffic_search_is_one_line(tmp_path):
    # As `timeout -s TERM 40 tscobs search mynet`: the signal reaches SUMO's processes
    # too, and closing the env met "the SUMO process died" (a traceback, status 1).
    pytest.importorskip("libsumo")
    from tscobs.envs.tsc.generate import generate

    generate("grid", tmp_path / "mynet", size=2)
    run = Run(
        [
            sys.executable,
            "-m",
            "tscobs",
            "search",
            str(tmp_path / "mynet"),
            "-q",
            "--db",
            str(tmp_path / "s.db"),
        ],
        tmp_path,
    )
    _until(
        "a running simulation",
        lambda: any("runpy" in _cmdline(p) and _tree(p[0]) for p in _tree(run.pid)),
    )
    time.sleep(1.0)  # into its training
    run.signal(signal.SIGTERM, group=True)
    err = run.stderr()
    assert run.process.returncode == 143, err
    assert err.strip() == "tscobs: interrupted", err


SPAWN_WITH_CTRL_C_HELD = """
import multiprocessing, signal, sys
from tscobs.interrupts import starting_workers

def report(end):
    end.send(sorted(int(s) for s in signal.pthread_sigmask(signal.SIG_BLOCK, [])))

if __name__ == "__main__":
    context = multiprocessing.get_context("spawn")
    here, there = context.Pipe()  # (a Queue would start the tracker itself)
    with starting_workers():  # the first spawn of this process: no tracker yet
        process = context.Process(target=report, args=(there,))
        process.start()
    print(here.recv())
    process.join()
"""


def test_a_worker_spawned_first_starts_with_ctrl_c_held(tmp_path: Path) -> None:
    # CPython's resource tracker, started by the first spawn, unblocks SIGINT and
    # SIGTERM as it starts: the worker would then start with Ctrl-C live, and a
    # Ctrl-C during its imports printed a traceback (a CI failure).
    script = tmp_path / "spawn.py"
    script.write_text(SPAWN_WITH_CTRL_C_HELD)
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    held = eval(done.stdout.strip())
    assert int(signal.SIGINT) in held and int(signal.SIGTERM) in held
