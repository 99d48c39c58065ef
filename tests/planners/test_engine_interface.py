"""Every registered planner's engine implements :class:`planners.kernels.engine.Engine`, in every
movement model and scan kind: the interface that :class:`planners.Search` relies on."""

from __future__ import annotations

import numpy as np
import pytest

from planners import PLANNERS
from planners.grid.movement import MOVEMENTS
from planners.grid.problem import make_problem
from planners.kernels.engine import Engine
from planners.kernels.state import FOUND, N_COUNTERS, NO_PATH, RUNNING, UNLIMITED


def _variants(spec):
    scans = next((p.choices for p in spec.params if p.name == "scan"), None)
    return [{}] if scans is None else [{"scan": scan} for scan in scans]


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize("movement", MOVEMENTS)
def test_every_engine_implements_the_interface(name, movement):
    spec = PLANNERS[name]
    grid = np.zeros((4, 5), dtype=bool)
    grid[1:3, 2] = True
    for variant in _variants(spec):
        problem = make_problem(grid, (0, 0), (4, 3), movement)
        engine = spec.make_engine(problem, spec.resolve({"movement": movement, **variant}))
        assert isinstance(engine, Engine)
        assert engine.problem is problem
        assert engine.counters.dtype == np.int64 and engine.counters.shape == (N_COUNTERS,)
        status = engine.advance(1)
        assert status in (RUNNING, FOUND, NO_PATH)
        assert engine.advance(UNLIMITED) == FOUND
        cells, jumps, cost = engine.route()
        assert cells.ndim == 1 and cells[0] == problem.start and cells[-1] == problem.goal
        assert jumps is None or jumps.ndim == 1
        assert np.isfinite(cost) and cost > 0
        expanded = engine.expanded()
        assert expanded.ndim == 1 and expanded.size >= 1


def test_an_object_without_route_is_not_an_engine():
    class Partial:
        problem = None
        counters = np.zeros(N_COUNTERS, dtype=np.int64)

        def advance(self, budget):
            return RUNNING

        def expanded(self):
            return np.zeros(0, dtype=np.int64)

    assert not isinstance(Partial(), Engine)
