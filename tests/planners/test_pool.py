"""The pool of search sides: what an engine gives back, when, and in what state."""

from __future__ import annotations

import dataclasses
import gc
import threading

import numpy as np

from planners.grid.problem import make_problem
from planners.kernels import state as _state
from planners.kernels.heap import UNSEEN
from planners.kernels.state import (
    NO_DIRECTION,
    acquire_blank,
    release_now,
    release_side,
    release_with,
)
from planners.search.astar import AStarEngine
from planners.search.bidirectional import BidirectionalAStarEngine
from planners.search.jps.bidirectional import BidirectionalJPSEngine
from planners.search.jps.search import JPSEngine


def _is_blank(side: _state.Side) -> bool:
    return (
        side.n_touched[0] == 0
        and np.all(np.isinf(side.state["g"]))
        and np.all(side.state["parent"] == -1)
        and np.all(side.state["pos"] == UNSEEN)
        and np.all(side.came == NO_DIRECTION)
    )


def _searched_engine(n: int) -> AStarEngine:
    problem = make_problem(np.zeros((n, n), dtype=bool), (0, 0), (n - 1, n - 1), "8")
    engine = AStarEngine(problem)
    engine.advance(10**9)
    return engine


def test_release_now_gives_the_sides_back_blank_and_once():
    engine = _searched_engine(13)  # a size no other test uses: its pool entry is this test's
    side = engine.side
    assert side.n_touched[0] > 0
    release_now(engine)
    again = acquire_blank(side.state.size)
    assert again is side and _is_blank(again)
    del engine  # its callback finds nothing left to give back
    gc.collect()
    assert acquire_blank(side.state.size) is not side  # it was not put in the pool twice


def test_a_collected_engine_gives_its_sides_back():
    engine = _searched_engine(14)
    side = engine.side
    del engine
    gc.collect()
    again = acquire_blank(side.state.size)
    assert again is side and _is_blank(again)


def test_a_side_given_back_while_the_pool_is_held_does_not_deadlock():
    # As when a collection inside the pool's critical section frees an engine: its callback
    # returns the sides on the same thread.
    def give_back_inside():
        with _state._pool_lock:
            owner = type("Owner", (), {})()
            release_with(owner, acquire_blank(64))
            del owner
            release_side(acquire_blank(64))

    worker = threading.Thread(target=give_back_inside, daemon=True)
    worker.start()
    worker.join(timeout=10)
    assert not worker.is_alive(), "returning a side under the pool's lock deadlocked"


def test_a_route_outlives_the_side_it_was_traced_in():
    # The kernels trace the found path into their side's pooled buffer: a route must be a
    # copy, not a view that the next search on the same pooled side writes over.
    grid = np.zeros((15, 15), dtype=bool)  # a size no other test uses
    grid[7, 2:13] = True
    for engine_of in ENGINES:
        engine = engine_of(make_problem(grid, (0, 0), (14, 14), "8"))
        engine.advance(10**9)
        cells, turns, _ = engine.route()
        kept = cells.copy(), None if turns is None else turns.copy()
        side = _sides(engine)[0]
        release_now(engine)
        other = engine_of(make_problem(grid, (14, 0), (0, 14), "8"))
        assert side in _sides(other)  # the pooled side, reused
        other.advance(10**9)
        assert np.array_equal(cells, kept[0]) and other.route()[0][0] != cells[0]
        assert turns is None or np.array_equal(turns, kept[1])
        release_now(other)


def test_a_route_too_long_for_the_buffer_is_sized_apart():
    # A path that crosses itself can have more cells than the map; the kernels then leave
    # the path to route(), which sizes its own arrays.
    grid = np.zeros((16, 16), dtype=bool)
    grid[8, 1:15] = True
    for engine_of in ENGINES[1:3] + ENGINES[4:]:
        query = make_problem(grid, (0, 0), (15, 15), "8")
        whole = engine_of(query)
        whole.advance(10**9)
        expected = whole.route()
        release_now(whole)
        cramped = engine_of(query)
        for name in ("side", "backward"):  # bidirectional JPS: its cells' buffer
            if hasattr(cramped, name):
                side = getattr(cramped, name)
                setattr(cramped, name, dataclasses.replace(side, path=side.path[:3]))
        cramped.advance(10**9)
        got = cramped.route()
        assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1])
        assert got[2] == expected[2]
        release_now(cramped)


def _sides(engine) -> list:
    return [getattr(engine, n) for n in ("side", "forward", "backward") if hasattr(engine, n)]


ENGINES = (
    AStarEngine,
    JPSEngine,
    lambda p: JPSEngine(p, scan="plus"),
    lambda p: BidirectionalAStarEngine(p, stop="first-meeting", potential="front-to-end"),
    lambda p: BidirectionalJPSEngine(p, stop="first-meeting"),
)
