"""``study maps``: list the catalogue and draw maps."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import yaml

import maps
from maps.yamlfile import BoundedSafeLoader, short_repr
from study.commands import COMMANDS
from study.commands._args import key_values
from study.errors import UsageError

# Drawing takes about ten bytes a pixel (the colours, the grid lines, the image Pillow encodes):
# 2**26 pixels, 8192 x 8192, is some 650 MiB at most.
MAX_PICTURE_PIXELS = 2**26


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study maps list`` and ``study maps show``."""
    parser = subparsers.add_parser("maps", help=COMMANDS["maps"], description="List and draw maps.")
    commands = parser.add_subparsers(dest="maps_command", metavar="ACTION", required=True)

    listing = commands.add_parser(
        "list",
        help="list the catalogue",
        description="Name, family, size, free cells, resolution and source of every shipped map.",
    )
    listing.add_argument("--family", choices=("paper", "movingai", "ros", "rmf"), help="only these")
    listing.set_defaults(func=run_list)

    show = commands.add_parser(
        "show",
        help="draw one map",
        description="Draw a map (catalogue name or file) as a PNG: obstacles black, free white.",
    )
    show.add_argument("map", help="a catalogue name (see `study maps list`) or a map file")
    show.add_argument("--png", required=True, type=Path, help="the PNG file to write")
    show.add_argument(
        "--scale",
        type=int,
        help="pixels per cell (default: about 800 px across); the picture may have at most "
        f"{MAX_PICTURE_PIXELS:,} pixels",
    )
    add_map_options(show)
    show.set_defaults(func=run_show)


def add_map_options(parser: argparse.ArgumentParser) -> None:
    """The ``-o KEY=VALUE`` loader options every command that loads a map accepts."""
    parser.add_argument(
        "-o",
        "--option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a loader option, e.g. -o level=L2 (Open-RMF), -o resolution_m=0.05 (image/.npy), "
        "-o threshold=0.5, -o unknown=free (ROS); VALUE is read as a YAML scalar",
    )


def parse_map_options(pairs: list[str]) -> dict[str, object]:
    """``["a=1", "b=x"]`` → ``{"a": 1, "b": "x"}``; raises ``UsageError`` on a malformed pair."""
    options: dict[str, object] = {}
    for key, value in key_values(pairs, "option").items():
        try:
            options[key] = yaml.load(value, Loader=BoundedSafeLoader) if value else ""
        except yaml.YAMLError as exc:
            problem = getattr(exc, "problem", None) or "invalid YAML"
            raise UsageError(
                f"option {key}={short_repr(value)}: VALUE is not a YAML scalar ({problem})"
            ) from None
    return options


def run_list(args: argparse.Namespace) -> int:
    """``study maps list``: one line per catalogue map."""
    header = ("name", "family", "size (WxH)", "free cells", "resolution", "source")
    rows = []
    for item in maps.catalog():
        if args.family and item.family != args.family:
            continue
        grid = maps.load(item.name)
        rows.append(
            (
                item.name,
                item.family,
                f"{grid.width}x{grid.height}",
                f"{grid.free_cells:,}",
                f"{grid.resolution_m:g} m",
                f"{item.description}; {item.licence.split(';')[0]}",
            )
        )
    widths = [max(len(r[i]) for r in (header, *rows)) for i in range(len(header) - 1)]
    for row in (header, *rows):
        # Left-align text, right-align the count of free cells (column 3).
        cells = [
            cell.rjust(width) if i == 3 else cell.ljust(width)
            for i, (cell, width) in enumerate(zip(row[:-1], widths, strict=True))
        ]
        print("  ".join(cells), row[-1], sep="  ")
    return 0


def run_show(args: argparse.Namespace) -> int:
    """``study maps show``: a map's facts, and its picture with ``--png``."""
    if args.scale is not None and args.scale < 1:
        raise UsageError(f"--scale must be at least 1 pixel per cell, got {args.scale}")
    grid = maps.load(args.map, **parse_map_options(args.option))
    _check_picture_size(grid, args.scale)
    from study.figures.maps import map_picture  # matplotlib, only for a picture

    image = map_picture(grid, scale=args.scale)
    try:
        image.save(args.png, format="PNG")
    except OSError as exc:
        raise UsageError(f"cannot write {args.png}: {exc.strerror or exc}") from None
    print(
        f"{args.png}: {grid.name} {grid.width}x{grid.height} cells, {image.width}x{image.height} px"
    )
    return 0


def _check_picture_size(grid: maps.GridMap, scale: int | None) -> None:
    """Refuse a picture of more than ``MAX_PICTURE_PIXELS``, before it is drawn.

    Without ``scale``, ``map_picture`` draws a map of fewer than about 800 cells a side at more
    than one pixel a cell, into about 800 x 800 pixels, and a larger map at one pixel a cell:
    only the latter can pass the limit, so that is the size checked.
    """
    per_cell = scale or 1
    cells = grid.width * grid.height
    pixels = cells * per_cell**2
    if pixels <= MAX_PICTURE_PIXELS:
        return
    fits = math.isqrt(MAX_PICTURE_PIXELS // cells)
    raise UsageError(
        f"a {grid.width}x{grid.height} map at {per_cell} pixels a cell is a {pixels:,}-pixel "
        f"picture, more than the {MAX_PICTURE_PIXELS:,} allowed"
        + (f"; --scale {fits} or less fits" if fits else "")
    )


USER_ERRORS = (UsageError,)
