"""The blind record: every map judged blind, what each scorer chose there and its cost.

A map is judged blind when its scorers' settings and predictions were frozen in
docs/validity_protocol.md before its truth was read (grid4x4 in round one; cologne1,
ingolstadt1, cologne3 and grid3x3 in round two). :func:`build` reads the committed
judgment outputs in docs/ (validate's JSON, the halving replay, and for round two the
prior and its confirmation) and gives, per (map, learner) and scorer, the chosen mask,
its regret against the map's best trained mask, and its cost in training runs (one
mask, one seed, 100 episodes). ``tscobs/validity/blind_record.json`` is that output,
committed; ``tests/test_blind_record.py`` rebuilds it and checks docs/validity.md's
table against it (rebuild it after a judgment: ``python -m tscobs.validity.blind``).
:func:`record_line` is what ``tscobs search`` prints for its scorer.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from tscobs.kinds import judged as judged_kind
from tscobs.validity.registry import (
    EPISODES_PER_RUN,
    FINALISTS,
    TRANSFER,
    study_name,
)
from tscobs.validity.registry import SCORERS as REGISTERED

__all__ = [
    "BLIND_MAPS",
    "SCORERS",
    "blind_record",
    "build",
    "record_line",
    "render",
]

BLIND_MAPS = ("grid4x4", "cologne1", "ingolstadt1", "cologne3", "grid3x3")
"""Every map judged blind or frozen to be, in the order of their protocols."""

COLUMNS = ("prior", "prior-confirm", "oneshot", "train", "transfer")
"""The record's scorers, in the order of docs/validity.md's columns."""

SCORERS = {name: str(REGISTERED[name].record) for name in COLUMNS}
"""The scorers of the record, by the key ``search`` and the trust table use, with
their columns' heads (:data:`tscobs.validity.registry.SCORERS`)."""

LEARNERS = {"dqn": "IDQN", "ppo": "IPPO"}
"""How the record names the learners (RESCO's names)."""


def _entry(
    scorer: str, chosen: str, regret_share: float, spent: float
) -> dict[str, Any]:
    """One record cell; ``spent``: what the scorer counts its cost in."""
    return {
        "chosen": chosen,
        "regret_share": float(regret_share),
        "training_runs": round(REGISTERED[scorer].training_runs(spent), 4),
    }


def _validate_scorers(judged: Mapping[str, Any], algo: str) -> dict[str, Any]:
    """The one-training scorer and transfer from a validate JSON, for one learner.

    The one training is the row of the traffic default's finalists (3: ``oneshot[...]
    + halving of 3``); transfer the row of the most other maps together.
    """
    rows = [
        (study_name(s["scorer"]), s) for s in judged["scorers"] if s["learner"] == algo
    ]
    found: dict[str, Any] = {}
    finalists = str(judged_kind("traffic").finalists)
    oneshot = [
        s
        for name, s in rows
        if name.pattern is FINALISTS
        and name.learner == algo
        and name.parts["finalists"] == finalists
    ]
    if oneshot:
        s = oneshot[0]
        found["oneshot"] = _entry("oneshot", s["top"], s["regret_share"], s["episodes"])
    transfers = [
        (len(name.parts["studies"].split("+")), s)
        for name, s in rows
        if name.pattern is TRANSFER and name.learner == algo
    ]
    if transfers:  # the other maps together: the most maps in the name
        s = max(transfers, key=lambda t: t[0])[1]
        found["transfer"] = _entry("transfer", s["top"], s["regret_share"], 0.0)
    return found


def _halving(rows: list[Mapping[str, Any]], algo: str) -> dict[str, Any]:
    """Halving's frozen schedule (traffic's validated one) from the halving replay."""
    frozen = judged_kind("traffic").halving
    for study in rows:
        if study["learner"] != algo:
            continue
        for h in study["halvings"]:
            if (h["min_episodes"], float(h["eta"])) == (
                frozen.min_episodes,
                frozen.eta,
            ):
                chosen, regret = h["chosen"], h["regret_share"]
                return {"train": _entry("train", chosen, regret, h["episodes"])}
    return {}


def _prior(found: Mapping[str, Any], algo: str) -> dict[str, Any]:
    """The prior and its confirmation from judge_blind.sh's prior file."""
    if algo not in found:
        return {}
    one = found[algo]
    return {
        key: _entry(
            key,
            one[name]["chosen"],
            one[name]["regret_share"],
            one[name]["cost_training_runs"],
        )
        for key, name in (("prior", "prior"), ("prior-confirm", "prior+confirm"))
    }


def _outputs(docs: Path, name: str) -> tuple[Path, Path, Path | None] | None:
    """A judged map's committed outputs (validate, halving, prior), or None."""
    if name == "grid4x4":
        paths = (docs / "validity_grid4x4.json", docs / "validity_grid4x4_halving.json")
        prior = None
    else:
        paths = (docs / f"blind_{name}.json", docs / f"blind_{name}_halving.json")
        prior = docs / f"blind_{name}_prior.json"
    if not all(p.is_file() for p in paths):
        return None
    return paths[0], paths[1], prior


def build(docs: str | Path = "docs") -> dict[str, Any]:
    """The blind record from the committed judgment outputs under ``docs``."""
    docs = Path(docs)
    maps: dict[str, Any] = {}
    for name in BLIND_MAPS:
        outputs = _outputs(docs, name)
        if outputs is None:
            continue  # not judged yet
        judged = json.loads(outputs[0].read_text())
        halving = json.loads(outputs[1].read_text())
        prior = json.loads(outputs[2].read_text()) if outputs[2] else {}
        maps[name] = {
            algo: {
                **_prior(prior, algo),
                **_validate_scorers(judged, algo),
                **_halving(halving, algo),
            }
            for algo in ("dqn", "ppo")
        }
    return {
        "unit": f"a training run is one mask, one seed, {EPISODES_PER_RUN} episodes",
        "regret": "the chosen mask's shortfall from the map's best trained mask, "
        "as a share of the best",
        "maps": maps,
    }


def render(record: Mapping[str, Any]) -> str:
    """The record as the JSON file holds it (stable bytes)."""
    return json.dumps(record, indent=1, sort_keys=True) + "\n"


def blind_record() -> dict[str, Any]:
    """The committed blind record (``tscobs/validity/blind_record.json``)."""
    text = resources.files("tscobs.validity").joinpath("blind_record.json").read_text()
    return dict(json.loads(text))


def record_line(scorer: str, algo: str | None) -> str | None:
    """One line: the scorer's regret on every map judged blind, and its worst.

    ``None`` for a scorer the record does not hold (the random-policy tail, retired
    on traffic before the blind rounds).
    """
    if scorer not in SCORERS or algo not in LEARNERS:
        return None
    maps = blind_record()["maps"]
    found = {m: v[algo][scorer] for m, v in maps.items() if scorer in v.get(algo, {})}
    if not found:
        return (
            f"blind record ({SCORERS[scorer]}, {LEARNERS[algo]}): no blind map "
            "judged it yet (docs/validity.md, The blind record)"
        )
    shown = ", ".join(f"{m} {_share(e['regret_share'])}" for m, e in found.items())
    worst = _share(max(e["regret_share"] for e in found.values()))
    runs = max(e["training_runs"] for e in found.values())
    return (
        f"blind record ({SCORERS[scorer]}, {LEARNERS[algo]}): regret {shown}; "
        f"worst {worst} over {len(found)} blind "
        f"map{'s' if len(found) != 1 else ''}, at most {runs:g} training runs "
        "(docs/validity.md, The blind record)"
    )


def _share(share: float) -> str:
    """A regret as docs/validity.md writes it: 4.5 %, 0 %."""
    return "0 %" if share == 0 else f"{100 * share:.1f} %"


if __name__ == "__main__":  # python -m tscobs.validity.blind: rebuild the record
    target = Path(__file__).with_name("blind_record.json")
    target.write_text(render(build("docs")))
    print(f"wrote {target}")
