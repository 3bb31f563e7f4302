"""Environments shipped with tscobs: the grid world, Paddle and the SUMO traffic env.

Importing this package (``import tscobs`` does) registers the Gymnasium ids (each is
also the named problem's env, with the same options):

* ``tscobs/GridWorld-v0`` (:class:`~tscobs.envs.gridworld.GridWorldEnv`);
* ``tscobs/Paddle-v0`` and ``tscobs/PaddleHard-v0``
  (:class:`~tscobs.envs.paddle.PaddleEnv`, baseline and hard variants).

The traffic env is a PettingZoo env: :func:`tscobs.envs.tsc.parallel_env`.

Importing it does not import Gymnasium (and NumPy with it), so that ``import tscobs``
and ``tscobs --help`` stay quick: if Gymnasium is imported already the ids are
registered at once, else as soon as it is imported (a one-shot import hook; the
installed Gymnasium has no plugin entry points). Without ``import tscobs``,
``gym.make("tscobs.envs:tscobs/GridWorld-v0")`` imports this package first.
"""

from __future__ import annotations

import importlib.abc
import importlib.util
import sys
from collections.abc import Sequence
from importlib.machinery import ModuleSpec
from types import ModuleType
from typing import Any

__all__ = ["IDS", "register"]

IDS = ("tscobs/GridWorld-v0", "tscobs/Paddle-v0", "tscobs/PaddleHard-v0")
"""The Gymnasium ids this package registers."""


def register() -> None:
    """Register the Gymnasium ids (once; calling it again does nothing)."""
    import gymnasium as gym

    if IDS[0] in gym.registry:
        return
    gym.register(
        id="tscobs/GridWorld-v0", entry_point="tscobs.envs.gridworld:GridWorldEnv"
    )
    gym.register(id="tscobs/Paddle-v0", entry_point="tscobs.envs.paddle:PaddleEnv")
    gym.register(
        id="tscobs/PaddleHard-v0",
        entry_point="tscobs.envs.paddle:PaddleEnv",
        kwargs={"variant": "hard"},
    )


class _RegisteringLoader(importlib.abc.Loader):
    """Gymnasium's own loader, which registers the ids once it has run the module."""

    def __init__(self, loader: importlib.abc.Loader) -> None:
        self.loader = loader

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        return self.loader.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        """Run Gymnasium's ``__init__``, then drop the hook and register the ids."""
        self.loader.exec_module(module)
        _HOOK.remove()
        register()

    def __getattr__(self, name: str) -> Any:
        # get_source, get_resource_reader, ...: the wrapped loader's.
        return getattr(self.loader, name)


class _RegisterOnImport(importlib.abc.MetaPathFinder):
    """Finds ``gymnasium`` as the other finders do, with a registering loader."""

    def __init__(self) -> None:
        self._finding = False

    def find_spec(
        self,
        fullname: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> ModuleSpec | None:
        """Gymnasium's spec with :class:`_RegisteringLoader`; None for other names."""
        if fullname != "gymnasium" or self._finding:
            return None
        self._finding = True  # the finders after this one
        try:
            spec = importlib.util.find_spec(fullname)
        finally:
            self._finding = False
        if spec is None or spec.loader is None:
            return None
        spec.loader = _RegisteringLoader(spec.loader)
        return spec

    def install(self) -> None:
        """Put the hook first on ``sys.meta_path`` (once)."""
        if self not in sys.meta_path:
            sys.meta_path.insert(0, self)

    def remove(self) -> None:
        """Take the hook off ``sys.meta_path`` (Gymnasium is imported)."""
        if self in sys.meta_path:
            sys.meta_path.remove(self)


_HOOK = _RegisterOnImport()

if "gymnasium" in sys.modules:
    register()
else:
    _HOOK.install()
