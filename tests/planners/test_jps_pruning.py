"""Intermediate pruning in ``jps`` and ``jps-plus``: stepping scans (diagonals, and the
verticals of ``"4"``) go on past the cells whose branches find jump points, which are offered
directly; the classic search (every such cell a jump point) is kept for the hybrid."""

from __future__ import annotations

import math

import numpy as np
import pytest

import planners
from planners import MOVEMENTS, validate_path
from tests.planners.reference import distances

SQRT2 = math.sqrt(2.0)
# The hybrid's unidirectional JPS ablation without the security matrix: classic JPS.
CLASSIC = {"bidirectional": False, "safety": False, "smooth": False}


@pytest.mark.parametrize("movement", ["8", "8-corner-cutting"])
@pytest.mark.parametrize("name", ["jps", "jps-plus"])
def test_diagonal_pushes_the_branch_jump_point_directly(name, movement):
    # 6 x 4, empty. From (0, 0) the diagonal reaches (2, 2) in the goal's row; the scan east
    # from there finds the goal. Classic JPS pushes (2, 2), expands it, then the goal (3
    # expansions, 2 pushes); pruned, the start pushes the goal (2 expansions, 1 push).
    occ = np.zeros((4, 6), dtype=bool)
    pruned = planners.solve(name, occ, (0, 0), (5, 2), movement=movement)
    classic = planners.solve("improved-hybrid-astar", occ, (0, 0), (5, 2), movement=movement,
                             **CLASSIC)  # fmt: skip
    assert (pruned.expansions, pruned.generated) == (2, 1)
    assert (classic.expansions, classic.generated) == (3, 2)
    for r in (pruned, classic):
        assert r.waypoints == ((0, 0), (2, 2), (5, 2))  # the bend is a turning point
        assert r.path == ((0, 0), (1, 1), (2, 2), (3, 2), (4, 2), (5, 2))
        assert r.cost == pytest.approx(3 + 2 * SQRT2)


@pytest.mark.parametrize("name", ["jps", "jps-plus"])
def test_four_connected_vertical_pushes_the_branch_jump_point_directly(name):
    # 4 x 3, empty, "4": the vertical scan south from (0, 0) reaches the goal's row at (0, 2),
    # whose scan east finds the goal (2, 2): vertical first, then horizontal.
    occ = np.zeros((3, 4), dtype=bool)
    pruned = planners.solve(name, occ, (0, 0), (2, 2), movement="4")
    classic = planners.solve("improved-hybrid-astar", occ, (0, 0), (2, 2), movement="4",
                             **CLASSIC)  # fmt: skip
    assert (pruned.expansions, pruned.generated) == (2, 1)
    assert (classic.expansions, classic.generated) == (3, 2)
    for r in (pruned, classic):
        assert r.waypoints == ((0, 0), (0, 2), (2, 2))
        assert r.path == ((0, 0), (0, 1), (0, 2), (1, 2), (2, 2))
        assert r.cost == 4.0


def test_diagonal_goes_on_past_a_branch_jump_point():
    # 7 x 7, (4, 6) blocked. North-east from (0, 6), the diagonal's first cell (1, 5) scans
    # east and stops at (5, 5), forced ((5, 6) free, (4, 6) blocked). Classic JPS pushes (1, 5),
    # expands it, pushes (5, 5) and the goal (6, 0) at the diagonal's end: 3 expansions, 3
    # pushes. Pruned, the start pushes (5, 5) and the goal: 2 and 2.
    occ = np.zeros((7, 7), dtype=bool)
    occ[6, 4] = True
    for name in ("jps", "jps-plus"):
        r = planners.solve(name, occ, (0, 6), (6, 0))
        assert (r.expansions, r.generated) == (2, 2), name
        assert r.path == tuple((i, 6 - i) for i in range(7))
        assert r.waypoints == ((0, 6), (6, 0)) and r.cost == pytest.approx(6 * SQRT2)
    classic = planners.solve("improved-hybrid-astar", occ, (0, 6), (6, 0), **CLASSIC)
    assert (classic.expansions, classic.generated) == (3, 3)
    assert classic.waypoints == ((0, 6), (1, 5), (6, 0))


def _random_open_grid(rng: np.random.Generator) -> np.ndarray:
    """A grid of rectangular rooms and scattered blocks: long diagonals and many branches."""
    h, w = (int(v) for v in rng.integers(8, 48, size=2))
    occ = rng.random((h, w)) < rng.choice([0.0, 0.02, 0.08, 0.2])
    for _ in range(int(rng.integers(0, 4))):
        y0, x0 = int(rng.integers(0, h)), int(rng.integers(0, w))
        y1, x1 = int(rng.integers(y0, h + 1)), int(rng.integers(x0, w + 1))
        occ[y0:y1, x0] = occ[y0, x0:x1] = True
    return occ


@pytest.mark.parametrize("movement", MOVEMENTS)
def test_pruned_searches_are_optimal_on_generated_grids(movement):
    # Against the independent Dijkstra, and against classic JPS; every path validated.
    rng = np.random.default_rng(17)
    checked = 0
    for _ in range(120):
        occ = _random_open_grid(rng)
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        (sy, sx), (gy, gx) = free[rng.choice(len(free), size=2, replace=False)]
        start, goal = (int(sx), int(sy)), (int(gx), int(gy))
        best = distances(occ, movement, start)[goal[1], goal[0]]
        classic = planners.solve("improved-hybrid-astar", occ, start, goal, movement=movement,
                                 **CLASSIC)  # fmt: skip
        for name, params in [("jps", {"scan": "block"}), ("jps", {"scan": "cell"}),
                             ("jps-plus", {})]:  # fmt: skip
            r = planners.solve(name, occ, start, goal, movement=movement, **params)
            assert r.solved == np.isfinite(best), (name, params)
            if not r.solved:
                continue
            checked += 1
            assert r.cost == pytest.approx(best, rel=1e-12), (name, params)
            assert r.cost == pytest.approx(classic.cost, rel=1e-12)
            validate_path(occ, r.path, movement=movement, start=start, goal=goal)
            # Consecutive turning points are joined by one straight or diagonal segment.
            for (ax, ay), (bx, by) in zip(r.waypoints, r.waypoints[1:], strict=False):
                dx, dy = abs(bx - ax), abs(by - ay)
                assert dx == 0 or dy == 0 or (dx == dy and movement != "4")
    assert checked > 200
