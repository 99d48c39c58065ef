"""The compiled core that LPA* and D* Lite share (Koenig & Likhachev 2002; D* Lite in its
optimised form, Fig. 4 of "D* Lite", AAAI 2002).

Both keep, per node, ``g`` and the one-step look-ahead ``rhs``: ``rhs`` of the root is 0 and
``rhs(s)`` of any other node is the least ``c + g`` over the node's *parents* — its
predecessors in a forward search (LPA*, rooted at the start), its successors in a backward
one (D* Lite, rooted at the goal, so that the start can move). A node is *consistent* when
``g = rhs``; the open list holds exactly the inconsistent nodes, keyed
``(min(g, rhs) + h(s, target) + k_m, min(g, rhs))`` and taken smallest first
(lexicographically). ``target`` is the end the search works towards (the goal for LPA*, the
robot's cell for D* Lite); ``k_m`` is D* Lite's key modifier (always 0 for LPA*).

The graph is A*'s (:mod:`planners.search.astar`): the padded ``free`` grid, the movement
model's moves and corner rule, a move's length times ``step_scale`` of the cell entered plus
``enter_cost`` of it. The moves are symmetric and so is the corner rule (a diagonal passes the
same two cells either way), so the edge between ``s`` and ``s + delta[k]`` is one edge, legal
or not in both directions; only the cell charged depends on the direction of travel.

Keys enter the open list rounded to the heap's tie quantum (:func:`tie_rounded`), so that two
nodes whose keys differ only in the noise of a floating-point sum tie exactly and are ordered
by ``k2``; rounding is monotone, so no two keys that really differ change order.
"""

from __future__ import annotations

import numpy as np

from planners.kernels.heap import UNSEEN, pop, push_or_decrease, remove, requeue, tie_rounded
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    NO_PATH,
    RUNNING,
    SIZE_F,
    STATUS,
    mark_reached,
)


@jit
def link(free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, s, k, charge_s):
    """The cost of the edge between ``s`` and ``s + delta[k]`` (``uint64``), charging the cell
    ``s`` (``charge_s``: the edge is travelled into ``s``) or the other one; ``inf`` if the edge
    is not a legal move (an end blocked, or a corner cut under the strict model)."""
    if not free[s]:
        return np.inf
    n = s + delta[k]
    if not free[n]:
        return np.inf
    if strict and side_a[k] != 0 and not (free[s + side_a[k]] and free[s + side_b[k]]):
        return np.inf
    entered = s if charge_s else n
    step = cost[k]
    if step_scale.size > 0:
        step *= step_scale[entered]
    if enter_cost.size > 0:
        step += enter_cost[entered]
    return step


@jit
def best_parent(free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, st, s):
    """``(min over parents n of c + g(n), that n)`` for node ``s``; ``(inf, -1)`` if none.
    Ties go to the first move of the table, so the traced path is the same on every run."""
    best = np.inf
    parent = np.int64(-1)
    for k in range(delta.size):
        c = link(free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, s, k, forward)
        if c == np.inf:
            continue
        n = s + delta[k]
        value = c + st[n].g
        if value < best:
            best = value
            parent = np.int64(n)
    return best, parent


@jit
def key_of(hmode, wp, tx, ty, km, st, rhs, s):
    """The key ``(k1, k2)`` of node ``s``, both rounded to the tie quantum."""
    m = min(st[s].g, rhs[s])
    si = np.int64(s)
    y = si // wp
    return tie_rounded(m + heuristic(hmode, si - y * wp, y, tx, ty) + km), tie_rounded(m)


@jit
def _less(a1, a2, b1, b2):
    return a1 < b1 or (a1 == b1 and a2 < b2)


@jit
def update_vertex(hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched, size, s):
    """Put ``s`` on the open list with its key if it is inconsistent, else take it off;
    returns ``(size, generated)``. The open list stores ``k1`` as the key and ``-k2`` as the
    tie value (see :mod:`planners.kernels.heap`)."""
    node = st[s]
    if node.g != rhs[s]:
        k1, k2 = key_of(hmode, wp, tx, ty, km, st, rhs, s)
        if node.pos >= 0:
            return requeue(nodes, keys, gs, st, size, s, k1, -k2), 1
        if node.pos == UNSEEN:  # the pool resets exactly the nodes listed as touched
            mark_reached(touched, n_touched, s)
        return push_or_decrease(nodes, keys, gs, st, size, s, k1, -k2, False), 1
    if node.pos >= 0:
        size = remove(nodes, keys, gs, st, size, s)
    return size, 0


@jit
def search(
    free, wp, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, hmode,
    root, target, km, st, rhs, nodes, keys, gs, touched, n_touched, stamp, expanded,
    n_expanded, repair, path, counters, budget,
):  # fmt: skip
    """Run up to ``budget`` expansions of ComputeShortestPath; returns ``(status, path cells,
    cost)``, the path traced into ``path`` (root-to-target order reversed for a forward
    search, so that it runs start first) once the search ends with one.

    It ends when the open list's first key is not below ``target``'s and ``target`` is
    consistent (the paper's optimised rule asks only ``rhs ≤ g``; asking ``g = rhs`` makes
    the reported ``g(target)`` final in every case, at the cost of at most one expansion).
    Each node expanded in this repair (``stamp`` not yet ``repair``) is listed in
    ``expanded``. A node taken first with a stale key (``k_m`` grew since it was queued) is
    requeued with its new key, which is no expansion.
    """
    r, t = np.uint64(root), np.uint64(target)
    tx, ty = np.int64(target) % wp, np.int64(target) // wp
    size = counters[SIZE_F]
    expansions = counters[EXPANSIONS]
    generated = counters[GENERATED]
    if n_touched[0] == 0:  # the first slice: the root alone is inconsistent (rhs 0, g inf)
        size, gen = update_vertex(
            hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched, size, r
        )
        generated += gen
    status = RUNNING
    done = 0
    while True:
        t1, t2 = key_of(hmode, wp, tx, ty, km, st, rhs, t)
        top1, top2 = (keys[0], -gs[0]) if size > 0 else (np.inf, np.inf)
        if not (_less(top1, top2, t1, t2) or rhs[t] != st[t].g):
            status = FOUND if st[t].g < np.inf else NO_PATH
            break
        if done >= budget:
            break
        u = np.uint64(nodes[0])
        n1, n2 = key_of(hmode, wp, tx, ty, km, st, rhs, u)
        if _less(top1, top2, n1, n2):
            size = requeue(nodes, keys, gs, st, size, u, n1, -n2)
            continue
        expansions += 1
        done += 1
        if stamp[u] != repair:
            stamp[u] = repair
            expanded[n_expanded[0]] = u
            n_expanded[0] += 1
        g_old = st[u].g
        if g_old > rhs[u]:  # over-consistent: g drops to rhs, which may lower the children's rhs
            gu = rhs[u]
            st[u].g = gu
            _, size = pop(nodes, keys, gs, st, size)
            for k in range(delta.size):
                n = u + delta[k]
                if n == r or not free[n]:
                    continue
                c = link(
                    free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, u, k,
                    not forward,
                )  # fmt: skip
                if c + gu < rhs[n]:
                    rhs[n] = c + gu
                    size, gen = update_vertex(
                        hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched,
                        size, n,
                    )  # fmt: skip
                    generated += gen
        else:  # under-consistent: g goes to inf; children whose rhs came through u look again
            st[u].g = np.inf
            size, gen = update_vertex(
                hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched, size, u
            )
            generated += gen
            for k in range(delta.size):
                n = u + delta[k]
                if n == r or not free[n]:
                    continue
                c = link(
                    free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, u, k,
                    not forward,
                )  # fmt: skip
                # The same operands in the same order as best_parent's: equal bit for bit.
                if c < np.inf and rhs[n] == c + g_old:
                    rhs[n], _ = best_parent(
                        free, delta, cost, side_a, side_b, strict, enter_cost, step_scale,
                        forward, st, n,
                    )  # fmt: skip
                    size, gen = update_vertex(
                        hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched,
                        size, n,
                    )  # fmt: skip
                    generated += gen
    counters[SIZE_F] = size
    counters[EXPANSIONS] = expansions
    counters[GENERATED] = generated
    counters[STATUS] = status
    if status != FOUND:
        return status, 0, np.inf
    n_path = _trace(
        free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, st, r, t,
        path,
    )  # fmt: skip
    return status, n_path, st[t].g


@jit
def _trace(free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, st, r, t,
           path):  # fmt: skip
    """Follow the best parent from ``t`` to the root ``r``, into ``path``; start first.
    Returns the number of cells, or -1 if the chain breaks (which would be a bug: every node
    on it is consistent when the search ends)."""
    limit = path.size // 2
    s = t
    path[0] = s
    n = 1
    while s != r:
        _, p = best_parent(
            free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, st, s
        )
        if p < 0 or n >= limit:
            return -1
        s = np.uint64(p)
        path[n] = p
        n += 1
    if forward:  # traced goal to start: reverse in place
        for i in range(n // 2):
            path[i], path[n - 1 - i] = path[n - 1 - i], path[i]
    return n


@jit
def repair_cells(
    free, wp, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward, hmode,
    root, target, km, st, rhs, nodes, keys, gs, touched, n_touched, cells, counters,
):  # fmt: skip
    """After the cells ``cells`` (padded indices) changed state in ``free``: recompute ``rhs``
    of every node an edge of which changed — the cell itself and its neighbours, which holds
    the diagonals a cell's corner rule guards too — and queue the inconsistent ones."""
    r = np.uint64(root)
    tx, ty = np.int64(target) % wp, np.int64(target) // wp
    size = counters[SIZE_F]
    generated = counters[GENERATED]
    for i in range(cells.size):
        c = np.uint64(cells[i])
        for k in range(-1, delta.size):
            s = c if k < 0 else c + delta[k]
            # A blocked neighbour that did not change has no legal edge and rhs inf already.
            if s == r or (k >= 0 and not free[s]):
                continue
            rhs[s], _ = best_parent(
                free, delta, cost, side_a, side_b, strict, enter_cost, step_scale, forward,
                st, s,
            )  # fmt: skip
            size, gen = update_vertex(
                hmode, wp, tx, ty, km, st, rhs, nodes, keys, gs, touched, n_touched, size, s
            )
            generated += gen
    counters[SIZE_F] = size
    counters[GENERATED] = generated
