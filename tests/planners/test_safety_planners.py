"""safe-astar and improved-hybrid-astar: the paper's safety penalty, its two readings, and
every ablation between plain A* and the full method."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import maps
from maps import GridMap
from planners import PLANNERS, PlannerConfigError, Search, solve, validate_path
from planners.geometry.traversal import colliding_segments
from planners.params import MapLengthError
from study.metrics import path_metrics
from tests.planners.reference import distances


def brute_influence(occ: np.ndarray, s: int, outside_blocked: bool = True) -> np.ndarray:
    """m by counting obstacles in each (2s+1)^2 window, centre excluded (no convolution)."""
    h, w = occ.shape
    m = np.zeros((h, w), dtype=int)
    for y, x in itertools.product(range(h), range(w)):
        for dy, dx in itertools.product(range(-s, s + 1), repeat=2):
            if dx == dy == 0:
                continue
            yy, xx = y + dy, x + dx
            inside = 0 <= yy < h and 0 <= xx < w
            m[y, x] += occ[yy, xx] if inside else outside_blocked
    return m


ABLATIONS = [
    dict(zip(("bidirectional", "jps", "safety", "smooth"), flags, strict=True))
    for flags in itertools.product((False, True), repeat=4)
]


def ablation_id(params):
    return "+".join(k for k, v in params.items() if v) or "plain"


# -- the cost reading is exactly optimal ------------------------------------------------------
COST_PLANNERS = [
    ("safe-astar", {"penalty": "cost"}),
    ("improved-hybrid-astar", {"penalty": "cost", "jps": False, "stop": "optimal"}),
    (
        "improved-hybrid-astar",
        {"penalty": "cost", "jps": False, "bidirectional": False, "smooth": False},
    ),
]


@pytest.mark.parametrize(("name", "params"), COST_PLANNERS, ids=lambda v: str(v))
@pytest.mark.parametrize("movement", ["4", "8", "8-corner-cutting"])
def test_cost_penalty_is_optimal_for_the_safety_weighted_graph(name, params, movement):
    rng = np.random.default_rng(2024)
    for trial in range(60):
        h, w = rng.integers(1, 25, size=2)
        occ = rng.random((h, w)) < rng.uniform(0, 0.4)
        free = np.argwhere(~occ)
        if len(free) < 1:
            continue
        (sy, sx), (gy, gx) = free[rng.integers(len(free), size=2)]
        s = int(rng.integers(1, 3))
        d = float(rng.choice([1.0, 5.0, 12.5]))
        penalty = brute_influence(occ, s) * d
        expected = distances(occ, movement, (sx, sy), enter_cost=penalty)[gy, gx]
        spec = PLANNERS[name]
        full = {**params, "movement": movement, "safety_distance": s, "d": d}
        assert spec.is_optimal(spec.resolve(full))
        result = solve(name, occ, (int(sx), int(sy)), (int(gx), int(gy)), **full)
        if math.isinf(expected):
            assert not result.solved, trial
            continue
        assert result.cost == pytest.approx(expected, rel=1e-9), trial
        validate_path(occ, result.path, movement=movement, cost=result.cost, enter_cost=penalty)


def test_paper_penalty_only_reorders_and_reports_length():
    grid = maps.load("paper-20x20")
    (q,) = maps.entry("paper-20x20").queries()
    result = solve("safe-astar", grid, q.start, q.goal)
    assert not result.optimal
    assert result.cost == pytest.approx(result.length_cells)
    validate_path(grid, result.path, start=q.start, goal=q.goal, cost=result.cost)


def test_jps_cannot_charge_the_penalty_as_a_cost():
    with pytest.raises(PlannerConfigError, match="JPS assumes uniform costs"):
        solve("improved-hybrid-astar", np.zeros((3, 3), bool), (0, 0), (2, 2), penalty="cost")


def test_safety_distance_in_metres_uses_the_resolution():
    occ = np.zeros((9, 30), bool)
    occ[0, :] = occ[8, :] = True
    grid = GridMap(occ, resolution_m=0.1)
    by_cells = solve("safe-astar", grid, (0, 4), (29, 4), safety_distance=3, penalty="cost")
    by_metres = solve("safe-astar", grid, (0, 4), (29, 4), safety_distance_m=0.25, penalty="cost")
    assert by_cells.cost == by_metres.cost  # 0.25 m on 0.1 m cells is 3 cells


# -- keeping away from obstacles -------------------------------------------------------------
def corridor_with_furniture() -> np.ndarray:
    """An 11-wide corridor with furniture along both walls; plain A* hugs the furniture."""
    occ = np.zeros((13, 40), bool)
    occ[0, :] = occ[12, :] = True
    for x in range(4, 36, 8):
        occ[1:4, x : x + 3] = True  # cabinets on the upper wall
        occ[9:12, x + 4 : x + 7] = True  # sofas on the lower wall
    return occ


CORRIDOR_QUERY = ((0, 4), (39, 8))


@pytest.mark.parametrize(
    ("name", "params"),
    [
        ("safe-astar", {"safety_rule": "reject"}),
        ("improved-hybrid-astar", {"safety_rule": "reject"}),
        ("improved-hybrid-astar", {"safety_rule": "reject", "stop": "optimal"}),
    ],
)
def test_reject_rule_keeps_the_safety_distance_where_the_map_allows(name, params):
    occ = corridor_with_furniture()
    m = brute_influence(occ, 1)
    start, goal = CORRIDOR_QUERY
    plain = solve("astar", occ, start, goal)
    assert max(m[y, x] for x, y in plain.path[1:-1]) > 0  # the shortest path hugs a block
    result = solve(name, occ, start, goal, **params)
    validate_path(occ, result.path, start=start, goal=goal, cost=result.length_cells)
    assert not result.safety_fallback
    assert all(m[y, x] == 0 for x, y in result.path[1:-1])
    # away from its ends (which sit by the map's edge and a sofa), the path keeps a cell clear
    metrics = path_metrics(GridMap(occ), np.asarray(result.path[1:-1]) + 0.5)
    assert metrics.min_clearance_cells >= 1.0


def test_reject_rule_falls_back_when_no_path_keeps_the_distance():
    occ = np.ones((3, 6), bool)
    occ[1, :] = False  # a one-cell corridor: every cell is next to a wall
    result = solve("safe-astar", occ, (0, 1), (5, 1), safety_rule="reject")
    assert result.solved and result.safety_fallback
    assert result.path == tuple((x, 1) for x in range(6))


@pytest.mark.parametrize("penalty", ["paper", "cost"])
def test_penalty_moves_safe_astar_off_the_furniture(penalty):
    # The penalty steers A*, which looks at every cell. (Under JPS it only re-orders jump
    # points, which gives no such guarantee: that is measured by the study, not asserted.)
    occ = corridor_with_furniture()
    grid = GridMap(occ)
    start, goal = CORRIDOR_QUERY
    plain = path_metrics(grid, np.asarray(solve("astar", occ, start, goal).path[1:-1]) + 0.5)
    result = solve("safe-astar", occ, start, goal, penalty=penalty)
    safe = path_metrics(grid, np.asarray(result.path[1:-1]) + 0.5)
    assert safe.min_clearance_cells >= 1.0 > plain.min_clearance_cells
    assert safe.unsafe_samples == 0 < plain.unsafe_samples
    assert safe.safety_cost == 0 < plain.safety_cost


# -- every ablation is one valid configuration --------------------------------------------------
@pytest.mark.parametrize("params", ABLATIONS, ids=ablation_id)
@pytest.mark.parametrize("name", ["paper-10x10", "paper-20x20", "paper-50x50"])
def test_every_ablation_is_valid_on_the_paper_maps(name, params):
    grid = maps.load(name)
    (q,) = maps.entry(name).queries()
    result = solve("improved-hybrid-astar", grid, q.start, q.goal, **params)
    assert result.solved
    validate_path(grid, result.path, start=q.start, goal=q.goal, cost=result.length_cells)
    if params["smooth"]:
        assert result.smoothed is not None
        assert not colliding_segments(grid.occupancy, result.smoothed, False).any()
        assert result.smoothed[0].tolist() == [q.start[0] + 0.5, q.start[1] + 0.5]
    else:
        assert result.smoothed is None


def test_ablations_reduce_to_the_search_core():
    grid = maps.load("paper-50x50")
    (q,) = maps.entry("paper-50x50").queries()
    off = {"safety": False, "smooth": False, "stop": "optimal"}
    for (bidirectional, jps), core in {
        (False, False): "astar",
        (True, False): "bidirectional-astar",
        (False, True): "jps",
        (True, True): "bidirectional-jps",
    }.items():
        hybrid = solve(
            "improved-hybrid-astar",
            grid,
            q.start,
            q.goal,
            bidirectional=bidirectional,
            jps=jps,
            **off,
        )
        plain = solve(core, grid, q.start, q.goal)
        if core == "jps":
            # jps prunes intermediate jump points (21 expansions here); the hybrid keeps the
            # paper's jump points, those of classic JPS (64, as jps expanded before pruning).
            assert hybrid.cost == pytest.approx(plain.cost) and hybrid.expansions == 64
        else:
            assert (hybrid.path, hybrid.expansions) == (plain.path, plain.expansions), core
        assert hybrid.optimal


# A random grid, a random query and a random configuration each example (a few milliseconds);
# 150 examples cover the parameter space without slowing the suite.
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**32 - 1),
    flags=st.sampled_from(ABLATIONS),
    stop=st.sampled_from(["optimal", "first-meeting"]),
    rule=st.sampled_from(["penalty", "reject"]),
    movement=st.sampled_from(["4", "8", "8-corner-cutting"]),
    s=st.integers(1, 3),
)
def test_hybrid_never_raises_and_returns_valid_paths(seed, flags, stop, rule, movement, s):
    rng = np.random.default_rng(seed)
    occ = rng.random(tuple(rng.integers(1, 30, size=2))) < rng.uniform(0, 0.45)
    free = np.argwhere(~occ)
    if len(free) == 0:
        return
    (sy, sx), (gy, gx) = free[rng.integers(len(free), size=2)]
    start, goal = (int(sx), int(sy)), (int(gx), int(gy))
    params = dict(flags, stop=stop, safety_rule=rule, movement=movement, safety_distance=s)
    if s > math.hypot(*occ.shape):
        # A safety distance beyond the map's diagonal means nothing there: a one-line refusal.
        with pytest.raises(MapLengthError, match="longer than the diagonal"):
            solve("improved-hybrid-astar", occ, start, goal, **params)
        return
    result = solve("improved-hybrid-astar", occ, start, goal, **params)
    reachable = math.isfinite(distances(occ, movement, start)[gy, gx])
    assert result.solved == reachable
    if result.solved:
        validate_path(occ, result.path, movement=movement, start=start, goal=goal)
        assert len(set(result.path)) == len(result.path)  # no loops where the halves meet


def test_the_penalty_is_made_once_per_map():
    from planners.grid.problem import make_problem
    from planners.methods.hybrid import safety_costs

    grid = maps.load("paper-50x50")
    params = PLANNERS["safe-astar"].resolve({})
    first, again = safety_costs(grid, params), safety_costs(grid, params)
    assert first.priority_bias is again.priority_bias
    assert not first.priority_bias.flags.writeable
    a = make_problem(grid, (2, 47), (45, 3), "8", priority_bias=first.priority_bias)
    b = make_problem(grid, (2, 47), (45, 3), "8", priority_bias=again.priority_bias)
    assert a.priority_bias is b.priority_bias
    other = safety_costs(grid, PLANNERS["safe-astar"].resolve({"d": 2.0}))
    assert other.priority_bias is not first.priority_bias


def test_reject_rule_times_only_the_searches_not_the_fall_backs_set_up(monkeypatch):
    # The fall-back's set-up (its grid, per-cell arrays and engine, the failed attempt's cells
    # listed for figures) is not search: a set-up made slow on purpose stays out of the clock.
    occ = np.ones((3, 6), bool)
    occ[1, :] = False
    slow_set_up = 0.2
    fall_back = Search._fall_back

    def slow_fall_back(self):
        time.sleep(slow_set_up)
        fall_back(self)

    monkeypatch.setattr(Search, "_fall_back", slow_fall_back)
    search = Search("safe-astar", occ, (0, 1), (5, 1), safety_rule="reject")
    search.step(10_000)
    result = search.result()
    assert result.solved and result.safety_fallback
    assert search.search_time_s() < slow_set_up / 2
