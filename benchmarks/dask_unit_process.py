"""What a process of its own costs a unit on a Dask cluster, and what restarting a worker costs.

The Dask backend runs every unit in a watched process of its own inside its task
(``study.run.backends.run_in_process``), forked by the worker's fork server, so that a hung or
runaway unit cannot hang or take down its worker. The alternatives keep units in the worker
process (``study.run.backends.execute``, what the backend did first) and restart a worker whose
unit overruns (``Client.restart_workers``), or start each unit's process as a fresh
interpreter (what it did next). This script times, on a two-process ``LocalCluster`` (one
thread each, as the README starts workers):

* a narrowing of the ``paper`` experiment — by default the README's example, planners
  ``astar,improved-hybrid-astar,jps``, 4 queries per map, 4 runs (12 small units, 144 runs);
  ``--planners all --max-queries 1 --runs 1`` gives its three full units (22 configurations,
  OMPL's planners among them) — the three ways, interleaved, after an untimed round of each
  (so the workers have imported everything and started their fork servers once);
* ``Client.restart_workers`` of one worker, until it is back.

Run with ``python -m benchmarks.dask_unit_process [--repeat N] [--planners A,B|all]
[--max-queries N] [--runs N]`` from the repository root.
"""

from __future__ import annotations

import argparse
import statistics
import time

from distributed import Client, LocalCluster

from study.experiment import load_experiment
from study.run.backends import execute, run_in_process, unit_deadline_s
from study.run.runner import Narrowing, plan

# Seconds a worker restart may take before it counts as stuck.
RESTART_S = 120


# How a round runs its units: in the worker process, or in a process of its own, forked by
# the worker's fork server or a fresh interpreter.
MODES = {
    "units in the worker process:": None,
    "each unit in a forked process:": True,
    "each unit in a fresh process: ": False,
}


def _round(client: Client, units, fork_server: bool | None) -> float:
    expected = sum(u.runs * len(u.planners) for u in units)
    t0 = time.perf_counter()
    if fork_server is None:
        futures = [client.submit(execute, u, pure=False) for u in units]
    else:
        futures = [
            client.submit(
                run_in_process, u, unit_deadline_s(u), fork_server=fork_server, pure=False
            )
            for u in units
        ]
    outcomes = client.gather(futures)
    took = time.perf_counter() - t0
    runs = sum(len(o.rows) for o in outcomes)
    if runs != expected:
        raise RuntimeError(f"expected {expected} runs, got {runs}: {outcomes}")
    return took


def _list(seconds: list[float]) -> str:
    return ", ".join(f"{s:.2f}" for s in seconds)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--planners", default="astar,improved-hybrid-astar,jps")
    parser.add_argument("--max-queries", type=int, default=4)
    parser.add_argument("--runs", type=int, default=4)
    args = parser.parse_args(argv)
    names = None if args.planners == "all" else tuple(args.planners.split(","))
    narrowing = Narrowing(names, max_queries=args.max_queries, runs=args.runs)
    units = plan(load_experiment("paper"), narrowing)
    times: dict[str, list[float]] = {mode: [] for mode in MODES}
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        for fork_server in MODES.values():
            _round(client, units, fork_server)  # untimed: imports, kernels, fork servers
        for _ in range(args.repeat):
            for mode, fork_server in MODES.items():
                times[mode].append(_round(client, units, fork_server))
        restarts, stuck = [], 0
        for _ in range(args.repeat):
            worker = sorted(client.scheduler_info()["workers"])[0]
            t0 = time.perf_counter()
            try:
                client.restart_workers([worker], timeout=RESTART_S)
            except TimeoutError:  # measured too: the nanny gave up on a worker's shutdown
                stuck += 1
            client.wait_for_workers(2, timeout=RESTART_S)
            restarts.append(time.perf_counter() - t0)
    medians = {mode: statistics.median(seconds) for mode, seconds in times.items()}
    inside = medians["units in the worker process:"]
    runs = sum(u.runs * len(u.planners) for u in units)
    print(f"{len(units)} units, {runs} runs, 2 worker processes, medians of {args.repeat}:")
    for mode, median in medians.items():
        per_unit = (median - inside) * 2 / len(units)
        print(
            f"  {mode} {median:6.2f} s  ({_list(times[mode])}); ratio to in worker "
            f"{median / inside:.2f}, per unit and worker {per_unit:+.2f} s"
        )
    print(
        f"  restart_workers of one worker: {statistics.median(restarts):6.2f} s ({_list(restarts)})"
    )


if __name__ == "__main__":
    main()
