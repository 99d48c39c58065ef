"""Compiling the kernels ahead of any clock: :func:`warm_up`, and the one-line notice that they
are compiling (the first use of a kernel on a cold cache takes seconds, later ones load it)."""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from planners import registry
from planners.grid.movement import MOVEMENTS
from planners.grid.problem import make_problem
from planners.kernels.paths import cells_of, geometry
from planners.kernels.state import UNLIMITED
from planners.lookup import grid_planner_spec
from planners.smoothing.smoothers import SMOOTHERS, smooth_path, tight_turns

logger = logging.getLogger(__name__)
# Says, once a compilation has taken longer than COMPILE_NOTICE_S, what is compiling and that
# it happens once: a loaded cache answers well within that. The command line prints it.
compile_notices = logging.getLogger("planners.compile")

COMPILE_NOTICE_S = 2.0

_notice_open = threading.Event()

_warm: set[str] = set()


def warm_up(planners: Iterable[str] | None = None) -> float:
    """Compile (or load from numba's cache) the kernels of ``planners`` (default: all), and the
    smoothers' when one of them smooths.

    Every timed run does this implicitly before its clock starts; call it to pay the cost up
    front and to know it.

    Returns
    -------
    float
        Seconds spent compiling or loading.
    """
    names = (
        list(registry.PLANNERS)
        if planners is None
        else [grid_planner_spec(n).name for n in planners]
    )
    t0 = time.perf_counter()
    with compile_notice("the kernels of " + ", ".join(names)):
        _warm_up(names)
    elapsed = time.perf_counter() - t0
    logger.info("warm-up of %s took %.3f s", ", ".join(names), elapsed)
    return elapsed


def _warm_up(names: list[str]) -> None:
    for name in names:
        ensure_compiled(name)
    # The smoothers too, so that a planner's first smoothed run does not load them in its time.
    if any("smooth" in registry.PLANNERS[name].param_names for name in names):
        for corner_cutting in (False, True):
            ensure_smoother_compiled(
                {
                    "corner_cutting": corner_cutting,
                    "keep_clearance": True,
                    "min_turn_radius": 0.5,
                    "resolution_m": 1.0,
                }
            )


def ensure_compiled(name: str) -> None:
    """Run a planner on a tiny grid in every movement model and scan kind, path reconstruction
    included, so that every kernel it uses is compiled (or loaded from the cache) before any
    clock starts (each JPS scan kind has kernels of its own)."""
    if name in _warm:
        return
    spec = registry.PLANNERS[name]
    grid = np.zeros((3, 3), dtype=bool)
    with compile_notice(f"the {name} kernels"):
        _run_each_movement(spec, grid)
    _warm.add(name)


def _run_each_movement(spec: registry.PlannerSpec, grid: np.ndarray) -> None:
    """Every movement model and every scan choice (each JPS scan kind has kernels of its own)."""
    scans = next((p.choices for p in spec.params if p.name == "scan"), None)
    variants = [{}] if scans is None else [{"scan": scan} for scan in scans]
    for movement in MOVEMENTS:
        problem = make_problem(grid, (0, 0), (2, 2), movement)
        for variant in variants:
            engine = spec.make_engine(problem, spec.resolve({"movement": movement, **variant}))
            engine.advance(UNLIMITED)
            cells, jumps, _ = engine.route()
            geometry(cells, problem.padded_width)
            if jumps is not None:
                cells_of(jumps, problem.padded_width)
            cells_of(engine.expanded(), problem.padded_width)
            del engine  # returns its arrays to the pool, which resets them (compiled too)


def ensure_smoother_compiled(args: dict[str, Any]) -> None:
    """Run each smoother once on a tiny grid (per corner rule) before any smoothing is timed."""
    key = f"smoothers, corner cutting {args['corner_cutting']}"
    if key in _warm:
        return
    grid = np.zeros((3, 3), dtype=bool)
    with compile_notice("the smoothers' kernels"):
        for smoother in SMOOTHERS:
            smoothed = smooth_path(smoother, grid, [(0, 0), (1, 0), (2, 1), (2, 2)], **args)
            tight_turns(smoothed.points, args["min_turn_radius"])
    _warm.add(key)


@contextlib.contextmanager
def compile_notice(what: str) -> Iterator[None]:
    """Tell :data:`compile_notices`, in one line, what is compiling once it has taken
    COMPILE_NOTICE_S (a notice already running covers the ones inside it)."""
    if _notice_open.is_set():
        yield
        return
    _notice_open.set()
    timer = threading.Timer(
        COMPILE_NOTICE_S,
        compile_notices.info,
        (
            "compiling %s: numba does this once for this version of the code and caches "
            "them (a minute or so on a cold cache; later runs load them in seconds)",
            what,
        ),
    )
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        _notice_open.clear()
