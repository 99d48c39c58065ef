"""Search times taken apart from the runs: what is timed, per run, and what a failure gives."""

from __future__ import annotations

import math

import numpy as np

import maps
from maps.grid import GridMap
from planners.query.search import Search
from study.run import search_timing
from study.run.search_timing import floor_goal, time_searches


def test_floor_goal_is_a_free_four_neighbour_or_none():
    occupancy = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 1]], dtype=bool)
    assert floor_goal(occupancy, (0, 0)) is None  # walled in on both sides
    assert floor_goal(occupancy, (1, 1)) == (2, 1)  # east first
    assert floor_goal(occupancy, (1, 2)) == (0, 2)  # east blocked: west
    assert floor_goal(occupancy, (2, 0)) == (2, 1)  # off the map east, west blocked: south


def test_search_time_is_the_results_time_and_excludes_smoothing():
    grid = maps.load("paper-20x20")
    (query,) = maps.entry("paper-20x20").queries()
    search = Search("improved-hybrid-astar", grid, query.start, query.goal, smoother="paper")
    search.step(10**9)
    before = search.search_time_s()
    result = search.result()
    assert result.smoothing_time_s > 0
    # Smoothing happened in result(); neither the search time nor the result's time grew.
    assert search.search_time_s() == before == result.time_s


def test_every_configuration_gets_one_time_per_run_and_a_floor():
    grid = maps.load("paper-10x10")
    (query,) = maps.entry("paper-10x10").queries()
    configs = {
        "a": ("astar", {}),
        "h": ("improved-hybrid-astar", {"smooth": False}),
        "h-spline": ("improved-hybrid-astar", {"smoother": "paper"}),
    }
    times = time_searches(configs, grid, query.start, query.goal, runs=4, time_limit_s=1.0, seed=1)
    assert set(times) == set(configs)
    for t in times.values():
        assert len(t.runs) == len(t.floor) == 4
        assert all(v > 0 and math.isfinite(v) for v in (*t.runs, *t.floor, t.warm_up_s))


def test_each_configuration_is_timed_in_a_block_of_its_own(monkeypatch):
    # Timed right after another configuration's search, a search reads slower by an amount
    # that depends on that configuration: no other search may come between a configuration's
    # warm-up and its timed searches.
    order = []

    def fake(planner, grid, start, goal, params, limit):
        order.append(planner)
        return float(len(order))

    monkeypatch.setattr(search_timing, "_timed_search", fake)
    monkeypatch.setattr(search_timing, "WARM_S", 0.0)  # one untimed search after the warm-up
    names = [f"c{i}" for i in range(6)]
    configs = {n: (n, {}) for n in names}
    grid = GridMap(np.zeros((1, 1), bool))  # no 4-neighbour: no floor blocks
    times = time_searches(configs, grid, (0, 0), (0, 0), runs=4, time_limit_s=1.0, seed=1)
    blocks = [order[6 * b : 6 * (b + 1)] for b in range(6)]
    assert sorted(block[0] for block in blocks) == names  # every configuration once
    assert all(len(set(block)) == 1 for block in blocks)  # 2 untimed + 4 timed, nothing between
    for b, block in enumerate(blocks):
        t = times[block[0]]
        assert t.warm_up_s == 6 * b + 1  # the block's first search
        assert t.runs == tuple(float(6 * b + k) for k in range(3, 7))  # its last four
    assert [block[0] for block in blocks] != names  # the blocks in a drawn order...
    again = []
    monkeypatch.setattr(search_timing, "_timed_search", lambda p, *a: again.append(p) or 1.0)
    time_searches(configs, grid, (0, 0), (0, 0), runs=4, time_limit_s=1.0, seed=1)
    assert again == order  # ... the same every time (seeded)
    assert all(math.isnan(v) for t in times.values() for v in t.floor)


def test_untimed_searches_run_for_the_warm_time_before_the_timed_ones(monkeypatch):
    # A process's first searches of a query read slow for longer than one untimed run (its
    # first configuration's timed searches read 1.5x those of a later one): the untimed
    # searches go on until WARM_S of wall time has passed.
    clock = [0.0]
    calls = []

    def fake(planner, *args):
        calls.append(planner)
        clock[0] += 0.001  # each search takes a millisecond of wall time
        return 0.001

    monkeypatch.setattr(search_timing, "_timed_search", fake)
    monkeypatch.setattr(search_timing.time, "perf_counter", lambda: clock[0])
    monkeypatch.setattr(search_timing, "WARM_S", 0.005)
    grid = GridMap(np.zeros((1, 1), bool))
    time_searches({"a": ("a", {})}, grid, (0, 0), (0, 0), runs=2, time_limit_s=1.0, seed=1)
    assert len(calls) == 1 + 5 + 2  # the warm-up, 5 ms of untimed searches, two timed


def test_each_unit_orders_its_blocks_by_its_own_seed(monkeypatch):
    # A fixed order would time the same configuration right after A* on every query of the
    # study; seeded per unit, the follower varies from unit to unit.
    order = []
    monkeypatch.setattr(search_timing, "_timed_search", lambda p, *a: order.append(p) or 1.0)
    monkeypatch.setattr(search_timing, "WARM_S", 0.0)
    names = [f"c{i}" for i in range(6)]
    configs = {n: (n, {}) for n in names}
    grid = GridMap(np.zeros((1, 1), bool))
    followers = set()
    for seed in range(20):
        order.clear()
        time_searches(configs, grid, (0, 0), (0, 0), runs=1, time_limit_s=1.0, seed=seed)
        blocks = order[::3]  # a warm-up, one untimed and one timed search each
        if blocks.index("c0") + 1 < len(blocks):
            followers.add(blocks[blocks.index("c0") + 1])
    assert len(followers) >= 3


def test_no_configuration_no_times():
    assert (
        time_searches(
            {}, GridMap(np.zeros((2, 2), bool)), (0, 0), (1, 1), runs=3, time_limit_s=1.0, seed=1
        )
        == {}
    )


def test_a_configuration_that_fails_is_not_timed_and_the_others_are():
    grid = GridMap(np.zeros((6, 6), bool))
    configs = {"bad": ("astar", {"movement": "7"}), "good": ("astar", {})}
    times = time_searches(configs, grid, (0, 0), (5, 5), runs=2, time_limit_s=1.0, seed=1)
    assert all(math.isnan(v) for v in (*times["bad"].runs, times["bad"].warm_up_s))
    assert all(v > 0 for v in times["good"].runs)


def test_a_search_stops_at_the_first_slice_past_the_time_limit(monkeypatch):
    steps = []
    step = Search.step

    def counted(self, max_expansions):
        steps.append(max_expansions)
        return step(self, max_expansions)

    monkeypatch.setattr(Search, "step", counted)
    monkeypatch.setattr(search_timing, "WARM_S", 0.0)
    grid = GridMap(np.zeros((300, 300), bool))  # Dijkstra needs far more than one slice here
    time_searches(
        {"d": ("dijkstra", {})}, grid, (0, 0), (299, 299), runs=2, time_limit_s=0.0, seed=1
    )
    # The warm-up, one untimed and two timed searches of the query, one slice each; the floor
    # query's searches end in their first.
    assert steps == [search_timing.SLICE_EXPANSIONS] * 8


def test_no_collection_runs_inside_the_clock(monkeypatch):
    import gc

    seen = []
    step = Search.step

    def watched(self, max_expansions):
        seen.append(gc.isenabled())
        return step(self, max_expansions)

    monkeypatch.setattr(Search, "step", watched)
    assert gc.isenabled()
    time_searches(
        {"a": ("astar", {})},
        GridMap(np.zeros((5, 5), bool)),
        (0, 0),
        (4, 4),
        runs=1,
        time_limit_s=1.0,
        seed=1,
    )
    assert seen and not any(seen) and gc.isenabled()
