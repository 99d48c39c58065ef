"""A planner's parameters declared as data: name, type, default, range, one line of help.

Both kinds of planner use them — the grid planners (:mod:`planners.registry`) and OMPL's
(:mod:`planners.baselines`) — so that every parameter is checked and converted the same way.

>>> spec = ParamSpec("range", float, 0.0, "longest motion, in cells", bounds=(0.0, None))
>>> spec.coerce("2.5")
2.5
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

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
    """

    name: str
    type: type
    default: Any
    doc: str
    choices: tuple[Any, ...] | None = None
    bounds: tuple[float | None, float | None] | None = None
    engine: bool = True

    def coerce(self, value: Any) -> Any:
        """``value`` converted to the parameter's type and checked, or ``PlannerConfigError``."""
        converted = self._convert(value)
        if self.choices is not None and converted not in self.choices:
            valid = ", ".join(repr(c) for c in self.choices)
            raise PlannerConfigError(
                f"parameter {self.name!r} cannot be {value!r}; valid values: {valid}"
            )
        if self.bounds is not None:
            low, high = self.bounds
            if (low is not None and converted < low) or (high is not None and converted > high):
                raise PlannerConfigError(
                    f"parameter {self.name!r} = {value!r} is outside its range [{low}, {high}]"
                )
        return converted

    def _convert(self, value: Any) -> Any:
        bad = PlannerConfigError(
            f"parameter {self.name!r} must be a {self.type.__name__}, got {value!r}"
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
        except (TypeError, ValueError):
            raise bad from None
        if self.type is int and isinstance(value, float) and value != converted:
            raise bad
        return converted
