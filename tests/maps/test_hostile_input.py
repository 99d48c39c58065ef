"""Inputs built to exhaust memory or hang a loader: each is refused in one short line, at once."""

from __future__ import annotations

import os
import threading
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import maps
from maps import MapFormatError, movingai
from maps.arrays import load_image_map, load_npy_map
from maps.movingai import load_movingai_map, load_scenarios
from maps.rmf import load_rmf_level
from maps.ros import load_ros_map


def alias_levels(count: int, indent: str = "") -> str:
    """YAML anchors ``a0`` .. ``a{count-1}``: nine strings, then lists of nine of the one before.

    ``*a{k}`` stands for 9**(k+1) strings: ``*a8`` (nine levels) for 387 million, in 400 bytes.
    """
    lines = [f"{indent}a0: &a0 [" + ", ".join(["lol"] * 9) + "]"]
    lines += [
        f"{indent}a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, count)
    ]
    return "\n".join(lines) + "\n"


# One file of each map YAML kind, built around `extra` (YAML lines that may use the anchors).
def ros_yaml(tmp_path: Path, extra: str, **values: str) -> Path:
    Image.fromarray(np.full((3, 4), 254, dtype=np.uint8)).save(tmp_path / "m.pgm")
    keys = {
        "image": "m.pgm",
        "resolution": "0.05",
        "origin": "[0.0, 0.0, 0.0]",
        "negate": "0",
        "occupied_thresh": "0.65",
        "free_thresh": "0.196",
        **values,
    }
    path = tmp_path / "ros.yaml"
    path.write_text(extra + "".join(f"{k}: {v}\n" for k, v in keys.items()))
    return path


def grid_yaml(tmp_path: Path, extra: str, **values: str) -> Path:
    keys = {"name": "g", "resolution_m": "0.5", "grid": "|\n  ...\n  .#.", **values}
    path = tmp_path / "grid.yaml"
    # A grid YAML refuses unknown keys, so the anchors hang under its description.
    body = "".join(f"{k}: {v}\n" for k, v in keys.items())
    path.write_text(("description:\n" + extra if extra else "") + body)
    return path


def rmf_yaml(tmp_path: Path, extra: str, first_x: str = "0", last_x: str = "0") -> Path:
    path = tmp_path / "b.building.yaml"
    path.write_text(
        (extra and "anchors:\n" + extra)
        + "levels:\n  L1:\n"
        + f"    vertices: [[{first_x}, 0], [100, 0], [100, 100], [{last_x}, 100]]\n"
        + "    measurements: [[0, 1, {distance: [3, 5.0]}]]\n"
        + "    walls: [[0, 1, {}], [1, 2, {}], [2, 3, {}], [3, 0, {}]]\n"
        + "    floors: [{vertices: [0, 1, 2, 3]}]\n"
    )
    return path


def load_rmf(path: Path):
    return load_rmf_level(path, "L1", resolution_m=0.5)


@pytest.mark.parametrize(
    ("make", "load", "legit"),
    [
        (ros_yaml, load_ros_map, {"occupied_thresh": "&t 0.65", "free_thresh": "*t"}),
        (grid_yaml, maps.load, {"name": "&n g", "note": "*n"}),
        (rmf_yaml, load_rmf, {"first_x": "&x 0", "last_x": "*x"}),
    ],
    ids=["ros", "grid", "rmf"],
)
def test_an_alias_bomb_is_refused_and_an_alias_still_loads(tmp_path, make, load, legit):
    assert load(make(tmp_path, "", **legit)).shape
    indent = "  " if make is not ros_yaml else ""
    with pytest.raises(MapFormatError, match="aliases expand to more than 2,000,000") as info:
        load(make(tmp_path, alias_levels(9, indent)))
    assert "\n" not in str(info.value)


# Six levels: *a5 stands for 531,441 strings (about 600,000 values with the lists), under the
# loader's budget, so the document is built; its repr would be some 3.7 MB.
BAD_VALUES = [
    (ros_yaml, load_ros_map, {"resolution": "*a5"}, "'resolution' must be a positive number"),
    (ros_yaml, load_ros_map, {"origin": "*a5"}, "'origin' must be [x, y, yaw]"),
    (grid_yaml, maps.load, {"resolution_m": "*a5"}, "resolution_m must be a number"),
    (grid_yaml, maps.load, {"name": "*a5"}, "name must be text, got a list"),
    (rmf_yaml, load_rmf, {"first_x": "*a5"}, "x and y must be finite numbers"),
]


@pytest.mark.parametrize(
    ("make", "load", "values", "fragment"),
    BAD_VALUES,
    ids=["ros-resolution", "ros-origin", "grid-resolution", "grid-name", "rmf-vertex"],
)
def test_a_huge_aliased_value_gets_a_short_message_built_in_little_memory(
    tmp_path, make, load, values, fragment
):
    indent = "" if make is ros_yaml else "  "
    path = make(tmp_path, alias_levels(6, indent), **values)
    tracemalloc.start()
    try:
        with pytest.raises(MapFormatError) as info:
            load(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    message = str(info.value)
    assert fragment in message and "\n" not in message
    assert len(message) < 500
    # Printing the whole value would take megabytes; its short form takes a few kilobytes.
    assert peak < 1_000_000


# -- files that are not regular, or far larger than their header says ----------------------------
def fifo_guarded(call, fifo: Path):
    """``call()``, which must not block on the named pipe ``fifo``: should it do so, a writer
    opens and closes the pipe to release it, and the test fails."""
    outcome: list[BaseException | None] = []

    def run():
        try:
            call()
        except BaseException as exc:  # handed to the test thread
            outcome.append(exc)
        else:
            outcome.append(None)

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    worker.join(5.0)
    if worker.is_alive():
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        worker.join(5.0)
        pytest.fail(f"reading {fifo.name} blocked on the named pipe")
    assert outcome, "the loader did not return"
    if outcome[0] is not None:
        raise outcome[0]


LOADERS = {
    ".map": load_movingai_map,
    ".scen": load_scenarios,
    ".yaml": maps.load,
    ".png": lambda path: load_image_map(path, threshold=0.5, resolution_m=1.0),
    ".npy": lambda path: load_npy_map(path, resolution_m=1.0),
}


@pytest.mark.parametrize("suffix", list(LOADERS))
@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("fifo", "is a named pipe (FIFO), not a regular file"),
        ("zero", "is a character device, not a regular file"),
        ("dir", "is a directory, not a regular file"),
    ],
)
def test_a_file_that_is_not_regular_is_refused_unread(tmp_path, suffix, kind, message):
    path = tmp_path / f"m{suffix}"
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "zero":
        os.symlink("/dev/zero", path)
    else:
        path.mkdir()
    with pytest.raises(MapFormatError) as info:
        if kind == "fifo":
            fifo_guarded(lambda: LOADERS[suffix](path), path)
        else:
            LOADERS[suffix](path)
    assert str(info.value) == f"{path}: {message}"


def test_a_ros_image_that_is_a_device_says_so(tmp_path):
    path = ros_yaml(tmp_path, "", image="zero.pgm")
    os.symlink("/dev/zero", tmp_path / "zero.pgm")
    with pytest.raises(MapFormatError) as info:
        load_ros_map(path)
    assert str(info.value) == (
        f"{tmp_path / 'zero.pgm'}: is a character device, not a regular file "
        f"(the image of ROS map {path})"
    )


def test_a_ros_image_name_longer_than_any_path_gets_a_short_message(tmp_path):
    path = ros_yaml(tmp_path, "", image="x" * 100_000)
    with pytest.raises(MapFormatError, match="'image' must be the image's file name") as info:
        load_ros_map(path)
    assert len(str(info.value)) < 500


HEADER_4X4 = "type octile\nheight 4\nwidth 4\nmap\n"


@pytest.mark.parametrize(
    ("body", "line", "fragment"),
    [
        ("....\n" * 4, 9, "more data than the 4x4 map its header declares"),
        ("....\n" * 2 + "..", 7, "map row 2 is longer than the width 4 the header declares"),
    ],
    ids=["after-the-rows", "in-a-row"],
)
def test_a_gibibyte_behind_a_small_header_is_refused_at_its_line(tmp_path, body, line, fragment):
    # The cap leaves room for CRLF line ends and blank lines after the rows.
    path = tmp_path / "fits.map"
    path.write_text(HEADER_4X4 + "....\r\n" * 4 + "\n" * 1000)
    assert load_movingai_map(path).shape == (4, 4)
    path = tmp_path / "big.map"
    path.write_text(HEADER_4X4 + body)
    os.truncate(path, 2**30)  # sparse: the rest reads as zero bytes, and takes no disk
    tracemalloc.start()
    try:
        with pytest.raises(MapFormatError) as info:
            load_movingai_map(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert info.value.line == line and fragment in info.value.reason
    assert peak < 1_000_000  # the header's 16 cells and a little slack, not the gibibyte


def test_an_empty_map_says_so_without_a_line_0(tmp_path):
    path = tmp_path / "empty.map"
    path.write_bytes(b"")
    with pytest.raises(MapFormatError) as info:
        load_movingai_map(path)
    assert info.value.line is None
    assert str(info.value) == f"{path}: empty file: expected a Moving AI .map header"


def test_a_scenario_file_over_the_cap_is_refused_unread(tmp_path):
    path = tmp_path / "big.scen"
    path.write_text("version 1\n")
    os.truncate(path, 2**30)
    with pytest.raises(MapFormatError) as info:
        load_scenarios(path)
    assert str(info.value) == (
        f"{path}: 1,073,741,824 bytes is too large for a scenario file "
        f"(the limit is {movingai.MAX_SCEN_BYTES:,} bytes)"
    )


def test_junk_npy_says_what_a_valid_file_is(tmp_path):
    path = tmp_path / "junk.npy"
    path.write_bytes(b"this is not an array")
    with pytest.raises(MapFormatError) as info:
        load_npy_map(path, resolution_m=1.0)
    message = str(info.value)
    assert "allow_pickle" not in message
    assert message == (
        f"{path}: not a .npy file (it does not start with NumPy's header); expected a 2-D "
        "boolean or real numeric array written by numpy.save"
    )
