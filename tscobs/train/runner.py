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

This module trains one seed (:func:`train`, a :class:`~tscobs.train.settings.TrainRun`);
the seeds of a study train as jobs (:func:`tscobs.train.jobs.run_seeds`), and what a
folder records is :mod:`tscobs.train.logs`'.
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
from tscobs.train.conditioned import MaskConditionedEnv, draw_mask
from tscobs.train.dqn import DQN, DQNSettings
from tscobs.train.envs import training_env
from tscobs.train.nets import pad
from tscobs.train.ppo import PPO, PPOSettings
from tscobs.train.settings import Learner, TrainRun

__all__ = [
    "ALGORITHMS",
    "Settings",
    "episode_seed",
    "learner_from_checkpoint",
    "make_settings",
    "resolve",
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


def resolve(learner: Learner) -> Learner:
    """``learner`` with its settings: the algorithm's defaults where it has none.

    Raises:
        UnknownNameError: an unknown algorithm.
    """
    if learner.settings is not None:
        return learner
    return dataclasses.replace(learner, settings=make_settings(learner.algo))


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


def _learner_class(learner: Learner) -> tuple[type[Any], Settings]:
    """The learner's class and settings (its defaults where it has none), checked."""
    if learner.algo not in ALGORITHMS:
        raise UnknownNameError(unknown("algorithm", learner.algo, list(ALGORITHMS)))
    learner_cls, settings_cls = ALGORITHMS[learner.algo]
    settings = learner.settings if learner.settings is not None else settings_cls()
    if not isinstance(settings, settings_cls):
        raise SettingsError(
            f"{learner.algo} needs {settings_cls.__name__}, got {settings!r}"
        )
    return learner_cls, settings


def _identity(
    problem: Any, mask: Mask, run: TrainRun, settings: Settings
) -> dict[str, Any]:
    """What a checkpoint must have been trained as to be resumed."""
    identity: dict[str, Any] = {
        "algo": run.learner.algo,
        "mask": mask.bitstring,
        "episodes": int(run.episodes),
        "seed": int(run.seed),
        "reward": run.learner.reward,
        "settings": dataclasses.asdict(settings),
        # The problem too: another configuration (a smaller grid, another map's
        # files, another SUMO release) is another run.
        "problem": json.loads(json.dumps(problem.config(), default=str)),
    }
    if run.conditioned is not None:
        identity["conditioned"] = sorted(c.bitstring for c in run.conditioned)
    return identity


def _load(path: Path, remedy: str) -> Any:
    try:
        return torch.load(path, weights_only=False)
    except Exception as error:
        raise RunError(
            f"cannot read checkpoint {str(path)!r} ({type(error).__name__}); {remedy}"
        ) from None


def _resume(
    folder: Path, identity: Mapping[str, Any], run: TrainRun
) -> tuple[pd.DataFrame | None, Any]:
    """(the rows, if the folder's run is done as far as asked; its checkpoint).

    Raises:
        RunError: a checkpoint of another run, or a log that cannot be resumed.
    """
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "checkpoint.pt"
    if not path.is_file():
        return _finished_log(folder / "log.csv", run.episodes, run.until), None
    checkpoint = _load(path, "remove it to start this seed again")
    recorded = checkpoint.get("identity")
    if isinstance(recorded, dict) and "problem" not in recorded:
        recorded = {**recorded, "problem": identity["problem"]}  # before it
    if recorded != identity:
        raise RunError(
            f"{str(folder)!r} holds a run with other settings; use another "
            "run directory (--run-dir)"
        )
    rows = checkpoint["rows"]
    if len(rows) >= run.episodes and (folder / "model.pt").is_file():
        # Finished: nothing to train, rewrite or start an env for.
        return pd.DataFrame(rows[: run.stop]), None
    if run.until is not None and len(rows) >= run.until:
        return pd.DataFrame(rows[: run.until]), None  # stopped at until
    return None, checkpoint


def _episode(env: Any, learner: Any, run: TrainRun, episode: int) -> dict[str, Any]:
    """Train episode ``episode`` (0-based); its row of the log."""
    started = time.perf_counter()
    drawn: dict[str, str] = {}
    if run.conditioned is not None:
        chosen = draw_mask(run.conditioned, int(run.seed), episode)
        env.set_mask(chosen)
        drawn = {"mask": str(chosen)}
    learner.start_episode(episode)
    width = learner.width
    obs = pad(env.reset(episode_seed(int(run.seed), episode)), width)
    total = 0.0
    steps = 0
    while True:
        actions = learner.act(obs)
        step = env.step([int(a) for a in actions])
        next_obs = pad(step.obs, width)
        rewards = np.asarray(step.rewards, dtype=np.float32)
        learner.observe(obs, actions, rewards, next_obs, step.terminal, step.done)
        total += float(rewards.sum())
        steps += 1
        obs = next_obs
        if step.done:
            break
    return {
        "episode": episode + 1,
        **drawn,
        "return": total,
        "steps": steps,
        **learner.episode_stats(),
        **{k: float(v) for k, v in step.metrics.items()},
        "seconds": time.perf_counter() - started,
    }


def _new_learner(learner_cls: type[Any], env: Any, settings: Any, run: TrainRun) -> Any:
    """A fresh learner for ``env``, its generators drawn from the run's seed."""
    rng, generator = _generators(int(run.seed))
    return learner_cls(
        env.n_inputs, env.n_actions, settings, run.episodes, rng, generator
    )


def _save_checkpoint(
    folder: Path, identity: Mapping[str, Any], rows: list[Any], learner: Any
) -> None:
    saved = {
        "format": CHECKPOINT_FORMAT,
        "identity": identity,
        "rows": rows,
        "learner": learner.state(),
    }
    _save(saved, folder / "checkpoint.pt")


def _save_model(
    folder: Path, identity: Mapping[str, Any], env: Any, learner: Any
) -> None:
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


def train(
    problem: Any,
    mask: Mask | str,
    run: TrainRun,
    directory: str | os.PathLike[str] | None = None,
    progress: Progress | None = None,
) -> pd.DataFrame:
    """Train one learner per agent of ``problem``'s env under ``mask``.

    Args:
        problem: a Gymnasium or traffic problem (:func:`~tscobs.train.training_env`).
        mask: the observed feature groups (with ``run.conditioned``: the full space).
        run: the learner, its episodes and seed (its settings default to RESCO's,
            :func:`make_settings`).
        directory: where the log, checkpoints and model go; a directory with a
            checkpoint of the same run is resumed from it. ``None``: nothing is saved.
        progress: called with each finished episode's row.

    Returns:
        One row per episode (1-based ``episode``): ``return`` (summed over agents),
        ``steps``, ``seconds``, the learner's ``loss`` (and DQN's ``epsilon``), and the
        env's episode metrics (and with ``run.conditioned``, each episode's ``mask``).
    """
    learner_cls, settings = _learner_class(run.learner)
    m = problem.space.mask(mask)
    if run.conditioned is not None and m != problem.space.all():
        raise SettingsError("a mask-conditioned learner trains on the full space")
    identity = _identity(problem, m, run, settings)
    folder = Path(directory) if directory is not None else None
    checkpoint = None
    if folder is not None:
        done, checkpoint = _resume(folder, identity, run)
        if done is not None:
            return done
    env = _env(problem, m, run.learner.reward, run.conditioned)
    try:
        learner = _new_learner(learner_cls, env, settings, run)
        rows: list[dict[str, Any]] = []
        if checkpoint is not None:
            learner.load(checkpoint["learner"])
            rows = list(checkpoint["rows"])
        # A fresh run saves a checkpoint on its first episode: the log is written
        # every episode, so a log on disk always has a checkpoint to resume from,
        # even when the run is killed before the first interval is up.
        last_save = time.monotonic() if checkpoint is not None else -float("inf")
        for episode in range(len(rows), run.stop):
            row = _episode(env, learner, run, episode)
            rows.append(row)
            if folder is not None:
                last = episode + 1 == run.stop
                if last or time.monotonic() - last_save >= run.checkpoint_seconds:
                    _save_checkpoint(folder, identity, rows, learner)
                    last_save = time.monotonic()
                _write_log(rows, folder / "log.csv")
            if progress is not None:
                progress(row)
        if folder is not None and run.stop == run.episodes:
            _save_model(folder, identity, env, learner)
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
    return MaskConditionedEnv(env, problem.space.groups)


def learner_from_checkpoint(
    problem: Any, run: TrainRun, directory: str | os.PathLike[str]
) -> tuple[Any, Any]:
    """A trained learner back from its run's checkpoint, and a fresh env for it.

    ``run`` is the run as it was trained (its learner's settings given), on the
    problem's full space.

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
    saved = _load(path, "remove its folder to train again")
    learner_cls = ALGORITHMS[run.learner.algo][0]
    env = _env(problem, problem.space.all(), run.learner.reward, run.conditioned)
    learner = _new_learner(learner_cls, env, run.learner.settings, run)
    if path == model:
        learner.load_policy(saved["networks"])
    else:
        learner.load(saved["learner"])
    return learner, env
