"""The two operations an incremental search needs beyond :mod:`planners.kernels.heap`: give an
open node any new key (``requeue``, raised or lowered) and take out a node that is not first
(``remove``).

They work on the same arrays, order and node records as the heap's own ``push_or_decrease``
and ``pop`` (smaller key first; on equal keys the larger ``gs`` entry; then the smaller node
index), so an incremental search uses one open list with all four. D* Lite's and LPA*'s keys are
pairs ``(k1, k2)`` compared lexicographically, smaller first: a search stores ``k1`` as the
heap's key and ``-k2`` as its ``gs`` entry, which the heap's tie rule (larger ``gs`` first)
turns into "smaller ``k2`` first" without folding the pair into one float.
"""

from __future__ import annotations

import numpy as np

from planners.kernels.heap import CLOSED, _sift_down, _sift_up
from planners.kernels.jit import jit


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
