"""Per-map tables the JPS scans read: packed bit rows and columns, and JPS+ jump distances.

Both are derived from a padded ``free`` array (:mod:`planners.grid.problem`) and never change, so
each is made once per array — the padded array of a :class:`~maps.grid.GridMap` is itself made
once per map — and kept as long as that array lives, like the padded safety penalty.

Bit rows
--------
``rows[y]`` packs padded row ``y`` into 64-bit words, bit ``b`` of word ``i`` being the cell at
``x = 64 i + b - 64`` (1 = free): one spare word of zeros (blocked) before and after the row, so
that a 64-cell window starting anywhere from ``x = -64`` to ``x = W + 1`` lies inside the row.
``cols[x]`` packs padded column ``x`` the same way, so a vertical scan is a horizontal scan of
the transposed grid.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable

import numpy as np

SPARE_BITS = 64  # the spare word before each packed line

# Derived tables by (identity of the free array, kind), kept while that array lives.
_TABLES: dict[tuple[int, str], tuple[weakref.ref, object]] = {}


def cached(free: np.ndarray, kind: str, make: Callable[[], object]) -> object:
    """The table ``kind`` of the read-only array ``free``, made by ``make()`` on first use."""
    key = (id(free), kind)
    hit = _TABLES.get(key)
    if hit is not None and hit[0]() is free:
        return hit[1]
    value = make()
    if not free.flags.writeable:  # a writable array could change under its table
        _TABLES[key] = (weakref.ref(free, lambda _, k=key: _TABLES.pop(k, None)), value)
    return value


def _pack_lines(lines: np.ndarray) -> np.ndarray:
    """Each row of boolean ``lines`` as little-endian 64-bit words, a spare word each side."""
    n, length = lines.shape
    words = (length + 63) // 64 + 2
    bits = np.zeros((n, words * 64), dtype=np.bool_)
    bits[:, SPARE_BITS : SPARE_BITS + length] = lines
    packed = np.packbits(bits, axis=1, bitorder="little")
    return np.ascontiguousarray(packed).view("<u8").astype(np.uint64)


def bit_lines(free: np.ndarray, width_p: int) -> tuple[np.ndarray, np.ndarray]:
    """``(rows, cols)``: the padded grid's rows and columns packed into ``uint64`` words."""

    def make() -> tuple[np.ndarray, np.ndarray]:
        grid = free.reshape(-1, width_p)
        rows, cols = _pack_lines(grid), _pack_lines(grid.T)
        rows.setflags(write=False)
        cols.setflags(write=False)
        return rows, cols

    return cached(free, f"bits-{width_p}", make)  # type: ignore[return-value]
