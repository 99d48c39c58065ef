"""Units of work: one (map, query) with every planner configuration of an experiment.

A :class:`Unit` is a plain, picklable description — no OMPL object, no array — so that it can
be sent to a worker process or a Dask worker, which builds everything from it. Its
:meth:`Unit.key` is a stable hash of that description: the same unit has the same key in every
process and on every machine, which is what makes resuming a study exact.

>>> unit = Unit(
...     experiment="demo",
...     map="paper-10x10",
...     query_id="paper",
...     start=(0, 9),
...     goal=(9, 0),
...     planners=(PlannerConfig("astar", "astar"),),
...     seed=1,
... )
>>> len(unit.key()), unit.key() == Unit(**unit.describe_kwargs()).key()
(16, True)
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import pandas as pd

import maps
from maps.grid import GridMap

Cell = tuple[int, int]

# Metric safety settings a unit records and its path metrics use (planner parameters of the
# same names, where a planner has them, are set from these unless a configuration overrides).
DEFAULT_SAFETY_DISTANCE_CELLS = 1
DEFAULT_SAFETY_FACTOR = 5.0


def _frozen_params(params: Any) -> tuple[tuple[str, Any], ...]:
    items = params.items() if hasattr(params, "items") else params
    return tuple(sorted((str(k), v) for k, v in items))


@dataclass(frozen=True)
class PlannerConfig:
    """A named planner configuration: a registry name and its parameters.

    Parameters
    ----------
    name : str
        The configuration's name; OMPL records runs under it, so it is unique in a unit.
    planner : str
        A grid planner (``planners.PLANNERS``) or an OMPL baseline (``ompl-rrtstar`` …).
    params : mapping or tuple of (key, value)
        The planner's parameters; stored sorted, so that equal configurations hash alike.
    """

    name: str
    planner: str
    params: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen_params(self.params))

    @property
    def param_dict(self) -> dict[str, Any]:
        """The parameters as a dictionary."""
        return dict(self.params)


@dataclass(frozen=True)
class Unit:
    """One Benchmark: a query on a map, run by every planner configuration.

    Parameters
    ----------
    experiment : str
        The experiment's name (the OMPL experiment is named ``<experiment>/<map>/<query_id>``).
    map : str
        The map's name in the results: a catalogue name, or for a map file the path as the
        experiment writes it, followed by its loader options if it has any
        (``"hotel.building.yaml [level=L2]"``), so that each map of an experiment has a name
        of its own.
    query_id : str
        The query's name within the map (unique per map in an experiment).
    start, goal : tuple of int
        Cells ``(x, y)``.
    planners : tuple of PlannerConfig
        Every configuration to run, in order.
    seed : int
        OMPL's random seed, set first in the worker process.
    map_options : mapping or tuple of (key, value)
        Options for :func:`maps.load` (such as an Open-RMF level).
    resolution_m : float or None
        If given, the map is resampled to this resolution (``GridMap.at_resolution``).
    runs : int
        Runs per planner (OMPL's ``runCount``); deterministic planners' repeats are timing
        samples of one query.
    time_limit_s, memory_limit_mb : float
        OMPL's limits per run.
    movement : str
        The movement model, shared by every grid planner and the exact motion validator.
    safety_distance_cells : int
        The safety distance of the path metrics (unsafe samples, safety cost).
    safety_factor : float
        The paper's ``d`` for the safety cost metric.
    simplify : bool
        Whether OMPL also simplifies each solution (its ``simplified *`` columns); off by
        default, because the simplifier turns a grid path into a different path.
    robot : str
        The robot the experiment plans for (its name), empty if none.
    robot_radius_m, inflation_radius_m, cost_scaling_factor : float or None
        That robot's inscribed radius and Nav2's inflation around it (the experiment's
        ``robot``); ``None`` without one.
    robot_footprint_m : tuple of (float, float)
        The robot's footprint polygon in metres, empty for a disc robot (no body to sweep).
    robot_drive : str
        Its drive (:data:`study.robot.body.DRIVES`), with a footprint.
    robot_limits : tuple of float
        Its motion limits in the order of :data:`study.robot.body.LIMIT_NAMES`, empty without
        them (no trip to time).
    reference_length : float or None
        A known optimal length in cells (a Moving AI ``.scen`` query's), recorded with the runs.
    metrics : tuple of str
        The path metrics to record (:class:`study.metrics.PathMetrics` field names); empty
        records them all.
    map_source : str
        What :func:`maps.load` takes where :attr:`map` is not it (a map file's absolute path,
        or the catalogue name of a map with options); empty otherwise.
    """

    experiment: str
    map: str
    query_id: str
    start: Cell
    goal: Cell
    planners: tuple[PlannerConfig, ...]
    seed: int
    map_options: tuple[tuple[str, Any], ...] = ()
    resolution_m: float | None = None
    runs: int = 1
    time_limit_s: float = 10.0
    memory_limit_mb: float = 4096.0
    movement: str = "8"
    safety_distance_cells: int = DEFAULT_SAFETY_DISTANCE_CELLS
    safety_factor: float = DEFAULT_SAFETY_FACTOR
    simplify: bool = False
    robot: str = ""
    robot_radius_m: float | None = None
    inflation_radius_m: float | None = None
    cost_scaling_factor: float | None = None
    robot_footprint_m: tuple[tuple[float, float], ...] = ()
    robot_drive: str = ""
    robot_limits: tuple[float, ...] = ()
    reference_length: float | None = None
    metrics: tuple[str, ...] = ()
    map_source: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", tuple(int(v) for v in self.start))
        object.__setattr__(self, "goal", tuple(int(v) for v in self.goal))
        object.__setattr__(self, "planners", tuple(self.planners))
        object.__setattr__(self, "metrics", tuple(self.metrics))
        object.__setattr__(self, "map_options", _frozen_params(self.map_options))
        footprint = tuple((float(x), float(y)) for x, y in self.robot_footprint_m)
        object.__setattr__(self, "robot_footprint_m", footprint)
        object.__setattr__(self, "robot_limits", tuple(float(v) for v in self.robot_limits))

    def robot_body(self):
        """The robot's body for the footprint's sweep and the trip (a
        :class:`study.robot.body.Body`), or ``None`` for a disc robot."""
        if not self.robot_footprint_m:
            return None
        from study.robot.body import LIMIT_NAMES, Body, Footprint, Limits

        limits = None
        if self.robot_limits:
            limits = Limits(**dict(zip(LIMIT_NAMES, self.robot_limits, strict=True)))
        return Body(Footprint(self.robot_footprint_m), self.robot_drive, limits, self.robot)

    @property
    def benchmark_name(self) -> str:
        """The OMPL experiment name: ``<experiment>/<map>/<query_id>``."""
        return f"{self.experiment}/{self.map}/{self.query_id}"

    @property
    def map_file(self) -> str:
        """What :func:`maps.load` takes for this unit's map: :attr:`map_source` or
        :attr:`map`."""
        return self.map_source or self.map

    def describe(self) -> dict[str, Any]:
        """The unit as plain JSON-ready data (the input of :meth:`key`)."""
        data = asdict(self)
        if not self.map_source:
            # A catalogue map's unit keeps the key it had before the field existed.
            del data["map_source"]
        data["planners"] = [
            {"name": p.name, "planner": p.planner, "params": dict(p.params)} for p in self.planners
        ]
        data["map_options"] = dict(self.map_options)
        return data

    def describe_kwargs(self) -> dict[str, Any]:
        """Keyword arguments that rebuild an equal unit (``Unit(**u.describe_kwargs())``)."""
        data = self.describe()
        data["planners"] = tuple(
            PlannerConfig(p["name"], p["planner"], p["params"]) for p in data["planners"]
        )
        return data

    def key(self) -> str:
        """A stable 16-hex-digit hash of the description."""
        text = json.dumps(self.describe(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def derive_seed(base_seed: int, *parts: Any) -> int:
    """A seed in ``[1, 2**31)`` for one unit, from the experiment's seed and the unit's identity.

    Stable across processes and machines (unlike ``hash()``), and never 0, which OMPL would
    replace by a time-based seed.

    >>> derive_seed(7, "paper-10x10", "paper") == derive_seed(7, "paper-10x10", "paper")
    True
    """
    text = json.dumps([int(base_seed), *map(str, parts)])
    value = int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big")
    return 1 + value % (2**31 - 1)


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
        One row per run, typed (see :func:`study.run.log_rows.rows_from_experiment`).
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
    """The unit's map, resampled to its resolution if it has one.

    >>> unit = Unit("demo", "paper-10x10", "q", (0, 9), (9, 0), (), seed=1, resolution_m=0.25)
    >>> load_unit_map(unit).shape  # the 0.5 m map at 0.25 m
    (20, 20)
    """
    return load_run_map(unit.map_file, dict(unit.map_options), unit.resolution_m)


def load_run_map(
    name: str, options: Mapping[str, Any], resolution_m: float | None = None
) -> GridMap:
    """A map as a unit planned on it: loaded with ``options``, resampled to ``resolution_m``
    (``None`` or NaN: as loaded) — the grid of a result row's ``map``, ``map_options`` and
    ``resolution_m`` columns.

    >>> load_run_map("paper-10x10", {}, float("nan")).shape
    (10, 10)
    """
    grid = maps.load(name, **dict(options))
    if resolution_m is not None and not math.isnan(resolution_m):
        if not math.isclose(resolution_m, grid.resolution_m):
            grid = grid.at_resolution(resolution_m)
    return grid


def map_family(name: str) -> str:
    """The catalogue family of a map name, or ``"file"`` for a map given by path.

    >>> map_family("arena"), map_family("paper-10x10"), map_family("some/hotel.yaml")
    ('movingai', 'paper', 'file')
    """
    return maps.entry(name).family if name in maps.catalog_names() else "file"


def run_seed(unit_seed: int, config: str, run: int) -> int:
    """The seed OMPL's generator gets before run ``run`` of configuration ``config``.

    >>> run_seed(7, "rrt", 0) == run_seed(7, "rrt", 0) != run_seed(7, "rrt", 1)
    True
    """
    return derive_seed(unit_seed, config, run)


def row_map(runs: pd.DataFrame, map_name: str) -> GridMap:
    """The grid a map's runs were planned on: its loader options and resampling from the first
    of ``runs``' rows for that map (the columns ``map_source``, ``map_options`` and
    ``resolution_m``; a folder written without ``map_source`` loads ``map`` itself).

    >>> rows = pd.DataFrame({"map": ["paper-20x20"], "map_options": ["{}"], "resolution_m": [1.0]})
    >>> row_map(rows, "paper-20x20").shape  # the 0.5 m map planned at 1 m
    (10, 10)
    """
    row = runs[runs["map"] == map_name].iloc[0]
    source = row.get("map_source") or map_name
    return load_run_map(source, json.loads(row["map_options"]), float(row["resolution_m"]))
