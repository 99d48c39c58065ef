"""Oracle 2: agreement with an independent Dijkstra (scipy.sparse.csgraph) on random grids."""

from __future__ import annotations

import numpy as np
import pytest

import planners
from planners import MOVEMENTS, PLANNERS, validate_path
from tests.planners.reference import CONFIGS, IDS, distances

N_GRIDS = 300  # per movement model; sizes 1x1..64x64, densities 0-45 %
QUERIES_PER_GRID = 2


def random_cases(movement: str, seed: int):
    """Seeded random grids with queries between free cells, and their reference costs."""
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(N_GRIDS):
        h, w = (int(v) for v in rng.integers(1, 65, size=2))
        occ = rng.random((h, w)) < rng.uniform(0.0, 0.45)
        free = np.argwhere(~occ)
        if len(free) == 0:
            continue
        for _ in range(QUERIES_PER_GRID):
            s = tuple(int(v) for v in free[rng.integers(len(free))][::-1])
            g = tuple(int(v) for v in free[rng.integers(len(free))][::-1])
            ref = float(distances(occ, movement, s)[g[1], g[0]])
            cases.append((occ, s, g, ref))
    return cases


@pytest.fixture(scope="module", params=MOVEMENTS)
def cases(request):
    seed = {"4": 41, "8": 81, "8-corner-cutting": 82}[request.param]
    return request.param, random_cases(request.param, seed)


@pytest.mark.parametrize(("name", "params"), CONFIGS, ids=IDS)
def test_matches_scipy_dijkstra(cases, name, params):
    movement, queries = cases
    optimal = PLANNERS[name].is_optimal({"movement": movement, **params})
    worse = 0
    for occ, s, g, ref in queries:
        result = planners.solve(name, occ, s, g, movement=movement, **params)
        if np.isinf(ref):
            assert not result.solved, (s, g)
            continue
        assert result.solved, (s, g)
        cost = validate_path(occ, result.path, movement=movement, start=s, goal=g, cost=result.cost)
        if optimal:
            assert cost == pytest.approx(ref, rel=1e-9, abs=1e-9), (occ.shape, s, g)
        else:
            assert cost >= ref - 1e-9
            worse += cost > ref + 1e-9
    if not optimal:
        # The declared non-optimal variants really are: some paths are longer than optimal.
        assert worse > 0


def test_the_cases_cover_what_they_claim():
    _, queries = "8", random_cases("8", 81)
    shapes = np.array([occ.shape for occ, *_ in queries])
    density = np.array([occ.mean() for occ, *_ in queries])
    assert shapes.min() == 1 and shapes.max() == 64
    assert density.max() > 0.3
    assert any(np.isinf(ref) for *_, ref in queries)  # unreachable goals occur
