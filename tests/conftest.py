"""Shared fixtures: small problems with known answers."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

from tscobs import seeding
from tscobs.features import FeatureSpace, Mask
from tscobs.problems.base import Rollouts


class LandscapeProblem:
    """A problem whose masks have known scores: returns ~ N(score(mask), 1) per policy.

    Policy k's return under a mask is score(mask) + a standard normal draw keyed by
    (seed, k, r), so the landscape of tail means is known in advance; with ``rho`` < 1
    the draw is mixed with one of the mask's own, so masks correlate at ``rho``. It
    counts how often each mask, and each policy of each mask, is rolled out, to check
    that a search never evaluates a policy twice.
    """

    def __init__(
        self, groups: Sequence[str], scores: dict[str, float], rho: float = 1.0
    ) -> None:
        self._space = FeatureSpace(groups)
        self.scores = {self._space.mask(k): v for k, v in scores.items()}
        self.rho = float(rho)
        self.calls: dict[Mask, int] = {}
        self.policy_calls: dict[tuple[Mask, int], int] = {}

    @property
    def name(self) -> str:
        return "landscape"

    @property
    def space(self) -> FeatureSpace:
        return self._space

    def config(self) -> dict[str, Any]:
        return {"scores": {str(k): v for k, v in self.scores.items()}, "rho": self.rho}

    def rollout(
        self, mask: Mask, policies: Sequence[int], rollouts: Sequence[int], seed: int
    ) -> Rollouts:
        self.calls[mask] = self.calls.get(mask, 0) + 1
        for k in policies:
            key = (mask, int(k))
            self.policy_calls[key] = self.policy_calls.get(key, 0) + 1
        noise = np.array(
            [
                [seeding.rng(seed, 9, k, r).standard_normal() for r in rollouts]
                for k in policies
            ]
        )
        if self.rho < 1.0:
            # Per-policy noise shared across masks with correlation rho.
            own = np.array(
                [
                    [
                        seeding.rng(
                            seed, 10, int(mask.bitstring, 2), k, r
                        ).standard_normal()
                        for r in rollouts
                    ]
                    for k in policies
                ]
            )
            noise = self.rho * noise + np.sqrt(1.0 - self.rho**2) * own
        return Rollouts(returns=self.scores.get(mask, 0.0) + noise)


@pytest.fixture
def landscape() -> type[LandscapeProblem]:
    return LandscapeProblem


@pytest.fixture(autouse=True)
def _isolated_runs(tmp_path_factory, monkeypatch):
    """CLI runs in tests use a store of their own and run serially unless told."""
    store = tmp_path_factory.mktemp("store") / "store.sqlite"
    monkeypatch.setenv("TSCOBS_DB", str(store))
    monkeypatch.setenv("TSCOBS_EXECUTOR", "serial")
    # and a pilot cache of their own (tscobs.problems.standardize), so each test makes
    # its pilots afresh
    monkeypatch.setenv("TSCOBS_CACHE", str(tmp_path_factory.mktemp("cache")))
