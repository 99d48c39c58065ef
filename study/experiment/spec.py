"""What a parsed experiment is: its settings, maps, queries and planner configurations, as data."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import maps
from maps.grid import GridMap
from planners.costs.inflation import NAV2_COST_SCALING_FACTOR, NAV2_INFLATION_RADIUS_M
from planners.costs.security import safety_distance_cells
from planners.grid.movement import DEFAULT_MOVEMENT
from study.columns import METRICS
from study.experiment.expand import expand
from study.robot.body import Body, Footprint, Limits
from study.units import (
    DEFAULT_SAFETY_DISTANCE_CELLS,
    DEFAULT_SAFETY_FACTOR,
    PlannerConfig,
    Unit,
)

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "seed",
    "movement",
    "runs",
    "time_limit_s",
    "memory_limit_mb",
    "simplify",
    "resolution_m",
    "safety",
    "robot",
    "maps",
    "queries",
    "planners",
    "metrics",
    "episodes",
)


SAFETY_KEYS = ("distance_cells", "distance_m", "d", "penalty")


ROBOT_KEYS = (
    "name",
    "radius_m",
    "inflation_radius_m",
    "cost_scaling_factor",
    "footprint_m",
    "drive",
    "limits",
    "min_turning_radius_m",
)


PENALTIES = ("paper", "cost")


QUERY_KINDS = ("map", "scen", "pairs", "random")


MIN_DISTANCE_KEYS = ("min_distance_cells", "min_distance_m", "min_distance_fraction")


METRIC_NAMES = METRICS


EPISODES_KEYS = (
    "step_m",
    "max_ticks",
    "oscillation_window",
    "replan",
    "hysteresis",
    "list",
    "random",
)

# When a configuration replans: every tick, as a navigation stack's periodic replanning does
# (so a planner whose path moves on a map that did not change shows it), or only on the ticks
# whose events changed the map.
REPLAN_WHEN = ("every-tick", "on-change")


EPISODE_KEYS = ("id", "map", "start", "goal", "step_m", "max_ticks", "events")


EVENT_KEYS = (
    "id",
    "rect_cells",
    "rect_m",
    "door",
    "cart_m",
    "ahead_m",
    "at_tick",
    "within_m",
    "for_ticks",
)


EVENT_KINDS = ("rect_cells", "rect_m", "door", "cart_m")


RANDOM_EPISODE_KEYS = (
    "maps",
    "seed",
    "blocks",
    "size_m",
    "ahead_m",
    "every_ticks",
    "for_ticks",
    "step_m",
    "max_ticks",
)


NAME_PATTERN = "[A-Za-z0-9._-]+"


CONFIG_NAME_PATTERN = "[A-Za-z0-9._+-]+"


_NAME_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")


_UNIT_DEFAULTS = {f.name: f.default for f in fields(Unit)}


@dataclass(frozen=True)
class SafetySettings:
    """The experiment's safety distance and penalty (metrics and planner defaults).

    Exactly one of ``distance_cells`` and ``distance_m`` is set.
    """

    distance_cells: int | None = DEFAULT_SAFETY_DISTANCE_CELLS
    distance_m: float | None = None
    d: float = DEFAULT_SAFETY_FACTOR
    penalty: str = "paper"

    def cells(self, grid: GridMap) -> int:
        """The safety distance in whole cells on ``grid`` (metres rounded up)."""
        if self.distance_m is not None:
            return safety_distance_cells(grid, metres=self.distance_m)
        return int(self.distance_cells)


@dataclass(frozen=True)
class RobotSettings:
    """The robot an experiment plans for: its size, Nav2's inflation of obstacles around it, and
    optionally its real body (footprint, drive, limits).

    Every planner with a parameter of the same name (the Nav2 planners' ``robot_radius_m``,
    ``inflation_radius_m``, ``cost_scaling_factor``) gets these values unless its configuration
    sets its own, and every row records them, so that a reader of the results knows which
    robot a clearance is to be compared with.

    Attributes
    ----------
    radius_m : float
        The robot's inscribed radius in metres (Nav2's cost 253 zone).
    name : str
        What robot it is (and where its size comes from), for the report.
    inflation_radius_m : float
        How far the inflation cost reaches from obstacles, in metres (Nav2's default 0.55).
    cost_scaling_factor : float
        The inflation cost's decay per metre (Nav2's default 10).
    footprint : Footprint or None
        The body's polygon in metres; without it the robot is the disc of ``radius_m``, and
        ``radius_m`` is the footprint's inscribed radius where the file gives no radius.
    drive : str
        ``"differential"`` (turns in place; the default) or ``"car-like"`` (does not).
    limits : Limits or None
        Speed and acceleration limits, for the trip.
    min_turning_radius_m : float or None
        A car-like body's least turning radius in metres, for the planners of its pose
        (``None``: theirs).
    """

    radius_m: float
    name: str = ""
    inflation_radius_m: float = NAV2_INFLATION_RADIUS_M
    cost_scaling_factor: float = NAV2_COST_SCALING_FACTOR
    footprint: Footprint | None = None
    drive: str = "differential"
    limits: Limits | None = None
    min_turning_radius_m: float | None = None

    def body(self) -> Body | None:
        """The robot's body for the sweep and the trip, or ``None`` for a disc robot."""
        if self.footprint is None:
            return None
        return Body(self.footprint, self.drive, self.limits, self.name)

    def planner_params(self) -> dict[str, float]:
        """The planner parameters the robot sets, by name."""
        params = {
            "robot_radius_m": self.radius_m,
            "inflation_radius_m": self.inflation_radius_m,
            "cost_scaling_factor": self.cost_scaling_factor,
        }
        if self.min_turning_radius_m is not None:
            params["min_turning_radius_m"] = self.min_turning_radius_m
        return params


@dataclass(frozen=True)
class MapRef:
    """One map of an experiment, after glob expansion.

    Attributes
    ----------
    map : str
        A catalogue name, or a map file's absolute path.
    options : tuple of (key, value)
        Options for :func:`maps.load`, sorted by key.
    key : str
        Where the file lists it (``"maps[2]"``), for error messages.
    label : str
        A name independent of the machine: the catalogue name, or the path as the experiment
        file writes it; random and sampled queries are seeded with it.
    """

    map: str
    options: tuple[tuple[str, Any], ...] = ()
    key: str = ""
    label: str = ""

    @property
    def in_catalogue(self) -> bool:
        """Whether :attr:`map` is a catalogue name."""
        return self.map in maps.catalog_names()


@dataclass(frozen=True)
class QueryPair:
    """An explicit query, applied to every map."""

    id: str
    start: tuple[int, int]
    goal: tuple[int, int]


@dataclass(frozen=True)
class ScenSample:
    """A seeded sample of ``sample`` queries from each map's ``.scen`` file."""

    sample: int
    seed: int


@dataclass(frozen=True)
class RandomQueries:
    """``count`` random connected pairs per map, at least a minimum distance apart.

    At most one of the three minimum distances is set; none means any two different cells.
    With ``clearance_m``, start and goal are cells whose centre is at least that far (metres)
    from every blocked cell: places where a robot of that radius can stand.
    """

    count: int
    seed: int
    min_distance_cells: float | None = None
    min_distance_m: float | None = None
    min_distance_fraction: float | None = None
    clearance_m: float | None = None

    def min_cells(self, grid: GridMap) -> float:
        """The minimum Euclidean distance in cells on ``grid``."""
        if self.min_distance_m is not None:
            return self.min_distance_m / grid.resolution_m
        if self.min_distance_fraction is not None:
            return self.min_distance_fraction * min(grid.width, grid.height)
        return self.min_distance_cells or 0.0


@dataclass(frozen=True)
class QuerySettings:
    """Which queries every map gets, in the order map → scen → pairs → random."""

    own: bool = False
    scen: ScenSample | None = None
    pairs: tuple[QueryPair, ...] = ()
    random: RandomQueries | None = None


@dataclass(frozen=True)
class EventSpec:
    """One event of a replanning episode: which cells it blocks, when, and for how long.

    Exactly one of ``rect_cells``, ``rect_m``, ``door`` and ``cart_m`` is set (``kind`` names
    it), and exactly one of ``at_tick`` and ``within_m`` (a cart needs ``at_tick``).

    Attributes
    ----------
    id : str
        The event's name within its episode.
    kind : str
        ``"rect_cells"``, ``"rect_m"``, ``"door"`` or ``"cart_m"``.
    rect_cells : tuple of int or None
        ``(x0, y0, x1, y1)``: the cells of that rectangle, both corners included.
    rect_m : tuple of float or None
        ``(x0, y0, x1, y1)`` in the map's world frame (metres): every cell whose centre lies in
        the rectangle.
    door : str or None
        The name of an Open-RMF door of the episode's level: the cells the closed door blocks.
    cart_m : tuple of float or None
        ``(width, height)`` in metres of an axis-aligned cart placed, when the event fires, with
        its centre on the robot's current path ``ahead_m`` metres ahead of the robot.
    ahead_m : float or None
        With ``cart_m``: how far ahead along the path.
    at_tick : int or None
        The tick the event fires at.
    within_m : float or None
        The event fires at the first tick the robot's cell centre is this close (metres) to a
        cell centre of the event's cells.
    for_ticks : int or None
        The cells are freed again this many ticks after the event fired (the cart moves on,
        the door opens); ``None``: they stay blocked.
    """

    id: str
    kind: str
    rect_cells: tuple[int, int, int, int] | None = None
    rect_m: tuple[float, float, float, float] | None = None
    door: str | None = None
    cart_m: tuple[float, float] | None = None
    ahead_m: float | None = None
    at_tick: int | None = None
    within_m: float | None = None
    for_ticks: int | None = None


@dataclass(frozen=True)
class EpisodeSpec:
    """A replanning episode as the file writes it: a map, a start, a goal and events.

    ``key`` is where the file lists it (``episodes.list[0]``), for messages; ``step_m`` and
    ``max_ticks`` are the section's unless the episode sets its own.
    """

    id: str
    map: str
    start: tuple[int, int]
    goal: tuple[int, int]
    step_m: float
    max_ticks: int
    events: tuple[EventSpec, ...] = ()
    key: str = ""


@dataclass(frozen=True)
class RandomEpisodes:
    """Seeded random episodes: one per query of each of ``maps`` (the experiment's
    ``queries``), each with ``blocks`` carts of random size placed on the path ahead.

    Block ``i`` (from 0) fires at tick ``every_ticks * (i + 1)``, its width and height drawn
    uniformly from ``size_m`` and its distance ahead from ``ahead_m``; it is freed
    ``for_ticks`` ticks later (never with ``None``).
    """

    maps: tuple[str, ...]
    seed: int
    blocks: int
    size_m: tuple[float, float]
    ahead_m: tuple[float, float]
    every_ticks: int
    step_m: float
    max_ticks: int
    for_ticks: int | None = None


@dataclass(frozen=True)
class Hysteresis:
    """A configuration that keeps its old remaining path while that path is still free and
    no longer than ``factor`` times the new path; named ``<config>+hysteresis-<factor>``."""

    config: str
    factor: float

    @property
    def name(self) -> str:
        """The configuration's name, e.g. ``astar+hysteresis-1.1``."""
        return f"{self.config}+hysteresis-{self.factor:g}"


@dataclass(frozen=True)
class EpisodeSettings:
    """The ``episodes`` section: replanning episodes run by ``study replan``.

    Attributes
    ----------
    step_m : float
        Metres the robot advances along its current path per tick (default 0.5).
    max_ticks : int
        Ticks after which an episode ends even if the robot has not arrived (default 400).
    oscillation_window : int
        Ticks within which a switch of side round an obstacle and the switch back count as an
        oscillation (default 10).
    replan : str
        When a configuration replans (:data:`REPLAN_WHEN`; default ``"every-tick"``).
    hysteresis : tuple of Hysteresis
        The configurations with hysteresis, beside the experiment's own.
    episodes : tuple of EpisodeSpec
        The hand-written episodes.
    random : RandomEpisodes or None
        The seeded random ones.
    """

    step_m: float = 0.5
    max_ticks: int = 400
    oscillation_window: int = 10
    hysteresis: tuple[Hysteresis, ...] = ()
    episodes: tuple[EpisodeSpec, ...] = ()
    random: RandomEpisodes | None = None
    replan: str = "every-tick"


@dataclass(frozen=True)
class Experiment:
    """A parsed, validated experiment file.

    Attributes
    ----------
    name, description : str
        From the file.
    seed : int
        The base of every unit's seed (:func:`study.units.derive_seed`).
    maps : tuple of MapRef
        The maps, globs expanded, in file order.
    queries : QuerySettings
        Which queries each map gets.
    planner_configs : tuple of PlannerConfig
        The configurations as the file writes them (values converted to the parameters'
        types); :meth:`units` adds the experiment's movement and safety values to each.
    path : Path
        The file, absolute.
    text_sha256 : str
        The SHA-256 of the file's bytes, to record with results.
    movement, runs, time_limit_s, memory_limit_mb, simplify, resolution_m, safety, metrics
        The run settings (see the module docstring); ``metrics`` empty means all.
    robot : RobotSettings or None
        The robot the experiment plans for, if it names one.
    episodes : EpisodeSettings or None
        Its replanning episodes (``study replan``), if it has an ``episodes`` section.
    """

    name: str
    seed: int
    maps: tuple[MapRef, ...]
    queries: QuerySettings
    planner_configs: tuple[PlannerConfig, ...]
    path: Path
    text_sha256: str
    description: str = ""
    movement: str = DEFAULT_MOVEMENT
    runs: int = _UNIT_DEFAULTS["runs"]
    time_limit_s: float = _UNIT_DEFAULTS["time_limit_s"]
    memory_limit_mb: float = _UNIT_DEFAULTS["memory_limit_mb"]
    simplify: bool = _UNIT_DEFAULTS["simplify"]
    resolution_m: float | None = None
    safety: SafetySettings = field(default_factory=SafetySettings)
    metrics: tuple[str, ...] = ()
    robot: RobotSettings | None = None
    episodes: EpisodeSettings | None = None

    @property
    def config_names(self) -> tuple[str, ...]:
        """The planner configurations' names, in file order."""
        return tuple(c.name for c in self.planner_configs)

    def units(
        self,
        *,
        planners: Sequence[str] | None = None,
        max_queries: int | None = None,
        runs: int | None = None,
    ) -> list[Unit]:
        """The experiment's units (:func:`study.experiment.expand.expand`)."""
        return expand(self, planners=planners, max_queries=max_queries, runs=runs)
