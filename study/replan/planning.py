"""Replanning with one configuration: from scratch, or repairing an incremental search.

Every replanner answers :meth:`Replanner.plan` with the robot's path on the current map and
what finding it cost: ``time_s``, the planner's own search time, and ``expansions``.

* Most planners replan from scratch (:func:`planners.solve`), the baseline Nav2 uses.
* A planner whose engine is a :class:`planners.kernels.engine.MovingStartEngine` (D* Lite)
  keeps one engine for the whole episode: each replan moves its start to the robot's cell
  and passes it the cells that changed (``move_start``, ``change_indices``), then repairs.
* One whose engine is only an :class:`~planners.kernels.engine.IncrementalEngine` (LPA*)
  plans from a fixed start: it keeps its engine while the robot has not moved since its last
  plan and starts a new one from the robot's cell when it has.
* With hysteresis (:class:`Hysteresis`), the replanner keeps the old remaining path while it
  is still a legal path on the current map and its length is at most ``factor`` times the new
  path's; the time and work are the inner replanner's all the same.

The changes' repair and the robot's move are timed with the search: they are the incremental
planners' work.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass
from typing import Protocol

import numpy as np

import planners
from planners import PathValidationError, validate_path
from planners.grid.problem import make_problem
from planners.kernels.engine import IncrementalEngine, MovingStartEngine
from planners.kernels.paths import cells_of
from planners.kernels.state import EXPANSIONS, FOUND, UNLIMITED
from study.replan.episodes import Configuration


@dataclass(frozen=True)
class Plan:
    """One replan: the path (cells ``(x, y)``, robot first; ``None`` if there is none), the
    planner's search time, its expansions, and whether hysteresis kept the old path."""

    path: np.ndarray | None
    time_s: float
    expansions: int
    kept: bool = False


class Replanner(Protocol):
    """What the episode runner asks of a configuration."""

    def plan(
        self,
        occupancy: np.ndarray,
        robot: tuple[int, int],
        blocked: np.ndarray,
        freed: np.ndarray,
        old: np.ndarray | None,
    ) -> Plan:
        """The path from ``robot`` to the goal on ``occupancy``, which differs from the last
        plan's map by the cells ``blocked`` and ``freed``; ``old`` is the old remaining path."""
        ...


def path_length(path: np.ndarray) -> float:
    """The length of a cell path in cells (1 per straight move, √2 per diagonal)."""
    return float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0


class Fresh:
    """A planner that replans from scratch each time."""

    def __init__(self, configuration: Configuration, goal, movement: str) -> None:
        self.config = configuration.config
        self.goal = goal
        self.movement = movement

    def plan(self, occupancy, robot, blocked, freed, old) -> Plan:
        """A search from scratch on ``occupancy`` (see :meth:`Replanner.plan`)."""
        result = planners.solve(
            self.config.planner,
            occupancy,
            robot,
            self.goal,
            movement=self.movement,
            **self.config.param_dict,
        )
        path = np.asarray(result.path, dtype=np.int64) if result.solved else None
        return Plan(path, result.time_s, result.expansions)


class Incremental:
    """A planner whose engine repairs its search after map changes (and robot moves)."""

    def __init__(self, configuration: Configuration, goal, movement: str) -> None:
        self.spec = planners.PLANNERS[configuration.config.planner]
        self.params = self.spec.resolve({**configuration.config.param_dict, "movement": movement})
        self.goal = goal
        self.movement = movement
        self.engine = None

    def _new(self, occupancy, robot):
        problem = make_problem(occupancy, robot, self.goal, self.movement)
        return self.spec.make_engine(problem, self.params)

    def plan(self, occupancy, robot, blocked, freed, old) -> Plan:
        """The engine's repair after the changes (and the robot's move), or a new engine
        where it cannot follow the robot (see :meth:`Replanner.plan`)."""
        engine = self.engine
        moved = engine is not None and self._start(engine) != tuple(robot)
        fresh = engine is None or (moved and not isinstance(engine, MovingStartEngine))
        if fresh:
            # A new engine's arrays come from the pool before the clock starts, as in solve.
            engine = self.engine = self._new(occupancy, robot)
        wp = engine.problem.padded_width
        t0 = time.perf_counter()
        if not fresh:
            if moved:
                engine.move_start(tuple(robot))
            engine.change_indices(_padded(blocked, wp), _padded(freed, wp))
        status = engine.advance(UNLIMITED)
        route = engine.route() if status == FOUND else None
        time_s = time.perf_counter() - t0
        path = None if route is None else cells_of(route[0], wp)
        return Plan(path, time_s, int(engine.counters[EXPANSIONS]))

    @staticmethod
    def _start(engine) -> tuple[int, int]:
        y, x = divmod(int(engine.problem.start), engine.problem.padded_width)
        return (x - 1, y - 1)


class Hysteresis:
    """Keep the old remaining path unless the new one is shorter by more than ``factor``."""

    def __init__(self, inner: Replanner, factor: float, movement: str) -> None:
        self.inner = inner
        self.factor = factor
        self.movement = movement

    def plan(self, occupancy, robot, blocked, freed, old) -> Plan:
        """The inner replanner's plan, or ``old`` where it is legal and short enough."""
        new = self.inner.plan(occupancy, robot, blocked, freed, old)
        if old is None or new.path is None or not self._legal(occupancy, old):
            return new
        if path_length(old) <= self.factor * path_length(new.path) + 1e-9:
            return Plan(old, new.time_s, new.expansions, kept=True)
        return new

    def _legal(self, occupancy, path) -> bool:
        try:
            validate_path(occupancy, [tuple(c) for c in path.tolist()], movement=self.movement)
        except PathValidationError:
            return False
        return True


def replanner(configuration: Configuration, goal, movement: str) -> Replanner:
    """The replanner of ``configuration``: incremental where its planner's engine is."""
    kind = Incremental if is_incremental(configuration.config.planner) else Fresh
    inner = kind(configuration, goal, movement)
    if configuration.hysteresis is None:
        return inner
    return Hysteresis(inner, configuration.hysteresis, movement)


@functools.cache
def is_incremental(planner: str) -> bool:
    """Whether ``planner``'s engine takes map changes (an
    :class:`~planners.kernels.engine.IncrementalEngine`), tried on a two-cell map.

    >>> is_incremental("dstar-lite"), is_incremental("astar")
    (True, False)
    """
    spec = planners.PLANNERS[planner]
    problem = make_problem(np.zeros((1, 2), dtype=bool), (0, 0), (1, 0), "8")
    return isinstance(spec.make_engine(problem, spec.resolve({})), IncrementalEngine)


def _padded(cells: np.ndarray, wp: int) -> np.ndarray:
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    return (cells[:, 1] + 1) * wp + cells[:, 0] + 1
