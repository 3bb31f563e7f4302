"""Scenarios: a SUMO network, its demand, RESCO's timing and lane sets.

The eight RESCO maps come from one table, RESCO's own map and signal configuration
(``data/map_config.json``, ``data/signal_config.json``), with the net and route files in
the project's ``networks/`` and ``routes/`` folders. Any other SUMO network is a
:func:`custom` scenario; its lanes are derived from the signals' controlled links.
"""

from __future__ import annotations

import hashlib
import json
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from tscobs.envs.tsc import sumo
from tscobs.errors import ScenarioError, UnknownNameError, unknown

__all__ = [
    "MAX_DRAIN",
    "MAX_EPISODE",
    "Clock",
    "Demand",
    "Scenario",
    "ScenarioError",
    "check_demand",
    "custom",
    "data_root",
    "demand",
    "find_scenario",
    "maps",
    "scenario",
]


@dataclass(frozen=True)
class Scenario:
    """A traffic scenario.

    Attributes:
        name: the map's name.
        net: the ``.net.xml`` file.
        routes: the demand files (``.rou.xml``).
        lights: the signals RESCO controls on this map (empty: all of them).
        step_length: seconds per decision.
        yellow_length: seconds of yellow on a phase change (within the step).
        start_time: simulation second of the first decision.
        end_time: simulation second at which the episode ends.
        lane_sets: per signal, RESCO's movements (e.g. ``S-W``) -> inbound lane ids;
            signals not listed get their lanes from their controlled links.
    """

    name: str
    net: Path
    routes: tuple[Path, ...]
    lights: tuple[str, ...] = ()
    step_length: int = 10
    yellow_length: int = 3
    start_time: int = 0
    end_time: int = 3600
    lane_sets: dict[str, dict[str, list[str]]] = field(default_factory=dict)
    resco: bool = False
    """Made by :func:`scenario` from a RESCO map's table (not a custom scenario)."""

    def __post_init__(self) -> None:
        if self.step_length < 1:
            raise ScenarioError(
                f"step length must be at least 1 s, got {self.step_length}"
            )
        if not 0 <= self.yellow_length < self.step_length:
            raise ScenarioError(
                f"yellow length must be in [0, step length {self.step_length}), "
                f"got {self.yellow_length}"
            )
        if self.end_time <= self.start_time:
            raise ScenarioError(
                f"end time {self.end_time} must be after start time {self.start_time}"
            )

    @property
    def n_decisions(self) -> int:
        """Decisions per episode."""
        return -(-(self.end_time - self.start_time) // self.step_length)

    def check_files(self) -> None:
        """Raise :class:`ScenarioError` unless every file exists and is well-formed XML.

        libsumo can bring the whole process down on a malformed file, so the files
        are parsed here first (once per scenario).
        """
        roots = {"net": ("net",), "route": ("routes", "additional")}
        for path, kind in [(self.net, "net"), *((r, "route") for r in self.routes)]:
            if not path.is_file():
                raise ScenarioError(f"{kind} file {str(path)!r} does not exist")
            with open(path, "rb") as f:
                head = f.read(512).lstrip()
            if not head.startswith(b"<"):
                raise ScenarioError(f"{kind} file {str(path)!r} is not an XML file")
            _check_xml(path, kind, roots[kind])

    def config(self) -> dict[str, Any]:
        """The scenario's settings, for reports and fingerprints.

        A store key must cover what determines a return, so this holds the files'
        *contents* (a SHA-256 of each), not only their names: two folders with
        files of the same names, or a map edited in place, get other fingerprints.
        The one exception keeps the committed stores readable: a RESCO map whose
        files are byte for byte the ones shipped (:data:`RESCO_FILES`) has the
        fingerprint it always had, names only.

        The SUMO release simulates them too, so it is named (``sumo``) where it is
        not the one the committed stores were made with
        (:data:`~.sumo.STORES_MADE_WITH`, which has the keys it always had).
        """
        out: dict[str, Any] = {
            "map": self.name,
            "net": self.net.name,
            "routes": [r.name for r in self.routes],
            "step_length": self.step_length,
            "yellow_length": self.yellow_length,
            "start_time": self.start_time,
            "end_time": self.end_time,
        }
        release = sumo.installed_version()
        if release is not None and release != sumo.STORES_MADE_WITH:
            out["sumo"] = release
        digests = {
            "net": file_digest(self.net),
            "routes": [file_digest(r) for r in self.routes],
        }
        shipped = _shipped()
        if self.resco and all(
            shipped.get(f"{self.name}/{p.name}") == d
            for p, d in zip(
                (self.net, *self.routes),
                (digests["net"], *digests["routes"]),
                strict=True,
            )
        ):
            return out
        out["files"] = digests
        if not self.resco and self.lights:
            out["lights"] = list(self.lights)
        return out


_digests: dict[tuple[str, int, int], str] = {}


def file_digest(path: Path) -> str:
    """The SHA-256 of a file's contents (cached while its size and time are)."""
    stat = path.stat()
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    found = _digests.get(key)
    if found is None:
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        found = _digests[key] = h.hexdigest()
    return found


@cache
def _shipped() -> dict[str, str]:
    """RESCO_FILES: ``MAP/FILE`` -> the SHA-256 of each file shipped with tscobs."""
    data = resources.files("tscobs.envs.tsc") / "data"
    table: dict[str, str] = json.loads((data / "resco_files.json").read_text())
    return table


_checked: dict[tuple[str, str, float, int], None] = {}


def _check_xml(path: Path, kind: str, roots: tuple[str, ...]) -> None:
    stat = path.stat()
    key = (kind, str(path.resolve()), stat.st_mtime, stat.st_size)
    if key in _checked:
        return
    try:
        events = ET.iterparse(path, events=("start",))
        _, root = next(events)
        if root.tag not in roots:
            raise ScenarioError(
                f"{kind} file {str(path)!r} has root <{root.tag}>, expected "
                f"<{'> or <'.join(roots)}>"
            )
        for _ in events:
            pass
    except ET.ParseError as error:
        raise ScenarioError(
            f"{kind} file {str(path)!r} is malformed XML: {error}"
        ) from None
    _checked[key] = None


MAX_DRAIN = 3600
"""Seconds an episode may run past its demand's last departure (time enough for the
last vehicles to finish): an end beyond it would simulate an empty network, for hours
where a typo asked for it (``-o end_time=99999999999``)."""

MAX_EPISODE = 86_400
"""Seconds an episode may last where its route files give no departure time."""

_DEPARTING = ("vehicle", "trip", "person", "personFlow", "container")


@dataclass(frozen=True)
class Demand:
    """What a route file asks for: its vehicles, their last departure, their edges."""

    vehicles: int
    last_departure: float | None
    edges: frozenset[str]


_demands: dict[tuple[str, int, int], Demand] = {}


def _number(text: str | None) -> float | None:
    try:
        value = float(text) if text is not None else None
    except ValueError:  # "triggered", "now", a clock time: no number to bound by
        return None
    return value if value is not None and value == value else None


def demand(path: Path) -> Demand:
    """The demand of one route file (a streaming parse, cached while it is unchanged).

    Vehicles, trips, persons and containers depart at ``depart``; a flow departs from
    ``begin`` to ``end``. Edges are those of ``route`` elements and of trips' and
    flows' ``from``, ``to`` and ``via``.
    """
    stat = path.stat()
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    found = _demands.get(key)
    if found is not None:
        return found
    count, last, edges = 0, None, set[str]()
    for _, element in ET.iterparse(path, events=("end",)):
        tag, get = element.tag, element.attrib.get
        times: list[float | None] = []
        if tag in _DEPARTING or tag == "flow":
            count += 1
            times = (
                [_number(get("depart"))]
                if tag != "flow"
                else [_number(get("begin")), _number(get("end"))]
            )
            for name in ("from", "to", "via"):
                edges.update((get(name) or "").split())
        if tag == "route":
            edges.update((get("edges") or "").split())
        for t in times:
            if t is not None and (last is None or t > last):
                last = t
        if tag not in ("routes", "additional"):
            element.clear()
    found = _demands[key] = Demand(count, last, frozenset(edges))
    return found


def _net_edges(net: Path) -> frozenset[str]:
    """The edge ids of a net file (internal edges too: a route never names them)."""
    ids = set[str]()
    for _, element in ET.iterparse(net, events=("end",)):
        if element.tag == "edge":
            ids.add(element.attrib.get("id", ""))
        if element.tag != "net":
            element.clear()
    return frozenset(ids)


def check_demand(sc: Scenario, *, edges: bool = True) -> None:
    """Refuse a scenario whose demand cannot make a meaningful episode.

    That is: route files that hold no vehicle (every episode would be empty, every
    score 0), a route on an edge the net lacks (SUMO's own message names neither),
    or an end time more than :data:`MAX_DRAIN` seconds past the last departure (or,
    with no departure time to go by, more than :data:`MAX_EPISODE` after the start).

    Raises:
        ScenarioError: naming the file, and what would be right.
    """
    found = {path: demand(path) for path in sc.routes}
    if not any(d.vehicles for d in found.values()):
        names = ", ".join(repr(str(p)) for p in sc.routes)
        raise ScenarioError(
            f"the route files ({names}) hold no vehicles: every episode would be an "
            "empty network; give route files with demand (tscobs networks generate "
            "makes some)"
        )
    if edges:
        known = _net_edges(sc.net)
        for path, d in found.items():
            missing = sorted(d.edges - known)
            if missing:
                raise ScenarioError(
                    f"route file {str(path)!r} names edge {missing[0]!r}, which the "
                    f"net file {str(sc.net)!r} lacks: give the routes made for this net"
                )
    _check_end(sc, [d.last_departure for d in found.values()])


def _check_end(sc: Scenario, departures: list[float | None]) -> None:
    times = [t for t in departures if t is not None]
    if not times:
        if sc.end_time - sc.start_time > MAX_EPISODE:
            raise ScenarioError(
                f"end time {sc.end_time} is more than {MAX_EPISODE} s after the start "
                f"({sc.start_time}); give an end time of at most "
                f"{sc.start_time + MAX_EPISODE}"
            )
        return
    bound = max(int(max(times)) + MAX_DRAIN, sc.start_time + MAX_DRAIN)
    if sc.end_time > bound:
        raise ScenarioError(
            f"end time {sc.end_time} is more than {MAX_DRAIN} s past the last "
            f"departure in the route files ({max(times):g} s): the rest would "
            f"simulate an empty network; give an end time of at most {bound}"
        )


def data_root() -> Path:
    """The folder holding ``networks/`` and ``routes/``.

    ``TSCOBS_DATA`` if set, else the source checkout this package was installed from.
    """
    env = os.environ.get("TSCOBS_DATA")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[3]


@cache
def _tables() -> tuple[dict[str, Any], dict[str, Any]]:
    data = resources.files("tscobs.envs.tsc") / "data"
    maps_table = json.loads((data / "map_config.json").read_text())
    signals_table = json.loads((data / "signal_config.json").read_text())
    return maps_table, signals_table


def maps() -> list[str]:
    """The names of the RESCO maps."""
    return list(_tables()[0])


def scenario(
    name: str, *, end_time: int | None = None, root: Path | None = None
) -> Scenario:
    """The RESCO scenario ``name``.

    Args:
        name: one of :func:`maps`.
        end_time: override the episode's end (a shorter horizon for quick runs).
        root: folder with ``networks/`` and ``routes/`` (default :func:`data_root`).

    Raises:
        UnknownNameError: an unknown map (the message lists the valid ones).
        ScenarioError: the map's files are not where they should be.
    """
    maps_table, signals_table = _tables()
    if name not in maps_table:
        raise UnknownNameError(unknown("map", name, maps()))
    cfg = maps_table[name]
    base = root or data_root()
    net = base / "networks" / name / f"{name}.net.xml"
    route_dir = base / "routes" / name
    routes = tuple(sorted(route_dir.glob("*.rou.xml"))) if route_dir.is_dir() else ()
    if not net.is_file() or not routes:
        raise ScenarioError(
            f"the files of map {name} are missing under {str(base)!r} (expected "
            f"networks/{name}/{name}.net.xml and routes/{name}/*.rou.xml); set "
            "TSCOBS_DATA to the folder that holds networks/ and routes/"
        )
    sig = signals_table.get(name, {})
    lane_sets = {
        tl: dict(v["lane_sets"])
        for tl, v in sig.items()
        if isinstance(v, dict) and "lane_sets" in v
    }
    start = int(cfg["start_time"])
    end = int(cfg["end_time"]) if end_time is None else int(end_time)
    sc = Scenario(
        name=name,
        net=net,
        routes=routes,
        lights=tuple(cfg["lights"]),
        step_length=int(cfg["step_length"]),
        yellow_length=int(cfg["yellow_length"]),
        start_time=start,
        end_time=end,
        lane_sets=lane_sets,
        resco=True,
    )
    if end > int(cfg["end_time"]):  # past the map's own end: bounded by its demand
        _check_end(sc, [demand(path).last_departure for path in routes])
    return sc


@dataclass(frozen=True)
class Clock:
    """When a scenario's signals decide (checked with the scenario it makes).

    Attributes:
        step_length: seconds per decision.
        yellow_length: seconds of yellow on a phase change (within the step).
        start_time: simulation second of the first decision.
    """

    step_length: int = 10
    yellow_length: int = 3
    start_time: int = 0


def custom(
    net: str | os.PathLike[str],
    routes: str | os.PathLike[str] | list[str | os.PathLike[str]],
    *,
    name: str | None = None,
    end_time: int = 3600,
    lights: tuple[str, ...] = (),
    clock: Clock | None = None,
    **old: Any,
) -> Scenario:
    """A scenario from any SUMO net and route files (lanes from controlled links).

    Args:
        net: the ``.net.xml`` file.
        routes: the demand file, or files (``.rou.xml``).
        name: the scenario's name (default: the net file's, less ``.net.xml``).
        end_time: simulation second at which the episode ends.
        lights: the signals to control (empty: all of them).
        clock: the decisions' step, yellow and start (default: :class:`Clock`'s).
        **old: the old form's ``step_length``, ``yellow_length`` and
            ``start_time``, which work for one more release, with a
            DeprecationWarning.

    Raises:
        ScenarioError: missing files, timings that cannot be, or no demand.
    """
    from tscobs.legacy import OldForm

    form = OldForm(
        "custom",
        {"clock": ("step_length", "yellow_length", "start_time")},
        {"clock": "custom(net, routes, clock=Clock(step_length=..., ...))"},
    )
    given = form.read((), old, {"clock": clock})["clock"]
    timing = clock if clock is not None else Clock(**given)
    route_list = [routes] if isinstance(routes, (str, os.PathLike)) else list(routes)
    net_path = Path(net)
    sc = Scenario(
        name=name or net_path.name.removesuffix(".net.xml"),
        net=net_path,
        routes=tuple(Path(r) for r in route_list),
        lights=tuple(lights),
        step_length=timing.step_length,
        yellow_length=timing.yellow_length,
        start_time=timing.start_time,
        end_time=end_time,
    )
    sc.check_files()
    check_demand(sc)
    return sc


def find_scenario(
    spec: str | os.PathLike[str], *, end_time: int | None = None
) -> Scenario:
    """A RESCO map by name, or the scenario in a folder: its net and route files.

    Args:
        spec: one of :func:`maps`, or a folder holding one ``.net.xml`` file and at
            least one ``.rou.xml`` file (as ``tscobs networks generate`` writes them);
            a map's name wins over a folder of the same name.
        end_time: the episode's end (a folder's default: 3600 s; a map's: its own).

    Raises:
        UnknownNameError: neither a map nor a folder.
        ScenarioError: a folder without exactly one net file and some route files.
    """
    text = os.fspath(spec)
    path = Path(text)
    if text not in maps() and path.is_dir():
        nets = sorted(path.glob("*.net.xml"))
        routes = sorted(path.glob("*.rou.xml"))
        if len(nets) != 1 or not routes:
            raise ScenarioError(
                f"folder {text!r} must hold one .net.xml and at least one .rou.xml file"
            )
        return custom(nets[0], list(routes), end_time=end_time or 3600)
    return scenario(text, end_time=end_time)


def signal_ids(net: Path) -> list[str]:
    """The traffic lights of a SUMO net file (its ``tlLogic`` ids, first-seen order).

    Read with a streaming parse, in well under the time SUMO takes to load the net,
    so that a bad signal id is reported before any simulation starts.
    """
    import xml.etree.ElementTree as ET

    ids: dict[str, None] = {}
    for _, element in ET.iterparse(net, events=("end",)):
        if element.tag == "tlLogic":
            ids.setdefault(element.attrib.get("id", ""), None)
        element.clear()
    return [i for i in ids if i]
