"""The fixed cost of a unit: its process's start, fresh interpreter against fork server.

Every unit runs in a watched process of its own (``study.run.backends.UnitProcess``). A fresh
interpreter imports OMPL, numpy, pandas and the project and loads its kernels for every unit;
a process forked by a ``study.run.backends.ForkServer`` inherits them. This script runs the
``paper`` experiment narrowed to ``astar``, 7 queries per map and one run — 21 units of one
run each, so small that nearly all of a unit's time is its fixed cost — both ways,
interleaved, on

* the local backend with one worker process;
* a Dask ``LocalCluster`` on 127.0.0.1 with one worker process of one thread, a new cluster
  for every round, so that each round pays for its worker's imports and its fork server.

For each round it prints the wall time of the whole run (from the first unit's start to the
last unit's outcome, the server's start included) and the fixed cost of a unit: the wall time
per unit minus the unit's own run time, which is the unit's ``wall_s`` without its kernel
loading (``warm_up_s``, part of a fresh interpreter's start-up).

Run with ``python -m benchmarks.unit_start [--repeat N] [--max-queries N]`` from the
repository root.
"""

from __future__ import annotations

import argparse
import statistics
import time

from distributed import LocalCluster

from study.experiment import load_experiment
from study.run.backends import DaskBackend, LocalBackend, UnitFailure
from study.run.runner import Narrowing, plan
from study.units import Unit

MODES = {False: "fresh interpreter", True: "fork server"}


def _local(fork_server: bool) -> LocalBackend:
    return LocalBackend(1, fork_server=fork_server)


class _Dask:
    """A DaskBackend on a new one-worker ``LocalCluster``, closed with it."""

    def __init__(self, fork_server: bool) -> None:
        self._cluster = LocalCluster(
            n_workers=1,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        )
        self._backend = DaskBackend(self._cluster, fork_server=fork_server)

    def run(self, units):
        return self._backend.run(units)

    def close(self) -> None:
        self._backend.close()
        self._cluster.close()


def _round(backend: LocalBackend | _Dask, units: list[Unit]) -> tuple[float, float]:
    """Wall time of running ``units`` on ``backend`` (then closed), and the units' own run
    time."""
    try:
        t0 = time.perf_counter()
        outcomes = [outcome for _, outcome in backend.run(units)]
        wall = time.perf_counter() - t0
    finally:
        backend.close()
    failed = [o for o in outcomes if isinstance(o, UnitFailure)]
    if failed or len(outcomes) != len(units):
        raise RuntimeError(f"{len(outcomes)} outcomes for {len(units)} units: {failed}")
    return wall, sum(o.wall_s - o.warm_up_s for o in outcomes)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--max-queries", type=int, default=7)
    args = parser.parse_args(argv)
    units = plan(load_experiment("paper"), Narrowing(("astar",), args.max_queries, runs=1))
    backends = {"local": _local, "dask": _Dask}
    print(f"{len(units)} units of one astar run each, one worker process, {args.repeat} rounds")
    for name, backend_for in backends.items():
        fixed: dict[bool, list[float]] = {False: [], True: []}
        for _ in range(args.repeat):
            for fork_server in (False, True):
                wall, own = _round(backend_for(fork_server), units)
                fixed[fork_server].append((wall - own) / len(units))
                print(
                    f"  {name:5} {MODES[fork_server]:17}: run {wall:6.2f} s, units' own "
                    f"{own:5.2f} s, fixed cost {fixed[fork_server][-1]:.3f} s a unit"
                )
        before, after = (statistics.median(fixed[k]) for k in (False, True))
        print(
            f"{name}: fixed cost a unit, median: fresh interpreter {before:.3f} s, "
            f"fork server {after:.3f} s ({before / after:.1f}x less)"
        )


if __name__ == "__main__":
    main()
