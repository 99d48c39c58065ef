"""Jump Point Search (Harabor & Grastien 2011), with the pruning rules of each movement model.

JPS is A* over *jump points*: from an expanded node it scans along each of its successor
directions until it meets the target, a dead end, or a cell with a *forced neighbour* — a
neighbour that no symmetric path avoiding the current cell reaches as cheaply. Only those cells
enter the open list. Every jump is a straight or a diagonal segment, so its cost is the
segment's length and the cell path is the jump points joined by straight lines.

Canonical paths and rules (``(dx, dy)`` is the direction a node was reached in)
----------------------------------------------------------------------------------
``"8"`` (no corner cutting; diagonal-first canonical paths):
  * diagonal: successors ``(dx, 0)``, ``(0, dy)``, ``(dx, dy)``; no forced neighbours (the
    move itself needed both side cells free). A diagonal scan stops where a straight scan
    along ``(dx, 0)`` or ``(0, dy)`` finds a jump point.
  * straight ``(dx, 0)``: the cell ``(x, y±1)`` is forced when it is free and ``(x−dx, y±1)``
    is blocked; it adds ``(0, ±1)`` and ``(dx, ±1)``. Vertical moves are the transpose.
``"8-corner-cutting"`` (the original 2011 rules):
  * straight ``(dx, 0)``: ``(x+dx, y±1)`` is forced when ``(x, y±1)`` is blocked and it is free.
  * diagonal: ``(x−dx, y+dy)`` is forced when ``(x−dx, y)`` is blocked, and ``(x+dx, y−dy)``
    when ``(x, y−dy)`` is blocked.
``"4"`` (vertical-first canonical paths, the role diagonals play in the 8-connected models):
  * vertical ``(0, dy)``: successors ``(0, dy)``, ``(±1, 0)``; a vertical scan stops where a
    horizontal scan finds a jump point.
  * horizontal ``(dx, 0)``: ``(x, y±1)`` is forced when it is free and ``(x−dx, y±1)`` is
    blocked; it adds ``(0, ±1)``.

The start expands every direction of the model. Scans stop at the target, so the goal is
always a jump point. The heuristic and the tie-breaking are those of A*.

Intermediate pruning (Harabor & Grastien 2014; ``prune=True``, the default of ``jps`` and
``jps-plus``): a diagonal (``"4"``: vertical) cell whose straight branch finds a jump point is
not itself put on the open list; the scan goes on, and the branch's jump point is offered
directly, reached from the scan's origin by one bend (diagonal first, then straight — the
canonical path). Expanding that cell would have offered the same jump points at the same
``g``, so the search stays optimal; it pops fewer nodes and pushes fewer. The bends are
reported with the jump points as the path's turning points. Bidirectional JPS and the hybrid
(whose security matrix applies at the paper's jump points) search without it.

How a scan finds its jump point is the engine's ``scan`` (:mod:`planners.search.jps.scans`):
``"block"`` (the default) reads 64 cells per step from bit-packed lines — rows and columns for
the straight scans, diagonals (``"4"``: columns) for the stepping scans, whose per-map words
mark where a branch finds a jump point — and ``"cell"`` tests one cell per step. They find
the same jump points, so the two searches are identical (paths, costs, jump points, counts);
``"plus"`` is JPS+ (:mod:`planners.search.jps.plus`).

Of the per-cell hooks only ``priority_bias`` applies. Jumps assume uniform cell costs, so a
per-cell ``enter_cost`` is refused (supporting it would need jumps that stop wherever the cost
changes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.grid.movement import MODEL_4, MODEL_8, MODEL_8_CUT, SQRT2
from planners.grid.problem import GridProblem, reject_enter_cost
from planners.grid.tables import cached
from planners.kernels.heap import CLOSED, pop, push_or_decrease
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit
from planners.kernels.paths import fill_segments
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
from planners.search.jps.plus import jump_table
from planners.search.jps.scans import (
    DEAD_END,
    JUMP_HERE,
    branch_scan,
    branches,
    direction_code,
    event_lines,
    is_stepping,
    jit_inline,
    jit_llvm_inline,
    jump,
    offset,
    stepping_lines,
)

# The start's successor directions as a list of _directions: (1, 0), (0, 1), (-1, 0), (0, -1),
# then (1, 1), (-1, 1), (-1, -1), (1, -1); by their came codes, four bits each.
_ROOT_STRAIGHT, _ROOT_ALL = 0x1375, 0x20681375


@jit_inline
def _with(seq, n, dx, dy):
    """``(seq, n)`` with direction ``(dx, dy)`` appended (see :func:`_directions`)."""
    return seq | (direction_code(dx, dy) << (4 * n)), n + 1


@jit_inline
def _directions(free, wp, model, u, pdx, pdy):
    """The successor directions of ``u``, reached along ``(pdx, pdy)``: ``(seq, n)``, the ``n``
    directions' ``came`` codes (:func:`direction_code`) four bits each from the lowest, in the
    order their scans run (a list in one integer: no scratch array to pass)."""
    if pdx == 0 and pdy == 0:
        return (_ROOT_STRAIGHT, 4) if model == MODEL_4 else (_ROOT_ALL, 8)
    seq, n = 0, 0
    if pdx != 0 and pdy != 0:
        seq, n = _with(seq, n, pdx, 0)
        seq, n = _with(seq, n, 0, pdy)
        seq, n = _with(seq, n, pdx, pdy)
        if model == MODEL_8_CUT:
            if not free[u + offset(-pdx, 0, wp)] and free[u + offset(-pdx, pdy, wp)]:
                seq, n = _with(seq, n, -pdx, pdy)
            if not free[u + offset(0, -pdy, wp)] and free[u + offset(pdx, -pdy, wp)]:
                seq, n = _with(seq, n, pdx, -pdy)
        return seq, n
    if model == MODEL_4 and pdy != 0:
        seq, n = _with(seq, n, 0, pdy)
        seq, n = _with(seq, n, 1, 0)
        return _with(seq, n, -1, 0)
    seq, n = _with(seq, n, pdx, pdy)
    for s in (-1, 1):
        ox, oy = (0, s) if pdy == 0 else (s, 0)
        if model == MODEL_8_CUT:
            if not free[u + offset(ox, oy, wp)] and free[u + offset(ox + pdx, oy + pdy, wp)]:
                seq, n = _with(seq, n, pdx + ox, pdy + oy)
        elif free[u + offset(ox, oy, wp)] and not free[u + offset(ox - pdx, oy - pdy, wp)]:
            seq, n = _with(seq, n, ox, oy)
            if model == MODEL_8:
                seq, n = _with(seq, n, pdx + ox, pdy + oy)
    return seq, n


@jit_inline
def _relax(
    st, came, nodes, keys, gs, touched, n_touched, size, hmode, tx, ty, bias, exact_ties, u, j,
    jx, jy, ng, direction,
):  # fmt: skip
    """Offer jump point ``j = (jx, jy)``, reached from ``u`` with cost ``ng`` by a last step
    along ``direction`` (a ``came`` code); returns ``(size, whether it was pushed or lowered)``."""
    node = st[j]
    if ng >= node.g or node.pos == CLOSED:
        return size, False
    if node.g == np.inf:
        mark_reached(touched, n_touched, j)
    node.g = ng
    node.parent = u
    came[j] = direction
    key = ng + heuristic(hmode, jx, jy, tx, ty)
    if bias.size > 0:
        key += bias[j]
    return push_or_decrease(nodes, keys, gs, st, size, j, key, ng, exact_ties), True


@jit_inline
def _expand_pruned(
    free, events, table, wp, model, hmode, tx, ty, target, bias, st, came,
    nodes, keys, gs, touched, n_touched, size, u, ux, uy, ddx, ddy,
):  # fmt: skip
    """The jump points of a stepping scan from ``u`` with intermediate pruning: the scan goes
    on past the cells whose branches find jump points, and those jump points are offered
    directly (parent ``u``; the path from ``u`` bends once, see :func:`with_bends`).
    Returns ``(size, generated)``."""
    a_dx, a_dy, b_dx, b_dy = branches(ddx, ddy)
    step_cost = SQRT2 if ddx != 0 else 1.0
    c, cx, cy, g = u, ux, uy, st[u].g
    generated = 0
    while True:
        k, ka, kb, outcome = branch_scan(
            free, events, table, wp, model, c, cx, cy, ddx, ddy, target, tx, ty
        )
        if outcome == DEAD_END:
            return size, generated
        c += np.uint64(k) * offset(ddx, ddy, wp)
        cx += k * ddx
        cy += k * ddy
        g += k * step_cost
        if outcome == JUMP_HERE:
            size, pushed = _relax(
                st, came, nodes, keys, gs, touched, n_touched, size, hmode, tx, ty, bias, True,
                u, c, cx, cy, g, direction_code(ddx, ddy),
            )  # fmt: skip
            return size, generated + pushed
        for bk, bdx, bdy in ((ka, a_dx, a_dy), (kb, b_dx, b_dy)):
            if bk > 0:
                size, pushed = _relax(
                    st, came, nodes, keys, gs, touched, n_touched, size, hmode, tx, ty, bias,
                    True, u, c + np.uint64(bk) * offset(bdx, bdy, wp), cx + bk * bdx,
                    cy + bk * bdy, g + bk, direction_code(bdx, bdy),
                )  # fmt: skip
                generated += pushed


@jit_llvm_inline
def jps_expand(
    free, events, table, wp, model, hmode, tx, ty, target, bias, st, came,
    nodes, keys, gs, touched, n_touched, size, u, other, first_meeting, prune,
):  # fmt: skip
    """Jump from ``u`` along each successor direction and relax the jump points found.

    ``u`` and ``target`` (the cell the scans stop at: the goal, or the start for a backward
    search) are ``uint64`` indices. With ``prune`` (unidirectional searches only), stepping
    scans prune their intermediate jump points (:func:`_expand_pruned`). With ``other`` (the
    other direction's node records) non-empty, returns the cheapest meeting through a jump
    point whose ``g`` improved and, with ``first_meeting``, the first jump point the other
    direction has already put on its open list. Returns ``(size, generated, meet_cost, meet,
    first_hit)``.
    """
    bidirectional = other.size > 0
    gu = st[u].g
    uy = np.int64(u // np.uint64(wp))
    ux = np.int64(u) - uy * wp
    pdx, pdy = came[u] % 3 - 1, came[u] // 3 - 1
    generated = 0
    meet_cost = np.inf
    meet = -1
    seq, n_dirs = _directions(free, wp, model, u, pdx, pdy)
    for i in range(n_dirs):
        code = (seq >> (4 * i)) & 15
        ddx, ddy = code % 3 - 1, code // 3 - 1
        if prune and is_stepping(model, ddx, ddy):
            size, gen = _expand_pruned(
                free, events, table, wp, model, hmode, tx, ty, target, bias, st, came, nodes,
                keys, gs, touched, n_touched, size, u, ux, uy, ddx, ddy,
            )  # fmt: skip
            generated += gen
            continue
        k = jump(free, events, table, wp, model, u, ux, uy, ddx, ddy, target, tx, ty)
        if k == 0:
            continue
        j = u + offset(k * ddx, k * ddy, wp)
        ng = gu + (k * SQRT2 if ddx != 0 and ddy != 0 else float(k))
        direction = direction_code(ddx, ddy)
        if first_meeting and other[j].g < np.inf:
            node = st[j]
            if ng < node.g:
                if node.g == np.inf:
                    mark_reached(touched, n_touched, j)
                node.g = ng
                node.parent = u
                came[j] = direction
            return size, generated, node.g + other[j].g, -1, np.int64(j)
        size, pushed = _relax(
            st, came, nodes, keys, gs, touched, n_touched, size, hmode, tx, ty, bias,
            not bidirectional, u, j, ux + k * ddx, uy + k * ddy, ng, direction,
        )  # fmt: skip
        if not pushed:
            continue
        generated += 1
        if bidirectional and ng + other[j].g < meet_cost:
            meet_cost = ng + other[j].g
            meet = np.int64(j)
    return size, generated, meet_cost, meet, -1


# Kept in step with planners.search.astar._astar_kernel (see there).
@jit
def _jps_kernel(
    free, events, table, wp, start, goal, model, hmode, bias, st, came,
    nodes, keys, gs, touched, n_touched, path, counters, budget, no_other, prune,
):  # fmt: skip
    """Run up to ``budget`` expansions; returns ``(status, path cells, turning points, cost)``,
    the path traced into ``path`` once the goal is found (see :func:`_trace_route`)."""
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
        size, gen, _, _, _ = jps_expand(
            free, events, table, wp, model, hmode, tx, ty, target, bias, st, came, nodes, keys,
            gs, touched, n_touched, size, u, no_other, False, prune,
        )  # fmt: skip
        generated += gen
    counters[SIZE_F] = size
    counters[EXPANSIONS] = expansions
    counters[GENERATED] = generated
    counters[STATUS] = status
    if status == FOUND:
        n_cells, n_turns, cost = _trace_route(st, goal, wp, model, path)
        return status, n_cells, n_turns, cost
    return status, 0, 0, np.inf


@jit
def bend(a, b, wp, model):
    """The cell where the path from jump point ``a`` to its successor ``b`` turns, or -1 if
    it is one straight or diagonal segment. With intermediate pruning a jump is a stepping
    scan then one branch: diagonal first (vertical first with ``"4"``), as canonical paths are."""
    dx, dy = b % wp - a % wp, b // wp - a // wp
    if dx == 0 or dy == 0 or (model != MODEL_4 and abs(dx) == abs(dy)):
        return -1
    if model == MODEL_4:
        return a + dy * wp
    m = min(abs(dx), abs(dy))
    return a + m * np.sign(dx) + m * np.sign(dy) * wp


@jit
def _span(a, b, wp):
    """Steps of the straight or diagonal segment from ``a`` to ``b``."""
    return max(abs(b % wp - a % wp), abs(b // wp - a // wp))


@jit
def _route_sizes(st, goal, wp, model):
    """``(turning points, cells)`` of the path to ``goal`` (see :func:`_fill_route`)."""
    n_turns, n_cells = 1, 1
    node = goal
    while st[node].parent >= 0:
        parent = st[node].parent
        corner = bend(parent, node, wp, model)
        if corner >= 0:
            n_turns += 2
            n_cells += _span(parent, corner, wp) + _span(corner, node, wp)
        else:
            n_turns += 1
            n_cells += _span(parent, node, wp)
        node = parent
    return n_turns, n_cells


@jit
def _fill_route(st, goal, wp, model, turns, cells):
    """The path to ``goal``: its turning points (jump points and bends) from the root into
    ``turns``, every cell into ``cells``, both sized by :func:`_route_sizes`; returns its
    cost (read here: a record's field read from Python costs more than this call)."""
    i = turns.size - 1
    node = goal
    turns[i] = node
    while st[node].parent >= 0:
        parent = st[node].parent
        corner = bend(parent, node, wp, model)
        if corner >= 0:
            i -= 1
            turns[i] = corner
        i -= 1
        turns[i] = parent
        node = parent
    fill_segments(turns, wp, cells)
    return st[goal].g


@jit
def _trace_route(st, goal, wp, model, path):
    """Write the path to ``goal`` into ``path``: its cells, then its turning points; returns
    ``(cells, turning points, cost)``, or ``-1`` cells if they do not fit (a path that crosses
    itself — a penalty in ``f`` can make one — may have more cells than the map)."""
    n_turns, n_cells = _route_sizes(st, goal, wp, model)
    if n_cells + n_turns > path.size:
        return -1, n_turns, st[goal].g
    turns = path[n_cells : n_cells + n_turns]
    return n_cells, n_turns, _fill_route(st, goal, wp, model, turns, path[:n_cells])


@dataclass(frozen=True, eq=False)
class ScanTables:
    """What the scans of one search read besides ``free``, and so which kind of scan it runs
    (see :func:`planners.search.jps.scans.straight`): the block scans' event words ``(row_ev,
    col_ev, step_ev)``, or the JPS+ ``table``; neither for the cell scans."""

    events: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    table: np.ndarray | None = None


def scan_tables(problem: GridProblem, scan: str) -> ScanTables:
    """The tables of ``scan`` (``"cell"``, ``"block"`` or ``"plus"``) for ``problem``'s map,
    made on first use and cached with the map (see :mod:`planners.grid.tables`)."""
    free, wp, model = problem.free, problem.padded_width, problem.moves.code

    def make() -> ScanTables:
        if scan == "block":
            return ScanTables(
                events=(*event_lines(free, wp, model), stepping_lines(free, wp, model))
            )
        if scan == "plus":
            return ScanTables(table=jump_table(free, wp, model))
        return ScanTables()

    # One look-up per search, not one per table: it is part of every query's set-up.
    return cached(free, f"scan-{scan}-{wp}-{model}", make)  # type: ignore[return-value]


class JPSEngine:
    """A resumable Jump Point Search of one query.

    ``scan`` picks how jumps are found (:mod:`planners.search.jps.scans`): ``"block"`` (the
    default) and ``"cell"`` find the same jump points, so the searches are identical;
    ``"plus"`` is JPS+ (:mod:`planners.search.jps.plus`). ``prune`` turns on intermediate pruning
    (see the module notes); the hybrid turns it off.
    """

    def __init__(self, problem: GridProblem, *, scan: str = "block", prune: bool = True) -> None:
        reject_enter_cost(problem)
        self.problem = problem
        self.tables = scan_tables(problem, scan)
        self.prune = prune
        # The kernel's first slice puts the start on the open list.
        self.side = acquire_blank(problem.free.size)
        release_with(self, self.side)
        self.counters = new_counters(0)

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions (jump points taken off the open list)."""
        p, side, tab = self.problem, self.side, self.tables
        status, self._n_cells, self._n_turns, self._cost = _jps_kernel(
            p.free, tab.events, tab.table, p.padded_width, p.start, p.goal, p.moves.code,
            p.moves.heuristic, p.priority_bias, side.state,
            side.came, side.nodes, side.keys, side.gs, side.touched, side.n_touched, side.path,
            self.counters, budget, NO_OTHER, self.prune,
        )  # fmt: skip
        return status

    def route(self) -> tuple[np.ndarray, np.ndarray, float]:
        """The cell path, its turning points (the jump points on it and, with pruning, the
        bends between them) and the cost; valid once the goal is found. The kernel traced
        them in its last slice: on a short search further compiled calls would cost more
        than the walks themselves."""
        path, n_cells = self.side.path, self._n_cells
        if n_cells < 0:  # too long for the buffer: sized here
            p = self.problem
            n_turns, n_cells = _route_sizes(self.side.state, p.goal, p.padded_width, p.moves.code)
            turns, cells = np.empty(n_turns, dtype=np.int64), np.empty(n_cells, dtype=np.int64)
            _fill_route(self.side.state, p.goal, p.padded_width, p.moves.code, turns, cells)
            return cells, turns, self._cost
        cells, turns = path[:n_cells], path[n_cells : n_cells + self._n_turns]
        return cells.copy(), turns.copy(), self._cost

    def expanded(self) -> np.ndarray:
        """Padded indices of the jump points taken off the open list."""
        return closed_nodes(self.side)
