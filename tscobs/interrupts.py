"""Stopping cleanly: SIGTERM as Ctrl-C, and worker processes that outlive no parent.

* :func:`sigterm_as_interrupt` (the command line runs in it) or
  :func:`interrupt_on_sigterm`: SIGTERM raises :class:`KeyboardInterrupt` in the main
  thread, so ``kill``, a scheduler or a container stops a run the way Ctrl-C does:
  finished rollouts stay in the store and the workers are stopped. The command line
  then says ``tscobs: interrupted`` and exits with 130 after Ctrl-C, and with SIGTERM's
  conventional 143 (128 + 15) after SIGTERM, whatever the clean-up met on the way (a
  SIGTERM sent to the process group kills SUMO's processes too).
* :func:`exit_with_parent` (each worker process calls it at start): a daemon thread ends
  the worker within moments of its parent's death, however that came (SIGKILL, a
  crash, an out-of-memory kill), so no worker goes on simulating for nobody.
* :func:`starting_workers` around starting worker processes, and :func:`ignore_ctrl_c`
  in them: Ctrl-C reaches a terminal's whole process group, but only the parent acts
  on it (it stops its workers), so no worker prints a traceback, not even one still
  starting up.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from multiprocessing.connection import wait
from types import FrameType
from typing import Any

__all__ = [
    "INTERRUPTED",
    "ORPHANED",
    "exit_with_parent",
    "ignore_ctrl_c",
    "interrupt_on_sigterm",
    "sigterm_as_interrupt",
    "starting_workers",
]

ORPHANED = 75
"""The exit status of a worker that ended because its parent had gone."""

_INTERVAL = 0.5
_watching: int | None = None


_deferring = 0  # depth of starting_workers blocks in the main thread
_pending: str | None = None  # an interrupt that arrived inside one
_received: int | None = None  # the last signal turned into an interrupt

INTERRUPTED = "tscobs: interrupted"
"""What the command line says when a signal stops it."""


def _raise_interrupt(signum: int, frame: FrameType | None) -> None:
    global _pending, _received
    _received = signum
    name = signal.Signals(signum).name
    if _deferring:
        # Workers are being started: raising now could cut a worker's start-up data
        # short. starting_workers raises it when the start is done.
        _pending = name
        return
    raise KeyboardInterrupt(f"signal {name}")


def interrupt_on_sigterm() -> Any:
    """Make SIGTERM raise KeyboardInterrupt in the main thread, as SIGINT does.

    Does nothing outside the main thread (where no handler can be set) or where
    SIGTERM is ignored (by the caller's choice, e.g. ``trap '' TERM``).

    Returns:
        The previous handler, for :func:`signal.signal` to restore, or ``None`` if
        nothing was changed.
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGTERM)
    if previous is signal.SIG_IGN or previous is _raise_interrupt:
        return None
    signal.signal(signal.SIGTERM, _raise_interrupt)
    return previous


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """In this block SIGTERM raises KeyboardInterrupt (:func:`interrupt_on_sigterm`).

    The handler that was there before is put back afterwards. A block that SIGTERM
    ends (with the interrupt, or with whatever the clean-up after it raised) says
    :data:`INTERRUPTED` on stderr and raises ``SystemExit(143)``, the exit status a
    process ended by SIGTERM conventionally has, so that no traceback is shown.
    """
    global _received
    _received = None
    previous = interrupt_on_sigterm()
    previous_int = None
    if previous is not None and signal.getsignal(signal.SIGINT) is (
        signal.default_int_handler
    ):
        # Ctrl-C the same way, so that it too waits for a worker start to finish.
        previous_int = signal.signal(signal.SIGINT, _raise_interrupt)
    try:
        yield
    except BaseException:
        if _received != signal.SIGTERM:
            raise
        print(INTERRUPTED, file=sys.stderr)
        raise SystemExit(128 + signal.SIGTERM) from None
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if previous_int is not None:
            signal.signal(signal.SIGINT, previous_int)


_CTRL_C = {signal.SIGINT}
# Held back while workers start: an interrupt in the middle of writing a worker's
# start-up data would leave it to die reading half of it (a traceback on stderr).
_HELD = {signal.SIGINT, signal.SIGTERM}
_MASKS = hasattr(signal, "pthread_sigmask")


@contextlib.contextmanager
def starting_workers() -> Iterator[None]:
    """Start worker processes in this block: they start with Ctrl-C held back.

    SIGINT and SIGTERM are blocked in this thread meanwhile (delivered when the block
    ends, not lost), and an interrupt that the CLI's handler catches meanwhile (from
    any thread) is raised when the block ends, so it cannot cut a worker's start-up
    data short. A
    process started here inherits the blocked signals, so a Ctrl-C cannot interrupt
    its start-up; its :func:`ignore_ctrl_c` drops the Ctrl-C and lets SIGTERM end
    it. As multiprocessing's resource tracker does; nothing happens where
    signal masks are missing (Windows).
    """
    global _deferring, _pending
    main = threading.current_thread() is threading.main_thread()
    if main:
        _deferring += 1
    if _MASKS and os.name == "posix":
        # A spawned worker needs multiprocessing's resource tracker, which starts on
        # the first spawn and, in doing so, *unblocks* SIGINT and SIGTERM rather than
        # restoring the mask it found (CPython 3.11): start it before blocking them.
        from multiprocessing import resource_tracker

        resource_tracker.ensure_running()
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD) if _MASKS else None
    try:
        yield
    except BaseException:
        _pending = None  # leaving anyway
        raise
    finally:
        if previous is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        if main:
            _deferring -= 1
    if main and not _deferring and _pending is not None:
        name, _pending = _pending, None
        raise KeyboardInterrupt(f"signal {name}")


def ignore_ctrl_c() -> None:
    """In a worker process: ignore SIGINT (and drop one held back at its start)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if _MASKS:
        # SIGTERM was held back too while this worker started: it ends it from here.
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _HELD)


def _watch(parent: int, sentinel: Any, interval: float) -> None:
    while True:
        if sentinel is not None:
            try:
                # Readable (a pipe at its end, a process handle set) once the parent
                # has exited: the wait wakes at once.
                if wait([sentinel], timeout=interval):
                    break
            except (OSError, ValueError):  # closed by someone: poll the id alone
                sentinel = None
        else:
            time.sleep(interval)
        # An orphan is adopted by init (or a subreaper): its parent id changes.
        if os.name == "posix" and os.getppid() != parent:
            break
    os._exit(ORPHANED)


def exit_with_parent(parent: int | None = None, interval: float = _INTERVAL) -> None:
    """End this process (``os._exit``) as soon as its parent process is gone.

    For worker processes: a daemon thread waits on the parent's sentinel from
    :mod:`multiprocessing` (which wakes the moment the parent exits) and checks every
    ``interval`` seconds that the parent id is still ``parent``. The thread runs while
    the main thread is busy in Python code or in C code that releases the GIL (pipes,
    sleeps, most of NumPy and PyTorch), so a busy worker ends too; C code that holds
    the GIL delays it to the end of that call (libsumo in-process holds it for each
    ``simulationStep``, milliseconds for one env step; tscobs' default libsumo backend
    runs SUMO in a process of its own, which ends when its pipe to the worker closes).
    Calling it again in the same process does nothing.

    Args:
        parent: the parent's process id, as the parent gave it (``os.getpid()`` there):
            a parent that died before the worker got here is noticed too. Default: the
            current parent.
        interval: seconds between checks of the parent id.
    """
    global _watching
    if _watching == os.getpid():
        return
    process = multiprocessing.parent_process()
    try:
        sentinel = process.sentinel if process is not None else None
    except ValueError:  # a parent process object without one
        sentinel = None
    if parent is None:
        parent = process.pid if process is not None and process.pid else os.getppid()
    if process is not None and process.pid != parent:
        sentinel = None  # not the parent we were told of: trust the id alone
    _watching = os.getpid()
    threading.Thread(
        target=_watch,
        args=(int(parent), sentinel, float(interval)),
        name="tscobs-exit-with-parent",
        daemon=True,
    ).start()
