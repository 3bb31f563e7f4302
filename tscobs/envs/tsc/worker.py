"""The SUMO side of the ``libsumo`` backend: one fresh process per simulation.

Why: libsumo's results depend on the memory layout of the process it runs in. Given the
same seed and the very same calls, an in-process simulation can take another branch
(a vehicle at an internal junction stop that goes in one run and waits in the other)
depending only on where the C heap puts SUMO's objects, which depends on everything the
process did before: earlier simulations, the Python objects made meanwhile, and so
``PYTHONHASHSEED``. So no simulation runs in the caller's process: a small worker
process (started once per env, with a fixed environment, importing only the standard
library and libsumo) forks a child at the same steady state for every simulation, and
that child runs SUMO and answers calls over a pipe. Every simulation thus starts from
the same memory state, and its results depend only on its arguments and on the calls
made to it.

This module is run as a script in the worker (it imports nothing from tscobs, so the
worker's memory does not depend on tscobs' imports); :func:`measure_lanes` is also
imported by :mod:`.observations` for the in-process backends, so that both read and
count the same way.

Where the data is, the work is done: a decision step's reads of every observed vehicle
and RESCO's waiting counters (which need each vehicle's identity from step to step)
stay in the simulation's process, which answers with a few per-lane sums per signal
(:func:`measure_lanes`), not with a tuple per vehicle.

Protocol (pickled tuples over two pipes): ``("start", cmd)``, then any number of
``("call", domain, name, args)``, ``("many", domain, name, list_of_args)``,
``("read", requests)``, ``("measure", requests, step_length)`` and
``("batch", list_of_those)``, then ``("close",)``; every
request is answered with ``("ok", value)`` or ``("error", kind, message)``. A batch
runs its requests in order and answers once, with the list of their values (or the
first error; the requests after it are not run): the env's whole decision step is one
batch, one round trip. The simulation's process keeps the waiting counters of
``measure`` for the simulation's life (a fresh simulation starts with none).
"""

from __future__ import annotations

import types
from collections.abc import Sequence
from typing import Any

__all__ = [
    "LaneRequest",
    "MeasureRequest",
    "Summary",
    "measure_lanes",
    "plain",
    "read_lanes",
]

LaneRequest = tuple[tuple[str, ...], float, bool, bool, bool]
"""What to read for one signal: (lanes, distance, vehicles?, speed?, occupancy?)."""

MeasureRequest = tuple[tuple[str, ...], float, bool, bool, bool, int, float]
"""What to measure for one signal: (lanes, distance, vehicles?, speed?, occupancy?,
cells per lane (0: none), cell length)."""

Summary = tuple[
    list[float] | None,
    list[float] | None,
    list[float] | None,
    list[float] | None,
    list[float] | None,
    list[float] | None,
    list[float] | None,
]
"""One signal's measurement, per lane: (occupancy, approach, queue, wait, speed,
cells, cell speed); the cell lists are flat, lane by lane (n_lanes * n_cells). A list
that was not asked for is None."""

EXIT_EOF = 3
"""A simulation child's exit status when its caller has gone: the worker stops too."""

DIED = "SimulationDied"
"""The error kind the worker answers with when a simulation's process died."""


def read_lanes(
    conn: Any,
    requests: Sequence[LaneRequest],
    known: Sequence[Any] | None = None,
) -> list[tuple[list[float] | None, list[list[tuple[str, float, Any, float]]] | None]]:
    """Read, per request, the lanes' occupancies and their observed vehicles.

    A vehicle is observed when its next traffic light is at most the detection distance
    ahead. Each observed vehicle comes as ``(id, distance to its next light, waiting
    time, speed)``, in SUMO's order on each lane; the waiting time is ``None`` for a
    vehicle in ``known[k]`` (the caller has its own count), the speed 0 unless asked.
    Everything is read in a fixed order, lane by lane.
    """
    get_ids = conn.lane.getLastStepVehicleIDs
    get_occupancy = conn.lane.getLastStepOccupancy
    next_tls = conn.vehicle.getNextTLS
    waiting = conn.vehicle.getWaitingTime
    get_speed = conn.vehicle.getSpeed
    out: list[
        tuple[list[float] | None, list[list[tuple[str, float, Any, float]]] | None]
    ] = []
    for k, (lanes, limit, want_vehicles, want_speed, want_occupancy) in enumerate(
        requests
    ):
        skip = known[k] if known is not None else ()
        occupancy = [get_occupancy(lane) for lane in lanes] if want_occupancy else None
        per_lane = None
        if want_vehicles:
            per_lane = []
            for lane in lanes:
                found = []
                for vehicle in get_ids(lane):
                    ahead = next_tls(vehicle)
                    if not ahead or ahead[0][2] > limit:
                        continue
                    w = None if vehicle in skip else waiting(vehicle)
                    v = get_speed(vehicle) if want_speed else 0.0
                    found.append((vehicle, ahead[0][2], w, v))
                per_lane.append(found)
        out.append((occupancy, per_lane))
    return out


def measure_lanes(
    conn: Any,
    requests: Sequence[MeasureRequest],
    counters: Sequence[dict[str, float]],
    step_length: float,
) -> list[Summary]:
    """Measure each request's lanes, updating its signal's waiting counters.

    RESCO's counters (``counters[k]``: vehicle -> seconds, for request ``k``): an
    observed vehicle's counter starts at SUMO's waiting time when that is first
    positive and then grows by ``step_length`` at every measurement while the vehicle
    is observed; the counters of vehicles no longer observed are dropped. A vehicle
    is observed when its next traffic light is at most the distance ahead. Lanes,
    and the vehicles on each lane, are taken in SUMO's order; a vehicle's waiting
    time is read only while it has no counter.
    """
    out: list[Summary] = []
    for request, known in zip(requests, counters, strict=True):
        out.append(_measure_signal(conn, request, known, step_length))
    return out


# The env's hot loop, kept whole: no function call per vehicle.
def _measure_signal(  # noqa: C901, PLR0912
    conn: Any, request: MeasureRequest, counters: dict[str, float], step_length: float
) -> Summary:
    """One signal's :data:`Summary` (see :func:`measure_lanes`)."""
    lanes, limit, want_vehicles, want_speed, want_occupancy, n_cells, cell_length = (
        request
    )
    occupancy = None
    if want_occupancy:
        get_occupancy = conn.lane.getLastStepOccupancy
        occupancy = [get_occupancy(lane) for lane in lanes]
    if not want_vehicles:
        return (occupancy, None, None, None, None, None, None)
    get_ids = conn.lane.getLastStepVehicleIDs
    next_tls = conn.vehicle.getNextTLS
    waiting = conn.vehicle.getWaitingTime
    get_speed = conn.vehicle.getSpeed
    n = len(lanes)
    # Plain lists and floats in the per-vehicle loop (the env's hot path), summed in
    # the order the vehicles come.
    approach = [0.0] * n
    queue = [0.0] * n
    wait = [0.0] * n
    speed = [0.0] * n
    cell_count = [0.0] * (n * n_cells)
    cell_speed = [0.0] * (n * n_cells)
    seen = set()
    for i, lane in enumerate(lanes):
        for vehicle in get_ids(lane):
            ahead = next_tls(vehicle)
            if not ahead or ahead[0][2] > limit:
                continue
            dist = ahead[0][2]
            seen.add(vehicle)
            c = counters.get(vehicle)
            if c is not None:
                c += step_length
                counters[vehicle] = c
            else:
                w = waiting(vehicle)
                if w > 0:
                    counters[vehicle] = c = w
            v = get_speed(vehicle) if want_speed else 0.0
            if c:
                queue[i] += 1.0
                wait[i] += c
            else:
                approach[i] += 1.0
            if want_speed:
                speed[i] += v
            if n_cells:
                k = max(0, int(dist // cell_length))
                if k < n_cells:
                    cell_count[i * n_cells + k] += 1.0
                    if want_speed:
                        cell_speed[i * n_cells + k] += v
    # Counters of vehicles no longer observed go, in the counters' own order.
    for gone in [vehicle for vehicle in counters if vehicle not in seen]:
        del counters[gone]
    return (
        occupancy,
        approach,
        queue,
        wait,
        speed if want_speed else None,
        cell_count if n_cells else None,
        cell_speed if n_cells else None,
    )


_PLAIN = (str, int, float, bool, bytes, type(None))


def plain(value: Any) -> Any:
    """A picklable copy of a libsumo result (SWIG objects become namespaces)."""
    if isinstance(value, _PLAIN):
        return value
    if isinstance(value, (tuple, list)):
        return type(value)(plain(v) for v in value)
    if isinstance(value, dict):
        return {plain(k): plain(v) for k, v in value.items()}
    fields = {}
    for name in dir(value):
        if name.startswith("_") or name in ("this", "thisown"):
            continue
        attr = getattr(value, name)
        if not callable(attr):
            fields[name] = plain(attr)
    return types.SimpleNamespace(**fields)


# -- the worker process ----------------------------------------------------------------


def _execute(
    sumo: Any, message: tuple[Any, ...], counters: list[dict[str, float]]
) -> Any:
    """The value of one ``call``, ``many``, ``read`` or ``measure`` request.

    ``counters``: the simulation's waiting counters, one dict per signal of
    ``measure`` (made at the first).
    """
    op = message[0]
    if op == "call":
        _, domain, name, args = message
        target = getattr(sumo, domain) if domain else sumo
        return plain(getattr(target, name)(*args))
    if op == "many":
        _, domain, name, many = message
        function = getattr(getattr(sumo, domain) if domain else sumo, name)
        return [plain(function(*args)) for args in many]
    if op == "read":
        return read_lanes(sumo, message[1])
    if op == "measure":
        _, requests, step_length = message
        if not counters:
            counters.extend({} for _ in requests)
        return measure_lanes(sumo, requests, counters, step_length)
    raise ValueError(f"unknown request {op!r}")


def _simulation(receive: Any, send: Any, sumo: Any) -> None:
    """Run one simulation in a freshly forked child; never returns."""
    import os

    while True:
        try:
            message = receive.recv()
        except (EOFError, OSError):
            os._exit(EXIT_EOF)
        if message[0] == "start":
            break
        # A request for a simulation that died: the worker has answered it already.
    try:
        sumo.start(list(message[1]))
    except Exception as error:  # libsumo raises its own exception types
        send.send(("error", type(error).__name__, str(error)))
        os._exit(0)
    send.send(("ok", os.getpid()))
    counters: list[dict[str, float]] = []
    while True:
        try:
            message = receive.recv()
        except (EOFError, OSError):
            os._exit(EXIT_EOF)
        op = message[0]
        try:
            if op == "close":
                sumo.close()
                send.send(("ok", None))
                os._exit(0)
            elif op == "batch":
                # Several requests in order, one answer: the list of their values,
                # or the first error (the requests after it are not run).
                value = [_execute(sumo, part, counters) for part in message[1]]
            else:
                value = _execute(sumo, message, counters)
        except Exception as error:  # answered, and the simulation goes on
            send.send(("error", type(error).__name__, str(error)))
            continue
        send.send(("ok", value))


def _serve(read_fd: int, write_fd: int) -> None:
    """The worker: fork one child per simulation, each from the same state."""
    import contextlib
    import os
    import signal
    import sys
    from multiprocessing.connection import Connection

    # Ctrl-C is the caller's to handle; the worker goes when its pipes close.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.redirect_stdout(sys.stderr):
        import libsumo  # type: ignore[import-untyped]
    receive = Connection(read_fd, writable=False)
    send = Connection(write_fd, readable=False)
    # One empty round first, so that every simulation is forked from the loop's
    # steady state (the first fork leaves a few objects behind).
    first = True
    while True:
        pid = os.fork()
        if pid == 0:
            try:
                if not first:
                    _simulation(receive, send, libsumo)
            finally:
                os._exit(0 if first else 1)  # never back into this loop
        _, status = os.waitpid(pid, 0)
        code = os.waitstatus_to_exitcode(status)
        if code == EXIT_EOF:
            return
        if code != 0 and not first:
            # Killed, or crashed: answer the request it was serving (or the next).
            try:
                send.send(
                    (
                        "error",
                        DIED,
                        f"the simulation's process ended with status {code}",
                    )
                )
            except OSError:
                return
        first = False


if __name__ == "__tscobs_sumo_worker__":
    import sys as _sys

    # Run as ``python -c BOOT this_file read_fd write_fd`` (see sumo.Worker).
    _serve(int(_sys.argv[2]), int(_sys.argv[3]))
