"""Many queries of one planner on one map in one call: :func:`solve_many`.

:func:`planners.solve` pays, for every query, the Python around its search: the checks, the
problem, the engine, the kernel's dispatch and the result. Here all of that is paid once per
call: the configuration and the map's per-cell arrays are prepared once, one engine is made
(its arrays from the pool), and the queries run back to back in one compiled loop that calls
that engine's own kernel for each of them, resetting the engine's state in between, inside the
loop. Each query is timed inside the loop too (``CLOCK_MONOTONIC``, the clock of
:func:`time.perf_counter` on Linux), around its kernel call: the search and its path's
reconstruction, what :attr:`planners.SearchResult.time_s` covers.

A few queries are handed back to :func:`planners.solve`'s own code after the loop: those whose
cell path visits a cell twice (the halves of a bidirectional JPS that met late, or jumps that
a penalty made cross), whose cost :func:`planners.solve` recomputes once the loop is cut
out, and those whose path did not fit the engine's buffer. Configurations that cannot run in
the loop — per-query grids (``safety_rule="reject"``, and the Nav2 planners' cells that are
never entered but at a query's own ends) or an engine the loop does not know — run every query
through that code, one after the other: the same results, without the saving.
"""

from __future__ import annotations

import itertools
import math
import time
from typing import Any, NamedTuple

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from maps.grid import GridMap
from planners.errors import QueryError
from planners.grid.problem import check_cell, pose
from planners.kernels.jit import jit
from planners.kernels.paths import trace_into
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    MEET,
    NO_OTHER,
    SIZE_F,
    UNLIMITED,
    _reset,
    release_now,
    seed,
)
from planners.lookup import grid_planner_spec
from planners.query import warm
from planners.query.prepared import Prepared, prepared
from planners.query.search import Search, solve_at_once
from planners.result import SearchResult
from planners.search.astar import AStarEngine, _astar_kernel
from planners.search.bidirectional import BidirectionalAStarEngine, _bidirectional_kernel
from planners.search.jps.bidirectional import BidirectionalJPSEngine, _bidirectional_jps_kernel
from planners.search.jps.search import JPSEngine, _jps_kernel
from planners.search.theta_star import ThetaStarEngine, _theta_kernel

# The expansions a loop stores for a query it hands back to planners.solve's code (a path that
# visits a cell twice, or one too long for the kernel's buffer): overwritten by that code's.
_AGAIN = -1


class BatchResult(NamedTuple):
    """What :func:`solve_many` returns: one entry per query, in the order given.

    Attributes
    ----------
    planner : str
        The planner's registry name.
    params : dict
        Its resolved parameters (as :attr:`planners.SearchResult.params`).
    cost : numpy.ndarray of float, shape (n,)
        Each query's :attr:`~planners.SearchResult.cost`; ``inf`` where it is not solved.
    solved : numpy.ndarray of bool, shape (n,)
        Whether a path was found (an unreachable goal is not an error).
    expansions, generated : numpy.ndarray of int, shape (n,)
        Nodes taken off and put on the open lists, as a query's result counts them.
    time_s : numpy.ndarray of float, shape (n,)
        Seconds of each search and its path's reconstruction (no checks, no set-up).
    paths : tuple of numpy.ndarray, or None
        With ``return_paths=True``: each query's path as an ``(m, 2)`` array — the cells
        ``(x, y)`` of :attr:`~planners.SearchResult.path` (an any-angle planner's vertices), or,
        where the configuration smooths, the smoothed curve of
        :attr:`~planners.SearchResult.smoothed`; ``(0, 2)`` where not solved.
    smoothing_time_s : numpy.ndarray of float, shape (n,)
        Seconds of each smoothing (zero where nothing was smoothed: no path, no smoothing,
        or no paths asked for).
    """

    planner: str
    params: dict[str, Any]
    cost: np.ndarray
    solved: np.ndarray
    expansions: np.ndarray
    generated: np.ndarray
    time_s: np.ndarray
    paths: tuple[np.ndarray, ...] | None
    smoothing_time_s: np.ndarray


@intrinsic
def _monotonic_ns(typingctx):
    """Nanoseconds of ``CLOCK_MONOTONIC`` (C's ``clock_gettime``, called by name, so that the
    compiled code stays cacheable: a ctypes function's address would not be)."""

    def codegen(context, builder, signature, args):
        i32, i64 = ir.IntType(32), ir.IntType(64)
        timespec = ir.LiteralStructType([i64, i64])
        fnty = ir.FunctionType(i32, [i32, timespec.as_pointer()])
        clock_gettime = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        ts = cgutils.alloca_once(builder, timespec)
        builder.call(clock_gettime, [ir.Constant(i32, time.CLOCK_MONOTONIC), ts])
        seconds = builder.load(cgutils.gep_inbounds(builder, ts, 0, 0))
        nanoseconds = builder.load(cgutils.gep_inbounds(builder, ts, 0, 1))
        return builder.add(builder.mul(seconds, ir.Constant(i64, 1_000_000_000)), nanoseconds)

    return types.int64(), codegen


@jit
def _begin(st, came, touched, n_touched, counters):
    """The engine's state as a new engine's: nothing reached, fresh counters."""
    _reset(st, came, touched, n_touched)
    for i in range(counters.size):
        counters[i] = 0
    counters[MEET] = -1


@jit
def _record(
    q, status, cost, path, n_path, t0, counters, seen, solved, costs, expansions, generated,
    time_s, out, offsets,
):  # fmt: skip
    """Store query ``q``'s outcome (timed from ``t0``), and its path ``path[:n_path]`` into
    ``out`` if ``offsets`` is not empty; returns ``(stored, handed back)``: nothing is stored if
    ``out`` cannot hold the path. With ``seen`` (a mark per padded cell) not empty, a path that
    visits a cell twice is handed back."""
    time_s[q] = (_monotonic_ns() - t0) * 1e-9
    found = status == FOUND
    again = found and n_path < 0  # the kernel's buffer could not hold the path
    if found and seen.size > 0:
        for i in range(n_path):
            v = path[i]
            if seen[v] == q:
                again = True
                break
            seen[v] = q
    if offsets.size > 0:
        n_kept = n_path if found and not again else 0
        end = offsets[q] + n_kept
        if end > out.size:
            # Stored on the next call, which searches the query again: its cells unmarked, or
            # they would read as visited twice (a path handed back has no room taken).
            if seen.size > 0:
                for i in range(n_kept):
                    seen[path[i]] = -1
            return False, False
        for i in range(n_kept):
            out[offsets[q] + i] = path[i]
        offsets[q + 1] = end
    solved[q] = found
    costs[q] = cost
    expansions[q] = _AGAIN if again else counters[EXPANSIONS]
    generated[q] = counters[GENERATED]
    return True, again


# One loop per kernel. Each calls its kernel as the engine's advance does, with the engine's own
# arrays (the same argument types, so numba reuses the kernel it compiled for the engine), and
# returns the index of the first query it did not store (all stored: ends.shape[0]).
@jit
def _astar_many(
    free, wp, hmode, dx, dy, delta, cost, side_a, side_b, strict, enter_cost, step_scale, bias,
    st, came, nodes, keys, gs, touched, n_touched, path, counters, budget, no_other,
    ends, first, seen, solved, costs, expansions, generated, time_s, out, offsets,
):  # fmt: skip
    n_again = 0
    for q in range(first, ends.shape[0]):
        _begin(st, came, touched, n_touched, counters)
        t0 = _monotonic_ns()
        status, n_path, c = _astar_kernel(
            free, wp, ends[q, 0], ends[q, 1], hmode, dx, dy, delta, cost, side_a, side_b,
            strict, enter_cost, step_scale, bias, st, nodes, keys, gs, touched, n_touched, path,
            counters, budget, no_other,
        )  # fmt: skip
        stored, again = _record(
            q, status, c, path, n_path, t0, counters, seen, solved, costs, expansions,
            generated, time_s, out, offsets,
        )  # fmt: skip
        if not stored:
            return q, n_again
        n_again += again
    return ends.shape[0], n_again


@jit
def _jps_many(
    free, events, table, wp, model, hmode, bias, st, came, nodes, keys, gs, touched, n_touched,
    path, counters, budget, no_other, prune,
    ends, first, seen, solved, costs, expansions, generated, time_s, out, offsets,
):  # fmt: skip
    n_again = 0
    for q in range(first, ends.shape[0]):
        _begin(st, came, touched, n_touched, counters)
        t0 = _monotonic_ns()
        status, n_cells, _, c = _jps_kernel(
            free, events, table, wp, ends[q, 0], ends[q, 1], model, hmode, bias, st, came,
            nodes, keys, gs, touched, n_touched, path, counters, budget, no_other, prune,
        )  # fmt: skip
        stored, again = _record(
            q, status, c, path, n_cells, t0, counters, seen, solved, costs, expansions,
            generated, time_s, out, offsets,
        )  # fmt: skip
        if not stored:
            return q, n_again
        n_again += again
    return ends.shape[0], n_again


@jit
def _bidirectional_many(
    free, wp, hmode, dx, dy, delta, cost, side_a, side_b, strict, enter_cost, step_scale, bias,
    balanced, first_meeting,
    st_f, came_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
    st_b, came_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
    counters, mu_box, path, budget,
    ends, first, seen, solved, costs, expansions, generated, time_s, out, offsets,
):  # fmt: skip
    n_again = 0
    for q in range(first, ends.shape[0]):
        _begin(st_f, came_f, touched_f, nt_f, counters)
        _reset(st_b, came_b, touched_b, nt_b)
        mu_box[0] = np.inf
        s, g = ends[q, 0], ends[q, 1]
        t0 = _monotonic_ns()
        if s == g:  # found before any expansion, as the engine has it
            status, n_path = FOUND, 1
            path[0], mu_box[0] = s, 0.0
        else:
            status, n_path = _bidirectional_kernel(
                free, wp, s, g, hmode, dx, dy, delta, cost, side_a, side_b, strict,
                enter_cost, step_scale, bias, balanced, first_meeting,
                st_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
                st_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
                counters, mu_box, path, budget,
            )  # fmt: skip
        c = mu_box[0]
        stored, again = _record(
            q, status, c, path, n_path, t0, counters, seen, solved, costs, expansions,
            generated, time_s, out, offsets,
        )  # fmt: skip
        if not stored:
            return q, n_again
        n_again += again
    return ends.shape[0], n_again


@jit
def _bidirectional_jps_many(
    free, events, table, wp, model, hmode, bias, first_meeting,
    st_f, came_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
    st_b, came_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
    counters, mu_box, jumps, cells, budget,
    ends, first, seen, solved, costs, expansions, generated, time_s, out, offsets,
):  # fmt: skip
    n_again = 0
    for q in range(first, ends.shape[0]):
        _begin(st_f, came_f, touched_f, nt_f, counters)
        _reset(st_b, came_b, touched_b, nt_b)
        mu_box[0] = np.inf
        s, g = ends[q, 0], ends[q, 1]
        t0 = _monotonic_ns()
        if s == g:  # found before any expansion, as the engine has it
            status, n_cells = FOUND, 1
            cells[0], mu_box[0] = s, 0.0
        else:
            status, _, n_cells = _bidirectional_jps_kernel(
                free, events, table, wp, s, g, model, hmode, bias, first_meeting,
                st_f, came_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
                st_b, came_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
                counters, mu_box, jumps, cells, budget,
            )  # fmt: skip
        c = mu_box[0]
        stored, again = _record(
            q, status, c, cells, n_cells, t0, counters, seen, solved, costs, expansions,
            generated, time_s, out, offsets,
        )  # fmt: skip
        if not stored:
            return q, n_again
        n_again += again
    return ends.shape[0], n_again


@jit
def _theta_many(
    free, blocked, wp, delta, side_a, side_b, strict, corner_cutting, scale, bias, h_weight,
    lazy, st, came, nodes, keys, gs, touched, n_touched, path, counters, budget,
    ends, first, seen, solved, costs, expansions, generated, time_s, out, offsets,
):  # fmt: skip
    n_again = 0
    for q in range(first, ends.shape[0]):
        _begin(st, came, touched, n_touched, counters)
        s, g = ends[q, 0], ends[q, 1]
        # The root on the open list, as the engine puts it there when it is made.
        key = h_weight * math.hypot(s % wp - g % wp, s // wp - g // wp)
        if bias.size > 0:
            key += bias[s]
        seed(st, nodes, keys, gs, touched, n_touched, np.uint64(s), key)
        counters[SIZE_F] = 1
        t0 = _monotonic_ns()
        status = _theta_kernel(
            free, blocked, wp, g, delta, side_a, side_b, strict, corner_cutting, scale, bias,
            h_weight, lazy, st, nodes, keys, gs, touched, n_touched, counters, budget,
        )  # fmt: skip
        n_path, c = 0, np.inf
        if status == FOUND:  # the path is the chain of parents (the engine's route)
            n_path, c = trace_into(st, g, path), st[g].g
        stored, again = _record(
            q, status, c, path, n_path, t0, counters, seen, solved, costs, expansions,
            generated, time_s, out, offsets,
        )  # fmt: skip
        if not stored:
            return q, n_again
        n_again += again
    return ends.shape[0], n_again


@jit
def _ends(starts, goals, occ, wp, ends):
    """The padded indices of every query's start and goal into ``ends``; returns -1, or the
    index of the first cell off the map or blocked (``n`` + its index for a goal)."""
    h, w = occ.shape
    n = starts.shape[0]
    for k in range(2 * n):
        cells = starts if k < n else goals
        i = k if k < n else k - n
        x, y = cells[i, 0], cells[i, 1]
        if x < 0 or x >= w or y < 0 or y >= h or occ[y, x]:
            return k
        ends[i, 0 if k < n else 1] = (y + 1) * wp + x + 1
    return -1


class _Loop(NamedTuple):
    """A compiled loop with the arguments of one engine in front of the queries'."""

    run: Any
    args: tuple
    # What decides the loop's argument types beside the engine class (the kinds of JPS scan).
    variant: tuple
    # Whether a path may visit a cell twice (it is then handed back to planners.solve's code).
    may_repeat: bool


def _astar_loop(engine: AStarEngine) -> _Loop:
    p, m, side = engine.problem, engine.problem.moves, engine.side
    args = (
        p.free, p.padded_width, engine._hmode, m.dx, m.dy, m.delta, m.cost, m.side_a, m.side_b,
        m.strict, p.enter_cost, p.step_scale, p.priority_bias, side.state, side.came,
        side.nodes, side.keys, side.gs, side.touched, side.n_touched, side.path,
        engine.counters, UNLIMITED, NO_OTHER,
    )  # fmt: skip
    return _Loop(_astar_many, args, (), False)  # one tree's path


def _jps_loop(engine: JPSEngine) -> _Loop:
    p, side, tab = engine.problem, engine.side, engine.tables
    args = (
        p.free, tab.events, tab.table, p.padded_width, p.moves.code, p.moves.heuristic,
        p.priority_bias, side.state, side.came, side.nodes, side.keys, side.gs, side.touched,
        side.n_touched, side.path, engine.counters, UNLIMITED, NO_OTHER, engine.prune,
    )  # fmt: skip
    # Without a bias in the keys the path is a shortest one, which never comes back to a cell.
    variant = (tab.events is None, tab.table is None)
    return _Loop(_jps_many, args, variant, p.priority_bias.size > 0)


def _bidirectional_loop(engine: BidirectionalAStarEngine) -> _Loop:
    p, m, f, b = engine.problem, engine.problem.moves, engine.forward, engine.backward
    args = (
        p.free, p.padded_width, m.heuristic, m.dx, m.dy, m.delta, m.cost, m.side_a, m.side_b,
        m.strict, p.enter_cost, p.step_scale, p.priority_bias, engine._balanced,
        engine._first_meeting,
        f.state, f.came, f.nodes, f.keys, f.gs, f.touched, f.n_touched,
        b.state, b.came, b.nodes, b.keys, b.gs, b.touched, b.n_touched,
        engine.counters, engine.mu, f.path, UNLIMITED,
    )  # fmt: skip
    # Its halves never share a cell but the meeting node: every cell is a node of both trees,
    # and a cell both trees' paths passed would have been the meeting node (found first, or
    # cheaper); so the joined path never comes back to a cell.
    return _Loop(_bidirectional_many, args, (), False)


def _bidirectional_jps_loop(engine: BidirectionalJPSEngine) -> _Loop:
    p, f, b, tab = engine.problem, engine.forward, engine.backward, engine.tables
    args = (
        p.free, tab.events, tab.table, p.padded_width, p.moves.code, p.moves.heuristic,
        p.priority_bias, engine._first_meeting,
        f.state, f.came, f.nodes, f.keys, f.gs, f.touched, f.n_touched,
        b.state, b.came, b.nodes, b.keys, b.gs, b.touched, b.n_touched,
        engine.counters, engine.mu, f.path, b.path, UNLIMITED,
    )  # fmt: skip
    # The cells between jump points are in neither tree: halves that met late can cross there.
    variant = (tab.events is None, tab.table is None)
    return _Loop(_bidirectional_jps_many, args, variant, True)


def _theta_loop(engine: ThetaStarEngine) -> _Loop:
    p, m, side = engine.problem, engine.problem.moves, engine.side
    args = (
        p.free, engine._blocked, p.padded_width, m.delta, m.side_a, m.side_b, m.strict,
        p.movement == "8-corner-cutting", p.step_scale, p.priority_bias, engine._h_weight,
        engine._lazy, side.state, side.came, side.nodes, side.keys, side.gs, side.touched,
        side.n_touched, side.path, engine.counters, UNLIMITED,
    )  # fmt: skip
    return _Loop(_theta_many, args, (), False)  # one tree's vertices


# Each engine class the loops know, and its loop (the engine's own classes only: a subclass
# may search differently).
_LOOPS = {
    AStarEngine: _astar_loop,
    JPSEngine: _jps_loop,
    BidirectionalAStarEngine: _bidirectional_loop,
    BidirectionalJPSEngine: _bidirectional_jps_loop,
    ThetaStarEngine: _theta_loop,
}
# The loops (and variants) that have run in this process: the first run of each compiles it or
# loads it from numba's cache, under a compile notice.
_ran: set[tuple] = set()
_NO_ARRAY = np.zeros(0, dtype=np.int64)


def solve_many(
    planner: str,
    grid: GridMap | np.ndarray,
    starts: Any,
    goals: Any,
    *,
    return_paths: bool = False,
    **params: Any,
) -> BatchResult:
    """Plan every query ``starts[i] → goals[i]`` on one map with the planner called ``planner``.

    Each query's ``cost``, ``solved``, ``expansions`` and ``generated`` are those of
    ``planners.solve(planner, grid, starts[i], goals[i], **params)``, and its path (with
    ``return_paths``) is that call's path, or its smoothed curve where the configuration
    smooths. The queries run back to back in one compiled loop (see :mod:`planners.query.batch`), so
    that a call costs little more than its searches. Configurations the loop cannot run —
    per-query grids: ``safety_rule="reject"``, and ``nav2-smac-2d`` and ``nav2-theta-star``,
    whose never-entered cells depend on the query's ends — run each query through
    :func:`planners.solve`'s own code instead: the same results at the same per-query cost.

    Parameters
    ----------
    planner : str
        A name in :data:`planners.PLANNERS`.
    grid : GridMap or array_like of bool, shape (H, W)
        The map; ``True`` = blocked, row 0 at the top, ``x`` = column.
    starts, goals : array_like of int, shape (n, 2)
        The queries' free cells ``(x, y)``, as many goals as starts.
    return_paths : bool
        Also return every query's path (:attr:`BatchResult.paths`); only then are paths
        smoothed.
    **params
        The planner's parameters, as for :func:`planners.solve`.

    Returns
    -------
    BatchResult
        Per-query arrays in the order of the queries; an unreachable goal is a query that is
        not ``solved`` (never an exception).

    Raises
    ------
    PlannerConfigError
        Unknown planner or parameter name, or a bad parameter value.
    QueryError
        ``starts`` or ``goals`` not an ``(n, 2)`` array of whole numbers, not as many goals as
        starts, or a cell off the map or blocked (the message names its index and value).

    Examples
    --------
    >>> grid = np.zeros((5, 5), dtype=bool)
    >>> grid[:4, 2] = True  # a wall in column 2, open at the bottom row
    >>> batch = solve_many("astar", grid, [(0, 0), (0, 0), (4, 4)], [(4, 0), (0, 0), (3, 0)])
    >>> batch.cost.round(3).tolist(), batch.solved.tolist(), batch.expansions.tolist()
    ([10.828, 0.0, 4.414], [True, True, True], [16, 1, 5])
    >>> solve_many("astar", grid, [(0, 0)], [(2, 1)])
    Traceback (most recent call last):
    ...
    planners.errors.QueryError: goals[0] (2, 1) is on a blocked cell of the map
    """
    spec = grid_planner_spec(planner)
    prep = prepared(spec, grid, params)
    s, g = _cell_array("starts", starts), _cell_array("goals", goals)
    n = s.shape[0]
    if g.shape[0] != n:
        raise QueryError(f"starts and goals must be as many, got {n} starts and {g.shape[0]} goals")
    template = prep.template
    problem = prep.occupancy if template is None else template.problem
    wp = prep.occupancy.shape[1] + 2
    ends = np.empty((n, 2), dtype=np.int64)
    bad = _ends(s, g, prep.occupancy, wp, ends) if n else -1
    if bad >= 0:
        what, given, i = ("starts", starts, bad) if bad < n else ("goals", goals, bad - n)
        x, y = np.asarray(given)[i].tolist()  # as given: int64 may have wrapped it
        check_cell(f"{what}[{i}]", (x, y), prep.occupancy, prep.name)  # raises
    engine = None
    if n and template is not None and prep.config.params["ompl_simplifier"] == "none":
        warm.ensure_compiled(spec.name)
        problem = pose(template, _cell(s, 0), _cell(g, 0))
        engine = prep.config.new_engine(problem)  # its costs were checked with the template
        if type(engine) not in _LOOPS:
            release_now(engine)
            engine = None
    if engine is None:  # also Search's refusal of the OMPL simplifier, on the first query
        return _one_by_one(prep, grid, s, g, return_paths)
    smoothing_time_s = np.zeros(n)
    batch = BatchResult(
        spec.name,
        dict(prep.config.params),
        np.empty(n),
        np.empty(n, dtype=bool),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n),
        None,
        smoothing_time_s,
    )
    try:
        out, offsets, n_again = _run(_LOOPS[type(engine)](engine), ends, batch, return_paths)
    finally:
        release_now(engine)
    again = np.flatnonzero(batch.expansions == _AGAIN).tolist() if n_again else []
    if return_paths:
        paths = _cell_paths(out, offsets, wp)
        if prep.config.params.get("smooth"):
            search = Search._of(prep, grid, _cell(s, 0), _cell(g, 0))
            release_now(search._engine)  # only its smoothing is used
            smoothed = batch.solved.copy()
            smoothed[again] = False
            for i in np.flatnonzero(smoothed).tolist():
                smoothing = search._smoothed(paths[i])
                paths[i], smoothing_time_s[i] = smoothing.smoothed, smoothing.time_s
        batch = batch._replace(paths=paths)
    for i in again:
        _store(batch, i, _one(prep, grid, _cell(s, i), _cell(g, i)))
    return batch if batch.paths is None else batch._replace(paths=tuple(batch.paths))


def _cell_array(what: str, values: Any) -> np.ndarray:
    """``values`` as an ``(n, 2)`` int64 array, or a one-line :class:`QueryError`."""
    try:
        arr = np.asarray(values)
    except ValueError:  # ragged
        raise QueryError(f"{what} must be an (n, 2) array of cells (x, y)") from None
    if arr.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise QueryError(f"{what} must be an (n, 2) array of cells (x, y), got shape {arr.shape}")
    if arr.dtype != np.int64:
        if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.integer):
            raise QueryError(f"{what} must hold whole-number cells (x, y), got dtype {arr.dtype}")
        wrapped = arr.astype(np.int64)  # beyond int64 (uint64): wrapped, and so off the map
        arr = np.where(wrapped == arr, wrapped, -1)
    return np.ascontiguousarray(arr)


def _cell(cells: np.ndarray, i: int) -> tuple[int, int]:
    x, y = cells[i].tolist()
    return x, y


def _run(
    loop: _Loop, ends: np.ndarray, batch: BatchResult, keep: bool
) -> tuple[np.ndarray, np.ndarray, int]:
    """Run ``loop`` over the queries ``ends`` into ``batch``'s arrays; returns the paths' padded
    cells with each query's slice of them (if ``keep``) and how many queries were handed back."""
    n = ends.shape[0]
    n_cells = loop.args[0].size  # the padded grid
    seen = np.full(n_cells, -1, dtype=np.int64) if loop.may_repeat else _NO_ARRAY
    # Room for paths as long as the map's side, to start with; it grows as needed.
    out = np.empty(n * 2 * math.isqrt(n_cells), dtype=np.int64) if keep else _NO_ARRAY
    offsets = np.zeros(n + 1, dtype=np.int64) if keep else _NO_ARRAY
    outputs = (batch.solved, batch.cost, batch.expansions, batch.generated, batch.time_s)
    key = (loop.run, *loop.variant)
    first, n_again = 0, 0
    while first < n:
        if key in _ran:
            first, again = loop.run(*loop.args, ends, first, seen, *outputs, out, offsets)
        else:
            with warm.compile_notice(f"the batch loop {loop.run.__name__}"):
                first, again = loop.run(*loop.args, ends, first, seen, *outputs, out, offsets)
            _ran.add(key)
        n_again += again
        if first < n:  # query `first` did not fit: room for it (a path fits its kernel's buffer)
            grown = np.empty(max(2 * out.size, offsets[first] + 2 * n_cells), dtype=np.int64)
            grown[: offsets[first]] = out[: offsets[first]]
            out = grown
    return out, offsets, n_again


def _cell_paths(out: np.ndarray, offsets: np.ndarray, wp: int) -> list[np.ndarray]:
    """Each query's slice of the stored padded indices ``out`` as ``(m, 2)`` map cells."""
    indices = out[: offsets[-1]]
    cells = np.empty((indices.size, 2), dtype=np.int64)
    np.divmod(indices, wp, out=(cells[:, 1], cells[:, 0]))
    cells -= 1
    cells.setflags(write=False)
    bounds = offsets.tolist()
    return [cells[a:b] for a, b in itertools.pairwise(bounds)]


def _one(prep: Prepared, grid: GridMap | np.ndarray, start: tuple, goal: tuple) -> SearchResult:
    """One query as :func:`planners.solve` runs it (without its parameter look-up)."""
    if prep.at_once:
        return solve_at_once(prep, start, goal)
    search = Search._of(prep, grid, start, goal)
    search.step(UNLIMITED)
    return search.result()


def _store(batch: BatchResult, i: int, result: SearchResult) -> None:
    """Write query ``i``'s result into the batch's arrays (and paths list, if any)."""
    batch.cost[i] = result.cost
    batch.solved[i] = result.solved
    batch.expansions[i] = result.expansions
    batch.generated[i] = result.generated
    batch.time_s[i] = result.time_s
    batch.smoothing_time_s[i] = result.smoothing_time_s
    if batch.paths is not None:
        path = result.smoothed
        if path is None:
            path = np.asarray(result.path, dtype=np.int64).reshape(-1, 2)
            path.setflags(write=False)
        batch.paths[i] = path


def _one_by_one(
    prep: Prepared, grid: GridMap | np.ndarray, s: np.ndarray, g: np.ndarray, return_paths: bool
) -> BatchResult:
    """Every query through :func:`_one`: configurations the loops cannot run."""
    n = s.shape[0]
    batch = BatchResult(
        prep.config.spec.name,
        dict(prep.config.params),
        np.empty(n),
        np.empty(n, dtype=bool),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n),
        [None] * n if return_paths else None,
        np.empty(n),
    )
    for i in range(n):
        _store(batch, i, _one(prep, grid, _cell(s, i), _cell(g, i)))
    return batch if batch.paths is None else batch._replace(paths=tuple(batch.paths))
