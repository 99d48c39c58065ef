"""Resampling polylines, shared by the smoother and the path metrics."""

from __future__ import annotations

import itertools
import math

import numpy as np


def resample(points, step: float) -> np.ndarray:
    """The polyline through ``points`` with points added so that none are more than ``step`` apart.

    Every original point is kept, in order; each piece is divided into equal parts.

    Examples
    --------
    >>> resample([(0.0, 0.0), (1.0, 0.0)], 0.5).tolist()
    [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]]
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) < 2:
        return pts.copy()
    pieces = [pts[:1]]
    for a, b in itertools.pairwise(pts):
        # the tolerance keeps a piece of exactly ``step`` (give or take rounding) in one part
        count = max(1, math.ceil(float(np.hypot(*(b - a))) / step - 1e-9))
        t = np.linspace(0.0, 1.0, count + 1)[1:, None]
        pieces.append(a + t * (b - a))
    return np.concatenate(pieces)
