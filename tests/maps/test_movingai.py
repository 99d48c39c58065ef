"""Moving AI .map/.scen loaders and the .map writer, on shipped and hand-made files."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

import maps
from maps import MapFormatError, load_movingai_map, load_scenarios, write_movingai_map
from maps.catalog import DATA_DIR

SHIPPED = sorted((DATA_DIR / "movingai").rglob("*.map"))


def write(tmp_path: Path, text: str, name: str = "m.map", newline: str = "\n") -> Path:
    path = tmp_path / name
    path.write_bytes(text.replace("\n", newline).encode("ascii"))
    return path


def header(h: int, w: int) -> str:
    return f"type octile\nheight {h}\nwidth {w}\nmap\n"


def count_chars_independently(path: Path) -> tuple[int, int, dict[str, int]]:
    """Free-cell count straight from the file's characters, without the loader."""
    lines = path.read_text().splitlines()
    h = int(lines[1].split()[1])
    w = int(lines[2].split()[1])
    body = "".join(lines[4 : 4 + h])
    counts = {c: body.count(c) for c in set(body)}
    return h, w, counts


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_maps_load_with_independent_counts(path):
    h, w, counts = count_chars_independently(path)
    grid = load_movingai_map(path)
    assert grid.shape == (h, w)
    assert grid.free_cells == counts.get(".", 0) + counts.get("G", 0) + counts.get("S", 0)
    assert grid.resolution_m == 1.0
    assert grid.provenance.format == "movingai"


def test_manifest_dims_agree_with_loaded_maps():
    with open(DATA_DIR / "MANIFEST.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["path"].endswith(".map")]
    assert len(rows) == len(SHIPPED)
    for row in rows:
        grid = load_movingai_map(DATA_DIR / row["path"])
        assert row["dims"].startswith(f"{grid.width}x{grid.height}")


def test_every_character_class(tmp_path):
    path = write(tmp_path, header(1, 7) + ".G@OTSW\n")
    assert load_movingai_map(path).occupancy.tolist() == [[0, 0, 1, 1, 1, 0, 1]]
    swamp_blocked = load_movingai_map(path, swamp="blocked", water="free")
    assert swamp_blocked.occupancy.tolist() == [[0, 0, 1, 1, 1, 1, 0]]


def test_crlf_and_orientation(tmp_path):
    path = write(tmp_path, header(2, 3) + "..@\n@..\n", newline="\r\n")
    grid = load_movingai_map(path)
    # row 0 is the top line, x the column
    assert grid.occupancy[0, 2] and grid.occupancy[1, 0]
    assert grid.is_free(0, 0) and not grid.is_free(2, 0) and not grid.is_free(0, 1)


def test_trailing_blank_lines_are_fine(tmp_path):
    grid = load_movingai_map(write(tmp_path, header(1, 2) + "..\n\n\n"))
    assert grid.shape == (1, 2)


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("type tile\nheight 1\nwidth 1\nmap\n.\n", 1, "must be 'octile'"),
        ("type octile\nheight x\nwidth 1\nmap\n.\n", 2, "positive whole number"),
        ("type octile\nheight 0\nwidth 1\nmap\n", 2, "positive whole number"),
        ("type octile\nwidth 1\nmap\n.\n", 3, "no 'height' line"),
        ("type octile\nheight 1\nheight 1\nwidth 1\nmap\n.\n", 3, "appears twice"),
        ("hello\n", 1, "expected a header line"),
        ("type octile\nheight 1\nwidth 1\n", 3, "no 'map' line"),
        (
            "type octile\nheight 2\nwidth 2\nmap\n..\n",
            6,
            "expected 2 map rows after 'map', found 1",
        ),
        ("type octile\nheight 1\nwidth 3\nmap\n..\n", 5, "has 2 characters, expected width 3"),
        (
            "type octile\nheight 1\nwidth 3\nmap\n.x.\n",
            5,
            "unknown terrain character 'x' at column 1",
        ),
        ("type octile\nheight 1\nwidth 1\nmap\n.\n.\n", 6, "unexpected text after"),
    ],
)
def test_malformed_maps(tmp_path, text, line, fragment):
    path = write(tmp_path, text)
    with pytest.raises(MapFormatError) as info:
        load_movingai_map(path)
    assert info.value.line == line
    assert fragment in str(info.value)
    assert str(path) in str(info.value)


def test_non_ascii_and_missing_files(tmp_path):
    path = tmp_path / "u.map"
    path.write_bytes(header(1, 1).encode() + b"\xc3\xa9\n")
    with pytest.raises(MapFormatError, match="non-ASCII byte 0xc3"):
        load_movingai_map(path)
    with pytest.raises(MapFormatError, match="file not found"):
        load_movingai_map(tmp_path / "missing.map")
    with pytest.raises(MapFormatError, match="directory"):
        load_movingai_map(tmp_path)


def test_huge_declared_size_is_refused_before_allocation(tmp_path):
    path = write(tmp_path, "type octile\nheight 100000000\nwidth 100000000\nmap\n.\n")
    with pytest.raises(maps.MapTooLargeError, match=r"10,000,000,000,000,000 cells"):
        load_movingai_map(path)


@pytest.mark.parametrize("seed", range(5))
def test_writer_round_trip_is_exact(tmp_path, seed):
    rng = np.random.default_rng(seed)
    h, w = rng.integers(1, 40, size=2)
    occ = rng.random((h, w)) < rng.random()
    grid = maps.GridMap(occ, name="r")
    path = tmp_path / "r.map"
    write_movingai_map(grid, path)
    again = load_movingai_map(path)
    np.testing.assert_array_equal(again.occupancy, occ)
    write_movingai_map(again, tmp_path / "r2.map")
    assert (tmp_path / "r2.map").read_bytes() == path.read_bytes()


def test_writer_round_trips_a_shipped_map(tmp_path):
    original = load_movingai_map(DATA_DIR / "movingai" / "dao" / "arena.map")
    write_movingai_map(original, tmp_path / "arena.map")
    np.testing.assert_array_equal(
        load_movingai_map(tmp_path / "arena.map").occupancy, original.occupancy
    )


# -- scenarios ---------------------------------------------------------------------------------

SCENARIO_FILES = sorted((DATA_DIR / "movingai").rglob("*.scen"))


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_shipped_scenarios_load_against_their_map(path):
    entry = next(e for e in maps.catalog() if e.scenario_path == path)
    grid = entry.load()
    scenarios = load_scenarios(path, grid)
    expected = sum(1 for line in path.read_text().splitlines()[1:] if line.strip())
    assert len(scenarios) == expected
    for sc in scenarios[:: max(1, len(scenarios) // 50)]:
        assert grid.is_free(*sc.start) and grid.is_free(*sc.goal)
        assert sc.optimal_length >= 0


def test_scenario_fields_and_path_in_map_field(tmp_path):
    grid_path = write(tmp_path, header(3, 4) + "....\n....\n....\n", name="room.map")
    grid = load_movingai_map(grid_path)
    scen = tmp_path / "room.map.scen"
    scen.write_text("version 1\n3\tmaps/dao/room.map\t4\t3\t0\t1\t3\t2\t3.41421356\n\n")
    (sc,) = load_scenarios(scen, grid)
    assert sc.start == (0, 1) and sc.goal == (3, 2)
    assert sc.optimal_length == pytest.approx(3.41421356)
    assert sc.bucket == 3 and sc.line == 2 and sc.name == "room.map.scen:2"


def test_scenario_version_with_crlf_and_spaces_in_map_name(tmp_path):
    scen = tmp_path / "s.scen"
    scen.write_bytes(b"version 1.0\r\n0\tmy map.map\t2\t2\t0\t0\t1\t1\t1.41421\r\n")
    (sc,) = load_scenarios(scen)
    assert sc.map_name == "my map.map"


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        ("version 2\n", "expected 'version 1'"),
        ("", "expected 'version 1'"),
        ("version 1\n0\tm.map\t4\t3\t0\t0\t1\n", "expected 9 fields"),
        ("version 1\n0\tm.map\t4\tthree\t0\t0\t1\t1\t1\n", "field height must be a whole number"),
        ("version 1\n0\tm.map\t4\t3\t0\t0\t1\t1\tfar\n", "optimal_length must be a number"),
        ("version 1\n0\tm.map\t4\t3\t0\t0\t1\t1\t-1\n", "finite number >= 0"),
        ("version 1\n0\tm.map\t4\t3\t0\t0\t1\t1\tnan\n", "finite number >= 0"),
        ("version 1\n0\tm.map\t4\t3\t4\t0\t1\t1\t1\n", "start (4, 0) is outside the 4x3 map"),
        ("version 1\n0\tother.map\t4\t3\t0\t0\t1\t1\t1\n", "is for map 'other.map', not 'm.map'"),
        ("version 1\n0\tm.map\t5\t3\t0\t0\t1\t1\t1\n", "declares a 5x3 map"),
    ],
)
def test_malformed_scenarios(tmp_path, body, fragment):
    grid = load_movingai_map(write(tmp_path, header(3, 4) + "....\n" * 3, name="m.map"))
    scen = tmp_path / "bad.scen"
    scen.write_text(body)
    with pytest.raises(MapFormatError) as info:
        load_scenarios(scen, grid)
    assert fragment in str(info.value) and str(scen) in str(info.value)
