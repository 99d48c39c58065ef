"""``study arena``: Planner Arena on a results folder's database, seen in headless Chromium."""

from __future__ import annotations

import socket
import sqlite3
import subprocess
import sys
import threading

import pytest

from study.cli import main
from tests.browser import Browser, needs_chromium

START_TIMEOUT_S = 120


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_arena_errors_are_one_line(tmp_path, capsys):
    assert main(["arena", str(tmp_path / "nothing")]) == 2
    assert (
        capsys.readouterr().err == f"study arena: error: no results folder {tmp_path / 'nothing'}\n"
    )
    assert main(["arena", str(tmp_path)]) == 2
    assert "no results.db in" in capsys.readouterr().err
    with sqlite3.connect(tmp_path / "results.db") as db:
        db.execute("CREATE TABLE runs (id INTEGER)")
    assert main(["arena", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "lacks the table(s) experiments, plannerConfigs" in err


def test_arena_refuses_a_port_in_use(study_results, capsys):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["arena", str(study_results / "paper"), "--port", str(port)]) == 2
    assert capsys.readouterr().err == (
        f"study arena: error: port {port} on 127.0.0.1 is in use; choose another with --port\n"
    )


@pytest.fixture
def arena(study_results):
    """``study arena`` on the small paper results, on a free port: yields its URL."""
    port = free_port()
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "study.cli",
            "arena",
            str(study_results / "paper"),
            "--port",
            str(port),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.append(process.stdout.readline()), daemon=True)
    reader.start()
    reader.join(START_TIMEOUT_S)
    try:
        assert lines and lines[0].startswith("Planner Arena on "), lines
        url = lines[0].split(": ", 1)[1].split()[0]
        assert url == f"http://127.0.0.1:{port}/"
        yield url
    finally:
        process.terminate()
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


@needs_chromium
def test_planner_arena_shows_our_configurations_and_progress(arena, study_results, tmp_path):
    import pandas as pd

    configs = set(pd.read_parquet(study_results / "paper" / "runs.parquet")["planner_config"])
    with Browser() as browser:
        browser.open(arena)
        # The Overall performance tab lists every configuration as a planner to select.
        shown = browser.wait_for(
            "(() => { const boxes = [...document.querySelectorAll("
            "'input[name=\"performance-planners\"]')].map(i => i.value);"
            " return boxes.length ? boxes : null; })()",
            timeout_s=START_TIMEOUT_S,
        )
        assert set(shown) == configs
        assert "improved-hybrid-astar" in browser.evaluate("document.body.innerText")
        browser.evaluate("document.querySelector('a[data-value=\"progress\"]').click()")
        attributes = browser.wait_for(
            "(() => { const o = [...document.querySelectorAll('#progress-attribute option')]"
            ".map(o => o.value); return o.length ? o : null; })()",
            timeout_s=START_TIMEOUT_S,
        )
        # RRT*'s and PRM's progress properties, as OMPL's progress table names them.
        assert {"best cost", "iterations"} <= set(attributes)
        # No error from the progress view (Planner Arena 1.0.1's parameter filter, worked around).
        assert "unable to find column" not in browser.evaluate("document.body.innerText")
        assert browser.screenshot(tmp_path / "arena.png", full_page=False).stat().st_size > 0
