"""Resampling polylines and their curvature, shared by the smoothers and the path metrics.

Two kinds of resampling: :func:`resample` keeps every vertex and divides each piece (what a
smoother needs, whose vertices matter), :func:`uniform_samples` forgets the vertices and spaces
the samples equally along the whole path (what a measurement needs, so that the same curve
given with other vertices measures the same). :func:`turns` and :func:`bends` read the
heading changes of the polyline itself, which inserting or removing points on its straight pieces
does not change.
"""

from __future__ import annotations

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
    delta = np.diff(pts, axis=0)
    # the tolerance keeps a piece of exactly ``step`` (give or take rounding) in one part
    parts = np.ceil(np.hypot(delta[:, 0], delta[:, 1]) / step - 1e-9)
    counts = np.maximum(parts, 1).astype(np.int64)
    piece = np.repeat(np.arange(len(delta)), counts)
    ends = np.cumsum(counts)
    # piece i's points at k / count for k = 1 .. count, the last exactly 1 (as np.linspace)
    k = np.arange(1, ends[-1] + 1) - np.repeat(ends - counts, counts)
    t = k * (1.0 / counts)[piece]
    t[ends - 1] = 1.0
    out = np.empty((ends[-1] + 1, 2))
    out[0] = pts[0]
    out[1:] = pts[:-1][piece] + t[:, None] * delta[piece]
    return out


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


# Arc-length tolerance (cells): rounding of cumulative lengths, not geometry, below this.
ARC_EPS = 1e-9
# Heading changes up to this (radians) are rounding, not corners: a point put on a straight
# piece is off it by ~1e-16 of its coordinates, which turns the heading by that over the length
# of the shorter piece it makes (1e-6 rad for pieces down to ~1e-9 cell).
TURN_EPS = 1e-6


def uniform_samples(points, step: float) -> np.ndarray:
    """Points equally spaced along the polyline, at most ``step`` apart, whatever its vertices.

    The path of length ``L`` is cut into ``n = ⌈L / step⌉`` equal parts and sampled at the
    middle of each, so the samples depend only on the curve (and its direction), not on how
    many points describe it; their mean of a quantity is the midpoint rule for its average
    along the path. A path of length 0 gives its first point.

    Parameters
    ----------
    points : array_like of float, shape (N, 2)
        The polyline's vertices, N ≥ 1.
    step : float
        The largest spacing, ``> 0``.

    Returns
    -------
    numpy.ndarray of float, shape (n, 2)

    Examples
    --------
    >>> uniform_samples([(0.0, 0.0), (1.0, 0.0)], 0.5).tolist()
    [[0.25, 0.0], [0.75, 0.0]]
    >>> uniform_samples([(0.0, 0.0), (0.5, 0.0), (1.0, 0.0)], 0.5).tolist()  # same curve
    [[0.25, 0.0], [0.75, 0.0]]
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    lengths = np.hypot(*np.diff(pts, axis=0).T)
    total = float(lengths.sum())
    if total <= 0.0:
        return pts[:1].copy()
    count = max(1, math.ceil(total / step - ARC_EPS))
    at = (np.arange(count) + 0.5) * (total / count)
    ends = np.cumsum(lengths)
    # the piece holding each sample; a zero-length piece never does (side="right")
    piece = np.minimum(np.searchsorted(ends, at, side="right"), len(lengths) - 1)
    start = ends[piece] - lengths[piece]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(lengths[piece] > 0, (at - start) / lengths[piece], 0.0)
    t = np.clip(t, 0.0, 1.0)[:, None]
    return pts[piece] + t * (pts[piece + 1] - pts[piece])


def _wrap(angle):
    """Angles wrapped to [-π, π)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


def _pieces(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Which pieces have a positive length, those pieces' lengths and headings, and which
    consecutive pairs of them meet at a corner (a heading change above :data:`TURN_EPS`)."""
    steps = np.diff(pts, axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1])
    moving = lengths > 0
    heading = np.arctan2(steps[moving, 1], steps[moving, 0])
    return moving, lengths[moving], heading, np.abs(_wrap(np.diff(heading))) > TURN_EPS


def turns(points) -> tuple[np.ndarray, np.ndarray]:
    """The heading change at each corner of a polyline and where along it the corner lies.

    Zero-length pieces are dropped first, so a repeated point is no corner, and so are heading
    changes of at most :data:`TURN_EPS`, so a point on a straight piece is none either.

    Parameters
    ----------
    points : array_like of float, shape (N, 2)
        The polyline's vertices.

    Returns
    -------
    angles : numpy.ndarray of float
        The absolute heading change at each corner, in radians (``TURN_EPS`` to π).
    at : numpy.ndarray of float
        Each corner's arc length from the first point, in cells.

    Examples
    --------
    >>> angles, at = turns([(0.0, 0.0), (2.0, 0.0), (2.0, 0.0), (2.0, 1.0)])
    >>> angles.round(4).tolist(), at.tolist()
    ([1.5708], [2.0])
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    _, lengths, heading, corner = _pieces(pts)
    change = np.abs(_wrap(np.diff(heading)))
    return change[corner], np.cumsum(lengths)[:-1][corner]


def bends(points) -> tuple[np.ndarray, np.ndarray]:
    """The polyline reduced to its ends and its corners (those of :func:`turns`), and the signed
    heading change at each corner.

    The changes are taken on the reduced polyline, so points on its straight pieces (dropped)
    cannot change them, not even by rounding.

    Parameters
    ----------
    points : array_like of float, shape (N, 2)
        The polyline's vertices.

    Returns
    -------
    vertices : numpy.ndarray of float, shape (M + 2, 2)
        The first point, the M corners in order, the last point (one point if N ≤ 1).
    turn : numpy.ndarray of float, shape (M,)
        The heading change at each corner, in radians, positive to the left (counterclockwise).

    Examples
    --------
    >>> vertices, turn = bends([(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 0.0), (2.0, -1.0)])
    >>> vertices.tolist(), turn.round(4).tolist()
    ([[0.0, 0.0], [2.0, 0.0], [2.0, -1.0]], [-1.5708])
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) < 2:
        return pts.copy(), np.zeros(0)
    moving, _, _, corner = _pieces(pts)
    # the corner between two moving pieces is the start of the second
    vertices = np.concatenate([pts[:1], pts[:-1][moving][1:][corner], pts[-1:]])
    steps = np.diff(vertices, axis=0)
    return vertices, _wrap(np.diff(np.arctan2(steps[:, 1], steps[:, 0])))


def polyline_length(points) -> float:
    """The Euclidean length of the polyline through ``points``.

    >>> polyline_length([(0, 0), (3, 4), (3, 5)])
    6.0
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())
