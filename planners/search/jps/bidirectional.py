"""Bidirectional Jump Point Search: the search half of the paper's improved algorithm (§II.B).

OpenList1 holds the forward search's jump points (from the start, scans stopping at the goal)
and OpenList2 the reverse search's (from the goal, scans stopping at the start); the two
alternate one expanded jump point at a time, as in the paper. Every movement model is
symmetric, so the reverse search is JPS from the goal with the same rules (see
:mod:`planners.search.jps.search`).

Stopping rules
--------------
``stop="optimal"``: μ is the cheapest start-goal path through a jump point both searches have
put on their open lists (each search's root is on its own list from the outset, so reaching
the other's root counts). Stop when ``μ ≤ max(min F1, min F2)`` with the front-to-end keys
``F = G + H`` (Pohl's rule, as in :mod:`planners.search.bidirectional`): each search alone is A*
over its jump points, so while an optimal path is not complete in it, one of that path's jump
points is open with its optimal ``G`` and ``F ≤ C*``. A search that runs out of open nodes
also ends the search.

``stop="first-meeting"``: the paper's literal rule — stop when a search puts on its open list
a jump point that is already on (or has been taken off) the other's, and join the halves
there. It is not optimal.
"""

from __future__ import annotations

import numpy as np

from planners.grid.problem import GridProblem, reject_enter_cost
from planners.kernels.heap import pop
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit
from planners.kernels.paths import fill_segments, segment_cells, trace_meeting
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    MEET,
    NO_PATH,
    RUNNING,
    SIZE_B,
    SIZE_F,
    STATUS,
    TURN,
    acquire_blank,
    closed_nodes,
    new_counters,
    release_with,
    seed,
)
from planners.search.bidirectional import proven
from planners.search.jps.search import jps_expand, scan_tables


# Kept in step with planners.search.bidirectional._bidirectional_kernel (see there).
@jit
def _bidirectional_jps_kernel(
    free, events, table, wp, start, goal, model, hmode, bias, first_meeting,
    st_f, came_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
    st_b, came_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
    counters, mu_box, jumps, cells, budget,
):  # fmt: skip
    """Run up to ``budget`` expansions; returns ``(status, jump points, cells)``, the path
    through the meeting node traced once found — its jump points into ``jumps``, its cells into
    ``cells`` (``0, 0`` before)."""
    sx, sy, tx, ty = start % wp, start // wp, goal % wp, goal // wp
    if nt_f[0] == 0:  # the first slice: each root goes on its open list
        h = heuristic(hmode, sx, sy, tx, ty)
        key_s = h + (bias[start] if bias.size > 0 else 0.0)
        key_t = h + (bias[goal] if bias.size > 0 else 0.0)
        seed(st_f, nodes_f, keys_f, gs_f, touched_f, nt_f, np.uint64(start), key_s)
        seed(st_b, nodes_b, keys_b, gs_b, touched_b, nt_b, np.uint64(goal), key_t)
        counters[SIZE_F], counters[SIZE_B] = 1, 1
    size_f, size_b = counters[SIZE_F], counters[SIZE_B]
    expansions, generated = counters[EXPANSIONS], counters[GENERATED]
    status, meet, turn = counters[STATUS], counters[MEET], counters[TURN]
    mu = mu_box[0]
    start_u, goal_u = np.uint64(start), np.uint64(goal)
    done = 0
    while status == RUNNING:
        if size_f == 0 or size_b == 0:
            status = FOUND if meet >= 0 else NO_PATH
            break
        if meet >= 0 and not first_meeting and proven(mu, max(keys_f[0], keys_b[0])):
            status = FOUND
            break
        if done >= budget:
            break
        done += 1
        expansions += 1
        # One expansion site for both directions (the expansion is inlined into it).
        if turn == 0:
            st, came, nodes, keys, gs = st_f, came_f, nodes_f, keys_f, gs_f
            touched, nt, other, size = touched_f, nt_f, st_b, size_f
            ex, ey, end = tx, ty, goal_u
        else:
            st, came, nodes, keys, gs = st_b, came_b, nodes_b, keys_b, gs_b
            touched, nt, other, size = touched_b, nt_b, st_f, size_b
            ex, ey, end = sx, sy, start_u
        u, size = pop(nodes, keys, gs, st, size)
        size, gen, cand, node, hit = jps_expand(
            free, events, table, wp, model, hmode, ex, ey, end, bias,
            st, came, nodes, keys, gs, touched, nt, size, u, other, first_meeting, False,
        )  # fmt: skip
        if turn == 0:
            size_f = size
        else:
            size_b = size
        turn = 1 - turn
        generated += gen
        if hit >= 0:
            mu, meet, status = cand, hit, FOUND
            break
        if cand < mu:
            mu, meet = cand, node
    counters[SIZE_F], counters[SIZE_B] = size_f, size_b
    counters[EXPANSIONS], counters[GENERATED] = expansions, generated
    counters[STATUS], counters[MEET], counters[TURN] = status, meet, turn
    mu_box[0] = mu
    if status == FOUND:  # the jump points always fit: two trees' chains of distinct nodes
        n_jumps = trace_meeting(st_f, st_b, meet, jumps)
        if segment_cells(jumps[:n_jumps], wp) > cells.size:  # a path crossing itself
            return status, n_jumps, -1
        return status, n_jumps, fill_segments(jumps[:n_jumps], wp, cells)
    return status, 0, 0


class BidirectionalJPSEngine:
    """A resumable bidirectional Jump Point Search of one query (see the module notes)."""

    def __init__(self, problem: GridProblem, *, stop: str, scan: str = "block") -> None:
        reject_enter_cost(problem)
        self.problem = problem
        self.tables = scan_tables(problem, scan)
        self._first_meeting = stop == "first-meeting"
        # The kernel's first slice puts the start and the goal on their open lists.
        self.forward = acquire_blank(problem.free.size)
        self.backward = acquire_blank(problem.free.size)
        release_with(self, self.forward, self.backward)
        self.counters = new_counters(0, 0)
        self.mu = np.array([np.inf])
        if problem.start == problem.goal:  # found before any expansion
            self.counters[STATUS], self.counters[MEET] = FOUND, problem.start
            self.mu[0] = 0.0
            self.forward.path[0] = self.backward.path[0] = problem.start
            self._n_jumps = self._n_cells = 1

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions (both directions); returns the status."""
        p, f, b, tab = self.problem, self.forward, self.backward, self.tables
        status, self._n_jumps, self._n_cells = _bidirectional_jps_kernel(
            p.free, tab.events, tab.table, p.padded_width, p.start, p.goal, p.moves.code,
            p.moves.heuristic, p.priority_bias, self._first_meeting,
            f.state, f.came, f.nodes, f.keys, f.gs, f.touched, f.n_touched,
            b.state, b.came, b.nodes, b.keys, b.gs, b.touched, b.n_touched,
            self.counters, self.mu, f.path, b.path, budget,
        )  # fmt: skip
        return status

    def route(self) -> tuple[np.ndarray, np.ndarray, float]:
        """The cell path, the jump points on it (both halves) and the cost (the kernel traced
        them once found: the jump points in the forward side's buffer, the cells in the
        backward side's, each of which holds two map-sized lists)."""
        jumps = self.forward.path[: self._n_jumps].copy()
        if self._n_cells < 0:  # too long for the buffer: sized here
            cells = np.empty(segment_cells(jumps, self.problem.padded_width), dtype=np.int64)
            fill_segments(jumps, self.problem.padded_width, cells)
            return cells, jumps, float(self.mu[0])
        return self.backward.path[: self._n_cells].copy(), jumps, float(self.mu[0])

    def expanded(self) -> np.ndarray:
        """Padded indices of the jump points either direction took off its open list."""
        return closed_nodes(self.forward, self.backward)
