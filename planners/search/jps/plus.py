"""JPS+ (Harabor & Grastien, "Improving Jump Point Search", ICAPS 2014): jump distances
precomputed once per map, so that every scan of the search is one table look-up.

For every cell and each of the eight directions the table holds what the online scan (of
:mod:`planners.search.jps.search`, for the movement model, with no target) finds from that cell:
``+k`` if the next jump point is ``k`` steps on, ``-k`` if the scan runs into a dead end after ``k``
legal steps (``0``: not even one). One sweep per direction fills it, each cell from its
neighbour one step on (:func:`_fill`), so it costs O(cells) time and holds 9 ``int16`` per
padded cell (the ninth, direction ``(0, 0)``, unused so that the column is the ``came`` code).
It is made on first use and kept with the map's padded grid (:mod:`planners.grid.tables`),
like the security matrix's penalty: a query never pays for it, and ``time_s`` excludes it.

At search time the target cannot be in the table, so a scan also stops at the cell where it
reaches the target's row or column (:func:`planners.search.jps.scans.jump_plus`); the search is
otherwise that of JPS, and optimal for the same reason. Jump distances assume that every cell
costs the same: the planner is declared uniform-cost only and refuses a per-cell cost.
"""

from __future__ import annotations

import numpy as np

from planners.grid.movement import MODEL_4, MODEL_8, MODEL_8_CUT
from planners.grid.tables import cached
from planners.kernels.jit import jit
from planners.search.jps.scans import direction_code, forced_diagonal_cut, forced_straight, offset

_N_CODES = 9


@jit
def _extend(free, wp, model, table, c, ddx, ddy):
    """The entry of ``c`` in direction ``(ddx, ddy)`` from that of the cell one step on."""
    n = c + offset(ddx, ddy, wp)
    code = direction_code(ddx, ddy)
    diagonal = ddx != 0 and ddy != 0
    legal = free[n]
    if diagonal and model == MODEL_8:
        legal = legal and free[c + offset(ddx, 0, wp)] and free[c + offset(0, ddy, wp)]
    if not legal:
        table[c, code] = 0
        return
    if diagonal:
        stop = table[n, direction_code(ddx, 0)] > 0 or table[n, direction_code(0, ddy)] > 0
        if model == MODEL_8_CUT:
            stop = stop or forced_diagonal_cut(free, n, offset(ddx, 0, wp), offset(0, ddy, wp))
    elif model == MODEL_4 and ddy != 0:
        stop = table[n, direction_code(1, 0)] > 0 or table[n, direction_code(-1, 0)] > 0
    else:
        o = offset(0, 1, wp) if ddy == 0 else offset(1, 0, wp)
        stop = forced_straight(free, model, n, offset(ddx, ddy, wp), o)
    if stop:
        table[c, code] = 1
    else:
        on = table[n, code]
        table[c, code] = on + 1 if on > 0 else on - 1


@jit
def _fill(free, wp, hp, model, table):
    """Every interior cell's entries: straight directions first (the diagonals and the
    ``"4"`` verticals read them), each sweep running against its direction."""
    for y in range(1, hp - 1):
        for x in range(wp - 2, 0, -1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), 1, 0)
        for x in range(1, wp - 1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), -1, 0)
    for x in range(1, wp - 1):
        for y in range(hp - 2, 0, -1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), 0, 1)
        for y in range(1, hp - 1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), 0, -1)
    if model == MODEL_4:
        return
    for y in range(hp - 2, 0, -1):
        for x in range(1, wp - 1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), 1, 1)
            _extend(free, wp, model, table, np.uint64(y * wp + x), -1, 1)
    for y in range(1, hp - 1):
        for x in range(1, wp - 1):
            _extend(free, wp, model, table, np.uint64(y * wp + x), 1, -1)
            _extend(free, wp, model, table, np.uint64(y * wp + x), -1, -1)


def jump_table(free: np.ndarray, width_p: int, model: int) -> np.ndarray:
    """The JPS+ table of a padded grid for a movement model code, ``(cells, 9)``: ``int16``
    (``int32`` for a map with a side longer than 32,767 cells).

    Made once per padded grid and model, then cached with the grid (read-only).
    """

    def make() -> np.ndarray:
        # Half the memory where distances fit: the searches on 512 x 512 maps are bound by
        # the cache misses of reading this table.
        longest = max(width_p, free.size // width_p)
        dtype = np.int16 if longest <= np.iinfo(np.int16).max else np.int32
        table = np.zeros((free.size, _N_CODES), dtype=dtype)
        _fill(free, width_p, free.size // width_p, model, table)
        table.setflags(write=False)
        return table

    return cached(free, f"jps-plus-{width_p}-{model}", make)  # type: ignore[return-value]
