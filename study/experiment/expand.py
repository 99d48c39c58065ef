"""An experiment expanded into units: one per (map, query), with every selected configuration."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import astuple
from typing import TYPE_CHECKING, Any

import maps
from maps.grid import GridMap
from maps.yamlfile import short_repr
from planners.lookup import planner_spec
from planners.params import MapLengthError, check_map_length, check_map_lengths
from study.experiment.errors import ExperimentError
from study.experiment.queries import map_queries
from study.units import (
    PlannerConfig,
    Unit,
    derive_seed,
    load_run_map,
)

if TYPE_CHECKING:
    from study.experiment.spec import Experiment, MapRef, RobotSettings, SafetySettings


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def map_name(ref: MapRef) -> str:
    """The name a map's results carry: its catalogue name or its path as the experiment file
    writes it, followed by its loader options if it has any, so that two levels of one
    building file are two maps.

    >>> from study.experiment.spec import MapRef
    >>> map_name(MapRef("paper-10x10", label="paper-10x10"))
    'paper-10x10'
    >>> level = MapRef("/abs/hotel.building.yaml", (("level", "L2"),), label="hotel.building.yaml")
    >>> map_name(level)
    'hotel.building.yaml [level=L2]'
    """
    name = ref.map if ref.in_catalogue else ref.label or ref.map
    if not ref.options:
        return name
    return f"{name} [" + ", ".join(f"{key}={value}" for key, value in ref.options) + "]"


def _with_experiment_values(
    planner: str,
    params: Mapping[str, Any],
    safety: SafetySettings,
    cells: int,
    robot: RobotSettings | None = None,
) -> dict[str, Any]:
    """A configuration's parameters plus the experiment's safety and robot defaults (the
    movement model is set when the unit runs: :func:`planners.lookup.with_movement`)."""
    names = set(planner_spec(planner).param_names)
    result = dict(params)
    if robot is not None:
        for name, value in robot.planner_params().items():
            if name in names:
                result.setdefault(name, value)
    if "safety_distance" in names and not {"safety_distance", "safety_distance_m"} & set(params):
        result["safety_distance"] = cells
    if "d" in names:
        result.setdefault("d", safety.d)
    if "penalty" in names:
        result.setdefault("penalty", safety.penalty)
    return result


def expand(
    experiment: Experiment,
    *,
    planners: Sequence[str] | None = None,
    max_queries: int | None = None,
    runs: int | None = None,
) -> list[Unit]:
    """Expand the experiment into units: one per (map, query), every configuration in each.

    Maps are loaded to compute their queries; problems that need a
    map — a pair on a blocked cell, too few random pairs, a map file that does not load, a
    safety distance or radius longer than the map's diagonal — are all collected and raised
    together.

    Parameters
    ----------
    planners : sequence of str, optional
        Keep only these configurations (by name; file order is kept).
    max_queries : int, optional
        Keep the first ``max_queries`` queries of each map.
    runs : int, optional
        Runs per configuration instead of the file's.

    Returns
    -------
    list of Unit
        Maps in file order, queries in the order map → scen → pairs → random.

    Raises
    ------
    ExperimentError
        For an unknown configuration name, a bad argument, or any map-dependent problem.
    """
    configs = _select(experiment, planners)
    problems = []
    for label, value in (("max_queries", max_queries), ("runs", runs)):
        if value is not None and (not _is_int(value) or value < 1):
            problems.append(
                f"argument {label}: expected a whole number >= 1, got {short_repr(value)}"
            )
    if problems:
        raise ExperimentError(experiment.path, problems)
    units = []
    # Each (map, options) is listed once (the parser refuses repeats), so each loads once.
    for ref in experiment.maps:
        where = f"{ref.key} ({ref.label})"
        known_problems = len(problems)
        try:
            base, grid = _load(experiment, ref)
        except ValueError as exc:  # MapFormatError, or a resolution the map cannot take
            problems.append(f"{where}: the map does not load: {exc}")
            continue
        queries = map_queries(experiment, ref, base, grid, where, problems)
        if not queries and len(problems) == known_problems:
            problems.append(
                f"queries on {where}: none selected (the map has no queries of its own and "
                "no .scen file); add pairs or random queries"
            )
        if max_queries is not None:
            queries = queries[:max_queries]
        problems.extend(_length_problems(experiment, configs, grid, where))
        cells = experiment.safety.cells(grid)
        name = map_name(ref)
        planner_configs = tuple(_configure(experiment, c, cells) for c in configs)
        for query_id, start, goal, reference in queries:
            units.append(
                Unit(
                    experiment=experiment.name,
                    map=name,
                    map_source="" if name == ref.map else ref.map,
                    query_id=query_id,
                    start=start,
                    goal=goal,
                    planners=planner_configs,
                    # The label and options, not the file's absolute path: the same
                    # experiment gives the same seeds on every machine and checkout.
                    seed=derive_seed(experiment.seed, ref.label, ref.options, query_id),
                    map_options=ref.options,
                    resolution_m=experiment.resolution_m,
                    runs=experiment.runs if runs is None else runs,
                    time_limit_s=experiment.time_limit_s,
                    memory_limit_mb=experiment.memory_limit_mb,
                    movement=experiment.movement,
                    safety_distance_cells=cells,
                    safety_factor=experiment.safety.d,
                    simplify=experiment.simplify,
                    robot=experiment.robot.name if experiment.robot else "",
                    robot_radius_m=experiment.robot.radius_m if experiment.robot else None,
                    inflation_radius_m=(
                        experiment.robot.inflation_radius_m if experiment.robot else None
                    ),
                    cost_scaling_factor=(
                        experiment.robot.cost_scaling_factor if experiment.robot else None
                    ),
                    **_robot_body(experiment.robot),
                    reference_length=reference,
                    metrics=experiment.metrics,
                )
            )
    if problems:
        raise ExperimentError(experiment.path, problems)
    return units


def _length_problems(
    experiment: Experiment, configs: Sequence[PlannerConfig], grid: GridMap, where: str
) -> list[str]:
    """What is longer than ``grid``'s diagonal: the safety distance (the metrics' matrix) and
    each configuration's lengths (:func:`planners.params.check_map_lengths`), found before
    anything they size is made."""
    safety = experiment.safety
    key, value, unit = (
        ("safety.distance_m", safety.distance_m, "m")
        if safety.distance_m is not None
        else ("safety.distance_cells", safety.distance_cells, "cells")
    )
    problems = []
    try:
        check_map_length(grid, key, value, unit)
    except MapLengthError as exc:
        problems.append(f"safety on {where}: {exc}")
    for c in configs:
        try:
            check_map_lengths(planner_spec(c.planner).params, c.param_dict, grid)
        except MapLengthError as exc:
            problems.append(f"planners.{c.name} on {where}: {exc}")
    return problems


def _select(experiment: Experiment, names: Sequence[str] | None) -> tuple[PlannerConfig, ...]:
    if names is None:
        return experiment.planner_configs
    if isinstance(names, str):
        names = [names]
    valid = experiment.config_names
    unknown = [n for n in names if n not in valid]
    if unknown or not names:
        what = (
            f"no configuration {', '.join(map(short_repr, unknown))}"
            if unknown
            else "no configuration selected"
        )
        raise ExperimentError(
            experiment.path, [f"selected planners: {what}; valid: {', '.join(valid)}"]
        )
    wanted = set(names)
    return tuple(c for c in experiment.planner_configs if c.name in wanted)


def _load(experiment: Experiment, ref: MapRef) -> tuple[GridMap, GridMap]:
    """The map as loaded, and as the units use it (resampled if the experiment says so)."""
    base = maps.load(ref.map, **dict(ref.options))
    # The units' grid exactly as the benchmark will build it (study.run.unit_benchmark).
    return base, load_run_map(ref.map, dict(ref.options), experiment.resolution_m)


def _configure(experiment: Experiment, config: PlannerConfig, cells: int) -> PlannerConfig:
    params = _with_experiment_values(
        config.planner, config.param_dict, experiment.safety, cells, experiment.robot
    )
    return PlannerConfig(config.name, config.planner, params)


def _robot_body(robot: RobotSettings | None) -> dict[str, Any]:
    """The unit's fields for the robot's body (none for a disc robot)."""
    if robot is None or robot.footprint is None:
        return {}
    limits = robot.limits
    return {
        "robot_footprint_m": robot.footprint.points_m,
        "robot_drive": robot.drive,
        "robot_limits": () if limits is None else tuple(astuple(limits)),
    }
