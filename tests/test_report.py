"""tscobs report: one self-contained HTML page per recorded search (issue 19, item 2).

The pages are parsed with html.parser (structure, tables, every image a decodable
base64 PNG, nothing loaded from elsewhere, text escaped); where chromium is on PATH a
headless browser also renders one (skipped otherwise).
"""

from __future__ import annotations

import base64
import hashlib
import shutil
import sqlite3
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

import tscobs
from tscobs import Budget, ClimbRule, Runtime
from tscobs.cli import main
from tscobs.errors import SettingsError, StoreError
from tscobs.report import ReportInputs, build_report, recorded_searches
from tscobs.store import Store

ROOT = Path(__file__).resolve().parents[1]
SOFTMAX50 = ROOT / "runs" / "ingolstadt7_softmax50.sqlite"
PNG = b"\x89PNG\r\n\x1a\n"


class Page(HTMLParser):
    """What the checks need of a page: tags, texts, titles and images."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.tags: list[str] = []
        self.texts: list[str] = []
        self.title = ""
        self.images: list[dict[str, str | None]] = []
        self.links: list[str] = []
        self._in_title = False
        self.feed(text)
        self.close()

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        attributes = dict(attrs)
        if tag == "title":
            self._in_title = True
        if tag == "img":
            self.images.append(attributes)
        for name in ("src", "href"):
            if attributes.get(name) and tag != "img":
                self.links.append(str(attributes[name]))

    def handle_endtag(self, tag):
        if tag == "title":
            self._in_title = False

    def handle_data(self, data):
        if self._in_title:
            self.title += data
        self.texts.append(data)

    @property
    def text(self) -> str:
        return " ".join(self.texts)


def _check_page(text: str) -> Page:
    assert text.startswith("<!DOCTYPE html>")
    page = Page(text)
    assert page.title.startswith("tscobs report: ")
    assert page.tags.count("h1") == 1
    assert page.tags.count("table") >= 3
    assert page.images, "a report draws the tails"
    for image in page.images:
        src = str(image.get("src"))
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1], validate=True).startswith(PNG)
        assert image.get("alt")
    # Self-contained: no script, stylesheet link, frame or remote address.
    assert not {"script", "link", "iframe", "object"} & set(page.tags)
    assert page.links == []
    assert "http://" not in text and "https://" not in text
    return page


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def grid_store(tmp_path_factory):
    # A quick grid-world search; the odd name checks that the path is escaped.
    path = tmp_path_factory.mktemp("grid") / 'a<b>&"c.sqlite'
    problem = tscobs.make_problem("gridworld")
    tscobs.hill_climb(
        problem,
        "all",
        Budget(n_policies=200, n_rollouts=2),
        runtime=Runtime(store=path),
    )
    return path


def test_grid_world_report(grid_store):
    before = _digest(grid_store)
    text = build_report(grid_store)
    page = _check_page(text)
    assert page.title == "tscobs report: gridworld, search 1"
    assert "x+y" in page.text
    assert 'a<b>&"c' not in text  # the store's name is escaped text, not a tag
    assert 'a<b>&"c.sqlite' in page.text
    assert "a&lt;b&gt;&amp;&quot;c.sqlite" in text
    assert 'class="warning"' not in text  # the replay follows the recorded path
    # Not a traffic problem: no sensor bill; nothing written to the store.
    assert "cheapest adequate" not in page.text
    assert _digest(grid_store) == before
    assert len(recorded_searches(grid_store)) == 1


@pytest.fixture(scope="module")
def fixed_grid_store(tmp_path_factory):
    # A fixed-design search: every mask at the full budget.
    path = tmp_path_factory.mktemp("fixed") / "grid.sqlite"
    problem = tscobs.make_problem("gridworld")
    tscobs.hill_climb(
        problem,
        "all",
        Budget(n_policies=200, n_rollouts=2),
        ClimbRule(design="fixed"),
        Runtime(store=path),
    )
    return path


def test_grid_world_report_with_training_runs(fixed_grid_store):
    runs = [ROOT / "runs/validity/gridworld"]  # a folder of run directories
    page = Page(
        build_report(fixed_grid_store, inputs=ReportInputs(runs), figures=False)
    )
    assert "Training confirmation" in page.text
    assert "x+y (dqn) [dqn-110]" in page.text and "(the chosen mask)" in page.text
    assert "fixed, best" in page.text
    assert page.images == []


def test_runs_of_another_configuration_are_refused_or_left_out(
    fixed_grid_store, tmp_path
):
    # Training runs of a 4 x 4 grid world were shown as the confirmation and the
    # validity of a search on the 10 x 10 one, without a word.
    from tscobs.errors import RunError
    from tscobs.validity import StudyRuns, train_study

    small = tscobs.make_problem("gridworld", {"size": 4, "horizon": 6})  # the runs' own
    masks = [small.space.mask(m) for m in ("x", "x+y")]
    options = {"size": 4, "horizon": 6}
    train_study(
        small,
        StudyRuns(
            masks,
            ["dqn"],
            tmp_path / "small",
            seeds=(0,),
            episodes=3,
            problem_name="gridworld",
            options=options,
        ),
    )
    with pytest.raises(RunError, match=r"config\.size is 4, not 10"):
        small = ReportInputs(validity=tmp_path / "small")
        build_report(fixed_grid_store, inputs=small, figures=False)
    with pytest.raises(RunError, match="another configuration"):
        one = ReportInputs(runs=[tmp_path / "small" / "dqn-110"])
        build_report(fixed_grid_store, inputs=one, figures=False)
    page = Page(
        build_report(
            fixed_grid_store, inputs=ReportInputs([tmp_path / "small"]), figures=False
        )
    )
    assert "2 run(s) of this problem with another configuration were left out" in (
        page.text
    )
    assert "No training run of this problem was found" in page.text


@pytest.mark.slow
def test_validity_numbers(grid_store):
    study = ReportInputs(validity=ROOT / "runs/validity/gridworld")
    text = build_report(grid_store, inputs=study, figures=False)
    page = Page(text)
    assert "Validity" in page.text
    assert "dqn: 8 masks trained for 200 episodes" in page.text
    assert "ppo: 8 masks trained for 1000 episodes" in page.text
    assert "trained rank: 1 of 8" in page.text  # x+y is the best trained mask


@pytest.mark.slow
def test_softmax50_store_report(tmp_path):
    # The committed store is only copied: reading SQLite in WAL mode may add files.
    before = _digest(SOFTMAX50)
    store = tmp_path / "softmax50.sqlite"
    shutil.copyfile(SOFTMAX50, store)
    runs = ReportInputs([ROOT / "runs/train"])
    text = build_report(store, search=1, inputs=runs, figures=True)
    page = _check_page(text)
    assert page.title == "tscobs report: ingolstadt7, search 1"
    words = page.text
    # The recorded climb (Welch, no correction): one move, dropping wait.
    assert "welch, none correction" in words
    assert "phase+approach+queue+speed" in words
    assert "0.01364" in words
    assert 'class="warning"' not in text
    # The sensor bill at the default costs: radar (3) instead of the camera (4).
    assert "The cheapest adequate mask" in words
    assert "radar, cost 3 per approach" in words
    # The training runs of ingolstadt7 only (not Paddle's), IDQN and IPPO.
    assert "ingolstadt7-11011-dqn" in words and "ingolstadt7-11111-ppo" in words
    assert "paddle" not in words
    assert len(page.images) == 3  # two steps' tails and the training curves
    assert _digest(SOFTMAX50) == before
    assert [s.id for s in recorded_searches(store)] == [1, 2]


def test_a_store_made_now_replays_its_problem_by_its_record(tmp_path, monkeypatch):
    import tscobs.report.records as records

    path = tmp_path / "grid.sqlite"
    problem = tscobs.make_problem("gridworld", {"size": "6", "policy": "linear"})
    tscobs.hill_climb(
        problem,
        "all",
        Budget(n_policies=100, n_rollouts=1),
        runtime=Runtime(store=path),
    )
    (record,) = recorded_searches(path)
    assert record.recipe == {
        "name": "gridworld",
        "options": {"size": 6, "policy": "linear"},
    }
    # Rebuilt from the recipe alone: the old matching by names is not tried.
    monkeypatch.setattr(records, "_match", lambda record: pytest.fail("matched"))
    assert "tscobs report: gridworld, search 1" in build_report(path, figures=False)


def test_a_store_without_recipes_still_reports_and_gets_them_when_written(
    tmp_path, grid_store
):
    # An earlier version's store: no recipes table. The problem is found by its name
    # and recorded configuration, and opening the store to read does not add one.
    old = tmp_path / "old.sqlite"
    shutil.copyfile(grid_store, old)
    with sqlite3.connect(old) as db:
        db.execute("DROP TABLE recipes")
    db.close()
    assert recorded_searches(old)[0].recipe is None
    assert "tscobs report: gridworld, search 1" in build_report(old, figures=False)
    tables = "SELECT name FROM sqlite_master WHERE type='table'"
    with sqlite3.connect(old) as db:
        assert "recipes" not in {r[0] for r in db.execute(tables)}
    db.close()
    # Evaluating into it again (a writer) adds the table and records the recipe.
    problem = tscobs.make_problem("gridworld")
    tscobs.hill_climb(
        problem, "all", Budget(n_policies=200, n_rollouts=2), runtime=Runtime(store=old)
    )
    assert recorded_searches(old)[-1].recipe == {"name": "gridworld", "options": {}}


def test_a_store_without_searches_and_a_missing_search(tmp_path, fixed_grid_store):
    empty = tmp_path / "empty.sqlite"
    Store(empty).close()
    with pytest.raises(StoreError, match="holds no recorded search"):
        build_report(empty)
    with pytest.raises(StoreError, match="no result store"):
        build_report(tmp_path / "missing.sqlite")
    with pytest.raises(SettingsError, match="has no search 3; its searches: 1"):
        build_report(fixed_grid_store, search=3)


def test_the_old_keywords_warn_and_give_the_same_page(fixed_grid_store):
    # build_report(db, runs=..., validity=..., costs=...) works for one release.
    study = ROOT / "runs/validity/gridworld"  # a folder of run directories
    inputs = ReportInputs([study], study)
    new = build_report(fixed_grid_store, inputs=inputs, figures=False)
    assert "Training confirmation" in new and "Validity" in new
    with pytest.warns(DeprecationWarning, match=r"inputs=ReportInputs\(") as record:
        old = build_report(
            fixed_grid_store, runs=[study], validity=study, figures=False
        )
    assert record[0].filename == __file__  # the caller's line
    assert old == new
    with pytest.raises(TypeError, match="unexpected keyword argument 'run'"):
        build_report(fixed_grid_store, run=[study])


def test_a_problem_defined_in_python_is_given(tmp_path):
    path = tmp_path / "planted.sqlite"
    problem = tscobs.make_problem("planted")
    tscobs.hill_climb(
        problem,
        "all",
        Budget(n_policies=100, n_rollouts=1),
        runtime=Runtime(store=path),
    )
    text = build_report(path, problem=problem, figures=False)
    assert "tscobs report: planted, search 1" in text
    other = tscobs.make_problem("gridworld")
    with pytest.raises(StoreError, match="was not made on problem gridworld"):
        build_report(path, problem=other)


def test_report_command(capsys, tmp_path, grid_store):
    out = tmp_path / "report.html"
    code = main(["report", "--db", str(grid_store), "--out", str(out)])
    assert code == 0
    assert capsys.readouterr().out.strip() == f"report written to {out}"
    _check_page(out.read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--db", "{tmp}/missing.sqlite"], "no result store at"),
        (["--db", "{empty}"], "holds no recorded search"),
        (["--db", "{grid}", "--search", "9"], "has no search 9"),
        (["--db", "{grid}", "--runs", "{tmp}/nothing"], "does not exist"),
        (["--db", "{text}"], "not an SQLite database"),
        (["--db", "{foreign}"], "of another application"),
    ],
)
def test_report_bad_input(capsys, tmp_path, grid_store, args, message):
    empty = tmp_path / "empty.sqlite"
    Store(empty).close()
    (tmp_path / "notes.txt").write_text("not a store\n" * 50)
    foreign = sqlite3.connect(tmp_path / "foreign.sqlite")
    foreign.execute("CREATE TABLE t (x)")
    foreign.close()
    names = {
        "tmp": tmp_path,
        "empty": empty,
        "grid": grid_store,
        "text": tmp_path / "notes.txt",
        "foreign": tmp_path / "foreign.sqlite",
    }
    out = tmp_path / "report.html"
    args = [a.format(**names) for a in args]
    code = main(["report", *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and message in err
    assert "Traceback" not in err
    assert not out.exists()


def test_report_refuses_to_overwrite_the_store(capsys, grid_store):
    before = _digest(grid_store)
    code = main(["report", "--db", str(grid_store), "--out", str(grid_store)])
    assert code == 2
    assert "is the result store" in capsys.readouterr().err
    assert _digest(grid_store) == before


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("chromium") is None, reason="no chromium on PATH")
def test_a_headless_browser_renders_the_page(tmp_path, grid_store):
    from PIL import Image

    page = tmp_path / "report.html"
    page.write_text(build_report(grid_store), encoding="utf-8")
    shot = tmp_path / "shot.png"
    common = ["chromium", "--headless", "--no-sandbox", "--disable-gpu"]
    subprocess.run(
        [*common, "--window-size=1200,2400", f"--screenshot={shot}", page.as_uri()],
        check=True,
        capture_output=True,
        timeout=120,
    )
    dom = subprocess.run(
        [*common, "--dump-dom", page.as_uri()],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    assert "<title>tscobs report: gridworld, search 1</title>" in dom
    with Image.open(shot) as image:
        gray = image.convert("L")
        low, high = gray.getextrema()
        assert gray.size == (1200, 2400)
        assert high - low > 100  # not blank: text and figures were drawn
        # Many distinct shades: the embedded figures decoded and were painted.
        assert len(gray.getcolors(maxcolors=256 * 256) or []) > 20


@pytest.mark.slow
def test_a_learner_aware_search_has_its_report_page(capsys, tmp_path):
    """The rungs, curves, Pareto front and cheapest mask of search --scorer train."""
    pytest.importorskip("torch")
    root = tmp_path / "halving"
    costs = tmp_path / "costs.yaml"
    costs.write_text(
        "sensors:\n  gps: {cost: 5, provides: [x, y]}\n"
        "  clock: {cost: 1, provides: [t]}\n"
    )
    args = ["search", "gridworld", "--scorer", "train", "--algo", "dqn", "-q"]
    args += ["--costs", str(costs)]
    args += ["--masks", "x+y", "--masks", "x", "--masks", "t", "--masks", "none"]
    args += ["--min-episodes", "3", "--max-episodes", "6", "--eta", "2"]
    args += ["--seeds", "2", "--objective", "cheapest", "--margin", "5"]
    args += ["--run-dir", str(root)]
    assert main(args) == 0, capsys.readouterr().err
    out = tmp_path / "page.html"
    code = main(["report", "--run-dir", str(root), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    page = out.read_text()
    if shutil.which("chromium") is not None:  # a real browser renders it
        dom = subprocess.run(
            [
                "chromium",
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--dump-dom",
                out.as_uri(),
            ],
            check=True,
            capture_output=True,
            text=True,
            timeout=120,
        ).stdout
        assert "learner-aware search</title>" in dom and dom.count("<img") == 2
    assert page.count("data:image/png;base64,") == 2  # curves and the Pareto front
    assert "Rung 1: 3 episodes" in page and "Rung 2: 6 episodes" in page
    assert "Pareto front" in page and "The cheapest adequate mask" in page
    assert "default on" not in page and "named with --scorer" in page
    assert "http://" not in page and "https://" not in page
    # Asking for it twice, or for a folder without a search, is one line and exit 2.
    code = main(["report", "--run-dir", str(root), "--db", "x", "--out", str(out)])
    assert code == 2 and "not both" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    code = main(["report", "--run-dir", str(tmp_path / "empty"), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "holds no learner-aware search" in err, err


def test_a_one_training_search_has_its_report_page(capsys, tmp_path):
    """The shared network's scores of every mask and its learning curve."""
    pytest.importorskip("torch")
    root = tmp_path / "oneshot"
    args = ["search", "gridworld", "--scorer", "oneshot", "--algo", "dqn", "-q"]
    args += ["--shared-episodes", "20", "--eval-episodes", "2"]
    assert main([*args, "--run-dir", str(root)]) == 0, capsys.readouterr().err
    out = tmp_path / "page.html"
    assert main(["report", "--run-dir", str(root), "--out", str(out)]) == 0
    page = out.read_text()
    assert "The shared network's scores" in page and page.count("<img") == 1
    assert page.count("<tr>") == 1 + 8  # a header and the grid world's 8 masks
    # Nothing was measured under sensor failures, and the page says so.
    assert '<h2>Under sensor failures</h2><p class="note">None measured' in page
