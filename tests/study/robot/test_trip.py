"""The trip's closed forms: straight runs, arcs capped by the lateral limit, turns in place; none
depends on how densely the path is sampled."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planners.geometry.polyline import resample
from study.robot import Body, Footprint, Limits, RobotError, trip
from study.robot.trip import ramp_time

V, A, OMEGA, ALPHA, A_LAT = 1.2, 0.5, 1.0, 0.8, 0.4
LIMITS = Limits(V, A, OMEGA, ALPHA, A_LAT)
BOT = Body(Footprint.rectangle(0.565, 0.537), limits=LIMITS, name="bot")
SPACINGS = (None, 0.5, 0.1, 0.013)


def spaced(points, spacing):
    """The same polyline with points added on its pieces, at most ``spacing`` apart."""
    return np.asarray(points, float) if spacing is None else resample(points, spacing)


@pytest.mark.parametrize("spacing", SPACINGS)
@pytest.mark.parametrize("length", [0.3, 2.88, 5.0, 40.0])
def test_a_straight_path_takes_the_trapezoid_or_triangle(length, spacing):
    t = trip(spaced([(1.0, 2.0), (1.0 + length, 2.0)], spacing), BOT)
    expected = length / V + V / A if length >= V * V / A else 2.0 * math.sqrt(length / A)
    assert t.time_s == pytest.approx(expected, rel=1e-12)
    assert (t.stops, t.turning_time_s, t.peak_lateral_acceleration_mps2) == (0, 0.0, 0.0)


def test_a_straight_at_any_heading_takes_the_same_time():
    angle = 0.7
    direction = np.array([math.cos(angle), math.sin(angle)])
    path = [np.zeros(2), 10.0 * direction]
    assert trip(path, BOT).time_s == pytest.approx(10.0 / V + V / A, rel=1e-12)


def quarter(radius, step_rad):
    """A quarter circle of ``radius`` between two 20 m straights, its vertices ``step_rad``
    apart on the arc."""
    count = math.ceil(math.pi / 2 / step_rad)
    theta = np.linspace(-math.pi / 2, 0.0, count + 1)
    arc = np.stack([radius * np.cos(theta), radius * (1.0 + np.sin(theta))], axis=1)
    return np.concatenate([[(-20.0, 0.0)], arc, [(radius, radius + 20.0)]])


@pytest.mark.parametrize("step_deg", [20.0, 10.0, 3.0, 0.5])
@pytest.mark.parametrize("radius", [0.5, 2.0])
def test_an_arc_caps_the_speed_at_sqrt_a_lat_r_at_every_spacing(radius, step_deg):
    path = quarter(radius, math.radians(step_deg))
    t = trip(path, BOT)
    cap = math.sqrt(A_LAT * radius)
    assert cap < V
    # 20 m from rest to the top speed and braking to the cap, the arc at the cap, and back.
    chords = np.hypot(*np.diff(path[1:-1], axis=0).T).sum()
    cruise = 20.0 - (2 * V * V - cap * cap) / (2 * A)
    expected = 2 * (cruise / V + (2 * V - cap) / A) + chords / cap
    assert t.time_s == pytest.approx(expected, rel=1e-9)
    assert t.peak_lateral_acceleration_mps2 == pytest.approx(A_LAT, rel=1e-9)
    assert (t.stops, t.turning_time_s) == (0, 0.0)
    # points added on the chords change nothing
    assert trip(resample(path, 0.01), BOT).time_s == pytest.approx(t.time_s, rel=1e-9)


def test_a_wide_arc_does_not_slow_the_robot():
    radius = 2.0 * V * V / A_LAT
    t = trip(quarter(radius, math.radians(5)), BOT)
    assert t.peak_lateral_acceleration_mps2 == pytest.approx(V * V / radius, rel=1e-9)
    assert t.peak_lateral_acceleration_mps2 < A_LAT


@pytest.mark.parametrize("spacing", SPACINGS)
@pytest.mark.parametrize(("angle", "leg"), [(math.pi / 2, 3.0), (math.pi / 2, 0.4), (0.3, 3.0)])
def test_a_turn_in_place_adds_its_angular_profile(angle, leg, spacing):
    out = (leg * math.cos(angle), leg * math.sin(angle))
    t = trip(spaced([(-leg, 0.0), (0.0, 0.0), out], spacing), BOT)
    turning = (
        angle / OMEGA + OMEGA / ALPHA if angle >= OMEGA**2 / ALPHA else 2 * math.sqrt(angle / ALPHA)
    )
    assert t.turning_time_s == pytest.approx(turning, rel=1e-12)
    assert t.time_s == pytest.approx(2 * ramp_time(leg, V, A) + turning, rel=1e-12)
    assert t.stops == 1 and t.peak_lateral_acceleration_mps2 == 0.0


def test_a_car_like_robot_cannot_drive_a_corner_but_drives_an_arc():
    car = Body(BOT.footprint, "car-like", LIMITS)
    corner = trip([(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)], car)
    assert not corner.drivable and math.isnan(corner.time_s)
    arc = trip(quarter(2.0, math.radians(5)), car)
    assert arc.drivable and arc.time_s == trip(quarter(2.0, math.radians(5)), BOT).time_s


def test_a_still_path_takes_no_time():
    t = trip([(1.0, 1.0), (1.0, 1.0)], BOT)
    assert (t.time_s, t.stops, t.turning_time_s) == (0.0, 0, 0.0)


def test_a_robot_without_limits_has_no_trip():
    with pytest.raises(RobotError, match="bot has no limits; a trip needs max_speed_mps"):
        trip([(0.0, 0.0), (1.0, 0.0)], Body(BOT.footprint, name="bot"))


def test_a_point_repeated_in_place_is_no_stop():
    from study.robot import Body, Footprint, Limits, trip

    bot = Body(Footprint.rectangle(0.565, 0.537), limits=Limits(1.2, 0.5, 1.0, 1.0, 0.5))
    once = trip([(2.0, 2.0), (1.0, 0.62)], bot)
    twice = trip([(2.0, 2.0), (1.0, 0.62), (1.0, 0.62)], bot)
    rounded = trip([(2.0, 2.0), (1.0, 0.62), (1.0, 0.62 + 1e-16)], bot)
    assert (twice.stops, twice.time_s) == (once.stops, once.time_s)
    assert (rounded.stops, rounded.time_s) == pytest.approx((once.stops, once.time_s))
