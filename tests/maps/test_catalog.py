"""The catalogue: every shipped map loads, and any supported file loads by path."""

from __future__ import annotations

import csv

import pytest

import maps
from maps import MapFormatError
from maps.catalog import DATA_DIR

EXPECTED_FAMILIES = {"paper": 3, "movingai": 16, "ros": 7, "rmf": 3}


def test_catalogue_holds_every_family():
    families = [e.family for e in maps.catalog()]
    assert {f: families.count(f) for f in set(families)} == EXPECTED_FAMILIES
    assert len(set(maps.catalog_names())) == len(families)


@pytest.mark.parametrize("name", maps.catalog_names())
def test_every_entry_loads(name):
    entry = maps.entry(name)
    grid = maps.load(name)
    assert grid.name == name
    assert 0 < grid.free_cells <= grid.occupancy.size  # the empty-* maps have no obstacle
    assert entry.path.is_file() and entry.licence
    assert maps.load(name) is grid  # immutable maps are loaded once


def test_every_shipped_data_file_is_in_the_manifest():
    with open(DATA_DIR / "MANIFEST.csv", newline="") as fh:
        listed = {row["path"] for row in csv.DictReader(fh)}
    shipped = {
        str(p.relative_to(DATA_DIR))
        for p in DATA_DIR.rglob("*")
        if p.is_file() and p.parent != DATA_DIR and "paper" not in p.parts
    }
    assert shipped == listed


def test_files_load_by_path_with_format_detection():
    ros = maps.load(DATA_DIR / "ros" / "aws_bookstore" / "map.yaml")
    assert ros.provenance.format == "ros" and ros.resolution_m == pytest.approx(0.05)
    building = DATA_DIR / "rmf_hotel" / "hotel.building.yaml"
    with pytest.raises(MapFormatError, match="needs a level; levels: 'L1', 'L2', 'L3'"):
        maps.load(building)
    level = maps.load(building, level="L3", resolution_m=0.2)
    assert level.provenance.format == "rmf" and level.resolution_m == 0.2
    assert maps.load(DATA_DIR / "paper" / "paper-20x20.yaml").provenance.format == "gridyaml"


def test_unrecognised_yaml(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("just: a mapping\n")
    with pytest.raises(MapFormatError, match="not a map YAML"):
        maps.load(path)


def test_unknown_entry_lists_the_names():
    with pytest.raises(KeyError, match="known: paper-10x10"):
        maps.entry("nope")
