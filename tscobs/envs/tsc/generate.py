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
import dataclasses
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tscobs.envs.tsc import sumo
from tscobs.errors import ScenarioError, SettingsError, UnknownNameError, unknown

__all__ = ["LAYOUTS", "LIMITS", "MAX_VEHICLES", "Generated", "Recipe", "generate"]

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


@dataclass(frozen=True)
class Recipe:
    """What a synthetic scenario is made of (the same recipe gives the same bytes).

    Attributes:
        layout: ``single``, ``arterial`` or ``grid``.
        size: signals per row (arterial) or per side (grid); ignored for single.
        length: metres between neighbouring junctions.
        attach: metres of the arms beyond the outer junctions.
        lanes: lanes per direction.
        demand: vehicles per hour inserted, on average.
        end: seconds of demand (the scenario's end time).
        seed: the seed of netgenerate and randomTrips.
    """

    layout: str
    size: int = 3
    length: float = 200.0
    attach: float = 200.0
    lanes: int = 2
    demand: float = 600.0
    end: int = 3600
    seed: int = 0

    def check(self) -> None:
        """Refuse a recipe that cannot work, naming the option, before any file."""
        import math

        if self.layout not in LAYOUTS:
            raise UnknownNameError(unknown("layout", self.layout, LAYOUTS))
        numbers: tuple[float, ...] = (self.size, self.lanes, self.demand, self.end)
        numbers += (self.length, self.attach)
        if not all(math.isfinite(float(v)) for v in numbers) or min(numbers) <= 0:
            raise SettingsError(
                "size, lanes, demand, end, length and attach must all be positive, "
                "finite numbers"
            )
        _check_limits(
            size=self.size,
            lanes=self.lanes,
            length=self.length,
            attach=self.attach,
            end=self.end,
        )
        if self.seed < 0:  # SUMO's tools take it, as another seed than the one asked
            raise SettingsError(f"--seed {self.seed} must be 0 or more")
        vehicles = self.demand * self.end / 3600.0
        if vehicles > MAX_VEHICLES:
            raise SettingsError(
                f"--demand {self.demand:g} vehicles per hour for --end {self.end} s "
                f"makes {vehicles:.0f} vehicles, more than the {MAX_VEHICLES} a "
                "generated scenario may hold: lower --demand or --end"
            )


def generate(
    layout: str | Recipe,
    out_dir: str | os.PathLike[str],
    *,
    name: str | None = None,
    **options: Any,
) -> Generated:
    """Make a synthetic net and route file under ``out_dir``.

    Args:
        layout: ``single``, ``arterial`` or ``grid``, or a whole :class:`Recipe`.
        out_dir: the folder for the files (created if missing).
        name: file stem (default: the layout).
        **options: the recipe's other fields (``size``, ``length``, ``attach``,
            ``lanes``, ``demand``, ``end``, ``seed``), applied over ``layout``.
    """
    base = layout if isinstance(layout, Recipe) else Recipe(str(layout))
    try:
        recipe = dataclasses.replace(base, **options)
    except TypeError:
        fields = [f.name for f in dataclasses.fields(Recipe)][1:]
        raise SettingsError(
            f"generate takes the options {', '.join(fields)}; got "
            f"{', '.join(sorted(options))}"
        ) from None
    recipe.check()
    if name is not None and (
        not name or name != Path(name).name or name in (".", "..") or "/" in name
    ):
        raise SettingsError(
            f"--name {name!r} must be a plain file stem (no folder, no '..'), e.g. "
            "grid3"
        )
    folder = Path(out_dir)
    stem = name or recipe.layout
    folders = [f for f in (folder, *folder.parents) if not f.exists()]
    there = set(folder.iterdir()) if folder.is_dir() else set()
    try:
        return _make(recipe, folder, stem)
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


def _make(recipe: Recipe, folder: Path, stem: str) -> Generated:
    """Run netgenerate and randomTrips into ``folder`` (a checked recipe)."""
    folder.mkdir(parents=True, exist_ok=True)
    net = folder / f"{stem}.net.xml"
    routes = folder / f"{stem}.rou.xml"
    trips = folder / f"{stem}.trips.xml"
    _run(_netgenerate_command(recipe, net), "netgenerate")
    _run(_random_trips_command(recipe, net, trips, routes), "randomTrips")
    trips.unlink(missing_ok=True)
    for leftover in folder.glob(f"{stem}.rou.alt.xml"):
        leftover.unlink()
    for path in (net, routes):
        _strip_header(path)
    return Generated(net=net, routes=routes, end_time=recipe.end)


def _netgenerate_command(recipe: Recipe, net: Path) -> list[str]:
    """The netgenerate call that makes the recipe's network."""
    size = recipe.size
    nx, ny = {"single": (1, 1), "arterial": (size, 1), "grid": (size, size)}[
        recipe.layout
    ]
    return [
        sumo.binary("netgenerate"),
        "--grid",
        "--grid.x-number",
        str(nx),
        "--grid.y-number",
        str(ny),
        "--grid.length",
        str(recipe.length),
        "--grid.attach-length",
        str(recipe.attach),
        "--default.lanenumber",
        str(recipe.lanes),
        "--tls.guess",
        "true",
        "--tls.guess.threshold",
        "0",
        "--no-turnarounds",
        "true",
        "--seed",
        str(recipe.seed),
        "--output-file",
        str(net),
        "--no-warnings",
    ]


def _random_trips_command(
    recipe: Recipe, net: Path, trips: Path, routes: Path
) -> list[str]:
    """The randomTrips call that makes the recipe's demand on ``net``."""
    return [
        sys.executable,
        str(sumo.tool("randomTrips.py")),
        "-n",
        str(net),
        "-o",
        str(trips),
        "-r",
        str(routes),
        "--seed",
        str(recipe.seed),
        "--begin",
        "0",
        "--end",
        str(recipe.end),
        "--period",
        f"{3600.0 / recipe.demand:.6f}",
        "--fringe-factor",
        "1000",
        "--min-distance",
        str(recipe.length),
        "--validate",
        "--prefix",
        "veh",
    ]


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
