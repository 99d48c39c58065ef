"""The planners by name, with their parameters and guarantees declared as data.

Examples
--------
>>> sorted(PLANNERS)
['astar', 'bidirectional-astar', 'bidirectional-jps', 'dijkstra', 'jps']
>>> spec = PLANNERS["bidirectional-jps"]
>>> spec.resolve({"stop": "first-meeting"})
{'movement': '8', 'stop': 'first-meeting'}
>>> spec.is_optimal(spec.resolve({"stop": "first-meeting"}))
False
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from planners.astar import AStarEngine
from planners.bidirectional import BidirectionalAStarEngine
from planners.bidirectional_jps import BidirectionalJPSEngine
from planners.errors import PlannerConfigError
from planners.jps import JPSEngine
from planners.movement import DEFAULT_MOVEMENT, MOVEMENTS
from planners.problem import GridProblem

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
    """

    name: str
    type: type
    default: Any
    doc: str
    choices: tuple[Any, ...] | None = None
    bounds: tuple[float | None, float | None] | None = None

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


@dataclass(frozen=True)
class PlannerSpec:
    """A planner: its name, parameters, guarantee and the engine that runs it.

    Parameters
    ----------
    name : str
        The registry name (the public API).
    summary : str
        One line for listings.
    params : tuple of ParamSpec
        Every parameter the planner accepts.
    engine : callable
        ``engine(problem, **params_without_movement)`` → a resumable search engine.
    optimal : bool
        Whether it returns a least-cost path of its cost model with default parameters.
    not_optimal_when : mapping of str to tuple
        Parameter values that void the optimality guarantee.
    """

    name: str
    summary: str
    params: tuple[ParamSpec, ...]
    engine: Callable[..., Any] = field(repr=False)
    optimal: bool = True
    not_optimal_when: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)

    @property
    def param_names(self) -> tuple[str, ...]:
        """The names of the parameters, in declaration order."""
        return tuple(p.name for p in self.params)

    def resolve(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Every parameter's value: ``given`` checked and converted, defaults for the rest."""
        unknown = sorted(set(given) - set(self.param_names))
        if unknown:
            raise PlannerConfigError(
                f"planner {self.name!r} has no parameter {', '.join(map(repr, unknown))}; "
                f"valid parameters: {', '.join(self.param_names)}"
            )
        return {
            p.name: p.coerce(given[p.name]) if p.name in given else p.default for p in self.params
        }

    def is_optimal(self, params: Mapping[str, Any]) -> bool:
        """Whether the planner is optimal with these (resolved) parameters."""
        return self.optimal and not any(
            params.get(name) in values for name, values in self.not_optimal_when.items()
        )

    def make_engine(self, problem: GridProblem, params: Mapping[str, Any]) -> Any:
        """A fresh search engine for ``problem`` (``params`` as returned by :meth:`resolve`)."""
        return self.engine(problem, **{k: v for k, v in params.items() if k != "movement"})


MOVEMENT = ParamSpec(
    "movement",
    str,
    DEFAULT_MOVEMENT,
    "movement model: 4-connected, 8-connected without corner cutting, or with it",
    choices=MOVEMENTS,
)
STOP = ParamSpec(
    "stop",
    str,
    "optimal",
    "'optimal': stop when the open lists prove the best meeting optimal; 'first-meeting': "
    "the paper's rule, stop when the searches first meet (not optimal)",
    choices=("optimal", "first-meeting"),
)
POTENTIAL = ParamSpec(
    "potential",
    str,
    "front-to-end",
    "'front-to-end': F = G + H in each direction (eq. 2); 'balanced': average potentials "
    "(H1 - H2) / 2, which allow the tighter sum stopping rule",
    choices=("front-to-end", "balanced"),
)
_FIRST_MEETING = {"stop": ("first-meeting",)}


PLANNERS: dict[str, PlannerSpec] = {
    spec.name: spec
    for spec in (
        PlannerSpec(
            "dijkstra",
            "Dijkstra's algorithm (A* with h = 0)",
            (MOVEMENT,),
            lambda problem: AStarEngine(problem, use_heuristic=False),
        ),
        PlannerSpec(
            "astar",
            "A*, f = g + h (the paper's traditional A*, eq. 1)",
            (MOVEMENT,),
            AStarEngine,
        ),
        PlannerSpec(
            "bidirectional-astar",
            "bidirectional A* (eq. 2), alternating one expansion per direction",
            (MOVEMENT, STOP, POTENTIAL),
            BidirectionalAStarEngine,
            not_optimal_when=_FIRST_MEETING,
        ),
        PlannerSpec(
            "jps",
            "Jump Point Search (Harabor & Grastien 2011)",
            (MOVEMENT,),
            JPSEngine,
        ),
        PlannerSpec(
            "bidirectional-jps",
            "bidirectional JPS, OpenList1/OpenList2 alternating one jump point (paper §II.B)",
            (MOVEMENT, STOP),
            BidirectionalJPSEngine,
            not_optimal_when=_FIRST_MEETING,
        ),
    )
}


def get(name: str) -> PlannerSpec:
    """The :class:`PlannerSpec` called ``name``, or ``PlannerConfigError`` listing the names."""
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise PlannerConfigError(
            f"unknown planner {name!r}; valid planners: {', '.join(PLANNERS)}"
        ) from None
