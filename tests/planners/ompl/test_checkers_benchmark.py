"""The OMPL checkers' benchmark runs end to end, and says a user's mistake in one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def bench(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "benchmarks.ompl_checkers", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_bench_smoke():
    done = bench("--runs", "1", "--rounds", "1", "--budget", "0.05")
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""  # no traceback, no nanobind leak report
    for line in (
        "| checkMotion, called by C++ (path.check, 5000 free motions) | after |",
        "| segment_check call | compiled entry point |",
        "| before | ",
        "after / before iterations (medians): ",
        "| motion checks per run | ",
    ):
        assert line in done.stdout


def test_mistakes_are_one_line():
    for args, expected in (
        (("--before", "no-such-revision"), "--before no-such-revision: git show cannot read"),
        (("--map", "no-such-map"), "no-such-map: no such file or catalogue map"),
    ):
        done = bench(*args)
        assert done.returncode == 2
        assert done.stderr.count("\n") == 1 and expected in done.stderr, done.stderr
