"""An indexed binary min-heap over flat arrays, for the compiled kernels.

The heap holds node ids in ``nodes[0:size]`` with their keys in ``keys`` and their ``g`` in
``gs`` (kept beside the key so that comparisons need no look-up). ``st[node].pos`` (the node
record of :mod:`planners.kernels.state`) is the node's slot, or :data:`UNSEEN` (never pushed) or
:data:`CLOSED` (popped).

Order (the tie-breaking rule of every planner): smaller key first; on equal keys the larger
``g`` (the node nearer the goal along its path); on equal ``g`` the smaller node index. This is
a total order on distinct nodes, so the expansion order depends only on the keys, never on
the heap's internal layout: runs are identical in every process.

With ``exact_ties`` (the unidirectional searches), keys and ``g`` enter the heap rounded to
a multiple of :data:`TIE_QUANTUM` (2⁻²⁴ cell), so that ties are ties. A length is a sum of 1s
and √2s, and the same length summed in another order differs in its last bits: without the
rounding, two nodes on equally short paths compare by that noise, not by ``g``, and on open
maps — where most nodes tie on ``f`` — A* explored much of the plateau of equal ``f``
instead of following the deepest node. Rounding cannot reorder nodes whose keys really
differ: distinct path costs ``a + b√2`` differ by more than about ``1 / (3 b)``, far above the
quantum for any map that fits in memory. The bidirectional searches keep their keys as they
are: with exact ties each direction dives along its own optimal path and the two meet later
(bidirectional A* then expanded up to three times as many nodes on the paper's maps).

Indices are unsigned (``np.uint64``) throughout the kernels: numba then skips its
negative-index wrap-around code on every array access, which made the searches 15–25 % faster.
"""

from __future__ import annotations

import numpy as np

from planners.kernels.jit import jit

UNSEEN = -1
CLOSED = -2

TIE_QUANTUM = 2.0**-24
_PER_QUANTUM = 2.0**24

ONE = np.uint64(1)
ZERO = np.uint64(0)


@jit
def _before(ka, ga, na, kb, gb, nb):
    # Bitwise, not short-circuit: no branches to mispredict on random keys.
    return (ka < kb) | ((ka == kb) & ((ga > gb) | ((ga == gb) & (na < nb))))


@jit
def _sift_up(nodes, keys, gs, st, i):
    node, key, g = nodes[i], keys[i], gs[i]
    while i > ZERO:
        parent = (i - ONE) >> ONE
        if not _before(key, g, node, keys[parent], gs[parent], nodes[parent]):
            break
        moved = nodes[parent]
        nodes[i], keys[i], gs[i] = moved, keys[parent], gs[parent]
        st[np.uint64(moved)].pos = i
        i = parent
    nodes[i], keys[i], gs[i] = node, key, g
    st[np.uint64(node)].pos = i


@jit
def _sift_down(nodes, keys, gs, st, i, size):
    node, key, g = nodes[i], keys[i], gs[i]
    while True:
        child = (i << ONE) + ONE
        if child >= size:
            break
        right = child + ONE
        if right < size:
            child += np.uint64(
                _before(keys[right], gs[right], nodes[right], keys[child], gs[child], nodes[child])
            )
        if not _before(keys[child], gs[child], nodes[child], key, g, node):
            break
        moved = nodes[child]
        nodes[i], keys[i], gs[i] = moved, keys[child], gs[child]
        st[np.uint64(moved)].pos = i
        i = child
    nodes[i], keys[i], gs[i] = node, key, g
    st[np.uint64(node)].pos = i


@jit
def tie_rounded(value):
    """``value`` rounded to the nearest multiple of :data:`TIE_QUANTUM`."""
    return np.floor(value * _PER_QUANTUM + 0.5) * TIE_QUANTUM


@jit
def push_or_decrease(nodes, keys, gs, st, size, node, key, g, exact_ties):
    """Insert ``node`` (a ``uint64``) or lower its key to ``key``; returns the new size.

    With ``exact_ties``, ``key`` and ``g`` are stored rounded (:func:`tie_rounded`), for the
    order only; the node's own ``g`` stays exact.
    """
    if exact_ties:
        key, g = tie_rounded(key), tie_rounded(g)
    slot = st[node].pos
    if slot < 0:
        i = np.uint64(size)
        size += 1
    else:
        i = np.uint64(slot)
    nodes[i], keys[i], gs[i] = node, key, g
    _sift_up(nodes, keys, gs, st, i)
    return size


@jit
def pop(nodes, keys, gs, st, size):
    """Remove the first node (marking it :data:`CLOSED`); returns ``(node, new size)``."""
    top = np.uint64(nodes[0])
    size -= 1
    if size > 0:
        last = np.uint64(size)
        nodes[0], keys[0], gs[0] = nodes[last], keys[last], gs[last]
        _sift_down(nodes, keys, gs, st, ZERO, last)
    st[top].pos = CLOSED
    return top, size


# An incremental search (LPA*, D* Lite) needs two operations more: give an open node any new key
# (raised or lowered) and take out a node that is not first. Its keys are pairs (k1, k2) compared
# lexicographically, smaller first: it stores k1 as the key and -k2 as the gs entry, which the
# tie rule (larger gs first) turns into "smaller k2 first" without folding the pair into one
# float.


@jit
def _restore(nodes, keys, gs, st, size, i):
    """Move the node in slot ``i`` up or down until the heap is ordered again."""
    node = np.uint64(nodes[i])
    _sift_up(nodes, keys, gs, st, i)
    # Where it moved up, its new children are already after it: the sift down stops at once.
    _sift_down(nodes, keys, gs, st, np.uint64(st[node].pos), np.uint64(size))


@jit
def requeue(nodes, keys, gs, st, size, node, key, g):
    """Give ``node`` (a ``uint64`` on the open list) the key ``key`` and tie value ``g``,
    larger or smaller than before; returns the size (unchanged)."""
    i = np.uint64(st[node].pos)
    keys[i], gs[i] = key, g
    _restore(nodes, keys, gs, st, size, i)
    return size


@jit
def remove(nodes, keys, gs, st, size, node):
    """Take ``node`` (a ``uint64`` on the open list) off it, marking it ``CLOSED`` as
    ``pop`` does; returns the new size."""
    i = np.uint64(st[node].pos)
    size -= 1
    last = np.uint64(size)
    if i != last:
        nodes[i], keys[i], gs[i] = nodes[last], keys[last], gs[last]
        st[np.uint64(nodes[i])].pos = i
        _restore(nodes, keys, gs, st, size, i)
    st[node].pos = CLOSED
    return size
