"""Turning search trees into paths: compiled, so that long paths cost no Python per cell."""

from __future__ import annotations

import numpy as np

from planners.grid.movement import SQRT2
from planners.kernels.jit import jit


@jit
def _depth(st, node):
    n = 0
    while node >= 0:
        n += 1
        node = st[node].parent
    return n


@jit
def _trace(st, node, out):
    for i in range(out.size - 1, -1, -1):
        out[i] = node
        node = st[node].parent


@jit
def trace_into(st, node, out):
    """Write the nodes from the root of the search tree in ``st`` to ``node``, inclusive, into
    the start of ``out``; returns how many (for kernels that trace their path themselves)."""
    n = _depth(st, node)
    _trace(st, node, out[:n])
    return n


@jit
def trace_meeting(st_f, st_b, meet, out):
    """Write the path through ``meet`` of a bidirectional search into the start of ``out``: the
    forward tree's nodes from its root to ``meet``, then the backward tree's from ``meet``'s
    parent there to its root; returns how many."""
    n = trace_into(st_f, meet, out)
    node = st_b[meet].parent
    while node >= 0:
        out[n] = node
        n += 1
        node = st_b[node].parent
    return n


def chain(state: np.ndarray, node: int) -> np.ndarray:
    """The nodes from the root of the search tree in ``state`` (a side's node records) to
    ``node``, inclusive. Sized first, then filled: a map-sized buffer costs more than the walk."""
    out = np.empty(_depth(state, node), dtype=np.int64)
    _trace(state, node, out)
    return out


@jit
def fill_segments(jumps, wp, out):
    """Write the cells of the segments between the jump points ``jumps`` into ``out`` (sized by
    the caller); returns how many were written."""
    out[0] = jumps[0]
    n = 1
    for i in range(jumps.size - 1):
        a, b = jumps[i], jumps[i + 1]
        ax, ay, bx, by = a % wp, a // wp, b % wp, b // wp
        step = np.sign(by - ay) * wp + np.sign(bx - ax)
        for _ in range(max(abs(bx - ax), abs(by - ay))):
            a += step
            out[n] = a
            n += 1
    return n


@jit
def segment_cells(jumps, wp):
    """How many cells :func:`fill_segments` writes for the jump points ``jumps``."""
    n = 1
    for i in range(jumps.size - 1):
        a, b = jumps[i], jumps[i + 1]
        n += max(abs(b % wp - a % wp), abs(b // wp - a // wp))
    return n


@jit
def _fill_cells(indices, wp, cells):
    for i in range(indices.size):
        y = indices[i] // wp
        cells[i, 0] = indices[i] - y * wp - 1
        cells[i, 1] = y - 1


def cells_of(indices: np.ndarray, wp: int) -> np.ndarray:
    """Map cells ``(x, y)`` of padded indices, as an ``(n, 2)`` integer array."""
    indices = np.ascontiguousarray(indices, dtype=np.int64)
    cells = np.empty((indices.size, 2), dtype=np.int64)
    _fill_cells(indices, wp, cells)
    return cells


@jit
def _geometry(cells, corners):
    """The length in cells of the path ``cells`` (1 per straight, √2 per diagonal move), with its
    turning points (its ends included) copied into ``corners``; returns ``(length, count)``."""
    n = cells.shape[0]
    n_diagonal = 0
    corners[0, 0], corners[0, 1] = cells[0, 0], cells[0, 1]
    k = 1
    for i in range(1, n):
        dx, dy = cells[i, 0] - cells[i - 1, 0], cells[i, 1] - cells[i - 1, 1]
        if dx != 0 and dy != 0:
            n_diagonal += 1
        if i == n - 1 or cells[i + 1, 0] - cells[i, 0] != dx or cells[i + 1, 1] - cells[i, 1] != dy:
            corners[k, 0], corners[k, 1] = cells[i, 0], cells[i, 1]
            k += 1
    return (n - 1 - n_diagonal) + SQRT2 * n_diagonal, k


# Up to this many cells a path is checked for repeats pair by pair, which costs less than
# sorting a copy (the kernels cannot allocate one: see planners.kernels.jit).
_PAIRWISE_MAX = 32
_NOT_SORTED = np.zeros(0, dtype=np.int64)


@jit
def _repeats(values, ordered):
    """Whether a value occurs twice in ``values``; ``ordered`` is ``values`` sorted, or empty
    if ``values`` is short enough to compare every pair."""
    if ordered.size == 0:
        for i in range(values.size):
            for j in range(i):
                if values[i] == values[j]:
                    return True
        return False
    for i in range(1, ordered.size):
        if ordered[i] == ordered[i - 1]:
            return True
    return False


@jit
def _path_form(indices, ordered, wp, cells, corners):
    _fill_cells(indices, wp, cells)
    length, k = _geometry(cells, corners)
    return length, k, _repeats(indices, ordered)


def trace(indices: np.ndarray, wp: int) -> tuple[np.ndarray, np.ndarray, float, bool]:
    """Map cells ``(x, y)`` of a path of padded indices, its turning points (the ends included),
    its length in cells (1 per straight move, √2 per diagonal) and whether it visits a cell
    twice: one compiled call, since a short path's numpy steps cost more than the path."""
    n = indices.size
    if indices.dtype != np.int64 or not indices.flags.c_contiguous:
        indices = np.ascontiguousarray(indices, dtype=np.int64)
    rows = np.empty((2 * n, 2), dtype=np.int64)  # the cells, then room for the turning points
    ordered = _NOT_SORTED if n <= _PAIRWISE_MAX else np.sort(indices)
    length, k, repeats = _path_form(indices, ordered, wp, rows[:n], rows[n:])
    return rows[:n], rows[n : n + k], float(length), bool(repeats)


def geometry(indices: np.ndarray, wp: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Map cells ``(x, y)`` of a path of padded indices, its turning points (with its ends) and
    its length in cells (1 per straight move, √2 per diagonal)."""
    return trace(indices, wp)[:3]
