"""The speed page: each benchmark run in a process of its own, its output on the page as
printed under its command, a failure on the page and in the exit status."""

from __future__ import annotations

import pytest

from benchmarks import speed_page
from benchmarks.speed_page import BENCHMARKS, Benchmark, _fenced


@pytest.fixture
def two(monkeypatch):
    """A real benchmark at a tiny size and one that cannot start."""
    chosen = (
        Benchmark(
            "solve_overhead", "The fixed cost of a call", ("--calls", "20", "--warm-up", "5")
        ),
        Benchmark("no_such_benchmark", "Missing"),
    )
    monkeypatch.setattr(speed_page, "BENCHMARKS", chosen)
    return chosen


def test_the_page_holds_each_benchmark_s_output_under_its_command(two, tmp_path, capsys):
    page = tmp_path / "speed.md"
    assert speed_page.main(["--out", str(page)]) == 1  # the missing one failed
    text = page.read_text()
    assert text.startswith("# Speed benchmarks\n")
    assert f"`python -m benchmarks.speed_page --out {page}`" in text
    assert "- **Code**: commit `" in text and "- **Machine**: `" in text
    overhead, missing = text.split("## ")[1:]
    assert overhead.startswith("The fixed cost of a call\n")
    assert "`python -m benchmarks.solve_overhead --calls 20 --warm-up 5`: " in overhead
    assert "load average" in overhead and "**Failed**" not in overhead
    # Its own table, as it printed it, inside a fenced block.
    assert "```text\n" in overhead and "| stage | astar |" in overhead
    assert "**Failed** with exit status 1" in missing and "No module named" in missing
    assert "failed: no_such_benchmark" in capsys.readouterr().err


def test_only_picks_benchmarks_by_name_and_refuses_unknown_ones(two, tmp_path, capsys):
    page = tmp_path / "speed.md"
    assert speed_page.main(["--out", str(page), "--only", "solve_overhead"]) == 0
    assert "Missing" not in page.read_text()
    with pytest.raises(SystemExit) as error:
        speed_page.main(["--out", str(page), "--only", "solve_overhed"])
    assert error.value.code == 2 and "--only: expected names of" in capsys.readouterr().err


def test_no_output_can_close_its_fence():
    block = _fenced("a\n```\nb")
    assert block[0] == "````text" and block[-1] == "````"


def test_the_shipped_list_names_benchmark_modules():
    import importlib.util

    for benchmark in BENCHMARKS:
        assert importlib.util.find_spec(f"benchmarks.{benchmark.module}"), benchmark.module


def test_a_checkout_changed_while_the_benchmarks_ran_is_said_on_the_page(
    two, tmp_path, monkeypatch
):
    states = iter([{"commit": "a" * 40, "dirty": False}, {"commit": "b" * 40, "dirty": False}])
    monkeypatch.setattr(speed_page, "_code", lambda: next(states))
    page = tmp_path / "speed.md"
    speed_page.main(["--out", str(page), "--only", "solve_overhead"])
    text = page.read_text()
    assert (
        "commit `aaaaaaaaaaaa`" in text and "the checkout changed while the benchmarks ran" in text
    )
