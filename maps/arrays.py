"""Plain occupancy images (PNG, BMP, ...) and NumPy ``.npy`` arrays.

Neither format says what is an obstacle or how large a cell is, so both loaders need an
explicit ``threshold`` and ``resolution_m``:

* An image is read as lightness in ``[0, 1]`` (the mean of its colour channels); a pixel is
  blocked when its lightness is *below* ``threshold`` (dark = obstacle, as maps are drawn).
  Pixels that are not fully opaque are blocked too: a transparent pixel says nothing is known.
* A ``.npy`` array of booleans is taken as is (``True`` = blocked); a numeric array is blocked
  where its value is *at least* ``threshold`` (an occupancy probability or cost). NaN is blocked.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from maps.errors import MapFormatError
from maps.grid import GridMap, Provenance
from maps.imagefile import read_image_channels
from maps.limits import check_cell_count, open_regular_file
from maps.yamlfile import short_repr


def load_image_map(
    path: str | os.PathLike,
    *,
    threshold: float,
    resolution_m: float,
    origin_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    name: str | None = None,
) -> GridMap:
    """Read an image as an occupancy grid: dark pixels are blocked.

    Parameters
    ----------
    path : str or os.PathLike
        Any image Pillow reads.
    threshold : float
        In ``[0, 1]``: a pixel whose lightness is below it is blocked.
    resolution_m : float
        Metres per pixel.
    origin_m : tuple of float
        World pose of the lower-left corner.
    name : str, optional
        Defaults to the file name's stem.
    """
    path = Path(path)
    _check_threshold(threshold)
    lightness, alpha = read_image_channels(path)
    blocked = lightness / 255.0 < threshold
    if alpha is not None:
        blocked |= alpha < 255.0
    return GridMap(
        blocked,
        resolution_m=resolution_m,
        origin_m=origin_m,
        name=name or path.stem,
        provenance=Provenance(
            source=str(path), format="image", note=f"blocked where lightness < {threshold:g}"
        ),
    )


def load_npy_map(
    path: str | os.PathLike,
    *,
    resolution_m: float,
    threshold: float | None = None,
    origin_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    name: str | None = None,
) -> GridMap:
    """Read a 2-D ``.npy`` array as an occupancy grid (row 0 at the top).

    Parameters
    ----------
    path : str or os.PathLike
        A ``.npy`` file holding a 2-D boolean or numeric array (an array of Python objects, which
        only unpickling could load, is refused).
    resolution_m : float
        Metres per cell.
    threshold : float, optional
        Required for a numeric array: cells with a value ``>= threshold`` are blocked.
    origin_m : tuple of float
        World pose of the lower-left corner.
    name : str, optional
        Defaults to the file name's stem.
    """
    path = Path(path)
    array = _map_npy(path)
    if array.dtype == bool:
        blocked = np.array(array)
        note = "boolean array, True = blocked"
    elif np.issubdtype(array.dtype, np.number) and not np.issubdtype(
        array.dtype, np.complexfloating
    ):
        if threshold is None:
            raise MapFormatError(
                path,
                f"a numeric ({array.dtype}) array needs a threshold: blocked where value >= it",
            )
        _check_finite(threshold, "threshold")
        values = np.asarray(array)
        blocked = ~(values < threshold)  # NaN compares False, so it counts as blocked
        note = f"blocked where value >= {threshold:g}"
    else:
        raise MapFormatError(
            path, f"expected a boolean or real numeric array, got dtype {array.dtype}"
        )
    return GridMap(
        blocked,
        resolution_m=resolution_m,
        origin_m=origin_m,
        name=name or path.stem,
        provenance=Provenance(source=str(path), format="npy", note=note),
    )


# What a loadable .npy file is, for the messages about one that is not.
_NPY_EXPECTED = "expected a 2-D boolean or real numeric array written by numpy.save"
# The header readers of the .npy versions numpy.save writes for such arrays.
_NPY_HEADERS = {
    (1, 0): np.lib.format.read_array_header_1_0,
    (2, 0): np.lib.format.read_array_header_2_0,
}


def _map_npy(path: Path) -> np.ndarray:
    """The array of a ``.npy`` file, memory-mapped once its header has been checked, so that
    nothing large is read before its shape is known."""
    with open_regular_file(path) as file:
        try:
            version = np.lib.format.read_magic(file)
        except ValueError:
            raise MapFormatError(
                path, f"not a .npy file (it does not start with NumPy's header); {_NPY_EXPECTED}"
            ) from None
        read_header = _NPY_HEADERS.get(version)
        if read_header is None:
            raise MapFormatError(
                path, f".npy format version {version[0]}.{version[1]} is not supported (1.0, 2.0)"
            )
        try:
            shape, fortran_order, dtype = read_header(file)
        except ValueError as exc:
            raise MapFormatError(path, f"damaged .npy header ({exc}); {_NPY_EXPECTED}") from None
        if len(shape) != 2:
            raise MapFormatError(path, f"expected a 2-D array (H, W), got shape {shape}")
        if 0 in shape:
            raise MapFormatError(path, f"the array is empty (shape {shape})")
        check_cell_count(shape[0], shape[1], path)
        if dtype.hasobject:
            raise MapFormatError(
                path, f"the array holds Python objects, which are never loaded; {_NPY_EXPECTED}"
            )
        offset = file.tell()
        needed = shape[0] * shape[1] * dtype.itemsize
        present = os.fstat(file.fileno()).st_size - offset
        if present < needed:
            raise MapFormatError(
                path,
                f"the file ends after {present:,} bytes of data; its header's {shape} {dtype} "
                f"array needs {needed:,}",
            )
        order = "F" if fortran_order else "C"
        return np.memmap(file, dtype=dtype, mode="r", offset=offset, shape=shape, order=order)


def _check_threshold(threshold: float) -> None:
    _check_finite(threshold, "threshold")
    if not 0.0 <= threshold <= 1.0:
        raise ValueError(f"threshold must be in [0, 1], got {short_repr(threshold)}")


def _check_finite(value: float, label: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{label} must be a finite number, got {short_repr(value)}")
