"""Shortcut-and-arcs smoothing: an any-angle shortcut of the cell path with circular corners.

The curve is built in two steps, each checked exactly against the grid:

1. **Shortcut.** From the start, the polyline jumps to the furthest cell centre along the path
   that it can see in a straight line, from there to the furthest one that it sees, and so on;
   then it drops every vertex whose two neighbours see each other. A line is accepted only if it is
   free under the movement model's corner rule (:func:`planners.geometry.traversal.segment_is_free`)
   and its exact clearance (:func:`planners.geometry.clearance.outside_clearance`, the parts in the
   start and goal cells left out) is at least the cell path's own least clearance. The cell path's
   own moves always pass, so the shortcut exists; its vertices are cell centres of the path in
   order, so it turns no more than the cell path does (the turning of an inscribed polygon
   never exceeds the polygon's).
2. **Arcs.** Each corner of the shortcut is replaced by the circular arc tangent to its two
   lines, of radius ``R`` as large as the lines allow (each line shared half-and-half by its two
   corners, the first and last lines wholly by their one corner). An arc that collides or comes
   closer to an obstacle than the cell path does is shrunk: ``R`` halves until it passes or falls
   below ``min_turn_radius``, then ``min_turn_radius`` itself is tried, then halving goes on down
   to a sharp corner, which is always valid (it is the shortcut). A corner that ends with
   ``R < min_turn_radius`` is a *radius exception* and is counted. Shrinking a corner only
   moves its arc towards its own corner point (the arcs of one corner are homothetic about it),
   so a repair never reaches another corner and never makes a loop.

An arc turns through exactly its corner's angle and the straight parts turn not at all, so the
curve's total turning equals the shortcut's; sampled, it can only be less (an inscribed polygon
again). The curvature is ``1 / R`` on the arcs and 0 on the lines: the curve is G¹ (tangent
continuous), with curvature steps at the tangent points; it is not a spline, so no C² claim is
made. A final pass checks that the curve does not cross itself; where it does (only
possible where the path runs back close to itself), the arcs involved become sharp corners, and
if the shortcut's lines themselves cross, the cells between their ends are kept as vertices.

The curve is delivered sampled: every line and every arc divided into equal parts no longer than
``step`` cells (0.1, the metrics' step), the tangent points included. Every piece of that
polyline is checked exactly, for collisions and for clearance, before it is returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planners.geometry.clearance import outside_clearance, polyline_clearance
from planners.geometry.traversal import segment_is_free
from planners.kernels.jit import jit_allocating

DEFAULT_MIN_TURN_RADIUS_CELLS = 0.5
# Clearance comparisons allow this much floating-point noise (cells).
_CLEARANCE_EPS = 1e-9
# Halving the radius stops below this fraction of the largest radius; the corner is then sharp.
_SMALLEST_FRACTION = 1.0 / 1024.0
# Points closer than this (cells) are one point.
_SAME_POINT = 1e-9


@dataclass(frozen=True)
class ArcSmoothing:
    """The result of :func:`smooth_shortcut_arcs`.

    Attributes
    ----------
    points : ndarray of float, shape (N, 2)
        The sampled curve in cell units, from the start cell's centre to the goal cell's centre.
    shortcut : ndarray of int, shape (M,)
        Indices into the cell path of the shortcut's vertices (strictly increasing, first 0,
        last the goal's).
    radii : ndarray of float, shape (M,)
        Each shortcut vertex's arc radius in cells (0 at the ends and at sharp corners).
    radius_exceptions : int
        Corners whose arc is tighter than ``min_turn_radius`` (straight-through vertices, which
        do not turn, are not corners).
    repairs : int
        Radius reductions, arcs made sharp and cell ranges kept to make the curve valid.
    """

    points: np.ndarray
    shortcut: np.ndarray
    radii: np.ndarray
    radius_exceptions: int
    repairs: int


def smooth_shortcut_arcs(
    occupancy: np.ndarray,
    cells,
    *,
    corner_cutting: bool = False,
    keep_clearance: bool = True,
    min_turn_radius: float = DEFAULT_MIN_TURN_RADIUS_CELLS,
    step: float = 0.1,
) -> ArcSmoothing:
    """Smooth a valid cell path into a shortcut with circular corners (see the module docstring).

    Parameters
    ----------
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = blocked; the path's cells must be free and its moves legal.
    cells : array_like of int, shape (N, 2)
        The path as ``(x, y)`` cells, start first.
    corner_cutting : bool
        The movement model's corner rule (``True`` only for ``"8-corner-cutting"``).
    keep_clearance : bool
        Never come closer to an obstacle than the cell path does (away from the start and goal
        cells); ``False`` checks collisions only.
    min_turn_radius : float
        The smallest arc radius, in cells, that counts as keeping the curvature bound.
    step : float
        Largest distance between consecutive output points, in cells.

    Examples
    --------
    >>> occ = np.zeros((3, 3), dtype=bool)
    >>> s = smooth_shortcut_arcs(occ, [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2)])
    >>> s.points[0].tolist(), s.points[-1].tolist(), s.shortcut.tolist(), s.radius_exceptions
    ([0.5, 0.5], [2.5, 2.5], [0, 4], 0)
    """
    for name, value in (("step", step), ("min_turn_radius", min_turn_radius)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number of cells, got {value!r}")
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if len(cells) == 0:
        raise ValueError("cannot smooth an empty path")
    occ = np.ascontiguousarray(occupancy, dtype=np.bool_)
    points, shortcut, radii, exceptions, repairs = _smooth(
        occ,
        np.ascontiguousarray(cells),
        bool(corner_cutting),
        bool(keep_clearance),
        float(min_turn_radius),
        float(step),
    )
    return ArcSmoothing(points, shortcut, radii, int(exceptions), int(repairs))


@jit_allocating
def _line_ok(occ, x0, y0, x1, y1, corner_cutting, floor, start_cell, goal_cell):
    """A straight piece is exactly free and keeps the clearance floor (away from the ends)."""
    if floor > 0.0:
        stop = floor - _CLEARANCE_EPS
        if outside_clearance(occ, x0, y0, x1, y1, start_cell, goal_cell, floor, stop) < stop:
            return False
    return segment_is_free(occ, x0, y0, x1, y1, corner_cutting)


@jit_allocating
def _shortcut(occ, centres, corner_cutting, floor, start_cell, goal_cell, pinned):
    """Line-of-sight shortcut: from each vertex, the furthest later centre it sees (never past a
    pinned cell, which is always a vertex); then vertices whose neighbours see each other are
    dropped."""
    n = centres.shape[0]
    out = np.empty(n, dtype=np.int64)
    out[0] = 0
    m, a = 1, 0
    while a < n - 1:
        last = a + 1
        while last < n - 1 and not pinned[last]:
            last += 1
        b = last
        # furthest first: the lines are checked from the anchor outward, so most fail early
        while b > a + 1 and not _line_ok(
            occ,
            centres[a, 0],
            centres[a, 1],
            centres[b, 0],
            centres[b, 1],
            corner_cutting,
            floor,
            start_cell,
            goal_cell,
        ):
            b -= 1
        out[m] = b
        m += 1
        a = b
    changed = True
    while changed:
        changed = False
        k = 1
        while k < m - 1:
            p, q = out[k - 1], out[k + 1]
            if not pinned[out[k]] and _line_ok(
                occ,
                centres[p, 0],
                centres[p, 1],
                centres[q, 0],
                centres[q, 1],
                corner_cutting,
                floor,
                start_cell,
                goal_cell,
            ):
                out[k : m - 1] = out[k + 1 : m]
                m -= 1
                changed = True
            else:
                k += 1
    return out[:m]


@jit_allocating
def _corner(vertices, k):
    """Unit directions in and out of vertex ``k``, its turning angle and turn sign."""
    ux, uy = vertices[k, 0] - vertices[k - 1, 0], vertices[k, 1] - vertices[k - 1, 1]
    vx, vy = vertices[k + 1, 0] - vertices[k, 0], vertices[k + 1, 1] - vertices[k, 1]
    lu, lv = math.hypot(ux, uy), math.hypot(vx, vy)
    ux, uy, vx, vy = ux / lu, uy / lu, vx / lv, vy / lv
    cross = ux * vy - uy * vx
    angle = math.atan2(abs(cross), ux * vx + uy * vy)
    return ux, uy, vx, vy, lu, lv, angle, 1.0 if cross >= 0.0 else -1.0


@jit_allocating
def _arc_points(vertices, k, radius, step):
    """The polygon that circumscribes the arc of ``radius`` at vertex ``k``: the first tangent
    point, the vertices, the second tangent point; the corner vertex alone when the radius is 0.

    The polygon's ``n`` sides are tangent to the arc at equal angles, its two end sides lie on
    the corner's lines, and each side is at most ``step / 2`` long. It never enters the arc's
    disc (so it is never nearer an obstacle inside the turn than the arc), it turns through the
    corner's angle exactly, and its Menger curvature is ``cos(Δφ / 2) / R < 1 / R``.
    """
    if radius <= 0.0:
        out = np.empty((1, 2))
        out[0, 0], out[0, 1] = vertices[k, 0], vertices[k, 1]
        return out
    ux, uy, vx, vy, _, _, angle, sign = _corner(vertices, k)
    tangent = radius * math.tan(0.5 * angle)
    px, py = vertices[k, 0], vertices[k, 1]
    t1x, t1y = px - tangent * ux, py - tangent * uy
    # the centre lies a radius to the inside of the incoming line, at the first tangent point
    cx, cy = t1x - sign * radius * uy, t1y + sign * radius * ux
    sides = max(1, math.ceil(angle / (2.0 * math.atan(step / (4.0 * radius))) - 1e-9))
    half = 0.5 * angle / sides
    corner_radius = radius / math.cos(half)  # the polygon's vertices lie on this circle
    phi0 = math.atan2(t1y - cy, t1x - cx)
    out = np.empty((sides + 2, 2))
    out[0, 0], out[0, 1] = t1x, t1y
    for i in range(sides):
        phi = phi0 + sign * (2 * i + 1) * half
        out[i + 1, 0] = cx + corner_radius * math.cos(phi)
        out[i + 1, 1] = cy + corner_radius * math.sin(phi)
    out[sides + 1, 0], out[sides + 1, 1] = px + tangent * vx, py + tangent * vy
    return out


@jit_allocating
def _piece_ok(occ, pts, corner_cutting, floor, start_cell, goal_cell):
    """Every piece of a sampled arc passes :func:`_line_ok`; the middle ones, which come
    nearest the inside of the corner, are checked first."""
    n = pts.shape[0] - 1
    for j in range(n):
        i = (n // 2 + (j + 1) // 2) if j % 2 == 0 else (n // 2 - (j + 1) // 2)
        if not _line_ok(
            occ,
            pts[i, 0],
            pts[i, 1],
            pts[i + 1, 0],
            pts[i + 1, 1],
            corner_cutting,
            floor,
            start_cell,
            goal_cell,
        ):
            return False
    return True


@jit_allocating
def _largest_radius(vertices, k, step):
    """The radius whose tangent points use the corner's share of both lines, less a quarter
    step at each end: the lines between polygons then have room for pieces at least as long as
    the polygons' sides, which keeps the Menger curvature where they meet below ``1 / R``."""
    _, _, _, _, lu, lv, angle, _ = _corner(vertices, k)
    last = vertices.shape[0] - 1
    share = min(lu * (1.0 if k == 1 else 0.5), lv * (1.0 if k + 1 == last else 0.5))
    share -= 0.25 * step
    if angle < 1e-12 or angle > math.pi - 1e-9 or share <= 0.0:
        return 0.0  # straight through (no corner) or an exact reversal (no tangent circle)
    return share / math.tan(0.5 * angle)


@jit_allocating
def _fit_radius(occ, vertices, k, min_radius, step, corner_cutting, floor, start_cell, goal_cell):
    """The first radius of the shrinking sequence whose arc is valid, and the shrinks it took."""
    largest = _largest_radius(vertices, k, step)
    if largest <= 0.0:
        return 0.0, 0
    radius, shrinks, tried_min = largest, 0, largest <= min_radius
    while radius >= largest * _SMALLEST_FRACTION:
        arc = _arc_points(vertices, k, radius, step)
        if _piece_ok(occ, arc, corner_cutting, floor, start_cell, goal_cell):
            return radius, shrinks
        shrinks += 1
        half = 0.5 * radius
        if not tried_min and half < min_radius:
            radius, tried_min = min_radius, True
        else:
            radius = half
    return 0.0, shrinks


@jit_allocating
def _line_points(occ, ax, ay, bx, by, step, shortest, corner_cutting):
    """The line from ``a`` to ``b`` in equal parts (``a`` left out), each exactly free, no
    longer than ``step`` and, where the line is long enough, no shorter than ``shortest`` (the
    sides of the polygons it joins).

    The line is free, but with corner cutting it may touch a blocked square at one point, and a
    sample placed exactly there would lie in that square's cell: one more part moves every
    sample.
    """
    length = math.hypot(bx - ax, by - ay)
    parts = max(1, math.ceil(length / step - 1e-9))
    if shortest > 0.0 and length / parts < shortest:
        parts = max(1, math.floor(length / shortest))
    for extra in range(8):
        count = parts + extra
        line = np.empty((count, 2))
        for i in range(1, count + 1):
            line[i - 1, 0] = ax + (bx - ax) * (i / count)
            line[i - 1, 1] = ay + (by - ay) * (i / count)
        line[count - 1, 0], line[count - 1, 1] = bx, by
        ok = segment_is_free(occ, ax, ay, line[0, 0], line[0, 1], corner_cutting)
        for i in range(count - 1):
            if not ok:
                break
            ok = segment_is_free(
                occ, line[i, 0], line[i, 1], line[i + 1, 0], line[i + 1, 1], corner_cutting
            )
        if ok:
            break
    return line


@jit_allocating
def _outline(vertices, radii, step):
    """The curve's corner points: the start, each corner's polygon vertices (its tangent points
    left out, being on the lines) or the corner itself, and the goal; the lines between them are
    straight. For each point: the corner whose polygon it belongs to (-1: none), the shortcut
    line it lies on or after, and its polygon's side length (0 outside polygons)."""
    m = vertices.shape[0]
    out = np.empty((m + int(np.sum(radii > 0.0)) * (8 + int(math.pi * radii.max() / step)), 2))
    owner = np.empty(out.shape[0], dtype=np.int64)
    line = np.empty(out.shape[0], dtype=np.int64)
    side = np.zeros(out.shape[0])
    out[0], owner[0], line[0] = vertices[0], -1, 0
    count = 1
    for k in range(1, m):
        length = 0.0
        if k < m - 1 and radii[k] > 0.0:
            polygon = _arc_points(vertices, k, radii[k], step)
            length = 2.0 * math.hypot(polygon[1, 0] - polygon[0, 0], polygon[1, 1] - polygon[0, 1])
            polygon = polygon[1 : polygon.shape[0] - 1]
            who = k
        else:
            polygon = vertices[k : k + 1]
            who = -1
        if count + polygon.shape[0] > out.shape[0]:  # room for long arcs
            grown = np.empty((2 * (count + polygon.shape[0]), 2))
            grown[:count] = out[:count]
            out = grown
            owner = np.concatenate((owner[:count], np.empty(grown.shape[0] - count, np.int64)))
            line = np.concatenate((line[:count], np.empty(grown.shape[0] - count, np.int64)))
            side = np.concatenate((side[:count], np.zeros(grown.shape[0] - count)))
        first = 0
        if math.hypot(polygon[0, 0] - out[count - 1, 0], polygon[0, 1] - out[count - 1, 1]) <= (
            _SAME_POINT
        ):
            # points that meet (or meet an end) differ by rounding: one point, not a sliver of a
            # piece with a random heading; the end itself wins
            if k == m - 1:
                out[count - 1] = polygon[0]
            first = 1
        for i in range(first, polygon.shape[0]):
            out[count], owner[count], line[count], side[count] = polygon[i], who, k - 1, length
            count += 1
        if who >= 0:
            line[count - 1] = k  # the polygon ends on the next line
    return out[:count], owner[:count], line[:count], side[:count]


@jit_allocating
def _subdivide(occ, outline, owner, side, step, corner_cutting):
    """The sampled curve: the outline with its lines cut into equal parts (polygon sides are
    short already)."""
    pieces = [outline[0:1].copy()]
    for p in range(outline.shape[0] - 1):
        a, b = outline[p], outline[p + 1]
        if owner[p] >= 0 and owner[p] == owner[p + 1]:
            pieces.append(outline[p + 1 : p + 2].copy())
        else:
            shortest = max(side[p], side[p + 1])
            pieces.append(_line_points(occ, a[0], a[1], b[0], b[1], step, shortest, corner_cutting))
    total = 0
    for c in pieces:
        total += c.shape[0]
    points = np.empty((total, 2))
    at = 0
    for c in pieces:
        points[at : at + c.shape[0]] = c
        at += c.shape[0]
    return points


@jit_allocating
def _orient(ax, ay, bx, by, cx, cy):
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return 0 if v == 0.0 else (1 if v > 0.0 else -1)


@jit_allocating
def _on_box(ax, ay, bx, by, px, py):
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@jit_allocating
def _segments_meet(p, i, j):
    """Whether the pieces ``p[i]–p[i+1]`` and ``p[j]–p[j+1]`` share a point (touching counts)."""
    ax, ay, bx, by = p[i, 0], p[i, 1], p[i + 1, 0], p[i + 1, 1]
    cx, cy, dx, dy = p[j, 0], p[j, 1], p[j + 1, 0], p[j + 1, 1]
    o1, o2 = _orient(ax, ay, bx, by, cx, cy), _orient(ax, ay, bx, by, dx, dy)
    o3, o4 = _orient(cx, cy, dx, dy, ax, ay), _orient(cx, cy, dx, dy, bx, by)
    if o1 != o2 and o3 != o4:
        return True
    return (
        (o1 == 0 and _on_box(ax, ay, bx, by, cx, cy))
        or (o2 == 0 and _on_box(ax, ay, bx, by, dx, dy))
        or (o3 == 0 and _on_box(cx, cy, dx, dy, ax, ay))
        or (o4 == 0 and _on_box(cx, cy, dx, dy, bx, by))
    )


@jit_allocating
def _buckets(points, i, x0, y0, w, size):
    """The hashed buckets of the unit cells that piece ``i`` passes through (column by column,
    with a hair of margin, so that two pieces that share a point always share a bucket)."""
    ax, ay, bx, by = points[i, 0], points[i, 1], points[i + 1, 0], points[i + 1, 1]
    dx, dy = bx - ax, by - ay
    c_lo = math.floor(min(ax, bx) - 1e-9)
    c_hi = math.floor(max(ax, bx) + 1e-9)
    out = []
    for cx in range(c_lo, c_hi + 1):
        if dx == 0.0:
            ya, yb = ay, by
        else:
            ta = min(max((cx - ax) / dx, 0.0), 1.0)
            tb = min(max((cx + 1.0 - ax) / dx, 0.0), 1.0)
            ya, yb = ay + ta * dy, ay + tb * dy
        for cy in range(math.floor(min(ya, yb) - 1e-9), math.floor(max(ya, yb) + 1e-9) + 1):
            out.append(((cy - y0) * w + (cx - x0)) % size)
    return out


@jit_allocating
def first_crossing(points):
    """A pair ``(i, j)``, ``j > i + 1``, of pieces of the polyline that meet (the one with the
    smallest ``i``, then ``j``), or ``(-1, -1)`` if it is simple.

    Pieces are put in buckets by the unit cells they pass through (hashed into about twice as
    many buckets as pieces), and only pieces sharing a bucket are compared.
    """
    n = points.shape[0] - 1
    if n < 3:
        return -1, -1
    x0, y0 = math.floor(points[:, 0].min()) - 1, math.floor(points[:, 1].min()) - 1
    w = int(math.floor(points[:, 0].max()) - x0) + 2
    size = 2 * n + 1
    start = np.zeros(size + 1, dtype=np.int64)
    for i in range(n):
        for b in _buckets(points, i, x0, y0, w, size):
            start[b + 1] += 1
    for b in range(size):
        start[b + 1] += start[b]
    fill = start[:-1].copy()
    members = np.empty(start[size], dtype=np.int64)
    for i in range(n):
        for b in _buckets(points, i, x0, y0, w, size):
            members[fill[b]] = i
            fill[b] += 1
    best_i, best_j = -1, -1
    for b in range(size):
        for u in range(start[b], start[b + 1]):
            for v in range(u + 1, start[b + 1]):
                i, j = min(members[u], members[v]), max(members[u], members[v])
                if j > i + 1 and _segments_meet(points, i, j):
                    if best_i < 0 or i < best_i or (i == best_i and j < best_j):
                        best_i, best_j = i, j
    return best_i, best_j


@jit_allocating
def _smooth(occ, cells, corner_cutting, keep_clearance, min_radius, step):
    n = cells.shape[0]
    centres = cells.astype(np.float64) + 0.5
    start_cell, goal_cell = cells[0], cells[n - 1]
    floor = -1.0
    if keep_clearance:
        floor = polyline_clearance(occ, centres, start_cell, goal_cell)
        if floor == math.inf:
            floor = -1.0  # the path never leaves its end cells: nothing to keep
    pinned = np.zeros(n, dtype=np.bool_)
    repairs = 0
    while True:
        shortcut = _shortcut(occ, centres, corner_cutting, floor, start_cell, goal_cell, pinned)
        vertices = centres[shortcut]
        m = vertices.shape[0]
        radii = np.zeros(m)
        for k in range(1, m - 1):
            radii[k], shrinks = _fit_radius(
                occ, vertices, k, min_radius, step, corner_cutting, floor, start_cell, goal_cell
            )
            repairs += shrinks
        while True:
            outline, arc_owner, line_owner, side = _outline(vertices, radii, step)
            i, j = first_crossing(outline)
            if i < 0:
                break
            # make the arcs at the crossing sharp; if both pieces are lines, keep the cells
            sharpened = False
            for p in (i, i + 1, j, j + 1):
                k = arc_owner[p]
                if k > 0 and radii[k] > 0.0:
                    radii[k] = 0.0
                    sharpened = True
            if not sharpened:
                break
            repairs += 1
        if i < 0:
            break
        # the shortcut's own lines cross: keep every cell of the two lines as a vertex
        grew = False
        for p in (i, j):
            line = line_owner[p + 1]
            for c in range(shortcut[line], shortcut[line + 1] + 1):
                if not pinned[c]:
                    pinned[c] = True
                    grew = True
        if not grew:
            break  # the cell path itself crosses: nothing left to keep
        repairs += 1
    points = _subdivide(occ, outline, arc_owner, side, step, corner_cutting)
    exceptions = 0
    for k in range(1, m - 1):
        if _largest_radius(vertices, k, step) > 0.0 and radii[k] < min_radius:
            exceptions += 1
    return points, shortcut, radii, exceptions, repairs
