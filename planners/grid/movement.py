"""The movement models every planner searches: one graph per model, so costs are comparable.

* ``"4"`` — 4-connected: the four straight moves, cost 1 each.
* ``"8"`` — 8-connected without corner cutting (the default, Moving AI's convention): a
  diagonal move, cost √2, is legal only if both orthogonal cells it passes are free.
* ``"8-corner-cutting"`` — 8-connected; a diagonal move is legal whenever its target is free.

Costs are in cells (metres = cells × ``resolution_m``). The heuristic is the exact distance on
an empty grid for the model — octile for the 8-connected models, Manhattan for ``"4"`` — so it
is admissible and consistent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

MOVEMENTS = ("4", "8", "8-corner-cutting")
DEFAULT_MOVEMENT = "8"
SQRT2 = math.sqrt(2.0)

# Codes used inside the compiled kernels.
MODEL_4, MODEL_8, MODEL_8_CUT = 0, 1, 2
H_ZERO, H_OCTILE, H_MANHATTAN = 0, 1, 2

_MODEL_CODES = {"4": MODEL_4, "8": MODEL_8, "8-corner-cutting": MODEL_8_CUT}

# Straight moves first, then diagonals; (dx, dy) with y growing downwards.
_STRAIGHT = ((1, 0), (0, 1), (-1, 0), (0, -1))
_DIAGONAL = ((1, 1), (-1, 1), (-1, -1), (1, -1))


@dataclass(frozen=True, eq=False)
class MoveTable:
    """The moves of a model on a padded grid of row length ``padded_width``, as flat arrays.

    ``delta[k]`` is the index offset of move ``k``; ``side_a[k]`` and ``side_b[k]`` are the
    offsets of the two orthogonal cells a diagonal move passes (0 for straight moves), which
    must be free when ``strict`` is true. The offsets are ``uint64`` (two's complement), the
    index type of the kernels, so that adding one to an index wraps to the right cell.
    """

    code: int
    heuristic: int
    strict: bool
    dx: np.ndarray
    dy: np.ndarray
    delta: np.ndarray
    cost: np.ndarray
    side_a: np.ndarray
    side_b: np.ndarray


def model_code(movement: str) -> int:
    """The kernel code of a movement model name (``movement`` must be one of ``MOVEMENTS``)."""
    return _MODEL_CODES[movement]


def heuristic_code(movement: str) -> int:
    """The heuristic the A* family uses for a model: Manhattan for ``"4"``, else octile."""
    return H_MANHATTAN if movement == "4" else H_OCTILE


def moves(movement: str) -> tuple[tuple[int, int], ...]:
    """The ``(dx, dy)`` moves of a model, straight moves first."""
    return _STRAIGHT if movement == "4" else _STRAIGHT + _DIAGONAL


@lru_cache(maxsize=64)
def move_table(movement: str, padded_width: int) -> MoveTable:
    """The :class:`MoveTable` of ``movement`` for a padded grid ``padded_width`` cells wide."""
    steps = moves(movement)
    dx = np.array([m[0] for m in steps], dtype=np.int64)
    dy = np.array([m[1] for m in steps], dtype=np.int64)
    diagonal = (dx != 0) & (dy != 0)
    table = MoveTable(
        code=model_code(movement),
        heuristic=heuristic_code(movement),
        strict=movement == "8",
        dx=dx,
        dy=dy,
        delta=(dy * padded_width + dx).view(np.uint64),
        cost=np.where(diagonal, SQRT2, 1.0),
        side_a=np.where(diagonal, dx, 0).view(np.uint64),
        side_b=np.where(diagonal, dy * padded_width, 0).view(np.uint64),
    )
    for arr in (table.dx, table.dy, table.delta, table.cost, table.side_a, table.side_b):
        arr.setflags(write=False)
    return table
