"""The planners by name, with their parameters and guarantees declared as data.

Examples
--------
>>> list(PLANNERS)  # doctest: +NORMALIZE_WHITESPACE
['dijkstra', 'astar', 'bidirectional-astar', 'jps', 'jps-plus', 'bidirectional-jps',
 'safe-astar', 'improved-hybrid-astar', 'theta-star', 'lazy-theta-star', 'nav2-smac-2d',
 'nav2-theta-star', 'lpa-star', 'dstar-lite']
>>> PLANNERS["theta-star"].any_angle, PLANNERS["theta-star"].cost_model
(True, 'Euclidean length')
>>> spec = PLANNERS["bidirectional-jps"]
>>> spec.resolve({"stop": "first-meeting"})  # doctest: +NORMALIZE_WHITESPACE
{'movement': '8', 'stop': 'first-meeting', 'scan': 'block', 'smooth': False,
 'keep_clearance': True, 'smoother': 'shortcut-arcs', 'min_turn_radius': 0.5,
 'min_turn_radius_m': 0.0, 'ompl_simplifier': 'none'}
>>> spec.is_optimal(spec.resolve({"stop": "first-meeting"}))
False
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from planners.costs.inflation import (
    NAV2_COST_SCALING_FACTOR,
    NAV2_INFLATION_RADIUS_M,
    NAV2_ROBOT_RADIUS_M,
    smac_2d_costs,
    theta_star_costs,
)
from planners.costs.safety import SafetyCosts
from planners.costs.security import PAPER_SAFETY_DISTANCE_CELLS, PAPER_SAFETY_FACTOR
from planners.grid.movement import DEFAULT_MOVEMENT, MOVEMENTS
from planners.grid.problem import GridProblem, reject_enter_cost
from planners.kernels.engine import Engine
from planners.methods.hybrid import (
    hybrid_engine,
    hybrid_is_optimal,
    safe_astar_is_optimal,
    safety_costs,
)
from planners.params import ParamSpec, PlannerParams
from planners.search.astar import AStarEngine
from planners.search.bidirectional import BidirectionalAStarEngine
from planners.search.incremental import DStarLiteEngine, LPAStarEngine
from planners.search.jps.bidirectional import BidirectionalJPSEngine
from planners.search.jps.search import JPSEngine
from planners.search.theta_star import ThetaStarEngine
from planners.smoothing.smoothers import DEFAULT_MIN_TURN_RADIUS_CELLS, DEFAULT_SMOOTHER, SMOOTHERS


@dataclass(frozen=True)
class PlannerSpec(PlannerParams):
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
        ``engine(problem, **engine_params)`` → a resumable search engine
        (:class:`planners.kernels.engine.Engine`); it receives the parameters whose
        :attr:`ParamSpec.engine` is true.
    optimal : bool or callable
        Whether it returns a least-cost path of its cost model with default parameters, or a
        function of the resolved parameters that says so.
    not_optimal_when : mapping of str to tuple
        Parameter values that void the optimality guarantee (with a boolean ``optimal``).
    costs : callable, optional
        ``costs(grid, params)`` → :class:`planners.costs.safety.SafetyCosts`: the per-cell penalty
        arrays the search runs with (the safety-aware planners).
    uniform_cost : bool
        Whether the planner assumes that every cell costs the same (jumps over cells): a
        problem with a per-cell ``enter_cost`` is refused.
    cost_model : str
        The cost that ``optimal`` (and the result's ``cost``) refers to.
    takes_priority_bias : bool
        Whether its keys take a per-cell ``priority_bias`` (the paper's ``penalty="paper"``);
        an incremental search's keys are distances it repairs, so a bias is refused.
    any_angle : bool
        Whether the path is a polyline between cell centres whose segments may cross any
        number of cells (validated by :func:`planners.geometry.validation.validate_polyline`),
        rather than a chain of the movement model's moves.
    """

    # A grid planner searches the map's graph; it returns at its first complete answer.
    grid: ClassVar[bool] = True
    anytime: ClassVar[bool] = False

    name: str
    summary: str
    params: tuple[ParamSpec, ...]
    engine: Callable[..., Any] = field(repr=False)
    optimal: bool | Callable[[Mapping[str, Any]], bool] = True
    not_optimal_when: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)
    costs: Callable[..., SafetyCosts] | None = field(default=None, repr=False)
    uniform_cost: bool = False
    cost_model: str = "length"
    takes_priority_bias: bool = True
    any_angle: bool = False

    def is_optimal(self, params: Mapping[str, Any]) -> bool:
        """Whether the planner is optimal with these parameters (defaults fill the rest)."""
        params = {p.name: params.get(p.name, p.default) for p in self.params}
        optimal = self.optimal(params) if callable(self.optimal) else self.optimal
        return bool(optimal) and not any(
            params.get(name) in values for name, values in self.not_optimal_when.items()
        )

    def smoothing(self, params: Mapping[str, Any]) -> str:
        """How the cell path becomes the returned path, in words (``params`` resolved):
        ``"none"``, the smoother's name, and ``" + ompl <simplifier>"`` after it if OMPL's
        simplifier follows.

        >>> PLANNERS["astar"].smoothing(PLANNERS["astar"].resolve({"smooth": True}))
        'shortcut-arcs'
        """
        steps = [params["smoother"]] if params.get("smooth") else []
        if params.get("ompl_simplifier", "none") != "none":
            steps.append(f"ompl {params['ompl_simplifier']}")
        return " + ".join(steps) or "none"

    def search_params(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """The resolved parameters that decide the cell path (all but the smoothing ones):
        two configurations with equal ones search alike and differ only in their smoothing.

        >>> PLANNERS["jps"].search_params(PLANNERS["jps"].resolve({"smooth": True}))
        {'movement': '8', 'scan': 'block'}
        """
        return {k: v for k, v in params.items() if k not in SMOOTHING_PARAM_NAMES}

    def make_engine(self, problem: GridProblem, params: Mapping[str, Any]) -> Engine:
        """A fresh search engine for ``problem`` (``params`` as returned by :meth:`resolve`)."""
        self.check_costs(problem)
        return self.engine_maker(params)(problem)

    def engine_maker(self, params: Mapping[str, Any]) -> Callable[[GridProblem], Engine]:
        """:meth:`make_engine` with ``params`` bound and without :meth:`check_costs`: for
        callers that check a problem's costs once for many queries."""
        return functools.partial(
            self.engine, **{p.name: params[p.name] for p in self.params if p.engine}
        )

    def check_costs(self, problem: GridProblem) -> None:
        """Refuse per-cell costs in ``problem`` if the planner assumes uniform ones (a one-line
        :class:`PlannerConfigError`)."""
        if self.uniform_cost:
            reject_enter_cost(problem, f"planner {self.name!r}")


MOVEMENT = ParamSpec(
    "movement",
    str,
    DEFAULT_MOVEMENT,
    "movement model: 4-connected, 8-connected without corner cutting, or with it",
    choices=MOVEMENTS,
    engine=False,
)
SMOOTH = ParamSpec(
    "smooth",
    bool,
    False,
    "smooth the path with the chosen smoother (result.smoothed)",
    engine=False,
)
KEEP_CLEARANCE = ParamSpec(
    "keep_clearance",
    bool,
    True,
    "with smooth: never let the curve come closer to an obstacle than the cell path does "
    "(false: avoid collisions only; smoothers shortcut-arcs and paper)",
    engine=False,
)
# How smooth=true smooths (planners.smoothing.smoothers); every planner with SMOOTH takes these.
SMOOTHER_PARAMS = (
    ParamSpec(
        "smoother",
        str,
        DEFAULT_SMOOTHER,
        "with smooth: "
        + "; ".join(f"'{name}': {entry.summary}" for name, entry in SMOOTHERS.items()),
        choices=tuple(SMOOTHERS),
        engine=False,
    ),
    ParamSpec(
        "min_turn_radius",
        float,
        DEFAULT_MIN_TURN_RADIUS_CELLS,
        "with smooth: the smallest turning radius in cells (shortcut-arcs keeps it where the "
        "free space allows; every smoother's tight turns are counted)",
        bounds=(1e-6, None),
        engine=False,
    ),
    ParamSpec(
        "min_turn_radius_m",
        float,
        0.0,
        "if > 0: the smallest turning radius in metres, converted with the map's resolution; "
        "overrides min_turn_radius",
        bounds=(0.0, None),
        engine=False,
    ),
)
# OMPL's og.PathSimplifier on the run's path: applied by planners.ompl's adapter, the one place
# that has OMPL's SpaceInformation; planners.solve refuses it. Every grid planner takes it (see
# _with_path_options), and a simplified path is no path of the grid's graph.
OMPL_SIMPLIFIERS = ("simplify-max", "shortcut-bspline")
OMPL_SIMPLIFIER = ParamSpec(
    "ompl_simplifier",
    str,
    "none",
    "inside OMPL only: the run's path is the planner's path simplified by og.PathSimplifier: "
    "'simplify-max' (simplifyMax, as OMPL's Benchmark simplifies) or 'shortcut-bspline' "
    "(partialShortcutPath, then smoothBSpline)",
    choices=("none", *OMPL_SIMPLIFIERS),
    engine=False,
)
# The parameters that turn the cell path into the returned path, and nothing else.
SMOOTHING_PARAM_NAMES = frozenset(
    (SMOOTH.name, KEEP_CLEARANCE.name, OMPL_SIMPLIFIER.name, *(p.name for p in SMOOTHER_PARAMS))
)
STOP = ParamSpec(
    "stop",
    str,
    "optimal",
    "'optimal': stop when the open lists prove the best meeting optimal (a proof only while "
    "the keys are lower bounds: not with the paper's penalty in them); 'first-meeting': the "
    "paper's rule, stop when the searches first meet (not optimal)",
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
SCAN = ParamSpec(
    "scan",
    str,
    "block",
    "how JPS finds jump points: 'block', 64 cells per step from bit-packed rows; 'cell', one "
    "cell per step (the earlier kernel); the same jump points, so the same search",
    choices=("block", "cell"),
)

# The largest weight or factor a cost may be multiplied by: a factor of a million already
# makes a cell a wall, and far larger ones overflow the costs to infinity (a node's penalty
# m * d, with m up to (2s+1)^2, summed along a path).
MAX_FACTOR = 1e6

# The safety matrix (§II.C) and the hybrid's components (§II.D); see planners.methods.hybrid.
SAFETY_PARAMS = (
    ParamSpec(
        "safety_distance",
        int,
        PAPER_SAFETY_DISTANCE_CELLS,
        "safety distance s in cells; the security matrix is (2s+1) x (2s+1)",
        bounds=(1, None),
        engine=False,
        map_length="cells",
    ),
    ParamSpec(
        "safety_distance_m",
        float,
        0.0,
        "if > 0: the safety distance in metres (a robot's radius plus margin), rounded up to "
        "whole cells with the map's resolution; overrides safety_distance",
        bounds=(0.0, None),
        engine=False,
        map_length="m",
    ),
    ParamSpec(
        "d",
        float,
        PAPER_SAFETY_FACTOR,
        "safety factor d of eq. (5): the penalty of a node is m * d",
        bounds=(0.0, MAX_FACTOR),
        engine=False,
    ),
    ParamSpec(
        "penalty",
        str,
        "paper",
        "'paper': m*d added to f only (eq. 6 as written); 'cost': m*d charged in g when a "
        "cell is entered (optimal for length + sum of m*d)",
        choices=("paper", "cost"),
        engine=False,
    ),
    ParamSpec(
        "safety_rule",
        str,
        "penalty",
        "'penalty': the safety condition is the penalty; 'reject': never enter a node inside "
        "the safety distance unless no path avoids it (then fall back to the penalty)",
        choices=("penalty", "reject"),
        engine=False,
    ),
    ParamSpec(
        "outside",
        str,
        "blocked",
        "whether cells off the map count as obstacles in the security matrix",
        choices=("blocked", "free"),
        engine=False,
    ),
)
# Nav2's inflation layer (planners.costs.inflation): the robot and the decay, in metres.
INFLATION_PARAMS = (
    ParamSpec(
        "robot_radius_m",
        float,
        NAV2_ROBOT_RADIUS_M,
        "the robot's inscribed radius in metres (cells within it cost 253 and are not entered); "
        "converted with the map's resolution",
        bounds=(0.0, None),
        engine=False,
        map_length="m",
    ),
    ParamSpec(
        "inflation_radius_m",
        float,
        NAV2_INFLATION_RADIUS_M,
        "how far from obstacles the inflation cost reaches, in metres (at least robot_radius_m)",
        bounds=(0.0, None),
        engine=False,
        map_length="m",
    ),
    ParamSpec(
        "cost_scaling_factor",
        float,
        NAV2_COST_SCALING_FACTOR,
        "decay of the inflation cost, per metre: 252 * exp(-factor * (d - robot_radius_m))",
        bounds=(0.0, MAX_FACTOR),
        engine=False,
    ),
)
COST_TRAVEL_MULTIPLIER = ParamSpec(
    "cost_travel_multiplier",
    float,
    2.0,
    "Smac Planner 2D: a move costs its length * (1 + multiplier * cost / 252)",
    bounds=(0.0, MAX_FACTOR),
    engine=False,
)
THETA_STAR_WEIGHTS = (
    ParamSpec(
        "w_euc_cost",
        float,
        1.0,
        "Nav2 Theta*: weight of a segment's length",
        bounds=(0.0, MAX_FACTOR),
        engine=False,
    ),
    ParamSpec(
        "w_traversal_cost",
        float,
        2.0,
        "Nav2 Theta*: weight of (cost / 252)^2 per unit length in each cell a segment crosses",
        bounds=(0.0, MAX_FACTOR),
        engine=False,
    ),
)
HYBRID_SWITCHES = (
    ParamSpec("bidirectional", bool, True, "search from both ends (OpenList1/OpenList2)"),
    ParamSpec("jps", bool, True, "expand jump points only (Jump Point Search)"),
    ParamSpec("safety", bool, True, "apply the security weight square matrix", engine=False),
)
# The paper's method stops as the paper says: when a jump point is in both open lists.
STOP_PAPER = replace(STOP, default="first-meeting")


def _with_path_options(spec: PlannerSpec) -> PlannerSpec:
    """``spec`` with those of :data:`SMOOTHER_PARAMS` that it lacks after ``keep_clearance``, if
    it smooths at all (a planner may declare one itself, with its own default), and with OMPL's
    simplifier last, for every planner; a simplified path is not optimal."""
    names = spec.param_names
    params = spec.params
    if "keep_clearance" in names:
        at = names.index("keep_clearance") + 1
        extra = tuple(p for p in SMOOTHER_PARAMS if p.name not in names)
        params = (*params[:at], *extra, *params[at:])
    return replace(
        spec,
        params=(*params, OMPL_SIMPLIFIER),
        not_optimal_when={**spec.not_optimal_when, OMPL_SIMPLIFIER.name: OMPL_SIMPLIFIERS},
    )


PLANNERS: dict[str, PlannerSpec] = {
    spec.name: _with_path_options(spec)
    for spec in (
        PlannerSpec(
            "dijkstra",
            "Dijkstra's algorithm (A* with h = 0)",
            (MOVEMENT, SMOOTH, KEEP_CLEARANCE),
            lambda problem: AStarEngine(problem, use_heuristic=False),
        ),
        PlannerSpec(
            "astar",
            "A*, f = g + h (the paper's traditional A*, eq. 1)",
            (MOVEMENT, SMOOTH, KEEP_CLEARANCE),
            AStarEngine,
        ),
        PlannerSpec(
            "bidirectional-astar",
            "bidirectional A* (eq. 2), alternating one expansion per direction",
            (MOVEMENT, STOP, POTENTIAL, SMOOTH, KEEP_CLEARANCE),
            BidirectionalAStarEngine,
            not_optimal_when=_FIRST_MEETING,
        ),
        PlannerSpec(
            "jps",
            "Jump Point Search (Harabor & Grastien 2011)",
            (MOVEMENT, SCAN, SMOOTH, KEEP_CLEARANCE),
            JPSEngine,
            uniform_cost=True,
        ),
        PlannerSpec(
            "jps-plus",
            "JPS+ (Harabor & Grastien 2014): jump distances precomputed once per map",
            (MOVEMENT, SMOOTH, KEEP_CLEARANCE),
            lambda problem: JPSEngine(problem, scan="plus"),
            uniform_cost=True,
        ),
        PlannerSpec(
            "bidirectional-jps",
            "bidirectional JPS, OpenList1/OpenList2 alternating one jump point (paper §II.B)",
            (MOVEMENT, STOP, SCAN, SMOOTH, KEEP_CLEARANCE),
            BidirectionalJPSEngine,
            not_optimal_when=_FIRST_MEETING,
            uniform_cost=True,
        ),
        PlannerSpec(
            "safe-astar",
            "A* with the paper's security weight square matrix (§II.C, eq. 6)",
            (MOVEMENT, *SAFETY_PARAMS, SMOOTH, KEEP_CLEARANCE),
            AStarEngine,
            optimal=safe_astar_is_optimal,
            costs=safety_costs,
        ),
        PlannerSpec(
            "improved-hybrid-astar",
            "the paper's improved hybrid A* (§II.D): bidirectional JPS + safety matrix + "
            "spline; a grid planner, not Dolgov's kinematic Hybrid A*",
            (
                MOVEMENT,
                *HYBRID_SWITCHES,
                STOP_PAPER,
                *SAFETY_PARAMS,
                replace(SMOOTH, default=True),
                KEEP_CLEARANCE,
                SCAN,
            ),
            hybrid_engine,
            optimal=hybrid_is_optimal,
            costs=safety_costs,
            cost_model="length + m*d per cell entered (penalty='cost'), else length",
        ),
        PlannerSpec(
            "theta-star",
            "Theta* (Nash, Daniel, Koenig & Felner, JAIR 2010): any-angle A*, exact line of "
            "sight; not optimal, never longer than the grid optimum",
            (MOVEMENT,),
            lambda problem: ThetaStarEngine(problem, lazy=False),
            optimal=False,
            cost_model="Euclidean length",
            any_angle=True,
        ),
        PlannerSpec(
            "lazy-theta-star",
            "Lazy Theta* (Nash, Koenig & Tovey, AAAI 2010): line of sight checked on expansion; "
            "not optimal, not bounded by the grid optimum",
            (MOVEMENT,),
            lambda problem: ThetaStarEngine(problem, lazy=True),
            optimal=False,
            cost_model="Euclidean length",
            any_angle=True,
        ),
        PlannerSpec(
            "nav2-smac-2d",
            "A* over Nav2's inflation cost as Smac Planner 2D charges it (nav2_smac_planner "
            "Node2D); optimal for that cost",
            (MOVEMENT, *INFLATION_PARAMS, COST_TRAVEL_MULTIPLIER, SMOOTH, KEEP_CLEARANCE),
            AStarEngine,
            costs=smac_2d_costs,
            cost_model="sum of step * (1 + cost_travel_multiplier * c / 252), c of the cell "
            "entered; cells of cost >= 253 not entered",
        ),
        PlannerSpec(
            "nav2-theta-star",
            "cost-aware Lazy Theta* over Nav2's inflation cost as Nav2's Theta* planner charges "
            "it; not optimal",
            (MOVEMENT, *INFLATION_PARAMS, *THETA_STAR_WEIGHTS),
            lambda problem: ThetaStarEngine(problem, lazy=True),
            optimal=False,
            costs=theta_star_costs,
            cost_model="sum over segments of (w_euc_cost + w_traversal_cost * (c / 252)^2) * "
            "length inside each cell; cells of cost >= 253 not entered",
            any_angle=True,
        ),
        PlannerSpec(
            "lpa-star",
            "LPA* (Koenig & Likhachev 2002): A* that repairs its search after map changes",
            (MOVEMENT, SMOOTH, KEEP_CLEARANCE),
            LPAStarEngine,
            takes_priority_bias=False,
        ),
        PlannerSpec(
            "dstar-lite",
            "D* Lite (Koenig & Likhachev 2002): backward LPA* whose start, the robot, moves",
            (MOVEMENT, SMOOTH, KEEP_CLEARANCE),
            DStarLiteEngine,
            takes_priority_bias=False,
        ),
    )
}
