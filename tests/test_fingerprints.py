"""Store keys cover what determines a return: file contents, env specs, versions.

Also the golden returns: each named problem rolls out a fixed tiny budget, and a hash
of the returns must be the one recorded for the problem's current trajectory
version. A change to an env, a policy family or the seeding that alters what a seed
gives, without a version bump (which keeps the store from serving stale rollouts),
fails here.
"""

import hashlib
import importlib.metadata
import shutil

import gymnasium as gym
import numpy as np
import pytest

from tscobs.envs.tsc.network import custom, scenario
from tscobs.fingerprint import problem_fingerprint
from tscobs.problems.gym import GymProblem
from tscobs.problems.registry import make_problem, problem_names
from tscobs.problems.traffic import TrafficProblem
from tscobs.store import Store

# problem -> (trajectory version, SHA-256 of the golden returns, first 16 hex digits)
GOLDEN = {
    "gridworld": (1, "a37f3d8450386ec9"),
    "paddle": (1, "162e5d3c24efd81c"),
    "planted": (1, "ad03cd10ea44a55e"),
    "cologne1": (1, "5e6b00d424553320"),
    "cologne3": (1, "8068459e2f5e7c6d"),
    "cologne8": (1, "361b733cea924e97"),
    "ingolstadt1": (1, "7be93c639f3d3fe7"),
    "ingolstadt7": (1, "2a0dd33ead0f8b16"),
    "ingolstadt21": (1, "362289277da65fa1"),
    "grid4x4": (1, "9c4127eec8eac6b5"),
    "arterial4x4": (1, "b33d17f7bc40e3b2"),
}
GYM_BUDGET = {"gridworld": (30, 2), "paddle": (3, 2), "planted": (3, 2)}


def golden(name):
    if name in GYM_BUDGET:
        problem = make_problem(name)
        n_policies, n_rollouts = GYM_BUDGET[name]
    else:  # 20 decisions of 1 softmax policy
        start = scenario(name).start_time
        problem = make_problem(
            name,
            {"end_time": str(start + 200), "policy": "softmax", "temperature": "1"},
        )
        n_policies, n_rollouts = 1, 1
    try:
        r = problem.rollout(
            problem.space.all(), range(n_policies), range(n_rollouts), 0
        ).returns
    finally:
        if isinstance(problem, TrafficProblem):
            problem.env.close()
    digest = hashlib.sha256(np.ascontiguousarray(r, dtype="<f8").tobytes())
    return getattr(problem, "version", 1), digest.hexdigest()[:16]


def test_every_named_problem_has_golden_returns():
    assert set(GOLDEN) == set(problem_names())


@pytest.mark.parametrize(
    "name",
    [  # one SUMO map in the fast loop (-m "not slow"), every map in CI
        n
        if n in GYM_BUDGET or n == "ingolstadt1"
        else pytest.param(n, marks=pytest.mark.slow)
        for n in sorted(GOLDEN)
    ],
)
def test_golden_returns_of_the_current_version(name):
    if name not in GYM_BUDGET:
        pytest.importorskip("libsumo")
    version, digest = golden(name)
    recorded_version, recorded = GOLDEN[name]
    assert version == recorded_version, (
        f"{name} is at version {version}: record its golden returns ({digest})"
    )
    assert digest == recorded, (
        f"{name}'s returns changed without a version bump (got {digest}): bump the "
        "problem's trajectory version (docs/reliability.md) so stored rollouts of "
        "the old trajectories are not reused, then record the new digest here"
    )


def _copy_map(root, name, edit=None):
    for kind, pattern in (("networks", "*.net.xml"), ("routes", "*.rou.xml")):
        folder = root / kind / name
        folder.mkdir(parents=True)
        for f in sorted((scenario(name).net.parents[2] / kind / name).glob(pattern)):
            shutil.copyfile(f, folder / f.name)
    if edit is not None:
        route = next((root / "routes" / name).glob("*.rou.xml"))
        route.write_text(edit(route.read_text()))


def test_scenarios_with_the_same_file_names_get_other_fingerprints(tmp_path):
    # Two folders, files of the same names, other contents.
    _copy_map(tmp_path / "a", "cologne1")
    _copy_map(tmp_path / "b", "cologne1", edit=lambda t: t + "\n<!-- other -->")
    problems = [
        TrafficProblem(
            custom(
                root / "networks" / "cologne1" / "cologne1.net.xml",
                sorted((root / "routes" / "cologne1").glob("*.rou.xml")),
            )
        )
        for root in (tmp_path / "a", tmp_path / "b")
    ]
    a, b = (problem_fingerprint(p, 0) for p in problems)
    assert problems[0].config()["net"] == problems[1].config()["net"]
    assert a != b


def test_a_map_edited_in_place_is_not_served_its_old_rollouts(tmp_path, monkeypatch):
    shipped = problem_fingerprint(make_problem("cologne1"), 0)
    _copy_map(tmp_path / "same", "cologne1")
    monkeypatch.setenv("TSCOBS_DATA", str(tmp_path / "same"))
    assert problem_fingerprint(make_problem("cologne1"), 0) == shipped
    _copy_map(tmp_path / "edited", "cologne1", edit=lambda t: t + "\n<!-- edit -->")
    monkeypatch.setenv("TSCOBS_DATA", str(tmp_path / "edited"))
    assert problem_fingerprint(make_problem("cologne1"), 0) != shipped


def test_another_sumo_release_gets_other_keys(monkeypatch):
    # The simulator determines the returns too: rollouts of another SUMO release are
    # never served as this one's, while the release the committed stores were made
    # with keeps the keys it always had (the test below).
    from tscobs.envs.tsc import sumo

    assert sumo.installed_version() == importlib.metadata.version("libsumo")
    made = make_problem("cologne1")
    assert "sumo" not in made.config()
    monkeypatch.setattr(sumo, "installed_version", lambda: "1.29.0")
    other = make_problem("cologne1")
    assert other.config()["sumo"] == "1.29.0"
    assert problem_fingerprint(other, 0) != problem_fingerprint(made, 0)
    monkeypatch.setattr(sumo, "installed_version", lambda: sumo.STORES_MADE_WITH)
    assert problem_fingerprint(make_problem("cologne1"), 0) == problem_fingerprint(
        made, 0
    )


def test_the_committed_stores_keep_their_fingerprints():
    for name, db in (
        ("ingolstadt7", "runs/ingolstadt7_softmax50.sqlite"),
        ("cologne8", "runs/cologne8_softmax50.sqlite"),
    ):
        problem = make_problem(name, {"policy": "softmax", "temperature": "50"})
        assert "files" not in problem.config()
        with Store(db) as store:
            stored = set(store.tables()["rollouts"]["fingerprint"].unique())
        assert problem_fingerprint(problem, 0) in stored


def test_gym_problems_are_keyed_by_their_env_spec():
    groups = {"cart": [0, 1], "pole": [2, 3]}
    keys = {
        problem_fingerprint(GymProblem(make, groups), 0)
        for make in (
            lambda: gym.make("CartPole-v1"),
            lambda: gym.make("CartPole-v1", max_episode_steps=20),
            lambda: gym.make("Acrobot-v1"),  # another env, the same groups
        )
    }
    assert len(keys) == 3
    assert "env" not in make_problem("gridworld").config()  # named: as before
