"""One unit of work as one ``ompl.tools.Benchmark``: every planner on one query, with our columns.

:func:`run_unit` builds the map, the OMPL problem and every planner configuration of a
:class:`study.units.Unit` in this process, runs OMPL's Benchmark, and writes its log with our
own per-run columns added. It returns the same runs as typed rows for the Parquet table.

Our columns, added to every planner's runs (grid planners and OMPL's alike, so that they compare):

* from the grid planners' own search: ``search time`` (the search alone, timed before the
  Benchmark with nothing but searches between the clocks, :mod:`study.run.search_timing`; OMPL's
  ``time`` also holds about 1–4 ms of framework overhead, which dominates on small maps),
  ``search time in run`` (the same search timed inside the Benchmark's run, after the previous
  run's post-processing: kept to show the difference), ``warm up search time``, ``floor search
  time`` (a one-step query), ``expanded nodes``, ``generated nodes``, ``smoothing repairs``,
  ``smoothing time``, ``safety fallback``; ``graph states`` is replaced by the expansions (OMPL
  records 0 for a Python planner). Empty — NULL in the database — for OMPL's planners.
* for every planner, the work it asked of our Python checkers until it returned
  (:func:`planners.ompl.setup.run_check_counts`: the Benchmark's checks of the solution path
  left out): ``state checks``, ``motion checks``, ``cells examined``, ``checker time`` and
  ``checker share`` (of OMPL's ``time``); OMPL's ``valid segment fraction``, which counts only
  its own validator and reads 0 with ours, is replaced by valid motions / motion checks (empty
  without motion checks).
* for every planner, how its solution came (:mod:`study.run.convergence`): ``anytime``, ``first
  solution time`` and ``length at B ms cells`` for the budgets of
  :data:`study.columns.BUDGETS_MS`. For RRT*, Informed RRT* and BIT*, from the planner's own
  best cost, which the checkers poll while it plans (:func:`planners.ompl.setup.watch_best_cost`,
  every ``WATCH_PERIOD_S`` at most): each change at its time, also added to the run's progress
  rows (their other properties empty), so that its cost-over-time curve has them; for PRM and
  PRM*, which do not tell it to Python, from OMPL's progress samples (taken every 5 ms); a
  solved anytime run that neither shows had its path by its end (OMPL's ``time``). For every
  other planner, from the run's time.
* for every planner, from the returned path, by :func:`study.metrics.path_metrics`: ``length
  cells``, ``min clearance cells`` (OMPL's own ``solution clearance`` is a *mean over vertices*;
  both are kept), ``unsafe samples``, ``safety cost``, ``total turning rad``, ``max curvature``
  and the rest of :class:`study.metrics.PathMetrics`; ``path valid`` (the exact grid check of
  every state and segment); ``error`` (a crash's message).
* with ``simplify``: OMPL's ``simplifyMax`` (what its Benchmark does) on a copy of the path,
  recorded as ``simplified length cells``, ``simplified min clearance cells``, ``simplified
  path valid`` and ``simplification time`` — separate columns, because the simplifier turns a
  grid path into another path; the headline columns are always the planner's own path.

Before the Benchmark, after the searches are timed, each grid configuration runs once and a
path is measured, untimed, on the unit's own map (:func:`_warm_runs`): nothing a run does
compiles or loads inside its clock.

Rules of the OMPL 2.0.1 binding followed here: values written in the post-run event are lost
(the event gets a copy of the run's record), so they are collected there and written back
through ``getRecordedExperimentData()`` before the log is saved; the ``SimpleSetup`` outlives
the Benchmark; the post-run callback is replaced by a no-op before the objects die, so that no
nanobind leak is reported at exit.
"""

from __future__ import annotations

import bisect
import json
import logging
import math
import re
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou

import planners
from maps.grid import GridMap
from planners.lookup import planner_spec, with_movement
from planners.ompl import GridPlanner, make_ompl_planner, make_setup, reset_checker_counts
from planners.ompl.setup import run_check_counts, stop_watch, watch_best_cost
from planners.traversal import colliding_segments
from study.columns import LOG_TYPES, METRICS, PARQUET_RENAMES, TEXT
from study.metrics import path_metrics
from study.run.convergence import (
    BEST_COST_KEYS,
    PROGRESS_PERIOD_S,
    anytime_values,
    best_cost_series,
    single_solution_values,
)
from study.run.provenance import provenance
from study.run.search_timing import SearchTimes, time_searches
from study.units import (
    PlannerConfig,
    Unit,
    UnitOutcome,
    derive_seed,
    load_unit_map,
    map_family,
    run_seed,
)

logger = logging.getLogger(__name__)

# The least time between two polls of an anytime planner's best cost (planners.ompl.setup.
# watch_best_cost): a poll costs about 2 µs, so at most 2 % of the planner's time.
WATCH_PERIOD_S = 1e-4

# OMPL's status enum, value -> name, as its log and database number them.
STATUS_NAMES: dict[int, str] = {
    member.value: name.lower().replace("_", " ")
    for name, member in type(ob.PlannerStatus.EXACT_SOLUTION).__members__.items()
    if name != "TYPE_COUNT"
}


def _experiment_parameters(unit: Unit) -> dict[str, tuple[str, str]]:
    penalties = sorted(
        {
            str(planner_spec(c.planner).resolve(c.param_dict)["penalty"])
            for c in unit.planners
            if "penalty" in planner_spec(c.planner).param_names
        }
    )
    return {
        # Planner Arena calls the Benchmark's own name "experiment".
        "study": (TEXT, log_text(unit.experiment)),
        "unit_key": (TEXT, unit.key()),
        "map": (TEXT, log_text(unit.map)),
        "query_id": (TEXT, log_text(unit.query_id)),
        "start_x": ("INTEGER", str(unit.start[0])),
        "start_y": ("INTEGER", str(unit.start[1])),
        "goal_x": ("INTEGER", str(unit.goal[0])),
        "goal_y": ("INTEGER", str(unit.goal[1])),
        "movement": (TEXT, unit.movement),
        "safety_distance_cells": ("INTEGER", str(unit.safety_distance_cells)),
        "d": ("REAL", repr(unit.safety_factor)),
        "penalty": (TEXT, ",".join(penalties) or "none"),
        # The log's own seed line keeps the first seed a process set, whatever came after; the
        # converter drops spaces from these names, and "seed" is taken by that line's column.
        "rng_seed": ("INTEGER", str(unit.seed)),
        **_robot_parameters(unit),
    }


def _robot_parameters(unit: Unit) -> dict[str, tuple[str, str]]:
    """The robot the experiment plans for, as log properties (none without a robot: the log
    has no empty value)."""
    if unit.robot_radius_m is None:
        return {}
    return {
        "robot": (TEXT, log_text(unit.robot or "unnamed")),
        "robot_radius_m": ("REAL", repr(float(unit.robot_radius_m))),
        "inflation_radius_m": ("REAL", repr(float(unit.inflation_radius_m))),
        "cost_scaling_factor": ("REAL", repr(float(unit.cost_scaling_factor))),
    }


# What ends a line where the converter reads the log (Python's universal newlines).
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def utf8_text(text: str) -> str:
    r"""``text`` as UTF-8 can carry it (SQLite, Parquet, OMPL's log): the bytes of a file name
    that are not UTF-8, which Python holds as surrogate escapes, written as ``\xNN``.

    >>> utf8_text(b"room-\xff.map".decode("utf-8", "surrogateescape")), utf8_text("room 1.map")
    ('room-\\xff.map', 'room 1.map')
    """
    try:
        raw = text.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:  # a lone surrogate that stands for no byte
        return text.encode("utf-8", "backslashreplace").decode("utf-8")
    return raw.decode("utf-8", "backslashreplace")


def log_text(text: str) -> str:
    r"""A text as OMPL's log can carry it: the one rule for every text written there.

    :func:`utf8_text`; one line, because the converter reads the log line by line (a line
    break, ``\r`` included, becomes a space); no ";", the run values' separator (it becomes
    ","); no " = ", at which the converter splits a property and keeps only the part before a
    second one (it becomes " - "). The Parquet rows keep the text whole (only
    :func:`utf8_text`).

    >>> log_text("hall = east;\r\nlevel 2")
    'hall - east, level 2'
    """
    one_line = _LINE_BREAK.sub(" ", utf8_text(text).replace(";", ","))
    return one_line.replace(" = ", " - ")


def benchmark_name(unit: Unit) -> str:
    """The OMPL Benchmark's name of ``unit`` (:attr:`study.units.Unit.benchmark_name`) as its
    log carries it: :func:`log_text` with every blank as "_", because the converter keeps only
    the last word of the name's line.

    >>> from study.units import PlannerConfig
    >>> configs = (PlannerConfig("a", "astar"),)
    >>> benchmark_name(Unit("e", "my maps/a = b.map", "q", (0, 0), (1, 1), configs, seed=1))
    'e/my_maps/a_-_b.map/q'
    """
    return "".join("_" if char.isspace() else char for char in log_text(unit.benchmark_name))


def _log_value(value: Any) -> str:
    """A run property's text: empty for missing values, else :func:`log_text`."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, bool | np.bool_):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return log_text(str(value))


class _RunCollector:
    """The pre- and post-run events: measures each run's path, remembers the values per
    planner, and keeps the first run's path (and a grid planner's expanded cells)."""

    def __init__(
        self,
        unit: Unit,
        grid: GridMap,
        ss: og.SimpleSetup,
        search_times: dict[str, SearchTimes],
    ) -> None:
        self._unit = unit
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

    def before(self, planner: ob.Planner) -> None:
        # Each run's samplers are created in it, from OMPL's global generator: reseeding it
        # here makes a run depend on its own seed only, not on the planners run before it.
        name = planner.getName()
        run = len(self.values.get(name, []))
        _seed(run_seed(self._unit.seed, name, run))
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
            {f"{key} {kind}": _log_value(values.get(key)) for key, kind in typed.items()}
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
        kernels up before the Benchmark (:func:`_warm_runs`)."""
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
        return np.array([(s[0], s[1]) for s in path.getStates()], dtype=np.float64)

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
        return out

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


def _add_convergence(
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
    (:func:`_progress_rows`), so that its cost-over-time curve in the log and database has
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
                    progress[index] = _progress_rows(sampled, solutions, keys, cost_key)
            found["anytime"] = anytime_of[name]
            extra.update({f"{k} {kind}": _log_value(found.get(k)) for k, kind in typed.items()})
        planner.runsProgressData = progress
    exp.planners = recorded
    del exp, recorded


def _progress_rows(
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


def _write_back(benchmark: ot.Benchmark, values: dict[str, list[dict[str, str]]]) -> None:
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


# OMPL's planners name their real-valued properties REAL, and BIT* also DOUBLE.
REAL_KINDS = ("REAL", "DOUBLE")


def _typed(kind: str, text: str) -> Any:
    if text in ("", "nan", "inf", "-inf"):
        # pd.NA keeps a missing integer or boolean from turning its column into floats.
        return float("nan") if kind in REAL_KINDS else (None if kind == TEXT else pd.NA)
    if kind in REAL_KINDS:
        return float(text)
    if kind in ("INTEGER", "ENUM"):
        return int(float(text))
    if kind == "BOOLEAN":
        return text not in ("0", "false")
    return text


def rows_from_experiment(
    benchmark: ot.Benchmark, unit: Unit, grid: GridMap
) -> list[dict[str, Any]]:
    """One typed row per recorded run: the unit's identity and settings (``grid``'s cell size
    among them), OMPL's and our columns, provenance.

    Column names are the database's (spaces → ``_``), renamed by
    :data:`study.columns.PARQUET_RENAMES` where a unit belongs in the name; ``status`` is the
    status's name; ``solved`` means an exact solution whose path passed the exact grid check
    (``ompl_solved`` is OMPL's own flag, true for approximate solutions too).
    """
    exp = benchmark.getRecordedExperimentData()
    configs = {c.name: c for c in unit.planners}
    base = {
        "experiment": unit.experiment,
        "unit_key": unit.key(),
        "map": utf8_text(unit.map),
        "map_family": map_family(unit.map),
        # What rebuilds the unit's grid for figures (load_unit_map): loader options, resampling.
        "map_options": json.dumps(dict(unit.map_options), sort_keys=True),
        "resolution_m": float("nan") if unit.resolution_m is None else unit.resolution_m,
        # Metres per cell of the grid the runs planned on: what converts every cell column.
        "cell_size_m": grid.resolution_m,
        "query_id": unit.query_id,
        "start_x": unit.start[0],
        "start_y": unit.start[1],
        "goal_x": unit.goal[0],
        "goal_y": unit.goal[1],
        "reference_length_cells": (
            float("nan") if unit.reference_length is None else unit.reference_length
        ),
        "movement": unit.movement,
        "safety_distance_cells": unit.safety_distance_cells,
        "safety_factor": unit.safety_factor,
        "robot": unit.robot,
        **{
            name: float("nan") if value is None else float(value)
            for name, value in (
                ("robot_radius_m", unit.robot_radius_m),
                ("inflation_radius_m", unit.inflation_radius_m),
                ("cost_scaling_factor", unit.cost_scaling_factor),
            )
        },
        "seed": unit.seed,
        "time_limit_s": unit.time_limit_s,
        "memory_limit_mb": unit.memory_limit_mb,
        "started_at": exp.startTime.isoformat() if exp.startTime else None,
        **provenance(),
    }
    rows = []
    for planner in exp.planners:
        name = planner.name.removeprefix("geometric_")
        config = configs[name]
        smoothing, search_config = _smoothing_columns(config, unit.movement)
        for index, run in enumerate(planner.runs):
            row = dict(
                base,
                planner_config=name,
                planner=config.planner,
                params=json.dumps(config.param_dict, sort_keys=True),
                smoothing=smoothing,
                search_config=search_config,
                run=index,
            )
            for key, text in run.to_dict().items():
                label, kind = key.rsplit(" ", 1)
                column = "_".join(label.split())
                row[PARQUET_RENAMES.get(column, column)] = _typed(kind, text)
            row["status"] = STATUS_NAMES.get(row["status_code"], "unknown")
            row["solved"] = bool(
                row["status"] == "exact solution" and row.get("path_valid") is True
            )
            rows.append(row)
    del exp
    return rows


def _smoothing_columns(config: PlannerConfig, movement: str) -> tuple[str, str]:
    """A grid configuration's smoothing in words, and what decides its cell path (the planner
    and its resolved search parameters, as JSON); empty for an OMPL planner."""
    spec = planner_spec(config.planner)
    if not spec.grid:
        return "", ""
    resolved = spec.resolve(with_movement(config.planner, config.param_dict, movement))
    search = {"planner": config.planner, **spec.search_params(resolved)}
    return spec.smoothing(resolved), json.dumps(search, sort_keys=True)


def _paths_with_identity(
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


def _warm_runs(
    grid_planners: list[GridPlanner],
    ss: og.SimpleSetup,
    collector: _RunCollector,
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


def _log_text(benchmark: ot.Benchmark) -> str:
    """The Benchmark's log, through a private temporary file (OMPL writes only to files)."""
    with tempfile.TemporaryDirectory(prefix="study-log-") as folder:
        path = Path(folder) / "unit.log"
        benchmark.saveResultsToFile(str(path))
        return path.read_text()


def _seed(seed: int) -> None:
    # Only the first setSeed of a process makes OMPL's log line right (the unit's seed is an
    # experiment parameter as well); later ones still reseed every new generator, so the
    # "already started" error a reused process would print is silenced.
    ou.noOutputHandler()
    try:
        ou.RNG.setSeed(int(seed))
    finally:
        ou.restorePreviousOutputHandler()


def run_unit(
    unit: Unit, *, planner_factory: Callable[..., ob.Planner] = make_ompl_planner
) -> UnitOutcome:
    """Run ``unit`` as one OMPL Benchmark in this process.

    Parameters
    ----------
    unit : Unit
        What to run.
    planner_factory : callable
        Makes each planner, called as ``make_ompl_planner`` is; tests pass a failing one.

    Returns
    -------
    UnitOutcome
        The log's text and the typed rows (nothing is written: :mod:`study.results` does).

    Notes
    -----
    Run it in a fresh process per unit (:mod:`study.run.engines` does) for the log's seed line
    to be right and for stochastic runs to be reproducible from the recorded seed.
    """
    t0 = time.perf_counter()
    _seed(unit.seed)
    grid = load_unit_map(unit)
    grid_planners = [c.planner for c in unit.planners if planner_spec(c.planner).grid]
    warm_up_s = planners.warm_up(grid_planners) if grid_planners else 0.0
    ss = make_setup(grid, unit.start, unit.goal, movement=unit.movement)
    si = ss.getSpaceInformation()
    # The Benchmark holds only a C++ reference to ss: without ss alive, benchmark() segfaults.
    benchmark = ot.Benchmark(ss, benchmark_name(unit))
    try:
        for name, (kind, value) in _experiment_parameters(unit).items():
            benchmark.addExperimentParameter(name, kind, value)
        made = []
        for config in unit.planners:
            params = with_movement(config.planner, config.param_dict, unit.movement)
            # A planner's own generator is made with it: seeded per configuration, so that
            # it does not depend on which configurations were made before.
            _seed(derive_seed(unit.seed, config.name))
            made.append(
                planner_factory(config.planner, si, grid, config_name=config.name, **params)
            )
            benchmark.addPlanner(made[-1])
        search_times = time_searches(
            {p.getName(): (p.planner, p.params) for p in made if isinstance(p, GridPlanner)},
            grid,
            unit.start,
            unit.goal,
            runs=unit.runs,
            time_limit_s=unit.time_limit_s,
            seed=derive_seed(unit.seed, "search timing"),
        )
        collector = _RunCollector(unit, grid, ss, search_times)
        warm_up_s += _warm_runs(
            [p for p in made if isinstance(p, GridPlanner)], ss, collector, unit
        )
        del made
        benchmark.setPreRunEvent(collector.before)
        benchmark.setPostRunEvent(collector)
        request = ot.Request(
            maxTime=float(unit.time_limit_s),
            maxMem=float(unit.memory_limit_mb),
            runCount=int(unit.runs),
            timeBetweenUpdates=PROGRESS_PERIOD_S,
            displayProgress=False,
            saveConsoleOutput=False,
            simplify=False,  # see the module docstring: simplified columns are our own
        )
        benchmark.benchmark(request)
        _add_convergence(benchmark, collector.values, collector.events, unit)
        _write_back(benchmark, collector.values)
        log = _log_text(benchmark)
        rows = rows_from_experiment(benchmark, unit, grid)
        paths = _paths_with_identity(collector.paths, unit, rows)
    finally:
        # nanobind reports callbacks that still hold OMPL objects at exit as leaks (a watch
        # holds a planner).
        stop_watch(ss)
        benchmark.setPreRunEvent(lambda planner: None)
        benchmark.setPostRunEvent(lambda planner, run: None)
    wall_s = time.perf_counter() - t0
    for row in rows:
        row.update(unit_warm_up_s=warm_up_s, unit_wall_s=wall_s)
    logger.info("%s: %d runs in %.2f s", unit.benchmark_name, len(rows), wall_s)
    return UnitOutcome(unit.key(), log, rows, paths, warm_up_s, wall_s)
