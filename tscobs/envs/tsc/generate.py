"""Synthetic scenarios, made reproducibly with SUMO's netgenerate and randomTrips.

Three layouts: ``single`` (one signalised 4-arm intersection), ``arterial`` (a row of
``size`` signals), ``grid`` (``size x size`` signals). Every junction with four arms
gets a signal (``--tls.guess`` with no speed threshold, so that one-lane roads get them
too: SUMO's default threshold leaves their junctions unsignalised, a network no command
could use); arms reach ``attach`` metres beyond the outer junctions so that queues have
room. What sizes the work is bounded (:data:`LIMITS`), so that a typo (``--size
100000``) is refused at once rather than generating for minutes. Demand is
randomTrips from fringe to fringe, ``demand`` vehicles per hour on average, from ``0``
to ``end`` seconds, seeded. The same arguments give the same bytes (SUMO's header
comment, with its timestamp, is dropped). A generation that fails leaves no files.
"""

from __future__ import annotations

import contextlib
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from tscobs.envs.tsc import sumo
from tscobs.errors import ScenarioError, SettingsError, UnknownNameError, unknown

__all__ = ["LAYOUTS", "LIMITS", "MAX_VEHICLES", "Generated", "generate"]

LAYOUTS = ("single", "arterial", "grid")

LIMITS: dict[str, float] = {
    "size": 20,  # a 20 x 20 grid: 400 signals, far beyond any RESCO map's 21
    "lanes": 6,
    "length": 10_000.0,
    "attach": 10_000.0,
    "end": 86_400,  # a day of demand
}
"""The largest value of each option that sizes a generated scenario."""

MAX_VEHICLES = 200_000
"""The most vehicles a generated route file may hold (``demand`` x ``end`` / 3600)."""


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
    _check_limits(size=size, lanes=lanes, length=length, attach=attach, end=end)
    if seed < 0:  # SUMO's tools take it, as another seed than the one asked for
        raise SettingsError(f"--seed {seed} must be 0 or more")
    if demand * end / 3600.0 > MAX_VEHICLES:
        raise SettingsError(
            f"--demand {demand:g} vehicles per hour for --end {end} s makes "
            f"{demand * end / 3600.0:.0f} vehicles, more than the {MAX_VEHICLES} a "
            "generated scenario may hold: lower --demand or --end"
        )
    if name is not None and (
        not name or name != Path(name).name or name in (".", "..") or "/" in name
    ):
        raise SettingsError(
            f"--name {name!r} must be a plain file stem (no folder, no '..'), e.g. "
            "grid3"
        )
    folder = Path(out_dir)
    stem = name or layout
    folders = [f for f in (folder, *folder.parents) if not f.exists()]
    there = set(folder.iterdir()) if folder.is_dir() else set()
    try:
        return _make(
            layout, folder, stem, size, length, attach, lanes, demand, end, seed
        )
    except BaseException:
        # What this call made is removed (SUMO's tools leave temporary files too): a
        # failed generation leaves no files.
        with contextlib.suppress(OSError):
            made = set(folder.iterdir()) - there if folder.is_dir() else set()
            for path in sorted(made):
                if path.is_file() or path.is_symlink():
                    path.unlink()
            for empty in folders:  # deepest first
                empty.rmdir()
        raise


def _make(
    layout: str,
    folder: Path,
    stem: str,
    size: int,
    length: float,
    attach: float,
    lanes: int,
    demand: float,
    end: int,
    seed: int,
) -> Generated:
    """Run netgenerate and randomTrips into ``folder`` (checked arguments)."""
    nx, ny = {"single": (1, 1), "arterial": (size, 1), "grid": (size, size)}[layout]
    folder.mkdir(parents=True, exist_ok=True)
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
            "--tls.guess.threshold",
            "0",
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


def _check_limits(**values: float) -> None:
    """Refuse a value above its limit in :data:`LIMITS`, naming the option."""
    for option, value in values.items():
        if value > LIMITS[option]:
            shown = f"{value:g}" if isinstance(value, float) else str(value)
            raise SettingsError(
                f"--{option} {shown} is more than a generated scenario allows "
                f"(at most {LIMITS[option]:g}); give a smaller --{option}"
            )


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
