"""Theta* and Lazy Theta*: any-angle A* whose parents need not be neighbours.

Theta* (Nash, Daniel, Koenig & Felner, "Theta*: Any-Angle Path Planning on Grids", JAIR 39,
2010) searches the movement model's grid graph like A*, but when it relaxes a neighbour ``v`` of
the expanded node ``u`` it also tries ``u``'s parent as ``v``'s parent: if the straight segment
``parent(u) → v`` is free, that path replaces ``parent(u) → u → v`` when it is no dearer. The path
is the chain of parents, a polyline between cell centres.

Lazy Theta* (Nash, Koenig & Tovey, "Lazy Theta*: Any-Angle Path Planning and Path Length
Analysis in 3D", AAAI 2010) takes ``parent(u)`` as ``v``'s parent without looking, and checks the
segment only when ``v`` is expanded; if it is blocked, ``v`` takes the best of its expanded
neighbours instead (always visible: the grid move). Far fewer line-of-sight checks, similar
paths.

Line of sight is exact under the movement model's corner rule
(:func:`planners.geometry.traversal.segment_is_free`): every segment of a path is as free as the
grid move is, so a path never squeezes diagonally between two blocked cells unless the model cuts
corners.

Cost: by default the Euclidean length. With a per-cell ``step_scale`` (Nav2's Theta* cost,
:func:`planners.costs.inflation.theta_star_costs`) a segment costs the integral of its cells'
factors along it — each cell charged for the length of the segment inside it — and the heuristic is
the Euclidean distance times the smallest factor, so it stays admissible.

Guarantees: neither is optimal for any-angle length (the parents are restricted to the search
tree). On the length cost Theta* returns a path no longer than the movement model's shortest
grid path (octile for the 8-connected models, Manhattan for ``"4"``): a grid move is always a
candidate, the parent changes only for a path no dearer, and a closed node's ``g`` is final.
Lazy Theta* has no such bound — a node's ``g`` is optimistic until its expansion, so it can be
expanded before a cheaper route to it is known — and on the seeded random maps of
``tests/planners/test_theta_star.py`` it exceeds the grid optimum once in 563 corner-cutting
queries, by 1.9 %; the test checks both statements against the independent Dijkstra.
"""

from __future__ import annotations

import math

import numpy as np

from planners.errors import PlannerConfigError
from planners.geometry.traversal import segment_is_free
from planners.grid.problem import GridProblem
from planners.kernels.heap import CLOSED, pop, push_or_decrease
from planners.kernels.jit import jit
from planners.kernels.paths import chain
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    NO_PATH,
    RUNNING,
    SIZE_F,
    STATUS,
    acquire_side,
    closed_nodes,
    mark_reached,
    new_counters,
    release_with,
)


@jit
def segment_cost(scale, wp, x0, y0, x1, y1):
    """The cost of the segment ``(x0, y0) → (x1, y1)`` (padded cell units): its length, or with
    ``scale`` (per padded cell) the sum over the cells it crosses of factor × length inside."""
    dx, dy = x1 - x0, y1 - y0
    length = math.sqrt(dx * dx + dy * dy)
    if scale.size == 0 or length == 0.0:
        return length
    # Walk the cell boundaries the segment crosses, in order of the parameter t in [0, 1].
    tx, step_x = np.inf, np.inf
    if dx != 0.0:
        nx = math.floor(x0) + 1.0 if dx > 0.0 else math.ceil(x0) - 1.0
        tx, step_x = (nx - x0) / dx, 1.0 / abs(dx)
    ty, step_y = np.inf, np.inf
    if dy != 0.0:
        ny = math.floor(y0) + 1.0 if dy > 0.0 else math.ceil(y0) - 1.0
        ty, step_y = (ny - y0) / dy, 1.0 / abs(dy)
    t, total = 0.0, 0.0
    while t < 1.0:
        t_next = min(tx, ty, 1.0)
        if t_next > t:
            mid = 0.5 * (t + t_next)
            cell = math.floor(y0 + mid * dy) * wp + math.floor(x0 + mid * dx)
            total += scale[np.uint64(cell)] * (t_next - t)
        t = t_next
        if tx <= t:
            tx += step_x
        if ty <= t:
            ty += step_y
    return total * length


@jit
def _centre(u, wp):
    y = u // np.uint64(wp)
    return float(np.int64(u) - np.int64(y) * wp) + 0.5, float(y) + 0.5


@jit
def _visible(blocked, wp, a, b, corner_cutting):
    ax, ay = _centre(a, wp)
    bx, by = _centre(b, wp)
    return segment_is_free(blocked, ax, ay, bx, by, corner_cutting)


@jit
def _cost(scale, wp, a, b):
    ax, ay = _centre(a, wp)
    bx, by = _centre(b, wp)
    return segment_cost(scale, wp, ax, ay, bx, by)


@jit
def _move_is_legal(free, u, k, delta, side_a, side_b, strict):
    v = u + delta[k]
    if not free[v]:
        return False
    return not (strict and side_a[k] != 0 and not (free[u + side_a[k]] and free[u + side_b[k]]))


# Kept in step with planners.search.astar._astar_kernel: the same driver loop (pop, budget, goal);
# numba would make a shared loop cost a call per expansion.
@jit
def _theta_kernel(
    free, blocked, wp, goal, delta, side_a, side_b, strict, corner_cutting, scale, bias,
    h_weight, lazy, st, nodes, keys, gs, touched, n_touched, counters, budget,
):  # fmt: skip
    size = counters[SIZE_F]
    expansions = counters[EXPANSIONS]
    generated = counters[GENERATED]
    status = counters[STATUS]
    target = np.uint64(goal)
    tx, ty = _centre(target, wp)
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
        parent = st[u].parent
        if lazy and parent >= 0 and not _visible(blocked, wp, np.uint64(parent), u, corner_cutting):
            # Lazy Theta*: the assumed parent is hidden; take the best expanded neighbour (the
            # moves are symmetric, so a legal move u -> v is a legal move v -> u).
            best, best_parent = np.inf, -1
            for k in range(delta.size):
                if not _move_is_legal(free, u, k, delta, side_a, side_b, strict):
                    continue
                v = u + delta[k]
                if st[v].pos == CLOSED:
                    g = st[v].g + _cost(scale, wp, v, u)
                    if g < best:
                        best, best_parent = g, np.int64(v)
            st[u].g = best
            st[u].parent = best_parent
            parent = best_parent
        if u == target:
            status = FOUND
            break
        gu = st[u].g
        for k in range(delta.size):
            if not _move_is_legal(free, u, k, delta, side_a, side_b, strict):
                continue
            v = u + delta[k]
            node = st[v]
            if node.pos == CLOSED:
                continue
            ng, new_parent = gu + _cost(scale, wp, u, v), np.int64(u)
            if parent >= 0:
                p = np.uint64(parent)
                if lazy or _visible(blocked, wp, p, v, corner_cutting):
                    through = st[p].g + _cost(scale, wp, p, v)
                    if through <= ng:
                        ng, new_parent = through, np.int64(parent)
            if ng >= node.g:
                continue
            if node.g == np.inf:
                mark_reached(touched, n_touched, v)
            node.g = ng
            node.parent = new_parent
            vx, vy = _centre(v, wp)
            key = ng + h_weight * math.sqrt((vx - tx) ** 2 + (vy - ty) ** 2)
            if bias.size:
                key += bias[v]
            size = push_or_decrease(nodes, keys, gs, st, size, v, key, ng, True)
            generated += 1
    counters[SIZE_F] = size
    counters[EXPANSIONS] = expansions
    counters[GENERATED] = generated
    counters[STATUS] = status
    return status


class ThetaStarEngine:
    """A resumable Theta* (``lazy=False``) or Lazy Theta* (``lazy=True``) search of one query.

    Parameters
    ----------
    problem : GridProblem
        The query; its ``step_scale``, if any, is the per-cell cost factor of a segment, and
        its ``priority_bias`` is added to the keys (a per-cell ``enter_cost`` is refused).
    lazy : bool
        Check a parent's line of sight when the node is expanded (Lazy Theta*).
    """

    def __init__(self, problem: GridProblem, *, lazy: bool) -> None:
        if problem.enter_cost.size:
            raise PlannerConfigError(
                "Theta* charges a segment for its length in each cell (step_scale), not a "
                "per-cell enter_cost"
            )
        self.problem = problem
        self._lazy = bool(lazy)
        wp = problem.padded_width
        # The padded map as the line-of-sight test reads it: its border is blocked, like the
        # space off a map.
        self._blocked = ~problem.free.reshape(problem.height + 2, wp)
        # The cheapest factor of a free cell: the heuristic's weight (the padding's zeros are
        # not cells a path crosses).
        scale = problem.step_scale
        self._h_weight = float(scale[problem.free].min()) if scale.size else 1.0
        s, t = problem.start, problem.goal
        h = math.hypot(s % wp - t % wp, s // wp - t // wp)
        bias = problem.priority_bias
        key = self._h_weight * h + (float(bias[s]) if bias.size else 0.0)
        self.side = acquire_side(problem.free.size, s, key)
        release_with(self, self.side)
        self.counters = new_counters(1)

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions; returns the status (running, found, no path)."""
        p, m, side = self.problem, self.problem.moves, self.side
        return _theta_kernel(
            p.free, self._blocked, p.padded_width, p.goal, m.delta, m.side_a, m.side_b,
            m.strict, p.movement == "8-corner-cutting", p.step_scale, p.priority_bias,
            self._h_weight,
            self._lazy, side.state, side.nodes, side.keys, side.gs, side.touched,
            side.n_touched, self.counters, budget,
        )  # fmt: skip

    def route(self) -> tuple[np.ndarray, None, float]:
        """Padded indices of the path's vertices (the chain of parents), ``None`` and the
        cost; valid once the goal has been found."""
        t = self.problem.goal
        return chain(self.side.state, t), None, float(self.side.state[t]["g"])

    def expanded(self) -> np.ndarray:
        """Padded indices of the nodes taken off the open list."""
        return closed_nodes(self.side)
