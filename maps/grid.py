"""The immutable occupancy grid every planner searches.

Conventions (those of Moving AI, used everywhere in the project):

* ``occupancy`` is a boolean array of shape ``(H, W)``; ``True`` means blocked.
* Cell ``(x, y)`` is column ``x`` and row ``y``; row 0 is the *top* row of the picture.
* In cell units, cell ``(x, y)`` is the square ``[x, x + 1) × [y, y + 1)``.
* The world frame is that of ROS ``map_server``: ``origin_m = (ox, oy, yaw)`` is the pose of the
  *lower-left* corner of the grid, so the world ``y`` axis points up while the row index grows down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from maps.limits import check_cell_count
from maps.yamlfile import short_repr


@dataclass(frozen=True)
class Provenance:
    """Where a map came from.

    Parameters
    ----------
    source : str
        The file it was read from, or a description of how it was made.
    format : str
        The loader that read it: ``"movingai"``, ``"ros"``, ``"rmf"``, ``"image"``, ``"npy"``,
        ``"gridyaml"``, or ``"array"`` for a grid made in memory.
    licence : str
        The licence of the data, where known.
    note : str
        Anything a reader of a result must know (a reconstruction, a rasterisation setting …).
    """

    source: str
    format: str
    licence: str = ""
    note: str = ""


@dataclass(frozen=True, eq=False)
class GridMap:
    """A read-only occupancy grid with its metric frame and provenance.

    Parameters
    ----------
    occupancy : array_like of bool, shape (H, W)
        ``True`` where a cell is blocked. Copied and made read-only.
    resolution_m : float
        Edge length of a cell in metres.
    origin_m : tuple of float
        ``(x, y, yaw)`` of the grid's lower-left corner in the world frame (metres, radians).
    name : str
        Short name (the catalogue name for shipped maps).
    provenance : Provenance
        Where the map came from.

    Examples
    --------
    >>> g = GridMap([[False, True], [False, False]], resolution_m=0.5, name="tiny")
    >>> g.shape, g.free_cells
    ((2, 2), 3)
    >>> g.is_free(1, 0)
    False
    >>> g.cell_to_world(0, 1)
    (0.25, 0.25)
    """

    occupancy: np.ndarray
    resolution_m: float = 1.0
    origin_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = ""
    provenance: Provenance = field(default_factory=lambda: Provenance("in memory", "array"))

    def __post_init__(self) -> None:
        occ = np.array(self.occupancy, dtype=bool, copy=True)
        if occ.ndim != 2:
            raise ValueError(f"occupancy must be 2-D (H, W), got shape {occ.shape}")
        if occ.size == 0:
            raise ValueError(f"occupancy must have at least one cell, got shape {occ.shape}")
        occ.setflags(write=False)
        object.__setattr__(self, "occupancy", occ)
        object.__setattr__(self, "resolution_m", _positive_resolution(self.resolution_m))
        origin = _origin(self.origin_m)
        if origin is None:
            raise ValueError(
                f"origin_m must be (x, y[, yaw]) finite numbers, got {short_repr(self.origin_m)}"
            )
        object.__setattr__(self, "origin_m", origin)

    # -- shape ---------------------------------------------------------------------------------
    @property
    def height(self) -> int:
        """Number of rows ``H``."""
        return int(self.occupancy.shape[0])

    @property
    def width(self) -> int:
        """Number of columns ``W``."""
        return int(self.occupancy.shape[1])

    @property
    def shape(self) -> tuple[int, int]:
        """``(H, W)``."""
        return (self.height, self.width)

    @property
    def free_cells(self) -> int:
        """Number of free cells."""
        return int(self.occupancy.size - np.count_nonzero(self.occupancy))

    def in_bounds(self, x: int, y: int) -> bool:
        """Whether cell ``(x, y)`` lies on the map."""
        return 0 <= x < self.width and 0 <= y < self.height

    def is_free(self, x: int, y: int) -> bool:
        """Whether cell ``(x, y)`` lies on the map and is free."""
        return self.in_bounds(x, y) and not bool(self.occupancy[y, x])

    # -- world frame ---------------------------------------------------------------------------
    def cell_to_world(self, x, y):
        """World coordinates (metres) of the centre of cell ``(x, y)``; arrays are accepted."""
        u = (np.asarray(x, dtype=float) + 0.5) * self.resolution_m
        v = (self.height - np.asarray(y, dtype=float) - 0.5) * self.resolution_m
        ox, oy, yaw = self.origin_m
        c, s = math.cos(yaw), math.sin(yaw)
        wx, wy = ox + c * u - s * v, oy + s * u + c * v
        if np.ndim(wx) == 0:
            return (float(wx), float(wy))
        return wx, wy

    def world_to_cell(self, wx, wy):
        """The cell ``(x, y)`` containing world point ``(wx, wy)``; it may lie off the map.

        Use :meth:`in_bounds` on the result to test that. Arrays are accepted.
        """
        ox, oy, yaw = self.origin_m
        c, s = math.cos(yaw), math.sin(yaw)
        du, dv = np.asarray(wx, dtype=float) - ox, np.asarray(wy, dtype=float) - oy
        u, v = c * du + s * dv, -s * du + c * dv
        x = np.floor(u / self.resolution_m).astype(np.int64)
        y = (self.height - 1 - np.floor(v / self.resolution_m)).astype(np.int64)
        if np.ndim(x) == 0:
            return (int(x), int(y))
        return x, y

    # -- derived grids -------------------------------------------------------------------------
    def at_resolution(self, resolution_m: float) -> GridMap:
        """The same area on cells of ``resolution_m`` metres.

        A new cell is blocked if *any* old cell it overlaps, even partly, is blocked, so a
        blocked area is never freed. Where the last new row or column reaches past the map's
        edge, the part outside counts as blocked (nothing is known there). The top-left corner
        stays where it was, so cell ``(0, 0)`` covers the same corner of the world.

        Parameters
        ----------
        resolution_m : float
            The new cell size in metres, for example a robot's footprint.

        Examples
        --------
        >>> g = GridMap([[0, 0, 0], [0, 0, 1], [0, 0, 0]], resolution_m=0.05)
        >>> g.at_resolution(0.1).occupancy.astype(int).tolist()
        [[0, 1], [1, 1]]
        """
        new = _positive_resolution(resolution_m)
        ratio = new / self.resolution_m
        new_h = max(1, math.ceil(self.height / ratio - 1e-9))
        new_w = max(1, math.ceil(self.width / ratio - 1e-9))
        check_cell_count(new_h, new_w, self.name or "<array>")
        rows = _overlap_ranges(new_h, ratio)
        cols = _overlap_ranges(new_w, ratio)
        occ = _any_blocked(self.occupancy, rows, cols)
        # Rows or columns that reach past the map's far edge cover unknown ground.
        occ[rows[1] > self.height, :] = True
        occ[:, cols[1] > self.width] = True
        # Keep the top-left corner fixed: it is where cell (0, 0) starts in both grids.
        ox, oy, yaw = self.origin_m
        c, s = math.cos(yaw), math.sin(yaw)
        top_left = (
            ox - s * self.height * self.resolution_m,
            oy + c * self.height * self.resolution_m,
        )
        origin = (top_left[0] + s * new_h * new, top_left[1] - c * new_h * new, yaw)
        return GridMap(
            occ,
            resolution_m=new,
            origin_m=origin,
            name=self.name,
            provenance=Provenance(
                source=self.provenance.source,
                format=self.provenance.format,
                licence=self.provenance.licence,
                note=_join_notes(
                    self.provenance.note,
                    f"resampled from {self.resolution_m:g} m to {new:g} m cells "
                    "(a cell is blocked if any original cell it overlaps is blocked)",
                ),
            ),
        )

    def downsample(self, factor: int) -> GridMap:
        """Merge ``factor × factor`` blocks of cells; a block is blocked if any cell in it is.

        Parameters
        ----------
        factor : int
            A positive whole number.
        """
        if isinstance(factor, bool) or not isinstance(factor, (int, np.integer)) or factor < 1:
            raise ValueError(f"factor must be a positive whole number, got {short_repr(factor)}")
        if factor == 1:
            return self
        return self.at_resolution(self.resolution_m * int(factor))

    def __repr__(self) -> str:
        return (
            f"GridMap(name={self.name!r}, shape={self.shape}, free_cells={self.free_cells}, "
            f"resolution_m={self.resolution_m:g}, source={self.provenance.source!r})"
        )


def _join_notes(*notes: str) -> str:
    return "; ".join(n for n in notes if n)


def _overlap_ranges(count: int, ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """For new cells ``0..count-1`` of size ``ratio`` old cells: the half-open old index ranges
    ``[lo, hi)`` they overlap (``hi`` may pass the old grid's far edge)."""
    idx = np.arange(count, dtype=float)
    lo = np.floor(idx * ratio + 1e-9).astype(np.int64)
    hi = np.ceil((idx + 1) * ratio - 1e-9).astype(np.int64)
    hi = np.maximum(hi, lo + 1)
    return lo, hi


def _any_blocked(occ: np.ndarray, rows, cols) -> np.ndarray:
    """Whether any cell in each rectangle ``rows × cols`` is blocked, via a summed-area table."""
    h, w = occ.shape
    table = np.zeros((h + 1, w + 1), dtype=np.int64)
    np.cumsum(np.cumsum(occ, axis=0, dtype=np.int64), axis=1, out=table[1:, 1:])
    r0, r1 = np.minimum(rows[0], h), np.minimum(rows[1], h)
    c0, c1 = np.minimum(cols[0], w), np.minimum(cols[1], w)
    total = (
        table[np.ix_(r1, c1)]
        - table[np.ix_(r0, c1)]
        - table[np.ix_(r1, c0)]
        + table[np.ix_(r0, c0)]
    )
    return total > 0


def _positive_resolution(value: object) -> float:
    """``value`` as a positive finite float; a ``ValueError`` naming it otherwise."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number) or number <= 0:
        raise ValueError(f"resolution_m must be a positive number, got {short_repr(value)}")
    return number


def _origin(value: object) -> tuple[float, float, float] | None:
    """``(x, y[, yaw])`` as three finite floats (yaw 0 when absent), or ``None``."""
    try:
        origin = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        return None
    if len(origin) == 2:
        origin = (*origin, 0.0)
    if len(origin) != 3 or not all(math.isfinite(v) for v in origin):
        return None
    return origin
