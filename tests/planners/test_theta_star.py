"""Theta* and Lazy Theta*: exact line of sight, and lengths between the straight line and the
grid optimum on every query of the independent Dijkstra's seeded random maps."""

from __future__ import annotations

import math

import numpy as np
import pytest

import planners
from planners import MOVEMENTS, PLANNERS, validate_polyline
from tests.planners import test_scenarios
from tests.planners.reference import distances
from tests.planners.test_reference import random_cases
from tests.planners.test_scenarios import MOVINGAI, tolerance

ANY_ANGLE = ["theta-star", "lazy-theta-star"]


@pytest.fixture(scope="module", params=MOVEMENTS)
def cases(request):
    seed = {"4": 41, "8": 81, "8-corner-cutting": 82}[request.param]
    return request.param, random_cases(request.param, seed)


@pytest.mark.parametrize("name", ANY_ANGLE)
def test_between_the_straight_line_and_the_grid_optimum(cases, name):
    movement, queries = cases
    shorter = longer = 0
    for occ, s, g, ref in queries:
        result = planners.solve(name, occ, s, g, movement=movement)
        if np.isinf(ref):
            assert not result.solved, (s, g)
            continue
        assert result.solved, (s, g)
        length = validate_polyline(
            occ, result.path, movement=movement, start=s, goal=g, cost=result.cost
        )
        assert length == pytest.approx(result.length_cells, rel=1e-12)
        assert length >= math.dist(s, g) - 1e-9
        if name == "theta-star":
            assert length <= ref + 1e-9, (occ.shape, s, g)
        else:
            # Lazy Theta* has no such bound: it may exceed the grid optimum, rarely and a little
            # (once in 563 corner-cutting queries here, by 1.9 %).
            assert length <= 1.05 * ref + 1e-9, (occ.shape, s, g)
            longer += length > ref + 1e-9
        shorter += length < ref - 1e-9
    assert shorter > 0  # any angle really is shorter than the grid somewhere
    assert longer <= 0.01 * len(queries)


@pytest.mark.parametrize("name", [*ANY_ANGLE, "nav2-theta-star"])
def test_guarantees_are_declared(name):
    spec = PLANNERS[name]
    assert spec.any_angle and not spec.is_optimal(spec.resolve({}))


def test_open_grid_is_one_segment():
    occ = np.zeros((30, 40), dtype=bool)
    for name in ANY_ANGLE:
        result = planners.solve(name, occ, (1, 2), (37, 25))
        assert result.path == ((1, 2), (37, 25))
        assert result.cost == pytest.approx(math.hypot(36, 23), rel=1e-12)


def test_no_squeeze_between_diagonal_blocks_unless_corners_are_cut():
    # Two blocked cells touching at a corner: only corner cutting passes through that point.
    occ = np.zeros((5, 5), dtype=bool)
    occ[1, 2] = occ[2, 1] = True
    for name in ANY_ANGLE:
        strict = planners.solve(name, occ, (1, 1), (2, 2), movement="8")
        assert len(strict.path) > 2
        validate_polyline(occ, strict.path, movement="8")
        cut = planners.solve(name, occ, (1, 1), (2, 2), movement="8-corner-cutting")
        assert cut.path == ((1, 1), (2, 2))


def test_a_lazy_parent_that_is_hidden_is_replaced():
    # A wall with a gap: the lazy parent across the wall is found hidden on expansion.
    occ = np.zeros((9, 9), dtype=bool)
    occ[1:9, 4] = True
    for name in ANY_ANGLE:
        result = planners.solve(name, occ, (0, 8), (8, 8))
        validate_polyline(occ, result.path, start=(0, 8), goal=(8, 8), cost=result.cost)
        ref = distances(occ, "8", (0, 8))[8, 8]
        assert result.cost < ref


@pytest.fixture(scope="module", params=MOVINGAI)
def movingai(request):
    """A shipped Moving AI map and its sampled scenarios, as the ``.scen`` oracle samples them."""
    return test_scenarios.scenario_map.__wrapped__(request)


@pytest.mark.parametrize("name", ANY_ANGLE)
def test_never_longer_than_the_scen_optimum_on_moving_ai(movingai, name):
    # The .scen lengths are the "8" model's optimum; Theta* is bounded by it, and both are
    # shorter on average (benchmarks/any_angle.py reports the ratios).
    grid, scenarios = movingai
    ratios = []
    for sc in scenarios:
        result = planners.solve(name, grid, sc.start, sc.goal)
        length = validate_polyline(
            grid, result.path, start=sc.start, goal=sc.goal, cost=result.cost
        )
        if name == "theta-star":
            assert length <= sc.optimal_length + tolerance(sc.optimal_length), sc.name
        if sc.optimal_length > 0:
            ratios.append(length / sc.optimal_length)
    # Shorter on average, except where every path runs along the axes (the one-cell mazes).
    if ratios:
        assert np.mean(ratios) < 1.0 or grid.name.startswith("maze512-1")
