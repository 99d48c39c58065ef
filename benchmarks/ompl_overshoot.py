"""How long an anytime planner runs past its time limit in OMPL's Benchmark.

OMPL's Benchmark hands each planner ``solve(ptc, 0.1)``: a thread evaluates the time limit every
0.1 s, and no ``Request`` field changes that period. So a run ends at the first check after
its limit, up to 0.1 s late. This runs RRT* on the paper's 50×50 map through
:func:`study.run.unit_benchmark.run_unit`, as the study does, at several limits, and prints the
median run time (OMPL's ``time``) and its excess over the limit. The study's convergence columns
(``first_solution_time_s``, ``length_at_<B>ms_cells``) come from progress samples timed from
the run's start, so they do not depend on this excess; only the run's own time does.

Run with ``python -m benchmarks.ompl_overshoot [--runs N]`` from the repository root.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Sequence

import maps
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit

LIMITS_S = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35)
MAP = "paper-50x50"


def run_times(limit_s: float, runs: int) -> list[float]:
    """OMPL's ``time`` of ``runs`` RRT* runs with a time limit of ``limit_s``."""
    (query,) = maps.entry(MAP).queries()
    unit = Unit(
        experiment="overshoot",
        map=MAP,
        query_id=query.name,
        start=query.start,
        goal=query.goal,
        planners=(PlannerConfig("rrtstar", "ompl-rrtstar"),),
        seed=5,
        runs=runs,
        time_limit_s=limit_s,
    )
    return [row["ompl_time_s"] for row in run_unit(unit).rows]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.ompl_overshoot", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--runs", type=int, default=5, help="runs per time limit")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    print("| time limit (s) | median run time (s) | excess (s) | max excess (s) |")
    print("|---:|---:|---:|---:|")
    for limit in LIMITS_S:
        times = run_times(limit, args.runs)
        median = statistics.median(times)
        print(f"| {limit:.2f} | {median:.3f} | {median - limit:.3f} | {max(times) - limit:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
