"""The runs table's vocabulary: every column once, with its type, unit, label and direction.

Everything that writes, reads, compares or draws a column takes its facts from here: the OMPL
log's property names and types (:mod:`study.run.unit_benchmark`), the statistics' metrics
(:mod:`study.stats`), the report's words and which direction is better (:mod:`study.report`),
the figures' axis labels (:mod:`study.figures`) and the experiment files' ``metrics`` list.

>>> COLUMNS["search_time_s"].label, COLUMNS["search_time_s"].better
('search time (s)', 'lower')
>>> COLUMNS["min_clearance_cells"].higher_is_better
True
>>> LOG_TYPES["grid"]["expanded nodes"]
'INTEGER'
"""

from __future__ import annotations

from dataclasses import dataclass

# The OMPL log's type for text values. OMPL's converter declares each column with the log's
# type word, and SQLite gives "STRING" numeric affinity: a unit key such as 58662635026559e4, a
# query named 0e0 or the movement model "8" would be stored as numbers. "TEXT" keeps them text.
TEXT = "TEXT"
_LOG_TYPE = {"float": "REAL", "int": "INTEGER", "bool": "BOOLEAN", "str": TEXT}
# The planning times (ms) after which every run's best path length is recorded.
BUDGETS_MS: tuple[int, ...] = (10, 50, 100, 250)


@dataclass(frozen=True)
class Column:
    """One column of the runs table.

    Parameters
    ----------
    name : str
        The Parquet column's name.
    dtype : str
        ``"float"``, ``"int"``, ``"bool"`` or ``"str"``.
    group : str
        Who writes it: ``"unit"`` (the unit's description), ``"ompl"`` (OMPL's Benchmark),
        ``"grid"`` (a grid planner's own search), ``"progress"`` (how a run's solution came
        and improved), ``"work"`` (the checks a run asked of our Python checkers),
        ``"metric"`` (:mod:`study.metrics`, every planner alike), ``"check"`` (the exact path
        check), ``"simplified"`` (OMPL's simplifier, when an experiment asks), ``"body"`` (the
        robot's footprint and trip, when the experiment's robot has a footprint) or
        ``"derived"`` (computed when results are read).
    unit : str
        ``"s"``, ``"cells"``, ``"m"``, ``"m2"``, ``"m/s2"``, ``"rad"``, ``"1/cell"``, ``"1/m"``,
        ``"count"`` or empty.
    label : str
        The axis label, with the unit.
    description : str
        The report's words for it, where they say more than the label.
    better : str or None
        ``"lower"`` or ``"higher"`` for a metric, ``None`` for anything else.
    log_name : str or None
        Its property name in the OMPL log and database (``"search time"``; the database turns
        spaces into ``_``), for the columns that pass through the log.
    timing : bool
        Whether two runs of the same search give different values (a clock, the memory).
    """

    name: str
    dtype: str
    group: str
    unit: str = ""
    label: str = ""
    description: str = ""
    better: str | None = None
    log_name: str | None = None
    timing: bool = False

    @property
    def higher_is_better(self) -> bool:
        """Whether more of it is better (clearances)."""
        return self.better == "higher"

    @property
    def log_type(self) -> str:
        """Its type word in the OMPL log."""
        return _LOG_TYPE[self.dtype]

    @property
    def words(self) -> str:
        """The report's words for it: its description, or its label."""
        return self.description or self.label or self.name


def _metric(name, dtype, unit, label, better, description="", log=True) -> Column:
    log_name = name.replace("_", " ") if log else None
    return Column(
        name,
        dtype=dtype,
        group="metric",
        unit=unit,
        label=label,
        description=description,
        better=better,
        log_name=log_name,
    )


def length_at(ms: int) -> str:
    """The column of the best path's length after ``ms`` milliseconds of planning.

    >>> length_at(50)
    'length_at_50ms_cells'
    """
    return f"length_at_{ms}ms_cells"


_ALL = (
    # What the grid planners measure of their own search, outside OMPL's clock.
    Column(
        "search_time_s",
        dtype="float",
        group="grid",
        unit="s",
        label="search time (s)",
        description="search time (s, the search alone, timed apart from the runs)",
        better="lower",
        log_name="search time",
        timing=True,
    ),
    Column(
        "search_time_in_run_s",
        dtype="float",
        group="grid",
        unit="s",
        label="search time inside the Benchmark's run (s)",
        description="search time (s) inside the Benchmark's run, after the previous run's "
        "post-processing",
        log_name="search time in run",
        timing=True,
    ),
    Column(
        "warm_up_search_time_s",
        dtype="float",
        group="grid",
        unit="s",
        label="warm-up search time (s)",
        description="the configuration's untimed warm-up search of the query (s); the unit's "
        "first is the query's cold run",
        log_name="warm up search time",
        timing=True,
    ),
    Column(
        "floor_search_time_s",
        dtype="float",
        group="grid",
        unit="s",
        label="one-step search time (s)",
        description="search time (s) of a one-step query on the same map: the per-call floor",
        log_name="floor search time",
        timing=True,
    ),
    Column(
        "smoothing_time_s",
        dtype="float",
        group="grid",
        unit="s",
        label="smoothing time (s)",
        description="smoothing time (s: from the cell path to the run's path, the planner's "
        "smoother and OMPL's simplifier where one is configured)",
        better="lower",
        log_name="smoothing time",
        timing=True,
    ),
    Column(
        "overhead_time_s",
        dtype="float",
        group="grid",
        unit="s",
        label="time besides search and smoothing (s)",
        description="OMPL's time of the run less the search inside it and the smoothing (s): "
        "what else its clock holds for a grid planner — the adapter's set-up, result and OMPL "
        "path, and OMPL's own per-run cost (its termination condition's thread, which every "
        "planner of the Benchmark pays)",
        better="lower",
        log_name="overhead time",
        timing=True,
    ),
    Column(
        "expanded_nodes",
        dtype="int",
        group="grid",
        unit="count",
        label="searched nodes",
        better="lower",
        log_name="expanded nodes",
    ),
    Column(
        "generated_nodes",
        dtype="int",
        group="grid",
        unit="count",
        label="generated nodes",
        better="lower",
        log_name="generated nodes",
    ),
    Column(
        "smoothing_repairs",
        dtype="int",
        group="grid",
        unit="count",
        label="smoothing repairs",
        log_name="smoothing repairs",
    ),
    Column("safety_fallback", dtype="bool", group="grid", log_name="safety fallback"),
    # Every planner's path, measured alike (study.metrics.PathMetrics).
    _metric(
        "length_cells", dtype="float", unit="cells", label="path length (cells)", better="lower"
    ),
    _metric("length_m", dtype="float", unit="m", label="path length (m)", better="lower"),
    _metric(
        "min_clearance_cells",
        dtype="float",
        unit="cells",
        label="minimum clearance (cells)",
        better="higher",
    ),
    _metric(
        "mean_clearance_cells",
        dtype="float",
        unit="cells",
        label="mean clearance (cells)",
        better="higher",
    ),
    _metric(
        "min_clearance_m", dtype="float", unit="m", label="minimum clearance (m)", better="higher"
    ),
    _metric(
        "mean_clearance_m", dtype="float", unit="m", label="mean clearance (m)", better="higher"
    ),
    _metric(
        "unsafe_samples",
        dtype="int",
        unit="count",
        label="unsafe samples (count)",
        better="lower",
        description="path samples (0.1 cell apart) inside the safety distance",
    ),
    _metric("samples", dtype="int", unit="count", label="path samples (count)", better=None),
    _metric(
        "turning_points", dtype="int", unit="count", label="turning points (count)", better=None
    ),
    _metric(
        "total_turning_rad", dtype="float", unit="rad", label="total turning (rad)", better="lower"
    ),
    _metric(
        "max_curvature",
        dtype="float",
        unit="1/cell",
        label="maximum curvature (1/cell)",
        better="lower",
        description="maximum curvature (1/cell: an arc of radius R reads 1/R, a corner turning by "
        "more than 30° over 5, more than any arc of radius 0.25 cell or more)",
    ),
    _metric(
        "safety_cost",
        dtype="float",
        unit="",
        label="safety cost (Σ m·d)",
        better="lower",
        description="safety cost (the paper's m·d summed over entered cells)",
    ),
    _metric(
        "unsafe_cells",
        dtype="int",
        unit="count",
        label="unsafe path cells (count)",
        better="lower",
        description="path cells with m > 0 (start and goal left out), as the safety figures mark",
    ),
    Column(
        "unsafe_fraction",
        dtype="float",
        group="derived",
        unit="",
        label="share of the path inside the safety distance",
        better="lower",
    ),
    # How a run's solution came and improved: study.run.measure and study.run.convergence.
    Column(
        "anytime",
        dtype="bool",
        group="progress",
        description="improves its path until the time limit, so its time is the budget",
        log_name="anytime",
    ),
    Column(
        "first_solution_time_s",
        dtype="float",
        group="progress",
        unit="s",
        label="time to first solution (s)",
        description="time to the first solution (s): for RRT*, Informed RRT* and BIT*, the "
        "first time the planner's best cost was finite, as our checkers saw it polling the "
        "planner at most every 0.1 ms while it planned (counted from just before OMPL's clock "
        "of the run starts); for PRM and PRM*, which do not tell their best cost to Python, "
        "the first of OMPL's progress samples (every 5 ms) with a path; for an anytime run "
        "that returned before either showed its path, its OMPL time; for every other "
        "planner, which stops at its first solution, its OMPL time",
        better="lower",
        log_name="first solution time",
        timing=True,
    ),
    *(
        Column(
            length_at(ms),
            dtype="float",
            group="progress",
            unit="cells",
            label=f"path length after {ms} ms (cells)",
            description=f"the best path's length after {ms} ms of planning (cells; of an "
            "anytime planner, the best cost at its last change or progress sample no later, "
            "read as for the time to first solution)",
            better="lower",
            log_name=f"length at {ms}ms cells",
            timing=True,
        )
        for ms in BUDGETS_MS
    ),
    # The work a run asked of our Python checkers until the planner returned
    # (planners.ompl.setup.run_check_counts: the Benchmark's own checks of the solution path
    # left out): units that do not depend on the language, and the time they cost in ours.
    Column(
        "state_checks",
        dtype="int",
        group="work",
        unit="count",
        label="state checks (count)",
        log_name="state checks",
    ),
    Column(
        "motion_checks",
        dtype="int",
        group="work",
        unit="count",
        label="motion checks (count)",
        log_name="motion checks",
    ),
    Column(
        "cells_examined",
        dtype="int",
        group="work",
        unit="count",
        label="cells examined by motion checks (count)",
        log_name="cells examined",
    ),
    Column(
        "checker_time_s",
        dtype="float",
        group="work",
        unit="s",
        label="time inside our Python checkers (s)",
        description="time inside our Python checkers (s): the sum of the planner's own "
        "checks' times, each timed inside the checker, from the run's start until the "
        "Benchmark's first look at the returned path (its clearance, before it checks the "
        "path); never negative, and without the C++ → Python crossing of each call",
        log_name="checker time",
        timing=True,
    ),
    Column(
        "checker_share",
        dtype="float",
        group="work",
        label="share of the run inside our Python checkers",
        description="share of the run's OMPL time spent inside our Python checkers",
        log_name="checker share",
        timing=True,
    ),
    # OMPL writes 0 here with a Python motion validator (it counts only its own): ours, or empty.
    Column(
        "valid_segment_fraction",
        dtype="float",
        group="work",
        label="valid motions / motion checks",
        log_name="valid segment fraction",
    ),
    # The exact grid check of the path, and what went wrong in a run.
    Column("path_valid", dtype="bool", group="check", log_name="path valid"),
    Column("error", dtype="str", group="check", log_name="error"),
    Column("run_seed", dtype="int", group="check", log_name="run seed"),
    # OMPL's simplifier, on a copy, when an experiment sets simplify.
    Column(
        "simplified_length_cells",
        dtype="float",
        group="simplified",
        unit="cells",
        label="simplified length (cells)",
        log_name="simplified length cells",
    ),
    Column(
        "simplified_min_clearance_cells",
        dtype="float",
        group="simplified",
        unit="cells",
        label="simplified minimum clearance (cells)",
        log_name="simplified min clearance cells",
    ),
    Column(
        "simplified_path_valid", dtype="bool", group="simplified", log_name="simplified path valid"
    ),
    Column(
        "simplification_time_s",
        dtype="float",
        group="simplified",
        unit="s",
        label="simplification time (s)",
        log_name="simplification time",
        timing=True,
    ),
    # The robot's body along the path and the trip it makes (the experiment's robot has a
    # footprint: study.robot.sweep and study.robot.trip), every planner alike.
    Column(
        "footprint_feasible",
        dtype="bool",
        group="body",
        description="the robot's footprint, swept along the path, enters no blocked cell",
        log_name="footprint feasible",
    ),
    Column(
        "body_clearance_m",
        dtype="float",
        group="body",
        unit="m",
        label="body clearance (m)",
        description="least distance between the swept footprint and a blocked cell (m)",
        better="higher",
        log_name="body clearance m",
    ),
    Column(
        "worst_overlap_m2",
        dtype="float",
        group="body",
        unit="m2",
        label="worst overlap (m²)",
        description="the largest blocked area the footprint sweeps in one motion (m²)",
        better="lower",
        log_name="worst overlap m2",
    ),
    Column(
        "turns_in_place",
        dtype="int",
        group="body",
        unit="count",
        label="turns in place",
        description="corners where the robot turns on the spot",
        better="lower",
        log_name="turns in place",
    ),
    Column(
        "turn_in_place_rad",
        dtype="float",
        group="body",
        unit="rad",
        label="turning in place (rad)",
        description="the total angle turned on the spot (rad)",
        better="lower",
        log_name="turn in place rad",
    ),
    Column(
        "travel_time_s",
        dtype="float",
        group="body",
        unit="s",
        label="travel time (s)",
        description="the trip's time from rest to rest under the robot's limits (s)",
        better="lower",
        log_name="travel time s",
    ),
    Column(
        "peak_lateral_acceleration_mps2",
        dtype="float",
        group="body",
        unit="m/s2",
        label="peak lateral acceleration (m/s²)",
        description="the largest sideways acceleration of the trip (m/s²)",
        better="lower",
        log_name="peak lateral acceleration mps2",
    ),
    Column(
        "stops",
        dtype="int",
        group="body",
        unit="count",
        label="stops",
        description="times the robot comes to rest between start and goal",
        better="lower",
        log_name="stops",
    ),
    Column(
        "turning_time_s",
        dtype="float",
        group="body",
        unit="s",
        label="turning time (s)",
        description="the trip's time spent turning in place (s)",
        better="lower",
        log_name="turning time s",
    ),
    # OMPL's own columns whose database names hide a unit or collide with ours.
    Column(
        "ompl_time_s",
        dtype="float",
        group="ompl",
        unit="s",
        label="planning time with OMPL (s)",
        description="OMPL time (s, with the framework's overhead)",
        better="lower",
        log_name="time",
        timing=True,
    ),
    Column(
        "memory_mb",
        dtype="float",
        group="ompl",
        unit="MB",
        label="memory (MB)",
        log_name="memory",
        timing=True,
    ),
    Column("ompl_solved", dtype="bool", group="ompl", log_name="solved"),
    Column("status_code", dtype="int", group="ompl", log_name="status"),
    # How a grid configuration's cell path became its path, and what decided the cell path.
    Column(
        "smoothing",
        dtype="str",
        group="unit",
        description="how the cell path became the run's path: none, the smoother, OMPL's "
        "simplifier after it",
    ),
    Column(
        "search_config",
        dtype="str",
        group="unit",
        description="the planner and its resolved search parameters (JSON): configurations "
        "with equal ones have the same cell paths",
    ),
    # The grid and the robot the runs planned for (the experiment's settings).
    Column(
        "cell_size_m",
        dtype="float",
        group="unit",
        unit="m",
        label="cell size (m)",
        description="metres per cell of the grid the runs planned on",
    ),
    Column("robot", dtype="str", group="unit", description="the robot the experiment plans for"),
    Column(
        "robot_radius_m",
        dtype="float",
        group="unit",
        unit="m",
        label="robot radius (m)",
        description="the robot's inscribed radius (m)",
    ),
    Column(
        "inflation_radius_m",
        dtype="float",
        group="unit",
        unit="m",
        label="inflation radius (m)",
        description="how far Nav2's inflation cost reaches from obstacles (m)",
    ),
    Column(
        "cost_scaling_factor",
        dtype="float",
        group="unit",
        unit="1/m",
        label="cost scaling factor (1/m)",
        description="the decay of Nav2's inflation cost per metre",
    ),
    # When and how long, per unit and run.
    Column("started_at", dtype="str", group="unit", timing=True),
    Column("unit_warm_up_s", dtype="float", group="unit", unit="s", timing=True),
    Column("unit_wall_s", dtype="float", group="unit", unit="s", timing=True),
)

COLUMNS: dict[str, Column] = {c.name: c for c in _ALL}

# The path metrics, in the order study.metrics.PathMetrics declares them.
METRICS: tuple[str, ...] = tuple(c.name for c in _ALL if c.group == "metric")
# Two runs of the same search differ in these, and in nothing else.
TIMING: frozenset[str] = frozenset(c.name for c in _ALL if c.timing)
HIGHER_IS_BETTER: frozenset[str] = frozenset(c.name for c in _ALL if c.higher_is_better)
# What the statistics summarise by default, and what each report shows.
DEFAULT_METRICS: tuple[str, ...] = (
    "search_time_s",
    "ompl_time_s",
    "expanded_nodes",
    "length_cells",
    "min_clearance_cells",
)
REPORT_METRICS: tuple[str, ...] = (
    "search_time_s",
    "ompl_time_s",
    "expanded_nodes",
    "length_cells",
    "min_clearance_cells",
    "unsafe_fraction",
    "unsafe_samples",
    "safety_cost",
    "total_turning_rad",
    "max_curvature",
)
# Log property name -> type, per group of the columns our runs write into OMPL's log.
LOG_TYPES: dict[str, dict[str, str]] = {
    group: {c.log_name: c.log_type for c in _ALL if c.group == group and c.log_name}
    for group in ("grid", "metric", "check", "simplified", "progress", "work", "body")
}
# Database name (the log's, spaces as _) -> Parquet name, where they differ.
PARQUET_RENAMES: dict[str, str] = {
    c.log_name.replace(" ", "_"): c.name
    for c in _ALL
    if c.log_name and c.log_name.replace(" ", "_") != c.name
}


def label(name: str) -> str:
    """A column's axis label (its name, for a column without one, such as a planner's own
    OMPL property).

    >>> label("length_m"), label("iterations")
    ('path length (m)', 'iterations')
    """
    column = COLUMNS.get(name)
    return column.label if column is not None and column.label else name


def words(name: str) -> str:
    """A column's words in the report.

    >>> words("ompl_time_s")
    "OMPL time (s, with the framework's overhead)"
    """
    column = COLUMNS.get(name)
    return column.words if column is not None else name
