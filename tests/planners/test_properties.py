"""Property tests: planners never raise on random grids, and agree with each other."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planners
from planners import MOVEMENTS, PLANNERS, validate_path, validate_polyline

# Each example runs every planner on one grid; 150 examples keep the file near two seconds
# while still covering odd shapes (1 x n, n x 1) and full or empty grids.
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def queries(draw):
    h = draw(st.integers(1, 24))
    w = draw(st.integers(1, 24))
    cells = draw(st.lists(st.booleans(), min_size=h * w, max_size=h * w))
    occ = np.array(cells, dtype=bool).reshape(h, w)
    sx, gx = draw(st.integers(0, w - 1)), draw(st.integers(0, w - 1))
    sy, gy = draw(st.integers(0, h - 1)), draw(st.integers(0, h - 1))
    occ[sy, sx] = occ[gy, gx] = False
    return occ, (sx, sy), (gx, gy), draw(st.sampled_from(MOVEMENTS))


@SETTINGS
@given(queries())
def test_every_planner_returns_a_legal_path_or_none(query):
    occ, start, goal, movement = query
    solved = set()
    for name, spec in PLANNERS.items():
        result = planners.solve(name, occ, start, goal, movement=movement)
        assert result.status in ("solved", "no-path")
        if result.solved:
            validate = validate_polyline if spec.any_angle else validate_path
            cost = result.cost if spec.costs is None else None
            validate(occ, result.path, movement=movement, start=start, goal=goal, cost=cost)
        solved.add(result.solved)
    assert len(solved) == 1  # all find a path, or none does


@SETTINGS
@given(queries())
def test_bidirectional_equals_unidirectional_cost(query):
    occ, start, goal, movement = query
    reference = planners.solve("astar", occ, start, goal, movement=movement)
    for name, params in [
        ("bidirectional-astar", {}),
        ("bidirectional-astar", {"potential": "balanced"}),
        ("bidirectional-jps", {}),
        ("jps", {}),
    ]:
        other = planners.solve(name, occ, start, goal, movement=movement, **params)
        assert other.cost == pytest.approx(reference.cost, rel=1e-9) or (
            np.isinf(other.cost) and np.isinf(reference.cost)
        )


@SETTINGS
@given(queries())
def test_jps_cells_join_its_jump_points(query):
    occ, start, goal, movement = query
    for name in ("jps", "bidirectional-jps"):
        result = planners.solve(name, occ, start, goal, movement=movement)
        if not result.solved:
            continue
        validate_path(occ, result.path, movement=movement, start=start, goal=goal)
        assert result.waypoints[0] == start and result.waypoints[-1] == goal
        # The cell path visits the jump points in order.
        index = {cell: i for i, cell in enumerate(result.path)}
        assert [index[j] for j in result.waypoints] == sorted(index[j] for j in result.waypoints)


@SETTINGS
@given(queries())
def test_block_scans_find_the_cell_scans_jump_points(query):
    # Same jump points, so the same search: paths, costs, jump points and counts, for JPS,
    # bidirectional JPS (both stopping rules) and the hybrid with its security matrix.
    occ, start, goal, movement = query
    for name, params in [
        ("jps", {}),
        ("bidirectional-jps", {"stop": "optimal"}),
        ("bidirectional-jps", {"stop": "first-meeting"}),
        ("improved-hybrid-astar", {"smooth": False}),
    ]:
        runs = [
            planners.solve(name, occ, start, goal, movement=movement, scan=scan, **params)
            for scan in ("cell", "block")
        ]
        cell, block = ((r.path, r.waypoints, r.cost, r.expansions, r.generated) for r in runs)
        assert cell == block, name
