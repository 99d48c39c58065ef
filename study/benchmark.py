"""One unit of work as one ``ompl.tools.Benchmark``: every planner on one query, with our columns.

:func:`run_unit` builds the map, the OMPL problem and every planner configuration of a
:class:`study.units.Unit` in this process, runs OMPL's Benchmark, and writes its log with our
own per-run columns added. It returns the same runs as typed rows for the Parquet table.

Our columns, added to every planner's runs (grid planners and OMPL's alike, so that they compare):

* from the grid planners' own search: ``search time`` (the core's timer; OMPL's ``time`` also
  holds about 1–4 ms of framework overhead, which dominates on small maps), ``expanded nodes``,
  ``generated nodes``, ``smoothing repairs``, ``smoothing time``, ``safety fallback``; ``graph
  states`` is replaced by the expansions (OMPL records 0 for a Python planner). Empty — NULL in
  the database — for OMPL's planners.
* for every planner, from the returned path, by :func:`study.metrics.path_metrics`: ``length
  cells``, ``min clearance cells`` (OMPL's own ``solution clearance`` is a *mean over vertices*;
  both are kept), ``unsafe samples``, ``safety cost``, ``total turning rad``, ``max curvature``
  and the rest of :class:`study.metrics.PathMetrics`; ``path valid`` (the exact grid check of
  every state and segment); ``error`` (a crash's message).
* with ``simplify``: OMPL's ``simplifyMax`` (what its Benchmark does) on a copy of the path,
  recorded as ``simplified length cells``, ``simplified min clearance cells``, ``simplified
  path valid`` and ``simplification time`` — separate columns, because the simplifier turns a
  grid path into another path; the headline columns are always the planner's own path.

OMPL 2.0.1 rules followed here (OMPL-NOTES §1.3, §3): values written in the post-run event are
lost, so they are collected there and written back through ``getRecordedExperimentData()``
before the log is saved; the ``SimpleSetup`` outlives the Benchmark; the post-run callback is
replaced by a no-op before the objects die, so that no nanobind leak is reported at exit.
"""

from __future__ import annotations

import json
import logging
import math
import tempfile
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou

import maps
import planners
from maps.grid import GridMap
from planners import registry
from planners.ompl import GridPlanner, make_ompl_planner, make_setup
from planners.traversal import colliding_segments
from study.metrics import PathMetrics, path_metrics
from study.provenance import provenance
from study.units import Unit, derive_seed

logger = logging.getLogger(__name__)

# OMPL's status enum, value -> name, as its log and database number them.
STATUS_NAMES: dict[int, str] = {
    member.value: name.lower().replace("_", " ")
    for name, member in type(ob.PlannerStatus.EXACT_SOLUTION).__members__.items()
    if name != "TYPE_COUNT"
}

# The log's type for text values. OMPL's converter declares each column with the log's type
# word, and SQLite gives "STRING" numeric affinity: a unit key such as 58662635026559e4, a
# query named 0e0 or the movement model "8" would be stored as numbers. "TEXT" keeps them text.
TEXT = "TEXT"

GRID_COLUMNS = {
    "search time": "REAL",
    "smoothing time": "REAL",
    "expanded nodes": "INTEGER",
    "generated nodes": "INTEGER",
    "smoothing repairs": "INTEGER",
    "safety fallback": "BOOLEAN",
}
METRIC_TYPES = {"unsafe_samples": "INTEGER", "samples": "INTEGER", "turning_points": "INTEGER"}
METRIC_COLUMNS = {
    name.replace("_", " "): METRIC_TYPES.get(name, "REAL") for name in PathMetrics.__annotations__
}
PATH_COLUMNS = {"path valid": "BOOLEAN", "error": TEXT}
SIMPLIFIED_COLUMNS = {
    "simplified length cells": "REAL",
    "simplified min clearance cells": "REAL",
    "simplified path valid": "BOOLEAN",
    "simplification time": "REAL",
}

# Parquet names of OMPL's columns where the database's name hides a unit or collides with ours.
PARQUET_RENAMES = {
    "time": "ompl_time_s",
    "memory": "memory_mb",
    "solved": "ompl_solved",
    "status": "status_code",
    "search_time": "search_time_s",
    "smoothing_time": "smoothing_time_s",
    "simplification_time": "simplification_time_s",
}


@dataclass(frozen=True)
class UnitOutcome:
    """What running a unit produced: plain data, so that it can come back from any worker.

    Attributes
    ----------
    key : str
        The unit's key.
    log_text : str
        The OMPL log (custom columns included).
    rows : list of dict
        One row per run, typed (see :func:`rows_from_experiment`).
    paths : list of dict
        The first run's path of every planner configuration, for figures: ``unit_key``,
        ``map``, ``query_id``, ``planner_config``, ``planner``, ``status``, ``points_x`` and
        ``points_y`` (the OMPL path's states, cell units; empty without an exact solution), and
        for grid planners ``expanded_x``/``expanded_y`` (the cells taken off an open list).
    warm_up_s : float
        Compiling or loading the grid planners' kernels, before any timed run.
    wall_s : float
        The whole unit, map loading included.
    """

    key: str
    log_text: str
    rows: list[dict[str, Any]]
    paths: list[dict[str, Any]]
    warm_up_s: float
    wall_s: float


def load_unit_map(unit: Unit) -> GridMap:
    """The unit's map, resampled to its resolution if it has one."""
    return load_run_map(unit.map, dict(unit.map_options), unit.resolution_m)


def load_run_map(
    name: str, options: Mapping[str, Any], resolution_m: float | None = None
) -> GridMap:
    """A map as a unit planned on it: loaded with ``options``, resampled to ``resolution_m``
    (``None`` or NaN: as loaded) — the grid of a result row's ``map``, ``map_options`` and
    ``resolution_m`` columns."""
    grid = maps.load(name, **dict(options))
    if resolution_m is not None and not math.isnan(resolution_m):
        if not math.isclose(resolution_m, grid.resolution_m):
            grid = grid.at_resolution(resolution_m)
    return grid


def map_family(name: str) -> str:
    """The catalogue family of a map name, or ``"file"`` for a map given by path."""
    return maps.entry(name).family if name in maps.catalog_names() else "file"


def _planner_params(unit: Unit, planner: str, params: Mapping[str, Any]) -> dict[str, Any]:
    """The configuration's parameters, with the unit's movement model for grid planners."""
    params = dict(params)
    if planner in registry.PLANNERS and "movement" in registry.get(planner).param_names:
        given = params.setdefault("movement", unit.movement)
        if given != unit.movement:
            raise planners.PlannerConfigError(
                f"movement {given!r} differs from the unit's {unit.movement!r}: every planner "
                "of a benchmark searches the same graph"
            )
    return params


def _experiment_parameters(unit: Unit) -> dict[str, tuple[str, str]]:
    penalties = sorted(
        {
            str(registry.get(c.planner).resolve(c.param_dict)["penalty"])
            for c in unit.planners
            if c.planner in registry.PLANNERS and "penalty" in registry.get(c.planner).param_names
        }
    )
    return {
        # Planner Arena calls the Benchmark's own name "experiment".
        "study": (TEXT, unit.experiment),
        "unit_key": (TEXT, unit.key()),
        "map": (TEXT, unit.map),
        "query_id": (TEXT, unit.query_id),
        "start_x": ("INTEGER", str(unit.start[0])),
        "start_y": ("INTEGER", str(unit.start[1])),
        "goal_x": ("INTEGER", str(unit.goal[0])),
        "goal_y": ("INTEGER", str(unit.goal[1])),
        "movement": (TEXT, unit.movement),
        "safety_distance_cells": ("INTEGER", str(unit.safety_distance_cells)),
        "d": ("REAL", repr(unit.safety_factor)),
        "penalty": (TEXT, ",".join(penalties) or "none"),
        # The log's own seed line keeps the first seed a process set (OMPL-NOTES §3); the
        # converter drops spaces from these names, and "seed" is taken by that line's column.
        "rng_seed": ("INTEGER", str(unit.seed)),
    }


def _log_value(value: Any) -> str:
    """A run property's text: empty for missing values, never the log's separator."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, bool | np.bool_):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return str(value).replace(";", ",").replace("\n", " ")


class _RunCollector:
    """The pre- and post-run events: measures each run's path, remembers the values per
    planner, and keeps the first run's path (and a grid planner's expanded cells)."""

    def __init__(self, unit: Unit, grid: GridMap, ss: og.SimpleSetup) -> None:
        self._unit = unit
        self._grid = grid
        self._ss = ss
        self._occupancy = np.ascontiguousarray(grid.occupancy)
        self._corner_cutting = unit.movement == "8-corner-cutting"
        self._metrics = set(unit.metrics) or set(PathMetrics.__annotations__)
        self.values: dict[str, list[dict[str, str]]] = {}
        self.paths: list[dict[str, Any]] = []

    def before(self, planner: ob.Planner) -> None:
        # Each run's samplers are created in it, from OMPL's global generator: reseeding it
        # here makes a run depend on its own seed only, not on the planners run before it.
        run = len(self.values.get(planner.getName(), []))
        _seed(run_seed(self._unit.seed, planner.getName(), run))

    def __call__(self, planner: ob.Planner, run: Any) -> None:
        name = planner.getName()
        values: dict[str, Any] = {
            "run seed": run_seed(self._unit.seed, name, len(self.values.get(name, [])))
        }
        typed = {**GRID_COLUMNS, **METRIC_COLUMNS, **PATH_COLUMNS, "run seed": "INTEGER"}
        if self._unit.simplify:
            typed.update(SIMPLIFIED_COLUMNS)
        if isinstance(planner, GridPlanner):
            typed["graph states"] = "INTEGER"  # OMPL recorded 0: it cannot ask a Python planner
        try:
            if isinstance(planner, GridPlanner):
                values.update(self._grid_values(planner))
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

    @staticmethod
    def _grid_values(planner: GridPlanner) -> dict[str, Any]:
        out: dict[str, Any] = {"error": planner.error}
        result = planner.last_result
        if result is not None:
            out.update(
                {
                    "search time": result.time_s,
                    "smoothing time": result.smoothing_time_s,
                    "expanded nodes": result.expansions,
                    "generated nodes": result.generated,
                    "smoothing repairs": result.smoothing_repairs,
                    "safety fallback": result.safety_fallback,
                    "graph states": result.expansions,
                }
            )
        return out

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


def _write_back(benchmark: ot.Benchmark, values: dict[str, list[dict[str, str]]]) -> None:
    """Put the collected values into the Benchmark's record (OMPL-NOTES §1.3, item E)."""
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


def rows_from_experiment(benchmark: ot.Benchmark, unit: Unit) -> list[dict[str, Any]]:
    """One typed row per recorded run: the unit's identity, OMPL's and our columns, provenance.

    Column names are the database's (spaces → ``_``), renamed by :data:`PARQUET_RENAMES` where
    a unit belongs in the name; ``status`` is the status's name; ``solved`` means an exact
    solution whose path passed the exact grid check (``ompl_solved`` is OMPL's own flag, true
    for approximate solutions too).
    """
    exp = benchmark.getRecordedExperimentData()
    configs = {c.name: c for c in unit.planners}
    base = {
        "experiment": unit.experiment,
        "unit_key": unit.key(),
        "map": unit.map,
        "map_family": map_family(unit.map),
        # What rebuilds the unit's grid for figures (load_unit_map): loader options, resampling.
        "map_options": json.dumps(dict(unit.map_options), sort_keys=True),
        "resolution_m": float("nan") if unit.resolution_m is None else unit.resolution_m,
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
        for index, run in enumerate(planner.runs):
            row = dict(
                base,
                planner_config=name,
                planner=config.planner,
                params=json.dumps(config.param_dict, sort_keys=True),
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


def _paths_with_identity(
    paths: list[dict[str, Any]], unit: Unit, rows: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    """The first runs' paths with the unit's identity and each run's status."""
    first = {row["planner_config"]: row for row in rows if row["run"] == 0}
    return [
        {
            "unit_key": unit.key(),
            "map": unit.map,
            "query_id": unit.query_id,
            "planner": first[p["planner_config"]]["planner"],
            "status": first[p["planner_config"]]["status"],
            **p,
        }
        for p in paths
    ]


def _log_text(benchmark: ot.Benchmark) -> str:
    """The Benchmark's log, through a private temporary file (OMPL writes only to files)."""
    with tempfile.TemporaryDirectory(prefix="study-log-") as folder:
        path = Path(folder) / "unit.log"
        benchmark.saveResultsToFile(str(path))
        return path.read_text()


def run_seed(unit_seed: int, config: str, run: int) -> int:
    """The seed OMPL's generator gets before run ``run`` of configuration ``config``."""
    return derive_seed(unit_seed, config, run)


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
        The log's text and the typed rows (nothing is written: :mod:`study.storage` does).

    Notes
    -----
    Run it in a fresh process per unit (:mod:`study.engines` does) for the log's seed line
    to be right and for stochastic runs to be reproducible from the recorded seed.
    """
    t0 = time.perf_counter()
    _seed(unit.seed)
    grid = load_unit_map(unit)
    grid_planners = [c.planner for c in unit.planners if c.planner in registry.PLANNERS]
    warm_up_s = planners.warm_up(grid_planners) if grid_planners else 0.0
    ss = make_setup(grid, unit.start, unit.goal, movement=unit.movement)
    si = ss.getSpaceInformation()
    benchmark = ot.Benchmark(ss, unit.benchmark_name)  # ss must outlive it (OMPL-NOTES G)
    try:
        for name, (kind, value) in _experiment_parameters(unit).items():
            benchmark.addExperimentParameter(name, kind, value)
        for config in unit.planners:
            params = _planner_params(unit, config.planner, config.param_dict)
            # A planner's own generator is made with it: seeded per configuration, so that
            # it does not depend on which configurations were made before.
            _seed(derive_seed(unit.seed, config.name))
            benchmark.addPlanner(
                planner_factory(config.planner, si, grid, config_name=config.name, **params)
            )
        collector = _RunCollector(unit, grid, ss)
        benchmark.setPreRunEvent(collector.before)
        benchmark.setPostRunEvent(collector)
        request = ot.Request(
            maxTime=float(unit.time_limit_s),
            maxMem=float(unit.memory_limit_mb),
            runCount=int(unit.runs),
            timeBetweenUpdates=0.05,
            displayProgress=False,
            saveConsoleOutput=False,
            simplify=False,  # see the module docstring: simplified columns are our own
        )
        benchmark.benchmark(request)
        _write_back(benchmark, collector.values)
        log_text = _log_text(benchmark)
        rows = rows_from_experiment(benchmark, unit)
        paths = _paths_with_identity(collector.paths, unit, rows)
    finally:
        # Callbacks holding OMPL objects would be reported as leaks at exit (OMPL-NOTES §3).
        benchmark.setPreRunEvent(lambda planner: None)
        benchmark.setPostRunEvent(lambda planner, run: None)
    wall_s = time.perf_counter() - t0
    for row in rows:
        row.update(unit_warm_up_s=warm_up_s, unit_wall_s=wall_s)
    logger.info("%s: %d runs in %.2f s", unit.benchmark_name, len(rows), wall_s)
    return UnitOutcome(unit.key(), log_text, rows, paths, warm_up_s, wall_s)
