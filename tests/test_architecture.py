"""The package's layers, checked on its source (issues 31 and 43).

Every module of ``tscobs/`` is parsed (nothing is imported) and each import in it read,
those inside functions and ``TYPE_CHECKING`` blocks too, and the names that
:func:`tscobs.lazy.lazy_names` and :func:`tscobs.lazy.moved` import on first use:

- no import cycle between the modules of any one package (each top-level module and
  subpackage of the package is a node, its ``__init__.py`` the package's own node);
- no module under ``tscobs/envs`` imports the engine: an env knows nothing of the
  folders of the engine's layer (:data:`ENGINE_FOLDERS`: the engine, the statistics,
  the store, the runners) nor of anything built on them, which is derived from the
  imports, not listed;
- no module under ``tscobs/envs`` imports by a computed name (``importlib``'s
  ``import_module``, ``__import__``), which the checks above could not read;
- no module imports a private name (``from x import _y``) from another, and no script
  in ``experiments/`` one of tscobs';
- nothing in the project uses an old module path that only forwards (issue 43);
- no module is over 1,000 lines (over 600 is a warning: does its meaning split?).

Each check is a function of a package's folder, and each is shown to catch a violation
planted in a package made for the test.
"""

from __future__ import annotations

import ast
import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tscobs"
MAX_LINES = 600
HARD_MAX_LINES = 1000
ENGINE_FOLDERS = ("engine", "stats", "store", "executors")
"""The folders of the engine's layer. The engine is these and every part of tscobs
that imports one of them, directly or through another part."""
KNOWN_CYCLES: frozenset[tuple[str, ...]] = frozenset()
"""Import cycles known and being opened: each the sorted modules of one cycle."""
LOADERS = ("lazy_names", "moved")
"""tscobs.lazy's functions that import modules named by strings, read as imports."""
COMPUTED = ("import_module", "__import__")
"""Imports by a computed name, which no reading of the source can follow."""


@dataclass(frozen=True)
class Import:
    """One imported module (or name) and where the import is."""

    module: str  # the importing module, e.g. tscobs.envs.tsc.traffic_env
    target: str  # the module imported, e.g. tscobs.stats
    line: int
    source: str = ""  # a ``from`` import's module
    names: tuple[str, ...] = ()  # and the names it imports
    via: str = ""  # the LOADERS function that imports it by name, if one does

    @property
    def where(self) -> str:
        return f"{self.module}:{self.line}"


@cache
def modules(package: Path = PACKAGE) -> dict[str, Path]:
    """Each module of the package in folder ``package`` by its dotted name."""
    found = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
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


def _called(node: ast.Call) -> str:
    """The name of the function a call calls (``f`` of ``f(...)`` and ``m.f(...)``)."""
    func = node.func
    if isinstance(func, ast.Attribute):
        return func.attr
    return func.id if isinstance(func, ast.Name) else ""


def _strings(node: ast.AST, assigned: dict[str, ast.AST]) -> Iterator[str]:
    """The string constants in ``node``, names of module-level values resolved."""
    for part in ast.walk(node):
        if isinstance(part, ast.Constant) and isinstance(part.value, str):
            yield part.value
        elif isinstance(part, ast.Name) and part.id in assigned:
            yield from _strings(assigned.pop(part.id), assigned)


def _loaded(module: str, tree: ast.Module, known: dict[str, Path]) -> Iterator[Import]:
    """The modules that the LOADERS calls in a module import by name."""
    assigned: dict[str, ast.AST] = {
        target.id: node.value
        for node in tree.body
        if isinstance(node, ast.Assign)
        for target in node.targets
        if isinstance(target, ast.Name)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _called(node) in LOADERS:
            for arg in node.args:
                for text in _strings(arg, dict(assigned)):
                    if text in known:
                        yield Import(module, text, node.lineno, via=_called(node))


@cache
def imports(package: Path = PACKAGE) -> tuple[Import, ...]:
    """Every import of every module of the package in folder ``package``."""
    known = modules(package)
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
        found += _loaded(module, tree, known)
    return tuple(found)


def node(module: str, package: str = "tscobs") -> str | None:
    """The node of ``package`` that ``module`` belongs to (None: not in it).

    The package itself (its ``__init__.py``) is a node, and each of its top-level
    modules and subpackages: ``tscobs.envs.tsc.sumo`` is ``tscobs.envs`` in the package
    ``tscobs``, ``tscobs.envs.tsc`` in ``tscobs.envs``.
    """
    if module == package:
        return package
    if not module.startswith(package + "."):
        return None
    return f"{package}.{module[len(package) + 1 :].split('.')[0]}"


def packages(package: Path = PACKAGE) -> list[str]:
    """The dotted names of the package and of every package inside it."""
    return [m for m, path in modules(package).items() if path.name == "__init__.py"]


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


def package_cycles(found: Iterable[Import], package: str) -> dict[tuple[str, ...], str]:
    """The import cycles between the nodes of ``package``: each with where it is."""
    edges: dict[str, set[str]] = {}
    where: dict[tuple[str, str], str] = {}
    for i in found:
        a, b = node(i.module, package), node(i.target, package)
        if a is None or b is None or a == b:
            continue
        edges.setdefault(a, set()).add(b)
        where.setdefault((a, b), f"{i.where} imports {i.target}")
    cycles = {}
    for component in _cycles(edges):
        lines = [
            f"  {a} -> {b}: {where[a, b]}"
            for a in component
            for b in component
            if (a, b) in where
        ]
        cycles[tuple(component)] = " <-> ".join(component) + "\n" + "\n".join(lines)
    return cycles


def engine(found: Iterable[Import], package: str, folders: Iterable[str]) -> set[str]:
    """The nodes of ``package`` in ``folders`` and every one that reaches them."""
    edges: dict[str, set[str]] = {}
    for i in found:
        a, b = node(i.module, package), node(i.target, package)
        if a is not None and b is not None and a != b:
            edges.setdefault(a, set()).add(b)
    inside = {f"{package}.{folder}" for folder in folders}
    grew = True
    while grew:
        more = {a for a, bs in edges.items() if bs & inside} - inside
        inside |= more
        grew = bool(more)
    return inside


def envs_importing_the_engine(package: Path, folders: Iterable[str]) -> list[str]:
    """Each import of the engine (:func:`engine`) in the package's ``envs``."""
    found, name = imports(package), package.name
    inside = engine(found, name, folders)
    return [
        f"{i.where} imports {i.target}"
        for i in found
        if node(i.module, name) == f"{name}.envs" and node(i.target, name) in inside
    ]


def computed_imports(package: Path, under: str) -> list[str]:
    """Each import by a computed name (:data:`COMPUTED`) in the modules ``under``."""
    wrong = []
    for module, path in modules(package).items():
        if module != under and not module.startswith(under + "."):
            continue
        for part in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(part, ast.Call) and _called(part) in COMPUTED:
                wrong.append(f"{module}:{part.lineno} calls {_called(part)}")
            elif isinstance(part, ast.ImportFrom) and part.module == "importlib":
                used = sorted({a.name for a in part.names} & set(COMPUTED))
                wrong += [f"{module}:{part.lineno} imports {n}" for n in used]
    return wrong


def _private(i: Import) -> list[str]:
    """The private names (``_x``, not ``__x__``) an import takes from another module."""
    names = [*i.names, *(i.source or i.target).split(".")]
    return sorted({n for n in names if n.startswith("_") and not n.startswith("__")})


def private_imports(found: Iterable[Import], of: str) -> list[str]:
    """Each private name imported from the package ``of``."""
    return sorted(
        {
            f"{i.where} imports {name} from {i.source or i.target}"
            for i in found
            if node(i.target, of) is not None or node(i.source, of) is not None
            for name in _private(i)
        }
    )


def _code(path: Path) -> str:
    """A file's Python source: a notebook's code cells, shell and magic lines out."""
    if path.suffix != ".ipynb":
        return path.read_text(encoding="utf-8")
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    lines = [
        line
        for cell in cells
        if cell["cell_type"] == "code"
        for line in "".join(cell["source"]).splitlines()
    ]
    return "\n".join(line for line in lines if not line.lstrip().startswith(("%", "!")))


def script_imports(paths: Iterable[Path], root: Path = ROOT) -> tuple[Import, ...]:
    """The imports of scripts and notebooks outside a package (by path from ``root``).

    ``from m import n`` is read as importing ``m`` and ``m.n``, which may be a module.
    """
    found = []
    for path in paths:
        name = str(path.relative_to(root))
        for part in ast.walk(ast.parse(_code(path), filename=str(path))):
            if isinstance(part, ast.Import):
                found += [Import(name, a.name, part.lineno) for a in part.names]
            elif isinstance(part, ast.ImportFrom) and not part.level and part.module:
                base, names = part.module, tuple(a.name for a in part.names)
                targets = [base, *(f"{base}.{n}" for n in names)]
                found += [Import(name, t, part.lineno, base, names) for t in targets]
    return tuple(found)


def forwarding(package: Path = PACKAGE) -> set[str]:
    """The old module paths: the modules that only forward (they call ``moved``)."""
    return {i.module for i in imports(package) if i.via == "moved"}


def _project_files() -> list[Path]:
    """The project's Python outside the package, and its notebooks."""
    folders = ("tests", "experiments", "benchmarks")
    files = [p for f in folders for p in sorted((ROOT / f).rglob("*.py"))]
    return [*files, *sorted((ROOT / "notebooks").glob("*.ipynb"))]


def test_the_parser_sees_the_package():
    # A guard for the tests below: they check something only if they see the imports.
    assert {"tscobs", "tscobs.cli", "tscobs.envs.tsc.observations"} <= set(modules())
    targets = {(i.module, i.target) for i in imports()}
    assert ("tscobs.studies.costs", "tscobs.stats") in targets
    assert ("tscobs.report", "tscobs.report.records") in targets  # a from import
    assert ("tscobs.cli.common", "tscobs.problems.registry") in targets  # in a def
    assert ("tscobs.envs.tsc", "tscobs.envs.tsc.network") in targets  # a lazy name
    assert ("tscobs.budget", "tscobs.engine.budget") in targets  # an old path
    assert {"tscobs", "tscobs.engine", "tscobs.envs.tsc"} <= set(packages())
    assert list(_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}})) == [
        ["a", "b", "c"]
    ]
    assert node("tscobs.envs.tsc.sumo") == "tscobs.envs"
    assert node("tscobs.envs.tsc.sumo", "tscobs.envs") == "tscobs.envs.tsc"
    assert node("tscobs.envs", "tscobs.envs") == "tscobs.envs"
    assert node("tscobs.features", "tscobs.envs") is None


def test_no_import_cycle_between_the_modules_of_a_package():
    found = {}
    for package in packages():
        found |= package_cycles(imports(), package)
    known = {c: text for c, text in found.items() if c in KNOWN_CYCLES}
    new = [text for c, text in found.items() if c not in KNOWN_CYCLES]
    assert not new, "import cycles:\n" + "\n".join(new)
    # A known cycle that is gone leaves the list, so that the list stays true.
    assert set(known) == KNOWN_CYCLES, f"gone, remove: {KNOWN_CYCLES - set(known)}"


def test_the_engine_is_derived_from_its_folders():
    inside = engine(imports(), "tscobs", ENGINE_FOLDERS)
    # What the hand-written list of issue 31 held, and what is built on it since.
    assert {
        "tscobs.cli",
        "tscobs.engine",
        "tscobs.executors",
        "tscobs.plots",
        "tscobs.report",
        "tscobs.stats",
        "tscobs.store",
        "tscobs.studies",
        "tscobs.train",
        "tscobs.validity",
    } <= inside
    old = {"tscobs.budget", "tscobs.search", "tscobs.tails", "tscobs.tasks"}
    assert old <= inside  # the old paths, through the names they forward
    light = {"tscobs.envs", "tscobs.errors", "tscobs.features", "tscobs.seeding"}
    assert not light & inside


def test_no_env_imports_the_engine():
    wrong = envs_importing_the_engine(PACKAGE, ENGINE_FOLDERS)
    assert not wrong, "an env imports the engine:\n" + "\n".join(wrong)


def test_no_env_imports_by_a_computed_name():
    wrong = computed_imports(PACKAGE, "tscobs.envs")
    assert not wrong, "an env imports by a computed name:\n" + "\n".join(wrong)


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


def test_no_experiment_imports_a_private_name_of_tscobs():
    found = script_imports(sorted((ROOT / "experiments").glob("*.py")))
    assert any(
        i.target == "tscobs.problems.policies.linear_scores" for i in found
    )  # it reads
    wrong = private_imports(found, "tscobs")
    assert not wrong, "experiments import private names:\n" + "\n".join(wrong)


def test_nothing_in_the_project_uses_an_old_module_path():
    old = forwarding()
    assert {"tscobs.budget", "tscobs.power", "tscobs.tasks"} <= old
    uses = [*imports(), *script_imports(_project_files())]
    wrong = sorted(
        {
            f"{i.where} imports {i.target}"
            for i in uses
            if i.target in old and i.module not in old | {"tests/test_moved.py"}
        }
    )
    assert not wrong, "old module paths used:\n" + "\n".join(wrong)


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


# -- each check catches a violation planted in a package made for it -----------------


def plant(root: Path, files: dict[str, str]) -> Path:
    """Write ``files`` (path -> source) under ``root``; return the package's folder."""
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root / next(iter(files)).split("/")[0]


def test_a_cycle_inside_one_package_is_caught(tmp_path):
    # pkg.sub.a imports pkg.sub.b at the top, pkg.sub.b imports pkg.sub.a in a def:
    # one node (pkg.sub) for the top level, a cycle inside pkg.sub.
    package = plant(
        tmp_path / "one",
        {
            "pkg/__init__.py": "",
            "pkg/sub/__init__.py": "",
            "pkg/sub/a.py": "from pkg.sub import b\n",
            "pkg/sub/b.py": "def f():\n    from pkg.sub.a import x\n",
            "pkg/other.py": "import pkg.sub.a\n",
        },
    )
    found = imports(package)
    assert package_cycles(found, "pkg") == {}
    [cycle] = package_cycles(found, "pkg.sub")
    assert cycle == ("pkg.sub.a", "pkg.sub.b")
    # And a package's __init__ that a module of it imports back is a cycle too.
    package = plant(
        tmp_path / "two",
        {
            "pkg/__init__.py": "",
            "pkg/sub/__init__.py": "from pkg.sub.a import x\n",
            "pkg/sub/a.py": "from pkg.sub import y\n",
        },
    )
    [cycle] = package_cycles(imports(package), "pkg.sub")
    assert cycle == ("pkg.sub", "pkg.sub.a")


def test_an_env_importing_what_is_built_on_the_engine_is_caught(tmp_path):
    # pkg.helpers is in no list: it is engine because it imports pkg.engine.
    package = plant(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/engine/__init__.py": "",
            "pkg/engine/core.py": "import pkg.errors\n",
            "pkg/errors.py": "",
            "pkg/helpers.py": "def f():\n    from pkg.engine import core\n",
            "pkg/envs/__init__.py": "from pkg import errors\n",
            "pkg/envs/world.py": "from pkg.helpers import f\n",
            "pkg/envs/lazy.py": "lazy_names(__name__, H)\nH = {'x': 'pkg.engine'}\n",
        },
    )
    inside = engine(imports(package), "pkg", ["engine"])
    assert {"pkg.engine", "pkg.helpers"} <= inside and "pkg.errors" not in inside
    assert envs_importing_the_engine(package, ["engine"]) == [
        "pkg.envs.lazy:1 imports pkg.engine",
        "pkg.envs.world:1 imports pkg.helpers",
    ]


def test_an_env_importing_by_a_computed_name_is_caught(tmp_path):
    package = plant(
        tmp_path,
        {
            "pkg/__init__.py": "import importlib\nimportlib.import_module('x')\n",
            "pkg/envs/__init__.py": "import importlib\n",
            "pkg/envs/a.py": "import importlib\nm = importlib.import_module('pkg.b')\n",
            "pkg/envs/b.py": "from importlib import import_module\n",
            "pkg/envs/c.py": "m = __import__('pkg.b')\n",
            "pkg/envs/d.py": "import importlib.util\nimportlib.util.find_spec('x')\n",
        },
    )
    assert computed_imports(package, "pkg.envs") == [
        "pkg.envs.a:2 calls import_module",
        "pkg.envs.b:1 imports import_module",
        "pkg.envs.c:1 calls __import__",
    ]


def test_an_experiment_importing_a_private_name_is_caught(tmp_path):
    scripts = plant(
        tmp_path,
        {
            "experiments/a.py": "from tscobs.problems.policies import _scores, f\n",
            "experiments/b.py": "import tscobs._private.x\nfrom os import _exit\n",
            "experiments/c.py": "from tscobs import __version__\n",
        },
    )
    found = script_imports(sorted(scripts.glob("*.py")), tmp_path)
    assert private_imports(found, "tscobs") == [
        "experiments/a.py:1 imports _scores from tscobs.problems.policies",
        "experiments/b.py:1 imports _private from tscobs._private.x",
    ]


def test_an_old_module_path_is_recognised(tmp_path):
    package = plant(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/new.py": "",
            "pkg/old.py": (
                "from pkg.lazy import moved\n\n"
                "def __getattr__(name):\n    return moved(__name__, 'pkg.new', name)\n"
            ),
            "pkg/lazy.py": "",
        },
    )
    assert forwarding(package) == {"pkg.old"}


def test_a_lazy_name_may_not_be_a_submodule(tmp_path, monkeypatch):
    # The import system sets a package's attribute to each submodule it loads, which
    # would replace a lazy name of the same (tscobs.evaluate once): refused at once.
    import importlib
    import sys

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
