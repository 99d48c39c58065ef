"""ROS ``map_server`` maps (a YAML description plus a PGM/PNG image), read as nav2 reads them.

The semantics follow nav2's ``nav2_map_server/src/map_io.cpp`` (``loadMapYaml`` and
``loadMapFromFile``) exactly; where this module is stricter, it says so.

YAML keys (read with PyYAML's safe loader only):

* ``image`` (required): the image file; a relative path is relative to the YAML file's folder.
* ``resolution`` (required): metres per cell.
* ``origin`` (required): ``[x, y, yaw]``, exactly three numbers, the world pose of the image's
  *lower-left* corner.
* ``negate`` (required; nav2 has no default and refuses a file without it): ``0``/``1`` or a
  boolean.
* ``occupied_thresh`` and ``free_thresh`` (both required; nav2 has no defaults when loading).
* ``mode`` (optional, ``trinary`` when absent): ``trinary``, ``scale`` or ``raw``, in any letter
  case as nav2 lowercases it.

Beyond a non-empty ``image`` and a three-element ``origin``, nav2 checks no value when loading.
This module also requires an ``image`` name of at most 4,096 characters (``PATH_MAX``), a
finite ``resolution > 0``, a finite origin,
``0 <= free_thresh <= occupied_thresh <= 1`` (strictly ``free_thresh < occupied_thresh`` in
``scale`` mode, where nav2 would divide by zero), and ``negate`` in ``{0, 1, false, true}``
(nav2 takes any non-zero integer as true). A number written in a form that YAML 1.1 reads as a
string but yaml-cpp as a number (``5e-2``, ``"0.05"``) is accepted, as nav2 accepts it. Any
other key is ignored, as in nav2.

Pixel to occupancy value (nav2's ``nav_msgs/OccupancyGrid`` values: ``-1`` unknown, ``0``..``100``):

1. ``shade`` in ``[0, 1]`` is the mean of the red, green and blue channels over 255. In
   ``trinary`` mode only, an image with an alpha channel has the alpha (255 = opaque) averaged
   in as a fourth channel, so even opaque pixels come out lighter than their colour.
2. ``occ = shade`` if ``negate`` else ``1 - shade``.
3. ``trinary``: ``100`` if ``occupied_thresh < occ``, else ``0`` if ``occ < free_thresh``, else
   ``-1``. Both comparisons are *strict*: a pixel exactly at a threshold is unknown.
4. ``scale``: ``-1`` where the pixel is not fully opaque; otherwise ``100`` / ``0`` by the same
   strict comparisons, and in between ``rint((occ - free) / (occupied - free) * 100)``.
5. ``raw``: ``round(shade * 255)`` (halves away from zero) if it lies in ``0..100``, else ``-1``.
   nav2 uses ``shade`` here, not ``occ``: ``negate``, the thresholds and alpha have no effect.

nav2 stores the grid bottom row first; :func:`read_ros_occupancy` returns it in the project's
orientation instead (row 0 is the image's top row), so ``values[::-1].ravel()`` is nav2's
``OccupancyGrid.data``. :class:`~maps.grid.GridMap` already puts ``origin_m`` at the lower-left
corner, so no other change of frame is needed.

For planning, :func:`load_ros_map` blocks a cell whose value is at least the lethal threshold,
``100`` by default as in nav2's costmap (``lethal_cost_threshold``; ``StaticLayer::interpretValue``
makes ``value >= lethal_threshold`` lethal). Unknown cells are **blocked** by default: an unknown
cell is unmapped space or lies outside the building, and a robot must not plan through it.
(nav2's costmap default, ``track_unknown_space: false``, turns them into free space instead;
``unknown="free"`` reproduces that.)

The thresholds matter on the shipped maps. The grey ``205`` pixels that mapping tools write for
unexplored space have ``occ = 1 - 205/255 = 0.19608``. Most files set ``free_thresh: 0.196``, just
below that, so the grey is unknown; ``aws_hospital/hospital.yaml`` and ``nav2_bringup/depot.yaml``
set ``free_thresh: 0.25``, which makes it **free** under nav2's rules: 119,064 of the hospital's
618,084 pixels (19.3 %) and 8,894 of the depot's 185,428 (4.8 %). Most of the hospital's grey
(93,828 pixels) surrounds the building and touches its free interior along 787 pixels, so there
the free space reaches past the outer walls; the depot's grey mostly fills enclosed blocks in the
hall and touches the interior at 3 pixels.
"""

from __future__ import annotations

import logging
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.imagefile import read_image_channels
from maps.yamlfile import read_yaml_mapping, short_repr

logger = logging.getLogger(__name__)

#: nav2's ``OccupancyGrid`` values (``nav2_util/occ_grid_values.hpp``).
OCC_GRID_UNKNOWN = -1
OCC_GRID_FREE = 0
OCC_GRID_OCCUPIED = 100

#: The map modes nav2 knows, the first being its default.
MODES = ("trinary", "scale", "raw")

#: What :func:`load_ros_map` may do with unknown cells.
UNKNOWN_POLICIES = ("blocked", "free")

#: nav2 costmap's default ``lethal_cost_threshold``.
DEFAULT_LETHAL_THRESHOLD = 100

# The longest path Linux opens (PATH_MAX): a longer 'image' cannot name a file.
_MAX_PATH_CHARS = 4096

# A decimal number as yaml-cpp reads one; YAML 1.1 (PyYAML) leaves "5e-2" or "1.0e3" a string.
_DECIMAL = re.compile(r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?")


@dataclass(frozen=True)
class RosMapMeta:
    """The checked contents of a ROS map YAML file.

    Parameters
    ----------
    yaml_path : pathlib.Path
        The YAML file.
    image_path : pathlib.Path
        The image it names, resolved against the YAML file's folder when relative.
    resolution_m : float
        Metres per cell.
    origin_m : tuple of float
        ``(x, y, yaw)`` of the image's lower-left corner in the world frame.
    negate : bool
        Whether light pixels are occupied.
    occupied_thresh, free_thresh : float
        nav2's thresholds on ``occ`` in ``[0, 1]``.
    mode : str
        ``"trinary"``, ``"scale"`` or ``"raw"``.
    """

    yaml_path: Path
    image_path: Path
    resolution_m: float
    origin_m: tuple[float, float, float]
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str


def is_ros_map_yaml(data: Any) -> bool:
    """Whether parsed YAML looks like a ROS map description (a mapping with an ``image`` key).

    Lets a generic ``.yaml`` reader tell a ROS map from, for example, an Open-RMF building
    file, whose top level has no ``image``.

    Parameters
    ----------
    data : object
        The parsed top level of a YAML file.

    Examples
    --------
    >>> is_ros_map_yaml({"image": "map.pgm", "resolution": 0.05})
    True
    >>> is_ros_map_yaml({"levels": {}})
    False
    """
    return isinstance(data, Mapping) and "image" in data


def read_ros_map_yaml(yaml_path: str | os.PathLike) -> RosMapMeta:
    """Read and check a ROS map YAML file, as nav2's ``loadMapYaml`` does (plus range checks).

    Parameters
    ----------
    yaml_path : str or os.PathLike
        The map's YAML file.

    Returns
    -------
    RosMapMeta
        The checked values; the image is not opened.

    Raises
    ------
    MapFormatError
        If the file is not a YAML mapping, or a key is missing, of the wrong type or out of
        range. The message names the file, the key, the bad value and what was expected.
    """
    path = Path(yaml_path)
    data = read_yaml_mapping(path)

    image = _require(data, "image", path)
    if not isinstance(image, str) or not image.strip() or len(image) > _MAX_PATH_CHARS:
        raise MapFormatError(
            path, f"'image' must be the image's file name, got {short_repr(image)}"
        )
    image_path = Path(image)
    if not image_path.is_absolute():
        image_path = path.parent / image_path

    resolution = _real(_require(data, "resolution", path))
    if resolution is None or not math.isfinite(resolution) or resolution <= 0:
        raise MapFormatError(
            path,
            "'resolution' must be a positive number of metres per cell, "
            f"got {short_repr(data['resolution'])}",
        )

    origin_value = _require(data, "origin", path)
    origin = _origin(origin_value)
    if origin is None:
        raise MapFormatError(
            path,
            f"'origin' must be [x, y, yaw], three finite numbers, got {short_repr(origin_value)}",
        )

    free = _threshold(data, "free_thresh", path)
    occupied = _threshold(data, "occupied_thresh", path)
    if free > occupied:
        raise MapFormatError(
            path,
            f"'free_thresh' ({free:g}) must not exceed 'occupied_thresh' ({occupied:g})",
        )

    mode_value = data.get("mode", MODES[0])
    mode = mode_value.lower() if isinstance(mode_value, str) else None
    if mode not in MODES:
        raise MapFormatError(
            path, f"'mode' must be one of {', '.join(MODES)}, got {short_repr(mode_value)}"
        )
    if mode == "scale" and free == occupied:
        raise MapFormatError(
            path,
            f"'scale' mode needs 'free_thresh' < 'occupied_thresh', both are {free:g}",
        )

    negate_value = _require(data, "negate", path)
    if isinstance(negate_value, bool):
        negate = negate_value
    elif isinstance(negate_value, int) and negate_value in (0, 1):
        negate = bool(negate_value)
    else:
        raise MapFormatError(
            path, f"'negate' must be 0, 1, true or false, got {short_repr(negate_value)}"
        )

    return RosMapMeta(
        yaml_path=path,
        image_path=image_path,
        resolution_m=resolution,
        origin_m=origin,
        negate=negate,
        occupied_thresh=occupied,
        free_thresh=free,
        mode=mode,
    )


def occupancy_from_pixels(
    lightness: np.ndarray,
    alpha: np.ndarray | None,
    *,
    mode: str,
    negate: bool,
    free_thresh: float,
    occupied_thresh: float,
) -> np.ndarray:
    """nav2's occupancy value of every pixel (``loadMapFromFile``'s per-pixel rule).

    Parameters
    ----------
    lightness : ndarray, shape (H, W)
        Mean of the colour channels, ``0`` (black) to ``255`` (white), as returned by
        :func:`maps.imagefile.read_image_channels`.
    alpha : ndarray, shape (H, W), or None
        ``0`` (transparent) to ``255`` (opaque); ``None`` for an image without alpha.
    mode : {"trinary", "scale", "raw"}
        nav2's map mode.
    negate : bool
        Whether light pixels are occupied (ignored in ``raw`` mode, as in nav2).
    free_thresh, occupied_thresh : float
        nav2's thresholds on ``occ`` (ignored in ``raw`` mode).

    Returns
    -------
    ndarray of int8, shape (H, W)
        ``-1`` unknown, else ``0``..``100``; row 0 is the image's top row.

    Examples
    --------
    >>> occupancy_from_pixels(np.array([[0.0, 205.0, 254.0]]), None, mode="trinary",
    ...                       negate=False, free_thresh=0.196, occupied_thresh=0.65).tolist()
    [[100, -1, 0]]
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {', '.join(MODES)}, got {short_repr(mode)}")
    lightness = np.asarray(lightness, dtype=np.float64)
    if mode == "trinary" and alpha is not None:
        # 3 * mean recovers the exact channel sum for 8-bit channels, so this is nav2's
        # (r + g + b + a) / 4 to the last bit.
        shade = (3.0 * lightness + np.asarray(alpha, dtype=np.float64)) / 4.0 / 255.0
    else:
        shade = lightness / 255.0

    if mode == "raw":
        scaled = shade * 255.0
        # std::round: halves away from zero (the values are never negative).
        rounded = np.where(scaled - np.floor(scaled) >= 0.5, np.ceil(scaled), np.floor(scaled))
        in_range = (rounded >= OCC_GRID_FREE) & (rounded <= OCC_GRID_OCCUPIED)
        return np.where(in_range, rounded, OCC_GRID_UNKNOWN).astype(np.int8)

    occ = shade if negate else 1.0 - shade
    occupied = occupied_thresh < occ
    free = occ < free_thresh
    if mode == "trinary":
        middle = np.full(occ.shape, OCC_GRID_UNKNOWN, dtype=np.float64)
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            # std::rint rounds halves to even, as np.rint does.
            middle = np.rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100.0)
    values = np.where(occupied, OCC_GRID_OCCUPIED, np.where(free, OCC_GRID_FREE, middle))
    if mode == "scale" and alpha is not None:
        values = np.where(np.asarray(alpha) != 255.0, OCC_GRID_UNKNOWN, values)
    return values.astype(np.int8)


def read_ros_occupancy(yaml_path: str | os.PathLike) -> tuple[np.ndarray, RosMapMeta]:
    """Read a ROS map into nav2's occupancy values.

    Parameters
    ----------
    yaml_path : str or os.PathLike
        The map's YAML file.

    Returns
    -------
    values : ndarray of int8, shape (H, W)
        nav2's ``OccupancyGrid`` values (``-1`` unknown, ``0``..``100``) with row 0 the image's
        top row; ``values[::-1].ravel()`` is nav2's ``data``.
    meta : RosMapMeta
        The checked YAML contents.

    Raises
    ------
    MapFormatError
        If the YAML is invalid (see :func:`read_ros_map_yaml`) or the image is missing, cannot
        be decoded or is too large.
    """
    meta = read_ros_map_yaml(yaml_path)
    try:
        lightness, alpha = read_image_channels(meta.image_path)
    except MapFormatError as exc:
        # Keep the error's type (a size error stays one) and name the YAML that led here.
        raise type(exc)(
            exc.path, f"{exc.reason} (the image of ROS map {meta.yaml_path})", line=exc.line
        ) from None
    values = occupancy_from_pixels(
        lightness,
        alpha,
        mode=meta.mode,
        negate=meta.negate,
        free_thresh=meta.free_thresh,
        occupied_thresh=meta.occupied_thresh,
    )
    return values, meta


def load_ros_map(
    yaml_path: str | os.PathLike,
    *,
    unknown: str = "blocked",
    lethal_threshold: int = DEFAULT_LETHAL_THRESHOLD,
    name: str | None = None,
) -> GridMap:
    """Load a ROS ``map_server`` map as a :class:`~maps.grid.GridMap`.

    Parameters
    ----------
    yaml_path : str or os.PathLike
        The map's YAML file.
    unknown : {"blocked", "free"}
        What unknown cells (value ``-1``) become. ``"blocked"``, the default, is the safe
        choice for a robot; ``"free"`` matches nav2's costmap default
        (``track_unknown_space: false``).
    lethal_threshold : int
        A cell whose value is at least this (``1``..``100``) is blocked; ``100`` is nav2
        costmap's default. Only ``scale`` and ``raw`` maps have values between 0 and 100.
    name : str, optional
        The map's name; the YAML file's stem by default.

    Returns
    -------
    GridMap
        With the YAML's resolution and origin (yaw kept) and provenance format ``"ros"``.

    Raises
    ------
    ValueError
        If ``unknown`` or ``lethal_threshold`` is not one of the accepted values.
    MapFormatError
        If the YAML or the image is invalid (see :func:`read_ros_occupancy`).
    """
    if unknown not in UNKNOWN_POLICIES:
        raise ValueError(
            f"unknown must be one of {', '.join(map(repr, UNKNOWN_POLICIES))}, "
            f"got {short_repr(unknown)}"
        )
    if (
        isinstance(lethal_threshold, bool)
        or not isinstance(lethal_threshold, (int, np.integer))
        or not OCC_GRID_FREE < lethal_threshold <= OCC_GRID_OCCUPIED
    ):
        raise ValueError(
            f"lethal_threshold must be a whole number 1..100, got {short_repr(lethal_threshold)}"
        )
    values, meta = read_ros_occupancy(yaml_path)
    blocked = values >= lethal_threshold
    if unknown == "blocked":
        blocked |= values == OCC_GRID_UNKNOWN
    note = (
        f"nav2 map_server semantics: mode={meta.mode}, negate={int(meta.negate)}, "
        f"free_thresh={meta.free_thresh:g}, occupied_thresh={meta.occupied_thresh:g}; "
        f"blocked where value >= {int(lethal_threshold)}; unknown cells {unknown}"
    )
    grid = GridMap(
        blocked,
        resolution_m=meta.resolution_m,
        origin_m=meta.origin_m,
        name=meta.yaml_path.stem if name is None else name,
        provenance=Provenance(source=str(meta.yaml_path), format="ros", note=note),
    )
    logger.debug(
        "loaded ROS map %s: %dx%d, %d unknown cells (%s)",
        meta.yaml_path,
        grid.width,
        grid.height,
        int(np.count_nonzero(values == OCC_GRID_UNKNOWN)),
        unknown,
    )
    return grid


def _require(data: Mapping[str, Any], key: str, path: Path) -> Any:
    if key not in data:
        raise MapFormatError(path, f"missing required key '{key}'")
    return data[key]


def _real(value: Any) -> float | None:
    """``value`` as a float if it is a number (or a numeric string yaml-cpp reads as one)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, str):
        if not _DECIMAL.fullmatch(value.strip()):
            return None
        value = value.strip()
    elif not isinstance(value, (int, float)):
        return None
    try:
        return float(value)
    except OverflowError:
        # An integer too large for a float is out of every range checked here.
        return math.inf


def _origin(value: Any) -> tuple[float, float, float] | None:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        return None
    numbers = [_real(v) for v in value]
    if any(v is None or not math.isfinite(v) for v in numbers):
        return None
    return (numbers[0], numbers[1], numbers[2])


def _threshold(data: Mapping[str, Any], key: str, path: Path) -> float:
    value = _real(_require(data, key, path))
    if value is None or not 0.0 <= value <= 1.0:
        raise MapFormatError(
            path, f"'{key}' must be a number in [0, 1], got {short_repr(data[key])}"
        )
    return value
