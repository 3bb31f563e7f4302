"""Every refusal comes before the first write, and no typo can hang a run (issue 44).

Each case below was reproduced on main: a journal file overwritten with a committed
transaction still in it, a traceback, a store changed before it was refused, a run
folder locked by a failed start, a size typo that ran for minutes, a training run's
folder taken for a study, and a traceback on SIGTERM.
"""

import sqlite3

import pytest

from tscobs.cli import main


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code, out, err, *words):
    assert code == 2 and out == "" and err.count("\n") == 1, (code, out, err)
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


def snapshot(folder):
    """Every file under ``folder``: its bytes and modification time."""
    return {
        p: (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


@pytest.fixture
def store(tmp_path, capsys):
    path = tmp_path / "s.db"
    code = main(
        [
            "search",
            "gridworld",
            "--policies",
            "40",
            "--rollouts",
            "1",
            "--db",
            str(path),
            "-q",
        ]
    )
    assert code == 0
    capsys.readouterr()
    return path


def _returns(path):
    with sqlite3.connect(path) as db:
        return db.execute("SELECT count(*), sum(return) FROM rollouts").fetchone()


@pytest.mark.parametrize("suffix", ["-wal", "-shm", "-journal"])
def test_a_stores_journal_files_are_the_store(capsys, tmp_path, store, suffix):
    # A committed transaction still in s.db-wal was lost when --out named it.
    before_returns = _returns(store)
    held = sqlite3.connect(store)
    try:
        held.execute("PRAGMA wal_autocheckpoint = 0")
        held.execute("UPDATE rollouts SET return = return + 100")
        held.commit()  # committed, and still only in the -wal
        assert (tmp_path / "s.db-wal").stat().st_size > 0
        before = snapshot(tmp_path)
        target = str(tmp_path / f"s.db{suffix}")
        one_line(
            *run(capsys, "report", "--db", str(store), "--out", target),
            "journal file",
            "give another path",
        )
        one_line(
            *run(
                capsys,
                "search",
                "gridworld",
                "--policies",
                "40",
                "--rollouts",
                "1",
                "-q",
                "--executor",
                "stored",
                "--db",
                str(store),
                "--csv",
                target,
            ),
            "journal file",
        )
        one_line(
            *run(
                capsys,
                "evaluate",
                "gridworld",
                "--mask",
                "x",
                "--policies",
                "40",
                "--rollouts",
                "1",
                "-q",
                "--db",
                str(store),
                "--csv",
                target,
            ),
            "journal file",
        )
        assert snapshot(tmp_path) == before
    finally:
        held.close()
    count, total = _returns(store)
    assert count == before_returns[0] and total == before_returns[1] + 100 * count


def test_a_journal_file_through_a_symbolic_link_is_the_store(capsys, tmp_path, store):
    # SQLite keeps a linked store's journals beside the file the link points to.
    link = tmp_path / "link" / "s.db"
    link.parent.mkdir()
    link.symlink_to(store)
    before = snapshot(tmp_path)
    one_line(
        *run(capsys, "report", "--db", str(link), "--out", str(tmp_path / "s.db-wal")),
        "journal file",
    )
    assert snapshot(tmp_path) == before
