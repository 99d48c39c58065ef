"""While kernels compile, the command line says so in one line; a loaded cache says nothing."""

from __future__ import annotations

import time

from planners.query import warm
from study import cli


def _solve(capsys) -> tuple[int, str]:
    argv = ["solve", "paper-10x10", "--start", "0,0", "--goal", "9,9", "--planner", "astar"]
    status = cli.main(argv)
    return status, capsys.readouterr().err


def test_a_slow_compilation_is_announced_once(capsys, monkeypatch):
    slow = warm._run_each_movement

    def compiling(spec, grid):
        time.sleep(0.5)
        slow(spec, grid)

    monkeypatch.setattr(warm, "COMPILE_NOTICE_S", 0.05)
    monkeypatch.setattr(warm, "_run_each_movement", compiling)
    monkeypatch.setattr(warm, "_warm", set())
    status, err = _solve(capsys)
    assert status == 0
    assert err.splitlines() == [
        "study: compiling the astar kernels: numba does this once for this version of the code "
        "and caches them (a minute or so on a cold cache; later runs load them in seconds)"
    ]


def test_a_warm_cache_says_nothing(capsys, monkeypatch):
    monkeypatch.setattr(warm, "_warm", set())
    _solve(capsys)  # loads or compiles
    monkeypatch.setattr(warm, "_warm", set())
    monkeypatch.setattr(warm, "COMPILE_NOTICE_S", 30.0)
    status, err = _solve(capsys)
    assert status == 0 and err == ""
