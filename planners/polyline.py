"""Resampling polylines and their curvature, shared by the smoothers and the path metrics."""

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


def menger_curvatures(points) -> np.ndarray:
    """The Menger curvature (1 / radius of the circle through three consecutive points) at each
    interior point of a polyline, in 1/cell; 0 where two of the three points coincide.

    Examples
    --------
    >>> menger_curvatures([(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]).round(6).tolist()
    [1.0]
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    a, b, c = pts[:-2], pts[1:-1], pts[2:]
    ab, bc, ca = (np.hypot(*(q - p).T) for p, q in ((a, b), (b, c), (c, a)))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    denom = ab * bc * ca
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denom > 0, 2.0 * cross / denom, 0.0)


def polyline_length(points) -> float:
    """The Euclidean length of the polyline through ``points``.

    >>> polyline_length([(0, 0), (3, 4), (3, 5)])
    6.0
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())
