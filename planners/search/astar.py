"""A* and Dijkstra: the paper's "traditional A*", ``f = g + h`` (eq. 1), and ``h = 0``.

The compiled kernel expands the open node with the smallest key (ties: larger ``g``, then
smaller cell index — see :mod:`planners.kernels.heap`), relaxes the legal moves of the movement
model and stops when the goal is taken off the open list. With a consistent heuristic a closed node
is never reopened.

Hooks for later planners: a per-cell ``enter_cost`` charged in ``g`` when a cell is entered
(the heuristic stays admissible because it is non-negative), a per-cell ``step_scale`` that
multiplies the length of a move into the cell (admissible because it is at least 1) and a
per-cell ``priority_bias`` added to the key only. All are empty arrays by default and then
cost nothing.
"""

from __future__ import annotations

import numpy as np

from planners.grid.movement import H_ZERO
from planners.grid.problem import GridProblem
from planners.kernels.heap import CLOSED, pop, push_or_decrease
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit
from planners.kernels.paths import trace_into
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    NO_OTHER,
    NO_PATH,
    RUNNING,
    SIZE_F,
    STATUS,
    acquire_blank,
    closed_nodes,
    mark_reached,
    new_counters,
    release_with,
    seed_first_slice,
)


@jit
def astar_expand(
    free, wp, dx, dy, delta, cost, side_a, side_b, strict, hmode, tx, ty, ox, oy, w_to, w_from,
    forward, enter_cost, step_scale, bias, st, nodes, keys, gs, touched, n_touched, size, u,
    other, first_meeting,
):  # fmt: skip
    """Relax the moves out of ``u`` (a ``uint64``, already taken off the open list).

    The key of a node ``v`` is ``g(v) + w_to·h(v, target) − w_from·h(v, origin)`` (plus its
    bias); ``(w_to, w_from) = (1, 0)`` is A*'s ``f``. A backward search (``forward`` false)
    walks the moves in reverse, so the cost of entering a cell is that of ``u``.

    With ``other`` (the other direction's node records) non-empty, returns the cheapest meeting
    found through a node whose ``g`` improved, and with ``first_meeting``, the first neighbour
    the other direction has already expanded. Returns ``(size, generated, meet_cost, meet,
    first_hit)``; ``meet`` and ``first_hit`` are -1 when there is none.
    """
    has_enter = enter_cost.size > 0
    has_scale = step_scale.size > 0
    has_bias = bias.size > 0
    bidirectional = other.size > 0
    gu = st[u].g
    uy = np.int64(u // np.uint64(wp))
    ux = np.int64(u) - uy * wp
    generated = 0
    meet_cost = np.inf
    meet = -1
    for k in range(delta.size):
        v = u + delta[k]
        if not free[v]:
            continue
        if strict and side_a[k] != 0 and not (free[u + side_a[k]] and free[u + side_b[k]]):
            continue
        step = cost[k]
        if has_scale:
            step *= step_scale[v] if forward else step_scale[u]
        ng = gu + step
        if has_enter:
            ng += enter_cost[v] if forward else enter_cost[u]
        node = st[v]
        if first_meeting and other[v].pos == CLOSED:
            if ng < node.g:
                if node.g == np.inf:
                    mark_reached(touched, n_touched, v)
                node.g = ng
                node.parent = u
            return size, generated, node.g + other[v].g, -1, np.int64(v)
        if ng >= node.g or node.pos == CLOSED:
            continue
        if node.g == np.inf:
            mark_reached(touched, n_touched, v)
        node.g = ng
        node.parent = u
        vx, vy = ux + dx[k], uy + dy[k]
        key = ng + w_to * heuristic(hmode, vx, vy, tx, ty)
        if w_from != 0.0:
            key -= w_from * heuristic(hmode, vx, vy, ox, oy)
        if has_bias:
            key += bias[v]
        size = push_or_decrease(nodes, keys, gs, st, size, v, key, ng, not bidirectional)
        generated += 1
        if bidirectional and ng + other[v].g < meet_cost:
            meet_cost = ng + other[v].g
            meet = np.int64(v)
    return size, generated, meet_cost, meet, -1


# Kept in step with planners.search.jps.search._jps_kernel: the same driver loop (pop, budget, goal,
# the other side's closed set); numba would make a shared loop cost a call per expansion.
@jit
def _astar_kernel(
    free, wp, start, goal, hmode, dx, dy, delta, cost, side_a, side_b, strict,
    enter_cost, step_scale, bias, st, nodes, keys, gs, touched, n_touched, path, counters,
    budget, no_other,
):  # fmt: skip
    """Run up to ``budget`` expansions; returns ``(status, path cells, cost)``, the path traced
    into ``path`` once the goal is found (``0, inf`` before)."""
    tx, ty = goal % wp, goal // wp
    seed_first_slice(
        hmode, start, tx, ty, wp, bias, st, nodes, keys, gs, touched, n_touched, counters
    )
    size = counters[SIZE_F]
    expansions = counters[EXPANSIONS]
    generated = counters[GENERATED]
    status = counters[STATUS]
    target = np.uint64(goal)
    done = 0
    while status == RUNNING:
        if size == 0:
            status = NO_PATH
            break
        if done >= budget:
            break
        u, size = pop(nodes, keys, gs, st, size)
        expansions += 1
        done += 1
        if u == target:
            status = FOUND
            break
        size, gen, _, _, _ = astar_expand(
            free, wp, dx, dy, delta, cost, side_a, side_b, strict, hmode, tx, ty, 0, 0, 1.0,
            0.0, True, enter_cost, step_scale, bias, st, nodes, keys, gs, touched, n_touched,
            size, u, no_other, False,
        )  # fmt: skip
        generated += gen
    counters[SIZE_F] = size
    counters[EXPANSIONS] = expansions
    counters[GENERATED] = generated
    counters[STATUS] = status
    if status == FOUND:
        return status, trace_into(st, goal, path), st[goal].g
    return status, 0, np.inf


class AStarEngine:
    """A resumable A* (or, with ``use_heuristic=False``, Dijkstra) search of one query."""

    def __init__(self, problem: GridProblem, *, use_heuristic: bool = True) -> None:
        self.problem = problem
        m = problem.moves
        self._hmode = m.heuristic if use_heuristic else H_ZERO
        # The kernel's first slice puts the start on the open list.
        self.side = acquire_blank(problem.free.size)
        release_with(self, self.side)
        self.counters = new_counters(0)

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions; returns the status (running, found, no path)."""
        p, m, side = self.problem, self.problem.moves, self.side
        status, self._n_path, self._cost = _astar_kernel(
            p.free, p.padded_width, p.start, p.goal, self._hmode, m.dx, m.dy, m.delta, m.cost,
            m.side_a, m.side_b, m.strict, p.enter_cost, p.step_scale, p.priority_bias,
            side.state, side.nodes, side.keys, side.gs, side.touched, side.n_touched, side.path,
            self.counters, budget, NO_OTHER,
        )  # fmt: skip
        return status

    def route(self) -> tuple[np.ndarray, None, float]:
        """Padded indices of the cell path, ``None`` for the waypoints (the turning points of
        the path) and the cost; valid once the goal has been found (the kernel traced it)."""
        return self.side.path[: self._n_path].copy(), None, self._cost

    def expanded(self) -> np.ndarray:
        """Padded indices of the nodes taken off the open list."""
        return closed_nodes(self.side)
