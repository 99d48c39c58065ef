"""What our Python checkers cost OMPL's planners, before and after making them cheaper.

OMPL's sampling planners call the validity checker and the exact motion validator of
:func:`planners.ompl.make_setup` through the binding, once per state or motion. Two variants
run side by side in one process:

* ``before`` — the checkers of an earlier revision (``--before``, default ``c80c16c``: no
  counts, numba's dispatcher on every motion check), loaded from ``git show`` of its
  ``planners/geometry/traversal.py`` and ``planners/ompl/setup.py``;
* ``after`` — the checkers of this checkout, counting their work and timing themselves.

Measured, each variant in turn within every round (the order rotates), medians over the rounds:

1. ``isValid`` as C++ calls it: ``si.checkMotion`` of OMPL's discrete motion validator along
   an empty map's diagonal at a fine resolution (one call per state, thread CPU time per call);
   beside it OMPL's C++ ``AllValidStateValidityChecker`` and a Python checker that returns
   ``True`` (the crossing alone).
2. ``checkMotion`` as C++ calls it: ``PathGeometric.check()`` on a chain of free motions of
   RRT*'s lengths on the map (one call per motion); beside it a Python validator that returns
   ``True``.
3. ``si.isValid`` on uniformly random states of the map and ``si.checkMotion`` on the motions
   one RRT* run checked there (its mix of free and blocked motions), called from Python.
4. RRT* in ``SimpleSetup.solve(budget)`` on the map's query (the paper's on a paper map):
   iterations per run, and for ``after`` its own counts — the checks per run and per
   iteration, cells per motion check and the share of the run spent inside the checkers.
5. The parts of a call: the timing itself (a pair of ``time.perf_counter`` reads and the sum),
   an attribute read on a Python checker (a nanobind instance) against one on a slotted
   object, and ``segment_check`` on a short segment through numba's dispatcher against its
   compiled entry point.

Run with ``python -m benchmarks.ompl_checkers`` from the repository root (a git checkout).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import maps
from planners.geometry.traversal import segment_check
from planners.ompl import checker_counts, make_setup, reset_checker_counts
from planners.ompl import setup as after

ROOT = Path(__file__).resolve().parent.parent


def load_before(revision: str, folder: Path) -> ModuleType:
    """The ``planners.ompl.setup`` module of ``revision``, importing that revision's traversal;
    the other modules it imports are today's, under the names they had there."""
    renames = _renames(revision)
    sources = {}
    for name in ("planners/geometry/traversal.py", "planners/ompl/setup.py"):
        shown = _git("show", f"{revision}:{renames.get(name, name)}")
        if shown.returncode != 0:
            reason = (shown.stderr.strip().splitlines() or ["no output"])[0]
            raise ValueError(f"--before {revision}: git show cannot read {name} ({reason})")
        sources[name] = shown.stdout
    traversal = _module("before_traversal", folder, sources["planners/geometry/traversal.py"])
    names = {
        _dotted(old): importlib.import_module(_dotted(new))
        for new, old in renames.items()
        if new.startswith("planners/") and new.endswith(".py") and not new.endswith("__init__.py")
    }
    names["planners.geometry.traversal"] = traversal
    names[_dotted(renames.get("planners/geometry/traversal.py", ""))] = traversal
    names.pop("", None)
    current = {name: sys.modules.get(name) for name in names}
    sys.modules.update(names)  # what the old setup imports
    try:
        return _module("before_setup", folder, sources["planners/ompl/setup.py"])
    finally:
        for name, module in current.items():
            if module is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = module


def _git(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=ROOT, check=False, capture_output=True, text=True)


def _renames(revision: str) -> dict[str, str]:
    """Today's path of each file that git's rename detection finds moved since ``revision``,
    and the path it had there."""
    diff = _git("diff", "--name-status", "--find-renames", revision)
    moved = {}
    for line in diff.stdout.splitlines():
        status, *names = line.split("\t")
        if status.startswith("R"):
            moved[names[1]] = names[0]
    return moved


def _dotted(path: str) -> str:
    """``planners/geometry/traversal.py`` → ``planners.geometry.traversal``."""
    return path.removesuffix(".py").replace("/", ".") if path else ""


def _module(name: str, folder: Path, source: str) -> ModuleType:
    path = folder / f"{name}.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


class TrueChecker(ob.StateValidityChecker):
    """The crossing alone: a Python checker that does nothing."""

    def isValid(self, state, *args) -> bool:
        return True


class TrueValidator(ob.MotionValidator):
    """The crossing alone: a Python motion validator that does nothing."""

    def checkMotion(self, s1, s2, *args) -> bool:
        return True


def variant_setup(module: ModuleType, grid, start, goal) -> og.SimpleSetup:
    """``make_setup``'s problem with ``module``'s checkers."""
    ss = make_setup(grid, start, goal)
    if module is not after:
        si = ss.getSpaceInformation()
        ss.setStateValidityChecker(module.GridValidityChecker(si, grid.occupancy))
        si.setMotionValidator(module.GridMotionValidator(si, grid.occupancy, False))
    return ss


def thread_ns_per_call(fn: Callable[[], object], calls: int) -> float:
    t0 = time.thread_time_ns()
    fn()
    return (time.thread_time_ns() - t0) / calls


def state_loop(checker_of: Callable[[ob.SpaceInformation], ob.StateValidityChecker], states: int):
    """``si.checkMotion`` on an empty 50 x 50 map's diagonal: C++ calls ``isValid`` per state."""
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(50.0)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(checker_of(si))
    si.setStateValidityCheckingResolution(1.0 / states)
    si.setup()
    a, b = si.allocState(), si.allocState()
    a[0], a[1], b[0], b[1] = 0.5, 0.5, 49.5, 49.5
    calls = space.validSegmentCount(a, b)  # the discrete validator checks states 1 … n
    return (lambda: si.checkMotion(a, b)), calls, (si, a, b)


def free_chain(occ: np.ndarray, length: int, step: float, rng: np.random.Generator):
    """``length`` points, each in a free cell and visible from the one before, at most ``step``
    apart (RRT*'s range)."""
    h, w = occ.shape
    free = np.argwhere(~occ)
    y, x = free[rng.integers(len(free))] + 0.5
    points = [(x, y)]
    while len(points) < length:
        angle, r = rng.uniform(0, 2 * np.pi), rng.uniform(0.2, step)
        nx, ny = x + r * np.cos(angle), y + r * np.sin(angle)
        if 0 <= nx < w and 0 <= ny < h and segment_check(occ, x, y, nx, ny, False) > 0:
            x, y = nx, ny
            points.append((x, y))
    return points


def recorded_rrtstar_motions(grid, start, goal, budget: float) -> list[tuple]:
    """The motions one RRT* run checks, in order."""
    motions = []

    class Validator(after.GridMotionValidator):
        def checkMotion(self, s1, s2, *args) -> bool:
            motions.append((s1[0], s1[1], s2[0], s2[1]))
            return super().checkMotion(s1, s2)

    ss = make_setup(grid, start, goal)
    si = ss.getSpaceInformation()
    si.setMotionValidator(Validator(si, grid.occupancy, False))
    ss.setPlanner(og.RRTstar(si))
    ss.solve(budget)
    return motions


def python_loops(ss: og.SimpleSetup, states, motions):
    """``si.isValid`` over ``states`` and ``si.checkMotion`` over ``motions``, from Python."""
    si = ss.getSpaceInformation()
    held = []
    for x, y in states:
        s = si.allocState()
        s[0], s[1] = x, y
        held.append(s)
    pairs = []
    for x0, y0, x1, y1 in motions:
        a, b = si.allocState(), si.allocState()
        a[0], a[1], b[0], b[1] = x0, y0, x1, y1
        pairs.append((a, b))
    is_valid, check_motion = si.isValid, si.checkMotion

    def states_loop():
        for s in held:
            is_valid(s)

    def motions_loop():
        for a, b in pairs:
            check_motion(a, b)

    return states_loop, motions_loop


def rrtstar_run(ss: og.SimpleSetup, budget: float) -> dict:
    si = ss.getSpaceInformation()
    planner = og.RRTstar(si)
    ss.setPlanner(planner)
    ss.setup()
    counted = isinstance(ss.getStateValidityChecker(), after.GridValidityChecker)
    if counted:
        reset_checker_counts(ss)
    ss.solve(budget)
    out = {"iterations": planner.numIterations(), "time": ss.getLastPlanComputationTime()}
    if counted:
        c = checker_counts(ss)
        out.update(
            motion_checks=c.motion_checks,
            state_checks=c.state_checks,
            cells=c.cells_examined / max(c.motion_checks, 1),
            valid_fraction=c.valid_motion_fraction,
            checker_share=c.time_s / out["time"],
            motion_us=1e6 * c.motion_time_s / max(c.motion_checks, 1),
        )
    return out


def _loop_ns(body: Callable[[int], object], calls: int) -> float:
    """ns per iteration of ``body(calls)``'s loop, beyond an empty loop of as many turns."""
    t0 = time.thread_time_ns()
    body(calls)
    timed = time.thread_time_ns() - t0
    t0 = time.thread_time_ns()
    for _ in range(calls):
        pass
    return (timed - (time.thread_time_ns() - t0)) / calls


def clock_pair_ns(calls: int) -> float:
    """The timing's own cost per checked call: two clock reads and the sum."""
    clock = time.perf_counter

    def body(n):
        total = 0.0
        for _ in range(n):
            t = clock()
            total += clock() - t

    return _loop_ns(body, calls)


class _Slotted:
    __slots__ = ("value",)


def attribute_read_ns(obj: object, calls: int) -> float:
    """One attribute read on ``obj`` (``obj.value``)."""

    def body(n):
        for _ in range(n):
            obj.value  # noqa: B018 - the read is what is measured

    return _loop_ns(body, calls)


def kernel_call_ns(kernel: Callable, occ: np.ndarray, calls: int) -> float:
    """One ``segment_check``-typed call on a segment inside one cell."""

    def body(n):
        for _ in range(n):
            kernel(occ, 1.5, 1.5, 1.7, 1.6, False)

    return _loop_ns(body, calls)


def per_call_costs(grid, query, before: ModuleType, rounds: int, seed: int) -> dict:
    """Medians of ns per call for every loop of items 1–3 of the module docstring."""
    rng = np.random.default_rng(seed)
    occ = np.ascontiguousarray(grid.occupancy)
    variants = {"before": before, "after": after}
    empty = np.zeros((50, 50), dtype=bool)
    state_checkers = {
        "C++ AllValid": ob.AllValidStateValidityChecker,
        "Python return True": TrueChecker,
        "before": lambda si: before.GridValidityChecker(si, empty),
        "after": lambda si: after.GridValidityChecker(si, empty),
    }
    loops = {}
    for name, make in state_checkers.items():
        fn, calls, keep = state_loop(make, 50_000)
        loops["isValid, C++ loop", name] = (fn, calls, keep)
    chain = free_chain(occ, 5001, 14.142, rng)
    for name in ("Python return True", "before", "after"):
        ss = variant_setup(variants.get(name, after), grid, query.start, query.goal)
        si = ss.getSpaceInformation()
        if name == "Python return True":
            si.setMotionValidator(TrueValidator(si))
        path = og.PathGeometric(si)
        s = si.allocState()
        for x, y in chain:
            s[0], s[1] = x, y
            path.append(s)
        loops["checkMotion, C++ loop", name] = (path.check, len(chain) - 1, (ss, path))
    h, w = occ.shape
    states = list(zip(rng.uniform(0, w, 20_000), rng.uniform(0, h, 20_000), strict=True))
    motions = recorded_rrtstar_motions(grid, query.start, query.goal, 0.25)
    for name, module in variants.items():
        ss = variant_setup(module, grid, query.start, query.goal)
        states_loop, motions_loop = python_loops(ss, states, motions)
        loops["si.isValid from Python", name] = (states_loop, len(states), ss)
        loops["si.checkMotion from Python", name] = (motions_loop, len(motions), ss)
    samples = {key: [] for key in loops}
    # the parts of a call: the clock, attribute reads, numba's dispatch
    checker_si = make_setup(grid, query.start, query.goal).getSpaceInformation()
    checker = TrueChecker(checker_si)
    checker.value = slotted = _Slotted()
    slotted.value = 0
    entry = after._compiled_entry(segment_check, occ, 0.5, 0.5, 0.5, 0.5, False)
    parts = {
        ("clock pair", "timing"): lambda: clock_pair_ns(200_000),
        ("attribute read", "on a Python checker (nanobind instance)"): (
            lambda: attribute_read_ns(checker, 200_000)
        ),
        ("attribute read", "on a slotted object"): lambda: attribute_read_ns(slotted, 200_000),
        ("segment_check call", "through numba's dispatcher"): (
            lambda: kernel_call_ns(segment_check, occ, 200_000)
        ),
        ("segment_check call", "compiled entry point"): lambda: kernel_call_ns(entry, occ, 200_000),
    }
    samples.update({key: [] for key in parts})
    for r in range(rounds):
        for key in _rotated(list(loops), r):
            fn, calls, _ = loops[key]
            samples[key].append(thread_ns_per_call(fn, calls))
        for key, measure in parts.items():
            samples[key].append(measure())
    costs = {key: statistics.median(v) for key, v in samples.items()}
    costs["free motions", "share"] = float(
        np.mean([segment_check(occ, *m, False) > 0 for m in motions])
    )
    costs["motions", "count"] = len(motions)
    return costs


def rrtstar_runs(grid, query, before: ModuleType, runs: int, budget: float) -> dict:
    """RRT* runs of both variants, taking turns."""
    variants = {"before": before, "after": after}
    out = {k: [] for k in variants}
    for r in range(runs):
        for k in _rotated(list(variants), r):
            ss = variant_setup(variants[k], grid, query.start, query.goal)
            out[k].append(rrtstar_run(ss, budget))
    return out


def planned_query(name: str):
    """The map's query named ``paper`` (the paper maps have one), else its first."""
    queries = maps.entry(name).queries()
    named = [q for q in queries if q.name == "paper"] or list(queries)
    if not named:
        raise ValueError(f"--map {name}: the map has no query to plan")
    return named[0]


def main(argv: list[str] | None = None) -> int:
    """``python -m benchmarks.ompl_checkers``: a user's mistake is one line and status 2."""
    args = build_parser().parse_args(argv)
    try:
        return run(args)
    except (ValueError, KeyError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) else exc
        print(f"ompl_checkers: error: {message}", file=sys.stderr)
    return 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="c80c16c", help="the revision of the 'before' code")
    parser.add_argument("--map", default="paper-50x50")
    parser.add_argument("--budget", type=float, default=0.25, help="RRT*'s time per run (s)")
    parser.add_argument("--runs", type=int, default=15, help="RRT* runs per variant")
    parser.add_argument("--rounds", type=int, default=7, help="rounds of the per-call loops")
    parser.add_argument("--seed", type=int, default=1)
    return parser


def run(args: argparse.Namespace) -> int:
    ou.RNG.setSeed(args.seed)
    grid = maps.load(args.map)
    query = planned_query(args.map)
    with tempfile.TemporaryDirectory() as folder:
        before = load_before(args.before, Path(folder))
        # compile or load every kernel before anything is timed (``after``'s is loaded when
        # its validator is made)
        sys.modules["before_traversal"].segment_is_free(grid.occupancy, 0.5, 0.5, 0.5, 0.5, False)
        costs = per_call_costs(grid, query, before, args.rounds, args.seed)
        runs = rrtstar_runs(grid, query, before, args.runs, args.budget)
    report(args, query, costs, runs)
    return 0


def report(args, query, costs: dict, runs: dict) -> None:
    print(f"Map {args.map}, query {query.start} -> {query.goal}; 'before' = {args.before}.")
    print(f"Load average at the end: {os.getloadavg()[0]:.1f}.")
    print()
    print(f"ns per call, thread CPU time, median of {args.rounds} rounds:")
    print()
    print("| call | checker | ns per call |")
    print("|---|---|---:|")
    labels = {
        "isValid, C++ loop": "isValid, called by C++ (discrete validator, 50k states)",
        "checkMotion, C++ loop": "checkMotion, called by C++ (path.check, 5000 free motions)",
        "si.isValid from Python": "si.isValid from Python (20k random states)",
        "si.checkMotion from Python": (
            f"si.checkMotion from Python ({costs['motions', 'count']} RRT* motions, "
            f"{100 * costs['free motions', 'share']:.0f} % free)"
        ),
    }
    for (call, checker), ns in costs.items():
        if call in labels:
            print(f"| {labels[call]} | {checker} | {ns:.0f} |")
    print()
    print("| call | after / before |")
    print("|---|---:|")
    for call, label in labels.items():
        print(f"| {label} | {costs[call, 'after'] / costs[call, 'before']:.2f} |")
    print()
    print("The parts of a call (ns, median of the rounds):")
    print()
    print("| part | variant | ns |")
    print("|---|---|---:|")
    for part in ("clock pair", "attribute read", "segment_check call"):
        for (call, variant), ns in costs.items():
            if call == part:
                label = "2 clock reads + sum (the timing)" if part == "clock pair" else part
                print(f"| {label} | {variant} | {ns:.0f} |")
    print()
    print(f"RRT* on the query, SimpleSetup.solve({args.budget}), {args.runs} runs each:")
    print()
    print("| variant | iterations (median) | min | max |")
    print("|---|---:|---:|---:|")
    its = {k: [r["iterations"] for r in v] for k, v in runs.items()}
    for k, v in its.items():
        print(f"| {k} | {statistics.median(v):.0f} | {min(v)} | {max(v)} |")
    print()
    ratio = statistics.median(its["after"]) / statistics.median(its["before"])
    print(f"after / before iterations (medians): {ratio:.2f}")
    a = runs["after"]
    crossing_ns = costs["checkMotion, C++ loop", "Python return True"]

    def med(key):
        return statistics.median([r[key] for r in a])

    crossing_share = statistics.median(
        [r["motion_checks"] * crossing_ns * 1e-9 / r["time"] for r in a]
    )
    print()
    print("What 'after' counted in its runs (medians):")
    print()
    print("| quantity | value |")
    print("|---|---:|")
    rows = [
        ("iterations", f"{med('iterations'):.0f}"),
        ("motion checks per run", f"{med('motion_checks'):.0f}"),
        ("state checks per run", f"{med('state_checks'):.0f}"),
        ("motion checks per iteration", f"{med('motion_checks') / med('iterations'):.1f}"),
        ("cells examined per motion check", f"{med('cells'):.2f}"),
        ("valid motion fraction", f"{med('valid_fraction'):.3f}"),
        ("µs inside checkMotion per call", f"{med('motion_us'):.2f}"),
        ("share of the run inside the checkers", f"{med('checker_share'):.3f}"),
        (
            "share of the run in the crossings (motion checks × 'return True' cost)",
            f"{crossing_share:.3f}",
        ),
    ]
    for label, value in rows:
        print(f"| {label} | {value} |")


def _rotated(items: list, r: int) -> list:
    k = r % len(items)
    return items[k:] + items[:k]


if __name__ == "__main__":
    raise SystemExit(main())
