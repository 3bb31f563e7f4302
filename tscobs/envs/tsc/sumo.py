"""Finding and starting SUMO from the PyPI wheels, lazily.

``libsumo`` (SUMO in-process, one simulation per process, fastest) is the default;
``traci`` (a SUMO subprocess over a socket, so ``sumo-gui`` can be used) is selectable.
Nothing is imported or looked up until a simulation starts; a missing wheel raises a
:class:`~tscobs.errors.SumoNotFoundError` that says what to install. No ``SUMO_HOME`` is
needed: the ``eclipse-sumo`` wheel ships the binaries and tools.
"""

from __future__ import annotations

import importlib
import itertools
import os
import shutil
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from tscobs.errors import TscobsError

__all__ = ["BACKENDS", "SumoNotFoundError", "backend", "binary", "sumo_home", "tool"]

BACKENDS = ("libsumo", "traci")
INSTALL = "pip install 'tscobs[sumo]' (eclipse-sumo, libsumo, sumolib, traci)"


class SumoNotFoundError(TscobsError, ImportError):
    """SUMO, or one of its Python bindings, is not installed."""


def backend(name: str = "libsumo") -> ModuleType:
    """Import the SUMO binding ``name`` (``libsumo`` or ``traci``)."""
    if name not in BACKENDS:
        raise TscobsError(
            f"unknown SUMO backend {name!r}; valid: {', '.join(BACKENDS)}"
        )
    try:
        return importlib.import_module(name)
    except ImportError:
        raise SumoNotFoundError(f"SUMO's {name} module is missing: {INSTALL}") from None


def sumo_home() -> Path:
    """The SUMO folder: ``SUMO_HOME`` if set, else the eclipse-sumo wheel's."""
    env = os.environ.get("SUMO_HOME")
    if env and Path(env).is_dir():
        return Path(env)
    try:
        sumo = importlib.import_module("sumo")
    except ImportError:
        raise SumoNotFoundError(f"SUMO is not installed: {INSTALL}") from None
    home = getattr(sumo, "SUMO_HOME", None)
    return Path(home) if home else Path(str(sumo.__file__)).parent


def binary(name: str = "sumo") -> str:
    """The path of a SUMO program (``sumo``, ``sumo-gui``, ``netgenerate``, ...)."""
    candidates = [
        sumo_home() / "bin" / name,
        Path(sys.executable).parent / name,
    ]
    for path in candidates:
        if path.is_file() and os.access(path, os.X_OK):
            return str(path)
    found = shutil.which(name)
    if found:
        return found
    raise SumoNotFoundError(f"SUMO's {name} program was not found: {INSTALL}")


def tool(*parts: str) -> Path:
    """The path of a script under SUMO's ``tools`` folder, e.g. ``randomTrips.py``."""
    path = sumo_home().joinpath("tools", *parts)
    if not path.is_file():
        raise SumoNotFoundError(f"SUMO tool {'/'.join(parts)} not found: {INSTALL}")
    return path


_labels = itertools.count()


def start(backend_name: str, args: list[str], gui: bool = False) -> tuple[Any, str]:
    """Start a simulation; returns the connection-like module/object and its label.

    libsumo runs one simulation per process; traci gets a fresh labelled connection.
    """
    module = backend(backend_name)
    cmd = [binary("sumo-gui" if gui else "sumo"), *args]
    try:
        if backend_name == "libsumo":
            if gui:
                raise TscobsError("the GUI needs the traci backend (backend='traci')")
            module.start(cmd)
            return module, "libsumo"
        label = f"tscobs-{os.getpid()}-{next(_labels)}"
        module.start(cmd, label=label)
        return module.getConnection(label), label
    except TscobsError:
        raise
    except Exception as error:  # libsumo and traci raise their own exception types
        message = str(error).strip().splitlines()
        raise TscobsError(
            f"SUMO could not load the scenario: {message[-1] if message else error}"
        ) from None
