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

Planners over the robot's pose (``ompl-rrtstar-se2``, ``ompl-bitstar-se2``, …; they need a robot
with a footprint) plan in SE(2) (:mod:`study.robot.se2`), another state space: they run in a
Benchmark of their own with the same request and events, and their recorded runs join the first
Benchmark's record before its log is written, so that they sit in the same log and rows. Their
work columns count their footprint checks; ``cells examined`` stays 0.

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
from ompl import geometric as og
from ompl import tools as ot

import planners
from planners.errors import PlannerConfigError
from planners.lookup import planner_spec, with_movement
from planners.ompl import GridPlanner, make_ompl_planner, make_setup
from planners.ompl.setup import stop_watch
from study.columns import TEXT
from study.robot.se2 import DEFAULT_TURNING_RADIUS_M, make_body_setup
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
    PlannerConfig,
    Unit,
    UnitOutcome,
    derive_seed,
    load_unit_map,
)

logger = logging.getLogger(__name__)

# The parameters of a planner over the robot's pose that make its problem: a car's turning
# radius (its space's curves) and a differential drive's turn weight (its objective).
TURNING = "min_turning_radius_m"
TURN_WEIGHT = "turn_weight_m"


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


def _pose_groups(unit: Unit) -> list[tuple[tuple[float, float] | None, list[PlannerConfig]]]:
    """The unit's configurations by the OMPL problem they plan in: ``None`` for the grid's
    (every grid planner and the R² baselines), else a planner over the robot's pose, by what
    its problem is made with: the turning radius (not used by a differential drive) and the
    objective's turn weight (not used by a car), ``(radius, weight)``.

    Raises
    ------
    PlannerConfigError
        For a planner over the robot's pose when the robot has no footprint.
    """
    body = unit.robot_body()
    groups: dict[tuple[float, float] | None, list[PlannerConfig]] = {}
    for config in unit.planners:
        spec = planner_spec(config.planner)
        key = None
        if getattr(spec, "needs_footprint", False):
            if body is None:
                raise PlannerConfigError(
                    f"planner configuration {config.name!r} ({config.planner}) plans the "
                    "robot's body: the experiment's robot needs a footprint_m"
                )
            values = spec.resolve(config.param_dict)
            if body.turns_in_place:
                key = (DEFAULT_TURNING_RADIUS_M, values.get(TURN_WEIGHT, 0.0))
            else:
                key = (values[TURNING], 0.0)
        groups.setdefault(key, []).append(config)
    # the grid's problem first: its Benchmark is the one the others' runs are merged into
    return sorted(groups.items(), key=lambda item: item[0] is not None)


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

    The planners over the robot's pose (``ompl-rrtstar-se2`` …) plan in another state space,
    so they run in a Benchmark of their own over :func:`study.robot.se2.make_body_setup`'s
    problem, with the same request and events; their recorded runs are then added to the
    first Benchmark's record, in the unit's order of configurations, and the log and the rows
    are written from that one record. Its header (setup, total time) is the first problem's.
    """
    t0 = time.perf_counter()
    seed_ompl(unit.seed)
    groups = _pose_groups(unit)
    grid = load_unit_map(unit)
    grid_planners = [c.planner for c in unit.planners if planner_spec(c.planner).grid]
    warm_up_s = planners.warm_up(grid_planners) if grid_planners else 0.0
    benchmarks: list[tuple[ot.Benchmark, og.SimpleSetup, RunCollector]] = []
    try:
        for problem, configs in groups:
            checker = None
            if problem is None:
                ss = make_setup(grid, unit.start, unit.goal, movement=unit.movement)
            else:
                ss, checker = make_body_setup(
                    grid,
                    unit.robot_body(),
                    unit.start,
                    unit.goal,
                    turning_radius_m=problem[0],
                    turn_weight_m=problem[1],
                )
            # The Benchmark holds only a C++ reference to ss: without ss alive, benchmark()
            # segfaults.
            benchmark = ot.Benchmark(ss, benchmark_name(unit))
            collector, warm_s = _prepared(
                benchmark, ss, checker, configs, unit, grid, planner_factory
            )
            benchmarks.append((benchmark, ss, collector))
            warm_up_s += warm_s
        request = ot.Request(
            maxTime=float(unit.time_limit_s),
            maxMem=float(unit.memory_limit_mb),
            runCount=int(unit.runs),
            timeBetweenUpdates=PROGRESS_PERIOD_S,
            displayProgress=False,
            saveConsoleOutput=False,
            simplify=False,  # see the module docstring: simplified columns are our own
        )
        for benchmark, _, collector in benchmarks:
            benchmark.benchmark(request)
            add_convergence(benchmark, collector.values, collector.events, unit)
            write_back(benchmark, collector.values)
        main = benchmarks[0][0]
        _merge_records(main, [b for b, _, _ in benchmarks[1:]], unit)
        log = saved_log(main)
        rows = rows_from_experiment(main, unit, grid)
        paths = paths_with_identity([p for _, _, c in benchmarks for p in c.paths], unit, rows)
    finally:
        for benchmark, ss, _ in benchmarks:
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


def _prepared(
    benchmark: ot.Benchmark,
    ss: og.SimpleSetup,
    checker,
    configs: list[PlannerConfig],
    unit: Unit,
    grid,
    planner_factory: Callable[..., ob.Planner],
) -> tuple[RunCollector, float]:
    """Give ``benchmark`` the unit's parameters and ``configs``' planners, time the grid
    planners' searches, warm their runs up, and set its events; its collector, and the
    warm-up's seconds."""
    si = ss.getSpaceInformation()
    for name, (kind, value) in _experiment_parameters(unit).items():
        benchmark.addExperimentParameter(name, kind, value)
    made = []
    for config in configs:
        params = with_movement(config.planner, config.param_dict, unit.movement)
        # A planner's own generator is made with it: seeded per configuration, so that
        # it does not depend on which configurations were made before.
        seed_ompl(derive_seed(unit.seed, config.name))
        made.append(planner_factory(config.planner, si, grid, display_name=config.name, **params))
        benchmark.addPlanner(made[-1])
    grid_made = [p for p in made if isinstance(p, GridPlanner)]
    search_times = time_searches(
        {p.getName(): (p.planner, p.params) for p in grid_made},
        grid,
        unit.start,
        unit.goal,
        runs=unit.runs,
        time_limit_s=unit.time_limit_s,
        seed=derive_seed(unit.seed, "search timing"),
    )
    collector = RunCollector(unit, grid, ss, search_times, checker)
    # warm_runs measures a path of the grid's problem; a pose problem's checker warms itself
    warm_s = warm_runs(grid_made, ss, collector, unit) if checker is None else 0.0
    benchmark.setPreRunEvent(collector.before)
    benchmark.setPostRunEvent(collector)
    return collector, warm_s


def _merge_records(main: ot.Benchmark, others: list[ot.Benchmark], unit: Unit) -> None:
    """Add the other Benchmarks' recorded planners to ``main``'s record, in the unit's order of
    configurations."""
    if not others:
        return
    order = {c.name: i for i, c in enumerate(unit.planners)}
    exp = main.getRecordedExperimentData()
    recorded = exp.planners
    for other in others:
        theirs = other.getRecordedExperimentData()
        recorded += theirs.planners
        exp.totalDuration += theirs.totalDuration
        del theirs
    recorded.sort(key=lambda p: order[p.name.removeprefix("geometric_")])
    exp.planners = recorded
    del exp, recorded
