"""Tests of the Open-RMF building-map rasteriser (maps/rmf.py)."""

from __future__ import annotations

import copy
import functools
import logging
import math
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import ndimage

from maps.errors import MapFormatError
from maps.grid import GridMap
from maps.limits import MapTooLargeError
from maps.rmf import (
    RMF_LIFT_GAP_M,
    RMF_WALL_THICKNESS_M,
    is_rmf_building_yaml,
    load_rmf_level,
    rmf_level_frame,
    rmf_levels,
)

HOTEL = Path(__file__).resolve().parents[2] / "maps" / "data" / "rmf_hotel" / "hotel.building.yaml"
EIGHT = np.ones((3, 3), dtype=bool)  # 8-connectivity for ndimage.label


@functools.cache
def _hotel_yaml() -> dict:
    return yaml.safe_load(HOTEL.read_text(encoding="utf-8"))


@functools.cache
def _hotel(level: str, resolution: float, **kwargs) -> GridMap:
    # Parsing the 100 kB building file dominates a load; share the grids between tests.
    return load_rmf_level(HOTEL, level, resolution_m=resolution, **kwargs)


@functools.cache
def _frame(level: str):
    return rmf_level_frame(HOTEL, level)


def _hotel_scale(level: str) -> float:
    """The level's scale recomputed from the file as rmf_building_map_tools does."""
    levels = _hotel_yaml()["levels"]

    def measured(lv: dict) -> float:
        v = lv["vertices"]
        ratios = [
            m[2]["distance"][1] / math.dist(v[m[0]][:2], v[m[1]][:2]) for m in lv["measurements"]
        ]
        return sum(ratios) / len(ratios)

    ref = levels["L1"]
    if level == "L1":
        return measured(ref)
    # Other levels: reference scale divided by the mean ratio of shared-fiducial distances.
    f0 = {f[2]: (f[0], f[1]) for f in ref["fiducials"]}
    f1 = {f[2]: (f[0], f[1]) for f in levels[level]["fiducials"]}
    names = [n for n in f0 if n in f1]
    ratios = [
        math.dist(f1[a], f1[b]) / math.dist(f0[a], f0[b])
        for i, a in enumerate(names)
        for b in names[i + 1 :]
    ]
    return measured(ref) / (sum(ratios) / len(ratios))


def _world(level: str, vertex_name: str) -> tuple[float, float]:
    """RMF metric coordinates of a named vertex of the hotel."""
    for v in _hotel_yaml()["levels"][level]["vertices"]:
        if v[3] == vertex_name:
            return _frame(level).to_world(v[0], v[1])
    raise AssertionError(f"no vertex {vertex_name} on {level}")


def _label_at(grid: GridMap, labels: np.ndarray, wx: float, wy: float) -> int:
    x, y = grid.world_to_cell(wx, wy)
    assert grid.is_free(x, y), (wx, wy)
    return int(labels[y, x])


# -- the hotel ---------------------------------------------------------------------------------
HOTEL_POINTS = {
    "L1": ["lobby", "restaurant", "kitchen", "shop"],
    "L2": ["L2_room1", "L2_master_suite", "L2_room15"],
    "L3": ["L3_room1", "L3_master_suite", "L3_room15"],
}


def test_hotel_levels():
    assert rmf_levels(HOTEL) == ["L1", "L2", "L3"]


@pytest.mark.parametrize("resolution", [0.05, 0.1])
@pytest.mark.parametrize("level", ["L1", "L2", "L3"])
def test_hotel_level_loads(level, resolution):
    grid = _hotel(level, resolution)
    assert grid.resolution_m == resolution
    width_m, height_m = grid.width * resolution, grid.height * resolution
    # The building is about 31 m by 34 m (the drawing's ~550 x 600 px at ~0.056 m/px).
    assert 28 < width_m < 35 and 31 < height_m < 38, (width_m, height_m)
    free = grid.free_cells / grid.occupancy.size
    assert 0.3 < free < 0.85, free
    labels, _ = ndimage.label(~grid.occupancy)
    ids = {_label_at(grid, labels, *_world(level, n)) for n in HOTEL_POINTS[level]}
    assert len(ids) == 1, "lobby, corridors and rooms should be one free component"


@pytest.mark.parametrize("level", ["L1", "L2", "L3"])
def test_hotel_scale_is_rmfs(level):
    frame = _frame(level)
    assert frame.scale_m_per_px == pytest.approx(_hotel_scale(level), rel=1e-12)
    assert f"{frame.scale_m_per_px:.6g} m/px" in _hotel(level, 0.1).provenance.note


def test_hotel_reference_level_scale_from_its_measurement():
    v = _hotel_yaml()["levels"]["L1"]["vertices"]
    pixels = math.hypot(403.379 - 403.349, 469.32 - 408.257)  # vertices 53 and 54
    assert v[53][:2] == [403.349, 408.257] and v[54][:2] == [403.379, 469.32]
    assert _frame("L1").scale_m_per_px == pytest.approx(3.4 / pixels, rel=1e-12)


def test_hotel_upper_floors_align_with_the_lobby():
    # L2's drawing is placed by fiducials, so its lift cabin marks land on the lifts, whose
    # positions are given in L1 pixels.
    lifts = _hotel_yaml()["lifts"]
    frame = _frame("L2")
    for v in _hotel_yaml()["levels"]["L2"]["vertices"]:
        if len(v) > 4 and "lift_cabin" in v[4]:
            lift = lifts[v[4]["lift_cabin"][1]]
            expected = _frame("L1").to_world(lift["x"], lift["y"])
            assert math.dist(frame.to_world(v[0], v[1]), expected) < 0.1


@pytest.mark.parametrize("level", ["L1", "L2"])
def test_hotel_lifts_blocked_or_free(level):
    lift = _hotel_yaml()["lifts"]["Lift1"]
    centre = _frame("L1").to_world(lift["x"], lift["y"])
    blocked = _hotel(level, 0.1)
    free = _hotel(level, 0.1, lifts="free")
    x, y = blocked.world_to_cell(*centre)
    assert not blocked.is_free(x, y)
    assert free.is_free(x, y)


def test_hotel_wall_vertices_are_blocked_and_in_the_world_frame():
    grid = _hotel("L1", 0.05)
    level = _hotel_yaml()["levels"]["L1"]
    scale = _hotel_scale("L1")
    ends = {i for wall in level["walls"] for i in wall[:2]}
    for i in ends:
        px, py = level["vertices"][i][:2]
        wx, wy = px * scale, -py * scale  # RMF flips the image's y axis
        x, y = grid.world_to_cell(wx, wy)
        assert not grid.is_free(x, y)
        cx, cy = grid.cell_to_world(x, y)
        assert math.hypot(cx - wx, cy - wy) <= grid.resolution_m / math.sqrt(2) + 1e-12


def test_hotel_closed_doors_split_the_lobby_floor():
    opened = _hotel("L1", 0.1)
    closed = _hotel("L1", 0.1, doors="closed")
    assert closed.free_cells < opened.free_cells
    labels, _ = ndimage.label(~closed.occupancy)
    # The restaurant's double door is closed now: it and the lobby are apart.
    assert _label_at(closed, labels, *_world("L1", "lobby")) != _label_at(
        closed, labels, *_world("L1", "restaurant")
    )


def test_hotel_provenance():
    grid = _hotel("L1", 0.1)
    assert grid.name == "hotel-L1"
    assert grid.provenance.format == "rmf"
    assert grid.provenance.licence == "Apache-2.0"
    assert grid.provenance.source == str(HOTEL)
    note = grid.provenance.note
    for part in ("L1", "0.1 m", "0.1 m thick", "doors open", "blocked", "lifts blocked"):
        assert part in note


def test_hotel_is_fast():
    start = time.perf_counter()
    load_rmf_level(HOTEL, "L1", resolution_m=0.05)
    # Mostly PyYAML's parse of the 100 kB file; the rasterisation itself takes milliseconds.
    assert time.perf_counter() - start < 2.0


# -- tiny hand-made buildings --------------------------------------------------------------------
SCALE = 0.05  # metres per pixel in the tiny buildings: 200 px measure 10 m


def _tiny() -> dict:
    """A 10 m square room (pixels 100..300) with a 2 m door gap in its bottom wall."""
    verts = [
        [100, 100, 0, "nw"],
        [300, 100, 0, "ne"],
        [300, 300, 0, "se"],
        [100, 300, 0, "sw"],
        [180, 300, 0, "door_w"],
        [220, 300, 0, "door_e"],
    ]
    walls = [[0, 1, {}], [1, 2, {}], [2, 5, {}], [4, 3, {}], [3, 0, {}]]
    level = {
        "elevation": 0,
        "vertices": verts,
        "walls": walls,
        "doors": [[4, 5, {"name": [1, "d1"], "type": [1, "hinged"]}]],
        "floors": [{"vertices": [0, 1, 2, 3], "parameters": {}}],
        "measurements": [[0, 1, {"distance": [3, 10.0]}], [0, 3, {"distance": [3, 10.0]}]],
        "fiducials": [[100, 100, "f1"], [300, 100, "f2"], [300, 300, "f3"]],
    }
    return {"name": "tiny", "coordinate_system": "reference_image", "levels": {"L1": level}}


def _with_lift(data: dict, **changes) -> dict:
    lift = {
        "x": 150,
        "y": 150,
        "width": 2.0,
        "depth": 1.0,
        "yaw": 0,
        "reference_floor_name": "L1",
        "lowest_floor": "L1",
        "highest_floor": "L1",
        "level_doors": {"L1": ["lift_door"]},
        "doors": {"lift_door": {"door_type": 2, "x": 0, "y": -0.5, "width": 1.0}},
    }
    lift.update(changes)
    data["lifts"] = {"Lift1": lift}
    return data


def _write(tmp_path: Path, data, name: str = "tiny.building.yaml") -> Path:
    path = tmp_path / name
    if isinstance(data, bytes):
        path.write_bytes(data)
    elif isinstance(data, str):
        path.write_text(data, encoding="utf-8")
    else:
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _free_at(grid: GridMap, wx: float, wy: float) -> bool:
    x, y = grid.world_to_cell(wx, wy)
    assert grid.in_bounds(x, y)
    return grid.is_free(x, y)


def test_is_rmf_building_yaml():
    assert is_rmf_building_yaml(_tiny())
    assert not is_rmf_building_yaml({"image": "map.pgm", "resolution": 0.05})
    assert not is_rmf_building_yaml({"levels": ["L1"]})
    assert not is_rmf_building_yaml([1, 2])


def test_tiny_world_frame(tmp_path):
    grid = load_rmf_level(_write(tmp_path, _tiny()), "L1", resolution_m=0.1, margin_m=0.5)
    # Vertex (px, py) is at (px * scale, -py * scale) metres: the room spans x 5..15, y -15..-5.
    assert grid.origin_m == pytest.approx((4.5, -15.5, 0.0))
    assert grid.shape == (110, 110)
    for px, py in [(100, 100), (300, 100), (300, 300), (100, 300), (180, 300)]:
        wx, wy = px * SCALE, -py * SCALE
        x, y = grid.world_to_cell(wx + 0.01, wy - 0.01)  # just inside the cell below-right
        assert (x, y) == (round((wx - 4.5) / 0.1), 110 - round((wy + 15.5) / 0.1))
        assert math.dist(grid.cell_to_world(x, y), (wx, wy)) < 0.1
    # Row 0 is the top: the north wall (y = -5 m) is near the top of the grid.
    assert not grid.is_free(55, 5) and grid.is_free(55, 10)


def test_tiny_scale_is_mean_over_measurements(tmp_path):
    data = _tiny()
    data["levels"]["L1"]["measurements"] = [
        [0, 1, {"distance": [3, 10.0]}],  # 0.05 m/px
        [0, 3, {"distance": [3, 12.0]}],  # 0.06 m/px
    ]
    frame = rmf_level_frame(_write(tmp_path, data), "L1")
    assert frame.scale_m_per_px == pytest.approx(0.055)
    assert frame.method == "measurements"
    assert frame.to_world(100, 200) == pytest.approx((5.5, -11.0))


@pytest.mark.parametrize("resolution", [0.05, 0.1])
def test_tiny_doors_open_and_closed(tmp_path, resolution):
    path = _write(tmp_path, _tiny())
    common = {"resolution_m": resolution, "outside": "free", "margin_m": 0.5}
    opened = load_rmf_level(path, "L1", **common)
    closed = load_rmf_level(path, "L1", doors="closed", **common)
    door = (10.0, -15.0)
    assert _free_at(opened, *door) and not _free_at(closed, *door)
    # Only cells in the doorway flip.
    flipped = opened.occupancy != closed.occupancy
    ys, xs = np.nonzero(flipped)
    wx, wy = opened.cell_to_world(xs, ys)
    assert np.all((wx > 9.0 - 0.1) & (wx < 11.0 + 0.1) & (np.abs(wy + 15.0) < 0.05 + resolution))
    inside, outside = (10.0, -10.0), (10.0, -15.3)
    for grid, joined in ((opened, True), (closed, False)):
        labels, _ = ndimage.label(~grid.occupancy, structure=EIGHT)
        a = labels[grid.world_to_cell(*inside)[::-1]]
        b = labels[grid.world_to_cell(*outside)[::-1]]
        assert bool(a == b) == joined


def test_tiny_open_door_on_a_floor_edge_stays_passable(tmp_path):
    # Two rooms whose floor polygons meet exactly along the door's line.
    data = _tiny()
    lv = data["levels"]["L1"]
    lv["vertices"] += [[100, 500, 0, ""], [300, 500, 0, ""]]
    lv["walls"] += [[3, 6, {}], [6, 7, {}], [7, 2, {}]]
    lv["floors"].append({"vertices": [3, 2, 7, 6]})
    grid = load_rmf_level(_write(tmp_path, data), "L1", resolution_m=0.05)
    labels, _ = ndimage.label(~grid.occupancy)
    assert labels[grid.world_to_cell(10, -10)[::-1]] == labels[grid.world_to_cell(10, -20)[::-1]]


def test_tiny_outside_blocked_or_free(tmp_path):
    path = _write(tmp_path, _tiny())
    blocked = load_rmf_level(path, "L1", resolution_m=0.1, margin_m=1.0)
    free = load_rmf_level(path, "L1", resolution_m=0.1, margin_m=1.0, outside="free")
    outside = (4.4, -10.0)  # west of the west wall, in the margin
    assert not _free_at(blocked, *outside) and _free_at(free, *outside)
    assert _free_at(blocked, 10.0, -10.0) and _free_at(free, 10.0, -10.0)
    # The floor counts only inside its polygon: every free cell of `blocked` is in the room or
    # in the doorway's half-wall-thick strip.
    ys, xs = np.nonzero(~blocked.occupancy)
    wx, wy = blocked.cell_to_world(xs, ys)
    assert np.all((wx > 5) & (wx < 15) & (wy > -15.0 - 0.05 - 1e-9) & (wy < -5))
    assert free.free_cells > blocked.free_cells


def test_tiny_holes_are_not_floor(tmp_path):
    data = _tiny()
    lv = data["levels"]["L1"]
    lv["vertices"] += [[200, 150, 0, ""], [250, 150, 0, ""], [250, 200, 0, ""], [200, 200, 0, ""]]
    lv["holes"] = [{"vertices": [6, 7, 8, 9]}]
    grid = load_rmf_level(_write(tmp_path, data), "L1", resolution_m=0.1)
    assert not _free_at(grid, 11.25, -8.75) and _free_at(grid, 9.0, -8.75)
    assert _free_at(load_rmf_level(_write(tmp_path, data), "L1", outside="free"), 11.25, -8.75)


def test_tiny_lift_blocked_or_free(tmp_path):
    path = _write(tmp_path, _with_lift(_tiny()))
    blocked = load_rmf_level(path, "L1", resolution_m=0.05)
    free = load_rmf_level(path, "L1", resolution_m=0.05, lifts="free")
    # Cabin 2 m x 1 m centred at (7.5, -7.5) m, plus RMF's 0.05 m shaft gap on each side.
    half_w, half_d = 1.0 + RMF_LIFT_GAP_M, 0.5 + RMF_LIFT_GAP_M
    for dx, dy in [(0, 0), (half_w - 0.03, 0), (-half_w + 0.03, 0), (0, half_d - 0.03)]:
        assert not _free_at(blocked, 7.5 + dx, -7.5 + dy)
        assert _free_at(free, 7.5 + dx, -7.5 + dy)
    for dx, dy in [(half_w + 0.08, 0), (0, half_d + 0.08)]:
        assert _free_at(blocked, 7.5 + dx, -7.5 + dy)
    blocked_cells = np.count_nonzero(blocked.occupancy & ~free.occupancy)
    area = (2 * half_w) * (2 * half_d) / 0.05**2
    assert area <= blocked_cells <= area + 2 * (2 * half_w + 2 * half_d) / 0.05 + 4


def test_tiny_lift_yaw_turns_the_cabin(tmp_path):
    grid = load_rmf_level(_write(tmp_path, _with_lift(_tiny(), yaw=math.pi / 2)), "L1")
    # Width (2 m) now runs along y, depth (1 m) along x.
    assert not _free_at(grid, 7.5, -7.5 + 0.9) and not _free_at(grid, 7.5 + 0.5, -7.5)
    assert _free_at(grid, 7.5 + 0.7, -7.5) and _free_at(grid, 7.5, -7.5 + 1.2)


def test_tiny_lift_levels(tmp_path):
    data = _with_lift(_tiny(), highest_floor="L2")
    for name, elevation in (("L2", 5), ("L3", 10)):
        level = copy.deepcopy(data["levels"]["L1"])
        level["elevation"] = elevation
        data["levels"][name] = level
    path = _write(tmp_path, data)
    centre = (7.5, -7.5)
    # L2 lies in the shaft's range but the cabin does not open there: blocked even if "free".
    assert not _free_at(load_rmf_level(path, "L2", lifts="free"), *centre)
    # L3 is above the highest floor: no shaft.
    assert _free_at(load_rmf_level(path, "L3"), *centre)
    # A lift that opens on no level is ignored, as in RMF.
    data["lifts"]["Lift1"]["level_doors"] = {}
    assert _free_at(load_rmf_level(_write(tmp_path, data), "L1"), *centre)


def test_tiny_other_levels_are_placed_by_fiducials(tmp_path, caplog):
    data = _tiny()
    # L2's drawing is the same floor at twice the pixel density, turned 30 degrees and shifted.
    angle = math.radians(30)
    c, s = math.cos(angle), math.sin(angle)

    def image(px, py):
        return [2 * (c * px - s * py) + 40.0, 2 * (s * px + c * py) - 25.0]

    level = copy.deepcopy(data["levels"]["L1"])
    level["vertices"] = [[*image(*v[:2]), 0, v[3]] for v in level["vertices"]]
    level["fiducials"] = [[*image(*f[:2]), f[2]] for f in level["fiducials"]]
    level["measurements"] = [[0, 1, {"distance": [3, 1.0]}]]  # wrong on purpose: not used
    data["levels"]["L2"] = level
    path = _write(tmp_path, data)
    ref, frame = rmf_level_frame(path, "L1"), rmf_level_frame(path, "L2")
    assert frame.scale_m_per_px == pytest.approx(SCALE / 2)
    assert "fiducials" in frame.method
    for v1, v2 in zip(data["levels"]["L1"]["vertices"], level["vertices"], strict=True):
        assert frame.to_world(*v2[:2]) == pytest.approx(ref.to_world(*v1[:2]), abs=1e-9)
    g1 = load_rmf_level(path, "L1", resolution_m=0.1)
    g2 = load_rmf_level(path, "L2", resolution_m=0.1)
    assert g2.origin_m == pytest.approx(g1.origin_m, abs=1e-9)
    assert np.array_equal(g1.occupancy, g2.occupancy)
    # Without shared fiducials a level falls back to its own measurements, with a warning.
    level["fiducials"] = []
    with caplog.at_level(logging.WARNING, logger="maps.rmf"):
        frame = rmf_level_frame(_write(tmp_path, data), "L2")
    assert frame.method == "its own measurements" and "fewer than two fiducials" in caplog.text
    assert frame.scale_m_per_px == pytest.approx(1.0 / math.dist(image(100, 100), image(300, 100)))


def test_tiny_reference_level_name(tmp_path):
    data = _tiny()
    data["levels"]["L0"] = copy.deepcopy(data["levels"]["L1"])
    data["levels"]["L0"]["measurements"] = [[0, 1, {"distance": [3, 20.0]}]]
    data["reference_level_name"] = "L0"
    path = _write(tmp_path, data)
    assert rmf_level_frame(path, "L0").scale_m_per_px == pytest.approx(0.1)
    assert rmf_level_frame(path, "L1").scale_m_per_px == pytest.approx(0.1)  # by fiducials


def _single_wall(a, b, **extra) -> dict:
    level = {
        "vertices": [[a[0], a[1], 0, ""], [b[0], b[1], 0, ""], [0, 0, 0, ""], [200, 0, 0, ""]],
        "walls": [[0, 1, {}]],
        "measurements": [[2, 3, {"distance": [3, 10.0]}]],
    }
    level.update(extra)
    return {"name": "wall", "levels": {"L1": level}}


@pytest.mark.parametrize("resolution", [0.05, 0.1])
@pytest.mark.parametrize("thickness", [0.05, 0.1, 0.3, 0.55])
def test_wall_thickness_band(tmp_path, thickness, resolution):
    path = _write(tmp_path, _single_wall((100, 200), (300, 200)))
    grid = load_rmf_level(
        path,
        "L1",
        resolution_m=resolution,
        wall_thickness_m=thickness,
        outside="free",
        margin_m=1.0,
    )
    x, _ = grid.world_to_cell(10.0, -10.0)
    across = np.count_nonzero(grid.occupancy[:, x])
    # A band w cells wide overlaps ceil(w) cells, or one more where it straddles a boundary.
    width = math.ceil(thickness / resolution - 1e-9)
    assert width <= across <= width + 1
    # RMF's wall reaches half a thickness past its end vertices.
    _, y = grid.world_to_cell(10.0, -10.0)
    along = np.count_nonzero(grid.occupancy[y, :])
    length = math.ceil((10.0 + thickness) / resolution - 1e-9)
    assert length <= along <= length + 1


def _gap_to_wall(grid: GridMap, a, b, thickness: float) -> np.ndarray:
    """Per cell, the widest separation between its square and RMF's rectangle around wall
    ``a``-``b`` over the four separating axes (both shapes' edges): negative where they overlap.
    """
    res = grid.resolution_m
    pa, pb = np.array(a, float) * [SCALE, -SCALE], np.array(b, float) * [SCALE, -SCALE]
    centre, length = (pa + pb) / 2, float(np.linalg.norm(pb - pa))
    u = (pb - pa) / length
    n = np.array([-u[1], u[0]])
    hl, ht = (length + thickness) / 2, thickness / 2
    ys, xs = np.mgrid[0 : grid.height, 0 : grid.width]
    cx, cy = grid.cell_to_world(xs, ys)
    offsets = np.array([(sx, sy) for sx in (-1, 1) for sy in (-1, 1)]) * res / 2
    kx = cx[..., None] + offsets[:, 0] - centre[0]
    ky = cy[..., None] + offsets[:, 1] - centre[1]
    along, across = kx * u[0] + ky * u[1], kx * n[0] + ky * n[1]
    rect = np.array([centre + p + q for p in (-hl * u, hl * u) for q in (-ht * n, ht * n)])
    gaps = [
        along.min(-1) - hl,
        -hl - along.max(-1),
        across.min(-1) - ht,
        -ht - across.max(-1),
        rect[:, 0].min() - (cx + res / 2),
        (cx - res / 2) - rect[:, 0].max(),
        rect[:, 1].min() - (cy + res / 2),
        (cy - res / 2) - rect[:, 1].max(),
    ]
    return np.max(gaps, axis=0)


@pytest.mark.parametrize("thickness", [0.0, 0.1, 0.27])
@pytest.mark.parametrize("b", [(300, 263), (180, 300), (251, 300), (100, 290)])
def test_wall_rasterisation_is_exact(tmp_path, thickness, b):
    """Blocked cells are exactly those whose square overlaps RMF's wall rectangle."""
    a = (100, 110)
    path = _write(tmp_path, _single_wall(a, b))
    grid = load_rmf_level(
        path, "L1", resolution_m=0.05, wall_thickness_m=thickness, outside="free", margin_m=0.4
    )
    gap = _gap_to_wall(grid, a, b, thickness)
    assert np.all(grid.occupancy[gap < -1e-9])
    assert not np.any(grid.occupancy[gap > 1e-9])


@pytest.mark.parametrize("thickness", [0.0, 0.02, RMF_WALL_THICKNESS_M])
@pytest.mark.parametrize("resolution", [0.05, 0.07, 0.1])
@pytest.mark.parametrize("corner", [(300, 300), (300, 230), (240, 300), (300, 137)])
def test_diagonal_wall_leaves_no_diagonal_gap(tmp_path, thickness, resolution, corner):
    data = _tiny()
    lv = data["levels"]["L1"]
    lv["doors"] = []
    lv["walls"] = [[0, 1, {}], [1, 2, {}], [2, 3, {}], [3, 0, {}], [0, 6, {}]]
    lv["vertices"].append([*corner, 0, "diagonal_end"])
    path = _write(tmp_path, data)
    for margin in (0.0, 0.013, 0.25):  # shift the grid against the wall
        grid = load_rmf_level(
            path, "L1", resolution_m=resolution, wall_thickness_m=thickness, margin_m=margin
        )
        labels, _ = ndimage.label(~grid.occupancy, structure=EIGHT)
        # A point on each side of the wall from (5, -5) to the corner.
        cx, cy = corner[0] * SCALE, -corner[1] * SCALE
        d = np.array([cx - 5.0, cy + 5.0]) / math.hypot(cx - 5.0, cy + 5.0)
        mid = np.array([5.0, -5.0]) + d * 0.5 * math.hypot(cx - 5.0, cy + 5.0)
        normal = np.array([-d[1], d[0]])
        a = mid + normal * 0.4
        b = mid - normal * 0.4
        assert _label_at(grid, labels, *a) != _label_at(grid, labels, *b)


def test_zero_length_wall_is_a_square(tmp_path):
    grid = load_rmf_level(
        _write(tmp_path, _single_wall((100, 200), (100, 200))),
        "L1",
        resolution_m=0.05,
        wall_thickness_m=0.3,
        outside="free",
    )
    ys, xs = np.nonzero(grid.occupancy)
    assert 6 <= np.ptp(xs) + 1 <= 7 and 6 <= np.ptp(ys) + 1 <= 7


def test_name_and_licence(tmp_path):
    path = _write(tmp_path, _tiny())
    grid = load_rmf_level(path, "L1")
    assert grid.name == "tiny-L1" and grid.provenance.licence == ""
    assert load_rmf_level(path, "L1", name="room", licence="CC0-1.0").name == "room"
    (tmp_path / "package.xml").write_text(
        "<package><license>Apache License 2.0</license></package>"
    )
    assert load_rmf_level(path, "L1").provenance.licence == "Apache-2.0"
    (tmp_path / "package.xml").write_text("<package><license>BSD</license></package>")
    assert load_rmf_level(path, "L1").provenance.licence == "BSD"
    data = _tiny()
    del data["name"]
    assert load_rmf_level(_write(tmp_path, data, "plain.building.yaml"), "L1").name == "plain-L1"


# -- errors ------------------------------------------------------------------------------------
def _broken(change) -> dict:
    data = _tiny()
    change(data["levels"]["L1"], data)
    return data


MALFORMED = {
    "not a building": (lambda lv, d: d.pop("levels"), "not an Open-RMF building file"),
    "levels empty": (lambda lv, d: d.update(levels={}), "no levels"),
    "level not a mapping": (lambda lv, d: d["levels"].update(L1=[1]), "level 'L1': expected"),
    "wall index": (lambda lv, d: lv["walls"].append([0, 6, {}]), "walls[5]: vertex index 6"),
    "negative index": (lambda lv, d: lv["walls"].append([-1, 0, {}]), "walls[5]: vertex index -1"),
    "bool index": (lambda lv, d: lv["walls"].append([True, 0, {}]), "walls[5]: vertex index"),
    "short wall": (lambda lv, d: lv["walls"].append([0]), "walls[5]: expected [v1, v2"),
    "walls not a list": (lambda lv, d: lv.update(walls={"a": 1}), "'walls' must be a list"),
    "door index": (lambda lv, d: lv["doors"].append([4, 99, {}]), "doors[1]: vertex index 99"),
    "floor index": (lambda lv, d: lv["floors"].append({"vertices": [0, 1, 9]}), "floors[1]"),
    "floor entry": (lambda lv, d: lv["floors"].append([0, 1, 2]), "floors[1]: expected a mapping"),
    "vertex text": (lambda lv, d: lv["vertices"][2].__setitem__(0, "x"), "vertices[2]: x and y"),
    "vertex nan": (lambda lv, d: lv["vertices"][2].__setitem__(1, math.nan), "vertices[2]"),
    "vertex short": (lambda lv, d: lv["vertices"].__setitem__(1, [5]), "vertices[1]: expected"),
    "no measurements": (lambda lv, d: lv.pop("measurements"), "no measurements, so its scale"),
    "measurement distance missing": (
        lambda lv, d: lv["measurements"][1].__setitem__(2, {}),
        "measurements[1]: expected a positive distance",
    ),
    "measurement zero": (
        lambda lv, d: lv["measurements"][0][2].update(distance=[3, 0.0]),
        "measurements[0]: expected a positive distance",
    ),
    "measurement negative": (
        lambda lv, d: lv["measurements"][0][2].update(distance=[3, -2.0]),
        "positive distance",
    ),
    "measurement text": (
        lambda lv, d: lv["measurements"][0][2].update(distance=[3, "ten"]),
        "positive distance",
    ),
    "measurement zero length": (
        lambda lv, d: lv["measurements"].append([1, 1, {"distance": [3, 1.0]}]),
        "measurements[2]: its two vertices coincide",
    ),
    "measurement index": (
        lambda lv, d: lv["measurements"].append([0, 40, {"distance": [3, 1.0]}]),
        "measurements[2]: vertex index 40",
    ),
    "nothing to draw": (
        lambda lv, d: [lv.pop(k) for k in ("walls", "doors", "floors")],
        "no walls, doors or floors",
    ),
    "coordinate system": (
        lambda lv, d: d.update(coordinate_system="web_mercator"),
        "coordinate_system 'web_mercator' is not supported",
    ),
    "reference level": (
        lambda lv, d: d.update(reference_level_name="B2"),
        "reference_level_name 'B2' is not a level",
    ),
    "lift floor": (
        lambda lv, d: _with_lift(d, highest_floor="L9"),
        "lift 'Lift1': highest_floor 'L9' is not a level",
    ),
    "lift size": (lambda lv, d: _with_lift(d, width="wide"), "lift 'Lift1': width must be"),
    "lift negative size": (lambda lv, d: _with_lift(d, depth=-1.0), "width and depth must be"),
    "lift reference": (
        lambda lv, d: _with_lift(d, reference_floor_name="roof"),
        "reference_floor_name 'roof' is not a level",
    ),
    "lifts not a mapping": (lambda lv, d: d.update(lifts=[1]), "'lifts' must be a mapping"),
    "elevation": (
        lambda lv, d: (_with_lift(d), lv.update(elevation="ground")),
        "elevation must be a number",
    ),
    "fiducials": (
        lambda lv, d: (
            d["levels"].update(L2=copy.deepcopy(lv)),
            d["levels"]["L2"]["fiducials"].__setitem__(0, [1, "y", "f1"]),
        ),
        "level 'L2': fiducials[0]",
    ),
    "coinciding fiducials": (
        lambda lv, d: (
            d["levels"].update(L2=copy.deepcopy(lv)),
            d["levels"]["L2"]["fiducials"].__setitem__(1, [100, 100, "f2"]),
        ),
        "coincide, so they give no scale",
    ),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_malformed_inputs(tmp_path, case):
    change, message = MALFORMED[case]
    path = _write(tmp_path, _broken(change))
    level = "L2" if "fiducial" in case else "L1"
    with pytest.raises(MapFormatError) as info:
        load_rmf_level(path, level)
    assert message in str(info.value)
    assert str(path) in str(info.value)


def test_unknown_level_lists_the_levels(tmp_path):
    path = _write(tmp_path, _tiny())
    with pytest.raises(MapFormatError, match=r"unknown level 'L7': levels are 'L1'"):
        load_rmf_level(path, "L7")
    with pytest.raises(MapFormatError, match="unknown level"):
        rmf_level_frame(HOTEL, "L4")


@pytest.mark.parametrize(
    "content, message",
    [
        (b"levels: [unclosed", "invalid YAML"),
        (b"\xff\xfe\x00garbage", "not UTF-8"),
        (b"", "found empty"),
        (b"image: map.pgm\nresolution: 0.05\n", "not an Open-RMF building file"),
    ],
)
def test_unreadable_files(tmp_path, content, message):
    path = _write(tmp_path, content)
    with pytest.raises(MapFormatError, match=message):
        rmf_levels(path)
    with pytest.raises(MapFormatError, match=message):
        load_rmf_level(path, "L1")


def test_missing_file(tmp_path):
    with pytest.raises(MapFormatError, match="file not found"):
        load_rmf_level(tmp_path / "none.building.yaml", "L1")


def test_too_large_grid_is_refused(tmp_path):
    with pytest.raises(MapTooLargeError):
        load_rmf_level(_write(tmp_path, _tiny()), "L1", resolution_m=1e-5)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"resolution_m": 0}, "resolution_m must be a positive"),
        ({"resolution_m": -0.05}, "resolution_m must be a positive"),
        ({"resolution_m": math.nan}, "resolution_m must be a positive"),
        ({"resolution_m": math.inf}, "resolution_m must be a positive"),
        ({"resolution_m": "fine"}, "resolution_m must be a positive"),
        ({"wall_thickness_m": -0.1}, "wall_thickness_m must be"),
        ({"wall_thickness_m": math.inf}, "wall_thickness_m must be"),
        ({"margin_m": -1}, "margin_m must be"),
        ({"doors": "ajar"}, "doors must be one of 'open', 'closed'"),
        ({"outside": "maybe"}, "outside must be one of 'blocked', 'free'"),
        ({"lifts": "up"}, "lifts must be one of 'blocked', 'free'"),
    ],
)
def test_bad_arguments(tmp_path, kwargs, message):
    path = _write(tmp_path, _tiny())
    with pytest.raises(ValueError, match=message) as info:
        load_rmf_level(path, "L1", **kwargs)
    assert not isinstance(info.value, MapFormatError)


# -- fuzzing -----------------------------------------------------------------------------------
def _fuzz_seed() -> dict:
    data = _with_lift(_tiny(), highest_floor="L2")
    data["levels"]["L2"] = copy.deepcopy(data["levels"]["L1"])
    data["levels"]["L2"]["elevation"] = 3
    return data


def _paths(node, prefix=()):
    """Every path into a nested structure of dicts and lists."""
    yield prefix
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _paths(value, (*prefix, i))


SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
VALUES = st.one_of(
    SCALARS,
    st.lists(SCALARS, max_size=4),
    st.dictionaries(st.text(max_size=6), SCALARS, max_size=3),
    st.integers(min_value=-3, max_value=12),  # indices near and out of range
)


@settings(
    # Each example writes and loads a small file (a few ms); 300 examples keep the test to a
    # few seconds while hitting each of the seed's ~150 keys and values a few times. (A run of
    # 4,000 examples found nothing more.)
    max_examples=300,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(data=st.data())
def test_fuzz_mutated_buildings(data):
    building = _fuzz_seed()
    for _ in range(data.draw(st.integers(min_value=1, max_value=4), label="mutations")):
        paths = [p for p in _paths(building) if p]
        if not paths:
            break
        path = data.draw(st.sampled_from(paths), label="path")
        parent = building
        for key in path[:-1]:
            parent = parent[key]
        if data.draw(st.booleans(), label="drop"):
            del parent[path[-1]]
        else:
            parent[path[-1]] = data.draw(VALUES, label="value")
    levels = building.get("levels")
    names = [str(k) for k in levels] if isinstance(levels, dict) and levels else ["L1"]
    _expect_grid_or_format_error(
        yaml.safe_dump(building, sort_keys=False).encode(),
        data.draw(st.sampled_from(names), label="level"),
        data.draw(st.sampled_from(["blocked", "free"]), label="lifts"),
    )


@settings(max_examples=100, deadline=None)  # arbitrary bytes are rejected quickly
@given(content=st.binary(max_size=400))
def test_fuzz_arbitrary_bytes(content):
    _expect_grid_or_format_error(content, "L1", "blocked")


def _expect_grid_or_format_error(content: bytes, level: str, lifts: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzz.building.yaml"
        path.write_bytes(content)
        try:
            grid = load_rmf_level(path, level, resolution_m=0.25, lifts=lifts)
        except MapFormatError:
            return
        assert isinstance(grid, GridMap)
        assert grid.occupancy.dtype == bool and grid.occupancy.ndim == 2
