"""Grid planners' search times, taken apart from everything a run does after its search.

Inside OMPL's Benchmark a run's search follows the previous run's post-processing (the OMPL
path, smoothing, the metrics), which evicts the caches the search works in: two configurations
whose searches are identical read apart there, the one that smooths slower
(``benchmarks.search_isolation`` measures both readings).
So the study times the searches here, in the unit's process, before its Benchmark starts, with
nothing between two clocks but searches and their set-up (problem and tables).

Each configuration is timed in a *block* of its own: its first search of the query, untimed
(a warm-up, never a sample; its time is kept: the first block's is the query's cold run, caches
empty of it, a later one's follows the blocks before it), more untimed searches for at least
:data:`WARM_S` of wall time (at least one), then its ``runs`` timed searches back to back; run
``i`` gets the block's ``i``-th time. The blocks follow each
other in an order drawn from the unit's seed, so that no configuration always follows the same
one. The same blocks, warm-ups included, then time the *floor* query: from the start to a free
4-neighbour, one step, which times what any call costs on this map whatever the query (on the
paper's 10×10 and 20×20 maps most of a search's time).

Why blocks, and why the warm time: a search timed right after another configuration's search
is slower than in a run of its own, by an amount that depends on which configuration ran
before it, even with an untimed run of its own in between; and a unit process's first
searches stay slow for longer than one untimed run (with one, A*'s timed search on the paper's
10×10 map read slower in units of A* and the hybrid alone than in units of every grid
configuration, where it is seldom the first block). Either way a configuration's time depended
on which other configurations the experiment ran; ``benchmarks.verdict_stability`` runs the
paper's time verdicts with different companion configurations to check that it no longer
does.

A search time is :meth:`planners.Search.search_time_s`: the expansions and the reconstruction of
the found path, not the result, smoothing or metrics. The searches are deterministic, so the
Benchmark's runs search exactly what is timed here.
"""

from __future__ import annotations

import gc
import logging
import math
import random
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from maps.grid import GridMap
from planners.grid.problem import Cell
from planners.query.search import Search

logger = logging.getLogger(__name__)

# Expansions between two looks at the time limit (about a millisecond on a 512 × 512 map).
SLICE_EXPANSIONS = 4096

# Wall seconds of untimed searches before a configuration's timed ones (at least one search).
WARM_S = 0.005


@dataclass(frozen=True)
class SearchTimes:
    """One configuration's search times on one query (seconds).

    Attributes
    ----------
    runs : tuple of float
        One per run, in run order.
    warm_up_s : float
        The untimed warm-up search's time.
    floor : tuple of float
        One per run: the one-step query from the start (NaN when the start has no free
        4-neighbour).
    """

    runs: tuple[float, ...]
    warm_up_s: float
    floor: tuple[float, ...]


def floor_goal(grid: GridMap | np.ndarray, start: Cell) -> Cell | None:
    """The floor query's goal: the first free 4-neighbour of ``start`` (east, west, south,
    north), a legal single step under every movement model; ``None`` if there is none.

    >>> floor_goal(np.array([[0, 1], [0, 0]], bool), (0, 0))
    (0, 1)
    """
    occupancy = grid.occupancy if isinstance(grid, GridMap) else np.asarray(grid, dtype=bool)
    h, w = occupancy.shape
    x, y = start
    for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
        if 0 <= nx < w and 0 <= ny < h and not occupancy[ny, nx]:
            return (nx, ny)
    return None


def _timed_search(
    planner: str, grid: GridMap, start: Cell, goal: Cell, params: Mapping[str, Any], limit: float
) -> float:
    """One search's time, stopped like the Benchmark's run at the time limit."""
    search = Search(planner, grid, start, goal, **params)
    # No collection inside the clock: where one falls depends on what ran before (the order of
    # the configurations), not on the search (timeit pauses the collector alike).
    collecting = gc.isenabled()
    gc.disable()
    try:
        while not search.step(SLICE_EXPANSIONS):
            if search.search_time_s() >= limit:
                break
    finally:
        if collecting:
            gc.enable()
    return search.search_time_s()


def _blocks(
    configs: Mapping[str, tuple[str, Mapping[str, Any]]],
    grid: GridMap,
    start: Cell,
    goal: Cell,
    runs: int,
    limit: float,
    order: random.Random,
) -> tuple[dict[str, float], dict[str, list[float]]]:
    """Warm-up times and ``runs`` timed searches per configuration, each configuration's in a
    block of its own, the blocks in an order drawn from ``order``.

    A configuration whose warm-up search fails gets NaN times: its Benchmark runs fail the same
    way and say why.
    """
    warm_up: dict[str, float] = {}
    times: dict[str, list[float]] = {}
    for name in order.sample(list(configs), len(configs)):
        planner, params = configs[name]
        try:
            warm_up[name] = _timed_search(planner, grid, start, goal, params, limit)
        except Exception as exc:  # the unit's other configurations must still be timed
            logger.warning("%s: not timed: %s: %s", name, type(exc).__name__, exc)
            warm_up[name], times[name] = math.nan, [math.nan] * runs
            continue
        # Untimed again, at least once and for WARM_S of wall time: the timed searches then
        # find the caches (and the processor) as their own search leaves them, not as the
        # warm-up's set-up or a cold process did.
        since = time.perf_counter()
        _timed_search(planner, grid, start, goal, params, limit)
        while time.perf_counter() - since < WARM_S:
            _timed_search(planner, grid, start, goal, params, limit)
        times[name] = [
            _timed_search(planner, grid, start, goal, params, limit) for _ in range(runs)
        ]
    return warm_up, times


def time_searches(
    configs: Mapping[str, tuple[str, Mapping[str, Any]]],
    grid: GridMap,
    start: Cell,
    goal: Cell,
    *,
    runs: int,
    time_limit_s: float,
    seed: int,
) -> dict[str, SearchTimes]:
    """Time every grid configuration's search of one query, as the module docstring says.

    Parameters
    ----------
    configs : mapping
        Configuration name → ``(planner, parameters)`` (the planner's defaults fill the rest).
    grid : GridMap
        The map.
    start, goal : tuple of int
        The query.
    runs : int
        Timed searches per configuration.
    time_limit_s : float
        A search stops at this time, as the Benchmark's run would.
    seed : int
        Seeds the blocks' order (the unit's own seed, say).

    Returns
    -------
    dict
        Configuration name → :class:`SearchTimes`.

    Examples
    --------
    >>> grid = GridMap(np.zeros((8, 8), bool))
    >>> times = time_searches({"a": ("astar", {})}, grid, (0, 0), (7, 7), runs=2,
    ...                       time_limit_s=1.0, seed=1)
    >>> len(times["a"].runs), len(times["a"].floor), times["a"].warm_up_s > 0
    (2, 2, True)
    """
    if not configs:
        return {}
    order = random.Random(seed)
    warm_up, times = _blocks(configs, grid, start, goal, runs, time_limit_s, order)
    goal_of_floor = floor_goal(grid, start)
    if goal_of_floor is None:
        floors: dict[str, Sequence[float]] = {name: [math.nan] * runs for name in configs}
    else:
        floors = _blocks(configs, grid, start, goal_of_floor, runs, time_limit_s, order)[1]
    return {
        name: SearchTimes(tuple(times[name]), warm_up[name], tuple(floors[name]))
        for name in configs
    }
