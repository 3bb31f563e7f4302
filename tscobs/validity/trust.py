"""How far docs/validity.md says to trust each scorer, per kind of problem.

These are the measured figures the search prints beside its answer, and the rule that
picks the scorer ``tscobs search`` uses when none is named: the one the studies trust
most for that kind of problem. ``tests/test_trust.py`` checks every figure here
against docs/validity.md's table, so the two cannot drift apart.
"""

from __future__ import annotations

from typing import Any

from tscobs.kinds import KINDS, judged, judged_kinds
from tscobs.validity.registry import scorer as registered

__all__ = ["DEFAULT_SCORER", "TRUST", "default_scorer", "trust", "trust_line"]

DEFAULT_SCORER: dict[str, tuple[str, str | None]] = {
    kind: judged(kind).default_scorer for kind in KINDS
}
"""The scorer (and learner) ``search`` uses when none is named, per kind of problem
(``default_scorer`` of :mod:`tscobs.kinds`'s files; kept for the callers
of this name)."""

TRUST: dict[tuple[str, str, str | None], dict[str, Any]] = {
    (kind, name, algo): dict(figures)
    for kind, found in judged_kinds().items()
    for (name, algo), figures in found.trust.items()
}
"""(kind, scorer, learner or None for the tail): what docs/validity.md measured
(``trust`` of :mod:`tscobs.kinds`'s files; kept for the callers of this
name). ``spearman`` is the rank correlation with trained agents per study (for
``train``, that of the best short training), ``regret`` the chosen mask's shortfall
from the best trained mask, ``cost_share`` the training spent over training every
mask."""


def default_scorer(kind: str) -> tuple[str, str | None]:
    """The scorer and learner ``search`` uses on a kind of problem by default.

    Where no study judged the kind: ``train`` with DQN, the one scorer that chose
    well on every kind of problem studied (:data:`tscobs.kinds.UNSTUDIED`).
    """
    return judged(kind).default_scorer


def trust(kind: str, scorer: str, algo: str | None) -> dict[str, Any]:
    """What the validity studies measured for this scorer on this kind of problem.

    A JSON-ready dict; ``validated`` is false (with a note) where no study judged it.

    Raises:
        SettingsError: no scorer is called ``scorer``
            (:data:`tscobs.validity.registry.SCORERS`).
    """
    learner = registered(scorer).learner(algo)
    found = judged(kind).trust.get((scorer, learner))
    if found is None:
        return {
            "validated": False,
            "note": f"no validity study judged --scorer {scorer}"
            + (f" with {learner}" if learner else "")
            + f" on {kind} problems (docs/validity.md)",
        }
    return {
        "validated": True,
        "source": "docs/validity.md",
        **{k: v for k, v in found.items() if k != "rows"},
        **_blind(kind, scorer, learner),
    }


def _blind(kind: str, scorer: str, algo: str | None) -> dict[str, Any]:
    """The scorer's rows of the blind record (traffic only), for the JSON output."""
    from tscobs.validity.blind import blind_record

    if kind != "traffic" or registered(scorer).record is None or algo is None:
        return {}
    maps = blind_record()["maps"]
    return {
        "blind_record": {
            name: rows[algo][scorer]
            for name, rows in maps.items()
            if scorer in rows.get(algo, {})
        }
    }


def trust_line(kind: str, scorer: str, algo: str | None, chosen_by: str) -> str:
    """One line for the text output: the scorer, why, and how far to trust it."""
    found = trust(kind, scorer, algo)
    learner = registered(scorer).learner(algo)
    who = f"{scorer}" + (f" ({learner})" if learner else "")
    head = f"scorer: {who}, {chosen_by}"
    if not found["validated"]:
        return f"{head}; {found['note']}"
    line = f"{head}; docs/validity.md measured on {found['studies']}: "
    if found["spearman"] is not None:
        rho = ", ".join(f"{r:+.2f}" for r in found["spearman"])
        line += f"Spearman {rho} with trained agents, "
    line += f"regret {', '.join(found['regret'])}"
    share = found.get("cost_share")
    if isinstance(share, float):
        line += f", cost {share:.3g} of training every mask"
    elif share is not None:
        line += f", cost {share} of training every mask"
    if found.get("settings"):
        line += f" (with {found['settings']})"
    if found.get("caveat"):
        line += f"; {found['caveat']}"
    if found.get("warning"):
        line += f". Warning: {found['warning']}"
    if kind == "traffic":
        from tscobs.validity.blind import record_line

        blind = record_line(scorer, learner)
        if blind is not None:
            line += f". {blind[0].upper()}{blind[1:]}"
    return line
