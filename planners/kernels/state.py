"""Search state as flat arrays, so that a compiled kernel can stop after a budget and resume.

A kernel never keeps anything between calls: every counter lives in ``counters`` and every
per-node value in a :class:`Side`, so running it in slices gives exactly the same search as
one run.

A node's ``g``, parent and open-list slot sit together in one 16-byte record (:data:`NODE`),
so relaxing a node touches one cache line instead of three; on 512 × 512 maps, where these
arrays outgrow the caches, that made the searches markedly faster.

The per-node arrays of a map-sized search cost more to allocate (the pages are touched on
first write) than a short search costs to run, so finished sides go back to a small pool and
are reused: each side lists the nodes it touched, and only those are reset.
"""

from __future__ import annotations

import atexit
import threading
import weakref
from dataclasses import dataclass

import numpy as np

from planners.kernels.heap import CLOSED, UNSEEN
from planners.kernels.heuristic import heuristic
from planners.kernels.jit import jit

# Kernel outcomes (``counters[STATUS]``).
RUNNING, FOUND, NO_PATH = 0, 1, 2

# Slots of the int64 ``counters`` array.
SIZE_F, SIZE_B, EXPANSIONS, GENERATED, STATUS, MEET, TURN = range(7)
N_COUNTERS = 7

# An expansion budget no search reaches: the number of cells is far below it.
UNLIMITED = 2**62

# Per node: cost from the root, parent (-1: none) and open-list slot (or UNSEEN / CLOSED).
NODE = np.dtype([("g", np.float64), ("parent", np.int32), ("pos", np.int32)], align=True)

# The "other direction" of a unidirectional search: none (kernels test ``size > 0``).
NO_OTHER = np.zeros(0, dtype=NODE)

NO_DIRECTION = 4  # the ``came`` code of (0, 0)

# Idle sides kept per grid size, and grid sizes kept, before the oldest is dropped.
_POOL_PER_SIZE = 2
_POOL_SIZES = 4


@dataclass(frozen=True, eq=False)
class Side:
    """One search direction: node records and the open list over every padded cell.

    ``state`` holds a :data:`NODE` record per cell. ``came[v]`` is the direction ``v`` was
    reached in, ``(dx + 1) + 3 (dy + 1)`` (4: none; used by JPS). ``touched[:n_touched[0]]``
    lists every node whose ``g`` is finite. ``path`` is where a kernel that traces the found
    path in its last slice writes it (its cells, then its turning points: room for two
    map-sized lists), so that the path costs no further compiled call; never reset.
    """

    state: np.ndarray
    came: np.ndarray
    nodes: np.ndarray
    keys: np.ndarray
    gs: np.ndarray
    touched: np.ndarray
    n_touched: np.ndarray
    path: np.ndarray

    @property
    def g(self) -> np.ndarray:
        """``g`` of every node (a view)."""
        return self.state["g"]

    @property
    def parent(self) -> np.ndarray:
        """The parent of every node (a view)."""
        return self.state["parent"]

    @property
    def reached(self) -> np.ndarray:
        """The nodes this side has reached (``g`` finite), in the order first reached."""
        return self.touched[: self.n_touched[0]]


_pool: dict[int, list[Side]] = {}
# Reentrant: a collection inside the critical section may free an engine, whose callback
# returns its sides here on the same thread.
_pool_lock = threading.RLock()


@jit
def _reset(st, came, touched, n_touched):
    for i in range(n_touched[0]):
        v = np.uint64(touched[i])
        st[v].g = np.inf
        st[v].parent = -1
        st[v].pos = UNSEEN
        came[v] = NO_DIRECTION
    n_touched[0] = 0


def acquire_blank(n_cells: int) -> Side:
    """A direction with nothing reached yet (its kernel puts the root in: see :func:`seed`)."""
    with _pool_lock:
        idle = _pool.get(n_cells)
        side = idle.pop() if idle else None
    if side is None:
        state = np.empty(n_cells, dtype=NODE)
        state["g"], state["parent"], state["pos"] = np.inf, -1, UNSEEN
        side = Side(
            state=state,
            came=np.full(n_cells, NO_DIRECTION, dtype=np.int8),
            nodes=np.empty(n_cells, dtype=np.int32),
            keys=np.empty(n_cells),
            gs=np.empty(n_cells),
            touched=np.empty(n_cells, dtype=np.int32),
            n_touched=np.zeros(1, dtype=np.int64),
            path=np.empty(2 * n_cells, dtype=np.int64),
        )
    return side


def acquire_side(n_cells: int, root: int, root_key: float) -> Side:
    """A direction whose open list holds only ``root`` (``g = 0``, key ``root_key``)."""
    side = acquire_blank(n_cells)
    side.state[root] = (0.0, -1, 0)
    side.nodes[0], side.keys[0], side.gs[0] = root, root_key, 0.0
    side.touched[0] = root
    side.n_touched[0] = 1
    return side


@jit
def seed(st, nodes, keys, gs, touched, n_touched, root, root_key):
    """Put ``root`` (``g = 0``, key ``root_key``) alone on a blank side's open list, as
    :func:`acquire_side` does: in the kernel, where it costs nothing beside a Python call."""
    st[root].g = 0.0
    st[root].parent = -1
    st[root].pos = 0
    nodes[0], keys[0], gs[0] = root, root_key, 0.0
    touched[0] = root
    n_touched[0] = 1


@jit
def seed_first_slice(
    hmode, root, tx, ty, wp, bias, st, nodes, keys, gs, touched, n_touched, counters
):
    """On a unidirectional kernel's first slice (nothing reached yet), put ``root`` on the
    open list with its heuristic key to ``(tx, ty)`` (and bias), as :func:`seed` does."""
    if n_touched[0] != 0:
        return
    key = heuristic(hmode, root % wp, root // wp, tx, ty)
    if bias.size > 0:
        key += bias[root]
    seed(st, nodes, keys, gs, touched, n_touched, np.uint64(root), key)
    counters[SIZE_F] = 1


def release_side(side: Side) -> None:
    """Reset ``side`` and keep it for the next search on a grid of the same size."""
    _reset(side.state, side.came, side.touched, side.n_touched)
    n_cells = side.state.size
    with _pool_lock:
        idle = _pool.get(n_cells)
        if idle is None or next(reversed(_pool)) != n_cells:
            idle = _pool.pop(n_cells, [])  # re-inserted last: the most recently used size
            _pool[n_cells] = idle
            while len(_pool) > _POOL_SIZES:
                del _pool[next(iter(_pool))]
        if len(idle) < _POOL_PER_SIZE:
            idle.append(side)


# The sides of every live engine, by a weak reference to the engine whose callback returns
# them (a weakref.finalize per side cost several times as much, a large part of a short query).
_lent: dict[weakref.ref, tuple[Side, ...]] = {}
# Nothing is returned at interpreter exit: the references die before the modules do.
atexit.register(_lent.clear)


def _return_lent(ref: weakref.ref) -> None:
    for side in _lent.pop(ref, ()):
        release_side(side)


def release_with(owner: object, *sides: Side) -> None:
    """Return ``sides`` to the pool once ``owner`` (the engine using them) is collected, or
    when :func:`release_now` is called on it."""
    _lent[weakref.ref(owner, _return_lent)] = sides


def release_now(owner: object) -> None:
    """Return the sides lent to ``owner`` now; ``owner`` must not search after this.

    A one-shot search gives its sides back as soon as its result is read, without waiting for
    the engine to be collected: the pooled side is then the next query's, warm in the caches.
    """
    for ref in weakref.getweakrefs(owner):
        _return_lent(ref)


@jit
def mark_reached(touched, n_touched, v):
    """Record that ``v`` got a finite ``g`` for the first time."""
    touched[np.uint64(n_touched[0])] = v
    n_touched[0] += 1


def closed_nodes(*sides: Side) -> np.ndarray:
    """The nodes any of ``sides`` took off its open list, sorted."""
    parts = [side.reached[side.state["pos"][side.reached] == CLOSED] for side in sides]
    return np.unique(np.concatenate(parts))


_FRESH_COUNTERS = np.zeros(N_COUNTERS, dtype=np.int64)
_FRESH_COUNTERS[MEET] = -1


def new_counters(open_forward: int, open_backward: int = 0) -> np.ndarray:
    """Counters with the given open-list sizes and nothing expanded yet."""
    counters = _FRESH_COUNTERS.copy()
    if open_forward or open_backward:  # blank sides (see seed) start with empty open lists
        counters[SIZE_F], counters[SIZE_B] = open_forward, open_backward
    return counters
