"""The store's key for a problem's rollouts: a hash of its config, version and seed.

Two runs share stored rollouts exactly when their problems' configs (everything that
determines the returns besides mask and seeds), trajectory versions and experiment
seeds are the same.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["canonical", "fingerprint", "problem_fingerprint", "problem_version"]


def canonical(value: Any) -> Any:
    """A JSON-able copy with sorted keys and plain numbers, for stable hashes."""
    if isinstance(value, Mapping):
        return {str(k): canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, Path):
        return str(value)
    return value


def fingerprint(config: Mapping[str, Any], seed: int, version: int = 1) -> str:
    """A stable hash of a problem configuration, its version and an experiment seed.

    ``version`` is the problem's trajectory version (:func:`problem_version`): a
    problem whose code changes what a seed gives bumps it, so rollouts stored by the
    older code are not reused for the new one. Version 1 hashes as fingerprints did
    before versions existed, so the stores made then are read as version 1.
    """
    key: dict[str, Any] = {"config": canonical(config), "seed": int(seed)}
    if int(version) != 1:
        key["version"] = int(version)
    text = json.dumps(key, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def problem_version(problem: Any) -> int:
    """A problem's trajectory version: its ``version`` attribute, 1 if it has none."""
    return int(getattr(problem, "version", 1))


def problem_fingerprint(problem: Any, seed: int) -> str:
    """The fingerprint of ``problem`` (config and version) under ``seed``."""
    return fingerprint(problem.config(), seed, problem_version(problem))
