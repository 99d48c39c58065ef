"""The discrete Fréchet distance between two polylines (Eiter & Mannila 1994).

The distance is the least, over every monotone walk that moves along one curve, the other or
both at each step from the first points to the last, of the largest distance between the two
points at any step: how far apart two paths are as shapes, whatever their lengths. A dynamic
programme over the ``n × m`` pairs of points, one row kept at a time.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _frechet(p: np.ndarray, q: np.ndarray) -> float:
    n, m = p.shape[0], q.shape[0]
    prev = np.empty(m)  # the coupling distances of p[: i] against every prefix of q
    cur = np.empty(m)
    for i in range(n):
        for j in range(m):
            d = np.hypot(p[i, 0] - q[j, 0], p[i, 1] - q[j, 1])
            if i == 0 and j == 0:
                cur[j] = d
            elif i == 0:
                cur[j] = max(cur[j - 1], d)
            elif j == 0:
                cur[j] = max(prev[0], d)
            else:
                cur[j] = max(min(prev[j], prev[j - 1], cur[j - 1]), d)
        prev, cur = cur, prev
    return prev[m - 1]


def frechet(p, q) -> float:
    """The discrete Fréchet distance between point sequences ``p`` and ``q`` (shape (n, 2)).

    Parameters
    ----------
    p, q : array_like of float, shape (n, 2) and (m, 2)
        The points, in any unit (the distance is in the same one); neither empty.

    Returns
    -------
    float

    Examples
    --------
    >>> frechet([(0, 0), (1, 0), (2, 0)], [(0, 1), (2, 1)])
    1.4142135623730951
    >>> frechet([(0, 0), (3, 4)], [(0, 0), (3, 4)])
    0.0
    """
    a = np.ascontiguousarray(p, dtype=np.float64).reshape(-1, 2)
    b = np.ascontiguousarray(q, dtype=np.float64).reshape(-1, 2)
    if not len(a) or not len(b):
        raise ValueError("the Fréchet distance needs two non-empty point sequences")
    return float(_frechet(a, b))
