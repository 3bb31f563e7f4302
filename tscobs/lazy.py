"""Packages whose public names are imported on first use (PEP 562).

``import tscobs`` and the traffic package stay light this way: their names come from
modules that import NumPy, pandas, SciPy, Gymnasium or PettingZoo, and those load
only when a name is first used.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Mapping
from typing import Any

__all__ = ["lazy_names"]


class _Package(types.ModuleType):
    """A package module whose lazy names stay the names, not the submodules.

    The import system sets a package's attribute to a submodule it loads, so loading
    the module ``tscobs.evaluate`` would hide the function ``tscobs.evaluate``.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        homes = self.__dict__.get("_lazy_homes", {})
        if name in homes and isinstance(value, types.ModuleType):
            value = getattr(value, name)
        super().__setattr__(name, value)


def lazy_names(package: str, homes: Mapping[str, str]) -> None:
    """Make the names of ``package`` in ``homes`` (name -> module) load on first use.

    Installs the package's ``__getattr__`` and ``__dir__``; a name loaded once is kept
    in the package, so later uses cost nothing.
    """
    module = sys.modules[package]
    table = dict(homes)

    def getattr_(name: str) -> Any:
        home = table.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(home), name)
        module.__dict__[name] = value
        return value

    def dir_() -> list[str]:
        return sorted({*module.__dict__, *getattr(module, "__all__", ())})

    module.__dict__.update(__getattr__=getattr_, __dir__=dir_, _lazy_homes=table)
    module.__class__ = _Package
