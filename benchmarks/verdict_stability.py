"""Does the time claim's per-map verdict repeat across runs of the same code?

The study's search-time verdict on each paper map (the improved hybrid A* against A*, one
paired test over the map's queries) should not depend on which other configurations run
beside the pair, nor on whether it is the first or the second run. This runs the paper
experiment with the command line, as a user would, once per *trial*: each trial a fresh
``study run`` (fresh processes, a results folder of its own) with the pair and a set of
companion configurations, in the order given, and prints each map's verdict and the change
with its 95 % interval, then one line per map saying whether every trial agreed.

Run with ``python -m benchmarks.verdict_stability [--runs N] [--trials pair,grid,all,pair]
[--workers N]`` from the repository root; ``--keep DIR`` keeps the results folders.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from study.experiment import load_experiment
from study.paper import IMPROVED, TABLE_II, TRADITIONAL
from study.paper.claims import paper_claims

TIME_CLAIM = 0  # the first of paper_claims(): search time


def companions(kind: str) -> list[str]:
    """The configurations of one trial: the pair, with ``"grid"`` every grid configuration
    of the paper experiment, with ``"all"`` every configuration (OMPL's planners included)."""
    experiment = load_experiment("paper")
    names = [config.name for config in experiment.planner_configs]
    if kind == "pair":
        return [TRADITIONAL, IMPROVED]
    if kind == "grid":
        return [n for n in names if not n.startswith("ompl-")]
    if kind == "all":
        return names
    raise SystemExit(f"verdict_stability: unknown trial {kind!r}; expected pair, grid or all")


def trial(kind: str, runs: int, workers: int | None, out: Path) -> pd.DataFrame:
    """One fresh ``study run paper`` with the trial's configurations; its time verdicts."""
    names = companions(kind)
    command = [
        str(Path(sys.executable).with_name("study")),
        "run",
        "paper",
        "--planners",
        ",".join(names),
        "--runs",
        str(runs),
        "--out",
        str(out),
        *(["--workers", str(workers)] if workers else []),
    ]
    t0 = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    check = paper_claims(pd.read_parquet(out / "runs.parquet"))[TIME_CLAIM]
    return pd.DataFrame(
        {
            "trial": kind,
            "configurations": len(names),
            "wall_s": round(wall),
            "map": [p.map_name for p in TABLE_II],
            "change (95 % CI)": [check.cells[p.map_name] for p in TABLE_II],
            "verdict": [check.found[p.map_name] for p in TABLE_II],
        }
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per query (default 3)")
    parser.add_argument(
        "--trials",
        default="pair,grid,all,pair,grid",
        help="the trials in order: pair, grid or all each (default pair,grid,all,pair,grid)",
    )
    parser.add_argument(
        "--workers", type=int, help="local worker processes of each run (default: study's)"
    )
    parser.add_argument("--keep", type=Path, help="keep the results folders under DIR")
    args = parser.parse_args(argv)
    kinds = [k.strip() for k in args.trials.split(",") if k.strip()]
    with tempfile.TemporaryDirectory() as scratch:
        root = args.keep or Path(scratch)
        tables = [trial(k, args.runs, args.workers, root / f"{i}-{k}") for i, k in enumerate(kinds)]
    table = pd.concat(tables, ignore_index=True)
    with pd.option_context("display.width", 200, "display.max_colwidth", 60):
        print(table.to_string(index=False))
        agreed = table.groupby("map")["verdict"].agg(lambda v: "yes" if v.nunique() == 1 else "no")
        print("\nThe same verdict in every trial:")
        print(agreed.to_string())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
