"""The package's layers, checked on its source (issue 31).

Every module of ``tscobs/`` is parsed (nothing is imported) and each import in it read,
those inside functions and ``TYPE_CHECKING`` blocks too:

- no import cycle between the top-level modules and subpackages of ``tscobs`` (each
  one a node; ``tscobs/__init__.py`` is the node ``tscobs``);
- no module under ``tscobs/envs`` imports the engine: an env knows nothing of
  statistics, budgets, evaluators, searches, stores, runners or what is built on them;
- no module imports a private name (``from x import _y``) from another;
- no module is over 1,000 lines (over 600 is a warning: does its meaning split?).
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "tscobs"
MAX_LINES = 600
HARD_MAX_LINES = 1000
ENGINE = frozenset(
    {
        "budget",
        "cli",
        "evaluation",
        "evaluator",
        "executors",
        "intervals",
        "plots",
        "power",
        "report",
        "search",
        "sequential",
        "stats",
        "store",
        "studies",
        "tails",
        "tasks",
        "train",
        "validity",
    }
)
"""What an env may not import: the engine and everything built on it."""


@dataclass(frozen=True)
class Import:
    """One imported module (or name) and where the import is."""

    module: str  # the importing module, e.g. tscobs.envs.tsc.traffic_env
    target: str  # the module imported, e.g. tscobs.stats
    line: int
    source: str = ""  # a ``from`` import's module
    names: tuple[str, ...] = ()  # and the names it imports

    @property
    def where(self) -> str:
        return f"{self.module}:{self.line}"


@cache
def modules() -> dict[str, Path]:
    """Each module of the package by its dotted name."""
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


def _base(module: str, path: Path, node: ast.ImportFrom) -> str:
    """The module a ``from`` import names, relative imports resolved."""
    if not node.level:
        return node.module or ""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    parts = package.split(".")
    parts = parts[: len(parts) - (node.level - 1)]
    return ".".join([*parts, *([node.module] if node.module else [])])


@cache
def imports() -> tuple[Import, ...]:
    """Every import of every module of the package."""
    known = modules()
    found = []
    for module, path in known.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                found += [Import(module, a.name, node.lineno) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _base(module, path, node)
                names = tuple(a.name for a in node.names)
                # from package import submodule: the submodule is what is imported.
                subs = [f"{base}.{n}" for n in names if f"{base}.{n}" in known]
                for target in subs or [base]:
                    found.append(Import(module, target, node.lineno, base, names))
    return tuple(found)


def node(module: str) -> str | None:
    """The top-level part of tscobs a module belongs to (None: not tscobs)."""
    parts = module.split(".")
    if parts[0] != "tscobs":
        return None
    return parts[1] if len(parts) > 1 else "tscobs"


def _cycles(edges: dict[str, set[str]]) -> Iterator[list[str]]:
    """The strongly connected components of more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()

    def visit(v: str) -> Iterator[list[str]]:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                yield from visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                yield sorted(component)

    nodes = sorted(set(edges) | {w for ws in edges.values() for w in ws})
    for v in nodes:
        if v not in index:
            yield from visit(v)


def test_the_parser_sees_the_package():
    # A guard for the tests below: they check something only if they see the imports.
    assert {"tscobs", "tscobs.cli", "tscobs.envs.tsc.observations"} <= set(modules())
    targets = {(i.module, i.target) for i in imports()}
    assert ("tscobs.studies.costs", "tscobs.stats") in targets
    assert ("tscobs.report", "tscobs.report.records") in targets  # a from import
    assert ("tscobs.cli.common", "tscobs.problems.registry") in targets  # in a def
    assert list(_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}})) == [
        ["a", "b", "c"]
    ]


def test_no_import_cycle_between_the_packages():
    edges: dict[str, set[str]] = {}
    where: dict[tuple[str, str], list[str]] = {}
    for i in imports():
        a, b = node(i.module), node(i.target)
        if b is None or a == b:
            continue
        assert a is not None
        edges.setdefault(a, set()).add(b)
        where.setdefault((a, b), []).append(f"{i.where} imports {i.target}")
    found = []
    for component in _cycles(edges):
        lines = [
            f"  {a} -> {b}: {where[a, b][0]}"
            for a in component
            for b in component
            if (a, b) in where
        ]
        found.append(" <-> ".join(component) + "\n" + "\n".join(lines))
    assert not found, "import cycles between packages:\n" + "\n".join(found)


def test_no_env_imports_the_engine():
    wrong = [
        f"{i.where} imports {i.target}"
        for i in imports()
        if i.module.startswith("tscobs.envs") and node(i.target) in ENGINE
    ]
    assert not wrong, "an env imports the engine:\n" + "\n".join(wrong)


def test_no_private_name_is_imported_from_another_module():
    wrong = sorted(
        {
            f"{i.where} imports {name} from {i.source}"
            for i in imports()
            for name in i.names
            if name.startswith("_") and not name.startswith("__")
        }
    )
    assert not wrong, "private names imported across modules:\n" + "\n".join(wrong)


def test_long_modules_are_a_warning_sign_not_a_failure():
    # Issue 43: a module is split where its meaning splits, never to pass a number.
    # Over MAX_LINES is a warning in the test summary, for a reader to look at; only a
    # module past HARD_MAX_LINES, which cannot hold one meaning, fails.
    import warnings

    long = {
        name: n
        for name, path in modules().items()
        if (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_LINES
    }
    for name, n in sorted(long.items()):
        warnings.warn(f"{name} has {n} lines: does its meaning split?", stacklevel=1)
    huge = {name: n for name, n in long.items() if n > HARD_MAX_LINES}
    assert not huge, f"modules over {HARD_MAX_LINES} lines: {huge}"


def test_a_lazy_name_may_not_be_a_submodule(tmp_path, monkeypatch):
    # The import system sets a package's attribute to each submodule it loads, which
    # would replace a lazy name of the same (tscobs.evaluate once): refused at once.
    import importlib
    import sys

    import pytest

    from tscobs.lazy import lazy_names

    package = tmp_path / "lazy_clash"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "thing.py").write_text("def thing():\n    return 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    # Set in sys.modules through monkeypatch, so that it is gone after the test.
    clash = importlib.import_module("lazy_clash")
    monkeypatch.setitem(sys.modules, "lazy_clash", clash)
    with pytest.raises(ValueError, match="both a lazy name and a submodule"):
        lazy_names("lazy_clash", {"thing": "lazy_clash.thing"})
    lazy_names("lazy_clash", {"other": "lazy_clash.thing"})  # another name is fine
