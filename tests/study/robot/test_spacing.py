"""Generated paths: points added on a path's pieces change neither its sweep nor its trip."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from maps.grid import GridMap
from planners.geometry.polyline import resample
from study.robot import Body, Footprint, Limits, sweep, trip

BOT = Body(Footprint.rectangle(0.565, 0.537), limits=Limits(1.2, 0.5, 1.0, 1.0, 0.5))
_OCC = np.zeros((50, 50), dtype=bool)
_OCC[20:30, 24:26] = True
GRID = GridMap(_OCC, resolution_m=0.1)

coordinate = st.floats(0.5, 4.5, allow_nan=False).map(lambda v: round(v, 2))
paths = st.lists(st.tuples(coordinate, coordinate), min_size=2, max_size=6)


# Each example sweeps a path twice; 40 keep the test to seconds on a loaded machine.
@settings(max_examples=40, deadline=None)
@given(paths, st.floats(0.02, 1.0))
def test_points_on_the_pieces_change_nothing(points, spacing):
    dense = resample(points, spacing)
    t, u = trip(points, BOT), trip(dense, BOT)
    assert (u.drivable, u.stops) == (t.drivable, t.stops)
    for name in ("time_s", "turning_time_s", "peak_lateral_acceleration_mps2"):
        assert getattr(u, name) == pytest.approx(getattr(t, name), rel=1e-12, abs=1e-12)
    a, b = sweep(GRID, BOT, points), sweep(GRID, BOT, dense)
    assert (a.feasible, a.turns_in_place) == (b.feasible, b.turns_in_place)
    assert b.min_clearance_m == pytest.approx(a.min_clearance_m, abs=1e-12)
    assert b.worst_overlap_m2 == pytest.approx(a.worst_overlap_m2, abs=1e-12)
    assert b.turn_in_place_rad == pytest.approx(a.turn_in_place_rad, abs=1e-12)
