"""The per-cell hooks later planners build on: ``enter_cost`` (charged in g) and
``priority_bias`` (added to the open-list key only), at the engine level."""

from __future__ import annotations

import numpy as np
import pytest

from planners import PLANNERS, PlannerConfigError, validate_path
from planners.grid.problem import make_problem
from planners.kernels.paths import geometry
from planners.kernels.state import FOUND
from tests.planners.reference import CELL_PATH_PLANNERS, distances

ENTER_COST_PLANNERS = [
    ("dijkstra", {}),
    ("astar", {}),
    ("bidirectional-astar", {"potential": "front-to-end"}),
    ("bidirectional-astar", {"potential": "balanced"}),
]


def run(name, problem, **params):
    spec = PLANNERS[name]
    engine = spec.make_engine(problem, spec.resolve({"movement": problem.movement, **params}))
    status = engine.advance(10**9)
    if status != FOUND:
        return None
    cells, _, _ = geometry(engine.route()[0], problem.padded_width)
    return [tuple(c) for c in cells.tolist()], engine.route()[2]


def random_case(seed):
    rng = np.random.default_rng(seed)
    occ = rng.random((30, 40)) < 0.25
    free = np.argwhere(~occ)
    s, g = (tuple(int(v) for v in free[i][::-1]) for i in rng.choice(len(free), 2, replace=False))
    return rng, occ, s, g


@pytest.mark.parametrize(("name", "params"), ENTER_COST_PLANNERS)
@pytest.mark.parametrize("movement", ["4", "8", "8-corner-cutting"])
def test_enter_cost_gives_the_weighted_optimum(name, params, movement):
    for seed in range(6):
        rng, occ, s, g = random_case(seed)
        enter = rng.uniform(0.0, 3.0, size=occ.shape)
        ref = distances(occ, movement, s, enter_cost=enter)[g[1], g[0]]
        problem = make_problem(occ, s, g, movement, enter_cost=enter)
        found = run(name, problem, **params)
        if np.isinf(ref):
            assert found is None
            continue
        path, cost = found
        checked = validate_path(
            occ, path, movement=movement, start=s, goal=g, cost=cost, enter_cost=enter
        )
        assert checked == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("name", [n for n in CELL_PATH_PLANNERS if PLANNERS[n].takes_priority_bias])
def test_priority_bias_changes_the_order_not_the_cost_model(name):
    for seed in range(6):
        rng, occ, s, g = random_case(seed)
        ref = distances(occ, "8", s)[g[1], g[0]]
        bias = rng.uniform(0.0, 5.0, size=occ.shape)
        found = run(name, make_problem(occ, s, g, "8", priority_bias=bias))
        if np.isinf(ref):
            assert found is None
            continue
        path, cost = found
        # The reported cost is the plain path cost; the bias only steered the search.
        assert validate_path(occ, path, start=s, goal=g, cost=cost) >= ref - 1e-9


def test_zero_hooks_change_nothing():
    _, occ, s, g = random_case(3)
    zeros = np.zeros(occ.shape)
    for name in [n for n, spec in PLANNERS.items() if spec.takes_priority_bias]:
        plain = run(name, make_problem(occ, s, g, "8"))
        hooked = run(name, make_problem(occ, s, g, "8", priority_bias=zeros))
        assert plain == hooked


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"enter_cost": np.zeros((2, 2))}, "shape"),
        ({"enter_cost": -np.ones((30, 40))}, "non-negative"),
        ({"priority_bias": np.full((30, 40), np.nan)}, "finite"),
    ],
)
def test_hook_arrays_are_checked(kwargs, message):
    _, occ, s, g = random_case(0)
    with pytest.raises(PlannerConfigError, match=message):
        make_problem(occ, s, g, "8", **kwargs)


@pytest.mark.parametrize("name", [n for n, spec in PLANNERS.items() if spec.uniform_cost])
def test_jps_refuses_enter_cost_instead_of_ignoring_it(name):
    _, occ, s, g = random_case(0)
    problem = make_problem(occ, s, g, "8", enter_cost=np.ones(occ.shape))
    with pytest.raises(PlannerConfigError, match=f"planner '{name}' assumes uniform cell costs"):
        run(name, problem)


def test_uniform_cost_is_declared_for_exactly_the_jump_planners():
    declared = {n for n, spec in PLANNERS.items() if spec.uniform_cost}
    assert declared == {"jps", "jps-plus", "bidirectional-jps"}


@pytest.mark.parametrize("name", [n for n, s in PLANNERS.items() if not s.takes_priority_bias])
def test_a_planner_that_takes_no_priority_bias_refuses_it(name):
    _, occ, s, g = random_case(0)
    with pytest.raises(PlannerConfigError, match="priority_bias"):
        run(name, make_problem(occ, s, g, "8", priority_bias=np.zeros(occ.shape)))
