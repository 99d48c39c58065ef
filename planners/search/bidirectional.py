"""Bidirectional A* (the paper's eq. 2): a forward search from the start and a backward search
from the goal, alternating one expansion each.

Stopping rules
--------------
``stop="optimal"`` keeps μ, the cheapest start-goal path seen so far through a node both
searches have reached (checked whenever either search improves a node's ``g``), and stops
when the open lists' keys prove that no path is cheaper than μ:

* ``potential="front-to-end"`` — the keys of eq. 2, ``F1 = G1 + H1`` (``H1`` to the goal) and
  ``F2 = G2 + H2`` (``H2`` to the start). Stop when ``μ ≤ max(min F1, min F2)`` (Pohl 1971).
  Why this is right: μ is always the cost of a real path, so ``μ ≥ C*``. Take an optimal
  path. If the forward search has not closed all of it, its first node that is not closed is
  open with its optimal ``G1`` (its predecessor is closed, and with a consistent ``H`` closed
  nodes have optimal ``G``), so ``min F1 ≤ G1 + H1 ≤ C*``; if it has closed all of it, it
  reached the goal, whose ``G2`` is 0, with ``G1 = C*``, so ``μ ≤ C*`` already. The same
  holds backwards. So once ``μ ≤ max(min F1, min F2)``, ``μ = C*``.
* ``potential="balanced"`` — both searches use the consistent average potential
  ``p = (H1 − H2) / 2`` (Ikeda et al. 1994): keys ``G1 + p`` and ``G2 − p``, which order both
  searches by the same reduced edge costs ``c(u, v) − p(u) + p(v) ≥ 0``. Then it is a
  bidirectional Dijkstra search on reduced costs, whose rule is ``μ ≤ min key1 + min key2``.

Either search running out of open nodes also ends the search (μ is then final). A tolerance
of 1e-10 (relative) on the test lets ties between equal-cost paths stop the search at once.

``stop="first-meeting"`` is the paper's literal rule: stop as soon as one search reaches a node
the other has already expanded ("checked") and join the two halves there. It is not optimal.
"""

from __future__ import annotations

import numpy as np

from planners.grid.problem import GridProblem
from planners.kernels.heap import pop
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit
from planners.kernels.paths import trace_meeting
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
from planners.search.astar import astar_expand

# Relative slack on the stopping test, far below the gap between distinct grid path costs.
STOP_TOLERANCE = 1e-10


@jit
def proven(mu, lower_bound):
    """Whether the best meeting cost ``mu`` is proven optimal by ``lower_bound``."""
    return mu <= lower_bound + STOP_TOLERANCE * (1.0 + abs(lower_bound))


# Kept in step with planners.search.jps.bidirectional._bidirectional_jps_kernel: the same
# alternation and meeting logic; numba would make a shared loop cost a call per expansion.
@jit
def _bidirectional_kernel(
    free, wp, start, goal, hmode, dx, dy, delta, cost, side_a, side_b, strict, enter_cost,
    step_scale, bias, balanced, first_meeting,
    st_f, nodes_f, keys_f, gs_f, touched_f, nt_f,
    st_b, nodes_b, keys_b, gs_b, touched_b, nt_b,
    counters, mu_box, path, budget,
):  # fmt: skip
    """Run up to ``budget`` expansions; returns ``(status, path cells)``, the path through the
    meeting node traced into ``path`` once found (0 before)."""
    sx, sy, tx, ty = start % wp, start // wp, goal % wp, goal // wp
    w_to, w_from = (0.5, 0.5) if balanced else (1.0, 0.0)
    if nt_f[0] == 0:  # the first slice: each root goes on its open list
        h = heuristic(hmode, sx, sy, tx, ty)
        root_h = 0.5 * h if balanced else h
        key_s = root_h + (bias[start] if bias.size > 0 else 0.0)
        key_t = root_h + (bias[goal] if bias.size > 0 else 0.0)
        seed(st_f, nodes_f, keys_f, gs_f, touched_f, nt_f, np.uint64(start), key_s)
        seed(st_b, nodes_b, keys_b, gs_b, touched_b, nt_b, np.uint64(goal), key_t)
        counters[SIZE_F], counters[SIZE_B] = 1, 1
    size_f, size_b = counters[SIZE_F], counters[SIZE_B]
    expansions, generated = counters[EXPANSIONS], counters[GENERATED]
    status, meet, turn = counters[STATUS], counters[MEET], counters[TURN]
    mu = mu_box[0]
    done = 0
    while status == RUNNING:
        if size_f == 0 or size_b == 0:
            status = FOUND if meet >= 0 else NO_PATH
            break
        if meet >= 0 and not first_meeting:
            if balanced:
                bound = keys_f[0] + keys_b[0]
            else:
                bound = max(keys_f[0], keys_b[0])
            if proven(mu, bound):
                status = FOUND
                break
        if done >= budget:
            break
        done += 1
        expansions += 1
        if turn == 0:
            u, size_f = pop(nodes_f, keys_f, gs_f, st_f, size_f)
            size_f, gen, cand, node, hit = astar_expand(
                free, wp, dx, dy, delta, cost, side_a, side_b, strict, hmode, tx, ty, sx, sy,
                w_to, w_from, True, enter_cost, step_scale, bias, st_f, nodes_f, keys_f, gs_f,
                touched_f, nt_f, size_f, u, st_b, first_meeting,
            )  # fmt: skip
        else:
            u, size_b = pop(nodes_b, keys_b, gs_b, st_b, size_b)
            size_b, gen, cand, node, hit = astar_expand(
                free, wp, dx, dy, delta, cost, side_a, side_b, strict, hmode, sx, sy, tx, ty,
                w_to, w_from, False, enter_cost, step_scale, bias, st_b, nodes_b, keys_b, gs_b,
                touched_b, nt_b, size_b, u, st_f, first_meeting,
            )  # fmt: skip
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
    if status == FOUND:
        return status, trace_meeting(st_f, st_b, meet, path)
    return status, 0


class BidirectionalAStarEngine:
    """A resumable bidirectional A* search of one query (see the module notes)."""

    def __init__(self, problem: GridProblem, *, stop: str, potential: str) -> None:
        self.problem = problem
        self._balanced = potential == "balanced"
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
            self.forward.path[0], self._n_path = problem.start, 1

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions (both directions); returns the status."""
        p, m, f, b = self.problem, self.problem.moves, self.forward, self.backward
        status, self._n_path = _bidirectional_kernel(
            p.free, p.padded_width, p.start, p.goal, m.heuristic, m.dx, m.dy, m.delta, m.cost,
            m.side_a, m.side_b, m.strict, p.enter_cost, p.step_scale, p.priority_bias,
            self._balanced, self._first_meeting, f.state, f.nodes, f.keys, f.gs, f.touched,
            f.n_touched, b.state, b.nodes, b.keys, b.gs, b.touched, b.n_touched, self.counters,
            self.mu, f.path, budget,
        )  # fmt: skip
        return status

    def route(self) -> tuple[np.ndarray, None, float]:
        """The cell path through the meeting node, no explicit waypoints, and its cost (the
        kernel traced the path once found)."""
        return self.forward.path[: self._n_path].copy(), None, float(self.mu[0])

    def expanded(self) -> np.ndarray:
        """Padded indices of the nodes either direction took off its open list."""
        return closed_nodes(self.forward, self.backward)
