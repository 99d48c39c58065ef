"""Planners that misbehave on purpose, registered for the fault tests only.

:func:`register` adds three names to OMPL's baselines — their data to
``planners.baselines.BASELINES``, which every experiment and unit looks planners up in, and
their classes to ``planners.ompl.baselines.FACTORIES`` — so that an experiment file can name
them like any planner; no library code knows about them:

``test-hang``
    on a map :data:`HANG_WIDTH` cells wide, never returns and never looks at its termination
    condition (a hung planner);
``test-hog``
    on a map :data:`HOG_WIDTH` cells wide, allocates memory without bound and never looks at
    its termination condition;
``test-hog-polling``
    on any map, allocates the same way but stops (``TIMEOUT``) when its termination condition
    says so, as a well-behaved planner does — it shows what OMPL's own ``maxMem`` enforces.

On other maps the first two give up at once (``TIMEOUT``, no path), so that one experiment
has a hung unit, a hogging unit and normal units side by side.

A unit runs in its own process, so that process must register them too. The folder
:data:`SITE_DIR` holds a ``sitecustomize.py`` that does; Python imports ``sitecustomize``
from ``PYTHONPATH`` at start-up (the ``site`` module), so :func:`environment` — the
environment with that folder and the repository on ``PYTHONPATH`` — gives every process
started with it (a driver, ``dask worker``, and the unit processes they start) these planners.
In the test process itself they are registered only while the fault tests run.

The hogs touch every page they allocate (resident memory, which is what OMPL measures), in
chunks of :data:`CHUNK_MB` with a pause between, and stop allocating at :data:`CAP_MB` so that
a failing test cannot take the machine down; then they hang.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
from ompl import base as ob

from planners.baselines import BASELINES, BaselineSpec
from planners.ompl.baselines import FACTORIES

REPO = Path(__file__).resolve().parent.parent
SITE_DIR = Path(__file__).resolve().parent / "faultsite"
CHUNK_MB = 8
# About 400 MB/s at most: a watcher polling every 0.1 s sees at most ~40 MB more than its limit.
PAUSE_S = 0.02
CAP_MB = 2048
# The paper's 10 x 10 map hangs, its 20 x 20 map hogs; the others are normal.
HANG_WIDTH = 10
HOG_WIDTH = 20


def _map_width(planner: ob.Planner) -> int:
    return int(planner.getSpaceInformation().getStateSpace().getBounds().high[0])


class HangingPlanner(ob.Planner):
    """A planner stuck forever, deaf to OMPL's termination condition."""

    def __init__(self, si: ob.SpaceInformation) -> None:
        super().__init__(si, "test-hang")

    def solve(self, ptc) -> ob.PlannerStatus:
        while _map_width(self) == HANG_WIDTH:
            time.sleep(0.05)
        return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)


class HoggingPlanner(ob.Planner):
    """A planner that allocates memory until it is stopped (or, if ``polls``, until OMPL's
    termination condition — time or memory — is true)."""

    def __init__(self, si: ob.SpaceInformation, name: str = "test-hog", polls: bool = False):
        super().__init__(si, name)
        self.polls = polls
        self.held: list[np.ndarray] = []

    def clear(self) -> None:
        super().clear()
        self.held = []

    def solve(self, ptc) -> ob.PlannerStatus:
        if not self.polls and _map_width(self) != HOG_WIDTH:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        while len(self.held) * CHUNK_MB < CAP_MB:
            if self.polls and ptc():
                return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
            self.held.append(np.ones(CHUNK_MB * 2**20, dtype=np.uint8))
            time.sleep(PAUSE_S)
        while not (self.polls and ptc()):
            time.sleep(0.05)
        return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)


FAULT_BASELINES = {
    spec.name: spec
    for spec in (
        BaselineSpec("test-hang", "a hung planner (tests only)", "HangingPlanner"),
        BaselineSpec("test-hog", "allocates without bound (tests only)", "HoggingPlanner"),
        BaselineSpec(
            "test-hog-polling",
            "allocates until OMPL's termination condition (tests only)",
            "HoggingPlanner",
        ),
    )
}
FAULT_FACTORIES = {
    "test-hang": HangingPlanner,
    "test-hog": HoggingPlanner,
    "test-hog-polling": lambda si: HoggingPlanner(si, "test-hog-polling", polls=True),
}


def register() -> None:
    """Add the fault planners to OMPL's baselines in this process."""
    BASELINES.update(FAULT_BASELINES)
    FACTORIES.update(FAULT_FACTORIES)


def environment() -> dict[str, str]:
    """This process's environment with the fault planners on every Python process's path."""
    env = dict(os.environ)
    paths = [str(SITE_DIR), str(REPO), *filter(None, env.get("PYTHONPATH", "").split(os.pathsep))]
    env["PYTHONPATH"] = os.pathsep.join(paths)
    return env
