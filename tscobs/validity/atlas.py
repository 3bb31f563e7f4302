"""The atlas: what each learner reached with every mask on the maps already trained.

A map's truth (docs/validity.md) is each seed's mean waiting time over its last 10 of
100 training episodes, per mask and learner. The atlas collects those truths, with
their per-seed values and the settings they were trained with, for every complete
study of the RESCO feature groups, so that the prior (:mod:`tscobs.validity.prior`)
can rank a new map's masks without training. It ships as package data
(``tscobs/validity/atlas.json``) and is regenerated from the committed logs with
``tscobs atlas build``; ``tests/test_atlas.py`` rebuilds it and fails on any
difference, so it is never edited by hand.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tscobs.errors import RunError, SettingsError
from tscobs.features import FeatureSpace

__all__ = [
    "ATLAS_STUDIES",
    "GROUPS",
    "Atlas",
    "AtlasStudy",
    "Trained",
    "build_atlas",
    "load_atlas",
]

GROUPS = ("phase", "approach", "wait", "queue", "speed")
"""The RESCO feature groups every atlas study observes."""

ATLAS_STUDIES = ("ingolstadt7", "cologne8", "grid4x4")
"""The studies of the shipped atlas, under ``runs/validity/``: the judged maps."""

LEARNERS = ("dqn", "ppo")
METRIC, EPISODES, LAST = "waiting_time", 100, 10
FORMAT = 1


@dataclass(frozen=True)
class Trained:
    """One mask's truth with one learner: each seed's mean over its last episodes."""

    values: tuple[float, ...]
    seeds: tuple[int, ...]

    @property
    def mean(self) -> float:
        """The truth: the mean over seeds."""
        return sum(self.values) / len(self.values)


@dataclass(frozen=True)
class AtlasStudy:
    """One trained map: per learner, every mask's truth (keyed by bit string)."""

    name: str
    problem: str
    map: str | None
    episodes: int
    learners: Mapping[str, Mapping[str, Trained]]
    settings: Mapping[str, Mapping[str, Any]]

    def behind(self, algo: str) -> dict[str, float]:
        """Per mask: how far its waiting time is behind this map's best (0 = best)."""
        values = {bits: t.mean for bits, t in self.learners[algo].items()}
        best = min(values.values())
        return {bits: v / best - 1 for bits, v in values.items()}


@dataclass(frozen=True)
class Atlas:
    """Every trained study of the same groups, metric and truth window."""

    groups: tuple[str, ...]
    metric: str
    last: int
    studies: tuple[AtlasStudy, ...]

    @property
    def space(self) -> FeatureSpace:
        """The feature space of the atlas's groups."""
        return FeatureSpace(self.groups)

    def names(self) -> list[str]:
        """The studies' names, in the atlas's order."""
        return [s.name for s in self.studies]

    def for_learner(self, algo: str, leave_out: Sequence[str] = ()) -> list[AtlasStudy]:
        """The studies that trained ``algo``, less those named in ``leave_out``."""
        return [
            s for s in self.studies if algo in s.learners and s.name not in leave_out
        ]

    def to_json(self) -> str:
        """The atlas as text: sorted keys, one form for one content."""
        studies = []
        for s in self.studies:
            learners = {
                algo: {
                    bits: {
                        "truth": t.mean,
                        "values": list(t.values),
                        "seeds": list(t.seeds),
                    }
                    for bits, t in sorted(masks.items())
                }
                for algo, masks in sorted(s.learners.items())
            }
            studies.append(
                {
                    "name": s.name,
                    "problem": s.problem,
                    "map": s.map,
                    "episodes": s.episodes,
                    "settings": {a: dict(v) for a, v in sorted(s.settings.items())},
                    "learners": learners,
                }
            )
        doc = {
            "format": FORMAT,
            "about": "tscobs atlas: per study, learner and mask, each seed's mean "
            f"{self.metric} over its last {self.last} training episodes (lower is "
            "better); regenerate with `tscobs atlas build`, never by hand",
            "groups": list(self.groups),
            "metric": self.metric,
            "last": self.last,
            "studies": studies,
        }
        return json.dumps(doc, indent=1, sort_keys=True) + "\n"

    @classmethod
    def from_json(cls, text: str, where: str = "the atlas") -> Atlas:
        """Read :meth:`to_json`'s text; ``where`` names it in the error.

        Raises:
            SettingsError: text that is not an atlas of this format.
        """
        try:
            doc = json.loads(text)
            if doc.get("format") != FORMAT:
                raise ValueError("format")
            studies = tuple(
                AtlasStudy(
                    name=str(s["name"]),
                    problem=str(s["problem"]),
                    map=s["map"],
                    episodes=int(s["episodes"]),
                    settings=s["settings"],
                    learners={
                        algo: {
                            bits: Trained(
                                tuple(float(v) for v in t["values"]),
                                tuple(int(x) for x in t["seeds"]),
                            )
                            for bits, t in masks.items()
                        }
                        for algo, masks in s["learners"].items()
                    },
                )
                for s in doc["studies"]
            )
            return cls(
                tuple(doc["groups"]), str(doc["metric"]), int(doc["last"]), studies
            )
        except (ValueError, KeyError, TypeError, AttributeError):
            raise SettingsError(
                f"{where} is not a tscobs atlas (format {FORMAT}); make one with "
                "`tscobs atlas build`"
            ) from None


def load_atlas(path: str | os.PathLike[str] | None = None) -> Atlas:
    """The shipped atlas, or the one written to ``path`` by ``tscobs atlas build``."""
    if path is None:
        from importlib import resources

        text = resources.files("tscobs.validity").joinpath("atlas.json").read_text()
        return Atlas.from_json(text, "the shipped atlas")
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise SettingsError(f"cannot read the atlas {str(path)!r}: {error}") from None
    return Atlas.from_json(text, repr(str(path)))


def _run_settings(folder: Path) -> dict[str, Any]:
    try:
        found = json.loads((folder / "settings.json").read_text())
        if not isinstance(found, dict):
            raise ValueError
        return found
    except (OSError, ValueError):
        raise RunError(
            f"{str(folder)!r} has no readable settings.json: not a training run"
        ) from None


def read_study(root: str | os.PathLike[str], name: str | None = None) -> AtlasStudy:
    """One complete study folder (``validate``'s layout) as an atlas study.

    Every non-empty mask of the RESCO groups must be trained for ``EPISODES``
    episodes on every seed its runs list, with every learner found there; the
    runs must agree on the problem. A study still training is refused, so a
    truth cannot enter the atlas part-way.

    Raises:
        RunError: naming the folder and what is missing or inconsistent.
    """
    from tscobs.validity.runs import ground_truth, run_dir

    folder = Path(root)
    if not folder.is_dir():
        raise RunError(f"{str(folder)!r} is not a study folder")
    space = FeatureSpace(GROUPS)
    masks = [m for m in space.masks() if not m.is_empty]
    algos = sorted(
        {p.parent.name.split("-")[0] for p in folder.glob("*-*/settings.json")}
        & set(LEARNERS)
    )
    if not algos:
        raise RunError(f"{str(folder)!r} holds no training runs")
    learners: dict[str, dict[str, Trained]] = {}
    settings: dict[str, dict[str, Any]] = {}
    problems = set()
    config: dict[str, Any] = {}
    for algo in algos:
        found = ground_truth(
            folder, algo, masks, metric=METRIC, episodes=EPISODES, last=LAST
        )
        for mask in masks:
            run = run_dir(folder, algo, mask)
            described = _run_settings(run) if run.is_dir() else None
            have = found[mask].seeds if mask in found else ()
            if described is None or tuple(described.get("seeds", ())) != have:
                raise RunError(
                    f"{str(folder)!r}: {algo} with {mask} is not trained for "
                    f"{EPISODES} episodes on every seed yet; the atlas takes "
                    "complete studies only"
                )
            if list(described["config"].get("groups", [])) != list(GROUPS):
                raise RunError(f"{str(folder)!r} does not observe the RESCO groups")
            problems.add(described["problem"])
            config = described["config"]
            settings[algo] = described["settings"]
        learners[algo] = {
            m.bitstring: Trained(tuple(float(v) for v in t.values), t.seeds)
            for m, t in found.items()
        }
    if len(problems) != 1:
        raise RunError(f"{str(folder)!r} mixes problems: {sorted(problems)}")
    return AtlasStudy(
        name=name or folder.name,
        problem=problems.pop(),
        map=config.get("map"),
        episodes=EPISODES,
        learners=learners,
        settings=settings,
    )


def build_atlas(roots: Sequence[str | os.PathLike[str]]) -> Atlas:
    """The atlas of these complete study folders, in the order given."""
    studies = tuple(read_study(r) for r in roots)
    names = [s.name for s in studies]
    if len(set(names)) != len(names):
        raise SettingsError(f"two studies share a name: {names}")
    return Atlas(GROUPS, METRIC, LAST, studies)
