"""``study report``: where it may write (``--out``), and a report without the reference planner."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from study.cli import main

# Two exact grid planners on one small map, one run: the cheapest real results folder, without
# the paper's method (the reference planner of the report's comparisons).
TINY = """\
name: tiny
seed: 5
runs: 1
time_limit_s: 0.1
maps: [paper-10x10]
queries:
  map: true
planners:
  astar: {planner: astar}
  dijkstra: {planner: dijkstra}
"""


def tiny_run(folder: Path) -> Path:
    """A `study run` of the tiny experiment in ``folder``: its results folder."""
    experiment = folder / "tiny.yaml"
    experiment.write_text(TINY)
    out = folder / "results"
    assert main(["run", str(experiment), "--out", str(out), "--workers", "1"]) == 0
    return out


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    return tiny_run(tmp_path_factory.mktemp("tiny"))


def error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


def test_out_refuses_a_folder_of_the_users_own_files(results, tmp_path, capsys):
    mine = tmp_path / "mine"
    (mine / "figures").mkdir(parents=True)
    (mine / "report.md").write_text("my notes")
    (mine / "figures" / "plot.png").write_bytes(b"mine")
    assert main(["report", str(results), "--out", str(mine)]) == 2
    err = error_line(capsys)
    assert f"{mine} is not empty and holds no report of {results}" in err and "--out" in err
    assert (mine / "report.md").read_text() == "my notes"
    assert sorted(p.name for p in mine.rglob("*")) == ["figures", "plot.png", "report.md"]


def test_out_refuses_another_results_folder(results, tmp_path, capsys):
    other = tmp_path / "other"
    other.mkdir()
    (other / "manifest.json").write_text("{}")
    assert main(["report", str(results), "--out", str(other)]) == 2
    assert "is not empty and holds no report of" in error_line(capsys)
    assert [p.name for p in other.iterdir()] == ["manifest.json"]


def test_out_rewrites_its_own_report_and_refuses_that_of_other_results(results, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["report", str(results), "--out", str(out)]) == 0
    (out / "report.md").write_text("stale")
    assert main(["report", str(results), "--out", str(out)]) == 0
    assert (out / "report.md").read_text().startswith("# tiny: results")
    other = tmp_path / "other-results"
    shutil.copytree(results, other)
    capsys.readouterr()
    assert main(["report", str(other), "--out", str(out)]) == 2
    assert f"{out} holds the report of {results.resolve()}, not of {other}" in error_line(capsys)


def test_out_that_is_a_file_is_one_line(results, tmp_path, capsys):
    file = tmp_path / "file"
    file.write_text("mine")
    assert main(["report", str(results), "--out", str(file)]) == 2
    assert error_line(capsys) == (
        f"study report: error: {file} is a file, not a folder: choose a folder for the report "
        "(--out)\n"
    )
    assert file.read_text() == "mine"
    assert main(["report", str(results), "--out", str(file / "below")]) == 2
    assert f"cannot write the report into {file / 'below'}" in error_line(capsys)


def test_out_that_is_not_utf8_is_one_line(results, tmp_path, capsys):
    name = os.fsdecode(b"report-\xff")
    assert main(["report", str(results), "--out", str(tmp_path / name)]) == 2
    assert f"{tmp_path}/report-\\xff is not a UTF-8 path" in error_line(capsys)
    assert not (tmp_path / name).exists()


def test_a_report_without_the_reference_planner_says_so(results):
    # --out the results folder itself: not empty, no report marker, and still allowed.
    assert main(["report", str(results), "--out", str(results)]) == 0
    md = (results / "report.md").read_text()
    assert "`None`" not in md
    assert (
        "no ratio or paired test: the reference planner `improved-hybrid-astar` did not run" in md
    )
