"""Names imported on first use (PEP 562), and old module paths that forward.

``import tscobs`` and the traffic package stay light this way: their names come from
modules that import NumPy, pandas, SciPy, Gymnasium or PettingZoo, and those load
only when a name is first used.

A lazy name may not be the name of one of the package's submodules: the import system
sets a package's attribute to each submodule it loads, which would replace the name
(the module ``tscobs.evaluate`` once hid the function; it is
``tscobs.engine.evaluation`` now). :func:`lazy_names` refuses such a name.

A module that moved keeps its old path for one release: a module there whose
``__getattr__`` calls :func:`moved` forwards every name, with a DeprecationWarning.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import warnings
from collections.abc import Mapping
from typing import Any

__all__ = ["lazy_names", "moved"]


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


def moved(old: str, new: str, name: str) -> Any:
    """The attribute ``name`` of module ``new``, asked of ``old``, which moved there.

    A moved module's old path keeps working for one release: it is a module whose
    ``__getattr__`` (PEP 562) calls this. Each use warns (a ``DeprecationWarning``
    naming the new path, at the caller's line) and gives the very object the new
    module holds, so code and pickles that name the old path still work.

    Raises:
        AttributeError: ``new`` has no attribute ``name``.
    """
    module = importlib.import_module(new)
    try:
        value = getattr(module, name)
    except AttributeError:
        raise AttributeError(f"module {old!r} has no attribute {name!r}") from None
    warnings.warn(
        f"{old} has moved to {new}: import {name} from {new} "
        f"({old} goes in the next release)",
        DeprecationWarning,
        stacklevel=3,  # past this function and the old module's __getattr__
    )
    return value
