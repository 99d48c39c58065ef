"""Moving AI benchmark formats: ``.map`` grids and ``.scen`` scenario files.

Follows the format definition of the Moving AI Lab (movingai.com/benchmarks/formats):

* A ``.map`` file is ``type octile``, ``height H``, ``width W``, ``map``, then ``H`` rows of
  ``W`` characters. Lines may end in LF or CRLF.
* Terrain: ``.`` and ``G`` are passable ground; ``@`` and ``O`` are out of bounds and ``T`` is
  trees — all three blocked. ``S`` (swamp) is "passable from regular terrain": free by default
  (``swamp="free"``). ``W`` (water) is "traversable, but not passable from terrain": an indoor
  robot cannot cross it, so it is blocked by default (``water="blocked"``). Both policies can be
  switched; any other character is an error.
* A ``.scen`` file is ``version 1`` (or ``version 1.0``) then one line per problem with the
  fields ``bucket map width height start_x start_y goal_x goal_y optimal_length``, separated by
  tabs (map names may contain spaces). The map field may carry a path such as
  ``maps/dao/arena.map``; it is matched on its base name.

Coordinates are ``(x, y)`` with ``(0, 0)`` the top-left cell, ``x`` the column and ``y`` the row,
as in :class:`maps.grid.GridMap`.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path, PurePosixPath, PureWindowsPath

import numpy as np

from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.limits import check_cell_count, open_regular_file, read_bytes, read_capped
from maps.yamlfile import short_repr

BLOCKED_TERRAIN = frozenset("@OT")
FREE_TERRAIN = frozenset(".G")
POLICIES = ("free", "blocked")

# The header ("type octile", "height H", "width W", "map") is some forty bytes; this leaves
# room for blank lines and stays below Python's limit on the digits of an integer.
MAP_HEADER_BYTES = 4096
# Read past the rows the header declares: room for the blank lines a file may end with.
MAP_SLACK_BYTES = 4096
# A scenario line is under 70 bytes in the Moving AI sets (the map field may be a longer path),
# and their largest file, maze512-1-0's, has 11,961 problems: 256 bytes for each of 100,000
# lines is ample, and a file beyond that is refused before it is read.
MAX_SCEN_LINE_BYTES = 256
MAX_SCEN_LINES = 100_000
MAX_SCEN_BYTES = MAX_SCEN_LINE_BYTES * MAX_SCEN_LINES

_HEADER_LINE = re.compile(r"^(type|height|width)\s+(\S+)\s*$")


@dataclass(frozen=True)
class Scenario:
    """One problem of a ``.scen`` file (or any query with a start and a goal).

    Parameters
    ----------
    start, goal : tuple of int
        ``(x, y)`` cells.
    optimal_length : float or None
        The file's optimal path length in cells (8-connected, √2 diagonals, no corner cutting),
        or ``None`` for a query that has no reference length.
    bucket : int
        The file's difficulty bucket (path length // 4 in the Moving AI sets).
    map_name : str
        The map field as written in the file.
    width, height : int
        The map size the file declares.
    line : int
        The 1-based line of the file it came from (0 for queries not read from a file).
    name : str
        A stable identifier: ``"<file name>:<line>"`` for a ``.scen`` line, the query's own name
        for a hand-drawn map's query.
    """

    start: tuple[int, int]
    goal: tuple[int, int]
    optimal_length: float | None = None
    bucket: int = 0
    map_name: str = ""
    width: int = 0
    height: int = 0
    line: int = 0
    name: str = ""


def load_movingai_map(
    path: str | os.PathLike,
    *,
    swamp: str = "free",
    water: str = "blocked",
    name: str | None = None,
    licence: str = "",
) -> GridMap:
    """Read a Moving AI ``.map`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.map`` file.
    swamp, water : {"free", "blocked"}
        What ``S`` and ``W`` cells become (see the module docstring for the defaults' reasons).
    name : str, optional
        The map's name; by default the file name without ``.map``.
    licence : str
        Recorded in the map's provenance.

    Returns
    -------
    GridMap
        With ``resolution_m`` 1 (the format has no scale).

    Raises
    ------
    MapFormatError
        For a bad header, a row of the wrong width, a wrong number of rows or an unknown
        character (the message gives the line and column), a file that is not a regular file,
        or one that goes on past what its header's size needs (the message gives the line):
        no more of the file is read than that.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "tiny.map"
    >>> _ = p.write_text("type octile\\nheight 2\\nwidth 3\\nmap\\n..@\\nT..\\n")
    >>> load_movingai_map(p).occupancy.astype(int).tolist()
    [[0, 0, 1], [1, 0, 0]]
    """
    for label, policy in (("swamp", swamp), ("water", water)):
        if policy not in POLICIES:
            raise ValueError(f"{label} must be one of {POLICIES}, got {short_repr(policy)}")
    path = Path(path)
    lines, height, width, first_row, cut_line = _read_map_lines(path)
    rows = lines[first_row : first_row + height]
    if cut_line is None:
        if len(rows) < height:
            raise MapFormatError(
                path,
                f"expected {height} map rows after 'map', found {len(rows)}",
                line=first_row + len(rows) + 1,
            )
        _check_after_rows(path, lines, first_row, height)
    passable = FREE_TERRAIN | {c for c, p in (("S", swamp), ("W", water)) if p == "free"}
    known = FREE_TERRAIN | BLOCKED_TERRAIN | {"S", "W"}
    occupancy = np.empty((height, width), dtype=bool)
    for y, row in enumerate(rows):
        lineno = first_row + y + 1
        if len(row) != width:
            raise MapFormatError(
                path, f"map row {y} has {len(row)} characters, expected width {width}", line=lineno
            )
        chars = np.frombuffer(row.encode("ascii"), dtype="S1")
        unknown = set(row) - known
        if unknown:
            col = min(row.index(c) for c in unknown)
            raise MapFormatError(
                path,
                f"unknown terrain character {row[col]!r} at column {col}; expected one of "
                "'.', 'G' (free), '@', 'O', 'T' (blocked), 'S' (swamp), 'W' (water)",
                line=lineno,
            )
        occupancy[y] = ~np.isin(chars, [c.encode() for c in passable])
    if cut_line is not None:
        # The rows read are all right, so the file is longer than its header allows here.
        if cut_line <= first_row + height:
            raise MapFormatError(
                path,
                f"map row {cut_line - first_row - 1} is longer than the width {width} the header "
                "declares",
                line=cut_line,
            )
        _check_after_rows(path, lines, first_row, height)
        raise MapFormatError(
            path,
            f"more data than the {width}x{height} map its header declares: the file goes on "
            f"past its {height} rows and {MAP_SLACK_BYTES:,} bytes after them",
            line=cut_line,
        )
    return GridMap(
        occupancy,
        resolution_m=1.0,
        name=name if name is not None else path.name.removesuffix(".map"),
        provenance=Provenance(
            source=str(path),
            format="movingai",
            licence=licence,
            note=f"S (swamp) {swamp}, W (water) {water}",
        ),
    )


def write_movingai_map(grid: GridMap, path: str | os.PathLike) -> None:
    """Write ``grid`` as a Moving AI ``.map`` file (``.`` free, ``@`` blocked, LF endings).

    Reading the file back with :func:`load_movingai_map` gives the same occupancy exactly.
    """
    occ = np.asarray(grid.occupancy, dtype=bool)
    table = np.array([ord("."), ord("@")], dtype=np.uint8)
    body = "\n".join(table[row.astype(np.uint8)].tobytes().decode("ascii") for row in occ)
    header = f"type octile\nheight {occ.shape[0]}\nwidth {occ.shape[1]}\nmap\n"
    Path(path).write_text(header + body + "\n", encoding="ascii", newline="\n")


def load_scenarios(path: str | os.PathLike, grid: GridMap | None = None) -> list[Scenario]:
    """Read a Moving AI ``.scen`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The scenario file.
    grid : GridMap, optional
        The map the scenarios are for. When given, every line must name it (by base name of the
        file it was loaded from), declare its width and height, and have its start and goal on it.

    Returns
    -------
    list of Scenario
        In file order.

    Raises
    ------
    MapFormatError
        For a missing or unknown version line, a line without nine fields, non-numeric fields,
        a negative or non-finite length, coordinates outside the declared size, or (with
        ``grid``) a line that names another map or declares another size; for a file that is
        not a regular file or has more than :data:`MAX_SCEN_BYTES` bytes.
    """
    path = Path(path)
    lines = _decode_lines(path, read_capped(path, MAX_SCEN_BYTES, "scenario file"))
    if not lines:
        raise MapFormatError(path, "empty file: expected 'version 1' on the first line")
    if not re.fullmatch(r"version\s+1(\.0+)?\s*", lines[0]):
        raise MapFormatError(
            path, f"expected 'version 1' on the first line, got {lines[0][:40]!r}", line=1
        )
    expected_map = _map_file_name(grid) if grid is not None else None
    scenarios = []
    for lineno, text in enumerate(lines[1:], start=2):
        if not text.strip():
            continue
        scenario = _parse_scenario(path, lineno, text)
        if grid is not None:
            _check_against_grid(path, scenario, grid, expected_map)
        scenarios.append(scenario)
    return scenarios


def _map_file_name(grid: GridMap) -> str:
    return Path(grid.provenance.source).name if grid.provenance.format == "movingai" else ""


def _check_against_grid(path: Path, sc: Scenario, grid: GridMap, expected_map: str | None) -> None:
    named = _base_name(sc.map_name)
    if expected_map and named != expected_map:
        raise MapFormatError(
            path, f"scenario is for map {short_repr(named)}, not {expected_map!r}", line=sc.line
        )
    if (sc.width, sc.height) != (grid.width, grid.height):
        raise MapFormatError(
            path,
            f"scenario declares a {sc.width}x{sc.height} map, but {grid.name!r} is "
            f"{grid.width}x{grid.height} (width x height)",
            line=sc.line,
        )


def _base_name(field: str) -> str:
    # The map field may be a POSIX or a Windows path; only its last part names the map.
    return PureWindowsPath(PurePosixPath(field).name).name


def _parse_scenario(path: Path, lineno: int, text: str) -> Scenario:
    fields = text.split("\t")
    if len(fields) != 9:
        fields = text.split()
    if len(fields) != 9:
        raise MapFormatError(
            path,
            "expected 9 fields 'bucket map width height start_x start_y goal_x goal_y "
            f"optimal_length', found {len(fields)}",
            line=lineno,
        )
    bucket_s, map_name, *numbers = (f.strip() for f in fields)
    names = ("bucket", "width", "height", "start_x", "start_y", "goal_x", "goal_y")
    try:
        ints = [int(v) for v in (bucket_s, *numbers[:6])]
    except ValueError:
        bad = next(
            n for n, v in zip(names, (bucket_s, *numbers[:6]), strict=True) if not _is_int(v)
        )
        raise MapFormatError(path, f"field {bad} must be a whole number", line=lineno) from None
    try:
        length = float(numbers[6])
    except ValueError:
        raise MapFormatError(path, "field optimal_length must be a number", line=lineno) from None
    if not math.isfinite(length) or length < 0:
        raise MapFormatError(
            path,
            f"optimal_length must be a finite number >= 0, got {short_repr(numbers[6])}",
            line=lineno,
        )
    bucket, width, height, sx, sy, gx, gy = ints
    if width <= 0 or height <= 0:
        raise MapFormatError(path, f"map size {width}x{height} must be positive", line=lineno)
    for label, (x, y) in (("start", (sx, sy)), ("goal", (gx, gy))):
        if not (0 <= x < width and 0 <= y < height):
            raise MapFormatError(
                path, f"{label} ({x}, {y}) is outside the {width}x{height} map", line=lineno
            )
    return Scenario(
        start=(sx, sy),
        goal=(gx, gy),
        optimal_length=length,
        bucket=bucket,
        map_name=map_name,
        width=width,
        height=height,
        line=lineno,
        name=f"{path.name}:{lineno}",
    )


def _is_int(text: str) -> bool:
    try:
        int(text)
    except ValueError:
        return False
    return True


def _read_map_lines(path: Path) -> tuple[list[str], int, int, int, int | None]:
    """Read a ``.map`` file, no further than its header's size allows.

    Returns the complete lines read, the height and width, the index of the first map row and,
    when the file goes on past what its map can need, the 1-based line where it is cut (that
    line is not among the lines returned).
    """
    with open_regular_file(path) as file:
        head = read_bytes(file, MAP_HEADER_BYTES, path)
        if not head:
            raise MapFormatError(path, "empty file: expected a Moving AI .map header")
        header = _decode_lines(path, head)
        complete = len(head) < MAP_HEADER_BYTES
        if not complete and not head.endswith(b"\n"):
            header.pop()  # cut by the read: not a header line
        height, width, first_row = _parse_map_header(path, header, complete)
        check_cell_count(height, width, path)
        # The byte offset of the first map row (one past the end when the file ends at 'map').
        body = sum(len(line) + 1 for line in head.split(b"\n", first_row)[:first_row])
        # A row is its characters and a line end (CRLF at most).
        limit = body + height * (width + 2) + MAP_SLACK_BYTES
        data = head + read_bytes(file, max(0, limit + 1 - len(head)), path)
    if len(data) <= limit:
        return _decode_lines(path, data), height, width, first_row, None
    data = data[:limit]
    lines = _decode_lines(path, data)
    if not data.endswith(b"\n"):
        lines.pop()  # the line the limit cuts
    return lines, height, width, first_row, data.count(b"\n") + 1


def _decode_lines(path: Path, data: bytes) -> list[str]:
    """The lines of ASCII ``data`` without their LF or CRLF endings."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise MapFormatError(path, f"non-ASCII byte 0x{data[exc.start]:02x}", line=line) from None
    lines = [line.removesuffix("\r") for line in text.split("\n")]
    if lines[-1] == "":
        lines.pop()  # what follows the final newline is not a line
    return lines


def _check_after_rows(path: Path, lines: list[str], first_row: int, height: int) -> None:
    """Refuse text on the lines after the ``height`` map rows."""
    end = first_row + height
    for extra, text in enumerate(lines[end:], start=end + 1):
        if text.strip():
            raise MapFormatError(
                path, f"unexpected text after the {height} map rows: {text[:40]!r}", line=extra
            )


def _parse_map_header(path: Path, lines: list[str], complete: bool) -> tuple[int, int, int]:
    """Return ``(height, width, index of the first map row)``; ``complete`` is whether
    ``lines`` run to the end of the file."""
    values: dict[str, str] = {}
    for index, text in enumerate(lines):
        lineno = index + 1
        if text.strip() == "map":
            missing = [k for k in ("type", "height", "width") if k not in values]
            if missing:
                raise MapFormatError(
                    path, f"header has no '{missing[0]}' line before 'map'", line=lineno
                )
            break
        if not text.strip():
            continue  # blank lines carry nothing; tolerated like trailing ones
        match = _HEADER_LINE.match(text.strip())
        if match is None:
            raise MapFormatError(
                path,
                f"expected a header line 'type octile', 'height H', 'width W' or 'map', "
                f"got {text[:40]!r}",
                line=lineno,
            )
        key, value = match.groups()
        if key in values:
            raise MapFormatError(path, f"header line '{key}' appears twice", line=lineno)
        if key == "type" and value != "octile":
            raise MapFormatError(
                path, f"map type must be 'octile', got {short_repr(value)}", line=lineno
            )
        if key in ("height", "width") and not (value.isdigit() and int(value) > 0):
            raise MapFormatError(
                path, f"{key} must be a positive whole number, got {short_repr(value)}", line=lineno
            )
        values[key] = value
    else:
        if not complete:
            raise MapFormatError(
                path,
                f"no 'map' line in the first {MAP_HEADER_BYTES:,} bytes: not a Moving AI .map file",
            )
        raise MapFormatError(path, "no 'map' line: not a Moving AI .map file", line=len(lines))
    return int(values["height"]), int(values["width"]), index + 1
