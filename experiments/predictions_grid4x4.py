"""Mark every prediction of docs/validity_protocol.md held or missed, by its rules.

The protocol's section "How each prediction is read" turns each written prediction
into arithmetic on the judge script's outputs, so that marking them is not a
judgment made after the results are seen. This applies those rules and prints each
prediction, held or missed, with the numbers behind it.

usage: python experiments/predictions_grid4x4.py [--validate FILE] [--standardized FILE]
           [--halving FILE] [--json | --rows NAME | --scorers] [--require-all]
  --require-all: exit 1 when a prediction could not be judged (a scorer, learner or
  mask missing from the outputs), after printing the marks; the judge script uses it
  before it writes anything into docs/.
  --rows NAME: instead, the study's rows of docs/validity.md's one table, NAME in
  its first column (e.g. "grid4x4 (judged blind)");
  --scorers: instead, a table of every scorer judged, per learner.
  defaults: docs/validity_grid4x4.json, docs/validity_grid4x4_standardized.json,
  docs/validity_grid4x4_halving.json (what experiments/judge_grid4x4.sh writes).
  A rehearsal on another study's outputs needs the same scorers (a missing one makes
  its prediction "not judged", never held). A prediction in parts (1, 7, 13) is
  marked part by part and as a whole: held only if every part holds.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

VERDICT_WORDS = {True: "held", False: "missed", None: "not judged"}

LEARNERS = ("dqn", "ppo")
TAIL = "tail[policy=softmax,temperature=50]"
STANDARDIZED = "tail[policy=softmax,temperature=1.47,standardize=3]"
TRANSFER = "trained[{a}, ingolstadt7+cologne8]"
SHORT = "short-20[{a}]"
ONESHOT = "oneshot[{a}, E=200, k=1]"
FINALISTS = "oneshot[{a}, E=200, k=1] + halving of 3"
FULL = "phase+approach+wait+queue+speed"


class NotJudgedError(Exception):
    """A scorer or learner a prediction needs is not in the outputs."""


def _row(study: Mapping[str, Any], learner: str, scorer: str) -> Mapping[str, Any]:
    for row in study["scorers"]:
        if row["learner"] == learner and row["scorer"] == scorer:
            return row
    raise NotJudgedError(f"no row for {scorer} judged against {learner}")


def _finite(value: Any, what: str) -> float:
    """``value`` as a float; a NaN or infinity cannot be judged."""
    number = float(value)
    if not math.isfinite(number):
        raise NotJudgedError(f"{what} is {number}")
    return number


def _rho(study: Mapping[str, Any], learner: str, scorer: str) -> float:
    return _finite(
        _row(study, learner, scorer)["spearman"][0], f"{scorer}'s Spearman ({learner})"
    )


def _expected(value: float, low: float, high: float) -> str:
    """Whether a point estimate lies in its expected range (reported, not decisive)."""
    inside = "inside" if low <= value <= high else "outside"
    return f"{inside} the expected {low:+.2f} to {high:+.2f}"


def _truth(study: Mapping[str, Any], learner: str) -> dict[str, float]:
    found = {
        r["mask"]: float(r[study["metric"]])
        for r in study["truth"]
        if r["learner"] == learner
    }
    if not found:
        raise NotJudgedError(f"no truth for {learner}")
    return found


def _groups(mask: str) -> set[str]:
    return set(mask.split("+"))


def _behind(value: float, best: float) -> float:
    return (value - best) / abs(best)


def fewest_to_leave_out(with_: Sequence[float], without: Sequence[float]) -> int:
    """The fewest masks to leave out so that every `with` value is below every other.

    Lower is better; for a threshold t, the `with` masks at t or above and the
    `without` masks below t must go (ties at t count against the split).
    """
    cuts = sorted({*with_, *without, float("inf")})
    return min(sum(v >= t for v in with_) + sum(v < t for v in without) for t in cuts)


def check(
    study: Mapping[str, Any],
    standardized: Mapping[str, Any] | None,
    halving: Sequence[Mapping[str, Any]] | None,
) -> list[dict[str, Any]]:
    """Every prediction as {number, held (True/False/None), measured}."""
    out: list[dict[str, Any]] = []

    def judged(number: str, rule: Callable[[], tuple[bool, str]]) -> None:
        try:
            held, measured = rule()
        except NotJudgedError as missing:
            out.append({"number": number, "held": None, "measured": str(missing)})
            return
        except (KeyError, IndexError, ValueError, TypeError) as unreadable:
            # An output without a field or mask a rule reads: not judged, said so.
            out.append(
                {
                    "number": number,
                    "held": None,
                    "measured": f"could not be read ({type(unreadable).__name__}: "
                    f"{unreadable})",
                }
            )
            return
        out.append({"number": number, "held": bool(held), "measured": measured})

    def whole(number: str, parts: Sequence[str]) -> None:
        """A prediction in parts: missed if a part missed, held if every part held."""
        marks = [m for m in out if m["number"] in parts]
        held = [m["held"] for m in marks]
        verdict = False if False in held else None if None in held or not held else True
        out.append(
            {
                "number": number,
                "held": verdict,
                "measured": "; ".join(
                    f"{m['number']} {VERDICT_WORDS[m['held']]}" for m in marks
                ),
            }
        )

    def no_better_than_zero(
        source: Mapping[str, Any] | None,
        scorer: str,
        expected: Mapping[str, tuple[float, float]],
    ) -> tuple[bool, str]:
        """Each learner's interval reaches 0 or below; the expected ranges told."""
        if source is None:
            raise NotJudgedError(f"no outputs of {scorer}")
        rows = {
            a: [
                _finite(v, f"{scorer}'s interval ({a})")
                for v in _row(source, a, scorer)["spearman"]
            ]
            for a in LEARNERS
        }
        return all(r[1] <= 0 for r in rows.values()), "; ".join(
            f"{a} {r[0]:+.2f} [{r[1]:+.2f}, {r[2]:+.2f}] "
            f"({_expected(r[0], *expected[a])})"
            for a, r in rows.items()
        )

    def p1a() -> tuple[bool, str]:
        return no_better_than_zero(
            study, TAIL, {"dqn": (-0.6, 0.3), "ppo": (-0.95, 0.0)}
        )

    def p1b() -> tuple[bool, str]:
        scores = study["scores"].get(TAIL)
        if scores is None:
            raise NotJudgedError(f"no scores of {TAIL}")
        masks = _truth(study, "dqn")
        bits = {r["mask"]: r["bits"] for r in study["truth"]}
        tail = {m: _finite(scores[bits[m]], f"{TAIL}'s score of {m}") for m in masks}
        with_ = [v for m, v in tail.items() if "wait" in _groups(m)]
        without = [v for m, v in tail.items() if "wait" not in _groups(m)]
        pairs = [(w, o) for w in with_ for o in without]
        share = sum(w < o for w, o in pairs) / len(pairs)
        return share >= 0.9, f"{share:.0%} of {len(pairs)} pairs score `wait` lower"

    def p2() -> tuple[bool, str]:
        rho = {a: _rho(study, a, TRANSFER.format(a=a)) for a in LEARNERS}
        rows = {a: _row(study, a, TRANSFER.format(a=a)) for a in LEARNERS}
        share = {
            a: _finite(r["regret_share"], f"transfer's regret ({a})")
            for a, r in rows.items()
        }
        return all(rho[a] >= 0.5 and share[a] <= 0.10 for a in LEARNERS), "; ".join(
            f"{a} {rho[a]:+.2f} ({_expected(rho[a], 0.5, 0.9)}), top {rows[a]['top']} "
            f"{share[a]:.2%} behind"
            for a in LEARNERS
        )

    def p3() -> tuple[bool, str]:
        rho = {a: _rho(study, a, SHORT.format(a=a)) for a in LEARNERS}
        return all(v >= 0.5 for v in rho.values()), "; ".join(
            f"{a} {v:+.2f} ({_expected(v, 0.5, 0.9)})" for a, v in rho.items()
        )

    def p4() -> tuple[bool, str]:
        if not halving:
            raise NotJudgedError("no halving judgment")
        rows = [(s["learner"], h) for s in halving for h in s["halvings"]]
        good = [h for _, h in rows if h["regret_share"] <= 0.05 and h["cost"] <= 0.25]
        return len(good) >= 4, f"{len(good)} of {len(rows)}: " + ", ".join(
            f"{a} {h['min_episodes']}/{h['eta']:g} {h['regret_share']:.2%} "
            f"at {h['cost']:.3f}"
            for a, h in rows
        )

    def beats(scorer: str) -> Callable[[], tuple[bool, str]]:
        def rule() -> tuple[bool, str]:
            source = study if scorer == TAIL else standardized
            if source is None:
                raise NotJudgedError(f"no outputs of {scorer}")
            mine = {a: _rho(study, a, TRANSFER.format(a=a)) for a in LEARNERS}
            theirs = {a: _rho(source, a, scorer) for a in LEARNERS}
            return all(mine[a] > theirs[a] for a in LEARNERS), (
                f"transfer {_pair(mine)}; {scorer} {_pair(theirs)}"
            )

        return rule

    def p6() -> tuple[bool, str]:
        truth = _truth(study, "ppo")
        with_ = [v for m, v in truth.items() if "wait" in _groups(m)]
        without = [v for m, v in truth.items() if "wait" not in _groups(m)]
        n = fewest_to_leave_out(with_, without)
        return n <= 2, f"{n} of {len(truth)} masks to leave out"

    def p7a() -> tuple[bool, str]:
        truth = _truth(study, "dqn")
        best = sorted(truth, key=truth.__getitem__)[:5]
        return all(_groups(m) & {"approach", "queue"} for m in best), ", ".join(best)

    def p7b() -> tuple[bool, str]:
        truth = _truth(study, "dqn")
        order = sorted(truth, key=truth.__getitem__)
        worst = set(order[-8:])
        named = ("speed", "approach", "approach+speed")
        for m in named:
            if m not in truth:
                raise NotJudgedError(f"{m} is not trained for dqn")
        return all(m in worst for m in named), ", ".join(
            f"{m} {order.index(m) + 1} of {len(order)}" for m in named
        )

    def p8() -> tuple[bool, str]:
        rho = {"dqn": _rho(study, "dqn", "trained[ppo]")}
        rho["ppo"] = _rho(study, "ppo", "trained[dqn]")
        return all(v < 0.5 for v in rho.values()), _pair(rho)

    def p9() -> tuple[bool, str]:
        rho = {a: _rho(study, a, "relevance") for a in LEARNERS}
        return rho["dqn"] > rho["ppo"], _pair(rho)

    def p10() -> tuple[bool, str]:
        gap = {}
        for a in LEARNERS:
            truth = _truth(study, a)
            if FULL not in truth:
                raise NotJudgedError(f"the full space is not trained for {a}")
            gap[a] = _behind(truth[FULL], min(truth.values()))
        return gap["ppo"] <= 0.05 < gap["dqn"], "; ".join(
            f"{a} {v:.2%} behind the best" for a, v in gap.items()
        )

    def p11() -> tuple[bool, str]:
        mine = {a: _rho(study, a, ONESHOT.format(a=a)) for a in LEARNERS}
        tail = {a: _rho(study, a, TAIL) for a in LEARNERS}
        return all(mine[a] >= 0.5 and mine[a] > tail[a] for a in LEARNERS), (
            "one training "
            + ", ".join(
                f"{a} {v:+.2f} ({_expected(v, 0.5, 0.9)})" for a, v in mine.items()
            )
            + f"; tail {_pair(tail)}"
        )

    def p12() -> tuple[bool, str]:
        # "For at least one learner": one learner that holds is enough, and a
        # learner's row missing leaves it not judged only if no other holds.
        rows, missing = {}, []
        for a in LEARNERS:
            try:
                row = _row(study, a, FINALISTS.format(a=a))
                rows[a] = (
                    _finite(row["regret_share"], f"the choice's regret ({a})"),
                    _finite(row["cost_ratio"], f"the choice's cost ({a})"),
                    row["top"],
                )
            except NotJudgedError as error:
                missing.append(str(error))
        held = any(share <= 0.05 and cost <= 0.05 for share, cost, _ in rows.values())
        if not held and missing:
            raise NotJudgedError("; ".join(missing))
        return held, "; ".join(
            f"{a} {top} {share:.2%} behind at {cost:.3f}"
            for a, (share, cost, top) in rows.items()
        ) + "".join(f"; {m}" for m in missing)

    def p13a() -> tuple[bool, str]:
        return no_better_than_zero(
            standardized, STANDARDIZED, {"dqn": (-0.5, 0.3), "ppo": (-0.9, 0.0)}
        )

    for number, rule in [
        ("1a", p1a),
        ("1b", p1b),
        ("2", p2),
        ("3", p3),
        ("4", p4),
        ("5", beats(TAIL)),
        ("6", p6),
        ("7a", p7a),
        ("7b", p7b),
        ("8", p8),
        ("9", p9),
        ("10", p10),
        ("11", p11),
        ("12", p12),
        ("13a", p13a),
        ("13b", beats(STANDARDIZED)),
    ]:
        judged(number, rule)
    for number, parts in (
        ("1", ("1a", "1b")),
        ("7", ("7a", "7b")),
        ("13", ("13a", "13b")),
    ):
        whole(number, parts)
    order = {
        n: i
        for i, n in enumerate(
            [
                "1",
                "1a",
                "1b",
                "2",
                "3",
                "4",
                "5",
                "6",
                "7",
                "7a",
                "7b",
                "8",
                "9",
                "10",
                "11",
                "12",
                "13",
                "13a",
                "13b",
            ]
        )
    }
    return sorted(out, key=lambda m: order[m["number"]])


def _seconds(x: float) -> str:
    return "0 s" if abs(x) < 0.005 else f"{x:.2f} s" if abs(x) < 1 else f"{x:.3g} s"


def _share(x: float) -> str:
    return f"{100 * x:,.0f} %" if abs(x) >= 1 else f"{100 * x:.1f} %"


def _span(values: Sequence[float], show: Callable[[float], str]) -> str:
    """Sorted values as "low-high", or one value where both ends show alike."""
    low, high = show(values[0]), show(values[-1])
    return low if low == high else f"{low}-{high}"


def table_rows(
    study: Mapping[str, Any],
    standardized: Mapping[str, Any] | None,
    halving: Sequence[Mapping[str, Any]] | None,
    name: str,
) -> list[str]:
    """The study's rows of docs/validity.md's one table (a cell is blank without data).

    The tail is the softmax-50 one, short training is short-20 (the protocol's), the
    halving cell the range over its schedules, the one-training cell the scorer and
    its choice with 3 finalists, transfer the combined city maps' ranking.
    """
    other = standardized or {"scorers": []}

    def rho(row: Mapping[str, Any]) -> str:
        r = row["spearman"]
        return f"{r[0]:+.2f} [{r[1]:+.2f}, {r[2]:+.2f}]"

    def regret(row: Mapping[str, Any]) -> str:
        return f"{_seconds(row['regret'])} ({_share(row['regret_share'])})"

    def halvings(a: str) -> str:
        rows = next(h for h in halving or () if h["learner"] == a)["halvings"]
        seconds = sorted(h["regret"] for h in rows)
        shares = sorted(h["regret_share"] for h in rows)
        costs = sorted(h["cost"] for h in rows)
        return (
            f"{_span(seconds, _seconds)} ({_span(shares, _share)}), "
            f"{_span(costs, lambda c: f'{c:.2f}')}"
        )

    def oneshot(a: str) -> str:
        chosen = _row(study, a, FINALISTS.format(a=a))
        return (
            f"{rho(_row(study, a, ONESHOT.format(a=a)))}; {regret(chosen)}, "
            f"{chosen['cost_ratio']:.3f}"
        )

    def transfer(a: str) -> str:
        row = _row(study, a, TRANSFER.format(a=a))
        return f"{row['spearman'][0]:+.2f}, {_share(row['regret_share'])}"

    cells: list[Callable[[str], str]] = [
        lambda a: rho(_row(study, a, TAIL)),
        lambda a: regret(_row(study, a, TAIL)),
        lambda a: rho(_row(other, a, STANDARDIZED)),
        lambda a: "short-20 " + rho(_row(study, a, SHORT.format(a=a))),
        halvings,
        oneshot,
        transfer,
    ]
    out = []
    for a, label in (("dqn", "IDQN"), ("ppo", "IPPO")):
        row = [f"{name}, {label}", str(len(_truth(study, a)))]
        for make in cells:
            try:
                row.append(make(a))
            except (NotJudgedError, StopIteration):
                row.append("")
        out.append("| " + " | ".join(row) + " |")
    return out


def scorer_table(studies: Sequence[Mapping[str, Any] | None]) -> list[str]:
    """A markdown table of every scorer the studies' outputs judged, per learner."""
    lines = [
        "| learner | scorer | Spearman [95 % CI] | Kendall | top mask (regret) "
        "| climb (rank) | cost |",
        "|---|---|---|---|---|---|---|",
    ]
    names = {
        t["bits"]: t["mask"]
        for study in studies
        for t in (study or {}).get("truth", [])
    }
    for learner in LEARNERS:
        seen: set[str] = set()
        for study in studies:
            for r in (study or {}).get("scorers", []):
                # A scorer both judgments ran (short training, groups, the other
                # learner) is the same row twice: shown once.
                if r["learner"] != learner or r["scorer"] in seen:
                    continue
                seen.add(r["scorer"])
                rho = r["spearman"]
                top = names.get(r["top"], r["top"])
                climb = (
                    f"{names.get(r['climb'], r['climb'])} ({r['climb_rank']})"
                    if r["climb"]
                    else ""
                )
                lines.append(
                    f"| {learner} | {r['scorer']} | {rho[0]:+.2f} [{rho[1]:+.2f}, "
                    f"{rho[2]:+.2f}] | {r['kendall'][0]:+.2f} | {top} "
                    f"({_seconds(r['regret'])}, {_share(r['regret_share'])}) | "
                    f"{climb} | {r['cost_ratio']:.3f} |"
                )
    return lines


def _pair(values: Mapping[str, float]) -> str:
    return ", ".join(f"{a} {v:+.2f}" for a, v in values.items())


def _load(path: str) -> Any:
    file = Path(path)
    return json.loads(file.read_text()) if file.is_file() else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--validate", default="docs/validity_grid4x4.json")
    parser.add_argument(
        "--standardized", default="docs/validity_grid4x4_standardized.json"
    )
    parser.add_argument("--halving", default="docs/validity_grid4x4_halving.json")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--rows", metavar="NAME")
    parser.add_argument("--scorers", action="store_true")
    parser.add_argument("--require-all", action="store_true")
    args = parser.parse_args()
    study = _load(args.validate)
    if study is None:
        parser.exit(2, f"predictions: no judgment at {args.validate!r}\n")
    standardized, halving = _load(args.standardized), _load(args.halving)
    if args.scorers:
        print("\n".join(scorer_table([study, standardized])))
        return
    if args.rows:
        print("\n".join(table_rows(study, standardized, halving, args.rows)))
        return
    marks = check(study, standardized, halving)
    if args.json:
        print(json.dumps(marks, indent=2))
    else:
        for mark in marks:
            word = {True: "held", False: "MISSED", None: "not judged"}[mark["held"]]
            print(f"{mark['number']:>4}  {word:<10}  {mark['measured']}")
    unjudged = [m["number"] for m in marks if m["held"] is None]
    if args.require_all and unjudged:
        print(
            f"predictions: not judged: {', '.join(unjudged)} (a scorer, learner or "
            "mask is missing from the outputs)",
            file=sys.stderr,
        )
        sys.exit(1)


if __name__ == "__main__":
    main()
