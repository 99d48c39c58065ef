"""Tests of the ROS map_server loader against nav2's rules, recomputed independently here."""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

import maps
from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.limits import MapTooLargeError
from maps.ros import (
    RosMapMeta,
    is_ros_map_yaml,
    load_ros_map,
    read_ros_map_yaml,
    read_ros_occupancy,
)
from maps.yamlfile import read_yaml_mapping

DATA = Path(maps.__file__).parent / "data"
SHIPPED = sorted((DATA / "ros").glob("*/*.yaml"))

BASE_KEYS = {
    "resolution": 0.05,
    "origin": [0.0, 0.0, 0.0],
    "negate": 0,
    "occupied_thresh": 0.65,
    "free_thresh": 0.196,
}
DROP = object()


def write_map(folder: Path, pixels, *, suffix: str = ".pgm", stem: str = "map", **keys) -> Path:
    """Write ``pixels`` (uint8, (H, W) or (H, W, C)) as an image and a YAML naming it.

    ``keys`` override the YAML's entries; a value of ``DROP`` removes the key.
    """
    folder.mkdir(parents=True, exist_ok=True)
    image = folder / f"{stem}{suffix}"
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(image)
    data = {"image": image.name, **BASE_KEYS, **keys}
    data = {k: v for k, v in data.items() if v is not DROP}
    yaml_path = folder / f"{stem}.yaml"
    yaml_path.write_text(yaml.safe_dump(data))
    return yaml_path


def row(*values) -> np.ndarray:
    return np.array([values], dtype=np.uint8)


def values_of(yaml_path: Path) -> list[int]:
    return read_ros_occupancy(yaml_path)[0].ravel().tolist()


# -- shipped maps ----------------------------------------------------------------------------------
def test_all_shipped_ros_maps_are_found():
    assert len(SHIPPED) == 7


@pytest.mark.parametrize("yaml_path", SHIPPED, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_shipped_map_matches_an_independent_reading(yaml_path):
    desc = yaml.safe_load(yaml_path.read_text())
    pixels = np.asarray(Image.open(yaml_path.parent / desc["image"]), dtype=np.float64)
    assert pixels.ndim == 2  # every shipped image is 8-bit grey
    occ = pixels / 255.0 if desc["negate"] else 1.0 - pixels / 255.0
    occupied = occ > desc["occupied_thresh"]
    free = ~occupied & (occ < desc["free_thresh"])
    unknown = ~occupied & ~free

    grid = load_ros_map(yaml_path)
    assert grid.shape == pixels.shape
    assert grid.name == yaml_path.stem
    assert grid.resolution_m == pytest.approx(desc["resolution"])
    assert grid.origin_m == tuple(float(v) for v in desc["origin"])
    assert grid.provenance.format == "ros"
    assert grid.provenance.source == str(yaml_path)
    assert grid.free_cells == int(free.sum())
    np.testing.assert_array_equal(grid.occupancy, occupied | unknown)

    values, meta = read_ros_occupancy(yaml_path)
    assert meta.mode == desc.get("mode", "trinary")
    assert int((values == 100).sum()) == int(occupied.sum())
    assert int((values == 0).sum()) == int(free.sum())
    assert int((values == -1).sum()) == int(unknown.sum())

    relaxed = load_ros_map(yaml_path, unknown="free")
    np.testing.assert_array_equal(relaxed.occupancy, occupied)


@pytest.mark.parametrize(
    ("folder", "stem", "grey_free"),
    [
        ("aws_hospital", "hospital", 119_064),
        ("nav2_bringup", "depot", 8_894),
        ("nav2_bringup", "tb3_sandbox", 0),
        ("nav2_bringup", "warehouse", 0),
        ("aws_small_house", "map", 0),
        ("aws_bookstore", "map", 0),
        ("willow_garage", "willow-2010-02-18-0.10", 0),
    ],
)
def test_grey_205_is_free_only_where_free_thresh_is_025(folder, stem, grey_free):
    yaml_path = DATA / "ros" / folder / f"{stem}.yaml"
    values, meta = read_ros_occupancy(yaml_path)
    pixels = np.asarray(Image.open(meta.image_path))
    grey = pixels == 205
    assert grey.any()
    assert int((values[grey] == 0).sum()) == grey_free
    if grey_free:
        assert meta.free_thresh == 0.25
        assert grey_free == int(grey.sum())
    else:
        assert (values[grey] == -1).all()


def test_is_ros_map_yaml_tells_ros_from_rmf():
    assert all(is_ros_map_yaml(read_yaml_mapping(p)) for p in SHIPPED)
    assert not is_ros_map_yaml(read_yaml_mapping(DATA / "rmf_hotel" / "hotel.building.yaml"))
    assert not is_ros_map_yaml(["image"])
    assert not is_ros_map_yaml("image: map.pgm")


# -- image formats ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("suffix", "pixels"),
    [
        (".pgm", row(0, 89, 90, 205, 254, 255)),
        (".png", row(0, 89, 90, 205, 254, 255)),
        (".png", np.repeat(row(0, 89, 90, 205, 254, 255)[..., None], 3, axis=2)),
        (".bmp", row(0, 89, 90, 205, 254, 255)),
    ],
    ids=["pgm-grey", "png-grey", "png-rgb", "bmp-grey"],
)
def test_trinary_on_each_format(tmp_path, suffix, pixels):
    # occ = 1 - p/255: 89 -> 0.651 > 0.65 occupied, 90 -> 0.647 unknown, 205 -> 0.19608 unknown.
    yaml_path = write_map(tmp_path, pixels, suffix=suffix)
    assert values_of(yaml_path) == [100, 100, -1, -1, 0, 0]


def test_ascii_and_16_bit_pgm(tmp_path):
    (tmp_path / "p2.pgm").write_bytes(b"P2\n# comment\n3 1\n255\n0 205 254\n")
    wide = np.array([0, 205 * 257, 65535], dtype=">u2").tobytes()
    (tmp_path / "p16.pgm").write_bytes(b"P5\n3 1\n65535\n" + wide)
    for image in ("p2.pgm", "p16.pgm"):
        yaml_path = tmp_path / f"{image}.yaml"
        yaml_path.write_text(yaml.safe_dump({"image": image, **BASE_KEYS}))
        assert values_of(yaml_path) == [100, -1, 0], image


def test_colour_pixels_use_the_channel_mean(tmp_path):
    # mean(0, 0, 255) = 85 -> occ 0.667 occupied; mean(255, 255, 0) = 170 -> occ 0.333 unknown.
    pixels = np.array([[[0, 0, 255], [255, 255, 0], [254, 254, 254]]], dtype=np.uint8)
    assert values_of(write_map(tmp_path, pixels, suffix=".png")) == [100, -1, 0]


# -- negate ----------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("negate", "expected"),
    [(0, [100, -1, 0]), (False, [100, -1, 0]), (1, [0, -1, 100]), (True, [0, -1, 100])],
)
def test_negate(tmp_path, negate, expected):
    yaml_path = write_map(tmp_path, row(0, 128, 255), negate=negate)
    assert values_of(yaml_path) == expected
    assert read_ros_map_yaml(yaml_path).negate is bool(negate)


# -- trinary thresholds: strict comparisons --------------------------------------------------------
def test_occupied_threshold_is_strict(tmp_path):
    at = 1.0 - 89 / 255.0  # occ of pixel 89, to the last bit
    assert values_of(write_map(tmp_path / "at", row(89, 88), occupied_thresh=at)) == [-1, 100]
    below = math.nextafter(at, 0.0)
    assert values_of(write_map(tmp_path / "below", row(89, 90), occupied_thresh=below)) == [100, -1]
    assert values_of(write_map(tmp_path / "one", row(0), occupied_thresh=1.0)) == [-1]


def test_free_threshold_is_strict(tmp_path):
    at = 1.0 - 205 / 255.0
    assert values_of(write_map(tmp_path / "at", row(205, 206), free_thresh=at)) == [-1, 0]
    above = math.nextafter(at, 1.0)
    assert values_of(write_map(tmp_path / "above", row(205, 204), free_thresh=above)) == [0, -1]
    assert values_of(write_map(tmp_path / "zero", row(255), free_thresh=0.0)) == [-1]


def test_equal_thresholds_leave_only_the_exact_value_unknown(tmp_path):
    t = 1.0 - 128 / 255.0
    yaml_path = write_map(tmp_path, row(127, 128, 129), free_thresh=t, occupied_thresh=t)
    assert values_of(yaml_path) == [100, -1, 0]


# -- scale mode ------------------------------------------------------------------------------------
def test_scale_mode_interpolates_between_the_thresholds(tmp_path):
    free, occupied = 0.2, 0.8
    pixels = [255, 205, 204, 150, 128, 100, 52, 51, 0]
    yaml_path = write_map(
        tmp_path, row(*pixels), mode="scale", free_thresh=free, occupied_thresh=occupied
    )
    expected = []
    for p in pixels:
        occ = 1.0 - p / 255.0
        if occ > occupied:
            expected.append(100)
        elif occ < free:
            expected.append(0)
        else:
            expected.append(round((occ - free) / (occupied - free) * 100.0))
    assert values_of(yaml_path) == expected
    assert expected[1] == 0 and expected[-2] == 100 and 0 < expected[4] < 100


@pytest.mark.parametrize("channels", ["LA", "RGBA"])
def test_scale_mode_makes_translucent_pixels_unknown(tmp_path, channels):
    grey = [0, 128, 255, 128]
    alpha = [255, 255, 255, 254]
    if channels == "LA":
        pixels = np.array([list(zip(grey, alpha, strict=True))], dtype=np.uint8)
    else:
        pixels = np.array([[(g, g, g, a) for g, a in zip(grey, alpha, strict=True)]], np.uint8)
    yaml_path = write_map(
        tmp_path, pixels, suffix=".png", mode="scale", free_thresh=0.2, occupied_thresh=0.8
    )
    # Opaque pixels are scaled from their colour alone (alpha is not averaged in).
    mid = round((1.0 - 128 / 255.0 - 0.2) / 0.6 * 100.0)
    assert values_of(yaml_path) == [100, mid, 0, -1]


# -- alpha in trinary mode -------------------------------------------------------------------------
def test_trinary_mode_averages_alpha_in(tmp_path):
    rgba = np.array([[(60, 60, 60, 255), (0, 0, 0, 0), (255, 255, 255, 0), (205, 205, 205, 255)]])
    expected = []
    for r, g, b, a in rgba[0]:
        occ = 1.0 - (int(r) + int(g) + int(b) + int(a)) / 4.0 / 255.0
        expected.append(100 if occ > 0.65 else 0 if occ < 0.196 else -1)
    assert expected == [-1, 100, -1, 0]
    assert values_of(write_map(tmp_path / "rgba", rgba, suffix=".png")) == expected
    # Without the alpha channel the same colours read differently.
    rgb = rgba[..., :3]
    assert values_of(write_map(tmp_path / "rgb", rgb, suffix=".png")) == [100, 100, 0, -1]


# -- raw mode --------------------------------------------------------------------------------------
def test_raw_mode_keeps_values_0_to_100(tmp_path):
    pixels = row(0, 37, 100, 101, 205, 254)
    for negate in (0, 1):
        yaml_path = write_map(tmp_path / str(negate), pixels, mode="raw", negate=negate)
        assert values_of(yaml_path) == [0, 37, 100, -1, -1, -1]


def test_raw_mode_rounds_the_colour_mean_and_ignores_alpha(tmp_path):
    rgb = np.array([[(10, 20, 31), (10, 20, 32), (100, 101, 102)]], dtype=np.uint8)
    assert values_of(write_map(tmp_path / "rgb", rgb, suffix=".png", mode="raw")) == [20, 21, -1]
    rgba = np.array([[(50, 50, 50, 0), (50, 50, 50, 255)]], dtype=np.uint8)
    assert values_of(write_map(tmp_path / "rgba", rgba, suffix=".png", mode="raw")) == [50, 50]


def test_mode_is_case_insensitive_and_defaults_to_trinary(tmp_path):
    assert read_ros_map_yaml(write_map(tmp_path / "a", row(0), mode="Scale")).mode == "scale"
    assert read_ros_map_yaml(write_map(tmp_path / "b", row(0))).mode == "trinary"


# -- planning policy -------------------------------------------------------------------------------
def test_unknown_policy(tmp_path):
    yaml_path = write_map(tmp_path, row(0, 205, 254))
    assert load_ros_map(yaml_path).occupancy.tolist() == [[True, True, False]]
    assert load_ros_map(yaml_path, unknown="free").occupancy.tolist() == [[True, False, False]]
    assert "unknown cells blocked" in load_ros_map(yaml_path).provenance.note
    assert "unknown cells free" in load_ros_map(yaml_path, unknown="free").provenance.note
    with pytest.raises(ValueError, match="'blocked', 'free'"):
        load_ros_map(yaml_path, unknown="lethal")


def test_lethal_threshold(tmp_path):
    yaml_path = write_map(tmp_path, row(0, 49, 50, 99, 100, 205), mode="raw")
    default = load_ros_map(yaml_path)
    assert default.occupancy.tolist() == [[False, False, False, False, True, True]]
    lower = load_ros_map(yaml_path, lethal_threshold=50, unknown="free")
    assert lower.occupancy.tolist() == [[False, False, True, True, True, False]]
    assert "value >= 50" in lower.provenance.note
    for bad in (0, 101, 1.5, True, "100"):
        with pytest.raises(ValueError, match="lethal_threshold"):
            load_ros_map(yaml_path, lethal_threshold=bad)


def test_name_and_provenance(tmp_path):
    yaml_path = write_map(tmp_path, row(0, 254), stem="office", mode="trinary", free_thresh=0.25)
    grid = load_ros_map(yaml_path)
    assert grid.name == "office"
    assert load_ros_map(yaml_path, name="custom").name == "custom"
    note = grid.provenance.note
    assert "mode=trinary" in note and "free_thresh=0.25" in note and "occupied_thresh=0.65" in note
    assert "negate=0" in note


# -- image paths -----------------------------------------------------------------------------------
def test_relative_image_path_resolves_against_the_yaml_folder(tmp_path, monkeypatch):
    images = tmp_path / "images"
    images.mkdir()
    Image.fromarray(row(0, 254)).save(images / "plan.pgm")
    yaml_path = tmp_path / "maps" / "plan.yaml"
    yaml_path.parent.mkdir()
    yaml_path.write_text(yaml.safe_dump({"image": "../images/plan.pgm", **BASE_KEYS}))
    monkeypatch.chdir(images)  # a path relative to the working directory would not resolve
    values, meta = read_ros_occupancy(yaml_path)
    assert meta.image_path == yaml_path.parent / "../images/plan.pgm"
    assert values.tolist() == [[100, 0]]


def test_absolute_image_path(tmp_path):
    image = tmp_path / "elsewhere" / "plan.png"
    image.parent.mkdir()
    Image.fromarray(row(254, 0)).save(image)
    yaml_path = tmp_path / "plan.yaml"
    yaml_path.write_text(yaml.safe_dump({"image": str(image), **BASE_KEYS}))
    values, meta = read_ros_occupancy(yaml_path)
    assert meta.image_path == image
    assert values.tolist() == [[0, 100]]


# -- frame: vertical flip and origin ---------------------------------------------------------------
def nav2_cell_centre(i: int, j: int, origin, resolution: float) -> tuple[float, float]:
    """World centre of nav2 cell (i, j), j counted from the bottom row of the image."""
    ox, oy, yaw = origin
    u, v = (i + 0.5) * resolution, (j + 0.5) * resolution
    return (ox + math.cos(yaw) * u - math.sin(yaw) * v, oy + math.sin(yaw) * u + math.cos(yaw) * v)


@pytest.mark.parametrize("origin", [[0.0, 0.0, 0.0], [1.0, 2.0, 0.0], [-3.5, 4.25, math.pi / 6]])
def test_a_known_pixel_lands_at_the_expected_world_point(tmp_path, origin):
    pixels = np.full((2, 3), 254, dtype=np.uint8)
    pixels[0, 2] = 0  # the top-right pixel of the image
    yaml_path = write_map(tmp_path, pixels, origin=origin, resolution=0.5)
    grid = load_ros_map(yaml_path)
    values, _ = read_ros_occupancy(yaml_path)

    assert grid.origin_m == tuple(origin)
    assert np.argwhere(grid.occupancy).tolist() == [[0, 2]]  # row 0 is the image's top row
    # nav2 stores rows bottom first: pixel (x=2, y=0) is data[width * (height - 0 - 1) + 2].
    nav2_data = values[::-1].ravel()
    assert np.flatnonzero(nav2_data == 100).tolist() == [3 * 1 + 2]

    expected = nav2_cell_centre(2, 1, origin, 0.5)
    assert grid.cell_to_world(2, 0) == pytest.approx(expected)
    assert grid.world_to_cell(*expected) == (2, 0)
    assert not grid.is_free(*grid.world_to_cell(*expected))
    # The lower-left corner of the image is the origin itself.
    corner = nav2_cell_centre(0, 0, origin, 0.5)
    assert grid.world_to_cell(*corner) == (0, 1)


# -- numbers that yaml-cpp reads and YAML 1.1 leaves as strings ------------------------------------
def test_numeric_strings_are_read_as_numbers(tmp_path):
    image = tmp_path / "m.pgm"
    Image.fromarray(row(0)).save(image)
    yaml_path = tmp_path / "m.yaml"
    yaml_path.write_text(
        "image: m.pgm\nresolution: 5e-2\norigin: [1e1, '-2.5', 0]\nnegate: 0\n"
        "occupied_thresh: '0.65'\nfree_thresh: .196\n"
    )
    meta = read_ros_map_yaml(yaml_path)
    assert isinstance(meta, RosMapMeta)
    assert meta.resolution_m == 0.05
    assert meta.origin_m == (10.0, -2.5, 0.0)
    assert meta.occupied_thresh == 0.65 and meta.free_thresh == 0.196


# -- malformed input -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("keys", "fragments"),
    [
        ({"image": DROP}, ["missing required key 'image'"]),
        ({"resolution": DROP}, ["missing required key 'resolution'"]),
        ({"origin": DROP}, ["missing required key 'origin'"]),
        ({"negate": DROP}, ["missing required key 'negate'"]),
        ({"occupied_thresh": DROP}, ["missing required key 'occupied_thresh'"]),
        ({"free_thresh": DROP}, ["missing required key 'free_thresh'"]),
        ({"image": ""}, ["'image'", "''", "file name"]),
        ({"image": 7}, ["'image'", "7", "file name"]),
        ({"image": ["map.pgm"]}, ["'image'", "['map.pgm']"]),
        ({"resolution": 0}, ["'resolution'", "got 0", "positive"]),
        ({"resolution": -0.05}, ["'resolution'", "-0.05", "positive"]),
        ({"resolution": float("nan")}, ["'resolution'", "nan"]),
        ({"resolution": float("inf")}, ["'resolution'", "inf"]),
        ({"resolution": "fine"}, ["'resolution'", "'fine'"]),
        ({"resolution": True}, ["'resolution'", "True"]),
        ({"resolution": 10**400}, ["'resolution'", "positive"]),
        ({"origin": [0, 0]}, ["'origin'", "[0, 0]", "[x, y, yaw]"]),
        ({"origin": [0, 0, 0, 0]}, ["'origin'", "[0, 0, 0, 0]"]),
        ({"origin": "0 0 0"}, ["'origin'", "'0 0 0'"]),
        ({"origin": [0, "x", 0]}, ["'origin'", "'x'"]),
        ({"origin": [0, float("inf"), 0]}, ["'origin'", "inf", "finite"]),
        ({"origin": {"x": 0}}, ["'origin'", "{'x': 0}"]),
        ({"negate": 2}, ["'negate'", "got 2", "0, 1, true or false"]),
        ({"negate": "maybe"}, ["'negate'", "'maybe'"]),
        ({"negate": 0.5}, ["'negate'", "0.5"]),
        ({"negate": None}, ["'negate'", "None"]),
        ({"occupied_thresh": 1.5}, ["'occupied_thresh'", "1.5", "[0, 1]"]),
        ({"occupied_thresh": "high"}, ["'occupied_thresh'", "'high'"]),
        ({"occupied_thresh": True}, ["'occupied_thresh'", "True"]),
        ({"free_thresh": -0.01}, ["'free_thresh'", "-0.01", "[0, 1]"]),
        ({"free_thresh": 1.01}, ["'free_thresh'", "1.01"]),
        ({"free_thresh": float("nan")}, ["'free_thresh'", "nan"]),
        ({"free_thresh": 0.7}, ["'free_thresh' (0.7)", "'occupied_thresh' (0.65)"]),
        ({"mode": "ternary"}, ["'mode'", "'ternary'", "trinary, scale, raw"]),
        ({"mode": 3}, ["'mode'", "got 3"]),
        ({"mode": None}, ["'mode'", "None"]),
        (
            {"mode": "scale", "free_thresh": 0.5, "occupied_thresh": 0.5},
            ["'scale'", "'free_thresh' < 'occupied_thresh'", "0.5"],
        ),
    ],
)
def test_bad_key_raises_map_format_error(tmp_path, keys, fragments):
    yaml_path = write_map(tmp_path, row(0, 254), **keys)
    with pytest.raises(MapFormatError) as info:
        load_ros_map(yaml_path)
    message = str(info.value)
    assert message.startswith(str(yaml_path))
    for fragment in fragments:
        assert fragment in message


def test_missing_image_names_the_image_and_the_yaml(tmp_path):
    yaml_path = write_map(tmp_path, row(0), image="nowhere.pgm")
    with pytest.raises(MapFormatError, match="image file not found") as info:
        load_ros_map(yaml_path)
    assert info.value.path == str(tmp_path / "nowhere.pgm")
    assert str(yaml_path) in str(info.value)


def test_unreadable_image_names_the_image_and_the_yaml(tmp_path):
    yaml_path = write_map(tmp_path, row(0))
    (tmp_path / "map.pgm").write_bytes(b"this is not an image")
    with pytest.raises(MapFormatError, match="not an image format") as info:
        load_ros_map(yaml_path)
    assert info.value.path == str(tmp_path / "map.pgm")
    assert str(yaml_path) in str(info.value)


def test_too_large_image_keeps_its_error_type(tmp_path, monkeypatch):
    yaml_path = write_map(tmp_path, np.zeros((2, 3)))
    monkeypatch.setenv("STUDY_MAX_CELLS", "5")
    with pytest.raises(MapTooLargeError, match="more than the limit") as info:
        load_ros_map(yaml_path)
    assert str(yaml_path) in str(info.value)


def test_yaml_syntax_error_gives_the_line(tmp_path):
    yaml_path = tmp_path / "broken.yaml"
    yaml_path.write_text("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0\nnegate: 0\n")
    with pytest.raises(MapFormatError, match="invalid YAML") as info:
        load_ros_map(yaml_path)
    assert info.value.line == 4
    assert str(info.value).startswith(f"{yaml_path}:4:")


@pytest.mark.parametrize(
    ("text", "found"),
    [("- image: map.pgm\n", "list"), ("", "empty"), ("map.pgm\n", "str"), ("42\n", "int")],
)
def test_yaml_top_level_must_be_a_mapping(tmp_path, text, found):
    yaml_path = tmp_path / "top.yaml"
    yaml_path.write_text(text)
    with pytest.raises(MapFormatError, match=f"mapping at the top level, found {found}") as info:
        load_ros_map(yaml_path)
    assert str(info.value).startswith(str(yaml_path))


def test_missing_yaml_file(tmp_path):
    with pytest.raises(MapFormatError, match="file not found"):
        load_ros_map(tmp_path / "absent.yaml")


# -- fuzzing ---------------------------------------------------------------------------------------
# Each example writes and decodes real files (about a millisecond each); 150 examples per test
# keep the three fuzz tests near a second in all while still reaching every validation branch.
FUZZ = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
)
yaml_values = st.one_of(scalars, st.lists(scalars, max_size=4))
# Values a real file could hold for some key, so that many mutated files still load.
plausible = st.sampled_from(
    [0, 1, 0.1, 0.5, 0.9, 1e-3, True, [1.0, -2.0, 0.5], "map.pgm", "scale", "raw", "TRINARY"]
)


def check_outcome(yaml_path: Path, image_shape: tuple[int, int] | None = None) -> None:
    """Loading either gives a consistent GridMap or raises MapFormatError, nothing else."""
    try:
        grid = load_ros_map(yaml_path)
    except MapFormatError:
        return
    assert isinstance(grid, GridMap)
    assert grid.occupancy.dtype == bool and grid.occupancy.ndim == 2
    assert grid.resolution_m > 0
    if image_shape is not None:
        assert grid.shape == image_shape


@pytest.fixture(scope="module")
def fuzz_dir():
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        write_map(folder, np.array([[0, 205], [254, 128]], dtype=np.uint8))
        yield folder


@FUZZ
@given(content=st.one_of(st.binary(max_size=300), st.text(max_size=300).map(str.encode)))
def test_fuzz_arbitrary_yaml_bytes(fuzz_dir, content):
    yaml_path = fuzz_dir / "fuzz.yaml"
    yaml_path.write_bytes(content)
    check_outcome(yaml_path)


@FUZZ
@given(
    content=st.one_of(
        st.binary(max_size=200),
        st.builds(
            lambda magic, w, h, maxval, body: f"{magic}\n{w} {h}\n{maxval}\n".encode() + body,
            st.sampled_from(["P2", "P5", "P6", "P1", "P4"]),
            st.integers(0, 40),
            st.integers(0, 40),
            st.sampled_from([1, 100, 255, 256, 65535, 70000]),
            st.binary(max_size=400),
        ),
        st.builds(lambda body: b"\x89PNG\r\n\x1a\n" + body, st.binary(max_size=200)),
    )
)
def test_fuzz_arbitrary_image_bytes(fuzz_dir, content):
    (fuzz_dir / "noise.pgm").write_bytes(content)
    yaml_path = fuzz_dir / "noise.yaml"
    yaml_path.write_text(yaml.safe_dump({"image": "noise.pgm", **BASE_KEYS}))
    # A tiny cell limit keeps hostile headers from allocating large images.
    with mock.patch.dict(os.environ, {"STUDY_MAX_CELLS": "4096"}):
        check_outcome(yaml_path)


@FUZZ
@given(
    edits=st.dictionaries(
        st.sampled_from(
            [
                "image",
                "resolution",
                "origin",
                "negate",
                "occupied_thresh",
                "free_thresh",
                "mode",
                "extra",
            ]
        ),
        st.one_of(st.just(DROP), plausible, yaml_values),
        max_size=3,
    )
)
def test_fuzz_mutated_valid_yaml(fuzz_dir, edits):
    data = {"image": "map.pgm", **BASE_KEYS, "mode": "trinary"}
    for key, value in edits.items():
        if value is DROP:
            data.pop(key, None)
        else:
            data[key] = value
    yaml_path = fuzz_dir / "mutated.yaml"
    yaml_path.write_text(yaml.safe_dump(data))
    image_shape = (2, 2) if data.get("image") == "map.pgm" else None
    check_outcome(yaml_path, image_shape)
