"""Packages whose public names are imported on first use (PEP 562).

``import tscobs`` and the traffic package stay light this way: their names come from
modules that import NumPy, pandas, SciPy, Gymnasium or PettingZoo, and those load
only when a name is first used.

A lazy name may not be the name of one of the package's submodules: the import system
sets a package's attribute to each submodule it loads, which would replace the name
(the module ``tscobs.evaluate`` once hid the function; it is ``tscobs.evaluation``
now). :func:`lazy_names` refuses such a name.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Mapping
from typing import Any

__all__ = ["lazy_names"]


def lazy_names(package: str, homes: Mapping[str, str]) -> None:
    """Make the names of ``package`` in ``homes`` (name -> module) load on first use.

    Installs the package's ``__getattr__`` and ``__dir__``; a name loaded once is kept
    in the package, so later uses cost nothing.

    Raises:
        ValueError: a name that is also a submodule of ``package``.
    """
    module = sys.modules[package]
    table = dict(homes)
    for name in table:
        if importlib.util.find_spec(f"{package}.{name}") is not None:
            raise ValueError(
                f"{package}.{name} is both a lazy name and a submodule: rename one"
            )

    def getattr_(name: str) -> Any:
        home = table.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(home), name)
        module.__dict__[name] = value
        return value

    def dir_() -> list[str]:
        return sorted({*module.__dict__, *getattr(module, "__all__", ())})

    module.__dict__.update(__getattr__=getattr_, __dir__=dir_)
