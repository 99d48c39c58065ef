"""On which side of an obstacle a path passes, and when it switches sides.

Two paths with the same ends pass an obstacle on the same side exactly when the closed loop
made of the first and the second walked backwards does not wind round it. The obstacle is
stood for by one of its own cells, the one nearest its centroid (a cell of the obstacle, so no
free path goes through it, even round an L-shaped one): a replan **switches sides** of an
obstacle when the loop of the old remaining path and the new one has a non-zero winding
number about that cell. Where the old path ran through the obstacle (it has just been placed
on it) the change was forced, and is not a switch.

An **oscillation** is a switch of sides round one obstacle followed by a switch back, round
the same obstacle, within a window of ticks (A → B → A).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def anchor(cells: np.ndarray) -> np.ndarray:
    """The cell of ``cells`` (shape (k, 2), ``(x, y)``) nearest their centroid.

    >>> anchor(np.array([[0, 0], [1, 0], [2, 0], [2, 1]])).tolist()
    [1, 0]
    """
    cells = np.asarray(cells)
    offset = cells - cells.mean(axis=0)
    return cells[np.argmin(np.hypot(offset[:, 0], offset[:, 1]))]


def winding_number(loop: np.ndarray, point: np.ndarray) -> int:
    """How many times the closed polyline ``loop`` (its last point joined to its first) winds
    counter-clockwise round ``point``, which it must not pass through.

    >>> square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> winding_number(square, np.array([1, 1])), winding_number(square, np.array([3, 1]))
    (1, 0)
    """
    v = np.asarray(loop, dtype=float) - np.asarray(point, dtype=float)
    w = np.roll(v, -1, axis=0)
    cross = v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]
    dot = (v * w).sum(axis=1)
    return int(np.rint(np.arctan2(cross, dot).sum() / (2 * np.pi)))


def switched_sides(old: np.ndarray, new: np.ndarray, obstacle: np.ndarray) -> bool | None:
    """Whether ``new`` passes ``obstacle`` on the other side from ``old``.

    Parameters
    ----------
    old, new : ndarray of int, shape (n, 2)
        Cell paths ``(x, y)`` with the same first and last cells.
    obstacle : ndarray of int, shape (k, 2)
        The obstacle's cells.

    Returns
    -------
    bool or None
        ``None`` where ``old`` runs through the obstacle (a forced change, no side to keep),
        or the obstacle has no cells (an event all of whose cells were spared: no sides).

    Examples
    --------
    >>> pillar = np.array([[1, 1]])
    >>> left = np.array([[0, 1], [1, 0], [2, 1]])
    >>> right = np.array([[0, 1], [1, 2], [2, 1]])
    >>> switched_sides(left, right, pillar), switched_sides(left, left, pillar)
    (True, False)
    >>> switched_sides(left, right, np.zeros((0, 2), dtype=int)) is None
    True
    """
    if len(obstacle) == 0:
        return None
    blocked = {tuple(c) for c in np.asarray(obstacle).tolist()}
    if any(tuple(c) in blocked for c in np.asarray(old).tolist()):
        return None
    loop = np.concatenate([old, new[::-1]])
    return winding_number(loop, anchor(obstacle)) != 0


def oscillations(switch_ticks: Sequence[int], window: int) -> int:
    """Switches back within ``window`` ticks of the switch before, round one obstacle.

    >>> oscillations([3, 5, 40], window=10)
    1
    """
    ticks = np.asarray(switch_ticks)
    return int(np.count_nonzero(np.diff(ticks) <= window))
