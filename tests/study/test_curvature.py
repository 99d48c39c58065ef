"""The maximum curvature metric against circles: an arc of radius R sampled by any polyline that
resolves it reads 1/R, a corner reads more than any arc of radius 0.25 cell or more."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from maps import GridMap
from study.metrics import (
    MAX_ARC_GAP_RAD,
    METRIC_TOLERANCE,
    SAMPLE_STEP_CELLS,
    max_curvature,
    path_metrics,
)
from tests.study.test_metrics import densify

RADII = [0.25, 0.5, 1.0, 3.0, 10.0]
ANGLES = [math.pi / 4, math.pi / 2, math.pi, 2 * math.pi]
ANGLE_IDS = ["45deg", "90deg", "180deg", "360deg"]
# vertex spacings (chords, cells); the coarsest that resolves an arc of radius R is 0.52 R
SPACINGS = [0.01, 0.05, 0.2, 1.0, 4.0]
# The docstring's tolerance: the rounding of the vertices magnified by the circle through three
# close points, below 1e-9 relative for spacings of 0.01 cell or more on these radii.
EXACT = 1e-9
# the coarsest chord the tests use, a vertex every 2 arcsin(1/4) = 29.0° of the arc
COARSEST = 0.5


def resolving(radius):
    """The spacings of ``SPACINGS`` that resolve an arc of ``radius``, and the coarsest."""
    return [s for s in SPACINGS if s < COARSEST * radius] + [COARSEST * radius]


CASES = [(r, s) for r in RADII for s in resolving(r)]
CASE_IDS = [f"R{r}-every{s:g}" for r, s in CASES]
# irregular gaps go down to a fifth of the largest or so: keep them about 0.01 cell or more
IRREGULAR = [(r, s) for r, s in CASES if s >= 0.05]
IRREGULAR_IDS = [f"R{r}-every{s:g}" for r, s in IRREGULAR]


def corner_reading(turn):
    return 2 * math.sin(turn / 2) / SAMPLE_STEP_CELLS


def on_circle(radius, at, centre=(3.0, -1.5)):
    """The points of the circle at the angles ``at``."""
    return np.asarray(centre) + radius * np.stack([np.cos(at), np.sin(at)], axis=1)


def regular_angles(radius, angle, spacing):
    """Angles from 0 to ``angle`` whose points on the circle are at most ``spacing`` apart, with
    at least two strictly inside the arc."""
    gap = 2 * math.asin(spacing / (2 * radius))
    return np.linspace(0.0, angle, max(4, math.ceil(angle / gap) + 1))


def irregular_angles(rng, radius, angle, spacing):
    """Angles from 0 to ``angle``, the gaps between them drawn from [1, 3] (up to three-fold
    apart), whose points on the circle are at most ``spacing`` apart."""
    count = max(3, math.ceil(3 * angle / (2 * math.asin(spacing / (2 * radius)))))
    gaps = rng.uniform(1.0, 3.0, count)  # each at most 3 / count of the whole
    return np.concatenate([[0.0], np.cumsum(gaps) / gaps.sum() * angle])


def largest_gap(points, radius):
    """The most of the circle between two consecutive points of it, in radians."""
    chords = np.hypot(*np.diff(points, axis=0).T)
    return 2 * np.arcsin(chords.max() / (2 * radius))


def tangent_straights(radius, angle, count, before, after):
    """An arc from angle 0 to ``angle`` round the origin with ``count`` vertices, between
    tangent straights."""
    arc = on_circle(radius, np.linspace(0.0, angle, count), centre=(0.0, 0.0))
    start = arc[0] + (0.0, -before)  # the tangent at angle 0 is +y
    end = arc[-1] + after * np.array([-math.sin(angle), math.cos(angle)])
    return np.concatenate([[start], arc, [end]])


@pytest.mark.parametrize(("radius", "spacing"), CASES, ids=CASE_IDS)
@pytest.mark.parametrize("angle", ANGLES, ids=ANGLE_IDS)
def test_an_arc_reads_one_over_its_radius_at_any_regular_spacing(radius, spacing, angle):
    pts = on_circle(radius, regular_angles(radius, angle, spacing))
    assert max_curvature(pts) == pytest.approx(1 / radius, rel=EXACT)


@pytest.mark.parametrize(("radius", "spacing"), IRREGULAR, ids=IRREGULAR_IDS)
@pytest.mark.parametrize("angle", ANGLES, ids=ANGLE_IDS)
def test_an_arc_reads_one_over_its_radius_at_irregular_spacing(radius, spacing, angle):
    rng = np.random.default_rng(round(1000 * radius * spacing))
    pts = on_circle(radius, irregular_angles(rng, radius, angle, spacing))
    assert largest_gap(pts, radius) <= MAX_ARC_GAP_RAD  # the sampling resolves the arc
    assert max_curvature(pts) == pytest.approx(1 / radius, rel=EXACT)


@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("count", [4, 9, 100])
@pytest.mark.parametrize("straights", [(0.05, 0.05), (1.0, 3.0), (40.0, 0.3)])
def test_an_arc_between_tangent_straights_reads_one_over_its_radius(radius, count, straights):
    """The vertices where the arc meets its straights read less than 1/R, so the arc's inner
    vertices give the value, however long the straights."""
    for angle in ANGLES[:3]:
        if angle / (count - 1) >= MAX_ARC_GAP_RAD:
            # too coarse to resolve the arc (tested below); at exactly 30° rounding decides
            continue
        pts = tangent_straights(radius, angle, count, *straights)
        assert max_curvature(pts) == pytest.approx(1 / radius, rel=EXACT)


def test_an_s_bend_and_a_rounded_rectangle_read_their_tightest_radius():
    """Arcs of several radii joined by tangent straights, turning either way or the same way."""
    first = tangent_straights(2.0, math.pi / 2, 30, 1.0, 0.0)  # ends heading -x at (0, 2)
    # then right, on a circle of radius 0.5 traversed clockwise from (-1, 2) to (-1.5, 2.5)
    second = on_circle(0.5, np.linspace(-math.pi / 2, -math.pi, 12), centre=(-1.0, 2.5))
    s_bend = np.concatenate([first, second, [second[-1] + (0.0, 2.0)]])
    assert max_curvature(s_bend) == pytest.approx(2.0, rel=EXACT)
    # the rectangle [-12, 12] × [-11, 11] with its corners rounded to radii 10, r, 3 and 1
    for tightest, reads in ((0.25, 4.0), (0.5, 2.0), (2.0, 1.0)):
        corners = [((12, 11), 10.0), ((-12, 11), tightest), ((-12, -11), 3.0), ((12, -11), 1.0)]
        arcs = []
        for k, (corner, radius) in enumerate(corners):
            centre = np.asarray(corner) - radius * np.sign(corner)
            at = np.linspace(0.0, math.pi / 2, 9) + k * math.pi / 2
            arcs.append(on_circle(radius, at, centre))
        rounded = np.concatenate([*arcs, arcs[0][:1]])
        assert max_curvature(rounded) == pytest.approx(reads, rel=EXACT)


@pytest.mark.parametrize("turn", [math.pi / 4, math.pi / 2, 3 * math.pi / 4])
@pytest.mark.parametrize("legs", [(0.01, 0.01), (1.0, 1.0), (0.2, 9.0), (50.0, 50.0)])
def test_a_sharp_corner_reads_more_than_any_resolved_arc(turn, legs):
    """A 45°, 90° or 135° corner reads 2 sin(φ/2) / step (7.65, 14.14, 18.48), above 4 =
    1 / 0.25 cell, whatever its legs."""
    pts = [(-legs[0], 0.0), (0.0, 0.0), (legs[1] * math.cos(turn), legs[1] * math.sin(turn))]
    reading = max_curvature(pts)
    assert reading > 4.0
    assert reading == pytest.approx(corner_reading(turn), rel=EXACT)


def test_a_sharp_corner_between_arcs_reads_as_a_corner():
    """Two finely sampled quarter circles of radius 2 meeting at a 45° kink."""
    first = on_circle(2.0, np.linspace(-math.pi / 2, 0.0, 40))  # ends heading +y
    kink = math.pi / 4
    second = on_circle(2.0, np.linspace(kink, kink + math.pi / 2, 40))
    second += first[-1] - second[0]  # starts heading 45° further left
    # the vertex there turns by the kink and half a gap of each arc's sampling
    gap = (math.pi / 2) / 39
    assert max_curvature(np.concatenate([first, second[1:]])) == pytest.approx(
        corner_reading(kink + gap), rel=EXACT
    )


def chamfered(turn, cut, leg):
    """A corner of ``turn`` cut by a piece ``cut`` long into two corners of half of it, with
    legs ``leg`` long."""
    half = turn / 2
    pts = [(-leg, 0.0), (0.0, 0.0), (cut * math.cos(half), cut * math.sin(half))]
    pts.append((pts[2][0] + leg * math.cos(turn), pts[2][1] + leg * math.sin(turn)))
    return pts


@pytest.mark.parametrize(
    "path",
    [
        [(0, 0), (2, 0), (1, 0), (3, 0)],  # two reversals in a row: collinear points
        [(0, 0), (2, 0), (1, 0.01), (3, -0.02)],  # two hairpins of about 179°
        [(0, 0), (3, 0), (0, 0.5), (3, 1.0)],  # a zig-zag of narrow turns
    ],
)
def test_consecutive_reversals_read_as_corners_not_as_an_arc(path):
    # Their turns have the same sign and their points lie on a line (a circle of curvature
    # 0): only the turn itself tells that no arc is resolved.
    assert max_curvature(path) > 19.0


@pytest.mark.parametrize("leg", [0.5, 5.0, 50.0])
def test_a_corner_cut_by_two_close_vertices_reads_as_two_corners(leg):
    """Each of the two vertices turns gently, but the circle through it and its neighbours puts
    the far leg's end more than 30° away: no arc, two corners of half the turn each."""
    assert max_curvature(chamfered(math.radians(50), 1e-3, leg)) == pytest.approx(
        corner_reading(math.radians(25)), rel=EXACT
    )
    assert max_curvature(chamfered(math.radians(50), 1e-3, leg)) > 4.0
    # the docstring's limit: a 45° corner so cut reads 3.90
    assert max_curvature(chamfered(math.pi / 4, 1e-3, leg)) == pytest.approx(3.9018, abs=1e-4)


def test_the_limits_of_resolution():
    """What the docstring says a polyline that does not resolve an arc reads."""
    # a vertex every 45° of a circle of radius 5: each is a corner, 2 sin 22.5° / 0.1
    coarse = on_circle(5.0, np.linspace(0.0, math.pi, 5))
    assert max_curvature(coarse) == pytest.approx(corner_reading(math.pi / 4), rel=EXACT)
    # one vertex inside an arc of radius 5 (three points): a lone vertex is a corner
    three = on_circle(5.0, np.linspace(0.0, math.pi / 4, 3))
    assert max_curvature(three) == pytest.approx(corner_reading(math.pi / 8), rel=EXACT)
    # two inner vertices are enough
    assert max_curvature(on_circle(5.0, np.linspace(0.0, math.pi / 4, 4))) == pytest.approx(0.2)
    # one gap of 40° among gaps of 10°: the two vertices beside it are corners of 25°
    at = np.radians([0, 10, 20, 60, 70, 80])
    assert max_curvature(on_circle(5.0, at)) == pytest.approx(
        corner_reading(math.radians(25)), rel=EXACT
    )
    # a lone 10° kink between straights reads 1.74; two 20° kinks 5 cells apart the circle
    # through them
    kink = math.radians(10)
    assert max_curvature([(-3, 0), (0, 0), (3 * math.cos(kink), 3 * math.sin(kink))]) == (
        pytest.approx(1.7431, abs=1e-4)
    )
    assert max_curvature(chamfered(math.radians(40), 5.0, 5.0)) == pytest.approx(0.0695, abs=1e-4)


def test_straight_paths_read_zero():
    line = np.linspace((0.3, -2.0), (7.1, 4.4), 57)
    assert max_curvature(line) == 0.0
    assert max_curvature(np.repeat(line, 2, axis=0)) == 0.0  # every point repeated
    assert max_curvature(line[[0, -1]]) == 0.0
    assert max_curvature(line[:1]) == 0.0
    assert max_curvature(np.concatenate([line, line[::-1]])[::7]) > 4.0  # and back: a reversal


def test_no_point_is_refused():
    with pytest.raises(ValueError, match="at least one point"):
        max_curvature(np.zeros((0, 2)))


def composite():
    """An arc of radius 0.5 between tangent straights, then the other way a quarter circle of
    radius 3 sampled irregularly, and a tangent straight: the tightest radius is 0.5."""
    first = tangent_straights(0.5, 3 * math.pi / 4, 25, 2.0, 1.5)
    at = irregular_angles(np.random.default_rng(5), 3.0, math.pi / 2, 0.3)
    second = on_circle(3.0, -at + 3 * math.pi / 4 + math.pi, centre=(0.0, 0.0))
    second += first[-1] - second[0]
    end = second[-1] + 2.0 * np.array([math.cos(3 * math.pi / 4), math.sin(3 * math.pi / 4)])
    return np.concatenate([first, second[1:], [end]])


@pytest.mark.parametrize("angle", [0.0, 0.3, math.pi / 2, 2.0, -2.9])
@pytest.mark.parametrize("shift", [(0.0, 0.0), (12.25, -7.5), (-40.0, 33.3)])
def test_rotated_translated_and_reversed_paths_read_the_same(angle, shift):
    pts = composite()
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    moved = pts @ rotation.T + shift
    for path in (pts, moved, moved[::-1]):
        assert max_curvature(path) == pytest.approx(2.0, rel=EXACT)


@given(seed=st.integers(0, 2**32 - 1), extra=st.integers(1, 300))
@settings(max_examples=40, deadline=None)  # each example is a few milliseconds
def test_the_same_arcs_with_points_added_on_their_pieces_read_the_same(seed, extra):
    """Points put anywhere on the pieces (the arc's chords included), some repeated, leave the
    curve and its reading, 1/R, as they are, within the metrics' tolerance."""
    rng = np.random.default_rng(seed)
    pts = composite()
    reading = max_curvature(pts)
    assert reading == pytest.approx(2.0, rel=EXACT)
    assert abs(max_curvature(densify(pts, rng, extra)) - reading) <= METRIC_TOLERANCE


GRID = GridMap(np.zeros((12, 12), bool))


@pytest.mark.parametrize("spacing", [0.02, 0.1, 0.25])
def test_the_issues_arc_and_corner_as_path_metrics_reads_them(spacing):
    """A 90° arc of radius 0.5 cell read 1.571 per cell, as much as a sharp right angle: now
    it reads 2 and the right angle 14.14, at any spacing of the arc's vertices."""
    arc = on_circle(0.5, regular_angles(0.5, math.pi / 2, spacing), centre=(6.0, 6.0))
    path = np.concatenate([[arc[0] - (0.0, 3.0)], arc, [arc[-1] - (3.0, 0.0)]])
    assert path_metrics(GRID, path).max_curvature == pytest.approx(2.0, rel=EXACT)
    corner = [(3.5, 2.5), (6.5, 2.5), (6.5, 8.5)]
    assert path_metrics(GRID, corner).max_curvature == pytest.approx(14.1421, abs=1e-4)


def test_the_path_metrics_column_is_this_reading():
    pts = tangent_straights(1.0, math.pi, 16, 2.0, 2.0) + np.array([6.0, 4.0])
    assert path_metrics(GRID, pts).max_curvature == pytest.approx(1.0, rel=EXACT)


@pytest.mark.parametrize("radius", [0.25, 1.0, 10.0])
def test_a_polygon_touching_the_arc_reads_its_vertices_circle(radius):
    """The polygon ``shortcut-arcs`` draws a corner with: sides tangent to the arc, each
    turning by Δφ, its vertices on the circle of radius R / cos(Δφ/2)."""
    turn = math.radians(5)
    at = np.arange(0.0, math.pi / 2 + 1e-9, turn)
    pts = on_circle(radius / math.cos(turn / 2), at)
    assert max_curvature(pts) == pytest.approx(math.cos(turn / 2) / radius, rel=EXACT)
