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
path is measured, untimed, on the unit's own map (:func:`study.run.measure.warm_runs`): nothing a
run does compiles or loads inside its clock.

Rules of the OMPL 2.0.1 binding followed here: values written in the post-run event are lost
(the event gets a copy of the run's record), so they are collected there and written back
through ``getRecordedExperimentData()`` before the log is saved; the ``SimpleSetup`` outlives
the Benchmark; the post-run callback is replaced by a no-op before the objects die, so that no
nanobind leak is reported at exit.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

from ompl import base as ob
from ompl import tools as ot

import planners
from planners.lookup import planner_spec, with_movement
from planners.ompl import GridPlanner, make_ompl_planner, make_setup
from planners.ompl.setup import stop_watch
from study.columns import TEXT
from study.run.convergence import (
    PROGRESS_PERIOD_S,
)
from study.run.log_rows import rows_from_experiment, saved_log
from study.run.log_text import benchmark_name, log_text
from study.run.measure import (
    RunCollector,
    add_convergence,
    paths_with_identity,
    seed_ompl,
    warm_runs,
    write_back,
)
from study.run.search_timing import time_searches
from study.units import (
    Unit,
    UnitOutcome,
    derive_seed,
    load_unit_map,
)

logger = logging.getLogger(__name__)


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
    Run it in a fresh process per unit (:mod:`study.run.backends` does) for the log's seed line
    to be right and for stochastic runs to be reproducible from the recorded seed.
    """
    t0 = time.perf_counter()
    seed_ompl(unit.seed)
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
            seed_ompl(derive_seed(unit.seed, config.name))
            made.append(
                planner_factory(config.planner, si, grid, display_name=config.name, **params)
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
        collector = RunCollector(unit, grid, ss, search_times)
        warm_up_s += warm_runs([p for p in made if isinstance(p, GridPlanner)], ss, collector, unit)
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
        add_convergence(benchmark, collector.values, collector.events, unit)
        write_back(benchmark, collector.values)
        log = saved_log(benchmark)
        rows = rows_from_experiment(benchmark, unit, grid)
        paths = paths_with_identity(collector.paths, unit, rows)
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
