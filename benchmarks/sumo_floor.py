"""The floor of one RESCO-timed traffic episode: bare libsumo, no env around it.

Every step_length seconds each signal is given a random green phase (a yellow of
yellow_length seconds first where a green turns red), and nothing is read (mode
``floor``), or each observed vehicle's waiting time, speed and next-signal distance is
read too (mode ``reads``), as the env's vehicle groups need. The scenario is the one
the env uses (tscobs.envs.tsc.network.scenario: the repository's networks/ and
routes/), with SUMO's options as the env passes them, so an env episode that draws the
same random actions (``random.Random(0).randrange`` per signal, in light order) drives
the same traffic. benchmarks/tsc_floor.py times the env against it.

usage: python benchmarks/sumo_floor.py MAP [floor|reads]
Prints: MAP MODE wall_s=SECONDS cpu_s=SECONDS vehicle_reads=N
"""

from __future__ import annotations

import random
import sys
import time

import libsumo

from tscobs.envs.tsc.network import scenario


def _greens(tl: str) -> list[str]:
    logic = libsumo.trafficlight.getAllProgramLogics(tl)[0]
    return [
        p.state for p in logic.phases if "y" not in p.state and "g" in p.state.lower()
    ]


def _yellow(old: str, new: str) -> str:
    return "".join(
        "y" if a in "Gg" and b not in "Gg" else a for a, b in zip(old, new, strict=True)
    )


def main(name: str, mode: str = "floor") -> None:
    sc = scenario(name)
    t0, c0 = time.perf_counter(), time.process_time()
    libsumo.start(
        [
            "sumo",
            "-n",
            str(sc.net),
            "-r",
            ",".join(str(r) for r in sc.routes),
            "--no-step-log",
            "--no-warnings",
            "--time-to-teleport",
            "-1",
            "--seed",
            "0",
            "-b",
            str(sc.start_time),
            "-e",
            str(sc.end_time),
        ]
    )
    lights = list(sc.lights) or list(libsumo.trafficlight.getIDList())
    greens = {tl: _greens(tl) for tl in lights}
    lanes = {
        tl: list(
            dict.fromkeys(
                lane for group in sc.lane_sets.get(tl, {}).values() for lane in group
            )
            or dict.fromkeys(libsumo.trafficlight.getControlledLanes(tl))
        )
        for tl in lights
    }
    rng = random.Random(0)
    current = dict.fromkeys(lights, 0)
    t = sc.start_time
    reads = 0
    while t < sc.end_time:
        chosen = {tl: rng.randrange(len(greens[tl])) for tl in lights}
        changed = [tl for tl in lights if chosen[tl] != current[tl]]
        for tl in changed:
            old, new = greens[tl][current[tl]], greens[tl][chosen[tl]]
            libsumo.trafficlight.setRedYellowGreenState(tl, _yellow(old, new))
        if changed:
            t += sc.yellow_length
            libsumo.simulationStep(t)
        for tl in lights:
            libsumo.trafficlight.setRedYellowGreenState(tl, greens[tl][chosen[tl]])
        current = chosen
        t += sc.step_length - (sc.yellow_length if changed else 0)
        libsumo.simulationStep(t)
        if mode == "reads":
            for tl in lights:
                for lane in lanes[tl]:
                    for v in libsumo.lane.getLastStepVehicleIDs(lane):
                        libsumo.vehicle.getWaitingTime(v)
                        libsumo.vehicle.getSpeed(v)
                        libsumo.vehicle.getNextTLS(v)
                        reads += 1
    libsumo.close()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"{name} {mode} wall_s={wall:.3f} cpu_s={cpu:.3f} vehicle_reads={reads}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "floor")
