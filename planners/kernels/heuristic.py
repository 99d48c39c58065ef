"""The heuristics, compiled for the kernels."""

from __future__ import annotations

from planners.grid.movement import H_MANHATTAN, H_ZERO, SQRT2
from planners.kernels.jit import jit

_DIAG_EXTRA = SQRT2 - 1.0


@jit
def heuristic(mode, x, y, tx, ty):
    """Distance estimate from ``(x, y)`` to ``(tx, ty)``: zero, octile or Manhattan."""
    if mode == H_ZERO:
        return 0.0
    dx = abs(x - tx)
    dy = abs(y - ty)
    if mode == H_MANHATTAN:
        return float(dx + dy)
    if dx > dy:
        return dx + _DIAG_EXTRA * dy
    return dy + _DIAG_EXTRA * dx
