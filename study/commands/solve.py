"""``study solve``: plan one path on a map with a registered planner."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import textwrap
from pathlib import Path

import maps
import planners
from planners import PlannerConfigError, QueryError, SearchResult
from study.commands import COMMANDS
from study.commands._args import key_values
from study.commands.maps import add_map_options, parse_map_options
from study.errors import UsageError
from study.experiment import ExperimentError, load_experiment
from study.robot import Body, Sweep, Trip, map_metres, sweep, trip

# Map formats whose cells have a size in metres (ROS and Open-RMF maps, images and .npy arrays
# loaded with a resolution); a Moving AI map's cells have none, nor do a grid YAML file's
# unless it says so, which the loaded map cannot tell.
METRIC_FORMATS = ("ros", "rmf", "image", "npy")

# The experiment whose robot is checked on a metric map when --robot is not given.
DEFAULT_ROBOT_EXPERIMENT = "indoor"


def planner_help() -> str:
    """Every planner with its parameters, from the registry."""
    lines = ["planners and their parameters (--param KEY=VALUE):"]
    for spec in planners.PLANNERS.values():
        optimal = "optimal" if spec.is_optimal({}) else "not optimal by default"
        lines.append(f"  {spec.name}: {spec.summary}; {optimal}")
        for p in spec.params:
            choices = f" ({', '.join(map(str, p.choices))})" if p.choices else ""
            text = f"{p.name}{choices}, default {p.default}: {p.doc}"
            lines.append(textwrap.fill(text, 79, initial_indent=" " * 6, subsequent_indent=" " * 8))
        for name, values in spec.not_optimal_when.items():
            lines.append(f"      not optimal with {name}={', '.join(values)}")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study solve``."""
    names = ", ".join(planners.PLANNERS)
    parser = subparsers.add_parser(
        "solve",
        help=COMMANDS["solve"],
        description=(
            "Plan a path from --start to --goal on MAP with a registered planner "
            f"({names}). Cells are X,Y with X the column and Y the row (row 0 at the top). "
            "An unreachable goal is not an error: the result says solved: false."
        ),
        epilog=planner_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("map", metavar="MAP", help="a catalogue name or a map file")
    parser.add_argument("--start", required=True, metavar="X,Y", help="start cell")
    parser.add_argument("--goal", required=True, metavar="X,Y", help="goal cell")
    parser.add_argument("--planner", required=True, metavar="NAME", help=f"one of: {names}")
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a planner parameter, e.g. --param movement=4 or --param stop=first-meeting",
    )
    parser.add_argument(
        "--robot",
        metavar="EXPERIMENT",
        help="check the path for the robot of this experiment (a shipped name or a file): the "
        "footprint's sweep against the blocked cells and the trip under its limits; by "
        f"default the {DEFAULT_ROBOT_EXPERIMENT} experiment's robot on a map with a metric "
        f"resolution ({', '.join(METRIC_FORMATS)} maps), none on others; 'none' for none",
    )
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument("--png", type=Path, metavar="FILE", help="draw the map, search and path")
    add_map_options(parser)
    parser.set_defaults(func=run)


def parse_cell(text: str, what: str) -> tuple[int, int]:
    """``"3,4"`` → ``(3, 4)``; raises ``UsageError`` otherwise."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (int(parts[0]), int(parts[1]))
    except ValueError:
        raise UsageError(f"{what} must be X,Y with whole numbers, got {text!r}") from None


def parse_params(pairs: list[str]) -> dict[str, str]:
    """``["stop=first-meeting"]`` → ``{"stop": "first-meeting"}`` (the planner converts)."""
    return key_values(pairs, "--param")


def _summary(grid: maps.GridMap, result: SearchResult) -> str:
    head = f"{result.planner} on {grid.name or 'map'}: {result.status}"
    if not result.solved:
        return f"{head} ({result.expansions} expansions, {result.time_s * 1e3:.3f} ms)"
    metres = result.length_cells * grid.resolution_m
    return (
        f"{head}, cost {result.cost:.4f}, length {result.length_cells:.4f} cells "
        f"({metres:.3f} m), {len(result.path)} cells, {len(result.waypoints)} waypoints, "
        f"{result.expansions} expansions, {result.generated} generated, "
        f"{result.time_s * 1e3:.3f} ms"
        + (
            ""
            if result.smoothed is None
            else f"; smoothed: {len(result.smoothed)} points, {result.smoothing_repairs} repairs"
        )
    )


def robot_body(choice: str | None, grid: maps.GridMap) -> Body | None:
    """The body ``--robot`` names for ``grid`` (see its help); raises ``UsageError`` for a
    non-metric map, a bad experiment file or an experiment without a robot's footprint."""
    metric = grid.provenance.format in METRIC_FORMATS
    if choice == "none" or (choice is None and not metric):
        return None
    name = choice or DEFAULT_ROBOT_EXPERIMENT
    if not metric:
        raise UsageError(
            f"--robot {name}: {grid.name or 'the map'} is a {grid.provenance.format} map, whose "
            f"cells have no size in metres; a robot needs a {', '.join(METRIC_FORMATS)} map"
        )
    try:
        robot = load_experiment(name).robot
    except ExperimentError as exc:
        raise UsageError(f"--robot: {exc}") from None
    body = robot.body() if robot is not None else None
    if body is None:
        raise UsageError(
            f"--robot {name}: the experiment's robot has no footprint_m (a disc robot has no "
            "body to sweep)"
        )
    return body


def final_points(result: SearchResult) -> list:
    """The path a robot follows, in cell units: the smoothed curve, else the cells' centres."""
    if result.smoothed is not None:
        return result.smoothed
    return [(x + 0.5, y + 0.5) for x, y in result.path]


def _body_lines(body: Body, checked: Sweep, timed: Trip | None) -> list[str]:
    name = body.name or "the robot"
    degrees = math.degrees(checked.turn_in_place_rad)
    turns = f"turns in place {checked.turns_in_place} ({degrees:.1f}°)"
    if checked.feasible:
        head = f"body ({name}): clear, least clearance {checked.min_clearance_m:.3f} m"
    else:
        head = f"body ({name}): blocked, worst overlap {checked.worst_overlap_m2:.4f} m²"
    lines = [f"{head}, {turns}"]
    if timed is None:
        lines.append(f"trip ({name}): no limits given")
    elif not timed.drivable:
        lines.append(f"trip ({name}): not drivable, a {body.drive} drive cannot turn in place")
    else:
        lines.append(
            f"trip ({name}): {timed.time_s:.2f} s, {timed.stops} stops, "
            f"{timed.turning_time_s:.2f} s turning in place, peak lateral acceleration "
            f"{timed.peak_lateral_acceleration_mps2:.3f} m/s²"
        )
    return lines


def _finite_or_none(values: dict) -> dict:
    """JSON has no NaN: a value that is not there is null."""
    return {
        k: v if not isinstance(v, float) or math.isfinite(v) else None for k, v in values.items()
    }


def run(args: argparse.Namespace) -> int:
    """Solve the query; print a summary line or JSON; exit status 0 even without a path."""
    start = parse_cell(args.start, "--start")
    goal = parse_cell(args.goal, "--goal")
    params = parse_params(args.param)
    grid = maps.load(args.map, **parse_map_options(args.option))
    body = robot_body(args.robot, grid)
    result = planners.solve(
        args.planner, grid, start, goal, return_expanded=args.png is not None, **params
    )
    if args.png is not None:
        from study.figures.maps import map_picture  # matplotlib, only for a picture

        try:
            picture = map_picture(
                grid,
                expanded=result.expanded,
                path_cells=result.path,
                start=result.start,
                goal=result.goal,
                curve=result.smoothed,
            )
            picture.save(args.png, format="PNG")
        except OSError as exc:
            raise UsageError(f"cannot write {args.png}: {exc.strerror or exc}") from None
    checked = timed = None
    if body is not None and result.solved:
        points = map_metres(grid, final_points(result))
        checked = sweep(grid, body, points)
        timed = trip(points, body) if body.limits is not None else None
    if args.json:
        out = result.to_dict()
        out.pop("expanded", None)
        out["map"] = grid.name
        out["resolution_m"] = grid.resolution_m
        out["length_m"] = (
            result.length_cells * grid.resolution_m if math.isfinite(result.length_cells) else None
        )
        if body is not None:
            out["robot"] = {
                "name": body.name,
                "drive": body.drive,
                "sweep": None if checked is None else dataclasses.asdict(checked),
                "trip": None if timed is None else _finite_or_none(dataclasses.asdict(timed)),
            }
        print(json.dumps(out))
    else:
        print(_summary(grid, result))
        if checked is not None:
            print("\n".join(_body_lines(body, checked, timed)))
    return 0


USER_ERRORS = (PlannerConfigError, QueryError, UsageError)
