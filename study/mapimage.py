"""Pictures of occupancy grids in the paper's convention: obstacles black, free cells white."""

from __future__ import annotations

import numpy as np
from PIL import Image

from maps.grid import GridMap

# Small maps are drawn with each cell this many pixels wide at most, large ones one pixel a cell.
TARGET_PIXELS = 800
GRID_LINE_MIN_SCALE = 8


def map_image(grid: GridMap, scale: int | None = None) -> Image.Image:
    """Draw ``grid`` as an RGB image; cell ``(x, y)`` is the square at column x, row y.

    Parameters
    ----------
    grid : GridMap
        The map.
    scale : int, optional
        Pixels per cell; by default about ``TARGET_PIXELS`` across the longer side, at least 1.
        At ``GRID_LINE_MIN_SCALE`` pixels or more, grey grid lines separate the cells.
    """
    if scale is None:
        scale = max(1, TARGET_PIXELS // max(grid.shape))
    if scale < 1:
        raise ValueError(f"scale must be at least 1 pixel per cell, got {scale}")
    rgb = np.where(grid.occupancy[..., None], np.uint8(0), np.uint8(255)).repeat(3, axis=2)
    rgb = rgb.repeat(scale, axis=0).repeat(scale, axis=1)
    if scale >= GRID_LINE_MIN_SCALE:
        free = ~grid.occupancy.repeat(scale, axis=0).repeat(scale, axis=1)
        lines = np.zeros(free.shape, dtype=bool)
        lines[::scale, :] = True
        lines[:, ::scale] = True
        rgb[lines & free] = 200
    return Image.fromarray(rgb, mode="RGB")
