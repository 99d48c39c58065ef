"""A map given by its file keeps a name of its own in the results: two levels of one building
file are two maps (not one whose rows mix both), the name is the path as the experiment writes
it, and the report's figures of a map named by a path are files that can be written."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

import maps
from study import cli
from study.experiment import load_experiment
from study.run.runner import plan
from study.units import row_map

HOTEL = maps.entry("rmf-hotel-L1").path.parent


def building_experiment(tmp_path: Path, planners: str = "{astar: {planner: astar}}") -> Path:
    """An experiment over two levels of a copy of the hotel's building file, in a folder
    whose name has a space, next to one catalogue map."""
    shutil.copytree(HOTEL, tmp_path / "my maps")
    path = tmp_path / "levels.yaml"
    path.write_text(
        "name: levels\nseed: 3\nruns: 1\ntime_limit_s: 1.0\nresolution_m: 0.5\n"
        "maps:\n"
        "  - {map: my maps/hotel.building.yaml, options: {level: L1}}\n"
        "  - {map: my maps/hotel.building.yaml, options: {level: L2}}\n"
        "  - paper-10x10\n"
        "queries: {random: {count: 1, seed: 1, min_distance_cells: 4}}\n"
        f"planners: {planners}\n"
    )
    return path


def test_two_levels_of_one_file_are_two_maps_named_as_the_file_writes_them(tmp_path):
    units = plan(load_experiment(building_experiment(tmp_path)))
    names = [u.map for u in units]
    assert names == [
        "my maps/hotel.building.yaml [level=L1]",
        "my maps/hotel.building.yaml [level=L2]",
        "paper-10x10",
    ]
    source = str((tmp_path / "my maps" / "hotel.building.yaml").resolve())
    assert [u.map_source for u in units] == [source, source, ""]
    # A catalogue map's unit is described (and keyed) as before the file's source existed.
    assert "map_source" not in units[2].describe()
    assert units[0].key() != units[1].key()


def test_a_report_on_two_levels_of_one_file_keeps_them_apart(tmp_path, capsys):
    experiment = building_experiment(tmp_path)
    out = tmp_path / "results"
    assert cli.main(["run", str(experiment), "--out", str(out), "--workers", "1"]) == 0
    runs = pd.read_parquet(out / "runs.parquet")
    levels = runs.groupby("map")["map_options"].unique()
    assert levels.loc["my maps/hotel.building.yaml [level=L1]"].tolist() == ['{"level": "L1"}']
    assert levels.loc["my maps/hotel.building.yaml [level=L2]"].tolist() == ['{"level": "L2"}']
    for name, level in (("L1", "rmf-hotel-L1"), ("L2", "rmf-hotel-L2")):
        grid = row_map(runs, f"my maps/hotel.building.yaml [level={name}]")
        assert grid.shape == maps.load(level).at_resolution(0.5).shape

    capsys.readouterr()
    assert cli.main(["report", str(out)]) == 0, capsys.readouterr().err
    report = (out / "report.md").read_text()
    figures = sorted(p.name for p in (out / "figures").glob("pareto-*.png"))
    assert len(figures) == 3, figures
    for figure in figures:
        assert f"figures/{figure}" in report
    assert "my maps/hotel.building.yaml [level=L2]" in report


@pytest.mark.parametrize("name", ["a/b", "a b", "a\\b", "..", "é:*?", "x" * 400])
def test_a_figure_named_after_any_map_is_a_file_name(tmp_path, name):
    from study.report.document import file_stem

    stem = file_stem(f"pareto-{name}")
    assert "/" not in stem and len(stem.encode()) < 200
    (tmp_path / f"{stem}.png").write_bytes(b"")
