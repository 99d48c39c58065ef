"""Hand-drawn grid maps: a small YAML format with the grid as text and its queries.

The project uses it for maps that exist only as drawings, such as the reconstructions of the
paper's 10×10, 20×20 and 50×50 maps. A file looks like this::

    # Comments explain where the map comes from.
    name: paper-10x10
    description: what the map shows
    resolution_m: 0.5          # metres per cell (optional, default 1)
    licence: BSD-3-Clause      # optional
    note: a reconstruction ... # optional, recorded in the map's provenance
    grid: |                    # one line per row, row 0 at the top: '.' free, '#' blocked
      ....#.....
      ....#.....
    queries:                   # optional: named start/goal pairs as [x, y] cells
      - {name: paper, start: [0, 9], goal: [9, 0]}

Every row must have the same width; any character other than ``.`` and ``#`` is an error, and
each query's start and goal must be free cells on the map.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.limits import check_cell_count
from maps.movingai import Scenario
from maps.yamlfile import read_yaml_mapping, short_repr

_ALLOWED_KEYS = {"name", "description", "resolution_m", "licence", "note", "grid", "queries"}


def is_grid_yaml(data: dict[str, Any]) -> bool:
    """Whether a parsed YAML mapping is a hand-drawn grid map (it has a ``grid`` key)."""
    return "grid" in data


def load_grid_yaml(path: str | os.PathLike, *, name: str | None = None) -> GridMap:
    """Read a hand-drawn grid map.

    Parameters
    ----------
    path : str or os.PathLike
        The YAML file.
    name : str, optional
        Overrides the file's ``name`` (by default that, or the file name's stem).

    Raises
    ------
    MapFormatError
        For unknown keys, a missing or empty grid, ragged rows, unknown characters or a bad
        resolution; the message names the key or the grid row.
    """
    path = Path(path)
    data = read_yaml_mapping(path)
    occupancy = _parse_grid(path, data)
    resolution = _resolution(path, data)
    _parse_queries(path, data, occupancy)
    return GridMap(
        occupancy,
        resolution_m=resolution,
        name=name or _text(path, data.get("name"), "name") or path.stem,
        provenance=Provenance(
            source=str(path),
            format="gridyaml",
            licence=_text(path, data.get("licence", ""), "licence"),
            note=_text(path, data.get("note", ""), "note"),
        ),
    )


def load_grid_yaml_queries(path: str | os.PathLike) -> list[Scenario]:
    """The named queries of a hand-drawn grid map, as :class:`~maps.movingai.Scenario` objects.

    ``optimal_length`` is ``None``: the file states none (a planner, not the file, computes it).
    """
    path = Path(path)
    data = read_yaml_mapping(path)
    return _parse_queries(path, data, _parse_grid(path, data))


def _parse_grid(path: Path, data: dict[str, Any]) -> np.ndarray:
    unknown = sorted(set(map(str, data)) - _ALLOWED_KEYS)
    if unknown:
        raise MapFormatError(
            path,
            f"unknown key {short_repr(unknown[0])}; expected keys: "
            f"{', '.join(sorted(_ALLOWED_KEYS))}",
        )
    text = data.get("grid")
    if not isinstance(text, str) or not text.strip():
        raise MapFormatError(path, "key 'grid' must be a non-empty block of text rows")
    rows = [row.strip() for row in text.strip("\n").split("\n")]
    width = len(rows[0])
    check_cell_count(len(rows), width, path)
    for y, row in enumerate(rows):
        if len(row) != width:
            raise MapFormatError(
                path, f"grid row {y} has {len(row)} cells, expected {width} like row 0"
            )
        bad = set(row) - {".", "#"}
        if bad:
            col = min(row.index(c) for c in bad)
            raise MapFormatError(
                path, f"grid row {y}, column {col}: {row[col]!r} is not '.' (free) or '#' (blocked)"
            )
    return np.array([[c == "#" for c in row] for row in rows], dtype=bool)


def _text(path: Path, value: Any, where: str) -> str:
    """A text field: a scalar, as text (a list or mapping is a mistake, and could be huge)."""
    if isinstance(value, (list, dict)):
        raise MapFormatError(path, f"{where} must be text, got a {type(value).__name__}")
    return "" if value is None else str(value)


def _resolution(path: Path, data: dict[str, Any]) -> float:
    value = data.get("resolution_m", 1.0)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MapFormatError(path, f"resolution_m must be a number, got {short_repr(value)}")
    if not math.isfinite(value) or value <= 0:
        raise MapFormatError(path, f"resolution_m must be positive, got {short_repr(value)}")
    return float(value)


def _parse_queries(path: Path, data: dict[str, Any], occupancy: np.ndarray) -> list[Scenario]:
    queries = data.get("queries", [])
    if not isinstance(queries, list):
        raise MapFormatError(path, "key 'queries' must be a list of {name, start, goal}")
    height, width = occupancy.shape
    result = []
    for index, query in enumerate(queries):
        where = f"queries[{index}]"
        if not isinstance(query, dict) or set(query) != {"name", "start", "goal"}:
            raise MapFormatError(path, f"{where} must have exactly the keys name, start and goal")
        cells = []
        for key in ("start", "goal"):
            cell = query[key]
            if (
                not isinstance(cell, list)
                or len(cell) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in cell)
            ):
                raise MapFormatError(path, f"{where}.{key} must be [x, y] whole numbers")
            x, y = cell
            if not (0 <= x < width and 0 <= y < height) or occupancy[y, x]:
                raise MapFormatError(
                    path, f"{where}.{key} ({x}, {y}) is not a free cell of the {width}x{height} map"
                )
            cells.append((x, y))
        result.append(
            Scenario(
                start=cells[0],
                goal=cells[1],
                map_name=path.name,
                width=width,
                height=height,
                name=_text(path, query["name"], f"{where}.name"),
            )
        )
    return result
