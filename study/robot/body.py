"""The robot's body as data: its footprint polygon, its drive and its motion limits.

The footprint is a simple polygon in the robot's frame, in metres: ``x`` forward, ``y`` to the
left, the origin the point the robot's path is the path of and about which it turns in place
(the middle of a differential drive's axle). Every check refuses a bad value with one line
naming what is wrong (:class:`RobotError`); :mod:`study.experiment` prefixes the key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cached_property
from typing import Any

import numpy as np
import shapely

from maps.yamlfile import short_repr

# The drives: a differential drive may turn in place, a car-like one may not.
DRIVES = ("differential", "car-like")

# A footprint's coordinates are metres: a robot reaching further than this from its centre is
# a mistake of units (565 for a 565 mm body), not a robot of the study.
MAX_FOOTPRINT_M = 10.0

# A footprint is a handful of corners; a longer list is a wrong value.
MAX_FOOTPRINT_POINTS = 1000


class RobotError(ValueError):
    """A malformed robot: the message is one line saying what is wrong and what is valid."""


@dataclass(frozen=True)
class Limits:
    """The robot's motion limits (all ``> 0``); braking is limited like speeding up.

    Attributes
    ----------
    max_speed_mps : float
        Top speed along the path (m/s).
    max_acceleration_mps2 : float
        Largest acceleration and deceleration along the path (m/s²).
    max_angular_speed_radps : float
        Top angular speed of a turn in place (rad/s).
    max_angular_acceleration_radps2 : float
        Largest angular acceleration and deceleration of a turn in place (rad/s²).
    max_lateral_acceleration_mps2 : float
        Largest sideways (centripetal) acceleration on a curve, for comfort and the load (m/s²).
    """

    max_speed_mps: float
    max_acceleration_mps2: float
    max_angular_speed_radps: float
    max_angular_acceleration_radps2: float
    max_lateral_acceleration_mps2: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not _is_number(value) or value <= 0:
                raise RobotError(f"{f.name}: expected a number > 0, got {short_repr(value)}")
            object.__setattr__(self, f.name, float(value))


LIMIT_NAMES = tuple(f.name for f in fields(Limits))


@dataclass(frozen=True)
class Footprint:
    """A robot's footprint: a simple polygon in metres around the robot's centre.

    Parameters
    ----------
    points_m : sequence of (x, y)
        The corners in order (either way round; a repeated first corner at the end is
        dropped), at least 3, enclosing an area, not crossing themselves, within
        :data:`MAX_FOOTPRINT_M` of the centre, with the centre ``(0, 0)`` strictly inside.

    Raises
    ------
    RobotError
        For anything else, in one line.

    Examples
    --------
    >>> body = Footprint.rectangle(0.565, 0.537)
    >>> round(body.inscribed_radius_m, 4), round(body.circumscribed_radius_m, 4)
    (0.2685, 0.3897)
    """

    points_m: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "points_m", _checked_points(self.points_m))

    @classmethod
    def rectangle(cls, length_m: float, width_m: float) -> Footprint:
        """A ``length_m`` × ``width_m`` rectangle centred on the robot's centre, long along
        ``x``."""
        x, y = 0.5 * length_m, 0.5 * width_m
        return cls(((x, y), (-x, y), (-x, -y), (x, -y)))

    @cached_property
    def polygon(self) -> shapely.Polygon:
        """The footprint as a shapely polygon (counterclockwise)."""
        return shapely.orient_polygons(shapely.Polygon(self.points_m))

    @cached_property
    def inscribed_radius_m(self) -> float:
        """The radius of the largest disc about the centre inside the footprint (m)."""
        return float(shapely.distance(shapely.Point(0.0, 0.0), self.polygon.exterior))

    @cached_property
    def circumscribed_radius_m(self) -> float:
        """How far the footprint reaches from the centre (m): its farthest corner."""
        return float(np.hypot(*np.asarray(self.points_m).T).max())

    @cached_property
    def convex_parts(self) -> tuple[np.ndarray, ...]:
        """Convex polygons (corner arrays) whose union is the footprint: itself if convex, else
        its constrained Delaunay triangles. A convex part's sweep under translation is the
        convex hull of its two end poses, which is what makes the sweep exact."""
        polygon = self.polygon
        if shapely.equals(polygon, polygon.convex_hull):
            parts = [polygon]
        else:
            parts = shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))
        return tuple(np.asarray(p.exterior.coords)[:-1] for p in parts)


@dataclass(frozen=True)
class Body:
    """A robot as the sweep and the trip see it.

    Attributes
    ----------
    footprint : Footprint
        Its shape.
    drive : str
        One of :data:`DRIVES`.
    limits : Limits or None
        Its motion limits; without them there is no trip to time.
    name : str
        What robot it is, for messages.
    """

    footprint: Footprint
    drive: str = "differential"
    limits: Limits | None = None
    name: str = ""

    def __post_init__(self) -> None:
        if self.drive not in DRIVES:
            raise RobotError(
                f"drive: unknown drive {short_repr(self.drive)}; valid: {', '.join(DRIVES)}"
            )

    @property
    def turns_in_place(self) -> bool:
        """Whether the drive may turn on the spot."""
        return self.drive == "differential"


def _checked_points(raw: Any) -> tuple[tuple[float, float], ...]:
    """``raw`` as a tuple of float pairs if it is a valid footprint; else :class:`RobotError`."""
    what = "expected a list of at least 3 [x, y] corners in metres"
    if isinstance(raw, (str, bytes)) or not hasattr(raw, "__len__"):
        raise RobotError(f"{what}, got {short_repr(raw)}")
    if len(raw) > MAX_FOOTPRINT_POINTS:
        raise RobotError(f"{what}, got {len(raw):,} (at most {MAX_FOOTPRINT_POINTS:,})")
    points = []
    for index, point in enumerate(raw):
        if (
            isinstance(point, (str, bytes))
            or not hasattr(point, "__len__")
            or len(point) != 2
            or not all(_is_number(v) for v in point)
        ):
            raise RobotError(f"corner {index}: {what}, got {short_repr(point)}")
        if max(abs(v) for v in point) > MAX_FOOTPRINT_M:
            raise RobotError(
                f"corner {index} {short_repr(list(point))} is more than {MAX_FOOTPRINT_M:g} m "
                "from the robot's centre: the footprint is in metres (0.565, not 565 mm)"
            )
        points.append((float(point[0]), float(point[1])))
    if len(points) > 1 and points[0] == points[-1]:
        points.pop()
    if len(points) < 3:
        raise RobotError(f"{what}, got {len(points)}")
    polygon = shapely.Polygon(points)
    if np.linalg.matrix_rank(np.subtract(points, points[0])) < 2:
        raise RobotError("the corners enclose no area (they lie on one line or repeat)")
    if not polygon.is_valid:
        raise RobotError(
            f"the polygon is not simple ({shapely.is_valid_reason(polygon)}): its sides must "
            "not cross or touch"
        )
    if not polygon.contains(shapely.Point(0.0, 0.0)):
        raise RobotError(
            "the robot's centre (0, 0), about which it turns in place, is not inside the footprint"
        )
    return tuple(points)


def _is_number(value: Any) -> bool:
    return (
        isinstance(value, (int, float, np.integer, np.floating))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )
