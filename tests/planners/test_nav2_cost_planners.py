"""Nav2's inflation cost, and the planners that charge it, against independent references
written here: a brute-force distance for the cost, a weighted Dijkstra (scipy.sparse.csgraph)
for Smac Planner 2D's A*, and a sampled integral for the Theta* planner's segment costs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

import planners
from maps.grid import GridMap
from planners import PlannerConfigError, validate_path, validate_polyline
from planners.costs.inflation import inflation_costs

SQRT2 = math.sqrt(2.0)


def brute_force_costs(occ, resolution, robot, inflation, scaling):
    """computeCost of every cell, from the nearest obstacle found by looking at all of them."""
    obstacles = np.argwhere(occ)
    out = np.zeros(occ.shape, dtype=np.int64)
    cell_radius = math.ceil(inflation / resolution)
    for (y, x), _ in np.ndenumerate(occ):
        if occ[y, x]:
            out[y, x] = 254
            continue
        if not len(obstacles):
            continue
        d = float(np.min(np.hypot(obstacles[:, 0] - y, obstacles[:, 1] - x)))
        if d > cell_radius:
            continue
        if d * resolution <= robot:
            out[y, x] = 253
        else:
            out[y, x] = int(252 * math.exp(-scaling * (d * resolution - robot)))
    return out


def random_maps(seed, n=40):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        h, w = (int(v) for v in rng.integers(4, 30, size=2))
        occ = rng.random((h, w)) < rng.uniform(0.0, 0.3)
        yield rng, occ


@pytest.mark.parametrize(("resolution", "robot", "inflation", "scaling"), [
    (0.05, 0.1, 0.55, 10.0),
    (0.1, 0.25, 0.55, 10.0),
    (0.5, 0.25, 1.5, 3.0),
    (1.0, 0.0, 0.55, 10.0),
])  # fmt: skip
def test_inflation_cost_matches_nav2s_formula(resolution, robot, inflation, scaling):
    for _, occ in random_maps(5):
        expected = brute_force_costs(occ, resolution, robot, inflation, scaling)
        got = inflation_costs(
            occ,
            resolution_m=resolution,
            robot_radius_m=robot,
            inflation_radius_m=inflation,
            cost_scaling_factor=scaling,
        )
        assert np.array_equal(got, expected)


def smac_reference(occ, cost, movement, start, goal, multiplier):
    """Least Smac 2D costs from ``start`` to ``goal`` on an explicitly built graph."""
    h, w = occ.shape
    enterable = cost < 253
    for x, y in (start, goal):
        enterable[y, x] = True
    moves = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    if movement != "4":
        moves += [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    rows, cols, weights = [], [], []
    for y in range(h):
        for x in range(w):
            if not enterable[y, x]:
                continue
            for dx, dy in moves:
                tx, ty = x + dx, y + dy
                if not (0 <= tx < w and 0 <= ty < h) or not enterable[ty, tx]:
                    continue
                if dx and dy and movement == "8" and not (enterable[y, tx] and enterable[ty, x]):
                    continue
                step = SQRT2 if dx and dy else 1.0
                rows.append(y * w + x)
                cols.append(ty * w + tx)
                weights.append(step * (1.0 + multiplier * cost[ty, tx] / 252.0))
    graph = coo_matrix((weights, (rows, cols)), shape=(h * w, h * w)).tocsr()
    return float(dijkstra(graph, indices=start[1] * w + start[0])[goal[1] * w + goal[0]])


@pytest.mark.parametrize("movement", planners.MOVEMENTS)
def test_smac_2d_is_optimal_for_its_cost(movement):
    solved = 0
    for rng, occ in random_maps(7):
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        grid = GridMap(occ, resolution_m=0.1)
        params = {"robot_radius_m": 0.1, "inflation_radius_m": 0.55, "cost_travel_multiplier": 2.0}
        cost = inflation_costs(occ, resolution_m=0.1, robot_radius_m=0.1)
        for _ in range(3):
            s, g = (tuple(int(v) for v in free[i][::-1]) for i in rng.choice(len(free), 2, False))
            ref = smac_reference(occ, cost, movement, s, g, 2.0)
            result = planners.solve("nav2-smac-2d", grid, s, g, movement=movement, **params)
            if math.isinf(ref):
                assert not result.solved
                continue
            assert result.solved and result.optimal
            solved += 1
            validate_path(occ, result.path, movement=movement, start=s, goal=g)
            inner = [cost[y, x] for x, y in result.path[1:-1]]
            assert all(c < 253 for c in inner)  # lethal and inscribed cells are not entered
            charged = sum(
                (SQRT2 if a[0] != b[0] and a[1] != b[1] else 1.0)
                * (1.0 + 2.0 * cost[b[1], b[0]] / 252.0)
                for a, b in zip(result.path, result.path[1:], strict=False)
            )
            assert result.cost == pytest.approx(charged, rel=1e-9)
            assert result.cost == pytest.approx(ref, rel=1e-9)
    assert solved > 20


def sampled_segment_cost(scale, a, b, samples=20000):
    """The integral of the cells' factors along the segment between two cell centres."""
    (ax, ay), (bx, by) = (np.add(a, 0.5), np.add(b, 0.5))
    t = (np.arange(samples) + 0.5) / samples
    xs, ys = ax + t * (bx - ax), ay + t * (by - ay)
    return float(scale[ys.astype(int), xs.astype(int)].mean()) * math.hypot(bx - ax, by - ay)


def test_nav2_theta_star_charges_its_segments_by_their_cells():
    solved = 0
    for rng, occ in random_maps(11, n=25):
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        grid = GridMap(occ, resolution_m=0.1)
        cost = inflation_costs(occ, resolution_m=0.1, robot_radius_m=0.1)
        scale = 1.0 + 2.0 * (cost / 252.0) ** 2
        s, g = (tuple(int(v) for v in free[i][::-1]) for i in rng.choice(len(free), 2, False))
        result = planners.solve("nav2-theta-star", grid, s, g, robot_radius_m=0.1)
        if not result.solved:
            continue
        solved += 1
        validate_polyline(occ, result.path, start=s, goal=g)
        charged = sum(
            sampled_segment_cost(scale, a, b)
            for a, b in zip(result.path, result.path[1:], strict=False)
        )
        assert result.cost == pytest.approx(charged, rel=1e-3, abs=1e-3)
        assert result.cost >= math.dist(s, g) - 1e-9
    assert solved > 5


@pytest.mark.parametrize(("params", "message"), [
    ({"robot_radius_m": -0.1}, r"'robot_radius_m' = -0.1 is outside its range"),
    ({"robot_radius_m": 0.6}, r"inflation_radius_m = 0.55 is below robot_radius_m = 0.6"),
    ({"cost_scaling_factor": "fast"}, r"'cost_scaling_factor' must be a float, got 'fast'"),
])  # fmt: skip
def test_bad_robot_settings_name_the_value(params, message):
    occ = np.zeros((5, 5), dtype=bool)
    for name in ("nav2-smac-2d", "nav2-theta-star"):
        with pytest.raises(PlannerConfigError, match=message):
            planners.solve(name, occ, (0, 0), (4, 4), **params)
