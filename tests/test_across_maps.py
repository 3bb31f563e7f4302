"""experiments/across_maps.py: each learner's masks over several trained maps."""

import importlib.util
from pathlib import Path

import pandas as pd

SCRIPT = Path(__file__).resolve().parents[1] / "experiments" / "across_maps.py"
spec = importlib.util.spec_from_file_location("across_maps", SCRIPT)
assert spec is not None and spec.loader is not None
across_maps = importlib.util.module_from_spec(spec)
spec.loader.exec_module(across_maps)


def _study(root, values):
    """A study folder: per (learner, bits) one seed's 100 episodes, the last 10 at v."""
    for (algo, bits), v in values.items():
        log = root / f"{algo}-{bits}" / "seed-0" / "log.csv"
        log.parent.mkdir(parents=True)
        waits = [1000.0] * 90 + [v] * 10  # only the last 10 episodes count
        pd.DataFrame({"episode": range(1, 101), "waiting_time": waits}).to_csv(log)
    return root


def test_the_mask_safe_on_the_other_maps_is_judged_on_the_one_left_out(tmp_path):
    # "00011" (queue+speed) is 10 % behind on map a and the best on b; "00001" (speed)
    # the best on a and 50 % behind on b; "01000" (approach) 20 % behind on both.
    a = _study(
        tmp_path / "a",
        {
            ("dqn", "00011"): 11.0,
            ("dqn", "00001"): 10.0,
            ("dqn", "01000"): 12.0,
            ("ppo", "00011"): 1.0,
            ("ppo", "00001"): 1.0,
            ("ppo", "01000"): 1.0,
        },
    )
    b = _study(
        tmp_path / "b",
        {
            ("dqn", "00011"): 10.0,
            ("dqn", "00001"): 15.0,
            ("dqn", "01000"): 12.0,
            ("ppo", "00011"): 2.0,
            ("ppo", "00001"): 1.0,
            ("ppo", "01000"): 1.0,
        },
    )
    assert across_maps.truth(a, "dqn") == {"00001": 10.0, "00011": 11.0, "01000": 12.0}
    found = across_maps.across([a, b])
    rows = {r["mask"]: r for r in found["masks"]}
    assert abs(rows["queue+speed"]["worst"]["dqn"] - 0.10) < 1e-12
    assert abs(rows["speed"]["worst"]["dqn"] - 0.50) < 1e-12
    assert abs(rows["queue+speed"]["worst_both"] - 1.0) < 1e-12  # IPPO on b
    loo = across_maps.leave_one_out(found)
    chosen = {(r["learner"], r["left_out"]): r for r in loo}
    # Seen only b, IDQN's safest mask is queue+speed: 10 % behind on a.
    assert chosen["dqn", "a"]["mask"] == "queue+speed"
    assert abs(chosen["dqn", "a"]["behind_on_left_out"] - 0.10) < 1e-12
    # Seen only a, speed is the best there, and 50 % behind on b.
    assert chosen["dqn", "b"]["mask"] == "speed"
    assert abs(chosen["dqn", "b"]["behind_on_left_out"] - 0.50) < 1e-12
    # IPPO ties on a: the fewer groups win (speed before queue+speed and approach).
    assert chosen["ppo", "b"]["mask"] == "speed"
    # Both learners: approach is 20 % behind at worst, speed 50 %, queue+speed 100 %.
    assert [line.split(" | ")[0] for line in across_maps.table(found, 3)[2:]] == [
        "| approach",
        "| speed",
        "| queue+speed",
    ]


def test_a_study_missing_or_alone_is_one_line_and_exit_2(tmp_path, capsys):
    assert across_maps.main(["--study", str(tmp_path / "nowhere")]) == 2
    assert "is not a study folder" in capsys.readouterr().err
    _study(tmp_path / "a", {("dqn", "00001"): 1.0, ("ppo", "00001"): 1.0})
    assert across_maps.main(["--study", str(tmp_path / "a")]) == 2
    assert "at least two" in capsys.readouterr().err
