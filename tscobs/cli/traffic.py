"""The traffic commands: ``networks list``, ``networks generate`` and ``simulate``.

The RESCO maps, synthetic scenarios made with SUMO's tools, and one episode under a
baseline controller.
"""

from __future__ import annotations

from typing import Any

import click

from tscobs.cli.common import not_nan
from tscobs.cli.format import print_json, text_table
from tscobs.errors import SettingsError


def _split_ids(text: str | None) -> list[str] | None:
    if text is None:
        return None
    ids = [part.strip() for part in text.split(",") if part.strip()]
    if not ids:
        raise SettingsError("--controlled needs at least one signal id")
    return ids


@click.group("networks")
def networks_group() -> None:
    """The RESCO maps, and synthetic scenarios made with SUMO's tools."""


@networks_group.command("list")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def networks_list(as_json: bool) -> None:
    """List the RESCO maps: controlled signals, lanes, green phases and timing."""
    from tscobs.envs.tsc.network import maps, scenario
    from tscobs.envs.tsc.traffic_env import TrafficSignalEnv

    rows: list[dict[str, Any]] = []
    for name in maps():
        sc = scenario(name)
        env = TrafficSignalEnv(sc, tripinfo=False)
        try:
            rows.append(
                {
                    "map": name,
                    "signals": len(env.possible_agents),
                    "lanes": sum(
                        len(env.signals[a].lanes) for a in env.possible_agents
                    ),
                    "green_phases": [
                        env.signals[a].n_actions for a in env.possible_agents
                    ],
                    "step_length": sc.step_length,
                    "yellow_length": sc.yellow_length,
                    "start_time": sc.start_time,
                    "end_time": sc.end_time,
                    "decisions": sc.n_decisions,
                    "resco_lights": bool(sc.lights),
                }
            )
        finally:
            env.close()
    if as_json:
        print_json({"maps": rows})
        return
    click.echo(
        text_table(
            [
                "map",
                "signals",
                "lanes",
                "green phases",
                "step/yellow s",
                "time",
                "decisions",
            ],
            [
                [
                    r["map"],
                    str(r["signals"]) + ("" if r["resco_lights"] else " (all)"),
                    str(r["lanes"]),
                    ",".join(str(g) for g in r["green_phases"]),
                    f"{r['step_length']}/{r['yellow_length']}",
                    f"{r['start_time']}-{r['end_time']}",
                    str(r["decisions"]),
                ]
                for r in rows
            ],
        )
    )


@networks_group.command("generate")
@click.argument("layout", type=click.Choice(["single", "arterial", "grid"]))
@click.argument("out_dir", type=click.Path(file_okay=False))
@click.option(
    "--size",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="Signals per row (arterial) or per side (grid), at most 20.",
)
@click.option(
    "--lanes",
    type=click.IntRange(min=1),
    default=2,
    show_default=True,
    help="Lanes per direction, at most 6.",
)
@click.option(
    "--length",
    type=click.FloatRange(min=1.0),
    callback=not_nan,
    default=200.0,
    show_default=True,
    help="Metres between junctions.",
)
@click.option(
    "--demand",
    type=click.FloatRange(min=0.0, min_open=True),
    callback=not_nan,
    default=600.0,
    show_default=True,
    help="Vehicles per hour.",
)
@click.option(
    "--end",
    type=click.IntRange(min=1),
    default=3600,
    show_default=True,
    help="Seconds of demand (the episode's length).",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Seed of netgenerate and randomTrips (0 or more).",
)
@click.option("--name", help="File stem [default: the layout].")
# A click callback: one parameter per option.
def networks_generate(  # noqa: PLR0913
    layout: str,
    out_dir: str,
    size: int,
    lanes: int,
    length: float,
    demand: float,
    end: int,
    seed: int,
    name: str | None,
) -> None:
    """Make a synthetic scenario (net + routes) with SUMO's netgenerate and randomTrips.

    Example: tscobs networks generate grid results/grid3 --size 3 --demand 900
    """
    from tscobs.envs.tsc.generate import generate

    made = generate(
        layout,
        out_dir,
        name=name,
        size=size,
        length=length,
        lanes=lanes,
        demand=demand,
        end=end,
        seed=seed,
    )
    click.echo(
        f"net:    {made.net}\nroutes: {made.routes}\n"
        f"run it: tscobs simulate {out_dir} --controller max-pressure"
    )


@click.command("simulate")
@click.argument("map_name", metavar="MAP")
@click.option(
    "--controller",
    type=click.Choice(["fixed", "max-pressure", "greedy", "random"]),
    default="fixed",
    show_default=True,
    help="The baseline controller.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="SUMO's seed.")
@click.option("--controlled", help="Comma-separated signal ids [default: the map's].")
@click.option(
    "--end-time",
    type=click.IntRange(min=1),
    help="End the episode at this simulation second.",
)
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def simulate_command(
    map_name: str,
    controller: str,
    seed: int,
    controlled: str | None,
    end_time: int | None,
    as_json: bool,
) -> None:
    """Run one episode under a baseline controller and print its metrics.

    MAP is a RESCO map (see `tscobs networks list`) or a folder with a .net.xml and
    .rou.xml (e.g. from `tscobs networks generate`).
    Example: tscobs simulate ingolstadt7 --controller max-pressure --seed 0
    """
    from tscobs.envs.tsc.controllers import simulate
    from tscobs.envs.tsc.network import find_scenario

    # simulate() takes a Scenario as well as a map name (its hint says str only).
    sc: Any = find_scenario(map_name, end_time=end_time)
    result = simulate(sc, controller, seed, controlled=_split_ids(controlled))
    if as_json:
        print_json(
            {
                "command": "simulate",
                "map": sc.name,
                "controller": controller,
                "seed": seed,
                **result,
            }
        )
        return
    click.echo(f"{sc.name}, {controller} control, seed {seed}")
    labels = {
        "delay": "average delay (s)",
        "trip_time": "average trip time (s)",
        "waiting_time": "waiting time per vehicle (s)",
        "queue": "average queue (vehicles)",
        "trips": "trips",
        "unfinished": "unfinished trips",
        "return": "return (summed reward)",
    }
    counts = ("trips", "unfinished")
    for key, label in labels.items():
        if key in result:
            value = result[key]
            shown = f"{value:.0f}" if key in counts else f"{value:.2f}"
            click.echo(f"  {label:<30} {shown}")
