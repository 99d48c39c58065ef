"""The paper's security weight square matrix: formulas (3), (4), (7), (8)."""

from __future__ import annotations

import numpy as np
import pytest

from maps import GridMap
from planners.costs.security import (
    basic_comparison_matrix,
    comparison_matrix,
    obstacle_influence,
    safety_distance_cells,
    security_weight_matrix,
)


def test_basic_matrix_is_formula_3():
    assert basic_comparison_matrix().tolist() == [[1, 1, 1], [1, 0, 1], [1, 1, 1]]


@pytest.mark.parametrize("k", [3, 5, 7, 9])
def test_formula_8_is_ones_with_a_zero_centre(k):
    expected = np.ones((k, k), dtype=int)
    expected[k // 2, k // 2] = 0
    np.testing.assert_array_equal(comparison_matrix(k), expected)


@pytest.mark.parametrize("k", [1, 2, 4, 0, -3, 3.0, True])
def test_comparison_matrix_needs_odd_k_of_at_least_3(k):
    with pytest.raises(ValueError, match="odd whole number"):
        comparison_matrix(k)


def fig3_grid():
    """Node X of Fig. 3 with obstacles above-left, above and left of it (formula (4))."""
    occ = np.zeros((5, 5), dtype=bool)
    occ[1, 1] = occ[1, 2] = occ[2, 1] = True
    return occ, (2, 2)


def test_formula_4_for_node_x_of_fig_3():
    occ, (x, y) = fig3_grid()
    matrix = security_weight_matrix(occ, x, y, 3)
    assert matrix.tolist() == [[2, 2, 1], [2, 0, 1], [1, 1, 1]]
    m = int((matrix == 2).sum())
    assert m == 3
    assert obstacle_influence(occ, 3)[y, x] == m


def test_influence_equals_the_matrix_count_everywhere():
    rng = np.random.default_rng(3)
    occ = rng.random((9, 11)) < 0.3
    for k in (3, 5):
        for outside in (True, False):
            m = obstacle_influence(occ, k, outside_blocked=outside)
            for y in range(occ.shape[0]):
                for x in range(occ.shape[1]):
                    matrix = security_weight_matrix(occ, x, y, k, outside_blocked=outside)
                    assert m[y, x] == (matrix == 2).sum()


def test_outside_of_the_map_counts_as_obstacle_by_default():
    occ = np.zeros((3, 3), dtype=bool)
    assert obstacle_influence(occ, 3)[0, 0] == 5  # 5 of its 8 neighbours are off the map
    assert obstacle_influence(occ, 3)[1, 1] == 0
    assert obstacle_influence(occ, 3, outside_blocked=False)[0, 0] == 0


def test_influence_is_cached_per_map_and_read_only():
    grid = GridMap(np.eye(4, dtype=bool))
    first = obstacle_influence(grid, 3)
    assert obstacle_influence(grid, 3) is first
    assert obstacle_influence(grid, 5) is not first
    with pytest.raises(ValueError):
        first[0, 0] = 1


def test_safety_distance_in_cells_or_metres():
    grid = GridMap(np.zeros((2, 2), bool), resolution_m=0.1)
    assert safety_distance_cells(grid, cells=2) == 2
    assert safety_distance_cells(grid, metres=0.3) == 3
    assert safety_distance_cells(grid, metres=0.31) == 4
    assert safety_distance_cells(grid, metres=0.01) == 1
    for bad in ({}, {"cells": 1, "metres": 0.1}, {"cells": 0}, {"metres": -1.0}):
        with pytest.raises(ValueError):
            safety_distance_cells(grid, **bad)
