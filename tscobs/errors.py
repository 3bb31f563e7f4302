"""Every exception tscobs raises, each with a message that says what is wrong.

Every error a user can cause derives from :class:`TscobsError`; the command line prints
its message on one line and exits with code 2. Each class also derives from the builtin
type a Python caller would expect, so ``except ValueError`` catches a bad number of
policies and ``except OSError`` an output that cannot be written (``KeyError`` is
avoided because its ``str()`` adds quotes). Nothing raises the bare
:class:`TscobsError`: pick the class below that fits, or add one here.

=======================  ===============  ==============================================
class                    also a           for
=======================  ===============  ==============================================
InvalidMaskError         ValueError       a mask that cannot be parsed or is empty
UnknownGroupError        ValueError       a feature group the space does not have
UnknownNameError         ValueError       a name not in its registry (problem, test...)
ProblemError             ValueError       a problem or env that cannot be used as given
SettingsError            ValueError       numbers or a combination of settings that
                                          cannot work (alpha, design, seeds, episodes)
BudgetError              ValueError       a budget that cannot work (policies, tail...)
StatsError               ValueError       a statistical comparison that cannot be made
CostsError               ValueError       sensor costs that cannot be used
ScenarioError            ValueError       a traffic scenario's files or timing
SignalError              ValueError       a signal that cannot be controlled as asked
StoreError               ValueError       a store file that cannot be used
RunError                 ValueError       a training run directory or log that holds
                                          something else, or is incomplete
StoreWriteError          OSError          a store write that failed (a full disk)
OutputError              OSError          an output file that cannot be written
MissingExtraError        ImportError      an optional dependency that is not installed
SumoNotFoundError        ImportError      SUMO or its Python bindings not installed
EnvStateError            RuntimeError     an env used out of order (step before reset)
ExecutorError            RuntimeError     a runner that cannot run (Ray unreachable)
TaskFailedError          RuntimeError     a task that failed on every try
TrainingError            RuntimeError     a training seed that failed in its worker
NotStoredError           LookupError      a replay that needs rollouts not stored
=======================  ===============  ==============================================

:class:`SumoWorkerError` is internal: the traffic env turns it into a retry or a
:class:`TaskFailedError`.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "BudgetError",
    "CostsError",
    "EnvStateError",
    "ExecutorError",
    "InvalidMaskError",
    "MissingExtraError",
    "NotStoredError",
    "OutputError",
    "ProblemError",
    "RunError",
    "ScenarioError",
    "SettingsError",
    "SignalError",
    "StatsError",
    "StoreError",
    "StoreWriteError",
    "SumoNotFoundError",
    "SumoWorkerError",
    "TaskFailedError",
    "TrainingError",
    "TscobsError",
    "UnknownGroupError",
    "UnknownNameError",
    "unknown",
]


class TscobsError(Exception):
    """Base class of every error that tscobs raises on purpose."""


# -- bad values (ValueError) -----------------------------------------------------------


class InvalidMaskError(TscobsError, ValueError):
    """A mask that cannot be parsed, or an empty one where one is needed."""


class UnknownGroupError(InvalidMaskError):
    """A feature group name that the feature space does not have."""


class UnknownNameError(TscobsError, ValueError):
    """A name (problem, policy family, test, option) that is not in its registry."""


class ProblemError(TscobsError, ValueError):
    """A problem or env that cannot be used as given (spaces, indices, options)."""


class SettingsError(TscobsError, ValueError):
    """Settings that cannot work: a number out of range, or two that do not go together.

    E.g. alpha outside (0, 1), a sequential design with an unpaired test, a seed listed
    twice, no episodes.
    """


class BudgetError(SettingsError):
    """A budget that cannot work: counts, tail, seed, memory, or a tail too small."""


class StatsError(TscobsError, ValueError):
    """A statistical comparison that cannot be made with the data given."""


class CostsError(TscobsError, ValueError):
    """Sensor costs that cannot be used: a malformed file, a group no sensor gives."""


class ScenarioError(TscobsError, ValueError):
    """A scenario that cannot be used: missing or malformed files, bad timing."""


class SignalError(TscobsError, ValueError):
    """A signal that cannot be controlled as asked (unknown id, no green phase)."""


class StoreError(TscobsError, ValueError):
    """A store file that cannot be used (not SQLite, another application's, newer)."""


class RunError(TscobsError, ValueError):
    """A training run directory or log that holds another study, or lacks a part."""


# -- files and the system (OSError, ImportError) ---------------------------------------


class StoreWriteError(TscobsError, OSError):
    """The store could not be written: the disk is full, or a write failed.

    What was stored before is kept (the failed transaction is rolled back), so the same
    command resumes from there once the write can succeed.
    """


class OutputError(TscobsError, OSError):
    """An output that cannot be written: no such folder, not writable, a folder."""


class MissingExtraError(TscobsError, ImportError):
    """An optional dependency that is not installed; the message says which extra."""


class SumoNotFoundError(MissingExtraError):
    """SUMO, or one of its Python bindings, is not installed."""


# -- running (RuntimeError, LookupError) -----------------------------------------------


class EnvStateError(TscobsError, RuntimeError):
    """An env used out of order: a step before reset, after the end, or once closed."""


class ExecutorError(TscobsError, RuntimeError):
    """A runner that cannot run its tasks (a Ray cluster that cannot be reached)."""


class TaskFailedError(ExecutorError):
    """A task failed on every try.

    Args:
        task: the :class:`~tscobs.executors.tasks.Task` or job (its ``describe()``
            names it).
        tries: how often it was tried.
        cause: the last failure.
    """

    def __init__(self, task: Any, tries: int, cause: BaseException | str) -> None:
        super().__init__(f"task failed {tries} times: {task.describe()}: {cause}")
        self.task = task


class TrainingError(TscobsError, RuntimeError):
    """A training seed that failed in its worker process."""


class NotStoredError(TscobsError, LookupError):
    """A replay needed rollouts that its store does not hold."""


class SumoWorkerError(RuntimeError):
    """The process running a simulation died, or its answers cannot be trusted.

    Internal: not a :class:`TscobsError`, because it is the env's to handle.
    """


def unknown(kind: str, name: str, valid: list[str] | tuple[str, ...]) -> str:
    """Return the message for an unknown name: what it is and what would be valid.

    Args:
        kind: what the name names, e.g. ``"problem"``.
        name: the name that was given.
        valid: the names that would have been accepted.
    """
    return f"unknown {kind} {name!r}; valid: {', '.join(valid)}"
