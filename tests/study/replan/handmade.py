"""Hand-made episodes with known answers, built directly (no experiment file)."""

from __future__ import annotations

import numpy as np

from maps.grid import GridMap
from study.experiment.spec import EventSpec
from study.replan.episodes import Configuration, Episode, Event
from study.units import PlannerConfig, Unit

# The cell-path planners the episodes compare (the any-angle ones are refused).
PLANNERS = (
    "astar",
    "dijkstra",
    "bidirectional-astar",
    "jps",
    "bidirectional-jps",
    "dstar-lite",
    "lpa-star",
)


def rect(ident, x0, y0, x1, y1, *, at=None, within=None, for_ticks=None) -> Event:
    """A rectangle of cells blocked at tick ``at`` (or within ``within`` metres)."""
    ys, xs = np.mgrid[y0 : y1 + 1, x0 : x1 + 1]
    spec = EventSpec(
        ident,
        "rect_cells",
        rect_cells=(x0, y0, x1, y1),
        at_tick=at,
        within_m=within,
        for_ticks=for_ticks,
    )
    return Event(spec, np.column_stack([xs.ravel(), ys.ravel()]).astype(np.int64))


def cart(ident, width_m, height_m, ahead_m, at, for_ticks=None) -> Event:
    spec = EventSpec(
        ident,
        "cart_m",
        cart_m=(width_m, height_m),
        ahead_m=ahead_m,
        at_tick=at,
        for_ticks=for_ticks,
    )
    return Event(spec)


def configurations(names=PLANNERS, hysteresis=None):
    configs = [Configuration(n, PlannerConfig(n, n)) for n in names]
    if hysteresis is not None:
        configs += [
            Configuration(f"{n}+hysteresis-{hysteresis:g}", PlannerConfig(n, n), hysteresis)
            for n in names
        ]
    return tuple(configs)


def episode(
    occupancy, start, goal, events, configs, *, step_m=0.5, resolution_m=0.1, replan="on-change"
):
    """A hand-made episode; ``replan`` as the episodes section's (these tests' answers are
    those of replanning on change unless a test says otherwise)."""
    grid = GridMap(np.asarray(occupancy, dtype=bool), resolution_m=resolution_m, name="hand")
    unit = Unit("hand", "hand", "q", start, goal, (), seed=1)
    return Episode(
        "hand",
        "hand",
        grid,
        start,
        goal,
        step_m,
        200,
        tuple(events),
        configs,
        "8",
        10,
        None,
        unit,
        replan,
    )


# The robot's room (x < 10) has two doors onto a hall: A at (10, 5), on the straight line to
# the goal, and B at (10, 10); from the hall one long corridor (row 5) leads to the goal.
DOOR_A, DOOR_B = (10, 5), (10, 10)


def door_episode(configs):
    """Door A closes at tick 1, when the robot is 3 cells from it: the only way left is B."""
    occ = np.ones((12, 300), dtype=bool)
    occ[:, :10] = False
    occ[DOOR_A[1], DOOR_A[0]] = occ[DOOR_B[1], DOOR_B[0]] = False
    occ[:, 11:15] = False
    occ[5, 15:299] = False
    return episode(occ, (2, 5), (298, 5), [rect("door", *DOOR_A, *DOOR_A, at=1)], configs)


def pillar_episode(configs):
    """A square pillar across the middle of a corridor, both ways round it equally long, and
    noise: a cell beside the pillar's top (and one beside its bottom) blocked and freed in
    turn, so that at each tick from 1 on one way is a little shorter than the other."""
    occ = np.zeros((11, 60), dtype=bool)
    events = [
        rect("pillar", 28, 3, 32, 7, at=0),
        rect("top-0", 30, 2, 30, 2, at=0, for_ticks=2),
        rect("bottom-0", 30, 8, 30, 8, at=0, for_ticks=1),
    ]
    for k in range(1, 8):
        events.append(rect(f"top-{k}", 30, 2, 30, 2, at=2 * k + 1, for_ticks=1))
        events.append(rect(f"bottom-{k}", 30, 8, 30, 8, at=2 * k, for_ticks=1))
    return episode(occ, (2, 5), (57, 5), events, configs)
