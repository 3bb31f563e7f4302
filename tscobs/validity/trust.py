"""How far docs/validity.md says to trust each scorer, per kind of problem.

These are the measured figures the search prints beside its answer, and the rule that
picks the scorer ``tscobs search`` uses when none is named: the one the studies trust
most for that kind of problem. ``tests/test_trust.py`` checks every figure here
against docs/validity.md's table, so the two cannot drift apart.
"""

from __future__ import annotations

from typing import Any

__all__ = ["DEFAULT_SCORER", "TRUST", "default_scorer", "trust"]

DEFAULT_SCORER: dict[str, tuple[str, str | None]] = {
    # kind of problem: (scorer, learner) that docs/validity.md trusts most there
    "traffic": ("oneshot", "dqn"),
    "gridworld": ("tail", None),
    "paddle": ("train", "dqn"),
}
"""The scorer (and learner) ``search`` uses when none is named. Elsewhere: ``train``
with DQN, the one scorer that chose well on every kind of problem studied."""

_STUDIES = ("ingolstadt7", "cologne8 (held out)", "grid4x4 (judged blind)")
_TRAFFIC = "ingolstadt7, cologne8 (held out) and grid4x4 (judged blind)"
_IDQN = [f"{study}, IDQN" for study in _STUDIES]
_IPPO = [f"{study}, IPPO" for study in _STUDIES]
_REPLAY = "ingolstadt7, cologne8 and grid4x4, each left out in turn"
_NOT_BLIND = (
    "a replay on the committed logs of maps whose truths were seen while the rule "
    "and design were chosen, not a blind result (docs/validity_protocol.md "
    "freezes its blind judgment on four more maps)"
)

TRUST: dict[tuple[str, str, str | None], dict[str, Any]] = {
    ("traffic", "oneshot", "dqn"): {
        "studies": _TRAFFIC,
        "rows": _IDQN,
        "spearman": [0.69, 0.67, 0.63],
        "regret": ["2.3 %", "7.6 %", "4.5 %"],
        "cost_share": 0.048,
        "settings": "one shared training of 200 episodes, 1 greedy episode per "
        "mask, then halving of the 3 best",
    },
    ("traffic", "oneshot", "ppo"): {
        "studies": _TRAFFIC,
        "rows": _IPPO,
        "spearman": [0.86, 0.86, 0.75],
        "regret": ["4.7 %", "1.3 %", "3.4 %"],
        "cost_share": 0.048,
        "settings": "one shared training of 200 episodes, 1 greedy episode per "
        "mask, then halving of the 3 best",
    },
    ("traffic", "train", "dqn"): {
        "studies": _TRAFFIC,
        "rows": _IDQN,
        "spearman": [0.79, 0.91, 0.96],
        "regret": ["0-2.3 %", "0 %", "3.1-4.5 %"],
        "cost_share": "0.14-0.24",
        "settings": "successive halving from 11 episodes, eta 3, 2 seeds",
    },
    ("traffic", "train", "ppo"): {
        "studies": _TRAFFIC,
        "rows": _IPPO,
        "spearman": [0.82, 0.68, 0.75],
        "regret": ["0.3-5.2 %", "0-6.5 %", "0 %"],
        "cost_share": "0.14-0.24",
        "settings": "successive halving from 11 episodes, eta 3, 2 seeds",
    },
    # The prior and its confirmation: replayed from the judged maps' committed logs,
    # each map left out in turn (experiments/confirm_replay.py, whose output
    # docs/confirm_replay.json tests/test_trust.py checks these against).
    ("traffic", "prior", "dqn"): {
        "studies": _REPLAY,
        "rows": _IDQN,
        "spearman": None,
        "regret": ["2.3 %", "0 %", "0 %"],
        "cost_share": 0.0,
        "settings": "the min-max rule over the other maps' truths, no training",
        "caveat": _NOT_BLIND,
    },
    ("traffic", "prior", "ppo"): {
        "studies": _REPLAY,
        "rows": _IPPO,
        "spearman": None,
        "regret": ["0.6 %", "9.1 %", "3.1 %"],
        "cost_share": 0.0,
        "settings": "the min-max rule over the other maps' truths, no training",
        "caveat": _NOT_BLIND,
    },
    ("traffic", "prior-confirm", "dqn"): {
        "studies": _REPLAY,
        "rows": _IDQN,
        "spearman": None,
        "regret": ["2.3-5.2 %", "0 %", "0 %"],
        "cost_share": 1 / 62,
        "settings": "the prior's top 5 trained 20 episodes on one seed: 1 "
        "training run; one range per map over seeds 0 and 1",
        "caveat": _NOT_BLIND,
    },
    ("traffic", "prior-confirm", "ppo"): {
        "studies": _REPLAY,
        "rows": _IPPO,
        "spearman": None,
        "regret": ["4.7-5.4 %", "2.9-6.1 %", "2.0-4.8 %"],
        "cost_share": 1 / 62,
        "settings": "the prior's top 5 trained 20 episodes on one seed: 1 "
        "training run; one range per map over seeds 0 and 1",
        "caveat": _NOT_BLIND,
    },
    ("traffic", "tail", None): {
        "studies": _TRAFFIC,
        "rows": _IDQN,
        "spearman": [-0.30, -0.03, -0.32],
        "regret": ["1,072 %", "2,353 %", "4,314 %"],
        "cost_share": None,
        "warning": "on traffic the random-policy tail does not predict trained "
        "agents (it is anti-correlated with IPPO), and standardized inputs "
        "(-o standardize) do not change that; use it to reproduce the paper, "
        "not to choose sensors",
    },
    ("gridworld", "tail", None): {
        "studies": "the grid world",
        "rows": ["grid world, DQN", "grid world, PPO"],
        "spearman": [0.95, 0.90],
        "regret": ["0", "0"],
        "cost_share": None,
    },
    ("gridworld", "train", "dqn"): {
        "studies": "the grid world",
        "rows": ["grid world, DQN"],
        "spearman": [0.59],
        "regret": ["0"],
        "cost_share": 0.25,
    },
    ("paddle", "train", "dqn"): {
        "studies": "Paddle hard",
        "rows": ["Paddle hard, DQN"],
        "spearman": [0.23],
        "regret": ["0.09"],
        "cost_share": 0.24,
        "settings": "successive halving, eta 3",
    },
    ("paddle", "tail", None): {
        "studies": "Paddle hard",
        "rows": ["Paddle hard, DQN"],
        "spearman": [0.02],
        "regret": ["2.62"],
        "cost_share": None,
        "warning": "on Paddle the random-policy tail does not predict trained agents",
    },
}
"""(kind, scorer, learner or None for the tail): what docs/validity.md measured.
``spearman`` is the rank correlation with trained agents per study (for ``train``,
that of the best short training), ``regret`` the chosen mask's shortfall from the
best trained mask, ``cost_share`` the training spent over training every mask."""


def default_scorer(kind: str) -> tuple[str, str | None]:
    """The scorer and learner ``search`` uses on a kind of problem by default."""
    return DEFAULT_SCORER.get(kind, ("train", "dqn"))


def trust(kind: str, scorer: str, algo: str | None) -> dict[str, Any]:
    """What the validity studies measured for this scorer on this kind of problem.

    A JSON-ready dict; ``validated`` is false (with a note) where no study judged it.
    """
    key = (kind, scorer, None if scorer == "tail" else algo)
    found = TRUST.get(key)
    if found is None:
        return {
            "validated": False,
            "note": f"no validity study judged --scorer {scorer}"
            + (f" with {algo}" if algo and scorer != "tail" else "")
            + f" on {kind} problems (docs/validity.md)",
        }
    return {
        "validated": True,
        "source": "docs/validity.md",
        **{k: v for k, v in found.items() if k != "rows"},
        **_blind(kind, scorer, algo),
    }


def _blind(kind: str, scorer: str, algo: str | None) -> dict[str, Any]:
    """The scorer's rows of the blind record (traffic only), for the JSON output."""
    from tscobs.validity.blind import SCORERS, blind_record

    if kind != "traffic" or scorer not in SCORERS or algo is None:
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
    who = f"{scorer}" + (f" ({algo})" if algo and scorer != "tail" else "")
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

        blind = record_line(scorer, algo)
        if blind is not None:
            line += f". {blind[0].upper()}{blind[1:]}"
    return line
