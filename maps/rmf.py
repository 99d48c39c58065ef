"""Rasterising one level of an Open-RMF building map (``*.building.yaml``) into a :class:`GridMap`.

An Open-RMF building file is what ``traffic-editor`` saves and ``rmf_building_map_tools`` turns
into a simulation world. Its geometry is interpreted here as ``rmf_building_map_tools`` does
(``building.py``, ``level.py``, ``transform.py``, ``wall.py``, ``lift.py``, ``floor.py``):

Fields read
-----------
``levels``
    A mapping from level name to level. ``reference_level_name`` names the reference level;
    without it the first level in the file is the reference, as in RMF.
``coordinate_system``
    Only ``reference_image`` (the default) is supported: vertices are pixels of the level's
    floor-plan drawing, ``x`` to the right and ``y`` *down*.
``vertices``
    ``[x, y, z, name, params]`` per vertex; only ``x`` and ``y`` are used.
``measurements``
    ``[v1, v2, {distance: [3, metres]}]``. The reference level's scale (metres per pixel) is
    the *mean over its measurements* of ``distance / length in pixels``.
``fiducials``
    ``[x, y, name]``. Every other level is placed in the reference level's frame from the
    fiducials it shares (by name) with the reference level, as RMF does: its rotation is the
    circular mean of the bearing differences, its scale the reference scale divided by the mean
    ratio of fiducial distances, its translation the mean residual. So a non-reference level's
    own measurements are *not* used when it shares two or more fiducials with the reference
    level. RMF leaves a level with fewer shared fiducials in pixel units; here such a level
    falls back to its own measurements (not rotated or moved), with a warning in the log.
``walls``
    ``[v1, v2, params]``. A wall's footprint is RMF's: a rectangle ``wall_thickness_m`` wide
    around the segment, reaching half a thickness past each end (so walls meeting at a vertex
    overlap and leave no gap). RMF builds every wall 0.1 m thick, which is the default here.
``doors``
    ``[v1, v2, {name, type, ...}]``, a door filling the gap between two walls.
``floors`` and ``holes``
    ``{vertices: [indices], parameters: ...}`` polygons; a level's floor is the union of its
    floor polygons minus its holes (polygons with fewer than three vertices have no area, as
    in RMF).
``lifts``
    Building-wide: cabin centre ``x, y`` in the pixels of ``reference_floor_name`` (default:
    the reference level), ``width`` (along the cabin's x axis) and ``depth`` in metres, ``yaw``
    in radians, ``lowest_floor``/``highest_floor`` and ``level_doors`` (the levels the cabin
    opens on). As in RMF, a lift with any ``level_doors`` occupies a shaft on every level whose
    elevation lies between its lowest and highest floor; the shaft is the cabin plus a 0.05 m
    gap on each side.
``models``
    Furniture and other models carry no size in the file (only a model name and a pose), so
    they are left out: the grid holds walls, doors, floors and lifts only.

World frame
-----------
RMF's: metres, ``x`` right, ``y`` up. A reference-image vertex ``(px, py)`` becomes
``R · (px, -py) · scale + t`` (the ``y`` flip, then the level's rotation, scale and
translation; on the reference level ``R`` is the identity and ``t`` zero). The grid covers the
bounding box of the level's wall, door and floor vertices plus ``margin_m`` on every side, so
``origin_m`` is that box's lower-left corner and ``GridMap.cell_to_world`` of the cell under a
vertex returns that vertex's RMF coordinates to within half a cell.

Policies
--------
Walls
    Every cell whose square overlaps a wall's footprint is blocked (an exact rectangle–square
    test, so a diagonal wall leaves no diagonal gap). A zero thickness makes a wall a line that
    blocks every cell it touches, corners included.
Doors
    ``"open"``: the door's footprint (its segment, one wall thickness wide) counts as floor so
    the doorway is passable even where it straddles the edge of a floor polygon; walls drawn
    across it still block. (At an outer door this adds a dead-end strip half a wall thickness
    deep outside the building.) ``"closed"``: each door segment is rasterised like a wall, with
    the wall thickness rather than RMF's 0.03 m door panel, so a closed doorway is as tight as
    the wall around it.
Outside the floors
    A cell belongs to the floor when its centre lies inside a floor polygon (and not in a
    hole). ``outside="blocked"`` blocks every other cell, the ``margin_m`` border included: a
    robot does not drive out of the building. Cells inside a floor polygon are floor wherever
    they lie, also beyond the outer walls (a terrace drawn as floor is ground a robot may use).
    ``outside="free"`` leaves the cells off the floors free.
Lifts
    ``lifts="blocked"`` blocks every cell overlapping a shaft on the levels it spans (the study
    plans within one level). ``lifts="free"`` makes the shaft floor on the levels the cabin
    opens on; on levels it only passes through it stays blocked.
"""

from __future__ import annotations

import logging
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.limits import check_cell_count, open_regular_file, read_bytes, read_capped
from maps.yamlfile import read_yaml_mapping, short_list, short_repr

logger = logging.getLogger(__name__)

#: RMF builds every wall this thick (``rmf_building_map_tools/building_map/wall.py``).
RMF_WALL_THICKNESS_M = 0.1
#: RMF's gap between a lift cabin and its shaft on each side (``lift.py``).
RMF_LIFT_GAP_M = 0.05

DOOR_POLICIES = ("open", "closed")
OUTSIDE_POLICIES = ("blocked", "free")
LIFT_POLICIES = ("blocked", "free")

# A ROS package.xml is a few kilobytes; the licence is not looked for in a larger file.
_PACKAGE_XML_BYTES = 2**20

# Tolerance, in cell units, of the rectangle–square overlap test: far below any real geometry
# and far above the rounding error of coordinates of a few thousand cells.
_EPS = 1e-9


@dataclass(frozen=True)
class RmfLevelFrame:
    """How a level's drawing pixels map into RMF's metric world frame.

    A pixel ``(px, py)`` (``y`` down) goes to ``R(rotation_rad) · (px, -py) · scale + t``.

    Parameters
    ----------
    level : str
        The level's name.
    scale_m_per_px : float
        Metres per drawing pixel.
    rotation_rad : float
        Rotation of the level's drawing into the reference level's frame.
    translation_m : tuple of float
        ``t``, in metres.
    method : str
        Where the scale came from: its own measurements or fiducials shared with the
        reference level.
    """

    level: str
    scale_m_per_px: float
    rotation_rad: float
    translation_m: tuple[float, float]
    method: str

    def to_world(self, px, py):
        """RMF metric coordinates of drawing pixel ``(px, py)``; arrays are accepted."""
        x = np.asarray(px, dtype=float)
        y = -np.asarray(py, dtype=float)
        c, s = math.cos(self.rotation_rad), math.sin(self.rotation_rad)
        wx = (c * x - s * y) * self.scale_m_per_px + self.translation_m[0]
        wy = (s * x + c * y) * self.scale_m_per_px + self.translation_m[1]
        if np.ndim(wx) == 0:
            return (float(wx), float(wy))
        return wx, wy


def is_rmf_building_yaml(data: Any) -> bool:
    """Whether parsed YAML looks like an Open-RMF building file (it has a ``levels`` mapping).

    A ROS ``map_server`` description has an ``image`` key and no ``levels``.

    Examples
    --------
    >>> is_rmf_building_yaml({"levels": {"L1": {}}}), is_rmf_building_yaml({"image": "m.pgm"})
    (True, False)
    """
    return isinstance(data, dict) and isinstance(data.get("levels"), dict)


def rmf_levels(path: str | os.PathLike) -> list[str]:
    """The names of the levels in an Open-RMF building file, in file order.

    Raises
    ------
    MapFormatError
        If the file is not a readable building file.
    """
    return list(_Building(path).levels)


def rmf_level_frame(path: str | os.PathLike, level: str) -> RmfLevelFrame:
    """The pixel-to-metre transform RMF applies to ``level`` of the building file at ``path``.

    Raises
    ------
    MapFormatError
        If the file is malformed, ``level`` is unknown, or no scale can be found.
    """
    building = _Building(path)
    return building.frame(building.level_name(level))


def load_rmf_level(
    path: str | os.PathLike,
    level: str,
    *,
    resolution_m: float = 0.05,
    wall_thickness_m: float = RMF_WALL_THICKNESS_M,
    doors: str = "open",
    outside: str = "blocked",
    lifts: str = "blocked",
    margin_m: float = 0.25,
    name: str | None = None,
    licence: str | None = None,
) -> GridMap:
    """Rasterise one level of an Open-RMF ``*.building.yaml`` file into an occupancy grid.

    See the module documentation for how each field is read and for every policy.

    Parameters
    ----------
    path : str or os.PathLike
        The building file.
    level : str
        The level's name, one of :func:`rmf_levels`.
    resolution_m : float
        Cell edge in metres.
    wall_thickness_m : float
        Thickness of every wall (and of a closed door); RMF's own 0.1 m by default.
    doors : {"open", "closed"}
        Whether doorways are passable.
    outside : {"blocked", "free"}
        What cells off the level's floor polygons are.
    lifts : {"blocked", "free"}
        Whether lift shafts are obstacles.
    margin_m : float
        Border added around the level's geometry, in metres; it keeps the outer walls (which
        reach half a thickness past their vertices) on the grid.
    name : str, optional
        Map name; ``"{building name}-{level}"`` by default.
    licence : str, optional
        Licence of the data; by default read from a ``LICENSE`` or ``package.xml`` beside the
        file where it names one plainly, else empty.

    Returns
    -------
    GridMap
        ``True`` where blocked, in RMF's metric world frame.

    Raises
    ------
    ValueError
        For a resolution that is not a positive finite number, a negative or non-finite wall
        thickness or margin, or an unknown policy.
    MapFormatError
        For a file that is not a well-formed building file, an unknown level, or a level whose
        scale cannot be found; :class:`maps.limits.MapTooLargeError` for a grid over the limit.

    Examples
    --------
    >>> from importlib.resources import files
    >>> hotel = files("maps") / "data" / "rmf_hotel" / "hotel.building.yaml"
    >>> grid = load_rmf_level(hotel, "L1", resolution_m=0.1)
    >>> grid.name, grid.provenance.format
    ('hotel-L1', 'rmf')
    """
    res = _positive(resolution_m, "resolution_m")
    thickness = _non_negative(wall_thickness_m, "wall_thickness_m")
    margin = _non_negative(margin_m, "margin_m")
    _choice(doors, "doors", DOOR_POLICIES)
    _choice(outside, "outside", OUTSIDE_POLICIES)
    _choice(lifts, "lifts", LIFT_POLICIES)

    building = _Building(path)
    level = building.level_name(level)
    frame = building.frame(level)
    verts_px = building.vertices(level)
    verts = np.column_stack(frame.to_world(verts_px[:, 0], verts_px[:, 1]))
    walls = building.edges(level, "walls")
    door_edges = building.edges(level, "doors")
    floors = building.polygons(level, "floors")
    holes = building.polygons(level, "holes")
    shafts = building.lift_shafts(level)

    used = sorted({i for edge in walls + door_edges for i in edge} | {i for p in floors for i in p})
    if not used:
        raise MapFormatError(
            building.path, f"level {short_repr(level)}: no walls, doors or floors to rasterise"
        )
    pts = verts[used]
    if not np.all(np.isfinite(pts)):
        raise MapFormatError(
            building.path, f"level {short_repr(level)}: vertex coordinates out of range"
        )
    lo = pts.min(axis=0) - margin
    hi = pts.max(axis=0) + margin
    extent = (hi - lo) / res
    if not np.all(np.isfinite(extent)):
        raise MapFormatError(
            building.path, f"level {short_repr(level)}: vertex coordinates out of range"
        )
    width = max(1, math.ceil(extent[0] - 1e-9))
    height = max(1, math.ceil(extent[1] - 1e-9))
    check_cell_count(height, width, building.path)
    raster = _Raster(height, width, res, (float(lo[0]), float(lo[1])))
    for lift, corners, _ in shafts:
        # Beyond 2**52 cells coordinates lose whole cells; such a lift is no real geometry.
        if not np.all(np.abs(raster.to_cells(corners)) < 2.0**52):
            raise MapFormatError(
                building.path, f"lift {short_repr(lift)}: position or size out of range"
            )

    floor = np.zeros((height, width), dtype=bool)
    for poly in floors:
        floor |= raster.polygon_centres(verts[poly])
    for poly in holes:
        floor &= ~raster.polygon_centres(verts[poly])
    if doors == "open":
        for a, b in door_edges:
            floor |= raster.polygon_centres(_segment_rectangle(verts[a], verts[b], thickness))

    occ = ~floor if outside == "blocked" else np.zeros((height, width), dtype=bool)
    for _, corners, opens_here in shafts:
        if lifts == "free" and opens_here:
            occ &= ~raster.polygon_centres(corners)
        else:
            raster.block_rectangle(occ, corners)
    blocking = walls + (door_edges if doors == "closed" else [])
    for a, b in blocking:
        raster.block_rectangle(occ, _segment_rectangle(verts[a], verts[b], thickness))

    note = (
        f"Open-RMF level {level} rasterised at {res:g} m: walls {thickness:g} m thick, "
        f"doors {doors}, outside the floors {outside}, lifts {lifts}, margin {margin:g} m; "
        f"scale {frame.scale_m_per_px:.6g} m/px from {frame.method}; "
        "furniture models left out (no size in the file)"
    )
    logger.debug("%s: %s", building.path, note)
    return GridMap(
        occ,
        resolution_m=res,
        origin_m=(raster.origin[0], raster.origin[1], 0.0),
        name=name if name is not None else f"{building.name}-{level}",
        provenance=Provenance(
            source=os.fspath(building.path),
            format="rmf",
            licence=licence if licence is not None else _folder_licence(building.path),
            note=note,
        ),
    )


# -- argument checks ---------------------------------------------------------------------------
def _positive(value: Any, what: str) -> float:
    number = _as_float(value)
    if number is None or number <= 0:
        raise ValueError(f"{what} must be a positive finite number, got {short_repr(value)}")
    return number


def _non_negative(value: Any, what: str) -> float:
    number = _as_float(value)
    if number is None or number < 0:
        raise ValueError(f"{what} must be a finite number >= 0, got {short_repr(value)}")
    return number


def _as_float(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) else None


def _choice(value: Any, what: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(
            f"{what} must be one of {', '.join(map(repr, choices))}, got {short_repr(value)}"
        )


# -- reading the file --------------------------------------------------------------------------
def _number(value: Any) -> float | None:
    """A finite YAML number (``int`` or ``float``, not ``bool``), else ``None``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    number = float(value)
    return number if math.isfinite(number) else None


class _Building:
    """A building file read and checked lazily, one level (and what it depends on) at a time."""

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        data = read_yaml_mapping(self.path)
        if not is_rmf_building_yaml(data):
            raise MapFormatError(
                self.path, "not an Open-RMF building file: expected a 'levels' mapping"
            )
        self.data = data
        self.levels: dict[str, Any] = {str(k): v for k, v in data["levels"].items()}
        if not self.levels:
            raise MapFormatError(self.path, "'levels' is empty: the building has no levels")
        for lname, node in self.levels.items():
            if not isinstance(node, dict):
                raise MapFormatError(self.path, f"level {short_repr(lname)}: expected a mapping")
        system = data.get("coordinate_system", "reference_image")
        if system != "reference_image":
            raise MapFormatError(
                self.path,
                f"coordinate_system {short_repr(system)} is not supported (only 'reference_image')",
            )
        ref = data.get("reference_level_name", next(iter(self.levels)))
        if str(ref) not in self.levels:
            raise MapFormatError(
                self.path,
                f"reference_level_name {short_repr(ref)} is not a level ({self._level_list()})",
            )
        self.reference = str(ref)
        title = data.get("building_name", data.get("name"))
        if isinstance(title, (list, dict)):
            raise MapFormatError(
                self.path, f"building_name must be text, got a {type(title).__name__}"
            )
        self.name = str(title) if title is not None else self.path.name.split(".")[0]
        self._frames: dict[str, RmfLevelFrame] = {}

    def _level_list(self) -> str:
        return "levels are " + short_list(self.levels)

    def level_name(self, level: Any) -> str:
        key = str(level)
        if key not in self.levels:
            raise MapFormatError(
                self.path, f"unknown level {short_repr(level)}: {self._level_list()}"
            )
        return key

    def _list(self, level: str, key: str) -> list:
        value = self.levels[level].get(key)
        if value is None:
            return []
        if not isinstance(value, list):
            raise MapFormatError(
                self.path,
                f"level {short_repr(level)}: '{key}' must be a list, found {type(value).__name__}",
            )
        return value

    def _fail(self, level: str, key: str, index: int, message: str) -> MapFormatError:
        return MapFormatError(self.path, f"level {short_repr(level)}: {key}[{index}]: {message}")

    def vertices(self, level: str) -> np.ndarray:
        """The level's vertices as an ``(N, 2)`` array of drawing pixels."""
        rows = []
        for i, vertex in enumerate(self._list(level, "vertices")):
            if not isinstance(vertex, list) or len(vertex) < 2:
                raise self._fail(level, "vertices", i, "expected [x, y, z, name, ...]")
            x, y = _number(vertex[0]), _number(vertex[1])
            if x is None or y is None:
                raise self._fail(
                    level,
                    "vertices",
                    i,
                    f"x and y must be finite numbers, got {short_repr(vertex[:2])}",
                )
            rows.append((x, y))
        return np.array(rows, dtype=float).reshape(-1, 2)

    def _index(self, level: str, key: str, i: int, value: Any, count: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < count:
            raise self._fail(
                level,
                key,
                i,
                f"vertex index {short_repr(value)} out of range (the level has {count})",
            )
        return value

    def edges(self, level: str, key: str) -> list[tuple[int, int]]:
        """``[v1, v2, params]`` entries of ``key`` (walls, doors, measurements) as index pairs."""
        count = len(self._list(level, "vertices"))
        pairs = []
        for i, edge in enumerate(self._list(level, key)):
            if not isinstance(edge, list) or len(edge) < 2:
                raise self._fail(level, key, i, "expected [v1, v2, {params}]")
            a = self._index(level, key, i, edge[0], count)
            b = self._index(level, key, i, edge[1], count)
            pairs.append((a, b))
        return pairs

    def polygons(self, level: str, key: str) -> list[list[int]]:
        """Vertex-index lists of ``key`` (floors, holes) with at least three vertices."""
        count = len(self._list(level, "vertices"))
        polys = []
        for i, entry in enumerate(self._list(level, key)):
            if not isinstance(entry, dict):
                raise self._fail(level, key, i, "expected a mapping with a 'vertices' list")
            indices = entry.get("vertices") or []
            if not isinstance(indices, list):
                raise self._fail(level, key, i, "'vertices' must be a list of vertex indices")
            poly = [self._index(level, key, i, v, count) for v in indices]
            if len(poly) >= 3:
                polys.append(poly)
        return polys

    def elevation(self, level: str) -> float:
        value = self.levels[level].get("elevation", 0.0)
        number = _number(value)
        if number is None:
            raise MapFormatError(
                self.path,
                f"level {short_repr(level)}: elevation must be a number, got {short_repr(value)}",
            )
        return number

    # -- scale and frame -----------------------------------------------------------------------
    def _measured_scale(self, level: str) -> float:
        verts = self.vertices(level)
        raw = self._list(level, "measurements")
        if not raw:
            raise MapFormatError(
                self.path,
                f"level {short_repr(level)} has no measurements, so its scale (metres per pixel) "
                "is unknown; add a measurement between two vertices",
            )
        ratios = []
        for i, (a, b) in enumerate(self.edges(level, "measurements")):
            entry = raw[i]
            params = entry[2] if len(entry) > 2 else None
            value = params.get("distance") if isinstance(params, dict) else None
            # RMF stores parameters as [type, value]; accept a bare number too.
            if isinstance(value, list) and len(value) == 2:
                value = value[1]
            distance = _number(value)
            if distance is None or distance <= 0:
                raise self._fail(
                    level,
                    "measurements",
                    i,
                    f"expected a positive distance in metres ({{distance: [3, metres]}}), "
                    f"got {short_repr(params)}",
                )
            length = float(np.hypot(*(verts[a] - verts[b])))
            if length <= 0:
                raise self._fail(
                    level, "measurements", i, "its two vertices coincide (zero length)"
                )
            if not math.isfinite(length):
                raise self._fail(level, "measurements", i, "its vertices are out of range")
            ratios.append(distance / length)
        scale = sum(ratios) / len(ratios)
        if not math.isfinite(scale) or scale <= 0:
            raise MapFormatError(
                self.path, f"level {short_repr(level)}: measurements give no usable scale"
            )
        return scale

    def _fiducials(self, level: str) -> dict[str, tuple[float, float]]:
        """Fiducials by name, in pixels with ``y`` flipped as RMF does."""
        found = {}
        for i, fid in enumerate(self._list(level, "fiducials")):
            if not isinstance(fid, list) or len(fid) < 3:
                raise self._fail(level, "fiducials", i, "expected [x, y, name]")
            x, y = _number(fid[0]), _number(fid[1])
            if x is None or y is None:
                raise self._fail(
                    level,
                    "fiducials",
                    i,
                    f"x and y must be finite numbers, got {short_repr(fid[:2])}",
                )
            found[str(fid[2])] = (x, -y)
        return found

    def frame(self, level: str) -> RmfLevelFrame:
        """The level's transform (cached: lifts need their reference floor's too)."""
        if level not in self._frames:
            self._frames[level] = self._compute_frame(level)
        return self._frames[level]

    def _compute_frame(self, level: str) -> RmfLevelFrame:
        if level == self.reference:
            return RmfLevelFrame(
                level, self._measured_scale(level), 0.0, (0.0, 0.0), "measurements"
            )
        ref_fids = self._fiducials(self.reference)
        own_fids = self._fiducials(level)
        pairs = [(ref_fids[n], own_fids[n]) for n in ref_fids if n in own_fids]
        if len(pairs) < 2:
            logger.warning(
                "%s: level %r shares fewer than two fiducials with the reference level %r; "
                "using its own measurements, not aligned to the reference level",
                self.path,
                level,
                self.reference,
            )
            return RmfLevelFrame(
                level, self._measured_scale(level), 0.0, (0.0, 0.0), "its own measurements"
            )
        ref_scale = self.frame(self.reference).scale_m_per_px
        sin_sum = cos_sum = ratio_sum = 0.0
        count = 0
        for i in range(len(pairs)):
            for j in range(i + 1, len(pairs)):
                (r0, t0), (r1, t1) = pairs[i], pairs[j]
                ref_d = math.hypot(r1[0] - r0[0], r1[1] - r0[1])
                own_d = math.hypot(t1[0] - t0[0], t1[1] - t0[1])
                if ref_d <= 0 or own_d <= 0 or not math.isfinite(ref_d * own_d):
                    raise MapFormatError(
                        self.path,
                        f"level {short_repr(level)}: two fiducials shared with "
                        f"{short_repr(self.reference)} coincide, so they give no scale (or lie "
                        "out of range)",
                    )
                turn = math.atan2(t1[1] - t0[1], t1[0] - t0[0]) - math.atan2(
                    r1[1] - r0[1], r1[0] - r0[0]
                )
                sin_sum += math.sin(turn)
                cos_sum += math.cos(turn)
                ratio_sum += own_d / ref_d
                count += 1
        rotation = -math.atan2(sin_sum, cos_sum)
        rel = ratio_sum / count  # the level's pixels per reference pixel
        c, s = math.cos(rotation), math.sin(rotation)
        tx = ty = 0.0
        for (rx, ry), (ox, oy) in pairs:
            tx += (c * ox - s * oy) / rel - rx
            ty += (s * ox + c * oy) / rel - ry
        tx *= -ref_scale / len(pairs)
        ty *= -ref_scale / len(pairs)
        frame = RmfLevelFrame(
            level,
            ref_scale / rel,
            rotation,
            (tx, ty),
            f"{len(pairs)} fiducials shared with reference level {self.reference}",
        )
        if not all(math.isfinite(v) for v in (frame.scale_m_per_px, tx, ty)):
            raise MapFormatError(
                self.path, f"level {short_repr(level)}: fiducials give no usable frame"
            )
        return frame

    # -- lifts ---------------------------------------------------------------------------------
    def _lift_floor_elevation(self, lift: str, node: dict, key: str, default: float) -> float:
        floor = node.get(key)
        if floor is None or floor == "":
            return default
        if str(floor) not in self.levels:
            raise MapFormatError(
                self.path,
                f"lift {short_repr(lift)}: {key} {short_repr(floor)} is not a level "
                f"({self._level_list()})",
            )
        return self.elevation(str(floor))

    def lift_shafts(self, level: str) -> list[tuple[str, np.ndarray, bool]]:
        """Lifts with a shaft on ``level``: name, metric corners, whether the cabin opens there."""
        lifts = self.data.get("lifts")
        if lifts is None:
            return []
        if not isinstance(lifts, dict):
            raise MapFormatError(self.path, "'lifts' must be a mapping from lift name to lift")
        here = self.elevation(level)
        shafts = []
        for lift, node in lifts.items():
            if not isinstance(node, dict):
                raise MapFormatError(self.path, f"lift {short_repr(lift)}: expected a mapping")
            dims = {}
            for key in ("x", "y", "width", "depth", "yaw"):
                dims[key] = _number(node.get(key))
                if dims[key] is None:
                    raise MapFormatError(
                        self.path,
                        f"lift {short_repr(lift)}: {key} must be a finite number, "
                        f"got {short_repr(node.get(key))}",
                    )
            if dims["width"] < 0 or dims["depth"] < 0:
                raise MapFormatError(
                    self.path, f"lift {short_repr(lift)}: width and depth must be >= 0"
                )
            level_doors = node.get("level_doors") or {}
            if not isinstance(level_doors, dict):
                raise MapFormatError(
                    self.path,
                    f"lift {short_repr(lift)}: level_doors must map level names to door lists",
                )
            low = self._lift_floor_elevation(lift, node, "lowest_floor", -math.inf)
            high = self._lift_floor_elevation(lift, node, "highest_floor", math.inf)
            # RMF ignores a lift that opens on no level; otherwise its shaft spans the range.
            if not level_doors or not low <= here <= high:
                continue
            ref = node.get("reference_floor_name", self.reference)
            if str(ref) not in self.levels:
                raise MapFormatError(
                    self.path,
                    f"lift {short_repr(lift)}: reference_floor_name {short_repr(ref)} is not a "
                    f"level ({self._level_list()})",
                )
            cx, cy = self.frame(str(ref)).to_world(dims["x"], dims["y"])
            half_w = dims["width"] / 2 + RMF_LIFT_GAP_M
            half_d = dims["depth"] / 2 + RMF_LIFT_GAP_M
            c, s = math.cos(dims["yaw"]), math.sin(dims["yaw"])
            local = np.array(
                [[-half_w, -half_d], [half_w, -half_d], [half_w, half_d], [-half_w, half_d]]
            )
            corners = np.column_stack(
                [cx + c * local[:, 0] - s * local[:, 1], cy + s * local[:, 0] + c * local[:, 1]]
            )
            if not np.all(np.isfinite(corners)):
                raise MapFormatError(self.path, f"lift {short_repr(lift)}: position out of range")
            opens_here = level in {str(k) for k in level_doors}
            shafts.append((str(lift), corners, opens_here))
        return shafts


def _folder_licence(path: Path) -> str:
    """A licence named plainly by a ``LICENSE`` file or ``package.xml`` beside ``path``."""
    folder = path.parent
    for fname in ("LICENSE", "LICENSE.txt", "LICENSE.md"):
        try:
            with open_regular_file(folder / fname) as file:
                head = read_bytes(file, 2000, folder / fname).decode("utf-8", errors="replace")
        except MapFormatError:
            continue  # no such file, or one that is not a plain file: it names no licence
        if "Apache License" in head and "Version 2.0" in head:
            return "Apache-2.0"
        if head.lstrip().startswith("MIT License"):
            return "MIT"
    try:
        data = read_capped(folder / "package.xml", _PACKAGE_XML_BYTES, "package.xml")
    except MapFormatError:
        return ""
    xml = data.decode("utf-8", errors="replace")
    names = [m.strip() for m in re.findall(r"<license>([^<]*)</license>", xml) if m.strip()]
    if len(names) == 1 and re.fullmatch(r"Apache(-| License | )2\.0", names[0]):
        return "Apache-2.0"
    return " AND ".join(names)


# -- rasterisation -----------------------------------------------------------------------------
def _segment_rectangle(a: np.ndarray, b: np.ndarray, thickness: float) -> np.ndarray:
    """Corners of RMF's wall footprint: ``thickness`` wide, reaching ``thickness/2`` past ends."""
    d = b - a
    length = float(np.hypot(*d))
    # A zero-length wall has RMF's heading 0 (atan2(0, 0)): a square of the thickness.
    u = d / length if length > 0 else np.array([1.0, 0.0])
    n = np.array([-u[1], u[0]])
    h = thickness / 2
    p, q = a - u * h, b + u * h
    return np.array([p - n * h, q - n * h, q + n * h, p + n * h])


class _Raster:
    """Cell-unit geometry of a grid: ``u`` is the column coordinate, ``v`` the row coordinate
    (growing downwards), and cell ``(x, y)`` is the square ``[x, x+1] × [y, y+1]``."""

    def __init__(self, height: int, width: int, resolution: float, origin: tuple[float, float]):
        self.height, self.width = height, width
        self.res = resolution
        self.origin = origin

    def to_cells(self, pts: np.ndarray) -> np.ndarray:
        u = (pts[:, 0] - self.origin[0]) / self.res
        v = self.height - (pts[:, 1] - self.origin[1]) / self.res
        return np.column_stack([u, v])

    def polygon_centres(self, pts: np.ndarray) -> np.ndarray:
        """Cells whose centre lies inside the polygon (even-odd rule).

        A centre on an edge counts for the polygon to its left along the row only, so polygons
        sharing an edge split the cells between them without gaps or double counting.
        """
        mask = np.zeros((self.height, self.width), dtype=bool)
        uv = self.to_cells(pts)
        j0 = max(0, math.ceil(uv[:, 1].min() - 0.5))
        j1 = min(self.height, math.ceil(uv[:, 1].max() - 0.5))
        i0 = max(0, math.ceil(uv[:, 0].min() - 0.5))
        i1 = min(self.width, math.floor(uv[:, 0].max() - 0.5) + 1)
        if j1 <= j0 or i1 <= i0:
            return mask
        rows_all, ks_all = [], []
        for (u1, v1), (u2, v2) in zip(uv, np.roll(uv, -1, axis=0), strict=True):
            if v1 == v2:
                continue
            lo, hi = min(v1, v2), max(v1, v2)
            rows = np.arange(max(j0, math.ceil(lo - 0.5)), min(j1, math.ceil(hi - 0.5)))
            if rows.size == 0:
                continue
            u = u1 + (rows + 0.5 - v1) * (u2 - u1) / (v2 - v1)
            # The crossing toggles every cell whose centre lies strictly to its right; crossings
            # off the window are clipped to its edges first, where they have the same effect.
            u = np.clip(u, i0 - 1, i1 + 1)
            k = np.clip(np.floor(u - 0.5).astype(np.int64) + 1 - i0, 0, i1 - i0)
            rows_all.append(rows - j0)
            ks_all.append(k)
        if not rows_all:
            return mask
        toggles = np.zeros((j1 - j0, i1 - i0 + 1), dtype=np.int64)
        np.add.at(toggles, (np.concatenate(rows_all), np.concatenate(ks_all)), 1)
        inside = (np.cumsum(toggles, axis=1)[:, :-1] & 1).astype(bool)
        mask[j0:j1, i0:i1] = inside
        return mask

    def block_rectangle(self, occ: np.ndarray, corners: np.ndarray) -> None:
        """Block every cell whose square overlaps the rectangle with these corners (in order).

        The test is exact (separating axes of the cell square and the rectangle). A rectangle of
        zero width is a segment and blocks the cells it touches, a mere corner included, so that
        it still leaves no diagonal gap.
        """
        uv = self.to_cells(corners)
        centre = uv.mean(axis=0)
        e1, e2 = uv[1] - uv[0], uv[3] - uv[0]
        half = np.array([np.hypot(*e1), np.hypot(*e2)]) / 2
        axes = [e / (2 * h) if h > 0 else None for e, h in zip((e1, e2), half, strict=True)]
        if axes[0] is None and axes[1] is None:
            axes = [np.array([1.0, 0.0]), np.array([0.0, 1.0])]
        elif axes[0] is None:
            axes[0] = np.array([axes[1][1], -axes[1][0]])
        elif axes[1] is None:
            axes[1] = np.array([-axes[0][1], axes[0][0]])
        degenerate = half.min() == 0
        tol = _EPS if degenerate else -_EPS
        ext = np.abs(axes[0]) * half[0] + np.abs(axes[1]) * half[1]  # half-extent on u and v
        # A window one cell wider than the bounding box; the tests below are the exact ones.
        i0 = max(0, math.floor(centre[0] - ext[0]) - 1)
        i1 = min(self.width, math.ceil(centre[0] + ext[0]) + 1)
        j0 = max(0, math.floor(centre[1] - ext[1]) - 1)
        j1 = min(self.height, math.ceil(centre[1] + ext[1]) + 1)
        if i1 <= i0 or j1 <= j0:
            return
        cu = np.arange(i0, i1) + 0.5 - centre[0]
        cv = np.arange(j0, j1) + 0.5 - centre[1]
        hit = (np.abs(cu)[None, :] < 0.5 + ext[0] + tol) & (
            np.abs(cv)[:, None] < 0.5 + ext[1] + tol
        )
        for axis, h in zip(axes, half, strict=True):
            reach = h + 0.5 * (abs(axis[0]) + abs(axis[1]))
            proj = cu[None, :] * axis[0] + cv[:, None] * axis[1]
            hit &= np.abs(proj) < reach + tol
        occ[j0:j1, i0:i1] |= hit
