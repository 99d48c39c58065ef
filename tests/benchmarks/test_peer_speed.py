"""The peer benchmark runs as `make bench` runs it, and says a user's mistake in one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def bench(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "benchmarks.peer_speed", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_bench_smoke(tmp_path):
    for peer in ("pyastar2d", "tcod", "pathfinding"):
        pytest.importorskip(peer)  # the optional 'bench' extra
    report = tmp_path / "bench.md"
    args = ["--maps", "arena", "--queries", "2", "--slow-queries", "1", "--repeat", "1"]
    done = bench(*args, "--out", str(report))
    assert done.returncode == 0, done.stderr
    for solver in ("ours astar", "ours jps", "pyastar2d", "tcod", "pathfinding"):
        assert f"| arena | {solver} |" in done.stdout
    assert report.read_text().strip() == done.stdout.strip()


def test_a_map_without_scenarios_is_one_line():
    done = bench("--maps", "paper-10x10", "--queries", "1")
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "needs a Moving AI map with scenarios" in done.stderr
