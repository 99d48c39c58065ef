"""The adapter-cost benchmark runs end to end, with its own code's part of a run and the probe of
OMPL's termination thread."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from benchmarks.adapter_cost import TICK_RUNS, TICK_SPINS_MS, tick_probe

ROOT = Path(__file__).resolve().parents[2]


def test_a_small_run_reports_every_part_and_the_tick():
    args = ["--repeats", "1", "--queries", "1", "--planners", "astar", "--no-gil-check"]
    done = subprocess.run(
        [sys.executable, "-m", "benchmarks.adapter_cost", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "| enter | set-up | result | path | exit | ours | CPU |" in out
    assert "its own code's part (ours = set-up + result + path)" in out
    assert "results identical in every variant" in out
    assert "| spin | OMPL, min | OMPL, median | ended at a wake-up | their OMPL, median |" in out
    for spin in TICK_SPINS_MS:
        assert f"\n| {spin:g} | " in out


def test_the_tick_probe_times_each_spin_in_ompls_clock():
    rows = tick_probe(0.25, 4096.0)
    assert [row["spin"] for row in rows] == list(TICK_SPINS_MS)
    for row in rows:
        assert len(row["ompl"]) == TICK_RUNS
        # OMPL's clock holds the spin: it starts before solve and stops after it
        assert min(row["ompl"]) >= row["spin"] / 1e3
