"""Exact segment checking against an independent oracle in exact rational arithmetic."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.geometry.traversal import colliding_segments, segment_is_free


def cells_met(p0, p1):
    """Oracle: the cells a segment meets, split by event subdivision in exact arithmetic.

    Returns ``(positive, touched)``: cells met over a positive length, and every cell whose
    closed square meets the segment at all.
    """
    (x0, y0), (x1, y1) = [tuple(Fraction(v) for v in p) for p in (p0, p1)]
    dx, dy = x1 - x0, y1 - y0
    ts = {Fraction(0), Fraction(1)}
    for start, d in ((x0, dx), (y0, dy)):
        if d != 0:
            lo, hi = sorted((start, start + d))
            for k in range(math.ceil(lo), math.floor(hi) + 1):
                ts.add((k - start) / d)
    ts = sorted(ts)

    def containing(x, y):
        xs = [math.floor(x)] + ([math.floor(x) - 1] if x == math.floor(x) else [])
        ys = [math.floor(y)] + ([math.floor(y) - 1] if y == math.floor(y) else [])
        return {(cx, cy) for cx in xs for cy in ys}

    positive, touched = set(), set()
    for t in ts:
        touched |= containing(x0 + t * dx, y0 + t * dy)
    for ta, tb in itertools.pairwise(ts):
        tm = (ta + tb) / 2
        cells = containing(x0 + tm * dx, y0 + tm * dy)
        positive |= cells
        touched |= cells
    return positive, touched


def oracle_free(occ, p0, p1, corner_cutting):
    h, w = occ.shape

    def blocked(c):
        x, y = c
        return not (0 <= x < w and 0 <= y < h) or occ[y, x]

    positive, touched = cells_met(p0, p1)
    endpoints = {(math.floor(p[0]), math.floor(p[1])) for p in (p0, p1)}
    must_be_free = (positive if corner_cutting else touched) | endpoints
    return not any(blocked(c) for c in must_be_free)


def test_diagonal_squeeze_between_two_blocked_cells():
    occ = np.array([[False, True], [True, False]])
    assert not segment_is_free(occ, 0.5, 0.5, 1.5, 1.5, False)
    assert segment_is_free(occ, 0.5, 0.5, 1.5, 1.5, True)


def test_running_along_a_wall_edge_is_a_collision_in_both_modes():
    occ = np.zeros((3, 3), bool)
    occ[1, 1] = True
    for cc in (False, True):
        assert not segment_is_free(occ, 1.0, 0.5, 1.0, 2.5, cc)
    assert segment_is_free(occ, 0.5, 0.5, 2.5, 0.5, False)  # half a cell from the wall


def test_thin_wall_is_never_skipped():
    occ = np.zeros((1, 50), bool)
    occ[0, 25] = True
    assert not segment_is_free(occ, 0.5, 0.5, 49.5, 0.5, True)


def test_off_map_counts_as_blocked():
    occ = np.zeros((2, 2), bool)
    assert not segment_is_free(occ, 0.5, 0.5, 2.5, 0.5, False)
    assert not segment_is_free(occ, 0.5, 0.0, 1.5, 0.0, False)  # along the top edge of the map
    assert not segment_is_free(occ, 0.5, 0.0, 1.5, 0.0, True)  # positive-length contact


QUARTERS = st.integers(0, 28).map(lambda v: v / 4)  # lattice points hit vertices and edges often


# Each example checks one segment against a small grid; the exact-arithmetic oracle is slow, so
# 400 examples per mode keep the test near a second while covering vertex and edge contacts.
@settings(max_examples=400, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    p0=st.tuples(QUARTERS, QUARTERS),
    p1=st.tuples(QUARTERS, QUARTERS),
    corner_cutting=st.booleans(),
)
def test_agrees_with_exact_oracle(seed, p0, p1, corner_cutting):
    occ = np.random.default_rng(seed).random((7, 7)) < 0.3
    assert segment_is_free(occ, *p0, *p1, corner_cutting) == oracle_free(
        occ, p0, p1, corner_cutting
    )


def test_mask_marks_each_colliding_segment():
    occ = np.zeros((3, 3), bool)
    occ[1, 1] = True
    points = np.array([[0.5, 0.5], [2.5, 0.5], [2.5, 2.5], [0.5, 0.5]])
    assert colliding_segments(occ, points, False).tolist() == [False, False, True]


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_random_real_segments_agree_with_oracle(corner_cutting):
    rng = np.random.default_rng(7)
    occ = rng.random((12, 12)) < 0.25
    for _ in range(300):
        p0, p1 = rng.uniform(0, 12, size=(2, 2))
        expected = oracle_free(occ, tuple(p0), tuple(p1), corner_cutting)
        assert segment_is_free(occ, *p0, *p1, corner_cutting) == expected
