"""Finding and starting SUMO from the PyPI wheels, lazily.

``libsumo`` (SUMO in-process, one simulation per process, fastest) is the default;
``traci`` (a SUMO subprocess over a socket, so ``sumo-gui`` can be used) is selectable.
Nothing is imported or looked up until a simulation starts; a missing wheel raises a
:class:`~tscobs.errors.SumoNotFoundError` that says what to install. No ``SUMO_HOME`` is
needed: the ``eclipse-sumo`` wheel ships the binaries and tools.
"""

from __future__ import annotations

import contextlib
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
        # libsumo prints version warnings (e.g. about pyarrow) on import: keep them
        # off stdout, which carries our tables and JSON.
        with contextlib.redirect_stdout(sys.stderr):
            return importlib.import_module(name)
    except ImportError:
        raise SumoNotFoundError(f"SUMO's {name} module is missing: {INSTALL}") from None


def _homes() -> list[Path]:
    """Folders that may hold SUMO's bin/ and tools/, in order of preference.

    ``SUMO_HOME`` first when it holds them. libsumo sets it, on import, to the
    ``sumo_data`` package, which has the data files but no programs or tools, so the
    eclipse-sumo wheel's folder comes after it.
    """
    homes = []
    env = os.environ.get("SUMO_HOME")
    if env and Path(env).is_dir():
        homes.append(Path(env))
    try:
        sumo = importlib.import_module("sumo")
    except ImportError:
        sumo = None
    if sumo is not None:
        home = getattr(sumo, "SUMO_HOME", None)
        homes.append(Path(home) if home else Path(str(sumo.__file__)).parent)
    return homes


def sumo_home() -> Path:
    """The SUMO folder with programs and tools: ``SUMO_HOME``, else eclipse-sumo's."""
    homes = _homes()
    for home in homes:
        if (home / "bin").is_dir() or (home / "tools").is_dir():
            return home
    if homes:
        return homes[0]
    raise SumoNotFoundError(f"SUMO is not installed: {INSTALL}")


def binary(name: str = "sumo") -> str:
    """The path of a SUMO program (``sumo``, ``sumo-gui``, ``netgenerate``, ...)."""
    candidates = [
        *(home / "bin" / name for home in _homes()),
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
    for home in _homes():
        path = home.joinpath("tools", *parts)
        if path.is_file():
            return path
    raise SumoNotFoundError(f"SUMO tool {'/'.join(parts)} not found: {INSTALL}")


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
