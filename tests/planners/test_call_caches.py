"""What :func:`planners.solve` keeps between calls must never give a stale answer.

Per :class:`~maps.grid.GridMap` (immutable) and planner configuration the resolved parameters,
the safety costs and the problem's query-independent part are kept (planners.query.prepared); per
planner and given parameters, their resolution. A plain array may change between two calls, so
nothing of it is kept. And what solve() makes cheaper (no Search where nothing can interrupt
the search, records without their __init__) must give the answer the plain way gives.
"""

from __future__ import annotations

import dataclasses
import gc

import numpy as np
import pytest

from maps.grid import GridMap
from planners import (
    PLANNERS,
    PlannerConfigError,
    QueryError,
    Search,
    SearchResult,
    solve,
    validate_path,
)
from planners.geometry.validation import validate_polyline
from planners.grid.problem import GridProblem, make_problem, pose, problem_template
from planners.kernels.paths import trace
from planners.query import prepared as _prepared

from .reference import distances

# Smoothing is beside the point here and slow; every other planner runs with its defaults.
PARAMS = {
    name: {"smooth": False} if "smooth" in spec.param_names else {}
    for name, spec in PLANNERS.items()
}


def two_maps() -> tuple[np.ndarray, np.ndarray]:
    """Two 9 × 9 maps of one shape: a wall with its gap at the top, and at the bottom."""
    a = np.zeros((9, 9), dtype=bool)
    a[1:, 4] = True
    b = np.zeros((9, 9), dtype=bool)
    b[:-1, 4] = True
    return a, b


def checked(grid, occ: np.ndarray, planner: str, start, goal) -> SearchResult:
    """``planner``'s answer on ``grid``, validated on ``occ`` (and optimal where promised)."""
    result = solve(planner, grid, start, goal, **PARAMS[planner])
    assert result.solved
    length_cost = PLANNERS[planner].costs is None
    cost = result.cost if length_cost else None
    if PLANNERS[planner].any_angle:
        validate_polyline(occ, result.path, start=start, goal=goal, cost=cost)
    else:
        validate_path(occ, result.path, start=start, goal=goal, cost=cost)
    if result.optimal and length_cost:
        best = distances(occ, "8", start)[goal[1], goal[0]]
        assert result.cost == pytest.approx(best, rel=1e-9)
    return result


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_two_maps_of_one_shape_do_not_share_what_is_kept(planner):
    a, b = two_maps()
    map_a, map_b = GridMap(a, name="gap-top"), GridMap(b, name="gap-bottom")
    start, goal = (0, 4), (8, 4)
    first = [checked(m, occ, planner, start, goal) for m, occ in ((map_a, a), (map_b, b))]
    again = [checked(m, occ, planner, start, goal) for m, occ in ((map_b, b), (map_a, a))]
    assert first == again[::-1]
    assert first[0].path != first[1].path
    # The same answer as on a map never searched before (nothing kept yet).
    assert first[0] == checked(GridMap(a, name="gap-top"), a, planner, start, goal)


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_an_array_changed_between_calls_is_read_again(planner):
    a, b = two_maps()
    occ = a.copy()
    start, goal = (0, 4), (8, 4)
    top = checked(occ, a, planner, start, goal)
    occ[:] = b  # the same array object, other cells
    bottom = checked(occ, b, planner, start, goal)
    assert top.path != bottom.path
    occ[:] = a
    assert checked(occ, a, planner, start, goal) == top


def test_given_parameters_are_resolved_by_type_and_value():
    occ = np.zeros((5, 5), dtype=bool)
    assert solve("astar", occ, (0, 0), (4, 4), smooth=True).smoothed is not None
    with pytest.raises(PlannerConfigError, match="must be a bool"):
        solve("astar", occ, (0, 0), (4, 4), smooth=1)  # 1 == True, yet not a bool
    four = solve("astar", occ, (0, 0), (4, 4), movement="4")
    eight = solve("astar", occ, (0, 0), (4, 4), movement="8")
    assert (four.cost, eight.cost) == (8.0, pytest.approx(4 * 2**0.5))


def test_a_search_s_parameters_are_its_own():
    occ = np.zeros((5, 5), dtype=bool)
    search = Search("astar", occ, (0, 0), (4, 4))
    search.params["movement"] = "4"
    assert Search("astar", occ, (0, 0), (4, 4)).params["movement"] == "8"
    result = solve("astar", occ, (0, 0), (4, 4))
    result.params["movement"] = "4"
    assert solve("astar", occ, (0, 0), (4, 4)).params["movement"] == "8"


@pytest.mark.parametrize(
    ("planner", "goal", "kwargs"),
    [
        ("astar", (5, 3), {}),  # solved, at once
        ("astar", (5, 5), {}),  # no path (walled in)
        ("astar", (5, 3), {"max_expansions": 1}),  # budget exhausted, through a Search
        ("astar", (5, 3), {"return_expanded": True}),
        ("improved-hybrid-astar", (5, 3), {}),  # smoothed
        ("improved-hybrid-astar", (5, 3), {"safety_rule": "reject", "smooth": False}),
    ],
)
def test_a_result_has_every_field_and_no_other(planner, goal, kwargs):
    occ = np.zeros((6, 6), dtype=bool)
    occ[4, 5] = occ[5, 4] = occ[4, 4] = True  # (5, 5) walled in
    result = solve(planner, occ, (0, 0), goal, **kwargs)
    assert result.__dict__.keys() == {f.name for f in dataclasses.fields(SearchResult)}
    made = SearchResult(**result.__dict__)
    assert made == result and repr(made) == repr(result)


def test_records_equal_those_their_constructor_makes():
    result = solve("bidirectional-astar", np.zeros((6, 6), dtype=bool), (0, 0), (5, 3))
    values = {f.name: getattr(result, f.name) for f in dataclasses.fields(SearchResult)}
    made = SearchResult(**values)
    assert made == result and hash(made) == hash(result) and repr(made) == repr(result)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.cost = 0.0  # type: ignore[misc]
    problem = make_problem(np.zeros((3, 4), dtype=bool), (0, 0), (3, 2), "4")
    fields = {f.name: getattr(problem, f.name) for f in dataclasses.fields(GridProblem)}
    assert repr(GridProblem(**fields)) == repr(problem)


@pytest.mark.parametrize("n", [1, 2, 5, 32, 33, 200])
def test_trace_finds_every_repeated_cell(n):
    rng = np.random.default_rng(n)
    for _ in range(200):
        cells = rng.integers(0, 3 * n, size=n)
        assert trace(cells, 7)[3] == (len(set(cells.tolist())) < n)


def obstacle_map(seed: int, n: int = 12) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """A random ``n × n`` map with 25 % blocked cells and two free corners joined by a path."""
    rng = np.random.default_rng(seed)
    while True:
        occ = rng.random((n, n)) < 0.25
        occ[0, 0] = occ[-1, -1] = False
        if np.isfinite(distances(occ, "8", (0, 0))[-1, -1]):
            return occ, (0, 0), (n - 1, n - 1)


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_solve_gives_what_a_search_run_to_its_end_gives(planner):
    # solve() skips the Search where nothing can interrupt the search: the same answer.
    occ, start, goal = obstacle_map(1)
    for grid in (GridMap(occ, name="random"), occ):
        search = Search(planner, grid, start, goal, **PARAMS[planner])
        search.step(10**9)
        through_search = search.result()
        answer = solve(planner, grid, start, goal, **PARAMS[planner])
        assert answer == through_search
        assert (answer.path, answer.waypoints) == (through_search.path, through_search.waypoints)
        assert answer.time_s > 0.0


def test_maps_made_and_dropped_in_turn_never_get_another_s_entry():
    # A dropped map's id is soon reused by a new map: what was kept for it must not be.
    kept_before = len(_prepared._PREPARED)
    for seed in range(40):
        occ, start, goal = obstacle_map(seed, n=8)
        grid = GridMap(occ, name="m")
        for planner in ("astar", "improved-hybrid-astar"):
            kept = checked(grid, occ, planner, start, goal)
            assert kept == checked(occ, occ, planner, start, goal)  # a plain array keeps nothing
        del grid, kept  # freed here by reference counting: its id is free for the next map
    gc.collect()
    assert len(_prepared._PREPARED) <= kept_before + 1


@pytest.mark.parametrize(
    ("planner", "options"),
    [
        ("improved-hybrid-astar", {}),  # smooths: a Search
        ("safe-astar", {"safety_rule": "reject"}),  # a grid of its own per query: a Search
        ("safe-astar", {"max_expansions": 10**6}),  # a budget: a Search
        ("safe-astar", {}),  # neither: no Search
    ],
)
def test_a_plain_array_s_costs_are_made_once_per_call(monkeypatch, planner, options):
    made = []
    spec = PLANNERS[planner]

    def counted(grid, params):
        made.append(1)
        return spec.costs(grid, params)

    monkeypatch.setitem(PLANNERS, planner, dataclasses.replace(spec, costs=counted))
    occ, start, goal = obstacle_map(4)
    for calls in (1, 2):
        assert solve(planner, occ, start, goal, **options).solved
        assert len(made) == calls


@pytest.mark.parametrize(
    ("start", "message"),
    [
        (None, r"start must be a cell \(x, y\), got None"),
        ((0.5, 1), r"start \(0.5, 1\) must have whole-number coordinates"),
        ((9, 0), r"start \(9, 0\) is outside the 4x4 map 'small'"),
    ],
)
@pytest.mark.parametrize("options", [{}, {"max_expansions": 5}, {"safety_rule": "reject"}])
def test_a_bad_start_is_one_query_error_whichever_way_solve_goes(start, message, options):
    # None raised a TypeError traceback before the cells were checked first.
    grid = GridMap(np.zeros((4, 4), dtype=bool), name="small")
    with pytest.raises(QueryError, match=message):
        solve("safe-astar", grid, start, (3, 3), **options)


def test_an_unhashable_parameter_is_refused_and_never_kept():
    grid = GridMap(np.zeros((4, 4), dtype=bool), name="small")
    with pytest.raises(PlannerConfigError, match="movement"):
        solve("astar", grid, (0, 0), (3, 3), movement=["8"])
    assert solve("astar", grid, (0, 0), (3, 3), movement="8").solved


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_a_query_from_a_cell_to_itself(planner):
    occ, _, _ = obstacle_map(2)
    search = Search(planner, occ, (0, 0), (0, 0), **PARAMS[planner])
    search.step(1)  # a single expansion at most: the roots are put in by the first slice
    for result in (search.result(), solve(planner, occ, (0, 0), (0, 0), **PARAMS[planner])):
        assert result.solved and result.path == ((0, 0),) and result.waypoints == ((0, 0),)
        assert result.cost == 0.0 and result.length_cells == 0.0


def test_pose_is_dataclasses_replace():
    problem = make_problem(np.zeros((3, 4), dtype=bool), (0, 0), (3, 2), "4")
    template = problem_template(np.zeros((3, 4), dtype=bool), "4")
    posed = pose(template, (1, 0), (3, 2))
    assert repr(posed) == repr(dataclasses.replace(problem, start=8))
    assert posed.__dict__.keys() == {f.name for f in dataclasses.fields(GridProblem)}
    assert template.problem.start == -1  # the template is left as it was
