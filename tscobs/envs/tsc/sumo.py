"""Finding and starting SUMO from the PyPI wheels, lazily.

Backends:

* ``libsumo`` (the default): libsumo in a fresh process per simulation, forked by a
  small worker process (:mod:`.worker`) and called over a pipe, so that a simulation's
  results depend only on its seed and the calls made to it (libsumo's results depend on
  the memory layout of the process it runs in, so an in-process simulation is not a
  function of its seed: see :mod:`.worker`). Where ``os.fork`` is missing (Windows) it
  runs in-process.
* ``traci``: a SUMO program per simulation over a socket (so ``sumo-gui`` can be used);
  also one fresh process per simulation, but slower (a round trip per call).
* ``libsumo-inprocess``: libsumo in this process, one simulation per process: the
  fastest, but not reproducible (see above); for comparisons and debugging only.

Nothing is imported or looked up until a simulation starts; a missing wheel raises a
:class:`~tscobs.errors.SumoNotFoundError` that says what to install. No ``SUMO_HOME`` is
needed: the ``eclipse-sumo`` wheel ships the binaries and tools.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.metadata
import itertools
import os
import pickle
import shutil
import signal
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

from tscobs.envs.tsc import worker
from tscobs.errors import (
    EnvStateError,
    ProblemError,
    ScenarioError,
    SumoNotFoundError,
    SumoWorkerError,
    TscobsError,
    UnknownNameError,
)

__all__ = [
    "BACKENDS",
    "SumoNotFoundError",
    "SumoWorkerError",
    "Worker",
    "backend",
    "binary",
    "call_many",
    "installed_version",
    "sumo_home",
    "tool",
]

BACKENDS = ("libsumo", "traci", "libsumo-inprocess")

# The SUMO release every committed store and run was made with. A scenario's
# fingerprint names the installed release only when it is another one, so those keys
# stay as they were and another SUMO never reads their rollouts (nor theirs its).
STORES_MADE_WITH = "1.28.0"
INPROCESS = "libsumo-inprocess"
INSTALL = "pip install 'tscobs[sumo]' (eclipse-sumo, libsumo, sumolib, traci)"


def backend(name: str = "libsumo") -> ModuleType:
    """Import the SUMO binding of backend ``name`` (the libsumo or traci module)."""
    if name not in BACKENDS:
        raise UnknownNameError(
            f"unknown SUMO backend {name!r}; valid: {', '.join(BACKENDS)}"
        )
    if name == INPROCESS:
        name = "libsumo"
    try:
        # libsumo prints version warnings (e.g. about pyarrow) on import: keep them
        # off stdout, which carries our tables and JSON.
        with contextlib.redirect_stdout(sys.stderr):
            return _binding(name)
    except ImportError:
        raise SumoNotFoundError(f"SUMO's {name} module is missing: {INSTALL}") from None


def _binding(name: str) -> ModuleType:
    """SUMO's module ``name``: ``traci`` or ``libsumo``.

    Plain imports, which the architecture test reads: an env imports nothing by a
    computed name.
    """
    if name == "traci":
        import traci  # type: ignore[import-untyped]

        return traci
    import libsumo  # type: ignore[import-untyped]

    return libsumo


@functools.cache
def installed_version() -> str | None:
    """The release of SUMO's wheels installed here (libsumo's, else eclipse-sumo's).

    None where neither wheel is installed: then nothing can be simulated, and a store
    can only be replayed. A libsumo built from source and found on ``SUMO_HOME`` has
    no wheel metadata and is not told apart either.
    """
    for wheel in ("libsumo", "eclipse-sumo"):
        try:
            return importlib.metadata.version(wheel)
        except importlib.metadata.PackageNotFoundError:
            continue
    return None


def _homes() -> list[Path]:
    """Folders that may hold SUMO's bin/ and tools/, in order of preference.

    ``SUMO_HOME`` first when it holds them. libsumo sets it, on import, to the
    ``sumo_data`` package, which has the data files but no programs or tools, so the
    eclipse-sumo wheel's folder comes after it.
    """
    homes = []
    env = os.environ.get("SUMO_HOME")
    if env and Path(env).is_dir():
        homes.append(Path(env))
    try:
        import sumo  # type: ignore[import-untyped]
    except ImportError:
        sumo = None
    if sumo is not None:
        home = getattr(sumo, "SUMO_HOME", None)
        homes.append(Path(home) if home else Path(str(sumo.__file__)).parent)
    return homes


def sumo_home() -> Path:
    """The SUMO folder with programs and tools: ``SUMO_HOME``, else eclipse-sumo's."""
    homes = _homes()
    for home in homes:
        if (home / "bin").is_dir() or (home / "tools").is_dir():
            return home
    if homes:
        return homes[0]
    raise SumoNotFoundError(f"SUMO is not installed: {INSTALL}")


def binary(name: str = "sumo") -> str:
    """The path of a SUMO program (``sumo``, ``sumo-gui``, ``netgenerate``, ...)."""
    candidates = [
        *(home / "bin" / name for home in _homes()),
        Path(sys.executable).parent / name,
    ]
    for path in candidates:
        if path.is_file() and os.access(path, os.X_OK):
            return str(path)
    found = shutil.which(name)
    if found:
        return found
    raise SumoNotFoundError(f"SUMO's {name} program was not found: {INSTALL}")


def tool(*parts: str) -> Path:
    """The path of a script under SUMO's ``tools`` folder, e.g. ``randomTrips.py``."""
    for home in _homes():
        path = home.joinpath("tools", *parts)
        if path.is_file():
            return path
    raise SumoNotFoundError(f"SUMO tool {'/'.join(parts)} not found: {INSTALL}")


_labels = itertools.count()


ISOLATED = hasattr(os, "fork")
"""Whether ``libsumo`` runs each simulation in a fresh process (POSIX)."""


def scenario_args(scenario: Any, seed: int, tripinfo: str | None) -> list[str]:
    """SUMO's command line for one episode of ``scenario`` with simulation ``seed``.

    Vehicles never teleport (RESCO's setting); with ``tripinfo``, every trip,
    finished or not, is written there for the episode's metrics.
    """
    args = [
        *("-n", str(scenario.net)),
        *("-r", ",".join(str(r) for r in scenario.routes)),
        *("--begin", str(scenario.start_time)),
        *("--no-step-log", "--no-warnings", "--time-to-teleport", "-1"),
        *("--seed", str(seed)),
    ]
    if tripinfo is not None:
        args += [
            *("--tripinfo-output", tripinfo),
            "--tripinfo-output.write-unfinished",
        ]
    return args


def start(backend_name: str, args: list[str], gui: bool = False) -> tuple[Any, str]:
    """Start an in-process or traci simulation; returns the connection and its label.

    In-process libsumo runs one simulation per process; traci gets a fresh labelled
    connection. (The isolated ``libsumo`` backend starts through :class:`Worker`.)
    """
    module = backend(backend_name)
    cmd = [binary("sumo-gui" if gui else "sumo"), *args]
    try:
        if backend_name in ("libsumo", INPROCESS):
            if gui:
                raise ProblemError("the GUI needs the traci backend (backend='traci')")
            module.start(cmd)
            return module, "libsumo"
        label = f"tscobs-{os.getpid()}-{next(_labels)}"
        module.start(cmd, label=label)
        return module.getConnection(label), label
    except TscobsError:
        raise
    except Exception as error:  # libsumo and traci raise their own exception types
        message = str(error).strip().splitlines()
        raise ScenarioError(
            f"SUMO could not load the scenario: {message[-1] if message else error}"
        ) from None


def _load_error(message: str) -> TscobsError:
    lines = message.strip().splitlines()
    return TscobsError(
        f"SUMO could not load the scenario: {lines[-1] if lines else message}"
    )


def states_op(states: list[tuple[str, str]]) -> tuple[Any, ...]:
    """The batch request that sets these signals' states, in the given order."""
    return ("many", "trafficlight", "setRedYellowGreenState", states)


def call_many(
    conn: Any, domain: str, name: str, many: Sequence[tuple[Any, ...]]
) -> list[Any]:
    """``[conn.<domain>.<name>(*args) for args in many]``, one trip to a Worker."""
    if isinstance(conn, Worker):
        return conn.call_many(domain, name, many)
    function = getattr(getattr(conn, domain), name)
    return [function(*args) for args in many]


# The worker's environment: fixed, so that its memory at each fork does not depend on
# the caller's shell (only what it needs to find Python's modules and libsumo's files).
_WORKER_ENV_KEYS = (
    "PYTHONPATH",
    "PYTHONHOME",
    "PYTHONUSERBASE",
    "PYTHONNOUSERSITE",
    "LD_LIBRARY_PATH",
    "DYLD_LIBRARY_PATH",
    "SUMO_HOME",
)
_WORKER_ENV_FIXED = {
    "PYTHONHASHSEED": "0",
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}
_BOOT = (
    "import runpy, sys; del sys.path[0]; "
    "runpy.run_path(sys.argv[1], run_name='__tscobs_sumo_worker__')"
)


class _Domain:
    """``worker.<domain>``: its functions are calls in the simulation's process."""

    def __init__(self, owner: Worker, domain: str) -> None:
        self._owner = owner
        self._domain = domain

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        owner, domain = self._owner, self._domain

        wait = not _no_answer(name)

        def call(*args: Any) -> Any:
            return owner._request(("call", domain, name, args), wait)

        call.__name__ = name
        setattr(self, name, call)
        return call


class Worker:
    """The ``libsumo`` backend: each simulation in a fresh process, called over a pipe.

    Used like the libsumo module (``worker.vehicle.getSpeed(v)``,
    ``worker.simulationStep(t)``); results that are SWIG objects in libsumo come as
    namespaces with the same attributes. Setters and ``simulationStep`` (which return
    ``None``) do not wait for their answer: an error they raise comes with the next call
    that returns a value (the calls run in order all the same). One worker process
    (started on the first :meth:`start`) serves one simulation at a time; :meth:`close`
    ends the simulation and :meth:`shutdown` the worker. A simulation whose process
    dies raises :class:`SumoWorkerError`; the next :meth:`start` works again.
    """

    DOMAINS = frozenset(
        {
            "busstop",
            "calibrator",
            "chargingstation",
            "edge",
            "gui",
            "inductionloop",
            "junction",
            "lane",
            "lanearea",
            "meandata",
            "multientryexit",
            "overheadwire",
            "parkingarea",
            "person",
            "poi",
            "polygon",
            "rerouter",
            "route",
            "routeprobe",
            "simulation",
            "trafficlight",
            "variablespeedsign",
            "vehicle",
            "vehicletype",
        }
    )

    def __init__(self) -> None:
        self._process: subprocess.Popen[bytes] | None = None
        self._send: Any = None
        self._receive: Any = None
        self._running = False
        self._pending = 0
        self.pid: int | None = None
        """The process id of the running simulation."""

    def _boot(self) -> None:
        from multiprocessing.connection import Connection

        backend("libsumo")  # fails here, saying what to install, if it is missing
        from_parent, to_worker = os.pipe()
        from_worker, to_parent = os.pipe()
        env = {k: os.environ[k] for k in _WORKER_ENV_KEYS if k in os.environ}
        env.update(_WORKER_ENV_FIXED)
        try:
            self._process = subprocess.Popen(
                [
                    sys.executable,
                    "-c",
                    _BOOT,
                    str(worker.__file__),
                    str(from_parent),
                    str(to_parent),
                ],
                pass_fds=(from_parent, to_parent),
                env=env,
                stdin=subprocess.DEVNULL,
            )
        except BaseException:
            os.close(to_worker)
            os.close(from_worker)
            raise
        finally:
            os.close(from_parent)
            os.close(to_parent)
        self._send = Connection(to_worker, readable=False)
        self._receive = Connection(from_worker, writable=False)

    def _exchange(self, message: tuple[Any, ...], wait: bool = True) -> tuple[Any, ...]:
        """Send a request; unless ``wait`` is false, wait for its answer.

        Requests sent without waiting (setters, simulation steps: their answer is
        ``None``) are answered in order before the next awaited one; the first error
        among them is raised then (a dead simulation's at once).
        """
        if self._send is None:
            raise SumoWorkerError("the SUMO worker has been shut down")
        try:
            self._send.send(message)
            self._pending += 1
            # (A bound on the answers left in the pipe, so that neither side blocks.)
            if not wait and self._pending < _MAX_PENDING:
                return ("ok", None)
            failed: tuple[Any, ...] | None = None
            while True:
                reply: tuple[Any, ...] = self._receive.recv()
                self._pending -= 1
                if reply[0] != "ok" and reply[1] == worker.DIED:
                    self._pending = 0  # what it had not answered will never be
                    return reply
                if self._pending == 0:
                    break
                if reply[0] != "ok" and failed is None:
                    failed = reply
            if failed is not None:
                return failed
        except (EOFError, OSError, pickle.UnpicklingError) as error:
            process = self._process
            code = process.poll() if process is not None else None
            self._broken()
            why = (
                f"the SUMO worker exited with status {code} (see its messages above)"
                if code is not None
                else f"the SUMO process died ({error!r})"
            )
            raise SumoWorkerError(f"{why} during {message[0]!r}") from None
        except BaseException:
            # Interrupted mid-request: the next answer would be this one's.
            self._broken()
            raise
        return reply

    def _broken(self) -> None:
        self._running = False
        self.shutdown()

    def _request(self, message: tuple[Any, ...], wait: bool = True) -> Any:
        if not self._running:
            raise EnvStateError("no simulation is running in the SUMO worker")
        reply = self._exchange(message, wait)
        if reply[0] == "ok":
            return reply[1]
        if reply[1] == worker.DIED:
            self._running = False
            self.pid = None
        raise _remote_error(reply[1], reply[2])

    def start(self, cmd: Sequence[str]) -> Worker:
        """Start a simulation (``cmd``: SUMO's command line) in a fresh process."""
        if self._running:
            self.close()
        if self._send is None:
            self._boot()
        reply = self._exchange(("start", list(cmd)))
        if reply[0] != "ok":
            if reply[1] == worker.DIED:
                raise _remote_error(reply[1], reply[2])
            raise _load_error(reply[2])
        self.pid = int(reply[1])
        self._running = True
        return self

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        if name in self.DOMAINS:
            value: Any = _Domain(self, name)
        else:
            wait = not _no_answer(name)

            def value(*args: Any) -> Any:
                return self._request(("call", None, name, args), wait)

            value.__name__ = name
        setattr(self, name, value)
        return value

    def call_many(
        self, domain: str, name: str, many: Sequence[tuple[Any, ...]]
    ) -> list[Any]:
        """``[<domain>.<name>(*args) for args in many]`` in one round trip."""
        if _no_answer(name):
            self._request(("many", domain, name, list(many)), wait=False)
            return [None] * len(many)
        result: list[Any] = self._request(("many", domain, name, list(many)))
        return result

    def batch(self, requests: Sequence[tuple[Any, ...]]) -> list[Any]:
        """Run ``call``, ``many``, ``read`` and ``measure`` requests in one round trip.

        Returns their values, in order. The first request to fail raises here, and
        those after it are not run.
        """
        result: list[Any] = self._request(("batch", list(requests)))
        return result

    def close(self) -> None:
        """End the running simulation (its outputs are written when this returns)."""
        if self._running:
            self._running = False
            try:
                reply = self._exchange(("close",))
            finally:
                self.pid = None
            if reply[0] != "ok" and reply[1] != worker.DIED:
                raise _remote_error(reply[1], reply[2])

    def shutdown(self) -> None:
        """Stop the worker process (ending a running simulation)."""
        self._running = False
        self._pending = 0
        for connection in (self._send, self._receive):
            if connection is not None:
                with contextlib.suppress(OSError):
                    connection.close()
        self._send = self._receive = None
        if self.pid is not None:
            # A running simulation would only notice at its next request.
            with contextlib.suppress(OSError):
                os.kill(self.pid, signal.SIGKILL)
            self.pid = None
        process, self._process = self._process, None
        if process is not None:
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


_MAX_PENDING = 256


def _no_answer(name: str) -> bool:
    # libsumo's setters and simulationStep return None: no need to wait for them.
    return name == "simulationStep" or name.startswith("set")


def _remote_error(kind: str, message: str) -> Exception:
    """The exception a call raised in the simulation's process, as raised here."""
    if kind in ("TraCIException", "FatalTraCIError"):
        with contextlib.suppress(ImportError):
            module = backend("libsumo")
            error: Exception = getattr(module, kind)(message)
            return error
    return SumoWorkerError(f"{kind}: {message}")
