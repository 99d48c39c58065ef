"""The cells an Open-RMF door blocks when it closes, by the door's name.

The hotel levels are loaded with their doors open (:func:`maps.rmf.load_rmf_level`); the
loader rasterises a closed door like a wall of the wall thickness. A door's cells are those
that the level loaded with ``doors="closed"`` blocks and the level as the experiment loads it
does not, and whose square overlaps that door's footprint: its segment between its two
vertices, one wall thickness wide and reaching half a thickness past each end, as the loader
draws it. The names and vertices are the building file's (``doors: [v1, v2, {name: ...}]``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import shapely

import maps
from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.rmf import RMF_WALL_THICKNESS_M, is_rmf_building_yaml, rmf_level_frame
from maps.yamlfile import read_yaml_mapping
from study.units import load_run_map


def building_of(map_name: str, options: Mapping[str, Any]) -> tuple[Path, str, dict] | None:
    """The building file, level and loader options of a map, or ``None`` if it is not an
    Open-RMF level."""
    if map_name in maps.catalog_names():
        entry = maps.entry(map_name)
        path, merged = entry.path, {**entry.options, **options}
    else:
        path, merged = Path(map_name), dict(options)
    try:
        data = read_yaml_mapping(path)
    except (MapFormatError, OSError):
        return None
    if not is_rmf_building_yaml(data) or "level" not in merged:
        return None
    return path, str(merged["level"]), merged


def door_segments(path: Path, level: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each door of ``level`` by name: its two vertices in RMF's world frame (metres)."""
    node = read_yaml_mapping(path)["levels"][level]
    frame = rmf_level_frame(path, level)
    vertices = node.get("vertices") or []
    found = {}
    for door in node.get("doors") or []:
        name = (door[2].get("name") or [None, None])[1] if len(door) > 2 else None
        if isinstance(name, str):
            ends = [np.array(frame.to_world(*vertices[i][:2])) for i in door[:2]]
            found[name] = (ends[0], ends[1])
    return found


def door_cells(
    grid: GridMap,
    map_name: str,
    options: Mapping[str, Any],
    resolution_m: float | None,
    door: str,
) -> np.ndarray:
    """The cells ``(x, y)`` of ``grid`` (the level as the experiment loads it) that the
    closed door ``door`` blocks.

    Raises
    ------
    KeyError
        ``door`` is not a door of the level; the message lists the level's doors.
    ValueError
        The map is not an Open-RMF level.
    """
    building = building_of(map_name, options)
    if building is None:
        raise ValueError(f"{map_name} is not an Open-RMF level: it has no doors")
    path, level, merged = building
    segments = door_segments(path, level)
    if door not in segments:
        raise KeyError(f"{door!r} is not a door of level {level}; doors: {', '.join(segments)}")
    closed = load_run_map(map_name, {**options, "doors": "closed"}, resolution_m)
    ys, xs = np.nonzero(closed.occupancy & ~grid.occupancy)
    thickness = float(merged.get("wall_thickness_m", RMF_WALL_THICKNESS_M))
    a, b = segments[door]
    footprint = shapely.LineString([a, b]).buffer(thickness / 2, cap_style="square")
    cx, cy = grid.cell_to_world(xs, ys)
    h = grid.resolution_m / 2
    squares = shapely.box(cx - h, cy - h, cx + h, cy + h)
    overlap = shapely.intersects(squares, footprint) & ~shapely.touches(squares, footprint)
    return np.column_stack([xs[overlap], ys[overlap]]).astype(np.int64)
