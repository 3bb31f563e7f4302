"""The result store cannot be bricked: interrupted or racing creation, damaged files,
newer schemas and a full disk, with real SQLite files and real (forked) processes.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import multiprocessing as mp
import os
import re
import shutil
import signal
import sqlite3
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tscobs.cli import main
from tscobs.errors import TscobsError
from tscobs.store import (
    _SCHEMA,
    APPLICATION_ID,
    SCHEMA_VERSION,
    Store,
    StoreError,
    StoreWriteError,
)

resource = pytest.importorskip("resource")  # POSIX only
pytestmark = pytest.mark.skipif(
    sys.platform == "win32" or "fork" not in mp.get_all_start_methods(),
    reason="needs fork, POSIX signals and resource limits",
)

# Forked children inherit the imported modules, so they start in milliseconds.
CTX = mp.get_context("fork")
STATEMENTS = [s.strip() for s in _SCHEMA.split(";") if s.strip()]
REPO = Path(__file__).resolve().parents[1]


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def header(path: Path) -> bytes:
    with open(path, "rb") as f:
        return f.read(100)


def is_wal(path: Path) -> bool:
    return header(path)[18:20] == b"\x02\x02"


def sidecars(path: Path) -> set[str]:
    return {p.name for p in path.parent.glob(path.name + "-*")}


def save_rows(store: Store, mask: str, n: int, start: int = 0, fp: str = "fp") -> None:
    """Store n policies x 2 rollouts (one task, so one transaction)."""
    store.register(fp, "test", {"n": 1})
    store.save(
        fp, mask, range(start, start + n), [0, 1], np.arange(2.0 * n).reshape(n, 2)
    )


def check_usable(path: Path) -> int:
    """Open the store, check it is ours and works; how many rollouts it held.

    The check writes 6 rollouts of its own (under another fingerprint, not counted).
    """
    with Store(path) as store:
        before = store.count() - store.count("check")
        save_rows(store, "check", 3, fp="check")
        returns, _ = store.load("check", "check", 3, 2)
        assert not np.isnan(returns).any()
        assert store.count("check") == 6
        after = store.count() - store.count("check")
    db = sqlite3.connect(path)
    try:
        assert db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
        assert db.execute("SELECT value FROM meta WHERE key='schema'").fetchone() == (
            str(SCHEMA_VERSION),
        )
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    finally:
        db.close()
    assert after == before
    return before


def run_child(target, *args, timeout: float = 20.0) -> None:
    p = CTX.Process(target=target, args=args)
    p.start()
    p.join(timeout)
    if p.is_alive():
        p.kill()
        p.join()
        pytest.fail(f"{target.__name__} hung")


def _die_now() -> None:
    # What SIGKILL does: nothing is closed, rolled back or checkpointed.
    os.kill(os.getpid(), signal.SIGKILL)


# -- a file holding tscobs' own (empty) schema -----------------------------------------


def _old_style_creation_killed(path: str, n_tables: int) -> None:
    """What the old Store did (each step its own transaction), killed part way."""
    db = sqlite3.connect(path)
    db.execute("PRAGMA journal_mode=WAL")
    db.execute(f"PRAGMA application_id={APPLICATION_ID}")
    for statement in STATEMENTS[:n_tables]:
        db.execute(statement)
    db.commit()
    _die_now()


@pytest.mark.parametrize("wal", [False, True])
@pytest.mark.parametrize("n_tables", [1, 2, len(STATEMENTS)])
def test_a_file_with_only_tscobs_empty_schema_opens_as_a_store(tmp_path, n_tables, wal):
    path = tmp_path / "half.sqlite"
    db = sqlite3.connect(path)
    if wal:
        db.execute("PRAGMA journal_mode=WAL")
    for statement in STATEMENTS[:n_tables]:  # no application id, no meta row
        db.execute(statement)
    db.commit()
    db.close()
    assert header(path)[68:72] == b"\0\0\0\0"
    assert check_usable(path) == 0


@pytest.mark.parametrize("n_tables", [0, 2, len(STATEMENTS)])
def test_a_store_left_by_an_old_creation_killed_midway_opens(tmp_path, n_tables):
    path = tmp_path / "killed.sqlite"
    run_child(_old_style_creation_killed, str(path), n_tables)
    # The bricking state: the id and the tables are only in the WAL, not in the file.
    assert (tmp_path / "killed.sqlite-wal").exists()
    assert header(path)[68:72] == b"\0\0\0\0"
    assert check_usable(path) == 0


def test_tscobs_tables_next_to_a_foreign_one_are_refused(tmp_path):
    path = tmp_path / "mixed.sqlite"
    db = sqlite3.connect(path)
    for statement in STATEMENTS:
        db.execute(statement)
    db.execute("CREATE TABLE invoices (id INTEGER)")
    db.commit()
    db.close()
    before = digest(path)
    with pytest.raises(StoreError, match=r"another application.*invoices"):
        Store(path)
    assert digest(path) == before


# -- concurrent creators ---------------------------------------------------------------


def _create_and_write(path: str, index: int, barrier, results) -> None:
    try:
        barrier.wait(10)
        with Store(path) as store:
            save_rows(store, "race", 1, start=index)
        results.put((index, "ok"))
    except BaseException as error:  # reported to the test, whatever it is
        results.put((index, f"{type(error).__name__}: {error}"))


@pytest.mark.slow
@pytest.mark.parametrize("start", ["missing", "empty file", "new folder"])
def test_processes_creating_the_same_store_at_once_all_succeed(tmp_path, start):
    n = 6
    for trial in range(4):
        path = tmp_path / f"t{trial}" / "new.sqlite"
        if start != "new folder":
            path.parent.mkdir()
        if start == "empty file":
            path.touch()
        barrier, results = CTX.Barrier(n), CTX.Queue()
        procs = [
            CTX.Process(target=_create_and_write, args=(str(path), i, barrier, results))
            for i in range(n)
        ]
        for p in procs:
            p.start()
        outcomes = dict(results.get(timeout=60) for _ in procs)
        for p in procs:
            p.join(10)
        assert outcomes == dict.fromkeys(range(n), "ok"), outcomes
        assert check_usable(path) == 2 * n


# -- SIGINT, then SIGKILL, while a store is created ------------------------------------


def _create_until_killed(path: str, ready, go) -> None:
    ready.set()
    try:
        go.wait(10)
        batch = 0
        while True:
            with Store(path) as store:
                save_rows(store, f"m{batch}", 5)
            batch += 1
    except KeyboardInterrupt:
        pass  # the CLI's way: close what is open and leave


@pytest.mark.slow
def test_a_creation_interrupted_at_any_point_leaves_a_usable_store(tmp_path):
    shared = tmp_path / "shared.sqlite"
    delays = [0, 0, 0.0002, 0.0005, 0.001, 0.002, 0.003, 0.005, 0.008, 0.012, 0.02]
    for i, delay in enumerate(delays):
        for path in (tmp_path / f"new{i}.sqlite", shared):
            ready, go = CTX.Event(), CTX.Event()
            p = CTX.Process(target=_create_until_killed, args=(str(path), ready, go))
            p.start()
            assert ready.wait(10)
            go.set()
            time.sleep(delay)
            os.kill(p.pid, signal.SIGINT)
            time.sleep(delay / 2)
            os.kill(p.pid, signal.SIGKILL)
            p.join(10)
            count = check_usable(path)
            assert count % 10 == 0  # whole tasks (5 policies x 2 rollouts) or none


# -- damaged, foreign and newer files --------------------------------------------------


def _store_with_rows(path: Path, n: int = 400) -> None:
    with Store(path) as store:
        save_rows(store, "x", n)


def _random_bytes(path: Path) -> None:
    path.write_bytes(np.random.default_rng(0).bytes(8192))


def _one_byte(path: Path) -> None:
    path.write_bytes(b"x")


def _sqlite_magic_then_garbage(path: Path) -> None:
    path.write_bytes(b"SQLite format 3\0" + np.random.default_rng(1).bytes(8192))


def _truncated(path: Path) -> None:
    _store_with_rows(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _truncated_tiny(path: Path) -> None:
    _store_with_rows(path)
    path.write_bytes(path.read_bytes()[:200] + b"\0" * 500)


def _page_overwritten(path: Path) -> None:
    _store_with_rows(path)
    data = bytearray(path.read_bytes())
    middle = (len(data) // 4096 // 2) * 4096
    data[middle : middle + 4096] = np.random.default_rng(2).bytes(4096)
    path.write_bytes(bytes(data))


def _foreign_tables(path: Path, wal: bool = False) -> None:
    db = sqlite3.connect(path)
    if wal:
        db.execute("PRAGMA journal_mode=WAL")
    db.execute("CREATE TABLE invoices (id INTEGER)")
    db.commit()
    db.close()


def _foreign_tables_wal(path: Path) -> None:
    _foreign_tables(path, wal=True)


def _foreign_id(path: Path) -> None:
    db = sqlite3.connect(path)
    db.execute("PRAGMA application_id=1234")
    db.execute("CREATE TABLE t (x)")
    db.commit()
    db.close()


def _schema_value(value: str, wal: bool) -> object:
    def build(path: Path) -> None:
        _store_with_rows(path, 20)
        db = sqlite3.connect(path)
        if not wal:
            db.execute("PRAGMA journal_mode=DELETE")
        db.execute("UPDATE meta SET value=? WHERE key='schema'", (value,))
        db.commit()
        db.close()
        assert is_wal(path) == wal

    return build


DAMAGED = {
    "random bytes": (_random_bytes, r"not a tscobs store \(not an SQLite database\)"),
    "one byte": (_one_byte, r"not a tscobs store \(not an SQLite database\)"),
    "magic, then garbage": (_sqlite_magic_then_garbage, "is a damaged SQLite"),
    "truncated": (_truncated, "is a damaged SQLite"),
    "truncated to 700 bytes": (_truncated_tiny, "is a damaged SQLite"),
    "a page overwritten": (_page_overwritten, "damaged"),
    "another application's tables": (
        _foreign_tables,
        r"SQLite database of another application \(tables: invoices\)",
    ),
    "another application's tables, WAL": (
        _foreign_tables_wal,
        r"SQLite database of another application \(tables: invoices\)",
    ),
    "another application id": (_foreign_id, r"application id 0x4d2"),
    "a newer schema": (_schema_value("2", wal=True), r"newer tscobs \(schema 2\)"),
    "a newer schema, not WAL": (
        _schema_value("7", wal=False),
        r"newer tscobs \(schema 7\); upgrade tscobs",
    ),
    "an unreadable schema version": (
        _schema_value("banana", wal=False),
        "unreadable schema version 'banana'",
    ),
}


@pytest.mark.parametrize("case", list(DAMAGED))
def test_a_bad_file_is_refused_in_one_line_and_left_byte_for_byte(tmp_path, case):
    build, message = DAMAGED[case]
    path = tmp_path / "bad.sqlite"
    build(path)
    assert not sidecars(path)  # every builder closed what it opened
    before, wal = digest(path), is_wal(path)
    for _ in range(2):  # refused again, the same way
        with pytest.raises(StoreError, match=message) as refused:
            Store(path)
        assert "\n" not in str(refused.value)
        assert not isinstance(refused.value, StoreWriteError)
        assert digest(path) == before
        assert is_wal(path) == wal  # a refused rollback-journal file stays one
        assert not sidecars(path) - {"bad.sqlite-wal", "bad.sqlite-shm"}
        for name in sidecars(path):  # what a WAL reader leaves: empty, or an index
            assert name.endswith("-shm") or (tmp_path / name).stat().st_size == 0


@pytest.mark.parametrize("case", ["random bytes", "a newer schema, not WAL"])
def test_the_cli_refuses_a_bad_file_in_one_line(tmp_path, capsys, case):
    build, message = DAMAGED[case]
    path = tmp_path / "bad.sqlite"
    build(path)
    before = digest(path)
    args = ["evaluate", "gridworld", "-m", "x", "--policies", "5", "--db", str(path)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("tscobs: error: ") and err.count("\n") == 1
    assert re.search(message, err)
    assert digest(path) == before


# -- interrupted rollback-journal writes (hot journals) --------------------------------


def _write_interrupted(path: str, sql: str) -> None:
    """Start a big write in rollback-journal mode and die with it half on disk."""
    db = sqlite3.connect(path, isolation_level=None)
    db.execute("PRAGMA cache_size=2")  # spill changed pages into the file early
    db.execute("BEGIN")
    for statement in sql.split(";"):
        db.execute(statement)
    _die_now()


BIG_INSERT = (
    "CREATE TABLE IF NOT EXISTS junk (x);"
    "INSERT INTO junk SELECT randomblob(500) FROM "
    "(WITH RECURSIVE c(i) AS (SELECT 1 UNION ALL SELECT i+1 FROM c WHERE i<400) "
    "SELECT i FROM c)"
)


def test_an_interrupted_write_to_an_empty_file_is_rolled_back_and_the_file_used(
    tmp_path,
):
    path = tmp_path / "fresh.sqlite"
    run_child(_write_interrupted, str(path), BIG_INSERT)
    assert (tmp_path / "fresh.sqlite-journal").exists()
    assert check_usable(path) == 0
    db = sqlite3.connect(path)
    tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master")}
    db.close()
    assert "junk" not in tables


def test_an_interrupted_write_of_another_program_is_refused_and_left_alone(tmp_path):
    path = tmp_path / "theirs.sqlite"
    _foreign_tables(path)
    run_child(_write_interrupted, str(path), BIG_INSERT)
    journal = tmp_path / "theirs.sqlite-journal"
    assert journal.exists()
    before, journal_before = digest(path), digest(journal)
    with pytest.raises(StoreError, match="interrupted write of another program"):
        Store(path)
    assert digest(path) == before and digest(journal) == journal_before


def test_an_interrupted_write_to_a_rollback_journal_store_is_rolled_back(tmp_path):
    path = tmp_path / "ours.sqlite"
    _store_with_rows(path, 50)
    db = sqlite3.connect(path)
    db.execute("PRAGMA journal_mode=DELETE")
    db.close()
    run_child(_write_interrupted, str(path), BIG_INSERT)
    assert (tmp_path / "ours.sqlite-journal").exists()
    assert check_usable(path) == 100


# -- a full disk -----------------------------------------------------------------------


def _limit_file_size(limit: int) -> None:
    # Python ignores SIGXFSZ already; without that the process would be killed.
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))


def _save_until_full(path: str, limit: int, results) -> None:
    _limit_file_size(limit)
    saved = 0
    try:
        with Store(path) as store:
            for batch in range(10_000):
                save_rows(store, f"m{batch}", 20)
                saved += 1
        results.put((saved, "no error", ""))
    except BaseException as error:
        results.put((saved, type(error).__name__, str(error)))


def _check_disk_full(kind: str, text: str) -> None:
    assert kind == "StoreWriteError", text
    assert issubclass(StoreWriteError, TscobsError)
    assert "\n" not in text and "not a usable" not in text
    assert text.startswith("could not write to the store ")
    assert "what was stored before is kept" in text and "resumes" in text


@pytest.mark.parametrize("room", [50_000, 400_000])
def test_a_full_disk_while_saving_keeps_what_was_stored(tmp_path, room):
    path = tmp_path / "full.sqlite"
    _store_with_rows(path, 100)
    limit = path.stat().st_size + room
    results = CTX.Queue()
    run_child(_save_until_full, str(path), limit, results)
    saved, kind, text = results.get(timeout=5)
    _check_disk_full(kind, text)
    assert saved >= 1
    # Everything saved before the failure is there; the failed batch is not.
    assert check_usable(path) == 200 + 40 * saved


def _open_new_store(path: str, limit: int, results) -> None:
    _limit_file_size(limit)
    try:
        Store(path).close()
        results.put(("no error", ""))
    except BaseException as error:
        results.put((type(error).__name__, str(error)))


def test_a_full_disk_while_creating_a_store_is_said_so_and_leaves_no_brick(tmp_path):
    path = tmp_path / "new.sqlite"
    results = CTX.Queue()
    run_child(_open_new_store, str(path), 6000, results)
    _check_disk_full(*results.get(timeout=5))
    assert check_usable(path) == 0  # once there is room, the same path works


def _cli_until_full(path: str, limit: int, results) -> None:
    _limit_file_size(limit)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(
            [
                *("evaluate", "gridworld", "-m", "x", "--policies", "400"),
                *("--rollouts", "2", "--batch-size", "10", "-q", "--db", path),
            ]
        )
    results.put((code, err.getvalue()))


def test_the_cli_says_the_disk_is_full_in_one_line_and_resumes(tmp_path):
    path = tmp_path / "cli.sqlite"
    results = CTX.Queue()
    run_child(_cli_until_full, str(path), 60_000, results, timeout=60)
    code, err = results.get(timeout=5)
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith("tscobs: error: could not write to the store ")
    assert 0 < check_usable(path) < 800  # whole tasks were stored before
    # The same command, with room, completes the evaluation.
    run_child(_cli_until_full, str(path), 10**9, results, timeout=60)
    assert results.get(timeout=5) == (0, "")
    assert check_usable(path) == 800


# -- the committed stores --------------------------------------------------------------


def test_a_committed_store_opens_and_is_not_changed(tmp_path):
    original = REPO / "runs" / "ingolstadt7_quick.sqlite"
    if not original.exists():
        pytest.skip("runs/ingolstadt7_quick.sqlite is not in this checkout")
    path = tmp_path / "copy.sqlite"
    shutil.copyfile(original, path)
    before = digest(path)
    with Store(path) as store:
        assert store.count() > 0
        assert len(store.tables()["rollouts"]) == store.count()
    assert digest(path) == before
    assert not sidecars(path)


def test_each_study_gets_its_own_default_store(tmp_path, monkeypatch, capsys):
    from tscobs.cli import main
    from tscobs.store import default_path

    monkeypatch.delenv("TSCOBS_DB")
    monkeypatch.setenv("HOME", str(tmp_path))
    cache = tmp_path / ".cache" / "tscobs"
    assert default_path("gridworld") == cache / "gridworld.sqlite"
    assert default_path("paddle-hard") == cache / "paddle-hard.sqlite"
    assert default_path("a/b c") == cache / "a_b_c.sqlite"
    args = ["--policies", "20", "--rollouts", "1", "--executor", "serial", "-q"]
    assert main(["evaluate", "gridworld", "-m", "x", *args]) == 0
    assert main(["evaluate", "planted", "-m", "a", *args]) == 0
    assert sorted(p.name for p in cache.glob("*.sqlite")) == [
        "gridworld.sqlite",
        "planted.sqlite",
    ]
    # export without --db cannot guess among several: it says so, naming them.
    capsys.readouterr()
    assert main(["export", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "gridworld.sqlite" in err and "--db" in err
    # The shared store of earlier versions keeps serving a study without its own.
    (cache / "gridworld.sqlite").unlink()
    (cache / "results.sqlite").write_bytes((cache / "planted.sqlite").read_bytes())
    assert default_path("gridworld") == cache / "results.sqlite"
    assert default_path("planted") == cache / "planted.sqlite"
