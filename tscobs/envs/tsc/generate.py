"""Synthetic scenarios, made reproducibly with SUMO's netgenerate and randomTrips.

Three layouts: ``single`` (one signalised 4-arm intersection), ``arterial`` (a row of
``size`` signals), ``grid`` (``size x size`` signals). Every junction with four arms
gets a signal (``--tls.guess``); arms reach ``attach`` metres beyond the outer junctions
so that queues have room. Demand is randomTrips from fringe to fringe, ``demand``
vehicles per hour on average, from ``0`` to ``end`` seconds, seeded. The same arguments
give the same bytes (SUMO's header comment, with its timestamp, is dropped).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from tscobs.envs.tsc import sumo
from tscobs.errors import ScenarioError, SettingsError, UnknownNameError, unknown

__all__ = ["LAYOUTS", "Generated", "generate"]

LAYOUTS = ("single", "arterial", "grid")


@dataclass(frozen=True)
class Generated:
    """The files of a generated scenario."""

    net: Path
    routes: Path
    end_time: int


def _run(cmd: list[str], what: str) -> None:
    env = dict(os.environ, SUMO_HOME=str(sumo.sumo_home()))
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    if done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-3:]
        raise ScenarioError(f"{what} failed: {' | '.join(tail)}")


def generate(
    layout: str,
    out_dir: str | os.PathLike[str],
    *,
    name: str | None = None,
    size: int = 3,
    length: float = 200.0,
    attach: float = 200.0,
    lanes: int = 2,
    demand: float = 600.0,
    end: int = 3600,
    seed: int = 0,
) -> Generated:
    """Make a synthetic net and route file under ``out_dir``.

    Args:
        layout: ``single``, ``arterial`` or ``grid``.
        out_dir: the folder for the files (created if missing).
        name: file stem (default: the layout).
        size: signals per row (arterial) or per side (grid); ignored for single.
        length: metres between neighbouring junctions.
        attach: metres of the arms beyond the outer junctions.
        lanes: lanes per direction.
        demand: vehicles per hour inserted, on average.
        end: seconds of demand (the scenario's end time).
        seed: the seed of netgenerate and randomTrips.
    """
    if layout not in LAYOUTS:
        raise UnknownNameError(unknown("layout", layout, LAYOUTS))
    import math

    numbers = (size, lanes, demand, end, length, attach)
    if not all(math.isfinite(float(v)) for v in numbers) or min(numbers) <= 0:
        raise SettingsError(
            "size, lanes, demand, end, length and attach must all be positive, "
            "finite numbers"
        )
    if name is not None and (
        not name or name != Path(name).name or name in (".", "..") or "/" in name
    ):
        raise SettingsError(
            f"--name {name!r} must be a plain file stem (no folder, no '..'), e.g. "
            "grid3"
        )
    nx, ny = {"single": (1, 1), "arterial": (size, 1), "grid": (size, size)}[layout]
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    stem = name or layout
    net = folder / f"{stem}.net.xml"
    routes = folder / f"{stem}.rou.xml"
    trips = folder / f"{stem}.trips.xml"
    _run(
        [
            sumo.binary("netgenerate"),
            "--grid",
            "--grid.x-number",
            str(nx),
            "--grid.y-number",
            str(ny),
            "--grid.length",
            str(length),
            "--grid.attach-length",
            str(attach),
            "--default.lanenumber",
            str(lanes),
            "--tls.guess",
            "true",
            "--no-turnarounds",
            "true",
            "--seed",
            str(seed),
            "--output-file",
            str(net),
            "--no-warnings",
        ],
        "netgenerate",
    )
    _run(
        [
            sys.executable,
            str(sumo.tool("randomTrips.py")),
            "-n",
            str(net),
            "-o",
            str(trips),
            "-r",
            str(routes),
            "--seed",
            str(seed),
            "--begin",
            "0",
            "--end",
            str(end),
            "--period",
            f"{3600.0 / demand:.6f}",
            "--fringe-factor",
            "1000",
            "--min-distance",
            str(length),
            "--validate",
            "--prefix",
            "veh",
        ],
        "randomTrips",
    )
    trips.unlink(missing_ok=True)
    for leftover in folder.glob(f"{stem}.rou.alt.xml"):
        leftover.unlink()
    for path in (net, routes):
        _strip_header(path)
    return Generated(net=net, routes=routes, end_time=end)


_HEADER = re.compile(r"<!--.*?-->\s*", re.DOTALL)


def _strip_header(path: Path) -> None:
    """Drop SUMO's leading header comments (timestamps and the command's paths).

    What remains depends only on the arguments, so the same arguments give the same
    bytes.
    """
    text = path.read_text()
    declaration, sep, rest = text.partition("?>")
    if not sep:
        declaration, rest = "", text
    else:
        declaration += sep + "\n"
    rest = rest.lstrip()
    while rest.startswith("<!--"):
        rest = _HEADER.sub("", rest, count=1)
    path.write_text(declaration + rest)
