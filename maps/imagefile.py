"""Decoding occupancy images (PGM, PNG …) with Pillow, size-checked before decoding."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from maps.errors import MapFormatError
from maps.limits import check_cell_count, open_regular_file


def read_image_channels(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray | None]:
    """Read an image as lightness in ``[0, 255]`` and its alpha channel, if any.

    Colour images are reduced to lightness as nav2's ``map_server`` does (the mean of the
    colour channels). Row 0 of the result is the image's top row.

    Parameters
    ----------
    path : str or os.PathLike
        A file Pillow can read: PGM (P2/P5), PNG, BMP, ...

    Returns
    -------
    lightness : ndarray of float64, shape (H, W)
        Values ``0`` (black) to ``255`` (white); 16-bit images are scaled to that range.
    alpha : ndarray of float64, shape (H, W), or None
        ``0`` (transparent) to ``255`` (opaque) where the image has an alpha channel.

    Raises
    ------
    MapFormatError
        If the file is missing, is not a regular file, is not an image Pillow can decode, or is
        too large.
    """
    path = Path(path)
    try:
        with warnings.catch_warnings(), open_regular_file(path, "image file") as file:
            # Our own cell limit applies below; Pillow's bomb warning would only repeat it.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(file) as img:
                width, height = img.size
                check_cell_count(height, width, path)
                img.load()
                return _channels(img)
    except MapFormatError:
        raise
    except Image.DecompressionBombError as exc:
        raise MapFormatError(path, f"image too large: {exc}") from None
    except UnidentifiedImageError:
        raise MapFormatError(path, "not an image format that can be read (PGM, PNG, ...)") from None
    except (OSError, ValueError, SyntaxError) as exc:
        raise MapFormatError(path, f"cannot decode the image ({exc})") from None


def _channels(img: Image.Image) -> tuple[np.ndarray, np.ndarray | None]:
    mode = img.mode
    if "transparency" in img.info and mode in ("1", "L", "P", "RGB"):
        # A tRNS chunk marks a transparent colour: make it a real alpha channel.
        img, mode = img.convert("RGBA"), "RGBA"
    elif mode == "P":
        img, mode = img.convert("RGB"), "RGB"
    elif mode in ("CMYK", "YCbCr", "HSV", "LAB"):
        img, mode = img.convert("RGB"), "RGB"
    if mode in ("1", "L", "RGB", "RGBA", "LA", "PA"):
        arr = np.asarray(img, dtype=np.float64)
        if mode == "1":
            return arr * 255.0, None
        if arr.ndim == 2:
            return arr, None
        has_alpha = mode in ("RGBA", "LA", "PA")
        colour = arr[..., :-1] if has_alpha else arr
        alpha = arr[..., -1] if has_alpha else None
        return colour.mean(axis=2), alpha
    if mode.startswith("I"):
        # 16-bit PNG and PGM: Pillow scales a PGM's maxval to the full 16-bit range.
        arr = np.asarray(img, dtype=np.float64)
        if arr.size and (arr.min() < 0 or arr.max() > 65535):
            raise ValueError("only 8- and 16-bit integer images are supported")
        return arr * (255.0 / 65535.0), None
    raise ValueError(f"unsupported image mode {mode}")
