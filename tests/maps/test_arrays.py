"""Plain images and .npy arrays, read with an explicit threshold and resolution."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import maps
from maps import MapFormatError
from maps.arrays import load_image_map, load_npy_map


def test_image_dark_pixels_are_blocked(tmp_path):
    pixels = np.array([[0, 127, 128, 255]], dtype=np.uint8)
    path = tmp_path / "m.png"
    Image.fromarray(pixels, mode="L").save(path)
    grid = load_image_map(path, threshold=0.5, resolution_m=0.1)
    # 127/255 < 0.5 <= 128/255
    assert grid.occupancy.tolist() == [[True, True, False, False]]
    assert grid.resolution_m == 0.1 and grid.name == "m"


def test_image_colour_and_transparency(tmp_path):
    rgba = np.array(
        [[[255, 255, 255, 255], [255, 0, 0, 255], [255, 255, 255, 0], [200, 200, 200, 255]]],
        dtype=np.uint8,
    )
    path = tmp_path / "c.png"
    Image.fromarray(rgba, mode="RGBA").save(path)
    grid = load_image_map(path, threshold=0.5, resolution_m=1)
    # red's lightness is 85/255; the transparent white pixel is unknown, hence blocked
    assert grid.occupancy.tolist() == [[False, True, True, False]]


def test_image_needs_threshold_and_resolution_through_the_dispatcher(tmp_path):
    path = tmp_path / "m.png"
    Image.fromarray(np.zeros((2, 2), np.uint8)).save(path)
    with pytest.raises(MapFormatError, match="threshold or resolution_m"):
        maps.load(path)
    assert maps.load(path, threshold=0.5, resolution_m=0.05).free_cells == 0
    with pytest.raises(MapFormatError, match="option 'level' does not apply"):
        maps.load(path, threshold=0.5, resolution_m=0.05, level="L1")
    with pytest.raises(MapFormatError, match=r"threshold must be in \[0, 1\]"):
        maps.load(path, threshold=5, resolution_m=0.05)


def test_corrupt_and_missing_images(tmp_path):
    path = tmp_path / "bad.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n not really")
    with pytest.raises(MapFormatError, match=r"bad\.png"):
        load_image_map(path, threshold=0.5, resolution_m=1)
    with pytest.raises(MapFormatError, match="image file not found"):
        load_image_map(tmp_path / "none.png", threshold=0.5, resolution_m=1)


def test_npy_bool_and_numeric(tmp_path):
    np.save(tmp_path / "b.npy", np.array([[True, False]]))
    assert load_npy_map(tmp_path / "b.npy", resolution_m=1).occupancy.tolist() == [[True, False]]
    np.save(tmp_path / "f.npy", np.array([[0.1, 0.65, np.nan, 0.64]]))
    grid = load_npy_map(tmp_path / "f.npy", resolution_m=0.5, threshold=0.65)
    assert grid.occupancy.tolist() == [[False, True, True, False]]


@pytest.mark.parametrize(
    ("array", "kwargs", "fragment"),
    [
        (np.zeros(3), {"threshold": 0.5}, "expected a 2-D array"),
        (np.zeros((2, 2)), {}, "needs a threshold"),
        (np.array([["a", "b"]]), {}, "boolean or real numeric"),
        (np.zeros((2, 2), complex), {"threshold": 0.5}, "boolean or real numeric"),
    ],
)
def test_npy_rejections(tmp_path, array, kwargs, fragment):
    path = tmp_path / "a.npy"
    np.save(path, array)
    with pytest.raises(MapFormatError, match=fragment):
        load_npy_map(path, resolution_m=1, **kwargs)


def test_npy_pickles_are_refused(tmp_path):
    path = tmp_path / "o.npy"
    np.save(path, np.array([[object()]], dtype=object), allow_pickle=True)
    with pytest.raises(MapFormatError, match="holds Python objects, which are never loaded"):
        load_npy_map(path, resolution_m=1)


def test_unsupported_suffix_and_unknown_name(tmp_path):
    path = tmp_path / "m.txt"
    path.write_text("x")
    with pytest.raises(MapFormatError, match=r"unsupported map suffix '\.txt'"):
        maps.load(path)
    with pytest.raises(MapFormatError, match="catalogue names: paper-10x10"):
        maps.load("no-such-map")
