"""The settings of search and literature (issue 43): built once, checked once.

Each is built from a command line the way the command builds it (click parses, the
callback builds); the fields are known answers. Every refusal of the command line is
raised while the settings are built: one line, exit code 2, and no file touched.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tscobs.cli import main
from tscobs.cli.learner import HalvingSearch, OneshotSearch, Outputs
from tscobs.cli.prior_settings import Objective, PriorSearch
from tscobs.cli.problem_args import ProblemArgs
from tscobs.cli.scorers import ScorerChoice
from tscobs.cli.search import literature_command, search_command
from tscobs.cli.search_settings import (
    Climb,
    LiteratureCommand,
    SearchCommand,
    TailSearch,
    given_flags,
)
from tscobs.cli.study_settings import Backend
from tscobs.engine.budget import Budget
from tscobs.engine.settings import ClimbRule
from tscobs.errors import TscobsError
from tscobs.problems.registry import make_problem
from tscobs.stats.sequential import SequentialDesign
from tscobs.studies.literature import GROUPS

GRIDWORLD = make_problem("gridworld").space
COSTS = (
    "sensors:\n  gps: {cost: 5, provides: [x, y]}\n  clock: {cost: 1, provides: [t]}\n"
    "  loop: {cost: 1, provides: [approach, wait, queue, speed, occupancy, position]}\n"
    "free: [phase, spatial]\n"
)


def build(*args: str) -> SearchCommand:
    """``search``'s settings from a command line, as its callback builds them."""
    ctx = search_command.make_context("search", list(args))
    with ctx:
        return SearchCommand.from_params(ctx.params, given_flags(ctx))


def test_the_tail_settings_are_the_options_given(tmp_path):
    command = build(
        "gridworld",
        *("--start", "x", "--start", "011", "--alpha", "0.1", "--correction", "none"),
        *("--policies", "40", "--rollouts", "2", "--seed", "3", "--no-store"),
        *("--csv", str(tmp_path / "t.csv"), "--look-every", "20"),
    )
    settings = command.settings
    assert isinstance(settings, TailSearch)
    assert settings.climb == Climb(
        starts=(GRIDWORLD.mask("x"), GRIDWORLD.mask("011")),
        rule=ClimbRule(
            alpha=0.1,
            test="paired",
            correction="none",
            strategy="best",
            design="sequential",
            sequential=SequentialDesign(batch=20),
        ),
    )
    assert settings.plan.budget == Budget(40, 2, 3, 0.15, 100)
    assert settings.args == ProblemArgs("gridworld", (), None, None)
    assert settings.backend == Backend("serial", None, None, None, True)
    assert settings.csv == str(tmp_path / "t.csv") and settings.paths_csv is None
    assert settings.sensor_costs is None  # neither --objective cheapest nor --costs
    # Gridworld's default scorer is the tail: the choice says so.
    assert command.choice == ScorerChoice(
        "tail",
        None,
        "the default on gridworld problems, the scorer docs/validity.md trusts "
        "most there (another: --scorer)",
    )
    assert not tmp_path.joinpath("t.csv").exists()  # built, nothing written


def test_the_cheapest_objective_races_nothing_and_every_start_is_none(tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text(COSTS)
    settings = build(
        *("gridworld", "--objective", "cheapest", "--costs", str(costs)),
        *("--start", "every", "--margin", "2"),
    ).settings
    assert isinstance(settings, TailSearch)
    assert settings.climb.starts is None
    assert settings.climb.rule.design == "fixed"  # every mask at the full budget
    assert settings.margin == 2.0 and settings.sensor_costs is not None
    assert "fixed design" in settings.header()


def test_a_default_scorer_gives_way_to_the_tail_when_its_options_are_given():
    command = build("paddle", "--policies", "40", "--rollouts", "1", "--no-store")
    assert command.choice.scorer == "tail" and command.choice.algo is None
    assert command.choice.chosen_by.startswith(
        "the random-policy tail, whose options (--policies, --rollouts, --no-store) "
        "were given; docs/validity.md trusts --scorer train most on paddle"
    )


def test_the_halving_settings_are_the_options_and_the_validated_defaults(tmp_path):
    root = tmp_path / "runs"
    command = build(
        *("gridworld", "--scorer", "train", "--algo", "dqn", "--masks", "x"),
        *("--masks", "y", "--min-episodes", "5", "--max-episodes", "20"),
        *("--eta", "2", "--seeds", "1", "--run-dir", str(root)),
    )
    # The problem and the sensor costs take no part in the comparison.
    assert command.settings == HalvingSearch(
        args=ProblemArgs("gridworld", (), None, None),
        problem=None,
        failing=None,
        kind="gridworld",
        algo="dqn",
        masks=(GRIDWORLD.mask("x"), GRIDWORLD.mask("y")),
        metric="return",
        seed=0,
        root=root,
        objective="best",
        margin=0.0,
        outputs=Outputs(None, None, None, None),
        sensor_costs=None,
        executor="serial",
        workers=None,
        address=None,
        as_json=False,
        quiet=False,
        choice=ScorerChoice("train", "dqn"),
        robust=None,
        min_episodes=5,
        max_episodes=20,
        eta=2.0,
        n_seeds=1,
        last=10,
        plan=((5, 2),),  # two masks, eta 2: one goes on, so the first rung is last
    )
    assert not root.exists()
    defaults = build("gridworld", "--scorer", "train", "--algo", "ppo").settings
    assert isinstance(defaults, HalvingSearch)
    assert defaults.budget == (125, 1000, 2.0) and defaults.seeds == [0, 1, 2, 3, 4]
    assert defaults.root == Path("results/halving/gridworld")


def test_traffic_defaults_to_one_training_with_three_finalists(tmp_path):
    command = build("grid4x4", "--run-dir", str(tmp_path / "r"))
    settings = command.settings
    assert isinstance(settings, OneshotSearch)
    assert command.choice == ScorerChoice(
        "oneshot",
        "dqn",
        "the default on traffic problems, the scorer docs/validity.md trusts most "
        "there (another: --scorer)",
        default_finalists=3,
    )
    assert (settings.finalists, settings.halves) == (3, True)
    assert (settings.shared_episodes, settings.eval_episodes) == (200, 1)
    assert (settings.full, settings.finalist_seeds) == (100, 2)
    assert settings.metric == "waiting_time" and settings.kind == "traffic"
    assert len(settings.masks) == 31  # every mask that observes something
    named = build("grid4x4", "--scorer", "oneshot", "--algo", "ppo", "--finalists", "1")
    assert isinstance(named.settings, OneshotSearch)
    assert named.choice == ScorerChoice("oneshot", "ppo")
    assert (named.settings.finalists, named.settings.halves) == (1, False)
    assert named.settings.root == Path("results/oneshot/grid4x4-ppo")


def test_the_prior_settings_are_the_options_given(tmp_path):
    settings = build(
        *("grid4x4", "--scorer", "prior", "--algo", "dqn", "--objective", "cheapest"),
        *("--masks", "phase", "--masks", "wait", "--csv", str(tmp_path / "p.csv")),
    ).settings
    assert isinstance(settings, PriorSearch)
    assert settings.objective is Objective.CHEAPEST
    assert settings.margin == 0.05  # the prior's own default: a share of the best
    assert settings.candidates == ("10000", "00100")
    assert settings.left_out == ("grid4x4",)  # the problem's own map
    assert (settings.confirm, settings.root) == (None, None)  # nothing trains
    assert settings.csv == tmp_path / "p.csv" and settings.atlas_file is None
    confirmed = build(
        *("grid4x4", "--scorer", "prior", "--algo", "dqn"), "--confirm", "2"
    )
    assert isinstance(confirmed.settings, PriorSearch)
    assert confirmed.settings.root == Path("results/prior/grid4x4-dqn")


def test_the_literature_settings_are_the_catalogue_on_the_map():
    ctx = literature_command.make_context(
        "literature",
        ["ingolstadt7", "--policies", "4", "--tail", "0.5", "--test", "welch"],
    )
    with ctx:
        command = LiteratureCommand.from_params(ctx.params)
    plan = command.plan
    assert (plan.budget.n_policies, plan.budget.tail) == (4, 0.5)
    assert (command.test, command.alpha) == ("welch", 0.05)
    assert plan.problem.name == "ingolstadt7"
    assert command.n_masks == 12  # 13 entries, C and K share a mask
    # The catalogue's groups, whatever the map's own default observes.
    assert tuple(plan.problem.space.groups) == GROUPS


REFUSED = [
    (["gridworld", "--margin", "1"], "add --objective cheapest"),
    (["gridworld", "--eta", "3"], "--eta needs --scorer train"),
    (["gridworld", "--scorer", "oneshot", "--algo", "dqn", "--eta", "3"], "does not"),
    (["gridworld", "--scorer", "tail", "--objective", "robust"], "not --scorer tail"),
    (["gridworld", "--start", "every", "--start", "x"], "cannot be combined"),
    (["gridworld", "--objective", "cheapest"], "no sensor provides feature group 'x'"),
    (
        [
            "gridworld",
            "--objective",
            "cheapest",
            "--design",
            "sequential",
            "--costs",
            "{c}",
        ],
        "use --design fixed with it",
    ),
    (["gridworld", "--policies", "20"], "use at least 34 policies"),
    (["gridworld", "--strategy", "first"], "use --strategy best"),
    (["gridworld", "--csv", "a.csv", "--paths-csv", "a.csv"], "both name 'a.csv'"),
    (["gridworld", "--scorer", "train"], "needs --algo"),
    (
        ["gridworld", "--scorer", "train", "--algo", "dqn", "--objective", "cheapest"],
        "x",
    ),
    (
        ["gridworld", "--scorer", "train", "--algo", "dqn", "--pareto-plot", "p.txt"],
        "txt",
    ),
    (
        ["gridworld", "--scorer", "train", "--algo", "dqn", "--min-episodes", "300"],
        "300",
    ),
    (
        ["gridworld", "--scorer", "oneshot", "--algo", "dqn", "--metric", "delay"],
        "delay",
    ),
    (
        ["gridworld", "--scorer", "oneshot", "--algo", "dqn", "--executor", "stored"],
        "stored does not",
    ),
    (["grid4x4", "--scorer", "prior", "--algo", "dqn", "--run-dir", "r"], "--confirm"),
    (["grid4x4", "--scorer", "prior", "--algo", "dqn", "-o", "standardize=1"], "raw"),
    (["gridworld", "--scorer", "prior", "--algo", "dqn"], "the atlas holds truths"),
    (
        ["grid4x4", "--scorer", "train", "--algo", "dqn", "--failure-rate", "1"],
        "robust",
    ),
    (
        ["gridworld", "--scorer", "train", "--algo", "dqn", "--objective", "robust"],
        "needs --failure-rate P",
    ),
]


@pytest.mark.parametrize(("args", "words"), REFUSED)
def test_a_refusal_is_raised_while_the_settings_are_built(
    capsys, tmp_path, monkeypatch, args, words
):
    monkeypatch.chdir(tmp_path)  # where the default run directories would go
    costs = tmp_path / "costs.yaml"
    costs.write_text(COSTS)
    args = [str(costs) if a == "{c}" else a for a in args]
    with pytest.raises(TscobsError) as caught:
        build(*args)
    assert words in str(caught.value)
    code = main(["search", *args])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert "Traceback" not in err and words in err
    assert [p.name for p in tmp_path.iterdir()] == ["costs.yaml"]
    assert costs.read_text() == COSTS


def test_a_refused_output_leaves_its_input_as_it_was(capsys, tmp_path):
    costs = tmp_path / "costs.yaml"
    costs.write_text(COSTS)
    for args in (
        ["search", "gridworld", "--csv", str(costs), "--costs", str(costs)],
        [
            *("search", "gridworld", "--scorer", "oneshot", "--algo", "dqn"),
            *("--pareto-csv", str(costs), "--costs", str(costs)),
            *("--run-dir", str(tmp_path / "r")),
        ],
        ["literature", "ingolstadt7", "--csv", str(costs), "--costs", str(costs)],
    ):
        code = main(args)
        out, err = capsys.readouterr()
        assert code == 2 and out == "" and err.count("\n") == 1, err
        assert "which this command reads" in err
    assert costs.read_text() == COSTS
    assert sorted(p.name for p in tmp_path.iterdir()) == ["costs.yaml"]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["gridworld"], "needs a traffic map"),
        (["ingolstadt7", "-o", "groups=phase"], "sets the groups itself"),
        (["ingolstadt7", "--plot", "x.txt"], "txt"),
        (["ingolstadt7", "--policies", "2"], "policies"),
    ],
)
def test_literature_refuses_while_its_settings_are_built(
    capsys, tmp_path, monkeypatch, args, words
):
    monkeypatch.chdir(tmp_path)
    ctx = literature_command.make_context("literature", list(args))
    with ctx, pytest.raises(TscobsError) as caught:
        LiteratureCommand.from_params(ctx.params)
    assert words in str(caught.value)
    code = main(["literature", *args])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and words in err, err
    assert list(tmp_path.iterdir()) == []
