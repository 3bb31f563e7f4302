import numpy as np

from tscobs import Budget
from tscobs.studies.costs import DEFAULT_SENSORS
from tscobs.studies.literature import CATALOGUE, GROUPS, rank

TABLE_1 = {
    "A": {"occupancy", "wait"},
    "B": {"phase", "occupancy"},
    "C": {"occupancy"},
    "D": {"phase", "occupancy", "position", "speed", "spatial"},
    "E": {"occupancy", "position", "speed", "spatial"},
    "F": {"occupancy", "speed"},
    "G": {"phase", "position", "speed"},
    "H": {"occupancy", "spatial"},
    "I": {"wait"},
    "J": {"position", "speed", "spatial"},
    "K": {"occupancy"},
}


def test_the_catalogue_is_table_1():
    entries = {e.key: set(e.groups) for e in CATALOGUE}
    assert {k: entries[k] for k in TABLE_1} == TABLE_1
    assert entries["RESCO"] == {"phase", "approach", "wait", "queue", "speed"}
    assert entries["paper"] == {"phase", "wait", "queue"}
    assert all(set(e.groups) <= set(GROUPS) for e in CATALOGUE)


def test_rank_orders_by_tail_and_merges_equal_masks(landscape):
    problem = landscape(
        list(GROUPS),
        {"phase+occupancy+position+speed+spatial": 4.0, "phase+wait+queue": 2.0},
    )
    ranking = rank(
        problem,
        budget=Budget(n_policies=300, n_rollouts=1, batch_size=10),
        costs=DEFAULT_SENSORS,
    )
    first, second = ranking.rows[0], ranking.rows[1]
    assert first.keys == ("D",) and first.p_value is None
    assert second.keys == ("paper",) and second.p_value < 1e-6
    assert first.ci_low < first.tail_mean < first.ci_high
    occupancy = next(r for r in ranking.rows if "C" in r.keys)
    assert occupancy.keys == ("C", "K") and occupancy.n_groups == 1
    assert occupancy.cost == 1.0
    assert len(ranking.rows) == len(CATALOGUE) - 1  # C and K evaluated once
    means = [r.tail_mean for r in ranking.rows]
    assert means == sorted(means, reverse=True)
    # Each distinct mask is evaluated once (300 policies in tasks of 10).
    assert len(problem.calls) == len(ranking.rows)
    assert set(problem.calls.values()) == {30}
    frame = ranking.to_frame()
    assert list(frame["rank"]) == list(range(1, len(ranking.rows) + 1))
    assert np.isnan(frame["p_value"].iloc[0]) or frame["p_value"].iloc[0] is None
