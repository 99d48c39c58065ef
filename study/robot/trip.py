"""The trip: how long a robot takes along a path under its limits, and how it rides.

The motion is :func:`study.robot.motion.path_motion`'s. The robot starts and ends at rest. Along
the path its speed is at most the top speed and, on an arc of curvature κ, at most
``sqrt(a_lat / κ)`` so that its sideways acceleration ``v² κ`` stays within the lateral limit;
it changes at most at the acceleration limit (speeding up and braking alike). At a corner a
differential drive stops and turns in place, from rest to rest under the angular limits; a
car-like drive cannot follow a corner, and the trip is not drivable.

The speed profile is the fastest one under those limits: the speed allowed at each vertex
(0 at the ends and the corners, the arc's limit on an arc) is lowered by a forward pass
(``v[j+1] ≤ sqrt(v[j]² + 2 a L_j)``, how fast it can be after speeding up along the piece) and a
backward pass (how fast it may be and still brake in time); along each piece it then speeds up,
cruises at the piece's limit, and brakes. A straight path of length L takes ``L/v + v/a`` when
``L ≥ v²/a`` and ``2 sqrt(L/a)`` otherwise; a turn in place by φ takes ``φ/ω + ω/α`` when
``φ ≥ ω²/α`` and ``2 sqrt(φ/α)`` otherwise. The curvature is that of the circle through
consecutive vertices of an arc, so it does not depend on how densely the arc is sampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from study.robot.body import LIMIT_NAMES, Body, RobotError
from study.robot.motion import path_motion


@dataclass(frozen=True)
class Trip:
    """The trip along one path.

    Attributes
    ----------
    drivable : bool
        Whether the drive can follow the path (a car-like one cannot turn in place); the other
        fields are NaN when it cannot.
    time_s : float
        Travel time from rest to rest, turns in place included (s).
    peak_lateral_acceleration_mps2 : float
        The largest sideways acceleration on the way (m/s²).
    stops : int
        How many times the robot comes to rest between start and goal.
    turning_time_s : float
        The time spent turning in place (s).
    """

    drivable: bool
    time_s: float
    peak_lateral_acceleration_mps2: float
    stops: int
    turning_time_s: float


def ramp_time(distance: float, top: float, acceleration: float) -> float:
    """The time to cover ``distance`` from rest to rest at speeds up to ``top``, speeding up
    and braking at ``acceleration``: the trapezoidal profile, triangular when it is too short
    to reach ``top``.

    >>> ramp_time(2.0, 1.0, 0.5)  # L / v + v / a
    4.0
    >>> ramp_time(0.5, 1.0, 0.5)  # 2 sqrt(L / a)
    2.0
    """
    return _piece_time(distance, 0.0, 0.0, top, acceleration)[0]


def trip(points_m, body: Body) -> Trip:
    """Time-parameterise a path for ``body`` (see the module docstring).

    Parameters
    ----------
    points_m : array_like of float, shape (N, 2)
        The path in metres.
    body : Body
        The robot; it must have limits.

    Returns
    -------
    Trip

    Raises
    ------
    RobotError
        If the robot has no limits.

    Examples
    --------
    >>> from study.robot.body import Footprint, Limits
    >>> bot = Body(Footprint.rectangle(0.5, 0.5), limits=Limits(1.0, 0.5, 1.0, 1.0, 0.5))
    >>> t = trip([(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)], bot)
    >>> round(t.time_s, 6), t.stops, round(t.turning_time_s, 6)  # 2 x (L/v + v/a) + φ/ω + ω/α
    (10.570796, 1, 2.570796)
    """
    limits = body.limits
    if limits is None:
        raise RobotError(
            f"{body.name or 'the robot'} has no limits; a trip needs {', '.join(LIMIT_NAMES)}"
        )
    motion = path_motion(points_m)
    if motion.turns_in_place and not body.turns_in_place:
        nan = math.nan
        return Trip(False, nan, nan, motion.turns_in_place, nan)
    if not len(motion.lengths):  # a path that never moves
        return Trip(True, 0.0, 0.0, 0, 0.0)
    a, top = limits.max_acceleration_mps2, limits.max_speed_mps
    with np.errstate(divide="ignore"):
        arc_speed = np.sqrt(limits.max_lateral_acceleration_mps2 / motion.curvature)
    cap = np.concatenate([[0.0], np.minimum(arc_speed, top), [0.0]])
    # on a piece of an arc the robot is on the arc: its tighter end's limit holds all along
    piece_cap = np.where(motion.arc_piece, np.minimum(cap[:-1], cap[1:]), top)
    # ... and so at its ends: the robot enters the arc at the arc's speed
    cap[:-1] = np.minimum(cap[:-1], piece_cap)
    cap[1:] = np.minimum(cap[1:], piece_cap)
    kappa = np.concatenate([[0.0], motion.curvature, [0.0]])
    piece_kappa = np.where(motion.arc_piece, np.maximum(kappa[:-1], kappa[1:]), 0.0)
    speed = cap.copy()
    lengths = motion.lengths
    for j in range(len(lengths)):
        speed[j + 1] = min(speed[j + 1], math.sqrt(speed[j] ** 2 + 2.0 * a * lengths[j]))
    for j in range(len(lengths) - 1, -1, -1):
        speed[j] = min(speed[j], math.sqrt(speed[j + 1] ** 2 + 2.0 * a * lengths[j]))
    time, peak = 0.0, 0.0
    for j, length in enumerate(lengths):
        t, v_peak = _piece_time(length, speed[j], speed[j + 1], piece_cap[j], a)
        time += t
        peak = max(peak, v_peak**2 * piece_kappa[j])
    on_arc = ~motion.corner
    if on_arc.any():
        peak = max(peak, float((speed[1:-1][on_arc] ** 2 * motion.curvature[on_arc]).max()))
    turning = sum(
        _piece_time(
            abs(phi),
            0.0,
            0.0,
            limits.max_angular_speed_radps,
            limits.max_angular_acceleration_radps2,
        )[0]
        for phi in motion.turn[motion.corner]
    )
    return Trip(
        drivable=True,
        time_s=float(time + turning),
        peak_lateral_acceleration_mps2=float(peak),
        stops=int(np.count_nonzero(speed[1:-1] == 0.0)),
        turning_time_s=float(turning),
    )


def _piece_time(
    length: float, v0: float, v1: float, cap: float, acceleration: float
) -> tuple[float, float]:
    """The time to cover ``length`` from speed ``v0`` to ``v1`` (both reachable and at most
    ``cap``) at speeds up to ``cap``, changing speed at ``acceleration``; and the top speed
    reached."""
    if length <= 0.0:
        return 0.0, max(v0, v1)
    peak = min(cap, math.sqrt(0.5 * (v0 * v0 + v1 * v1) + acceleration * length))
    ramps = (2.0 * peak * peak - v0 * v0 - v1 * v1) / (2.0 * acceleration)
    cruise = max(length - ramps, 0.0) / peak
    return (2.0 * peak - v0 - v1) / acceleration + cruise, peak
