"""Cold compile time and peak memory of the planners' kernels, planner by planner.

Every measurement runs in a fresh Python process whose ``NUMBA_CACHE_DIR`` is a new empty
folder, so that numba compiles everything it needs and loads nothing:

* one process per planner of the registry (or of ``--planners``): the seconds of
  ``planners.query.warm.ensure_compiled(name)`` (the planner's own kernels, on a tiny grid in every
  movement model, as ``warm_up`` does it), then the seconds the rest of
  ``planners.warm_up([name])`` adds (the smoothers, for a planner that smooths; not with
  ``--kernels-only``), and the process's peak resident memory (``ru_maxrss``) after each;
* one process for the smoothers alone (``planners.query.warm.ensure_smoother_compiled`` in
  both corner rules, as ``warm_up`` calls it);
* one process for the whole ``planners.warm_up()`` (every planner and the smoothers);
* one process for the first ``planners.solve("jps", …)`` on a shipped map (``--map``, its
  longest scenario): what a newcomer waits for before a first result, imports and map loading
  not included.

A process's own peak RSS is read at the point named (``resource.getrusage(RUSAGE_SELF)``), so
it includes the interpreter, numpy and numba themselves.

``--root DIR`` measures the ``planners`` package of another checkout (for instance the code
before a change: ``git archive <commit> planners maps | tar -x -C DIR``); ``--keep-caches DIR``
keeps each process's numba cache in a sub-folder of ``DIR`` (to be reused, by
``jps_speed --baseline-cache`` say) instead of deleting it. The processes run one after the
other, never side by side: each compiles on one core, and two at once would slow both.

Run with ``python -m benchmarks.compile_time`` from the repository root.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

_PLANNER_SCRIPT = """
import json, resource, sys, time
from planners.query import warm
name = sys.argv[1]
t0 = time.perf_counter()
warm.ensure_compiled(name)
kernels_s = time.perf_counter() - t0
kernels_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
if sys.argv[2] == "warm_up":
    warm.warm_up([name])
total_s = time.perf_counter() - t0
total_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps([kernels_s, kernels_rss, total_s, total_rss]))
"""

_SMOOTHERS_SCRIPT = """
import json, resource, time
from planners.query import warm
t0 = time.perf_counter()
for corner_cutting in (False, True):
    warm.ensure_smoother_compiled({"corner_cutting": corner_cutting, "keep_clearance": True,
                                   "min_turn_radius": 0.5, "resolution_m": 1.0})
elapsed = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps([elapsed, rss, elapsed, rss]))
"""

_WARM_UP_SCRIPT = """
import json, resource, time
import planners
elapsed = planners.warm_up()
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps([elapsed, rss, elapsed, rss]))
"""

_FIRST_SOLVE_SCRIPT = """
import json, resource, sys, time
import maps, planners
grid = maps.load(sys.argv[1])
scenarios = maps.entry(sys.argv[1]).queries(grid)
longest = max(scenarios, key=lambda s: s.optimal_length)
t0 = time.perf_counter()
result = planners.solve("jps", grid, longest.start, longest.goal)
elapsed = time.perf_counter() - t0
assert result.solved
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps([elapsed, rss, elapsed, rss]))
"""


def run_cold(
    script: str, args: list[str], root: str, keep: str | None = None
) -> tuple[list[float], float]:
    """Run ``script`` in a fresh interpreter on an empty numba cache (a new folder in ``keep``,
    left there, or a temporary one), with ``root`` first on the path: its printed
    ``[seconds, peak kB, seconds, peak kB]`` and the process's wall time."""
    with tempfile.TemporaryDirectory(prefix="numba-cold-") as temporary:
        cache = tempfile.mkdtemp(prefix="numba-cold-", dir=keep) if keep else temporary
        env = {**os.environ, "PYTHONPATH": os.path.abspath(root), "NUMBA_CACHE_DIR": cache}
        t0 = time.perf_counter()
        # -P: the current directory never shadows ``root``'s packages.
        done = subprocess.run(
            [sys.executable, "-P", "-c", script, *args],
            capture_output=True,
            text=True,
            cwd=root,
            env=env,
            check=False,
        )
        wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{args or 'script'} failed:\n{done.stderr[-4000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1]), wall


def main(argv: list[str] | None = None) -> None:
    """Measure and print the table (one row per process, in the order run)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planners", help="comma-separated registry names (default: all)")
    parser.add_argument("--root", default=".", help="checkout whose planners are measured")
    parser.add_argument("--map", default="maze512-1-0", help="shipped map of the first solve")
    parser.add_argument("--no-whole", action="store_true", help="skip the whole warm_up() run")
    parser.add_argument("--no-smoothers", action="store_true", help="skip the smoothers' run")
    parser.add_argument("--keep-caches", help="folder to keep each process's numba cache in")
    parser.add_argument("--no-first-solve", action="store_true", help="skip the first solve")
    parser.add_argument(
        "--kernels-only",
        action="store_true",
        help="a planner's process stops after its own kernels (no smoothers)",
    )
    args = parser.parse_args(argv)

    if args.planners:
        names = args.planners.split(",")
    else:
        names = json.loads(
            subprocess.run(
                [
                    sys.executable,
                    "-P",
                    "-c",
                    "import json, planners; print(json.dumps(list(planners.PLANNERS)))",
                ],
                capture_output=True,
                text=True,
                check=True,
                cwd=args.root,
                env={**os.environ, "PYTHONPATH": os.path.abspath(args.root)},
            ).stdout
        )
    rest = "kernels" if args.kernels_only else "warm_up"
    jobs = [(name, _PLANNER_SCRIPT, [name, rest]) for name in names]
    if not args.no_smoothers:
        jobs.append(("smoothers", _SMOOTHERS_SCRIPT, []))
    if not args.no_whole:
        jobs.append(("warm_up() (all)", _WARM_UP_SCRIPT, []))
    if not args.no_first_solve:
        jobs.append((f"first solve jps ({args.map})", _FIRST_SOLVE_SCRIPT, [args.map]))

    if args.keep_caches:
        os.makedirs(args.keep_caches, exist_ok=True)
    print(f"cold numba cache per row; root {os.path.abspath(args.root)}", flush=True)
    print("| what | kernels s | peak MB | with smoothers s | peak MB | process wall s |")
    print("|---|---:|---:|---:|---:|---:|", flush=True)
    for label, script, extra in jobs:
        (kernels_s, kernels_kb, total_s, total_kb), wall = run_cold(
            script, extra, args.root, args.keep_caches
        )
        rest_cells = (
            "— | —" if extra[1:] == ["kernels"] else f"{total_s:.1f} | {total_kb / 1024:.0f}"
        )
        print(
            f"| {label} | {kernels_s:.1f} | {kernels_kb / 1024:.0f} | {rest_cells} | {wall:.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
