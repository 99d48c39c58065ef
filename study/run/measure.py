"""Measuring each run of a unit's Benchmark: the pre- and post-run events (each run's path
measured, its values collected per planner, the first run's path kept), the anytime planners'
solutions over time, the values written back into OMPL's records, and the untimed warm runs
before the clocks start.

A planner over the robot's pose (:mod:`study.robot.se2`) returns poses. Its path's metrics
(length, clearance, ``path valid`` …) are those of the centre's path, as for every planner:
for a differential drive the polyline through the poses' positions (it drives straight between
them), for a car-like one its Reeds–Shepp curves sampled at the checker's step. Its footprint
columns are the sweep of the motion it planned, with its planned headings
(:func:`study.robot.se2.sweep_poses`, :func:`study.robot.se2.sweep_curves`), not of headings
re-derived from the centre's path; so is a differential drive's trip
(:func:`study.robot.se2.pose_trip`: every planned turn on the spot timed). A car's trip is
timed along its sampled curves (:func:`study.robot.trip.trip`)."""

from __future__ import annotations

import bisect
import itertools
import logging
import math
import time
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou

import planners
from maps.grid import GridMap
from planners.geometry.traversal import colliding_segments
from planners.lookup import planner_spec
from planners.ompl import GridPlanner, reset_checker_counts
from planners.ompl.setup import run_check_counts, stop_watch, watch_best_cost
from study.columns import LOG_TYPES, METRICS
from study.metrics import path_metrics
from study.robot.motion import map_metres
from study.robot.se2 import (
    FootprintChecker,
    cells_to_metres,
    pose_trip,
    sweep_curves,
    sweep_poses,
)
from study.robot.sweep import Sweep, sweep
from study.robot.trip import Trip, trip
from study.run.convergence import (
    BEST_COST_KEYS,
    anytime_values,
    best_cost_series,
    single_solution_values,
)
from study.run.log_text import log_value, utf8_text
from study.run.search_timing import SearchTimes
from study.units import (
    Unit,
    run_seed,
)

logger = logging.getLogger(__name__)

# The least time between two polls of an anytime planner's best cost (planners.ompl.setup.
# watch_best_cost): a poll costs about 2 µs, so at most 2 % of the planner's time.
WATCH_PERIOD_S = 1e-4


class RunCollector:
    """The pre- and post-run events: measures each run's path, remembers the values per
    planner, and keeps the first run's path (and a grid planner's expanded cells)."""

    def __init__(
        self,
        unit: Unit,
        grid: GridMap,
        ss: og.SimpleSetup,
        search_times: dict[str, SearchTimes],
        checker: FootprintChecker | None = None,
    ) -> None:
        self._unit = unit
        # A planner over the robot's pose: its states are poses, checked by this checker.
        self._checker = checker
        self._search_times = search_times
        self._grid = grid
        self._ss = ss
        self._occupancy = np.ascontiguousarray(grid.occupancy)
        self._corner_cutting = unit.movement == "8-corner-cutting"
        self._metrics = set(unit.metrics) or set(METRICS)
        self.values: dict[str, list[dict[str, str]]] = {}
        # Per configuration and run: the watched best cost's changes (None: not watched).
        self.events: dict[str, list[list[tuple[float, float]] | None]] = {}
        self.paths: list[dict[str, Any]] = []
        self._anytime = {c.name: planner_spec(c.planner).anytime for c in unit.planners}
        self._watched = False
        self._body = unit.robot_body()
        # The body's values of each path measured so far: a deterministic planner's runs repeat
        # the same path, and its sweep is the dearest measurement.
        self._body_values_of: dict[bytes, dict[str, Any]] = {}

    def before(self, planner: ob.Planner) -> None:
        # Each run's samplers are created in it, from OMPL's global generator: reseeding it
        # here makes a run depend on its own seed only, not on the planners run before it.
        name = planner.getName()
        run = len(self.values.get(name, []))
        seed_ompl(run_seed(self._unit.seed, name, run))
        reset_checker_counts(self._ss)
        # RRT*, Informed RRT* and BIT* tell their best cost (PRM and PRM* do not, in Python):
        # watched through the checkers, it gives each solution's time within WATCH_PERIOD_S.
        best_cost = getattr(planner, "bestCost", None)
        self._watched = bool(self._anytime.get(name)) and best_cost is not None
        if self._watched:
            watch_best_cost(self._ss, lambda: best_cost().value(), period_s=WATCH_PERIOD_S)

    def __call__(self, planner: ob.Planner, run: Any) -> None:
        name = planner.getName()
        events = stop_watch(self._ss)
        self.events.setdefault(name, []).append(events if self._watched else None)
        index = len(self.values.get(name, []))
        values: dict[str, Any] = {"run seed": run_seed(self._unit.seed, name, index)}
        typed = {
            **LOG_TYPES["grid"],
            **LOG_TYPES["work"],
            **LOG_TYPES["metric"],
            **LOG_TYPES["check"],
        }
        if self._unit.simplify:
            typed.update(LOG_TYPES["simplified"])
        if self._body is not None:
            typed.update(LOG_TYPES["body"])
        if isinstance(planner, GridPlanner):
            typed["graph states"] = "INTEGER"  # OMPL recorded 0: it cannot ask a Python planner
        try:
            values.update(self._work_values(float(run["time REAL"])))
            if isinstance(planner, GridPlanner):
                values.update(self._grid_values(planner, index, float(run["time REAL"])))
            pdef = planner.getProblemDefinition()
            path = self._ss.getSolutionPath() if pdef.hasExactSolution() else None
            if name not in self.values:
                self.paths.append(self._first_path(planner, path))
            values.update(self._path_values(path))
            if self._unit.simplify:
                values.update(self._simplified_values(path))
        except Exception as exc:  # an exception here would abort every planner's runs
            values["error"] = f"measuring the run failed: {type(exc).__name__}: {exc}"
            logger.error("%s: %s", name, values["error"])
        self.values.setdefault(name, []).append(
            {f"{key} {kind}": log_value(values.get(key)) for key, kind in typed.items()}
        )

    def _work_values(self, run_time_s: float) -> dict[str, Any]:
        """The run's checks, without the Benchmark's checks of its solution path after the
        planner returned (:func:`planners.ompl.setup.run_check_counts`)."""
        counts = run_check_counts(self._ss)
        return {
            "state checks": counts.state_checks,
            "motion checks": counts.motion_checks,
            "cells examined": counts.cells_examined,
            "checker time": counts.time_s,
            "checker share": counts.time_s / run_time_s if run_time_s > 0 else None,
            "valid segment fraction": counts.valid_motion_fraction,
        }

    def _grid_values(self, planner: GridPlanner, index: int, run_time_s: float) -> dict[str, Any]:
        out: dict[str, Any] = {"error": planner.error}
        times = self._search_times.get(planner.getName())
        if times is not None:
            out.update(
                {
                    "search time": times.runs[index],
                    "warm up search time": times.warm_up_s,
                    "floor search time": times.floor[index],
                }
            )
        result = planner.last_result
        if result is not None:
            # From the cell path to the run's path: the smoother, then OMPL's simplifier.
            smoothing_s = result.smoothing_time_s + planner.simplify_time_s
            out.update(
                {
                    "search time in run": result.time_s,
                    "smoothing time": smoothing_s,
                    "overhead time": run_time_s - result.time_s - smoothing_s,
                    "expanded nodes": result.expansions,
                    "generated nodes": result.generated,
                    "smoothing repairs": result.smoothing_repairs,
                    "safety fallback": result.safety_fallback,
                    "graph states": result.expansions,
                }
            )
        return out

    def measure_untimed(self, path: og.PathGeometric) -> None:
        """Measure ``path`` as a run's would be and forget it: what warms the measurements'
        kernels up before the Benchmark (:func:`warm_runs`)."""
        self._path_values(path)
        if self._unit.simplify:
            self._simplified_values(path)

    def _first_path(self, planner: ob.Planner, path: og.PathGeometric | None) -> dict[str, Any]:
        points = self._points(path) if path is not None else np.zeros((0, 2))
        record: dict[str, Any] = {
            "planner_config": planner.getName(),
            "points_x": points[:, 0].tolist(),
            "points_y": points[:, 1].tolist(),
            "expanded_x": None,
            "expanded_y": None,
        }
        if isinstance(planner, GridPlanner) and planner.last_result is not None:
            # The same deterministic search again, outside OMPL's clock, to list its cells.
            result = planners.solve(
                planner.planner,
                self._grid,
                self._unit.start,
                self._unit.goal,
                return_expanded=True,
                **planner.params,
            )
            record["expanded_x"] = result.expanded[:, 0].tolist()
            record["expanded_y"] = result.expanded[:, 1].tolist()
        return record

    def _points(self, path: og.PathGeometric) -> np.ndarray:
        """The centre's path in cell units (module docstring)."""
        if self._checker is None:
            return np.array([(s[0], s[1]) for s in path.getStates()], dtype=np.float64)
        poses = self._poses(path)
        if self._body.turns_in_place or len(poses) < 2:
            return np.ascontiguousarray(poses[:, :2])
        curves = [self._checker.curve_poses(*a, *b) for a, b in itertools.pairwise(poses)]
        return np.ascontiguousarray(np.concatenate(curves)[:, :2])

    def _poses(self, path: og.PathGeometric) -> np.ndarray:
        return np.array(
            [(s.getX(), s.getY(), s.getYaw()) for s in path.getStates()], dtype=np.float64
        )

    def _is_valid(self, points: np.ndarray) -> bool:
        h, w = self._occupancy.shape
        x, y = points[:, 0], points[:, 1]
        inside = (x >= 0) & (y >= 0) & (x < w) & (y < h)
        if not inside.all():
            return False
        if self._occupancy[y.astype(np.int64), x.astype(np.int64)].any():
            return False
        return not colliding_segments(self._occupancy, points, self._corner_cutting).any()

    def _path_values(self, path: og.PathGeometric | None) -> dict[str, Any]:
        if path is None:
            return {}
        points = self._points(path)
        metrics = path_metrics(
            self._grid,
            points,
            safety_distance_cells=self._unit.safety_distance_cells,
            safety_factor=self._unit.safety_factor,
        ).as_dict()
        out: dict[str, Any] = {
            name.replace("_", " "): value
            for name, value in metrics.items()
            if name in self._metrics
        }
        out["path valid"] = self._is_valid(points)
        if self._body is not None:
            out.update(self._body_values(points, None if self._checker is None else path))
        return out

    def _swept(self, points: np.ndarray, path: og.PathGeometric | None) -> Sweep:
        """The footprint's sweep: along the 2-D path, or along a pose path's planned motion."""
        if path is None:
            return sweep(self._grid, self._body, map_metres(self._grid, points))
        poses = self._poses(path)
        if self._body.turns_in_place:
            return sweep_poses(self._grid, self._body, cells_to_metres(self._grid, poses))
        return sweep_curves(self._checker, poses)

    def _trip(self, metres: np.ndarray, path: og.PathGeometric | None) -> Trip:
        """The trip along the 2-D path, or along a differential drive's planned motion."""
        if path is None or not self._body.turns_in_place:
            return trip(metres, self._body)
        return pose_trip(cells_to_metres(self._grid, self._poses(path)), self._body)

    def _body_values(
        self, points: np.ndarray, path: og.PathGeometric | None = None
    ) -> dict[str, Any]:
        """The robot's footprint swept along the path and its trip (study.robot), in metres;
        with a pose path, its sweep is that of the planned motion (:meth:`_swept`)."""
        key = points.tobytes() if path is None else self._poses(path).tobytes()
        if key not in self._body_values_of:
            metres = map_metres(self._grid, points)
            swept = self._swept(points, path)
            values: dict[str, Any] = {
                "footprint feasible": swept.feasible,
                "body clearance m": swept.min_clearance_m,
                "worst overlap m2": swept.worst_overlap_m2,
                "turns in place": swept.turns_in_place,
                "turn in place rad": swept.turn_in_place_rad,
            }
            if self._body.limits is not None:
                timed = self._trip(metres, path)
                values.update(
                    {
                        "travel time s": timed.time_s,
                        "peak lateral acceleration mps2": timed.peak_lateral_acceleration_mps2,
                        "stops": timed.stops if timed.drivable else None,
                        "turning time s": timed.turning_time_s,
                    }
                )
            self._body_values_of[key] = values
        return self._body_values_of[key]

    def _simplified_values(self, path: og.PathGeometric | None) -> dict[str, Any]:
        if path is None:
            return {}
        copy = og.PathGeometric(path)  # a deep copy: the headline path stays as planned
        t0 = time.perf_counter()
        og.PathSimplifier(self._ss.getSpaceInformation()).simplifyMax(copy)
        elapsed = time.perf_counter() - t0
        points = self._points(copy)
        metrics = path_metrics(self._grid, points)
        return {
            "simplified length cells": metrics.length_cells,
            "simplified min clearance cells": metrics.min_clearance_cells,
            "simplified path valid": self._is_valid(points),
            "simplification time": elapsed,
        }


def add_convergence(
    benchmark: ot.Benchmark,
    values: dict[str, list[dict[str, str]]],
    watched: dict[str, list[list[tuple[float, float]] | None]],
    unit: Unit,
) -> None:
    """Add each run's time to first solution and lengths at the budgets
    (:mod:`study.run.convergence`) to its collected values, and an anytime run's solutions to
    its progress rows.

    An anytime run's solutions are its watched best cost's changes (``watched``) where it was
    watched, else the best costs of OMPL's progress samples; a run that returned a path
    better than they showed (it returned before a check or a sample saw its last solution)
    had it by its end, OMPL's ``time``. They also go into the run's progress rows
    (:func:`progress_rows`), so that its cost-over-time curve in the log and database has
    every solution at its time. Every other run's values come from its time.
    """
    anytime_of = {c.name: planner_spec(c.planner).anytime for c in unit.planners}
    typed = LOG_TYPES["progress"]
    exp = benchmark.getRecordedExperimentData()
    recorded = exp.planners
    for planner in recorded:
        name = planner.name.removeprefix("geometric_")
        progress = planner.runsProgressData
        keys = planner.progressPropertyNames
        cost_key = next((k for k in keys if k in BEST_COST_KEYS), None)
        for index, (run, extra) in enumerate(zip(planner.runs, values[name], strict=True)):
            time_s = float(run["time REAL"])
            length = extra.get("length cells REAL", "")
            solved = run["solved BOOLEAN"] == "1" and extra.get("path valid BOOLEAN") == "1"
            if not anytime_of[name]:
                found = single_solution_values(
                    solved=solved,
                    time_s=time_s,
                    length_cells=float(length) if length else None,
                    time_limit_s=unit.time_limit_s,
                )
            else:
                sampled = progress[index] if index < len(progress) else []
                seen = watched[name][index]
                # A change a poll saw came no later than the run's end.
                solutions = (
                    [(min(t, time_s), cost) for t, cost in seen]
                    if seen is not None
                    else best_cost_series(sampled)
                )
                last = min((cost for _, cost in solutions), default=math.inf)
                # (OMPL writes some best costs with six decimals: a shorter path is shorter
                # by more than their rounding.)
                if solved and length and float(length) < last * (1 - 1e-6):
                    solutions.append((time_s, float(length)))
                found = anytime_values(solutions, time_limit_s=unit.time_limit_s)
                if cost_key is not None and index < len(progress):
                    progress[index] = progress_rows(sampled, solutions, keys, cost_key)
            found["anytime"] = anytime_of[name]
            extra.update({f"{k} {kind}": log_value(found.get(k)) for k, kind in typed.items()})
        planner.runsProgressData = progress
    exp.planners = recorded
    del exp, recorded


def progress_rows(
    samples: list[dict[str, str]],
    solutions: list[tuple[float, float]],
    keys: list[str],
    cost_key: str,
) -> list[dict[str, str]]:
    """A run's progress rows: OMPL's samples and a row for each solution at a time no sample
    has (its other properties empty: every row has every key, because the log writes values
    in key order), in time order, each with the run's best cost at its time (``solutions``:
    ``(time, best cost)`` in time order).

    The watched solutions' times count from the pre-run event, just before OMPL's clock of
    the run starts; OMPL's samples count from the start of their own thread, later, so the
    cost one read can be one the watch saw only at a later time: the solutions' cost at a
    sample's time keeps the curve on one clock.
    """
    times = [t for t, _ in solutions]

    def cost_at(t: float) -> str:
        at = bisect.bisect_right(times, t)
        return repr(solutions[at - 1][1]) if at else repr(math.inf)

    sampled = {float(sample["time REAL"]) for sample in samples}
    rows = [{**sample, cost_key: cost_at(float(sample["time REAL"]))} for sample in samples]
    # The database keys progress rows by run and time (a second row at a time is dropped):
    # one row a time, the last solution's, the best (a change a poll saw after the run's end
    # is put at its end, where the returned path can be too).
    latest = dict(solutions)
    rows += [
        {**dict.fromkeys(keys, ""), "time REAL": repr(t), cost_key: repr(cost)}
        for t, cost in latest.items()
        if t not in sampled
    ]
    return sorted(rows, key=lambda row: float(row["time REAL"]))


def write_back(benchmark: ot.Benchmark, values: dict[str, list[dict[str, str]]]) -> None:
    """Put the collected values into the Benchmark's record, the one place from which they
    reach the log (the post-run event writes into a copy)."""
    exp = benchmark.getRecordedExperimentData()
    recorded = exp.planners
    for planner in recorded:
        name = planner.name.removeprefix("geometric_")
        runs = planner.runs
        collected = values.get(name, [])
        if len(collected) != len(runs):
            raise RuntimeError(f"{name}: {len(collected)} post-run records for {len(runs)} runs")
        for run, extra in zip(runs, collected, strict=True):
            for key, value in extra.items():
                run[key] = value
        planner.runs = runs
    exp.planners = recorded
    del exp, recorded


def paths_with_identity(
    paths: list[dict[str, Any]], unit: Unit, rows: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    """The first runs' paths with the unit's identity and each run's status."""
    first = {row["planner_config"]: row for row in rows if row["run"] == 0}
    return [
        {
            "unit_key": unit.key(),
            "map": utf8_text(unit.map),
            "query_id": unit.query_id,
            "planner": first[p["planner_config"]]["planner"],
            "status": first[p["planner_config"]]["status"],
            **p,
        }
        for p in paths
    ]


def warm_runs(
    grid_planners: list[GridPlanner],
    ss: og.SimpleSetup,
    collector: RunCollector,
    unit: Unit,
) -> float:
    """Run what the Benchmark's runs will run once, untimed, on the unit's own grid and query,
    so that nothing inside a run's clock compiles or loads: each grid configuration's whole
    run (search, smoother, OMPL's simplifier, the exact check of a simplified path, the OMPL
    path) and the post-run measurements (metrics, exact check, OMPL's simplifier with
    ``simplify``) on a path from the start to the goal: the best of the grid configurations'
    paths, else the straight segment.

    :func:`planners.warm_up` compiles the kernels on a tiny grid, but numba compiles (or loads)
    again for every new type of argument — the map's read-only array among them — so a
    configuration's first smoothing on the map took 58–66 ms against 0.19 ms later, or seconds
    to a minute with a cold cache. The checkers' counts are reset afterwards.

    Returns
    -------
    float
        Seconds it took.
    """
    t0 = time.perf_counter()
    pdef = ss.getProblemDefinition()
    si = ss.getSpaceInformation()
    for planner in grid_planners:
        planner.setProblemDefinition(pdef)
        planner.setup()
        planner.solve(ob.timedPlannerTerminationCondition(unit.time_limit_s))
        planner.clear()
    if pdef.hasExactSolution():
        path = og.PathGeometric(ss.getSolutionPath())  # a copy outlives the cleared solutions
    else:
        path = og.PathGeometric(si)
        state = si.allocState()  # never freed by hand; append copies it
        for x, y in (unit.start, unit.goal):
            state[0], state[1] = x + 0.5, y + 0.5
            path.append(state)
    pdef.clearSolutionPaths()
    collector.measure_untimed(path)
    reset_checker_counts(ss)
    return time.perf_counter() - t0


def seed_ompl(seed: int) -> None:
    """Seed OMPL's random generators (every one made from now on) with ``seed``."""
    # Only the first setSeed of a process makes OMPL's log line right (the unit's seed is an
    # experiment parameter as well); later ones still reseed every new generator, so the
    # "already started" error a reused process would print is silenced.
    ou.noOutputHandler()
    try:
        ou.RNG.setSeed(int(seed))
    finally:
        ou.restorePreviousOutputHandler()
