"""An Open-RMF door's cells, by its name: what the level with its doors closed blocks there."""

from __future__ import annotations

import numpy as np
import pytest

import planners
from study.replan.doors import building_of, door_cells, door_segments
from study.units import load_run_map

LEVEL = "rmf-hotel-L1"
OPTIONS = {"resolution_m": 0.1}


@pytest.fixture(scope="module")
def grids():
    return load_run_map(LEVEL, OPTIONS), load_run_map(LEVEL, {**OPTIONS, "doors": "closed"})


def test_the_doors_together_are_what_the_closed_level_blocks(grids):
    opened, closed = grids
    path, level, _ = building_of(LEVEL, OPTIONS)
    names = list(door_segments(path, level))
    assert names == ["L1_door1", "L1_door2", "L1_door3", "L1_door4", "L1_door5"]
    every = np.concatenate([door_cells(opened, LEVEL, OPTIONS, None, n) for n in names])
    mask = np.zeros(opened.shape, dtype=bool)
    mask[every[:, 1], every[:, 0]] = True
    assert not np.asarray(opened.occupancy)[mask].any()
    np.testing.assert_array_equal(mask, closed.occupancy & ~opened.occupancy)


def test_a_closed_door_cuts_the_way_through_it(grids):
    opened, _ = grids
    cells = door_cells(opened, LEVEL, OPTIONS, None, "L1_door2")
    occ = np.asarray(opened.occupancy).copy()
    start, goal = (94, 86), (94, 166)
    through = planners.solve("astar", occ, start, goal)
    assert through.solved and {tuple(c) for c in cells.tolist()} & set(through.path)
    occ[cells[:, 1], cells[:, 0]] = True
    assert not planners.solve("astar", occ, start, goal).solved


def test_an_unknown_door_lists_the_levels_doors(grids):
    with pytest.raises(KeyError, match="'L1_door7' is not a door of level L1; doors: L1_door1"):
        door_cells(grids[0], LEVEL, OPTIONS, None, "L1_door7")
