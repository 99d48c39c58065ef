"""The scans of Jump Point Search: from a node, along one direction, to the next jump point.

Three interchangeable ways to find the same jump points (the rules are in :mod:`planners.jps`):

* ``"cell"`` — one cell per step, testing the cells beside the scan line.
* ``"block"`` — straight scans read 64 cells per step. The rows (and, for vertical scans, the
  columns) are packed into 64-bit words (:func:`planners._grid_tables.bit_lines`), and for
  each line and scan direction the words of its *events* are made once per map
  (:func:`event_lines`): for a scan east along row ``y`` (strict ``"8"``)::

      ~row[y] | (row[y-1] & ~row[y-1] shifted by one) | (row[y+1] & ~row[y+1] shifted by one)

  — a blocked cell, or a free cell beside the line whose predecessor beside the line is
  blocked (a forced neighbour). A scan tests its first cell directly (most scans near walls
  stop there), then reads the event word of its start: the first set bit beyond the start
  (``trailing_zeros``; ``leading_zeros`` going west) is where the cell scan would stop, a
  dead end if that cell is blocked. If that word holds none, a second per-map array gives,
  for every word, the position of the next event beyond it: two reads for any length.
  Diagonal scans (and the vertical scans of ``"4"``) still step one cell at a time, but the
  two straight scans they try at every cell are block scans.
  The jump points, and so the searches, are identical to ``"cell"``'s.
* ``"plus"`` — JPS+ (Harabor & Grastien 2014): a scan is one look-up in the per-map table of
  :mod:`planners.jps_plus`, plus a test for the target; see :func:`jump_plus`.

:func:`branch_scan` is a stepping scan for intermediate pruning (:mod:`planners.jps`), by
any of the three.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.cpython.unsafe.numbers import leading_zeros, trailing_zeros

from planners._grid_tables import bit_lines, cached
from planners._heap import ONE
from planners._jit import jit
from planners.movement import MODEL_4, MODEL_8, MODEL_8_CUT

SCAN_CELL, SCAN_BLOCK, SCAN_PLUS = 0, 1, 2
SCAN_CODES = {"cell": SCAN_CELL, "block": SCAN_BLOCK, "plus": SCAN_PLUS}

_SPARE = 64  # planners._grid_tables.SPARE_BITS: bit position of cell 0 in a packed line
_LOW6 = np.uint64(63)
_SIX = np.uint64(6)
_ALL = ~np.uint64(0)
_NO_LIMIT = 2**62
CELL_PREFIX = 1  # cells a block scan tests one by one before it reads words

# planners._jit.jit, inlined by numba itself: LLVM left the scans as calls, each passing its
# arrays (a dozen words apiece); inlined, jps ran ~1.45x faster on rmf-hotel-L1.
_jit_inline = nb.njit(cache=True, _nrt=False, inline="always")


@_jit_inline
def offset(dx, dy, wp):
    """The index offset of ``(dx, dy)`` as a ``uint64`` (two's complement)."""
    return np.uint64(dy * wp + dx)


@_jit_inline
def direction_code(dx, dy):
    """``(dx + 1) + 3 (dy + 1)``: the ``came`` code of a direction and its JPS+ table column."""
    return dx + 1 + 3 * (dy + 1)


@_jit_inline
def forced_straight(free, model, c, d, o):
    """Whether ``c``, entered by the straight step ``d``, has a forced neighbour (``o``: the
    offset to the cells beside the line)."""
    if model == MODEL_8_CUT:
        return (not free[c + o] and free[c + o + d]) or (not free[c - o] and free[c - o + d])
    return (free[c + o] and not free[c + o - d]) or (free[c - o] and not free[c - o - d])


@_jit_inline
def forced_diagonal_cut(free, c, h, v):
    """Whether ``c``, entered diagonally by ``h + v`` (corner cutting), has a forced neighbour."""
    return (free[c - h + v] and not free[c - h]) or (free[c + h - v] and not free[c - v])


@_jit_inline
def _straight_cells(free, wp, model, c, ddx, ddy, target, limit):
    """Cell by cell from ``c`` along a straight direction: the steps to the jump point, 0 for
    a dead end, or -1 if the first ``limit`` cells hold neither."""
    d = offset(ddx, ddy, wp)
    o = offset(0, 1, wp) if ddy == 0 else ONE
    for k in range(1, limit + 1):
        c += d
        if not free[c]:
            return 0
        if c == target:
            return k
        if forced_straight(free, model, c, d, o):
            return k
    return -1


@jit
def _neighbour_bits(lines, line, i, from_lower):
    """Word ``i`` of packed ``line`` with each bit replaced by its neighbour's: the cell one
    position lower (``from_lower``) or one higher."""
    word = lines[line, i]
    if from_lower:
        return (word << ONE) | (lines[line, i - ONE] >> _LOW6)
    return (word >> ONE) | (lines[line, i + ONE] << _LOW6)


@jit
def _events(lines, line, i, east, model):
    """Word ``i`` of the events of a scan along packed ``line`` (to higher bits if ``east``):
    a bit is set where that cell is blocked or has a forced neighbour on either side. Also
    returns the line's own word (its free cells)."""
    here, a, b = lines[line, i], lines[line - 1, i], lines[line + 1, i]
    if model == MODEL_8_CUT:  # a blocked side cell whose successor along the scan is free
        a_next = _neighbour_bits(lines, line - 1, i, not east)
        b_next = _neighbour_bits(lines, line + 1, i, not east)
        return ~here | (~a & a_next) | (~b & b_next), here
    a_behind = _neighbour_bits(lines, line - 1, i, east)  # a free side cell, blocked behind
    b_behind = _neighbour_bits(lines, line + 1, i, east)
    return ~here | (a & ~a_behind) | (b & ~b_behind), here


@jit
def _fill_events(lines, model, out):
    """``out[0]`` and ``out[1]``: the event words of every line of ``lines`` for scans toward
    higher and lower bits (:func:`_events`); the border lines and spare words stay empty.
    ``out[2]`` and ``out[3]``: for every word, the bit position of the first event at or beyond
    it in those directions (the padding's blocked border cells are events, so every interior
    word has one)."""
    words = lines.shape[1]
    for line in range(1, lines.shape[0] - 1):
        for i in range(1, words - 1):
            out[0, line, i] = _events(lines, line, np.uint64(i), True, model)[0]
            out[1, line, i] = _events(lines, line, np.uint64(i), False, model)[0]
        nearest = np.uint64(0)
        for i in range(words - 2, 0, -1):
            word = out[0, line, i]
            if word != 0:
                nearest = np.uint64(i * 64) + np.uint64(trailing_zeros(word))
            out[2, line, i] = nearest
        for i in range(1, words - 1):
            word = out[1, line, i]
            if word != 0:
                nearest = np.uint64(i * 64 + 63) - np.uint64(leading_zeros(word))
            out[3, line, i] = nearest


def event_lines(free: np.ndarray, width_p: int, model: int) -> tuple[np.ndarray, np.ndarray]:
    """``(row_ev, col_ev)`` of a padded grid for a movement model code: for the rows (``[0]``
    scans east, ``[1]`` west) and the columns (``[0]`` south, ``[1]`` north), the packed words
    whose set bits are the cells that stop a straight scan (blocked, or with a forced
    neighbour), and (``[2]``, ``[3]``) per word where the next of them is. Made once per padded
    grid and rule set, then cached with the grid."""
    cut = model == MODEL_8_CUT  # "4" and "8" share the straight scans' rule

    def make() -> tuple[np.ndarray, np.ndarray]:
        out = []
        for lines in bit_lines(free, width_p):
            events = np.zeros((4, *lines.shape), dtype=np.uint64)
            _fill_events(lines, model, events)
            events.setflags(write=False)
            out.append(events)
        return out[0], out[1]

    return cached(free, f"events-{width_p}-{cut}", make)  # type: ignore[return-value]


@_jit_inline
def _scan_events(events, d, line, x, step, target_at):
    """From ``x`` along ``line`` of the event words ``events[d]`` (for scans by ``step``,
    ±1): the number of steps to the first cell that stops the scan. The target (at
    ``target_at`` on this line, or -1) stops it too.

    The first word is read aligned and masked to the cells beyond ``x``; if it holds no event,
    ``events[2 + d]`` of the next word says where the next one is, however far: two reads for
    a scan of any length.
    """
    east = step > 0
    first = np.uint64(x + step + _SPARE)  # bit position of the first cell scanned
    i = first >> _SIX
    mask = _ALL << (first & _LOW6) if east else _ALL >> (_LOW6 - (first & _LOW6))
    word = events[d, line, i] & mask
    if word != 0:
        if east:
            stop = (i << _SIX) + np.uint64(trailing_zeros(word))
        else:
            stop = (i << _SIX) + _LOW6 - np.uint64(leading_zeros(word))
    else:
        stop = events[2 + d, line, i + ONE if east else i - ONE]
    if target_at >= 0:
        t = np.uint64(target_at + _SPARE)
        if east and first <= t < stop:
            stop = t
        elif not east and stop < t <= first:
            stop = t
    if east:
        return np.int64(stop) - _SPARE - x
    return x + _SPARE - np.int64(stop)


@_jit_inline
def _straight(free, row_ev, col_ev, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty):
    """A straight scan from ``c = (x, y)``, by cells or by blocks."""
    if scan == SCAN_CELL:
        return _straight_cells(free, wp, model, c, ddx, ddy, target, _NO_LIMIT)
    # Most scans near walls stop within a few cells: those are cheaper cell by cell, whose
    # cells are in cache already, than by a word of the event lines.
    k = _straight_cells(free, wp, model, c, ddx, ddy, target, CELL_PREFIX)
    if k >= 0:
        return k
    if ddy == 0:
        k = _scan_events(row_ev, (1 - ddx) >> 1, y, x, ddx, tx if ty == y else -1)
    else:
        k = _scan_events(col_ev, (1 - ddy) >> 1, x, y, ddy, ty if tx == x else -1)
    # The scan stopped at a blocked cell (a dead end) or at a jump point.
    return k if free[c + np.uint64(k) * offset(ddx, ddy, wp)] else 0


@_jit_inline
def _stepping(free, row_ev, col_ev, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty):
    """A diagonal scan, or a ``"4"`` vertical one: one cell at a time, trying at every cell the
    two straight scans that branch off it — along ``(ddx, 0)`` and ``(0, ddy)`` from a
    diagonal, both horizontals from a vertical."""
    diagonal = ddx != 0
    h = offset(ddx, 0, wp)
    v = offset(0, ddy, wp)
    a_dx, _, b_dx, b_dy = branches(ddx, ddy)
    k = 0
    while True:
        if diagonal and model == MODEL_8 and not (free[c + h] and free[c + v]):
            return 0
        c += h + v
        x += ddx
        y += ddy
        k += 1
        if not free[c]:
            return 0
        if c == target:
            return k
        if diagonal and model == MODEL_8_CUT and forced_diagonal_cut(free, c, h, v):
            return k
        if _straight(free, row_ev, col_ev, wp, model, scan, c, x, y, a_dx, 0, target, tx, ty):
            return k
        if _straight(free, row_ev, col_ev, wp, model, scan, c, x, y, b_dx, b_dy, target, tx, ty):
            return k


@_jit_inline
def jump_plus(model, x, y, ddx, ddy, tx, ty, dist):
    """JPS+: the steps to the next jump point from a table entry, with the target's stop.

    ``dist`` is the table's entry for the cell and direction: ``+k`` if a jump point lies
    ``k`` steps on, ``-k`` if the scan meets a dead end after ``k`` legal steps. The online
    scan would also stop at the target, or — on a diagonal (or a ``"4"`` vertical) — at the
    cell in the target's row or column from which a straight scan reaches it. The table
    cannot know the target, so the scan stops at that cell whenever it lies within reach; a
    node more than the online search would make, never one less.
    """
    reach = dist if dist > 0 else -dist
    rx, ry = (tx - x) * ddx, (ty - y) * ddy  # progress still to make toward the target
    k = 0
    if ddx != 0 and ddy != 0:
        if rx > 0 and ry > 0:
            k = min(rx, ry)
    elif ddy == 0:
        if ty == y and rx > 0:
            k = rx
    elif model == MODEL_4:
        if ry > 0:
            k = ry
    elif tx == x and ry > 0:
        k = ry
    if 0 < k <= reach:
        return k
    return dist if dist > 0 else 0


@_jit_inline
def is_stepping(model, ddx, ddy):
    """Whether scans along ``(ddx, ddy)`` step and branch: diagonals, and ``"4"``'s verticals."""
    return (ddx != 0 and ddy != 0) or (model == MODEL_4 and ddy != 0)


@_jit_inline
def branches(ddx, ddy):
    """``(a_dx, a_dy, b_dx, b_dy)``: the two straight scans that branch off a stepping scan
    along ``(ddx, ddy)`` — ``(ddx, 0)`` and ``(0, ddy)`` from a diagonal, both horizontals from
    a ``"4"`` vertical."""
    if ddx != 0:
        return ddx, 0, 0, ddy
    return 1, 0, -1, 0


@_jit_inline
def jump(free, row_ev, col_ev, table, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty):
    """Steps from ``c = (x, y)`` along ``(ddx, ddy)`` to the next jump point, or 0 if none."""
    if scan == SCAN_PLUS:
        dist = table[c, direction_code(ddx, ddy)]
        return jump_plus(model, x, y, ddx, ddy, tx, ty, dist)
    if is_stepping(model, ddx, ddy):
        return _stepping(free, row_ev, col_ev, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty)
    return _straight(free, row_ev, col_ev, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty)


# Outcomes of :func:`branch_scan`.
BRANCHED, DEAD_END, JUMP_HERE = 0, 1, 2


@jit
def branch_scan(free, row_ev, col_ev, table, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty):
    """A stepping scan (:func:`is_stepping`) with intermediate pruning (Harabor & Grastien
    2014): from ``c = (x, y)`` to the next cell from which a branch finds something.

    Returns ``(k, ka, kb, outcome)``: ``k`` steps on, the two branches of :func:`branches`
    found jump points ``ka`` and ``kb`` steps further (0: none) — ``BRANCHED``, the scan goes
    on from there — or that cell is itself a jump point (the target, or a forced diagonal
    with corner cutting) — ``JUMP_HERE`` — or the scan met a dead end (``DEAD_END``; ``k``
    meaningless). ``BRANCHED`` with ``ka = kb = 0`` happens with ``"plus"`` only, at the cell
    in the target's row or column whose straight scan does not reach it.
    """
    a_dx, a_dy, b_dx, b_dy = branches(ddx, ddy)
    if scan == SCAN_PLUS:
        k = jump_plus(model, x, y, ddx, ddy, tx, ty, table[c, direction_code(ddx, ddy)])
        if k == 0:
            return 0, 0, 0, DEAD_END
    else:
        k = _stepping(free, row_ev, col_ev, wp, model, scan, c, x, y, ddx, ddy, target, tx, ty)
        if k == 0:
            return 0, 0, 0, DEAD_END
    n = c + np.uint64(k) * offset(ddx, ddy, wp)
    nx, ny = x + k * ddx, y + k * ddy
    if n == target:
        return k, 0, 0, JUMP_HERE
    if model == MODEL_8_CUT and forced_diagonal_cut(
        free, n, offset(ddx, 0, wp), offset(0, ddy, wp)
    ):
        return k, 0, 0, JUMP_HERE
    ka = jump(free, row_ev, col_ev, table, wp, model, scan, n, nx, ny, a_dx, a_dy, target, tx, ty)
    kb = jump(free, row_ev, col_ev, table, wp, model, scan, n, nx, ny, b_dx, b_dy, target, tx, ty)
    return k, ka, kb, BRANCHED
