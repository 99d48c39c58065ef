"""The scans of Jump Point Search: from a node, along one direction, to the next jump point.

Three interchangeable ways to find the same jump points (the rules are in
:mod:`planners.search.jps.search`):

* ``"cell"`` — one cell per step, testing the cells beside the scan line.
* ``"block"`` — straight scans read 64 cells per step. The rows (and, for vertical scans, the
  columns) are packed into 64-bit words (:func:`planners.grid.tables.bit_lines`), and for
  each line and scan direction the words of its *events* are made once per map
  (:func:`event_lines`): for a scan east along row ``y`` (strict ``"8"``)::

      ~row[y] | (row[y-1] & ~row[y-1] shifted by one) | (row[y+1] & ~row[y+1] shifted by one)

  — a blocked cell, or a free cell beside the line whose predecessor beside the line is
  blocked (a forced neighbour). A scan tests its first cell directly (most scans near walls
  stop there), then reads the event word of its start: the first set bit beyond the start
  (``trailing_zeros``; ``leading_zeros`` going west) is where the cell scan would stop, a
  dead end if that cell is blocked. If that word holds none, a second per-map array gives,
  for every word, the position of the next event beyond it: two reads for any length.
  The stepping scans — diagonals, and the vertical scans of ``"4"`` — read their own per-map
  event words, packed along the lines they follow (:func:`stepping_lines`): a cell is an
  event where the scan cannot enter it or where, with no target, it would stop — a branch's
  straight scan finds a jump point there. So they too are two reads for any length, plus one
  straight scan at the cell in the target's row or column (:func:`_stepping_block`).
  The jump points, and so the searches, are identical to ``"cell"``'s.
* ``"plus"`` — JPS+ (Harabor & Grastien 2014): a scan is one look-up in the per-map table of
  :mod:`planners.search.jps.plus`, plus a test for the target; see :func:`jump_plus`.

:func:`jump` and :func:`branch_scan` (a stepping scan for intermediate pruning, see
:mod:`planners.search.jps.search`) are the searches' entry points; the kind of scan is given by the
tables passed to them (see :func:`straight`), so that each kind's kernels are compiled apart.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.cpython.unsafe.numbers import leading_zeros, trailing_zeros

from planners.grid.movement import MODEL_4, MODEL_8, MODEL_8_CUT
from planners.grid.tables import bit_lines, cached
from planners.kernels.heap import ONE
from planners.kernels.jit import jit

_SPARE = 64  # planners.grid.tables.SPARE_BITS: bit position of cell 0 in a packed line
_LOW6 = np.uint64(63)
_SIX = np.uint64(6)
_ALL = ~np.uint64(0)
_NO_LIMIT = 2**62
_DIAGONALS = ((1, 1), (-1, -1), (-1, 1), (1, -1))
CELL_PREFIX = 1  # cells a block scan tests one by one before it reads words

# planners.kernels.jit.jit, inlined by numba itself: for the small helpers and for one scan kind's
# bodies inside that kind's entry point (see straight), where each is inlined once or twice;
# inlined at every call site of every kind, the JPS kernels took minutes to compile.
jit_inline = nb.njit(cache=True, _nrt=False, inline="always")
# planners.kernels.jit.jit, inlined by LLVM into its callers: numba types and compiles the
# function once per signature and LLVM copies the compiled body into each caller, which costs
# a fraction of numba's inlining (that types the body again at every call site).
jit_llvm_inline = nb.njit(cache=True, _nrt=False, forceinline=True)


@jit_inline
def offset(dx, dy, wp):
    """The index offset of ``(dx, dy)`` as a ``uint64`` (two's complement)."""
    return np.uint64(dy * wp + dx)


@jit_inline
def direction_code(dx, dy):
    """``(dx + 1) + 3 (dy + 1)``: the ``came`` code of a direction and its JPS+ table column."""
    return dx + 1 + 3 * (dy + 1)


@jit_inline
def forced_straight(free, model, c, d, o):
    """Whether ``c``, entered by the straight step ``d``, has a forced neighbour (``o``: the
    offset to the cells beside the line)."""
    if model == MODEL_8_CUT:
        return (not free[c + o] and free[c + o + d]) or (not free[c - o] and free[c - o + d])
    return (free[c + o] and not free[c + o - d]) or (free[c - o] and not free[c - o - d])


@jit_inline
def forced_diagonal_cut(free, c, h, v):
    """Whether ``c``, entered diagonally by ``h + v`` (corner cutting), has a forced neighbour."""
    return (free[c - h + v] and not free[c - h]) or (free[c + h - v] and not free[c - v])


@jit_inline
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
        _fill_nearest(out, 0, line)


@jit
def _fill_nearest(out, base, line):
    """Planes ``base + 2`` and ``base + 3`` of ``line``: for every word, the bit position of the
    first event of plane ``base`` (scans toward higher bits) at or beyond it, and of plane
    ``base + 1`` (toward lower bits) at or before it."""
    words = out.shape[2]
    nearest = np.uint64(0)
    for i in range(words - 2, 0, -1):
        word = out[base, line, i]
        if word != 0:
            nearest = np.uint64(i * 64) + np.uint64(trailing_zeros(word))
        out[base + 2, line, i] = nearest
    for i in range(1, words - 1):
        word = out[base + 1, line, i]
        if word != 0:
            nearest = np.uint64(i * 64 + 63) - np.uint64(leading_zeros(word))
        out[base + 3, line, i] = nearest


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


@jit_inline
def _stepping_line(model, hp_less_one, x, y, ddx, ddy):
    """``(plane, line)`` of the stepping-scan events (:func:`stepping_lines`) that a scan from
    ``(x, y)`` along ``(ddx, ddy)`` reads; the bit position along the line is ``y``."""
    d = (1 - ddy) >> 1  # scans toward higher y, or lower
    if model == MODEL_4:
        return d, x  # the columns
    if ddx == ddy:
        return d, x - y + hp_less_one  # the diagonals of constant x - y
    return 4 + d, x + y  # those of constant x + y


@jit_inline
def _stepping_dead(free, wp, model, n, ddx, ddy):
    """Whether a stepping scan along ``(ddx, ddy)`` cannot enter cell ``n``."""
    if not free[n]:
        return True
    return (
        model == MODEL_8
        and ddx != 0
        and not (free[n - offset(ddx, 0, wp)] and free[n - offset(0, ddy, wp)])
    )


@jit
def _sweep_jumps(free, events, line, first, last, step, c0, stride, bit, out):
    """One line of :func:`_straight_jump_bits`: cells ``c0 + i * stride`` for ``i`` from
    ``first`` to ``last`` by ``step`` (against the scan), the scan's events in ``events``."""
    jumps = False  # the next event ahead; the border cells are blocked
    for i in range(first, last + step, step):
        c = np.uint64(c0 + i * stride)
        if jumps:
            out[c] |= np.uint8(1 << bit)
        p = np.uint64(i + _SPARE)
        if (events[line, p >> _SIX] >> (p & _LOW6)) & ONE:
            jumps = free[c]


@jit
def _straight_jump_bits(free, row_ev, col_ev, wp, hp, out):
    """``out[c]``: bit ``i`` set where the straight scan from cell ``c`` along direction ``i``
    (``+x``, ``-x``, ``+y``, ``-y``), with no target, finds a jump point — where the first
    event beyond ``c`` on its line is a free cell. One sweep per line and direction."""
    for y in range(1, hp - 1):
        _sweep_jumps(free, row_ev[0], y, wp - 2, 1, -1, y * wp, 1, 0, out)
        _sweep_jumps(free, row_ev[1], y, 1, wp - 2, 1, y * wp, 1, 1, out)
    for x in range(1, wp - 1):
        _sweep_jumps(free, col_ev[0], x, hp - 2, 1, -1, x, wp, 2, out)
        _sweep_jumps(free, col_ev[1], x, 1, hp - 2, 1, x, wp, 3, out)


@jit
def _fill_stepping(free, jumps, wp, hp, model, out):
    """The stepping-scan events of every cell and stepping direction (:func:`stepping_lines`)
    into ``out``, then their per-word nearest positions."""
    n_dirs = 2 if model == MODEL_4 else 4
    for y in range(hp):
        for x in range(wp):
            c = np.uint64(y * wp + x)
            border = x == 0 or y == 0 or x == wp - 1 or y == hp - 1
            for i in range(n_dirs):
                ddx, ddy = (0, 1 - 2 * i) if model == MODEL_4 else _DIAGONALS[i]
                if border or _stepping_dead(free, wp, model, c, ddx, ddy):
                    event = True
                elif ddx == 0:  # "4": a horizontal branch finds a jump point
                    event = (jumps[c] & 3) != 0
                else:  # a branch along (ddx, 0) or (0, ddy) finds one, or a forced diagonal
                    a = (jumps[c] >> ((1 - ddx) >> 1)) & 1
                    b = (jumps[c] >> (2 + ((1 - ddy) >> 1))) & 1
                    event = a != 0 or b != 0
                    if model == MODEL_8_CUT:
                        event = event or forced_diagonal_cut(
                            free, c, offset(ddx, 0, wp), offset(0, ddy, wp)
                        )
                if event:
                    plane, line = _stepping_line(model, hp - 1, x, y, ddx, ddy)
                    p = np.uint64(y + _SPARE)
                    out[plane, line, p >> _SIX] |= ONE << (p & _LOW6)
    for line in range(out.shape[1]):
        _fill_nearest(out, 0, line)
        _fill_nearest(out, 4, line)


def stepping_lines(free: np.ndarray, width_p: int, model: int) -> np.ndarray:
    """The events of the stepping scans (diagonals; ``"4"``: verticals) of a padded grid for a
    movement model code, packed along the lines those scans follow.

    A cell is an event of a stepping direction if the scan cannot enter it (blocked; without
    corner cutting, a side cell of the move blocked) or would stop there without a target: a
    branch's straight scan finds a jump point (a forced neighbour before a blocked cell), or
    (corner cutting) the cell has a forced diagonal neighbour. Lines: for ``"4"`` the columns;
    otherwise the diagonals of constant ``x − y`` (planes 0–3) and of constant ``x + y``
    (planes 4–7). The bit position along a line is the cell's ``y``, and each group of four
    planes is laid out as :func:`event_lines`' (events toward higher and lower ``y``, then
    their per-word nearest positions), so :func:`_scan_events` reads them. Made once per
    padded grid and model, then cached with the grid (read-only).
    """

    def make() -> np.ndarray:
        hp = free.size // width_p
        row_ev, col_ev = event_lines(free, width_p, model)
        jumps = np.zeros(free.size, dtype=np.uint8)
        _straight_jump_bits(free, row_ev, col_ev, width_p, hp, jumps)
        words = (hp + 63) // 64 + 2  # as the packed lines: a spare word each side
        out = np.zeros((8, width_p + hp - 1, words), dtype=np.uint64)
        _fill_stepping(free, jumps, width_p, hp, model, out)
        out.setflags(write=False)
        return out

    return cached(free, f"stepping-{width_p}-{model}", make)  # type: ignore[return-value]


@jit_inline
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


@jit_inline
def _straight_block(free, events, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """A straight scan from ``c = (x, y)`` by blocks (``events``: the scan tables)."""
    # Most scans near walls stop within a few cells: those are cheaper cell by cell, whose
    # cells are in cache already, than by a word of the event lines.
    k = _straight_cells(free, wp, model, c, ddx, ddy, target, CELL_PREFIX)
    if k >= 0:
        return k
    row_ev, col_ev, _ = events
    if ddy == 0:
        lines, d, line, at, step, target_at = (
            row_ev,
            (1 - ddx) >> 1,
            y,
            x,
            ddx,
            tx if ty == y else -1,
        )
    else:
        lines, d, line, at, step, target_at = (
            col_ev,
            (1 - ddy) >> 1,
            x,
            y,
            ddy,
            ty if tx == x else -1,
        )
    k = _scan_events(lines, d, line, at, step, target_at)
    # The scan stopped at a blocked cell (a dead end) or at a jump point.
    return k if free[c + np.uint64(k) * offset(ddx, ddy, wp)] else 0


@jit_inline
def _stepping_cells(free, wp, model, c, ddx, ddy, target):
    """A diagonal scan, or a ``"4"`` vertical one, cell by cell: trying at every cell the two
    straight scans that branch off it — along ``(ddx, 0)`` and ``(0, ddy)`` from a diagonal,
    both horizontals from a vertical."""
    diagonal = ddx != 0
    h = offset(ddx, 0, wp)
    v = offset(0, ddy, wp)
    a_dx, _, b_dx, b_dy = branches(ddx, ddy)
    k = 0
    while True:
        if diagonal and model == MODEL_8 and not (free[c + h] and free[c + v]):
            return 0
        c += h + v
        k += 1
        if not free[c]:
            return 0
        if c == target:
            return k
        if diagonal and model == MODEL_8_CUT and forced_diagonal_cut(free, c, h, v):
            return k
        if _straight_cells(free, wp, model, c, a_dx, 0, target, _NO_LIMIT):
            return k
        if _straight_cells(free, wp, model, c, b_dx, b_dy, target, _NO_LIMIT):
            return k


@jit_inline
def _stepping_block(free, events, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """:func:`_stepping_cells` by blocks: the first event along the scan's line of
    :func:`stepping_lines` is where the cell scan would stop (or meet its dead end) if there
    were no target, two reads for any length. The target can stop it only at the one cell in
    the target's row or column (``"4"``: row) that the scan passes: that cell's branch is
    scanned for it directly."""
    if _stepping_dead(free, wp, model, c + offset(ddx, ddy, wp), ddx, ddy):
        return 0  # most scans in clutter: decided from cells already in cache
    step_ev = events[2]
    plane, line = _stepping_line(model, step_ev.shape[1] - wp, x, y, ddx, ddy)
    k = _scan_events(step_ev, plane, line, y, ddy, -1)
    dead = _stepping_dead(free, wp, model, c + np.uint64(k) * offset(ddx, ddy, wp), ddx, ddy)
    reach = k - 1 if dead else k  # the last step at which the scan could stop
    ir = (ty - y) * ddy  # steps to the target's row
    if ddx == 0:
        m, on_line = ir, tx == x
    else:
        ic = (tx - x) * ddx  # and to its column
        m, on_line = min(ir, ic), ir == ic
    if 0 < m <= reach:
        if on_line:
            return m  # the target itself
        if ddx == 0:  # "4": the horizontal branch toward the target
            bdx, bdy = (1 if tx > x else -1), 0
        elif ir < ic:
            bdx, bdy = ddx, 0
        else:
            bdx, bdy = 0, ddy
        n = c + np.uint64(m) * offset(ddx, ddy, wp)
        nx, ny = x + m * ddx, y + m * ddy
        if _straight_block(free, events, wp, model, n, nx, ny, bdx, bdy, target, tx, ty):
            return m
    return 0 if dead else k


@jit_inline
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


@jit_inline
def is_stepping(model, ddx, ddy):
    """Whether scans along ``(ddx, ddy)`` step and branch: diagonals, and ``"4"``'s verticals."""
    return (ddx != 0 and ddy != 0) or (model == MODEL_4 and ddy != 0)


@jit_inline
def branches(ddx, ddy):
    """``(a_dx, a_dy, b_dx, b_dy)``: the two straight scans that branch off a stepping scan
    along ``(ddx, ddy)`` — ``(ddx, 0)`` and ``(0, ddy)`` from a diagonal, both horizontals from
    a ``"4"`` vertical."""
    if ddx != 0:
        return ddx, 0, 0, ddy
    return 1, 0, -1, 0


# The scan kind is given by which tables a search passes, so that numba compiles each kind's
# kernels apart: ``table`` (JPS+) or ``events`` (block scans: ``(row_ev, col_ev, step_ev)``)
# not None; both None for the cell scans. Numba drops the branches on a None argument before
# it types a function — also in bodies inlined into it, whose arguments are then its own — so
# each compiled function holds one kind's scans only. ``straight`` and ``stepping`` are
# inlined by LLVM into their callers (a call per scanned direction, with the tables' dozens of
# words as arguments, made bidirectional JPS, which scans every direction through ``jump``,
# up to a third slower); inlined by numba at every call site they took minutes to compile.
@jit_llvm_inline
def straight(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """Steps from ``c = (x, y)`` along the straight ``(ddx, ddy)`` to the next jump point, or 0
    if none, by the scan kind of the tables given."""
    if table is not None:
        return jump_plus(model, x, y, ddx, ddy, tx, ty, table[c, direction_code(ddx, ddy)])
    if events is not None:
        return _straight_block(free, events, wp, model, c, x, y, ddx, ddy, target, tx, ty)
    return _straight_cells(free, wp, model, c, ddx, ddy, target, _NO_LIMIT)


@jit_llvm_inline
def stepping(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """:func:`straight` for a stepping direction (:func:`is_stepping`)."""
    if table is not None:
        return jump_plus(model, x, y, ddx, ddy, tx, ty, table[c, direction_code(ddx, ddy)])
    if events is not None:
        return _stepping_block(free, events, wp, model, c, x, y, ddx, ddy, target, tx, ty)
    return _stepping_cells(free, wp, model, c, ddx, ddy, target)


@jit_inline
def jump(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """Steps from ``c = (x, y)`` along ``(ddx, ddy)`` to the next jump point, or 0 if none."""
    if is_stepping(model, ddx, ddy):
        return stepping(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty)
    return straight(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty)


# Outcomes of :func:`branch_scan`.
BRANCHED, DEAD_END, JUMP_HERE = 0, 1, 2


@jit_llvm_inline
def branch_scan(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty):
    """A stepping scan (:func:`is_stepping`) with intermediate pruning (Harabor & Grastien
    2014): from ``c = (x, y)`` to the next cell from which a branch finds something.

    Returns ``(k, ka, kb, outcome)``: ``k`` steps on, the two branches of :func:`branches`
    found jump points ``ka`` and ``kb`` steps further (0: none) — ``BRANCHED``, the scan goes
    on from there — or that cell is itself a jump point (the target, or a forced diagonal
    with corner cutting) — ``JUMP_HERE`` — or the scan met a dead end (``DEAD_END``; ``k``
    meaningless). ``BRANCHED`` with ``ka = kb = 0`` happens with JPS+ only, at the cell in the
    target's row or column whose straight scan does not reach it.
    """
    k = stepping(free, events, table, wp, model, c, x, y, ddx, ddy, target, tx, ty)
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
    a_dx, a_dy, b_dx, b_dy = branches(ddx, ddy)
    ka = straight(free, events, table, wp, model, n, nx, ny, a_dx, a_dy, target, tx, ty)
    kb = straight(free, events, table, wp, model, n, nx, ny, b_dx, b_dy, target, tx, ty)
    return k, ka, kb, BRANCHED
