"""An experiment's replanning episodes, resolved on their maps and ready to run.

:func:`build_episodes` turns the ``episodes`` section
(:class:`study.experiment.spec.EpisodeSettings`) into :class:`Episode` objects: the map
loaded as the experiment's units load it, the configurations as its units configure them
(their safety and robot values filled in), the hysteresis configurations beside them, and
each event's cells where the file fixes them (rectangles and doors; a cart's are found when
it is placed). Map-dependent problems — a door the level does not have, cells off the map,
an event on the start at tick 0 or on the goal — are one
:class:`study.experiment.ExperimentError` naming the key, before anything runs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from maps.grid import GridMap
from study.experiment import Experiment, ExperimentError
from study.experiment.expand import map_name
from study.experiment.spec import EpisodeSpec, EventSpec, Hysteresis
from study.replan.doors import door_cells
from study.robot.body import Body
from study.units import PlannerConfig, Unit, derive_seed, load_unit_map


@dataclass(frozen=True)
class Event:
    """An event with its cells, where they do not depend on the robot's path (``None`` for a
    cart: placed when it fires)."""

    spec: EventSpec
    cells: np.ndarray | None = None


@dataclass(frozen=True)
class Configuration:
    """One configuration of the episodes: a planner configuration, with hysteresis or not."""

    name: str
    config: PlannerConfig
    hysteresis: float | None = None


@dataclass(frozen=True, eq=False)
class Episode:
    """A replanning episode ready to run.

    Attributes
    ----------
    id : str
        Its name (an explicit episode's ``id``; ``random-<query>`` for a random one).
    map : str
        The map's label in the experiment.
    grid : GridMap
        The map as the experiment's units load it.
    start, goal : tuple of int
        Cells ``(x, y)``.
    step_m : float
        Metres the robot advances along its path per tick.
    max_ticks : int
        The last tick.
    events : tuple of Event
        In file order.
    configurations : tuple of Configuration
        Every configuration that drives a robot through the episode.
    movement : str
        The experiment's movement model.
    oscillation_window : int
        See :mod:`study.replan.homotopy`.
    body : Body or None
        The robot, for the trip's time where it has limits.
    unit : Unit
        A unit of the same map: its map name, options and resolution.
    replan : str
        When a configuration replans (:data:`study.experiment.spec.REPLAN_WHEN`).
    """

    id: str
    map: str
    grid: GridMap
    start: tuple[int, int]
    goal: tuple[int, int]
    step_m: float
    max_ticks: int
    events: tuple[Event, ...]
    configurations: tuple[Configuration, ...]
    movement: str
    oscillation_window: int
    body: Body | None
    unit: Unit
    replan: str = "every-tick"

    @property
    def key(self) -> str:
        """The episode's name in the results: ``<map>/<id>``."""
        return f"{self.map}/{self.id}"


def configurations(configs: tuple[PlannerConfig, ...], hysteresis: tuple[Hysteresis, ...]):
    """The configurations of a map's unit, then each hysteresis one (the base's parameters)."""
    by_name = {c.name: c for c in configs}
    out = [Configuration(c.name, c) for c in configs]
    out += [Configuration(h.name, by_name[h.config], h.factor) for h in hysteresis]
    return tuple(out)


def build_episodes(experiment: Experiment, *, max_random: int | None = None) -> list[Episode]:
    """Every episode of ``experiment``: the hand-written ones, then the random ones.

    Parameters
    ----------
    experiment : Experiment
        With an ``episodes`` section.
    max_random : int, optional
        Keep the random episodes of the first ``max_random`` queries of each map.

    Raises
    ------
    ExperimentError
        The experiment has no episodes, or a map-dependent problem of one.
    """
    settings = experiment.episodes
    if settings is None:
        raise ExperimentError(experiment.path, ["episodes: missing (the experiment has none)"])
    label_of = {map_name(ref): ref.label for ref in experiment.maps}
    units = experiment.units(max_queries=max_random)
    first: dict[str, Unit] = {}
    for unit in units:
        first.setdefault(label_of[unit.map], unit)
    grids: dict[str, GridMap] = {}

    def grid_of(label: str) -> GridMap:
        if label not in grids:
            grids[label] = load_unit_map(first[label])
        return grids[label]

    body = experiment.robot.body() if experiment.robot is not None else None
    problems: list[str] = []
    episodes = []

    def episode(ident, label, unit, start, goal, step_m, max_ticks, events):
        return Episode(
            ident,
            label,
            grid_of(label),
            start,
            goal,
            step_m,
            max_ticks,
            events,
            configurations(unit.planners, settings.hysteresis),
            experiment.movement,
            settings.oscillation_window,
            body,
            unit,
            settings.replan,
        )

    for spec in settings.episodes:
        unit = first[spec.map]
        grid = grid_of(spec.map)
        events = _resolve(spec, grid, unit, problems)
        for what, cell in (("start", spec.start), ("goal", spec.goal)):
            if not grid.is_free(*cell):
                problems.append(f"{spec.key}.{what}: {cell} is not a free cell of {spec.map}")
        if events is not None:
            episodes.append(
                episode(
                    spec.id,
                    spec.map,
                    unit,
                    spec.start,
                    spec.goal,
                    spec.step_m,
                    spec.max_ticks,
                    events,
                )
            )
    random = settings.random
    if random is not None:
        for unit in units:
            label = label_of[unit.map]
            if label not in random.maps:
                continue
            rng = np.random.default_rng(derive_seed(random.seed, label, unit.query_id))
            events = tuple(
                Event(
                    EventSpec(
                        id=f"block-{i}",
                        kind="cart_m",
                        cart_m=tuple(float(v) for v in rng.uniform(*random.size_m, size=2)),
                        ahead_m=float(rng.uniform(*random.ahead_m)),
                        at_tick=random.every_ticks * (i + 1),
                        for_ticks=random.for_ticks,
                    )
                )
                for i in range(random.blocks)
            )
            episodes.append(
                episode(
                    f"random-{unit.query_id}",
                    label,
                    unit,
                    unit.start,
                    unit.goal,
                    random.step_m,
                    random.max_ticks,
                    events,
                )
            )
    if problems:
        raise ExperimentError(experiment.path, problems)
    return episodes


def _resolve(spec: EpisodeSpec, grid: GridMap, unit: Unit, problems: list[str]):
    """The episode's events with their cells; ``None`` (and problems) if one is wrong."""
    events = []
    ok = True
    for index, event in enumerate(spec.events):
        key = f"{spec.key}.events[{index}]"
        try:
            cells = _cells(event, grid, unit)
        except (KeyError, ValueError) as exc:
            problems.append(f"{key}.{event.kind}: {exc.args[0]}")
            ok = False
            continue
        if cells is not None:
            if not len(cells):
                problems.append(f"{key}.{event.kind}: covers no cell of {spec.map}")
                ok = False
                continue
            hits = {tuple(c) for c in cells.tolist()}
            if spec.goal in hits:
                problems.append(
                    f"{key}.{event.kind}: covers the goal {spec.goal}: the goal is never blocked"
                )
                ok = False
            if event.at_tick == 0 and spec.start in hits:
                problems.append(
                    f"{key}.{event.kind}: covers the start {spec.start} at tick 0, where the "
                    "robot stands: the robot is never inside a blocked cell"
                )
                ok = False
        events.append(Event(event, cells))
    return tuple(events) if ok else None


def _cells(event: EventSpec, grid: GridMap, unit: Unit) -> np.ndarray | None:
    if event.kind == "rect_cells":
        x0, y0, x1, y1 = event.rect_cells
        if x1 >= grid.width or y1 >= grid.height:
            raise ValueError(
                f"[{x0}, {y0}, {x1}, {y1}] reaches off the {grid.width}x{grid.height} map "
                f"(x in 0..{grid.width - 1}, y in 0..{grid.height - 1})"
            )
        ys, xs = np.mgrid[y0 : y1 + 1, x0 : x1 + 1]
        return np.column_stack([xs.ravel(), ys.ravel()]).astype(np.int64)
    if event.kind == "rect_m":
        x0, y0, x1, y1 = event.rect_m
        ys, xs = np.mgrid[0 : grid.height, 0 : grid.width]
        wx, wy = grid.cell_to_world(xs.ravel(), ys.ravel())
        inside = (wx >= x0) & (wx <= x1) & (wy >= y0) & (wy <= y1)
        return np.column_stack([xs.ravel()[inside], ys.ravel()[inside]]).astype(np.int64)
    if event.kind == "door":
        return door_cells(
            grid, unit.map_file, dict(unit.map_options), unit.resolution_m, event.door
        )
    return None
