"""Hand-drawn grid YAML maps (the paper's reconstructions use this format)."""

from __future__ import annotations

import pytest

import maps
from maps import MapFormatError
from maps.catalog import DATA_DIR
from maps.gridyaml import load_grid_yaml, load_grid_yaml_queries

VALID = """\
name: tiny
resolution_m: 0.25
grid: |
  ..#
  ...
queries:
  - {name: q, start: [0, 0], goal: [2, 1]}
"""


def write(tmp_path, text):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    return path


def test_valid_file(tmp_path):
    path = write(tmp_path, VALID)
    grid = load_grid_yaml(path)
    assert grid.name == "tiny" and grid.resolution_m == 0.25
    assert grid.occupancy.astype(int).tolist() == [[0, 0, 1], [0, 0, 0]]
    (query,) = load_grid_yaml_queries(path)
    assert (query.name, query.start, query.goal, query.optimal_length) == (
        "q",
        (0, 0),
        (2, 1),
        None,
    )
    assert maps.load(path).shape == (2, 3)  # the dispatcher recognises the format


@pytest.mark.parametrize(
    ("replace", "fragment"),
    [
        (("name: tiny", "nmae: tiny"), "unknown key 'nmae'"),
        (("  ...\n", "  ....\n"), "grid row 1 has 4 cells, expected 3"),
        (("  ..#", "  ..X"), "grid row 0, column 2: 'X'"),
        (("resolution_m: 0.25", "resolution_m: -1"), "resolution_m must be positive"),
        (("resolution_m: 0.25", "resolution_m: fine"), "resolution_m must be a number"),
        (("goal: [2, 1]", "goal: [2, 0]"), "queries[0].goal (2, 0) is not a free cell"),
        (("goal: [2, 1]", "goal: [9, 9]"), "queries[0].goal (9, 9) is not a free cell"),
        (("start: [0, 0]", "start: [0]"), "queries[0].start must be [x, y]"),
        (("{name: q, ", "{nom: q, "), "exactly the keys name, start and goal"),
    ],
)
def test_malformed(tmp_path, replace, fragment):
    path = write(tmp_path, VALID.replace(*replace))
    with pytest.raises(MapFormatError) as info:
        load_grid_yaml(path)
    assert fragment in str(info.value) and str(path) in str(info.value)


def test_missing_grid(tmp_path):
    with pytest.raises(MapFormatError, match="'grid' must be a non-empty"):
        load_grid_yaml(write(tmp_path, "grid: ''\n"))


@pytest.mark.parametrize("size", [10, 20, 50])
def test_paper_maps_are_declared_reconstructions_with_a_free_query(size):
    path = DATA_DIR / "paper" / f"paper-{size}x{size}.yaml"
    text = path.read_text()
    assert text.startswith("# RECONSTRUCTION — not the paper's data.")
    grid = maps.load(f"paper-{size}x{size}")
    assert grid.shape == (size, size)
    assert "reconstruction" in grid.provenance.note
    occupied = 1 - grid.free_cells / grid.occupancy.size
    assert 0.05 < occupied < 0.35  # "several sparse obstacles"
    (query,) = maps.entry(f"paper-{size}x{size}").queries()
    assert query.name == "paper"
    assert grid.is_free(*query.start) and grid.is_free(*query.goal)
