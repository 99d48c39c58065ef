"""An OMPL problem for a grid query: state space, exact validity checking, start and goal.

States live in ``ob.RealVectorStateSpace(2)`` in *cell units*, the same frame as everywhere in
the project: cell ``(x, y)`` is the square ``[x, x + 1) × [y, y + 1)``, so the space's bounds
are ``[0, W] × [0, H]`` and a grid cell's state is its centre ``(x + 0.5, y + 0.5)``. Metres are
cells × ``resolution_m``.

Validity is exact on the grid. A state is valid when it lies in a free cell. A motion is valid
when the straight segment meets only free cells
(:func:`planners.geometry.traversal.segment_is_free`, with the movement model's corner rule); OMPL's
default discrete motion checking would let segments cross thin walls and clip corners (at the
default resolution 26 of 100 crossings of a one-cell wall pass as valid). The checker also
implements ``clearance()``, from the exact clearance of :mod:`planners.geometry.clearance`.

The checkers count their work (state checks, motion checks, valid motions, cells examined) and
the time spent inside them, per setup and from their last reset: :func:`checker_counts`,
:func:`reset_checker_counts`; :func:`run_check_counts` for a Benchmark run's checks without the
Benchmark's own checks of the returned path.
OMPL's own ``valid segment fraction`` counts only its built-in validator and is 0 with this
one; :attr:`CheckerCounts.valid_motion_fraction` is the true value.

Because a planner calls them all the time it plans, the checkers are also where a planner's best
cost can be watched from Python without a thread of its own (:func:`watch_best_cost`): the
2.0.1 binding cannot take a Python intermediate-solution callback, and OMPL's anytime planners
add their solution to the problem definition only when they return.

Objects follow the OMPL 2.0.1 binding's rules: no ``SpaceInformation`` is stored on a checker
(the arrays it needs are captured instead), and every state comes from ``si.allocState()`` and
is never freed by hand.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np
from ompl import base as ob
from ompl import geometric as og

from maps.grid import GridMap
from planners.errors import QueryError
from planners.geometry.clearance import clearances
from planners.geometry.traversal import segment_check
from planners.grid.problem import Cell, occupancy_of

# Each checked call reads the clock twice: its own cost, measured in benchmarks/ompl_checkers.py,
# is stated in CheckerCounts.
_clock = time.perf_counter


class _Shared:
    """What a setup's two checkers share: the counts at the first ``clearance()`` query since
    the last reset (:func:`run_check_counts`) and the watch on a best cost
    (:func:`watch_best_cost`)."""

    __slots__ = ("best_cost", "events", "last", "motion", "origin", "period_s", "snapshot", "state")

    def __init__(self) -> None:
        self.state: _StateTally | None = None
        self.motion: _MotionTally | None = None
        self.snapshot: CheckerCounts | None = None
        self.best_cost: Callable[[], float] | None = None
        self.events: list[tuple[float, float]] = []
        self.last = math.inf
        self.origin = 0.0
        self.period_s = math.inf

    def counts(self) -> CheckerCounts:
        """Both checkers' counts now (zero for a checker that shares nothing with this one)."""
        state, motion = self.state, self.motion
        if state is None or motion is None:
            return CheckerCounts()
        return _tally_counts(state, motion)

    def poll(self, now: float) -> None:
        """Read the watched best cost; keep it, with the time since the watch began, when it
        changed to a finite value; poll again ``period_s`` later. On every check that is due,
        so kept short (half of it the planner's ``bestCost()``)."""
        value = self.best_cost()
        if value != self.last:
            self.last = value
            if value < math.inf:
                self.events.append((now - self.origin, value))
        self.state.due = self.motion.due = now + self.period_s

    def _due(self, when: float) -> None:
        for tally in (self.state, self.motion):
            if tally is not None:
                tally.due = when


class _StateTally:
    """What ``isValid`` reads and counts, on a plain object: reading an attribute of a nanobind
    instance (the checker) costs several times as much as one of a slotted object
    (``benchmarks/ompl_checkers.py``). ``due``: when a check polls the watched best cost next
    (infinite when nothing is watched)."""

    __slots__ = ("checks", "due", "h", "rows", "shared", "time_s", "w")


class GridValidityChecker(ob.StateValidityChecker):
    """Valid: the state lies in a free cell of the map; ``clearance()`` is the exact distance
    to the nearest blocked cell (the map's edge counts as blocked).

    Each ``isValid`` call is counted and timed (:func:`checker_counts`). ``shared``: what it
    shares with the setup's motion validator (:func:`make_setup` passes one; else its own).
    """

    def __init__(
        self, si: ob.SpaceInformation, occupancy: np.ndarray, shared: _Shared | None = None
    ) -> None:
        super().__init__(si)
        self._occupancy = np.ascontiguousarray(occupancy, dtype=np.bool_)
        tally = _StateTally()
        tally.rows = self._occupancy.tolist()  # list lookups are faster than numpy scalars here
        tally.h, tally.w = self._occupancy.shape
        tally.due = math.inf
        tally.shared = shared if shared is not None else _Shared()
        tally.shared.state = tally
        self._tally = tally
        self.reset_counts()

    def reset_counts(self) -> None:
        """Start counting afresh."""
        self._tally.checks = 0
        self._tally.time_s = 0.0

    def isValid(self, state, *args) -> bool:
        t0 = _clock()
        tally = self._tally
        x = state[0]
        y = state[1]
        valid = 0.0 <= x < tally.w and 0.0 <= y < tally.h and not tally.rows[int(y)][int(x)]
        tally.checks += 1
        t1 = _clock()
        tally.time_s += t1 - t0
        if t1 >= tally.due:  # outside the check's own time
            tally.shared.poll(t1)
        return valid

    def clearance(self, state, *args) -> float:
        # Not counted: only the Benchmark's solution-clearance metric calls it, after the
        # planner returned and before it checks the path. Its first call since the last reset
        # therefore closes the planner's own checks (run_check_counts) and its watch.
        shared = self._tally.shared
        if shared.snapshot is None:
            shared.snapshot = shared.counts()
            shared._due(math.inf)
        point = np.array([[state[0], state[1]]], dtype=np.float64)
        return float(clearances(self._occupancy, point)[0])


def _compiled_entry(kernel, *example_args):
    """The compiled code of a numba ``kernel`` for the types of ``example_args``, callable
    without numba's per-call type dispatch (more than half of a call on a short segment,
    ``benchmarks/ompl_checkers.py``).

    Only for arguments of exactly those types; where this numba has no such entry point, the
    kernel itself.
    """
    kernel(*example_args)  # compile, or load from the cache, outside any timed run
    try:
        return kernel.overloads[tuple(numba.typeof(a) for a in example_args)].entry_point
    except (AttributeError, KeyError):
        return kernel


class _MotionTally:
    """What ``checkMotion`` reads and counts, on a plain object (see :class:`_StateTally`)."""

    __slots__ = (
        "cells",
        "checks",
        "corner_cutting",
        "due",
        "kernel",
        "occupancy",
        "shared",
        "time_s",
        "valid",
    )


class GridMotionValidator(ob.MotionValidator):
    """Exact motion checking: the segment between two states meets only free cells.

    Each ``checkMotion`` call is counted, with its verdict and the cells it examined
    (:func:`planners.geometry.traversal.segment_check`), and timed (:func:`checker_counts`).
    ``shared``: as :class:`GridValidityChecker`'s.
    """

    def __init__(
        self,
        si: ob.SpaceInformation,
        occupancy: np.ndarray,
        corner_cutting: bool,
        shared: _Shared | None = None,
    ) -> None:
        super().__init__(si)
        tally = _MotionTally()
        tally.due = math.inf
        tally.shared = shared if shared is not None else _Shared()
        tally.shared.motion = tally
        tally.occupancy = np.ascontiguousarray(occupancy, dtype=np.bool_)
        tally.corner_cutting = bool(corner_cutting)
        # the arguments' types are fixed here (C-contiguous bool array, floats, bool): the
        # only types the entry point is ever called with
        tally.kernel = _compiled_entry(
            segment_check, tally.occupancy, 0.5, 0.5, 0.5, 0.5, tally.corner_cutting
        )
        self._tally = tally
        self.reset_counts()

    def reset_counts(self) -> None:
        """Start counting afresh."""
        tally = self._tally
        tally.checks = tally.valid = tally.cells = 0
        tally.time_s = 0.0

    def checkMotion(self, s1, s2, *args) -> bool:
        t0 = _clock()
        tally = self._tally
        n = tally.kernel(tally.occupancy, s1[0], s1[1], s2[0], s2[1], tally.corner_cutting)
        tally.checks += 1
        if n > 0:
            tally.valid += 1
            tally.cells += n
        else:
            tally.cells -= n
        t1 = _clock()
        tally.time_s += t1 - t0
        if t1 >= tally.due:  # outside the check's own time
            tally.shared.poll(t1)
        return n > 0


def make_setup(
    grid: GridMap | np.ndarray, start: Cell, goal: Cell, *, movement: str = "8"
) -> og.SimpleSetup:
    """A ``SimpleSetup`` for the query ``start`` → ``goal`` (cells ``(x, y)``) on ``grid``.

    The space is 2-D in cell units with bounds ``[0, W] × [0, H]``; the validity checker, the
    exact motion validator and a path-length objective are set, and start and goal are the
    cells' centres. The checkers start with zero counts (:func:`checker_counts`), and the
    motion check's compiled kernel is loaded here, not in a planner's first timed check.

    Parameters
    ----------
    grid : GridMap or ndarray of bool
        The map (``True`` = blocked).
    start, goal : tuple of int
        Free cells.
    movement : str
        The movement model whose corner rule the motion validator applies.

    Examples
    --------
    >>> import numpy as np
    >>> ss = make_setup(np.zeros((4, 6), bool), (0, 0), (5, 3))
    >>> ss.getSpaceInformation().getStateDimension()
    2
    """
    occupancy = occupancy_of(grid)
    for what, (x, y) in (("start", start), ("goal", goal)):
        h, w = occupancy.shape
        if not (0 <= x < w and 0 <= y < h) or occupancy[y, x]:
            raise QueryError(f"{what} ({x}, {y}) is not a free cell of the {w}x{h} map")
    h, w = occupancy.shape
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(w))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(h))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    shared = _Shared()
    ss.setStateValidityChecker(GridValidityChecker(si, occupancy, shared))
    si.setMotionValidator(
        GridMotionValidator(si, occupancy, movement == "8-corner-cutting", shared)
    )
    s, g = si.allocState(), si.allocState()
    s[0], s[1] = start[0] + 0.5, start[1] + 0.5
    g[0], g[1] = goal[0] + 0.5, goal[1] + 0.5
    ss.setStartAndGoalStates(s, g)
    # Path length is what the optimising baselines (RRT*, PRM*, BIT* ...) minimise; a C++
    # objective, because a Python objective deadlocks PRM: the main thread holds the GIL while
    # it waits for the graph's mutex, which PRM's thread holds while it calls the objective.
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    return ss


@dataclass(frozen=True)
class CheckerCounts:
    """The work a setup's checkers did: calls, cells and the time spent inside them.

    Counted by the checkers of :func:`make_setup` from their last reset on. Work in these units
    does not depend on the language a checker is written in; the times do, and they cover the
    Python bodies only: the C++ → Python crossing of each call (``checkMotion``'s, which wraps
    two states, about twice ``isValid``'s) is outside them, and the timing itself adds two
    clock reads to each call; ``benchmarks/ompl_checkers.py`` measures both.

    Attributes
    ----------
    state_checks : int
        ``isValid`` calls.
    motion_checks : int
        ``checkMotion`` calls.
    valid_motions : int
        Motion checks that found the motion free.
    cells_examined : int
        Cells the motion checks examined: per check, the cells the segment meets in order
        from its first state, up to and including the first blocked one
        (:func:`planners.geometry.traversal.segment_check`).
    state_time_s, motion_time_s : float
        Seconds spent inside ``isValid`` and inside ``checkMotion``.

    Examples
    --------
    >>> import numpy as np
    >>> ss = make_setup(np.zeros((4, 6), bool), (0, 0), (5, 3))
    >>> si = ss.getSpaceInformation()
    >>> a, b = si.allocState(), si.allocState()
    >>> a[0], a[1], b[0], b[1] = 0.5, 0.5, 3.5, 0.5
    >>> si.checkMotion(a, b), si.isValid(b)
    (True, True)
    >>> counts = checker_counts(ss)
    >>> counts.motion_checks, counts.cells_examined, counts.state_checks
    (1, 4, 1)
    >>> counts.valid_motion_fraction
    1.0
    """

    state_checks: int = 0
    motion_checks: int = 0
    valid_motions: int = 0
    cells_examined: int = 0
    state_time_s: float = 0.0
    motion_time_s: float = 0.0

    @property
    def time_s(self) -> float:
        """Seconds spent inside both checkers."""
        return self.state_time_s + self.motion_time_s

    @property
    def valid_motion_fraction(self) -> float:
        """``valid_motions / motion_checks``: what OMPL's ``valid segment fraction`` means, NaN
        without motion checks (OMPL's log then records no value)."""
        return self.valid_motions / self.motion_checks if self.motion_checks else float("nan")

    def __sub__(self, other: CheckerCounts) -> CheckerCounts:
        return CheckerCounts(
            **{name: getattr(self, name) - getattr(other, name) for name in _COUNT_FIELDS}
        )


_COUNT_FIELDS = tuple(CheckerCounts.__dataclass_fields__)


def _checkers(ss: og.SimpleSetup) -> tuple[GridValidityChecker, GridMotionValidator]:
    checker = ss.getStateValidityChecker()
    validator = ss.getSpaceInformation().getMotionValidator()
    if not isinstance(checker, GridValidityChecker) or not isinstance(
        validator, GridMotionValidator
    ):
        raise TypeError(
            "the setup's checkers are not those of planners.ompl.make_setup (found "
            f"{type(checker).__name__} and {type(validator).__name__}): nothing is counted"
        )
    return checker, validator


def checker_counts(ss: og.SimpleSetup) -> CheckerCounts:
    """The work ``ss``'s checkers did since they were made or last reset.

    Parameters
    ----------
    ss : og.SimpleSetup
        From :func:`make_setup`; each setup counts for itself.

    Returns
    -------
    CheckerCounts
        Every check that reached the checkers: the planner's, and any other caller's (an OMPL
        Benchmark checks each run's solution path after the planner returns; see
        :func:`run_check_counts`).

    Raises
    ------
    TypeError
        When ``ss``'s checkers are not those of :func:`make_setup`.
    """
    checker, validator = _checkers(ss)
    return _tally_counts(checker._tally, validator._tally)


def reset_checker_counts(ss: og.SimpleSetup) -> None:
    """Set every count of ``ss``'s checkers to zero (an OMPL Benchmark's pre-run event, say),
    :func:`run_check_counts`'s closing count included.

    Raises
    ------
    TypeError
        When ``ss``'s checkers are not those of :func:`make_setup`.
    """
    for part in _checkers(ss):
        part.reset_counts()
    _shared(ss).snapshot = None


def run_check_counts(ss: og.SimpleSetup) -> CheckerCounts:
    """The checks a planner's run made, without the checks an OMPL Benchmark makes of the
    path it returned: calls, cells and times exactly as counted, from the last reset on.

    After ``solve`` returns, ``Benchmark.benchmark`` computes the solution path's clearance
    (``PathGeometric.clearance()``, which queries the state checker's ``clearance()`` for each
    state) before it checks the path (``correct solution`` and ``correct solution strict``);
    no planner of this project asks for a clearance while it plans. So the counts at the first
    ``clearance()`` query since the last reset are the planner's; without one (no solution
    path, nothing checked after the run), the current counts are: counted, never replayed and
    subtracted, so no time here can be negative.

    Parameters
    ----------
    ss : og.SimpleSetup
        From :func:`make_setup`.

    Raises
    ------
    TypeError
        When ``ss``'s checkers are not those of :func:`make_setup`.

    Examples
    --------
    >>> import numpy as np
    >>> ss = make_setup(np.zeros((4, 6), bool), (0, 0), (5, 3))
    >>> si = ss.getSpaceInformation()
    >>> state = si.allocState()
    >>> state[0], state[1] = 1.5, 1.5
    >>> si.isValid(state), si.getStateValidityChecker().clearance(state) > 0, si.isValid(state)
    (True, True, True)
    >>> run_check_counts(ss).state_checks, checker_counts(ss).state_checks
    (1, 2)
    """
    shared = _shared(ss)
    return shared.snapshot if shared.snapshot is not None else shared.counts()


def watch_best_cost(ss: og.SimpleSetup, best_cost: Callable[[], float], *, period_s: float) -> None:
    """Watch a planner's best cost through ``ss``'s checkers, from the next check until
    :func:`stop_watch`.

    The next check and then every check that comes at least ``period_s`` after the last poll
    call ``best_cost`` (after the check's own clock stopped: polls are not in the checkers'
    time, but they are in the planner's) and keep its value, with the seconds since this call,
    whenever it changes. Called in a Benchmark's pre-run event, the last thing before the
    run's clock starts, the times count as OMPL's ``time`` does; a planner checks states or
    motions every few microseconds while it plans, so a change is seen within about
    ``period_s`` of it (later only where the planner's thread did not run, and not at all when
    the planner made no check between its change and its return). The watch ends by itself at
    the first ``clearance()`` query (the Benchmark's, after the planner returned; see
    :func:`run_check_counts`).

    Parameters
    ----------
    ss : og.SimpleSetup
        From :func:`make_setup`.
    best_cost : callable
        Returns the planner's best cost so far as a float (infinite before its first
        solution), e.g. ``lambda: planner.bestCost().value()`` for RRT*, Informed RRT* or BIT*.
    period_s : float
        The least time between two polls (positive).

    Raises
    ------
    TypeError
        When ``ss``'s checkers are not those of one :func:`make_setup`.
    ValueError
        When ``period_s`` is not positive.

    Examples
    --------
    >>> import numpy as np
    >>> ss = make_setup(np.zeros((4, 6), bool), (0, 0), (5, 3))
    >>> si = ss.getSpaceInformation()
    >>> state = si.allocState()
    >>> state[0], state[1] = 1.5, 1.5
    >>> costs = iter([math.inf, 9.0, 9.0, 7.5])
    >>> watch_best_cost(ss, lambda: next(costs), period_s=1e-9)
    >>> for _ in range(4):
    ...     _ = si.isValid(state)
    >>> [cost for _, cost in stop_watch(ss)]
    [9.0, 7.5]
    """
    if not period_s > 0:
        raise ValueError(f"period_s must be positive, got {period_s!r}")
    checker, validator = _checkers(ss)
    shared = checker._tally.shared
    if validator._tally.shared is not shared:
        raise TypeError("the setup's checkers were not made together by make_setup")
    shared.best_cost = best_cost
    shared.events = []
    shared.last = math.inf
    shared.period_s = float(period_s)
    shared._due(-math.inf)
    shared.origin = _clock()


def stop_watch(ss: og.SimpleSetup) -> list[tuple[float, float]]:
    """End :func:`watch_best_cost`'s watch and return what it saw.

    The watch lets go of ``best_cost``: a checker that kept a planner alive would close a
    reference cycle through C++ that Python's collector cannot see.

    Returns
    -------
    list of (float, float)
        ``(seconds since the watch began, best cost)`` at every change to a finite
        best cost that a poll saw, in time order; empty when nothing was watched.

    Raises
    ------
    TypeError
        When ``ss``'s checkers are not those of :func:`make_setup`.
    """
    shared = _shared(ss)
    shared._due(math.inf)
    shared.best_cost = None
    events, shared.events = shared.events, []
    return events


def _tally_counts(state: _StateTally, motion: _MotionTally) -> CheckerCounts:
    return CheckerCounts(
        state_checks=state.checks,
        motion_checks=motion.checks,
        valid_motions=motion.valid,
        cells_examined=motion.cells,
        state_time_s=state.time_s,
        motion_time_s=motion.time_s,
    )


def _shared(ss: og.SimpleSetup) -> _Shared:
    checker, _ = _checkers(ss)
    return checker._tally.shared
