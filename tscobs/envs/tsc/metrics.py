"""Episode metrics from SUMO's tripinfo output, unfinished trips included (as RESCO).

* ``delay``: mean over trips of timeLoss + departDelay, seconds (RESCO's average delay);
* ``trip_time``: mean trip duration, seconds;
* ``waiting_time``: mean waiting time per vehicle, seconds;
* ``queue``: mean over decision steps of the vehicles queued on the controlled lanes
  (RESCO's queue definition), in vehicles (NaN when no vehicles were read);
* ``trips`` and ``unfinished``: how many trips, and how many had not arrived.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

__all__ = ["METRICS", "read_tripinfo"]

METRICS = ("delay", "trip_time", "waiting_time", "queue", "trips", "unfinished")
"""The metric names, in report order."""


def read_tripinfo(path: Path) -> dict[str, float]:
    """Average delay, trip time and waiting time over every trip in a tripinfo file."""
    delay = duration = waiting = 0.0
    trips = unfinished = 0
    for _, element in ET.iterparse(path, events=("end",)):
        if element.tag != "tripinfo":
            continue
        a = element.attrib
        delay += float(a.get("timeLoss", 0.0)) + float(a.get("departDelay", 0.0))
        duration += float(a.get("duration", 0.0))
        waiting += float(a.get("waitingTime", 0.0))
        trips += 1
        if float(a.get("arrival", 0.0)) < 0:
            unfinished += 1
        element.clear()
    n = trips if trips else math.nan
    return {
        "delay": delay / n,
        "trip_time": duration / n,
        "waiting_time": waiting / n,
        "trips": float(trips),
        "unfinished": float(unfinished),
    }
