"""Training runs: episodes, logs, checkpoints, resume, and seeds in parallel processes.

A run directory holds one training study, the same problem, mask, algorithm and
settings for one or more seeds::

    RUN_DIR/settings.json        the resolved settings (every default written out)
    RUN_DIR/seed-0/log.csv       one row per episode: return, steps, seconds, loss, ...
                                 and the env's episode metrics (delay, waiting_time ...)
    RUN_DIR/seed-0/checkpoint.pt the learner's whole state (networks, optimiser, replay
                                 buffer, random generators), written every
                                 ``checkpoint_seconds`` and at the end
    RUN_DIR/seed-0/model.pt      the trained networks, at the end

Running the same study again resumes each seed from its checkpoint, and because the
checkpoint holds every random generator's state the resumed run gives exactly the
numbers an uninterrupted one would. Seed ``s`` draws its initial weights, exploration
and episode seeds from the experiment seed ``s`` (:mod:`tscobs.seeding`, stream TRAIN).
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import torch

from tscobs import seeding
from tscobs.errors import (
    OutputError,
    RunError,
    SettingsError,
    UnknownNameError,
    unknown,
)
from tscobs.features import Mask
from tscobs.outputs import Outputs
from tscobs.train.dqn import DQN, DQNSettings
from tscobs.train.envs import training_env
from tscobs.train.logs import first_difference
from tscobs.train.nets import pad
from tscobs.train.ppo import PPO, PPOSettings

__all__ = [
    "ALGORITHMS",
    "Settings",
    "episode_seed",
    "make_settings",
    "run_seeds",
    "train",
]

Settings = DQNSettings | PPOSettings

ALGORITHMS: dict[str, tuple[type[Any], type[Any]]] = {
    "dqn": (DQN, DQNSettings),
    "ppo": (PPO, PPOSettings),
}
"""Algorithm name -> (learner class, settings class)."""

CHECKPOINT_FORMAT = 1

Progress = Callable[[dict[str, Any]], None]


def make_settings(algo: str, values: Mapping[str, Any] | None = None) -> Settings:
    """The algorithm's settings: its defaults with ``values`` (strings are converted).

    Raises:
        UnknownNameError: an unknown algorithm or setting (listing the valid ones).
        TscobsError: a value of the wrong kind, or one the algorithm refuses.
    """
    if algo not in ALGORITHMS:
        raise UnknownNameError(unknown("algorithm", algo, list(ALGORITHMS)))
    cls = ALGORITHMS[algo][1]
    defaults = {f.name: f.default for f in dataclasses.fields(cls)}
    kwargs: dict[str, Any] = {}
    for key, value in (values or {}).items():
        if key not in defaults:
            raise UnknownNameError(
                f"{algo} has no setting {key!r}; valid: {', '.join(defaults)}"
            )
        kwargs[key] = _coerce(algo, key, value, defaults[key])
    try:
        return cls(**kwargs)
    except ValueError as error:
        raise SettingsError(str(error)) from None


def _coerce(algo: str, key: str, value: Any, default: Any) -> Any:
    try:
        if isinstance(default, tuple):
            items = value.split(",") if isinstance(value, str) else list(value)
            return tuple(int(str(v).strip()) for v in items if str(v).strip())
        if isinstance(default, bool):
            if isinstance(value, str):
                lowered = value.lower()
                if lowered not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(value)
                return lowered in ("true", "1", "yes")
            return bool(value)
        if isinstance(default, int):
            number = float(value)
            if not number.is_integer():
                raise ValueError(value)
            return int(number)
        return float(value)
    except (TypeError, ValueError):
        kind = {
            tuple: "integers joined by commas",
            bool: "true or false",
            int: "an integer",
        }
        raise SettingsError(
            f"{algo} setting {key}={value!r} must be "
            f"{kind.get(type(default), 'a number')}"
        ) from None


def _generators(seed: int) -> tuple[np.random.Generator, torch.Generator]:
    rng = seeding.rng(seed, seeding.TRAIN, 0)
    generator = torch.Generator()
    state = np.random.SeedSequence(seed, spawn_key=(seeding.TRAIN, 1)).generate_state(
        1, np.uint64
    )
    generator.manual_seed(int(state[0] >> np.uint64(1)))
    return rng, generator


def episode_seed(seed: int, episode: int) -> int:
    """The env seed of training episode ``episode`` (0-based) of run seed ``seed``."""
    state = np.random.SeedSequence(
        seed, spawn_key=(seeding.TRAIN, 2, int(episode))
    ).generate_state(1, np.uint32)
    return int(state[0] >> np.uint32(1))


def _write_failed(path: Path, error: BaseException) -> OutputError:
    first = (str(error).strip().splitlines() or [type(error).__name__])[0]
    return OutputError(
        f"cannot write {str(path)!r} ({first}); is the disk full? The run resumes "
        "from its last checkpoint when the same command is run again"
    )


def _save(obj: Any, path: Path) -> None:
    """torch.save, whole or not at all (a failed write is one clear error)."""
    try:
        with Outputs() as out:
            torch.save(obj, out.temp(path))
    except (OSError, RuntimeError) as error:
        raise _write_failed(path, error) from None


def _write_log(rows: list[dict[str, Any]], path: Path) -> None:
    """The episode log as CSV, whole or not at all."""
    try:
        with Outputs() as out:
            pd.DataFrame(rows).to_csv(out.temp(path), index=False)
    except OSError as error:
        raise _write_failed(path, error) from None


def _finished_log(
    path: Path, episodes: int, until: int | None = None
) -> pd.DataFrame | None:
    """A seed's log without a checkpoint: finished (returned) or refused.

    Committed studies keep their logs but not their checkpoints. A log of all
    ``episodes`` episodes is a finished seed and is never trained again (nor one of
    at least ``until`` episodes, whose first ``until`` are returned); a shorter one
    cannot be resumed, and starting over would overwrite it, so it is refused.
    """
    if not path.is_file():
        return None
    try:
        log = pd.read_csv(path)
    except (OSError, ValueError, pd.errors.ParserError):
        log = None
    done = 0 if log is None or "episode" not in log else len(log)
    if log is not None and done == episodes:
        return log if until is None else log.iloc[:until]
    if log is not None and until is not None and done >= until:
        return log.iloc[:until]
    raise RunError(
        f"{str(path)!r} holds {done} of {episodes} episodes and no checkpoint to "
        "resume from; remove that seed's folder to train it again, or use another "
        "run directory (--run-dir)"
    )


def train(
    problem: Any,
    mask: Mask | str,
    algo: str = "dqn",
    *,
    episodes: int = 100,
    seed: int = 0,
    settings: Settings | None = None,
    reward: str | None = None,
    directory: str | os.PathLike[str] | None = None,
    checkpoint_seconds: float = 30.0,
    progress: Progress | None = None,
    until: int | None = None,
    conditioned: Sequence[Mask] | None = None,
) -> pd.DataFrame:
    """Train one learner per agent of ``problem``'s env under ``mask``.

    Args:
        problem: a Gymnasium or traffic problem (:func:`~tscobs.train.training_env`).
        mask: the observed feature groups.
        algo: ``dqn`` or ``ppo``.
        episodes: training episodes.
        seed: the run's seed (initial weights, exploration, env seeds).
        settings: the algorithm's settings (default: RESCO's, :func:`make_settings`).
        reward: for traffic, the env's reward (default ``wait_norm``).
        directory: where the log, checkpoints and model go; a directory with a
            checkpoint of the same run is resumed from it. ``None``: nothing is saved.
        checkpoint_seconds: the least time between checkpoints (one is always
            written at the end).
        progress: called with each finished episode's row.
        until: stop after this many of the ``episodes`` (schedules such as DQN's
            epsilon stay those of ``episodes``), checkpoint and log written; a call
            with a greater ``until`` (or none) resumes, one with a smaller returns
            the first ``until`` rows: a stopped run is a prefix of the whole run.
        conditioned: train one mask-conditioned learner instead
            (:mod:`tscobs.train.oneshot`): ``mask`` must be the full space, and each
            episode observes a mask drawn from these (its text in the log's
            ``mask`` column).

    Returns:
        One row per episode (1-based ``episode``): ``return`` (summed over agents),
        ``steps``, ``seconds``, the learner's ``loss`` (and DQN's ``epsilon``), and the
        env's episode metrics.
    """
    if algo not in ALGORITHMS:
        raise UnknownNameError(unknown("algorithm", algo, list(ALGORITHMS)))
    learner_cls, settings_cls = ALGORITHMS[algo]
    settings = settings if settings is not None else settings_cls()
    if not isinstance(settings, settings_cls):
        raise SettingsError(f"{algo} needs {settings_cls.__name__}, got {settings!r}")
    if episodes < 1:
        raise SettingsError(f"episodes must be at least 1, got {episodes}")
    if until is not None and not 1 <= until <= episodes:
        raise SettingsError(f"until must be in [1, {episodes}], got {until}")
    stop = episodes if until is None else int(until)
    m = problem.space.mask(mask)
    if conditioned is not None and m != problem.space.all():
        raise SettingsError("a mask-conditioned learner trains on the full space")
    identity: dict[str, Any] = {
        "algo": algo,
        "mask": m.bitstring,
        "episodes": int(episodes),
        "seed": int(seed),
        "reward": reward,
        "settings": dataclasses.asdict(settings),
        # The problem too: another configuration (a smaller grid, another map's
        # files, another SUMO release) is another run.
        "problem": json.loads(json.dumps(problem.config(), default=str)),
    }
    if conditioned is not None:
        identity["conditioned"] = sorted(c.bitstring for c in conditioned)
    folder = Path(directory) if directory is not None else None
    checkpoint = None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / "checkpoint.pt"
        if path.is_file():
            try:
                checkpoint = torch.load(path, weights_only=False)
            except Exception as error:
                raise RunError(
                    f"cannot read checkpoint {str(path)!r} ({type(error).__name__}); "
                    "remove it to start this seed again"
                ) from None
            recorded = checkpoint.get("identity")
            if isinstance(recorded, dict) and "problem" not in recorded:
                recorded = {**recorded, "problem": identity["problem"]}  # before it
            if recorded != identity:
                raise RunError(
                    f"{str(folder)!r} holds a run with other settings; use another "
                    "run directory (--run-dir)"
                )
            if len(checkpoint["rows"]) >= episodes and (folder / "model.pt").is_file():
                # Finished: nothing to train, rewrite or start an env for.
                return pd.DataFrame(checkpoint["rows"][:stop])
            if until is not None and len(checkpoint["rows"]) >= until:
                return pd.DataFrame(checkpoint["rows"][:until])  # stopped at until
        else:
            finished = _finished_log(folder / "log.csv", episodes, until)
            if finished is not None:
                return finished
    env = _env(problem, m, reward, conditioned)
    try:
        rng, generator = _generators(int(seed))
        learner = learner_cls(
            env.n_inputs, env.n_actions, settings, episodes, rng, generator
        )
        rows: list[dict[str, Any]] = []
        if checkpoint is not None:
            learner.load(checkpoint["learner"])
            rows = list(checkpoint["rows"])
        width = learner.width
        # A fresh run saves a checkpoint on its first episode: the log is written
        # every episode, so a log on disk always has a checkpoint to resume from,
        # even when the run is killed before the first interval is up.
        last_save = time.monotonic() if checkpoint is not None else -float("inf")
        for episode in range(len(rows), stop):
            started = time.perf_counter()
            drawn: dict[str, str] = {}
            if conditioned is not None:
                from tscobs.train.oneshot import draw_mask

                chosen = draw_mask(conditioned, int(seed), episode)
                env.set_mask(chosen)
                drawn = {"mask": str(chosen)}
            learner.start_episode(episode)
            obs = pad(env.reset(episode_seed(int(seed), episode)), width)
            total = 0.0
            steps = 0
            while True:
                actions = learner.act(obs)
                step = env.step([int(a) for a in actions])
                next_obs = pad(step.obs, width)
                rewards = np.asarray(step.rewards, dtype=np.float32)
                learner.observe(
                    obs, actions, rewards, next_obs, step.terminal, step.done
                )
                total += float(rewards.sum())
                steps += 1
                obs = next_obs
                if step.done:
                    break
            row = {
                "episode": episode + 1,
                **drawn,
                "return": total,
                "steps": steps,
                **learner.episode_stats(),
                **{k: float(v) for k, v in step.metrics.items()},
                "seconds": time.perf_counter() - started,
            }
            rows.append(row)
            if folder is not None:
                last = episode + 1 == stop
                if last or time.monotonic() - last_save >= checkpoint_seconds:
                    _save(
                        {
                            "format": CHECKPOINT_FORMAT,
                            "identity": identity,
                            "rows": rows,
                            "learner": learner.state(),
                        },
                        folder / "checkpoint.pt",
                    )
                    last_save = time.monotonic()
                _write_log(rows, folder / "log.csv")
            if progress is not None:
                progress(row)
        if folder is not None and stop == episodes:
            _save(
                {
                    "identity": identity,
                    "agents": env.agents,
                    "n_inputs": env.n_inputs,
                    "n_actions": env.n_actions,
                    "networks": learner.policy_state(),
                },
                folder / "model.pt",
            )
            _write_log(rows, folder / "log.csv")
    finally:
        env.close()
    return pd.DataFrame(rows)


def _env(
    problem: Any, mask: Mask, reward: str | None, conditioned: Sequence[Mask] | None
) -> Any:
    env = training_env(problem, mask, reward)
    if conditioned is None:
        return env
    from tscobs.train.oneshot import MaskConditionedEnv

    return MaskConditionedEnv(env, problem.space.groups)


def learner_from_checkpoint(
    problem: Any,
    algo: str,
    episodes: int,
    seed: int,
    settings: Settings,
    reward: str | None,
    directory: str | os.PathLike[str],
    conditioned: Sequence[Mask] | None = None,
) -> tuple[Any, Any]:
    """A trained learner back from its run's checkpoint, and a fresh env for it.

    Where the checkpoint is gone but the finished run's ``model.pt`` is there (a
    fresh checkout: checkpoints are not committed, a one-training run's model is),
    the learner gets its networks from the model: enough to act greedily, which is
    all an evaluation does, and the same actions as from the checkpoint.

    Raises:
        RunError: the directory holds neither a readable checkpoint nor a model.
    """
    path = Path(directory) / "checkpoint.pt"
    model = Path(directory) / "model.pt"
    if not path.is_file() and model.is_file():
        path = model
    try:
        saved = torch.load(path, weights_only=False)
    except Exception as error:
        raise RunError(
            f"cannot read checkpoint {str(path)!r} ({type(error).__name__}); remove "
            "its folder to train again"
        ) from None
    learner_cls = ALGORITHMS[algo][0]
    env = _env(problem, problem.space.all(), reward, conditioned)
    rng, generator = _generators(int(seed))
    learner = learner_cls(
        env.n_inputs, env.n_actions, settings, episodes, rng, generator
    )
    if path == model:
        learner.load_policy(saved["networks"])
    else:
        learner.load(saved["learner"])
    return learner, env


# -- several seeds -------------------------------------------------------------------


def describe_study(
    problem_name: str,
    options: Mapping[str, Any],
    problem: Any,
    mask: Mask,
    algo: str,
    episodes: int,
    settings: Settings,
    reward: str | None,
) -> dict[str, Any]:
    return {
        "problem": problem_name,
        "options": dict(options),
        "config": json.loads(json.dumps(problem.config(), default=str)),
        "mask": str(mask),
        "bits": mask.bitstring,
        "algo": algo,
        "episodes": int(episodes),
        "reward": reward,
        "settings": json.loads(json.dumps(dataclasses.asdict(settings))),
    }


def check_study(folder: Path, described: Mapping[str, Any]) -> list[int]:
    """The seeds ``folder``'s study lists (reads only); RunError if it holds other.

    Other: another study (problem, options, mask, algo, episodes, reward, settings).
    """
    settings_path = folder / "settings.json"
    if not settings_path.is_file():
        if folder.exists() and any(folder.iterdir()):
            raise RunError(
                f"{str(folder)!r} is not empty and holds no tscobs training run; use "
                "another run directory (--run-dir)"
            )
        return []
    try:
        existing = json.loads(settings_path.read_text())
    except (OSError, ValueError):
        raise RunError(
            f"{str(settings_path)!r} is not a tscobs run's settings file"
        ) from None
    for key, value in described.items():
        if existing.get(key) != value:
            where, theirs, ours = first_difference(key, existing.get(key), value)
            raise RunError(
                f"{str(folder)!r} holds another training study ({where} is "
                f"{theirs!r}, not {ours!r}); use another run directory (--run-dir)"
            )
    return [int(s) for s in existing.get("seeds", [])]


def write_settings(folder: Path, record: Mapping[str, Any]) -> None:
    """Write a run directory's ``settings.json``, whole or not at all.

    Left as it is when it already says the same (a replay changes no file). A full
    disk or a kill part-way leaves the old file, so the same command resumes, and
    a failure is one :class:`~tscobs.errors.OutputError` line.
    """
    path = Path(folder) / "settings.json"
    text = json.dumps(record, indent=2)
    if path.is_file() and path.read_text() == text:
        return
    with Outputs() as out:
        out.temp(path).write_text(text)


def run_seeds(
    problem: Any,
    mask: Mask | str,
    algo: str = "dqn",
    *,
    directory: str | os.PathLike[str],
    seeds: Sequence[int] = (0,),
    episodes: int = 100,
    settings: Settings | None = None,
    reward: str | None = None,
    workers: int = 1,
    problem_name: str | None = None,
    options: Mapping[str, Any] | None = None,
    checkpoint_seconds: float = 30.0,
    progress: Callable[[int, dict[str, Any]], None] | None = None,
    executor: Any = None,
    address: str | None = None,
) -> dict[int, pd.DataFrame]:
    """Train one run per seed under ``directory``, ``workers`` at a time.

    The seeds run on the package's runner (:func:`tscobs.train.jobs.run_jobs`):
    ``executor`` ``serial``, ``process`` (the default with several ``workers``) or
    ``ray`` (a local cluster, or the one at ``address``), or a runner. ``progress``
    gets each episode's row as it ends (not from Ray workers).

    ``directory/settings.json`` records the study; a directory that holds another
    study (other problem, options, mask, algorithm, episodes, reward or settings) is
    refused, and seeds already trained or part way are resumed.

    Returns:
        seed -> its episode log.
    """
    m = problem.space.mask(mask)
    settings = settings if settings is not None else make_settings(algo)
    if not seeds:
        raise SettingsError("give at least one seed")
    if len(set(seeds)) != len(seeds):
        raise SettingsError(f"a seed is listed twice in {list(seeds)}")
    folder = Path(directory)
    described = describe_study(
        problem_name or problem.name,
        options or {},
        problem,
        m,
        algo,
        episodes,
        settings,
        reward,
    )
    known = check_study(folder, described)
    from tscobs.executors import make_executor
    from tscobs.train.jobs import TrainJob, run_jobs

    jobs = [
        TrainJob(
            m,
            algo,
            int(episodes),
            int(seed),
            settings,
            reward,
            # Absolute: a Ray worker's working directory is not this process's.
            str(folder.absolute() / f"seed-{int(seed)}"),
            checkpoint_seconds,
        )
        for seed in seeds
    ]

    def on_episode(job: TrainJob, row: dict[str, Any] | None) -> None:
        if progress is not None and row is not None:
            progress(job.seed, row)

    if executor is None:
        executor = "process" if workers > 1 and len(jobs) > 1 else "serial"
    # The runner before the folder: a Ray cluster that cannot be reached (or started)
    # is refused while the folder is as it was, not locked to this study.
    own = isinstance(executor, str)
    runner = (
        make_executor(executor, workers=workers, address=address) if own else executor
    )
    try:
        folder.mkdir(parents=True, exist_ok=True)
        all_seeds = sorted({*known, *(int(s) for s in seeds)})
        write_settings(folder, {**described, "seeds": all_seeds})
        run_jobs(problem, jobs, executor=runner, workers=workers, on_episode=on_episode)
    finally:
        if own:
            runner.close()
    return {int(s): pd.read_csv(folder / f"seed-{int(s)}" / "log.csv") for s in seeds}
