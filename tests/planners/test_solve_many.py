"""planners.solve_many: every query as planners.solve answers it, and errors that name the query."""

from __future__ import annotations

import numpy as np
import pytest

import maps
import planners
from planners import PLANNERS, PlannerConfigError, QueryError, solve, solve_many
from planners.geometry.validation import validate_path, validate_polyline
from planners.query import batch as batch_module

MOVEMENTS = ("4", "8", "8-corner-cutting")

# Every grid planner with the parameters that pick another engine or kernel (the loops are per
# kernel), the configurations whose paths may visit a cell twice (handed back to solve's code),
# smoothing, and the configurations that run query by query (per-query grids).
CONFIGS = [
    ("dijkstra", {}),
    ("astar", {}),
    ("bidirectional-astar", {}),
    ("bidirectional-astar", {"stop": "first-meeting"}),
    ("bidirectional-astar", {"potential": "balanced"}),
    ("jps", {}),
    ("jps", {"scan": "cell"}),
    ("jps-plus", {}),
    ("bidirectional-jps", {}),
    ("bidirectional-jps", {"stop": "first-meeting", "scan": "cell"}),
    ("safe-astar", {}),
    ("safe-astar", {"penalty": "cost"}),
    ("safe-astar", {"safety_rule": "reject"}),
    ("improved-hybrid-astar", {}),
    ("improved-hybrid-astar", {"bidirectional": False}),
    ("improved-hybrid-astar", {"jps": False, "penalty": "cost", "stop": "optimal"}),
    ("theta-star", {}),
    ("lazy-theta-star", {}),
    ("nav2-smac-2d", {}),
    ("nav2-theta-star", {}),
]
IDS = [f"{name}-{'-'.join(map(str, params.values())) or 'default'}" for name, params in CONFIGS]


def random_grid(seed: int, size: int = 18, density: float = 0.3) -> np.ndarray:
    """Random obstacles, with a free pocket walled off in the bottom-right corner (its cells are
    unreachable from outside it)."""
    occ = np.random.default_rng(seed).random((size, size)) < density
    occ[-5:, -5:] = False
    occ[-5, -5:] = True
    occ[-5:, -5] = True
    return occ


def queries(occ: np.ndarray, seed: int, n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """Random pairs of free cells, then three starts equal to their goals and three goals in
    the walled-off pocket (unreachable)."""
    rng = np.random.default_rng(seed)
    free = np.argwhere(~occ)[:, ::-1]
    pocket = free[(free[:, 0] > occ.shape[1] - 5) & (free[:, 1] > occ.shape[0] - 5)]
    outside = free[(free[:, 0] < occ.shape[1] - 5) | (free[:, 1] < occ.shape[0] - 5)]
    starts = outside[rng.integers(0, len(outside), n + 6)]
    goals = outside[rng.integers(0, len(outside), n + 6)]
    goals[n : n + 3] = starts[n : n + 3]
    goals[n + 3 :] = pocket[rng.integers(0, len(pocket), 3)]
    return starts, goals


def pairs(starts, goals) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The queries as solve takes them."""
    return [
        (tuple(s), tuple(g))
        for s, g in zip(np.asarray(starts).tolist(), np.asarray(goals).tolist(), strict=True)
    ]


def expected_path(result: planners.SearchResult) -> np.ndarray:
    if result.smoothed is not None:
        return result.smoothed
    return np.asarray(result.path, dtype=np.int64).reshape(-1, 2)


def check_path(name, params, occ, path, start, goal, cost) -> None:
    """The path with the project's validators (the cost too where it is the path's length)."""
    spec = PLANNERS[name]
    movement = params.get("movement", "8")
    length_cost = spec.costs is None
    if spec.any_angle:
        validate_polyline(
            occ, [tuple(c) for c in path.tolist()], movement=movement, start=start, goal=goal,
            cost=cost if length_cost else None,
        )  # fmt: skip
    else:
        validate_path(
            occ, [tuple(c) for c in path.tolist()], movement=movement, start=start, goal=goal,
            cost=cost if length_cost else None,
        )  # fmt: skip


@pytest.mark.parametrize("movement", MOVEMENTS)
@pytest.mark.parametrize(("name", "params"), CONFIGS, ids=IDS)
def test_every_query_is_solves(name, params, movement):
    params = {**params, "movement": movement}
    for seed in (1, 2):
        occ = random_grid(seed)
        starts, goals = queries(occ, seed)
        batch = solve_many(name, occ, starts, goals, return_paths=True, **params)
        assert batch.planner == name and batch.params["movement"] == movement
        assert len(batch.paths) == len(starts)
        for i, (s, g) in enumerate(pairs(starts, goals)):
            r = solve(name, occ, s, g, **params)
            assert batch.solved[i] == r.solved, (i, s, g)
            assert batch.cost[i] == r.cost, (i, s, g)
            assert batch.expansions[i] == r.expansions, (i, s, g)
            assert batch.generated[i] == r.generated, (i, s, g)
            assert batch.time_s[i] > 0
            np.testing.assert_array_equal(batch.paths[i], expected_path(r))
            if r.solved and r.smoothed is None:
                check_path(name, params, occ, batch.paths[i], s, g, r.cost)
        assert not batch.solved[-3:].any()  # the walled-off goals
        assert batch.solved[-6:-3].all() and (batch.cost[-6:-3] == 0).all()  # start == goal
        # Without paths: the same numbers.
        bare = solve_many(name, occ, starts, goals, **params)
        assert bare.paths is None
        np.testing.assert_array_equal(bare.cost, batch.cost)
        np.testing.assert_array_equal(bare.expansions, batch.expansions)


# Configurations and grids (seeds, size, obstacle density) on which some of solve's paths visit
# a cell twice before it cuts the loop out: first-meeting bidirectional JPS (halves that met
# late) and the unidirectional safe JPS (jumps that the safety penalty made cross).
REPEATS = [
    ("bidirectional-jps", {"stop": "first-meeting", "movement": "4"}, (3, 4), 30, 0.3),
    ("bidirectional-jps", {"stop": "first-meeting", "movement": "8"}, (3, 4), 30, 0.3),
    ("improved-hybrid-astar", {"bidirectional": False, "movement": "4"}, (5, 8), 18, 0.15),
]


@pytest.mark.parametrize(("name", "params", "seeds", "size", "density"), REPEATS)
def test_paths_that_visit_a_cell_twice_are_solves(monkeypatch, name, params, seeds, size, density):
    """solve cuts a path's loop out and recounts its cost; solve_many hands those queries to
    solve's code (counted here, so that the test is known to cover them)."""
    handed = []
    one = batch_module._one
    monkeypatch.setattr(batch_module, "_one", lambda *args: handed.append(args[2:]) or one(*args))
    for seed in seeds:
        occ = random_grid(seed, size, density)
        starts, goals = queries(occ, seed, 60)
        batch = solve_many(name, occ, starts, goals, return_paths=True, **params)
        for i, (s, g) in enumerate(pairs(starts, goals)):
            r = solve(name, occ, s, g, **params)
            assert (batch.cost[i], batch.expansions[i]) == (r.cost, r.expansions), (i, s, g)
            np.testing.assert_array_equal(batch.paths[i], expected_path(r))
    assert handed


def test_long_paths_outgrow_the_first_buffer(monkeypatch):
    """A serpentine corridor: the paths are far longer than the room first set aside for them,
    and the short path stored before them is kept when the room grows; none visits a cell
    twice, so none is handed back to solve()'s code (the query that found no room is searched
    again with its cells unmarked)."""
    handed_back = []
    one = batch_module._one
    monkeypatch.setattr(batch_module, "_one", lambda *a: handed_back.append(a[2:]) or one(*a))
    occ = np.zeros((21, 21), dtype=bool)
    for row in range(1, 21, 2):
        occ[row, :] = True
        occ[row, 0 if row % 4 == 3 else 20] = False
    starts, goals = [(0, 0), (20, 0), (0, 0)], [(3, 0), (20, 20), (20, 20)]
    for name in ("astar", "jps", "bidirectional-jps"):
        batch = solve_many(name, occ, starts, goals, return_paths=True)
        assert handed_back == [], name
        lengths = []
        for i, (s, g) in enumerate(pairs(starts, goals)):
            r = solve(name, occ, s, g)
            lengths.append(len(r.path))
            np.testing.assert_array_equal(batch.paths[i], expected_path(r))
        assert lengths[0] == 4 and min(lengths[1:]) > 200


def test_a_gridmap_and_its_array_give_the_same_answers():
    grid = maps.load("paper-20x20")
    occ = np.array(grid.occupancy)
    starts, goals = queries(occ, 5)
    starts, goals = starts[:-3], goals[:-3]  # the pocket is not walled off on this map
    for name in ("jps", "improved-hybrid-astar"):
        a = solve_many(name, grid, starts, goals, return_paths=True)
        b = solve_many(name, occ, starts, goals, return_paths=True)
        np.testing.assert_array_equal(a.cost, b.cost)
        for pa, pb in zip(a.paths, b.paths, strict=True):
            np.testing.assert_array_equal(pa, pb)


def test_no_queries():
    batch = solve_many("astar", np.zeros((4, 4), dtype=bool), [], [], return_paths=True)
    assert batch.cost.shape == batch.solved.shape == batch.time_s.shape == (0,)
    assert batch.paths == ()


@pytest.mark.parametrize(
    ("starts", "goals", "message"),
    [
        ([(0, 0), (9, 1)], [(1, 1), (2, 2)], r"^starts\[1\] \(9, 1\) is outside the 5x5 map"),
        ([(0, 0), (1, 1)], [(1, 1), (2, 0)], r"^goals\[1\] \(2, 0\) is on a blocked cell"),
        ([(0, 0), (1, -1)], [(1, 1), (2, 2)], r"^starts\[1\] \(1, -1\) is outside"),
        (np.array([[0, 0], [2**63 + 5, 0]], dtype=np.uint64), [(1, 1), (2, 2)],
         r"^starts\[1\] \(9223372036854775813, 0\) is outside"),
        ([(0, 0, 0)], [(1, 1)], r"^starts must be an \(n, 2\) array of cells \(x, y\), got "
         r"shape \(1, 3\)$"),
        ([0, 0], [(1, 1)], r"^starts must be an \(n, 2\) array .* shape \(2,\)$"),
        ([(0, 0), (1,)], [(1, 1), (2, 2)], r"^starts must be an \(n, 2\) array of cells"),
        ([(0.0, 0.0)], [(1, 1)], r"^starts must hold whole-number cells \(x, y\), got dtype "
         r"float64$"),
        ([(0, 0)], [(True, False)], r"^goals must hold whole-number cells .* dtype bool$"),
        ([(0, 0)], [(1, 1), (3, 3)], r"^starts and goals must be as many, got 1 starts and 2 "
         r"goals$"),
    ],
)  # fmt: skip
def test_bad_queries_are_one_line_errors_naming_the_query(starts, goals, message):
    occ = np.zeros((5, 5), dtype=bool)
    occ[0, 2] = True
    with pytest.raises(QueryError, match=message) as info:
        solve_many("astar", occ, starts, goals)
    assert "\n" not in str(info.value)


def test_bad_configurations_are_solves_errors():
    occ = np.zeros((5, 5), dtype=bool)
    with pytest.raises(PlannerConfigError, match="unknown planner 'a-star'"):
        solve_many("a-star", occ, [(0, 0)], [(1, 1)])
    with pytest.raises(PlannerConfigError, match="has no parameter 'rnage'"):
        solve_many("astar", occ, [(0, 0)], [(1, 1)], rnage=3)
    with pytest.raises(PlannerConfigError, match="ompl_simplifier needs OMPL"):
        solve_many("astar", occ, [(0, 0)], [(1, 1)], ompl_simplifier="simplify-max")


def test_the_public_name():
    assert planners.solve_many is solve_many
    assert "solve_many" in planners.__all__ and "BatchResult" in planners.__all__
