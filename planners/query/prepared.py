"""What a planner call reuses from the calls before it: the planner's resolved parameters and
guarantee, its safety costs on the map and the problem's query-independent part.

A :class:`~maps.grid.GridMap` cannot change, so all of it is made once per (map, planner,
given parameters) and kept with the map (weakly: it goes when the map goes). A plain array may
change between two calls: of it nothing is kept, only the resolution of the parameters, which
does not depend on the map.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple

import numpy as np

from maps.grid import GridMap
from planners.costs.safety import SafetyCosts
from planners.grid.problem import GridProblem, ProblemTemplate, map_form, problem_template
from planners.registry import PlannerSpec

_NO_COSTS = SafetyCosts()


class Config(NamedTuple):
    """A planner's resolved parameters and its guarantee with them."""

    spec: PlannerSpec
    params: dict[str, Any]  # shared by every call: hand out copies only
    optimal: bool
    new_engine: Callable[[GridProblem], Any]  # spec.engine_maker(params)


class Prepared(NamedTuple):
    """What a query of one planner configuration on one map needs besides its two cells."""

    config: Config
    costs: SafetyCosts
    occupancy: np.ndarray
    name: str  # the map's name for messages (" 'name'", or "")
    # The problem's template when every query searches the map itself; None when the safety
    # costs make a grid of their own per query (rejected or blocked cells, the ends excepted).
    template: ProblemTemplate | None
    # Whether a query ends with its search (a template, no smoothing, no OMPL simplifier), so
    # that planners.solve needs no resumable Search unless it is given a budget.
    at_once: bool


# Bounds on what is kept, each cleared when full (a study uses a few dozen configurations).
_MAX_ENTRIES = 256
# Resolved configurations by planner and given parameters (their types too: ``smooth=1`` is
# refused where ``smooth=True`` is not, yet ``1 == True``).
_CONFIGS: dict[tuple, Config] = {}
# Per GridMap (by its id, with a weak reference that drops the entry when the map goes; a
# WeakKeyDictionary look-up costs more, it makes a reference each time).
_PREPARED: dict[int, tuple[weakref.ref, dict[tuple, Prepared]]] = {}


def prepared(spec: PlannerSpec, grid: GridMap | np.ndarray, given: Mapping[str, Any]) -> Prepared:
    """``spec`` with the parameters ``given`` on ``grid``, made or (for a GridMap) reused.

    Raises what :meth:`PlannerSpec.resolve`, the planner's safety costs and
    :func:`planners.grid.problem.problem_template` raise for bad parameters or a bad grid.
    """
    key: tuple | None = (id(spec),)
    if given:
        key = (id(spec), tuple(given.items()), tuple(map(type, given.values())))
        try:
            hash(key)
        except TypeError:  # an unhashable value: resolve() says what is wrong with it
            key = None
    per_map = None
    if isinstance(grid, GridMap):
        entry = _PREPARED.get(id(grid))
        if entry is not None and entry[0]() is grid:
            per_map = entry[1]
    hit = None if per_map is None or key is None else per_map.get(key)
    # The entry holds spec, so the id in its key is not reused while it lives.
    if hit is not None and hit.config.spec is spec:
        return hit
    config = _configuration(spec, key, given)
    made = _prepare(config, grid)
    if key is not None and isinstance(grid, GridMap):
        if per_map is None:
            per_map = _kept_with(grid)
        if len(per_map) >= _MAX_ENTRIES:
            per_map.clear()
        per_map[key] = made
    return made


def _kept_with(grid: GridMap) -> dict[tuple, Prepared]:
    """A new, empty store of what is prepared for ``grid``, dropped when ``grid`` is."""
    ident = id(grid)
    per_map: dict[tuple, Prepared] = {}
    _PREPARED[ident] = (weakref.ref(grid, lambda _: _PREPARED.pop(ident, None)), per_map)
    return per_map


def _configuration(spec: PlannerSpec, key: tuple | None, given: Mapping[str, Any]) -> Config:
    hit = None if key is None else _CONFIGS.get(key)
    if hit is not None and hit.spec is spec:
        return hit
    params = spec.resolve(given)
    config = Config(spec, params, spec.is_optimal(params), spec.engine_maker(params))
    if key is not None:
        if len(_CONFIGS) >= _MAX_ENTRIES:
            _CONFIGS.clear()
        _CONFIGS[key] = config
    return config


def _prepare(config: Config, grid: GridMap | np.ndarray) -> Prepared:
    costs = _NO_COSTS if config.spec.costs is None else config.spec.costs(grid, config.params)
    occupancy, _, name = map_form(grid)
    template = None
    if costs.rejected is None and costs.blocked is None:
        template = problem_template(
            grid,
            config.params["movement"],
            enter_cost=costs.enter_cost,
            priority_bias=costs.priority_bias,
            step_scale=costs.step_scale,
        )
        config.spec.check_costs(template.problem)  # once for every query the template poses
    params = config.params
    at_once = (
        template is not None
        and not params.get("smooth")
        and params.get("ompl_simplifier", "none") == "none"  # refused by Search
    )
    return Prepared(config, costs, occupancy, name, template, at_once)
