"""A planner's parameters declared as data: name, type, default, range, one line of help.

Both kinds of planner use them — the grid planners (:mod:`planners.registry`) and OMPL's
(:mod:`planners.baselines`) — so that every parameter is checked and converted the same way.

>>> spec = ParamSpec("range", float, 0.0, "longest motion, in cells", bounds=(0.0, None))
>>> spec.coerce("2.5")
2.5
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from maps.grid import GridMap
from maps.yamlfile import short_repr
from planners.errors import PlannerConfigError

_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")


@dataclass(frozen=True)
class ParamSpec:
    """One named planner parameter.

    Parameters
    ----------
    name : str
        The keyword (``--param NAME=VALUE`` on the command line).
    type : type
        ``str``, ``int``, ``float`` or ``bool``; strings from the command line are converted.
    default : Any
        The value when the parameter is not given.
    doc : str
        One line for ``--help`` and the README.
    choices : tuple, optional
        The allowed values, if they are a fixed set.
    bounds : tuple of (float or None), optional
        ``(low, high)`` inclusive range for numbers; ``None`` leaves a side open.
    engine : bool
        Whether the search engine takes it; the movement model, the safety costs and the
        smoothing are applied around the engine instead.
    map_length : str, optional
        ``"cells"`` or ``"m"`` for a length on the map, which may not exceed the map's
        diagonal (:func:`check_map_lengths`): what it sizes is made only after that check.
    """

    name: str
    type: type
    default: Any
    doc: str
    choices: tuple[Any, ...] | None = None
    bounds: tuple[float | None, float | None] | None = None
    engine: bool = True
    map_length: str | None = None

    def coerce(self, value: Any) -> Any:
        """``value`` converted to the parameter's type and checked, or ``PlannerConfigError``."""
        converted = self._convert(value)
        if self.choices is not None and converted not in self.choices:
            valid = ", ".join(repr(c) for c in self.choices)
            raise PlannerConfigError(
                f"parameter {self.name!r} cannot be {short_repr(value)}; valid values: {valid}"
            )
        if self.bounds is not None:
            low, high = self.bounds
            if (low is not None and converted < low) or (high is not None and converted > high):
                raise PlannerConfigError(
                    f"parameter {self.name!r} = {short_repr(value)} is outside its range "
                    f"[{low}, {high}]"
                )
        return converted

    def _convert(self, value: Any) -> Any:
        bad = PlannerConfigError(
            f"parameter {self.name!r} must be a {self.type.__name__}, got {short_repr(value)}"
        )
        if self.type is bool:
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.lower() in _TRUE + _FALSE:
                return value.lower() in _TRUE
            raise bad
        if self.type is str:
            # Movement models are named by numbers; accept movement=4 as well as "4".
            if isinstance(value, int) and not isinstance(value, bool):
                return str(value)
            if isinstance(value, str):
                return value
            raise bad
        if isinstance(value, bool):
            raise bad
        try:
            converted = self.type(value)
        except (TypeError, ValueError, OverflowError):  # OverflowError: int(inf)
            raise bad from None
        if self.type is int and isinstance(value, float) and value != converted:
            raise bad
        # "1e400" reads as inf, and nan passes every comparison with a bound.
        if self.type is float and not math.isfinite(converted):
            raise PlannerConfigError(
                f"parameter {self.name!r} must be a finite float, got {short_repr(value)}"
            )
        return converted


class PlannerParams:
    """What every planner spec shares, grid or OMPL: a ``name`` and its ``params`` (a tuple of
    :class:`ParamSpec`), and the one way their values are checked and filled in."""

    name: str
    params: tuple[ParamSpec, ...]

    @property
    def param_names(self) -> tuple[str, ...]:
        """The names of the parameters, in declaration order."""
        return tuple(p.name for p in self.params)

    def resolve(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Every parameter's value: ``given`` checked and converted, defaults for the rest
        (an unknown name or a bad value: ``PlannerConfigError``)."""
        unknown = sorted(set(given) - set(self.param_names))
        if unknown:
            raise PlannerConfigError(
                f"planner {self.name!r} has no parameter {', '.join(map(short_repr, unknown))}; "
                f"valid parameters: {', '.join(self.param_names) or 'none'}"
            )
        return {
            p.name: p.coerce(given[p.name]) if p.name in given else p.default for p in self.params
        }


class MapLengthError(PlannerConfigError):
    """A length parameter longer than the diagonal of the map it is used on."""


def check_map_length(grid: GridMap | np.ndarray, name: str, value: float, unit: str) -> None:
    """Refuse a length ``value`` (in ``unit``: ``"cells"`` or ``"m"``) longer than ``grid``'s
    diagonal, with a one-line :class:`MapLengthError` naming ``name``, the value and the limit.

    Nothing on a map is farther apart than its diagonal, so a longer safety distance or radius
    means nothing there, and what it would size (a ``(2s+1)²`` matrix) could exhaust the
    memory. A plain array has 1 m cells.

    >>> try:
    ...     check_map_length(np.zeros((3, 4), dtype=bool), "safety_distance", 6, "cells")
    ... except MapLengthError as exc:
    ...     print(str(exc)[:72])
    parameter 'safety_distance' = 6 cells is longer than the diagonal of the
    """
    if isinstance(grid, GridMap):
        height, width, resolution = grid.height, grid.width, grid.resolution_m
        label = f" {grid.name!r}" if grid.name else ""
    else:
        (height, width), resolution, label = np.shape(grid), 1.0, ""
    diagonal = math.hypot(width, height) * (resolution if unit == "m" else 1.0)
    if value > diagonal:
        raise MapLengthError(
            f"parameter {name!r} = {short_repr(value)} {unit} is longer than the diagonal of the "
            f"{width}x{height} map{label}, {diagonal:.6g} {unit}: a length beyond it means "
            "nothing on this map"
        )


def check_map_lengths(
    specs: Iterable[ParamSpec], params: Mapping[str, Any], grid: GridMap | np.ndarray
) -> None:
    """:func:`check_map_length` of every parameter in ``params`` that ``specs`` declare a
    ``map_length``."""
    for spec in specs:
        if spec.map_length is not None and spec.name in params:
            check_map_length(grid, spec.name, params[spec.name], spec.map_length)
