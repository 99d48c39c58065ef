"""Oracle 3: the optimal lengths of the Moving AI scenario files shipped in ``maps/``.

The ``.scen`` lengths are the 8-connected, √2-diagonal, no-corner-cutting optimum — our
``"8"`` model — rounded to 6 significant digits in the 2D benchmark files.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import maps
import planners
from planners import PLANNERS, validate_path
from tests.planners.reference import CONFIGS, IDS

SMALL_CELLS = 64 * 64  # maps this small are checked on every line of their file
SAMPLE_MID = 60  # otherwise a seeded sample spread over the buckets
SAMPLE_512 = 32  # the 512 x 512 maps (each query is a few milliseconds per planner)

OPTIMAL = [(n, p) for n, p in CONFIGS if PLANNERS[n].is_optimal({"movement": "8", **p})]
OPTIMAL_IDS = [i for i, (n, p) in zip(IDS, CONFIGS, strict=True) if (n, p) in OPTIMAL]
MOVINGAI = [e.name for e in maps.catalog() if e.family == "movingai" and e.scenario_path]


def tolerance(length: float) -> float:
    """Half a unit in the 6th significant digit, and never below 1e-3."""
    if length <= 0:
        return 1e-3
    return max(1e-3, 0.5 * 10 ** (math.floor(math.log10(length)) - 5) + 1e-9)


def sample(scenarios: list, n: int, seed: int) -> list:
    """``n`` scenarios, one from each of ``n`` equal slices of the (bucket-ordered) file."""
    if len(scenarios) <= n:
        return scenarios
    rng = np.random.default_rng(seed)
    edges = np.linspace(0, len(scenarios), n + 1).astype(int)
    return [scenarios[int(rng.integers(a, b))] for a, b in itertools.pairwise(edges)]


@pytest.fixture(scope="module", params=MOVINGAI)
def scenario_map(request):
    grid = maps.load(request.param)
    scenarios = maps.load_scenarios(maps.entry(request.param).scenario_path, grid)
    if grid.occupancy.size > SMALL_CELLS:
        n = SAMPLE_512 if grid.occupancy.size >= 512 * 512 else SAMPLE_MID
        scenarios = sample(scenarios, n, seed=sum(map(ord, request.param)))
    return grid, scenarios


@pytest.mark.parametrize(("name", "params"), OPTIMAL, ids=OPTIMAL_IDS)
def test_optimal_lengths(scenario_map, name, params):
    grid, scenarios = scenario_map
    for sc in scenarios:
        result = planners.solve(name, grid, sc.start, sc.goal, **params)
        assert result.solved, (grid.name, sc.name)
        length = validate_path(grid, result.path, start=sc.start, goal=sc.goal, cost=result.cost)
        assert abs(length - sc.optimal_length) <= tolerance(sc.optimal_length), (
            grid.name,
            sc.name,
            length,
            sc.optimal_length,
        )


def test_samples_span_the_buckets():
    grid = maps.load("maze512-1-0")
    scenarios = maps.load_scenarios(maps.entry("maze512-1-0").scenario_path, grid)
    picked = sample(scenarios, SAMPLE_512, seed=1)
    buckets = [sc.bucket for sc in picked]
    assert min(buckets) < 80 and max(buckets) > 1100
    assert tolerance(4787.0) == pytest.approx(0.005, abs=1e-8) and tolerance(62.15) == 1e-3
