"""``study solve``: plan one path on a map with a registered planner."""

from __future__ import annotations

import argparse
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


def run(args: argparse.Namespace) -> int:
    """Solve the query; print a summary line or JSON; exit status 0 even without a path."""
    start = parse_cell(args.start, "--start")
    goal = parse_cell(args.goal, "--goal")
    params = parse_params(args.param)
    grid = maps.load(args.map, **parse_map_options(args.option))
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
    if args.json:
        out = result.to_dict()
        out.pop("expanded", None)
        out["map"] = grid.name
        out["resolution_m"] = grid.resolution_m
        out["length_m"] = (
            result.length_cells * grid.resolution_m if math.isfinite(result.length_cells) else None
        )
        print(json.dumps(out))
    else:
        print(_summary(grid, result))
    return 0


USER_ERRORS = (PlannerConfigError, QueryError, UsageError)
