"""The robot's real body and the trip it makes along a path.

* :mod:`study.robot.body` — the footprint polygon, the drive and the motion limits, checked.
* :mod:`study.robot.motion` — the motion along a path: pieces, turns in place, arcs followed.
* :mod:`study.robot.sweep` — the area the footprint sweeps, checked against the blocked cells.
* :mod:`study.robot.trip` — the time-parameterised trip: travel time, lateral acceleration, stops.

Examples
--------
>>> import numpy as np
>>> from maps.grid import GridMap
>>> bot = Body(Footprint.rectangle(0.565, 0.537), limits=Limits(1.2, 0.5, 1.0, 1.0, 0.5))
>>> grid = GridMap(np.zeros((40, 40), bool), resolution_m=0.1)
>>> path = [(0.5, 0.5), (3.5, 0.5), (3.5, 3.5)]
>>> s = sweep(grid, bot, path)
>>> s.feasible, s.turns_in_place
(True, 1)
>>> round(trip(path, bot).time_s, 3)
12.371
"""

from study.robot.body import DRIVES, LIMIT_NAMES, Body, Footprint, Limits, RobotError
from study.robot.motion import Motion, map_metres, path_motion
from study.robot.sweep import Sweep, sweep
from study.robot.trip import Trip, trip

__all__ = [
    "DRIVES",
    "LIMIT_NAMES",
    "Body",
    "Footprint",
    "Limits",
    "Motion",
    "RobotError",
    "Sweep",
    "Trip",
    "map_metres",
    "path_motion",
    "sweep",
    "trip",
]
