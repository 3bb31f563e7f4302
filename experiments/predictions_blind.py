"""Mark round two's predictions held or missed, by the readings frozen beforehand.

docs/validity_protocol.md ("Round two") wrote 15 predictions over four maps judged
blind (cologne1, ingolstadt1, cologne3, grid3x3) and how each is read, as arithmetic,
before any of their truths was read. This script is that arithmetic: it reads only
what `experiments/judge_blind.sh MAP` wrote into docs/ (`blind_MAP.json`,
`blind_MAP_halving.json`, `blind_MAP_prior.json`; for the default rule also
grid4x4's judgment) and prints each prediction's numbers, and once all four maps are
judged, whether it held. It also applies the protocol's default rule. Written in
session 18, before any of the four was judged; it may not change the readings.

usage: python experiments/predictions_blind.py [--json] [--require-all] [--docs DIR]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).parent))
from predictions_grid4x4 import fewest_to_leave_out

DOCS = Path(__file__).resolve().parents[1] / "docs"
MAPS = ("cologne1", "ingolstadt1", "cologne3", "grid3x3")
LEARNERS = ("dqn", "ppo")
TRUTH_RUNS = 62  # training runs of a truth, per learner: 31 masks x 2 seeds
TRANSFER = "ingolstadt7+cologne8+grid4x4"
HALVING_DEFAULT = (11, 3.0)


@dataclass(frozen=True)
class Pair:
    """One (map, learner) judged: every figure a reading needs."""

    map: str
    algo: str
    validate: Mapping[str, Any]
    halving: Mapping[str, Any]
    prior: Mapping[str, Any]

    def row(self, scorer: str) -> Mapping[str, Any]:
        for row in self.validate["scorers"]:
            if row["learner"] == self.algo and row["scorer"] == scorer:
                return row
        raise KeyError(f"{self.map}: no scorer {scorer!r} for {self.algo}")

    def rho(self, scorer: str) -> float:
        return float(self.row(scorer)["spearman"][0])

    def regret(self, scorer: str) -> float:
        return float(self.row(scorer)["regret_share"])

    def truth(self) -> dict[str, float]:
        metric = self.validate["metric"]
        return {
            r["mask"]: float(r[metric])
            for r in self.validate["truth"]
            if r["learner"] == self.algo
        }

    def schedules(self) -> list[Mapping[str, Any]]:
        study = next(h for h in self.halving if h["learner"] == self.algo)
        return list(study["halvings"])

    def default_halving(self) -> Mapping[str, Any]:
        low, eta = HALVING_DEFAULT
        return next(
            h
            for h in self.schedules()
            if h["min_episodes"] == low and float(h["eta"]) == eta
        )

    @property
    def name(self) -> str:
        return f"{self.map} {self.algo}"


def load(name: str, docs: Path = DOCS) -> list[Pair] | None:
    """Both learners' pairs of a judged map, or None before its judgment."""
    paths = [
        docs / f"blind_{name}{suffix}.json" for suffix in ("", "_halving", "_prior")
    ]
    if not all(p.is_file() for p in paths):
        return None
    validate, halving, prior = (json.loads(p.read_text()) for p in paths)
    return [Pair(name, a, validate, halving, prior[a]) for a in LEARNERS]


def _groups(mask: str) -> set[str]:
    return set(mask.split("+"))


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def _count(pairs: Sequence[Pair], test: Callable[[Pair], bool]) -> int:
    return sum(1 for p in pairs if test(p))


def _listing(pairs: Sequence[Pair], show: Callable[[Pair], str]) -> str:
    return "; ".join(f"{p.name} {show(p)}" for p in pairs)


def _oneshot(algo: str) -> str:
    return f"oneshot[{algo}, E=200, k=1]"


def readings(pairs: Sequence[Pair], docs: Path = DOCS) -> list[tuple[str, bool, str]]:
    """(number, held, measured) for each prediction, over the pairs given."""

    def prior(p: Pair, which: str) -> float:
        return float(p.prior[which]["regret_share"])

    out: list[tuple[str, bool, str]] = []

    def add(number: str, held: bool, measured: str) -> None:
        out.append((number, held, measured))

    for number, which, top in (("1", "prior", 0.15), ("2", "prior+confirm", 0.10)):
        within = _count(pairs, lambda p, w=which: prior(p, w) <= 0.05)
        worst = max(prior(p, which) for p in pairs)
        add(
            number,
            within >= 5 and worst <= top,
            f"{within} of {len(pairs)} within 5 %, worst {_pct(worst)}: "
            + _listing(pairs, lambda p, w=which: _pct(prior(p, w))),
        )
    worst_pc = max(prior(p, "prior+confirm") for p in pairs)
    worst_p = max(prior(p, "prior") for p in pairs)
    add(
        "3",
        worst_pc <= worst_p,
        f"worst with the confirmation {_pct(worst_pc)}, prior alone {_pct(worst_p)}",
    )
    idqn = [p for p in pairs if p.algo == "dqn"]
    mean_pc = statistics.mean(prior(p, "prior+confirm") for p in idqn)
    mean_p = statistics.mean(prior(p, "prior") for p in idqn)
    add(
        "4",
        mean_pc >= mean_p,
        f"IDQN mean with the confirmation {_pct(mean_pc)}, alone {_pct(mean_p)}",
    )
    rho_prior = {p.name: float(p.prior["prior"]["spearman"]) for p in pairs}
    n = _count(pairs, lambda p: rho_prior[p.name] >= 0.5)
    add(
        "5",
        n >= 6,
        f"{n} of {len(pairs)} at +0.5 or more: "
        + _listing(pairs, lambda p: f"{rho_prior[p.name]:+.2f}"),
    )

    def transfer(p: Pair) -> str:
        return f"trained[{p.algo}, {TRANSFER}]"

    ranked = _count(pairs, lambda p: p.rho(transfer(p)) >= 0.5)
    chose = _count(pairs, lambda p: p.regret(transfer(p)) <= 0.10)
    add(
        "6",
        ranked >= 6 and chose >= 6,
        f"{ranked} ranked at +0.5 or more, {chose} chose within 10 %: "
        + _listing(
            pairs, lambda p: f"{p.rho(transfer(p)):+.2f}, {_pct(p.regret(transfer(p)))}"
        ),
    )

    def finalists(p: Pair) -> Mapping[str, Any]:
        return p.row(_oneshot(p.algo) + " + halving of 3")

    n = _count(
        pairs,
        lambda p: (
            finalists(p)["regret_share"] <= 0.05 and finalists(p)["cost_ratio"] <= 0.05
        ),
    )
    add(
        "7",
        n >= 5,
        f"{n} of {len(pairs)} within 5 % at 0.05 or less: "
        + _listing(
            pairs,
            lambda p: (
                f"{_pct(finalists(p)['regret_share'])} at "
                f"{finalists(p)['cost_ratio']:.3f}"
            ),
        ),
    )
    n = _count(pairs, lambda p: p.rho(_oneshot(p.algo)) >= 0.5)
    add(
        "8",
        n >= 6,
        f"{n} of {len(pairs)}: "
        + _listing(pairs, lambda p: f"{p.rho(_oneshot(p.algo)):+.2f}"),
    )
    near = _count(pairs, lambda p: p.default_halving()["regret_share"] <= 0.05)
    costs = [h["cost"] for p in pairs for h in p.schedules()]
    add(
        "9",
        near >= 6 and all(c <= 0.25 for c in costs),
        f"11/eta-3 within 5 % in {near} of {len(pairs)}; costs {min(costs):.3f}-"
        f"{max(costs):.3f}: "
        + _listing(pairs, lambda p: _pct(p.default_halving()["regret_share"])),
    )
    n = _count(pairs, lambda p: p.rho(f"short-20[{p.algo}]") >= 0.5)
    add(
        "10",
        n >= 6,
        f"{n} of {len(pairs)}: "
        + _listing(pairs, lambda p: f"{p.rho(f'short-20[{p.algo}]'):+.2f}"),
    )

    def other(p: Pair) -> str:
        return f"trained[{'ppo' if p.algo == 'dqn' else 'dqn'}]"

    n = _count(pairs, lambda p: p.rho(other(p)) < rho_prior[p.name])
    add(
        "11",
        n >= 6,
        f"{n} of {len(pairs)}: "
        + _listing(
            pairs,
            lambda p: (
                f"other learner {p.rho(other(p)):+.2f}, prior {rho_prior[p.name]:+.2f}"
            ),
        ),
    )
    ippo = [p for p in pairs if p.algo == "ppo"]
    leave = {
        p.map: fewest_to_leave_out(
            [v for m, v in p.truth().items() if "wait" in _groups(m)],
            [v for m, v in p.truth().items() if "wait" not in _groups(m)],
        )
        for p in ippo
    }
    n = sum(1 for v in leave.values() if v <= 2)
    add(
        "12",
        n >= 3,
        f"{n} of {len(leave)} maps: "
        + "; ".join(f"{m} {v} to leave out" for m, v in leave.items()),
    )

    def five_best(p: Pair) -> list[str]:
        truth = p.truth()
        return sorted(truth, key=lambda m: truth[m])[:5]

    holds = {
        p.map: all(_groups(m) & {"approach", "queue"} for m in five_best(p))
        for p in idqn
    }
    n = sum(holds.values())
    add(
        "13",
        n >= 3,
        f"{n} of {len(holds)} maps: "
        + "; ".join(f"{p.map} {', '.join(five_best(p))}" for p in idqn),
    )
    full = "groups (more first)"
    behind = sum(1 for p in idqn if p.regret(full) > 0.05)
    close = sum(1 for p in ippo if p.regret(full) <= 0.10)
    add(
        "14",
        behind >= 3 and close >= 3,
        f"IDQN more than 5 % behind on {behind}, IPPO within 10 % on {close}: "
        + _listing(pairs, lambda p: _pct(p.regret(full))),
    )
    pick = default_rule(pairs, docs)
    add(
        "15",
        pick["training_runs"] <= 3.0 + 1e-9,
        f"the rule picks {pick['scorer']} ({pick['training_runs']:.2f} training "
        f"runs; {pick['why']})",
    )
    return out


def _grid4x4(docs: Path) -> dict[str, dict[str, float]]:
    """grid4x4's blind regrets of the one training (+3) and the default halving."""
    judged = json.loads((docs / "validity_grid4x4.json").read_text())
    halving = json.loads((docs / "validity_grid4x4_halving.json").read_text())
    found: dict[str, dict[str, float]] = {"oneshot+3": {}, "halving 11/3": {}}
    for algo in LEARNERS:
        row = next(
            r
            for r in judged["scorers"]
            if r["learner"] == algo
            and r["scorer"] == _oneshot(algo) + " + halving of 3"
        )
        found["oneshot+3"][f"grid4x4 {algo}"] = float(row["regret_share"])
        study = next(h for h in halving if h["learner"] == algo)
        low, eta = HALVING_DEFAULT
        h = next(
            h
            for h in study["halvings"]
            if h["min_episodes"] == low and float(h["eta"]) == eta
        )
        found["halving 11/3"][f"grid4x4 {algo}"] = float(h["regret_share"])
    return found


def default_rule(pairs: Sequence[Pair], docs: Path = DOCS) -> dict[str, Any]:
    """The protocol's rule: the cheapest candidate within 5 % in every blind pair."""
    grid = _grid4x4(docs)

    def oneshot_runs(p: Pair) -> float:
        row = p.row(_oneshot(p.algo) + " + halving of 3")
        return float(row["cost_ratio"]) * TRUTH_RUNS

    candidates: list[tuple[str, float, dict[str, float]]] = [
        (
            "prior",
            0.0,
            {p.name: float(p.prior["prior"]["regret_share"]) for p in pairs},
        ),
        (
            "prior+confirm",
            1.0,
            {p.name: float(p.prior["prior+confirm"]["regret_share"]) for p in pairs},
        ),
        (
            "oneshot+3",
            max(oneshot_runs(p) for p in pairs),
            {
                **{
                    p.name: p.regret(_oneshot(p.algo) + " + halving of 3")
                    for p in pairs
                },
                **grid["oneshot+3"],
            },
        ),
        (
            "halving 11/3",
            max(float(p.default_halving()["cost"]) * TRUTH_RUNS for p in pairs),
            {
                **{p.name: float(p.default_halving()["regret_share"]) for p in pairs},
                **grid["halving 11/3"],
            },
        ),
    ]
    candidates.sort(key=lambda c: c[1])
    for scorer, runs, regrets in candidates:
        if max(regrets.values()) <= 0.05:
            return {
                "scorer": scorer,
                "training_runs": runs,
                "why": "the cheapest within 5 % in every blind pair",
                "regrets": regrets,
            }
    scorer, runs, regrets = min(candidates, key=lambda c: (max(c[2].values()), c[1]))
    return {
        "scorer": scorer,
        "training_runs": runs,
        "why": f"none within 5 % everywhere; the smallest worst regret, "
        f"{_pct(max(regrets.values()))}",
        "regrets": regrets,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument(
        "--require-all",
        action="store_true",
        help="refuse unless all four maps are judged",
    )
    parser.add_argument(
        "--docs",
        type=Path,
        default=DOCS,
        help="where the judgments' outputs are (default: docs/)",
    )
    args = parser.parse_args()
    judged = {name: load(name, args.docs) for name in MAPS}
    missing = [name for name, pairs in judged.items() if pairs is None]
    if missing and args.require_all:
        print(
            f"predictions_blind: {', '.join(missing)} not judged yet", file=sys.stderr
        )
        sys.exit(2)
    pairs = [p for found in judged.values() if found for p in found]
    if not pairs:
        print("predictions_blind: no map of round two is judged yet", file=sys.stderr)
        sys.exit(2)
    final = not missing
    marked = [
        {"number": n, "held": held if final else None, "measured": text}
        for n, held, text in readings(pairs, args.docs)
    ]
    if args.json:
        print(
            json.dumps(
                {
                    "maps_judged": [m for m in MAPS if m not in missing],
                    "predictions": marked,
                },
                indent=1,
            )
        )
        return
    state = "final" if final else f"{len(MAPS) - len(missing)} of {len(MAPS)} judged"
    print(f"round two ({state}; a prediction is marked once all four are judged)")
    for p in marked:
        mark = {True: "held", False: "missed", None: "pending"}[p["held"]]
        print(f"{p['number']:>3}  {mark:<7} {p['measured']}")


if __name__ == "__main__":
    main()
