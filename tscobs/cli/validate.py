"""The ``validate`` command: how well each no-training score predicts trained agents."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from tscobs.cli.common import (
    budget_options,
    check_distinct,
    check_output,
    config_option,
    gather_problem_options,
    parse_options,
    progress_reporter,
    refuse_to_overwrite,
    runtime,
    setup_problem,
)
from tscobs.cli.format import print_json, text_table
from tscobs.errors import RunError, SettingsError
from tscobs.outputs import Outputs

if TYPE_CHECKING:
    from tscobs.features import Mask


@click.command("validate")
@click.argument("problem_name", metavar="PROBLEM", required=False)
@config_option
@click.option(
    "--masks",
    "mask_specs",
    multiple=True,
    help="A mask of the study (repeatable) [default: every mask of the problem].",
)
@click.option(
    "--algo",
    "algos",
    type=click.Choice(["dqn", "ppo"]),
    multiple=True,
    help="A learner (repeatable) [default: dqn].",
)
@click.option(
    "--seeds",
    "n_seeds",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Training seeds per mask and learner (seeds 0, 1, ...).",
)
@click.option(
    "--episodes",
    type=click.IntRange(min=1),
    default=100,
    show_default=True,
    help="Training episodes per seed.",
)
@click.option(
    "--last",
    type=click.IntRange(min=1),
    default=10,
    show_default=True,
    help="A mask's trained performance: the mean of each seed's last episodes.",
)
@click.option(
    "--metric",
    type=click.Choice(["return", "waiting_time", "delay"]),
    help="What masks are judged by [default: waiting_time on traffic, else return].",
)
@click.option(
    "--run-dir",
    type=click.Path(file_okay=False),
    help="The study folder (one train run directory per learner and mask; a "
    "rerun resumes) [default: results/validity/PROBLEM].",
)
@click.option(
    "--family",
    "families",
    multiple=True,
    help="A random-policy family to score with, as problem options, e.g. "
    "policy=softmax,temperature=50 (repeatable), or none: no random-policy "
    "scorer (on traffic the tails were retired, docs/validity.md) [default: the "
    "problem's own].",
)
@click.option(
    "--relevance-episodes",
    type=click.IntRange(min=0),
    default=100,
    show_default=True,
    help="Uniform-random episodes of the relevance scorer (0: skip it).",
)
@click.option(
    "--transfer",
    "transfer_dirs",
    multiple=True,
    type=click.Path(file_okay=False),
    help="Another study folder of the same feature groups (repeatable), e.g. "
    "runs/validity/ingolstadt7: the scorer trained[LEARNER, NAME] is what the same "
    "learner reached there, free since it is already trained.",
)
@click.option(
    "--oneshot",
    "oneshot_specs",
    multiple=True,
    help="A one-training scorer, E, E:K or E:K:M (repeatable): per learner, one "
    "mask-conditioned training of E episodes scores every mask by K greedy "
    "episodes each [K: 1]; with M, also halving among its M best masks, replayed "
    "on the study's runs (docs/validity.md); kept in RUN_DIR/oneshot/.",
)
@click.option(
    "--train/--no-train",
    default=True,
    show_default=True,
    help="Train what is missing first, or judge only the finished seeds.",
)
@click.option(
    "--prepare",
    is_flag=True,
    help="Only run what the scorers need (random-policy rollouts, relevance "
    "episodes, one-training runs), and neither train nor read the study's runs: "
    "for a study judged blind while its truth is trained. The same command without "
    "--prepare then judges from what it stored.",
)
@click.option(
    "--csv", "csv_path", type=click.Path(dir_okay=False), help="Write the table."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Scatter plots of each score against trained performance (first learner).",
)
@budget_options
def validate_command(
    problem_name: str | None,
    mask_specs: tuple[str, ...],
    algos: tuple[str, ...],
    n_seeds: int,
    episodes: int,
    last: int,
    metric: str | None,
    run_dir: str | None,
    families: tuple[str, ...],
    relevance_episodes: int,
    transfer_dirs: tuple[str, ...],
    oneshot_specs: tuple[str, ...],
    train: bool,
    prepare: bool,
    csv_path: str | None,
    plot_path: str | None,
    n_policies: int | None,
    n_rollouts: int | None,
    seed: int,
    tail: float,
    options: tuple[str, ...],
    batch_size: int,
    as_json: bool,
    quiet: bool,
    variant: str | None,
    **run: Any,
) -> None:
    """How well does each no-training score predict what trained agents reach?

    Trains every mask with each learner over several seeds (resumable train run
    directories), then ranks the masks by each scorer (random-policy tails, short
    training, a relevance score from uniform-random rollouts, mask size) and reports
    rank correlations with bootstrap CIs, the regret of each scorer's top mask, the
    rank of its climb's mask, and its cost in episodes. Example: tscobs validate
    gridworld --algo dqn --episodes 200

    Random-policy episodes run whole here unless --cut is given (traffic only):
    cutting keeps the tails exact, but not the mean-return scorers, which are then
    left out.
    """
    from tscobs.engine.evaluation import check_budget
    from tscobs.problems.base import can_cut
    from tscobs.problems.registry import make_problem
    from tscobs.validity import HIGHER_IS_BETTER, Family, run_study, trainable

    controlled = run.pop("controlled")
    problem, n_policies, n_rollouts = setup_problem(
        problem_name or "", options, n_policies, n_rollouts, variant, controlled
    )
    assert problem_name is not None
    from tscobs.problems.traffic import TrafficProblem

    is_traffic = isinstance(problem, TrafficProblem)
    metric = metric or ("waiting_time" if is_traffic else "return")
    if metric != "return" and not is_traffic:
        raise SettingsError(f"--metric {metric} is for traffic problems; use return")
    if last > episodes:
        raise SettingsError(f"--last {last} is more than --episodes {episodes}")
    masks = (
        [problem.space.mask(m) for m in mask_specs]
        if mask_specs
        else trainable(problem)  # a traffic agent must observe something
    )
    if len(set(masks)) < 3:
        raise SettingsError("a validity study needs at least 3 distinct masks")
    learners = list(dict.fromkeys(algos or ("dqn",)))
    check_budget(n_policies, n_rollouts, tail, seed, "paired")
    base = gather_problem_options(options, variant, controlled)
    fams = [
        Family(
            f"{problem.name}, {n_policies} x {n_rollouts}",
            problem,
            n_policies,
            n_rollouts,
            tail,
        )
    ]
    no_tail = [f for f in families if f.strip().lower() == "none"]
    if no_tail and len(families) > 1:
        raise SettingsError("--family none cannot be combined with another family")
    for spec_text in families if not no_tail else ():
        extra = parse_options(spec_text.split(","), "--family")
        fam_problem = make_problem(problem_name, {**base, **extra})
        label = ",".join(f"{k}={v}" for k, v in extra.items())
        fams.append(Family(label, fam_problem, n_policies, n_rollouts, tail))
    if families:
        fams = fams[1:]  # the named families only (none: no family at all)
    root = Path(run_dir or f"results/validity/{problem.name}")
    _refuse_a_training_run(root)
    oneshot = [_oneshot_spec(text) for text in oneshot_specs]
    transfer: dict[str, Path] = {}
    for folder in transfer_dirs:
        path = Path(folder)
        if not path.is_dir():
            raise SettingsError(f"--transfer {folder!r}: no such study folder")
        if path.resolve() == root.resolve():
            raise SettingsError(
                f"--transfer {folder!r} is this study's own folder (--run-dir): give "
                "another study's"
            )
        name = path.resolve().name
        if name in transfer:
            raise SettingsError(f"--transfer: two study folders are named {name!r}")
        transfer[name] = path
    if prepare and (csv_path or plot_path):
        raise SettingsError(
            "--prepare judges nothing, so --csv and --plot do not apply: leave them "
            "out (or leave out --prepare)"
        )
    check_output(csv_path)
    if plot_path:
        from tscobs.plots import check_plot_path

        check_plot_path(plot_path)
    check_distinct(run, problem.name, csv=csv_path, plot=plot_path)
    refuse_to_overwrite(
        {"--csv": csv_path, "--plot": plot_path},
        {},
        {
            "the study folder (--run-dir)": root,
            **{f"--transfer {name}": path for name, path in transfer.items()},
        },
    )
    import torch

    torch.set_num_threads(1)

    def on_run(algo: str, mask: Mask) -> None:
        if not quiet:
            click.echo(f"training {algo} on {mask} [{mask.bitstring}]", err=True)

    # Whole episodes unless --cut is asked for: the mean scorer needs them.
    cut = bool(run.get("cut"))
    if cut and not can_cut(problem):
        raise SettingsError(
            f"--cut: the episodes of {problem.name} cannot be cut (its rewards are not "
            "declared to be <= 0); leave out --cut"
        )
    if prepare:
        from tscobs.validity import prepare_study

        with (
            runtime(run, problem.name) as (runner, db),
            progress_reporter(None, quiet) as progress,
        ):
            spent = prepare_study(
                problem,
                masks,
                learners,
                root,
                families=fams,
                relevance_episodes=relevance_episodes,
                seed=seed,
                executor=runner,
                store=db,
                problem_name=problem_name,
                options=base,
                metric=metric,
                progress=progress,
                cut=cut,
                oneshot=oneshot,
                batch_size=batch_size,
            )
        _print_prepared(problem.name, root, spent, oneshot, as_json)
        return
    # The study's runs and the transfer folders are checked before a store is made
    # or a run trained (run_study checks them again, for library callers).
    from tscobs.validity import check_runs, check_transfer

    check_transfer(problem, transfer)
    check_runs(
        problem,
        masks,
        learners,
        root,
        episodes=episodes,
        problem_name=problem_name,
        options=base,
    )
    _refuse_damaged_logs(root, learners, masks, metric, episodes, last)
    with (
        runtime(run, problem.name) as (runner, db),
        progress_reporter(None, quiet) as progress,
    ):
        study = run_study(
            problem,
            masks,
            learners,
            root,
            seeds=list(range(n_seeds)),
            episodes=episodes,
            last=last,
            metric=metric,
            families=fams,
            relevance_episodes=relevance_episodes,
            seed=seed,
            executor=runner,
            store=db,
            train=train,
            problem_name=problem_name,
            options=base,
            workers=int(run.get("workers") or 1),
            on_run=on_run,
            progress=progress,
            cut=cut,
            transfer=transfer,
            oneshot=oneshot,
            batch_size=batch_size,
        )
    if study.skipped:
        held = ", ".join(f"{algo} on {mask.bitstring}" for algo, mask in study.skipped)
        click.echo(
            f"note: {len(study.skipped)} runs were being trained by another process "
            f"and count only with their finished seeds ({held})",
            err=True,
        )
    frame = study.to_frame()
    with Outputs() as out:
        if csv_path:
            frame.to_csv(out.temp(csv_path), index=False)
    if plot_path:
        from tscobs.plots import plot_validity

        first = learners[0]
        # The scorers judged for this learner: not another learner's short
        # training, nor its own trained values against themselves.
        judged = {r.name for r in study.reports[first]}
        plot_validity(
            {name: v for name, v in study.scores.items() if name in judged},
            {m: t.mean for m, t in study.truth[first].items()},
            plot_path,
            ylabel=f"{metric} ({first})",
            title=f"{problem.name}: scores against trained {first}",
        )
    if as_json:
        print_json(
            {
                "command": "validate",
                "problem": problem.name,
                "metric": metric,
                "higher_is_better": HIGHER_IS_BETTER[metric],
                "run_dir": str(root),
                "training_episodes": study.training_episodes,
                "truth": study.truth_frame().to_dict("records"),
                "scorers": frame.to_dict("records"),
                # Every scorer's score per mask (higher = predicted better), the
                # points of the scatter plots, for a user's own plots.
                "scores": {
                    name: {
                        m.bitstring: v
                        for m, v in sorted(
                            by_mask.items(), key=lambda kv: kv[0].bitstring
                        )
                    }
                    for name, by_mask in study.scores.items()
                },
            }
        )
        return
    for algo in learners:
        truth = study.truth[algo]
        click.echo(
            f"{problem.name}: {algo}, {len(truth)} of {len(masks)} masks trained "
            f"({n_seeds} seeds x {episodes} episodes; {metric} over the last {last}); "
            f"training every mask costs {study.training_episodes[algo]:,} episodes"
        )
        if not study.reports[algo]:
            click.echo("  fewer than 3 masks trained: nothing to judge yet")
            continue
        click.echo(
            text_table(
                [
                    "scorer",
                    "Spearman [95% CI]",
                    "Kendall",
                    "top",
                    "regret",
                    "climb",
                    "rank",
                    "episodes",
                    "cost",
                ],
                [
                    [
                        r.name,
                        f"{r.spearman[0]:+.2f} [{r.spearman[1]:+.2f}, "
                        f"{r.spearman[2]:+.2f}]",
                        f"{r.kendall[0]:+.2f}",
                        r.top.bitstring,
                        f"{r.regret:.3g} ({r.regret_share:.0%})",
                        r.climb.bitstring if r.climb is not None else "-",
                        str(r.climb_rank) if r.climb_rank is not None else "-",
                        f"{r.episodes:,}",
                        f"{r.cost_ratio:.2f}",
                    ]
                    for r in study.reports[algo]
                ],
            )
        )
    if plot_path:
        click.echo(f"figure written to {plot_path}")


def _print_prepared(
    name: str,
    root: Path,
    spent: dict[str, int],
    oneshot: list[tuple[int, ...]],
    as_json: bool,
) -> None:
    """``validate --prepare``'s report: what each scorer spent, and no truth."""
    if as_json:
        print_json(
            {
                "command": "validate",
                "problem": name,
                "prepared": spent,
                "run_dir": str(root),
                "truth_read": False,
            }
        )
        return
    click.echo(
        f"{name}: prepared for judging, without reading {root}'s runs "
        "(episodes each scorer spent, a cut one counting whole):"
    )
    for scorer, episodes in spent.items():
        click.echo(f"  {scorer}: {episodes:,}")
    if any(len(spec) > 2 for spec in oneshot):
        click.echo(
            "  the halving of a one-training scorer's finalists replays the study's "
            "runs, so it waits for the judgment"
        )


def _refuse_damaged_logs(
    root: Path,
    learners: list[str],
    masks: list[Mask],
    metric: str,
    episodes: int,
    last: int,
) -> None:
    """Read the study's logs once before the store is opened or made.

    An empty, binary or otherwise unreadable ``log.csv`` is refused by the truth's
    reader (:func:`tscobs.validity.runs.ground_truth`); reading it here, before
    :func:`runtime` opens the result store, means such a refusal leaves no store
    behind. Part-way logs are not an error: they count with their finished seeds.
    """
    from tscobs.validity.runs import ground_truth

    for algo in learners:
        ground_truth(root, algo, masks, metric=metric, episodes=episodes, last=last)


def _refuse_a_training_run(root: Path) -> None:
    """Refuse a ``--run-dir`` that is one training run (``tscobs train``'s folder).

    A study folder holds one run folder per learner and mask; a training run's
    settings file and seed folders at its top say it is a single run, and a study
    written beside them would mix the two.
    """
    if not root.is_dir():
        return
    found = sorted(
        entry.name
        for entry in root.iterdir()
        if entry.name in ("settings.json", "log.csv")
        or (entry.name.startswith("seed-") and entry.is_dir())
    )
    if found:
        raise RunError(
            f"--run-dir {str(root)!r} holds {' and '.join(found)}: it is a training "
            "run's folder (tscobs train), not a validity study's; give an empty or "
            "study folder"
        )


def _oneshot_spec(text: str) -> tuple[int, ...]:
    """``E``, ``E:K`` or ``E:K:M``: training, evaluation episodes, finalists."""
    parts = text.split(":")
    try:
        values = [int(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (1, 2, 3) or min(values, default=0) < 1:
        raise SettingsError(
            f"--oneshot {text!r}: give E, E:K or E:K:M, whole numbers of at least 1 "
            "(E training episodes, K evaluation episodes per mask, M finalists "
            "halved), e.g. 200:1 or 200:1:4"
        )
    return (values[0], values[1] if len(values) > 1 else 1, *values[2:])
