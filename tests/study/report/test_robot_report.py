"""The report on real runs: the robot's section and the smoother table, recomputed here from the
runs table without the report's code."""

from __future__ import annotations

import re

import pandas as pd

from study.report import build_report
from study.results import load_results


def _clear_counts(runs: pd.DataFrame, radius: float) -> pd.Series:
    solved = runs[runs["solved"]]
    per_query = solved.groupby(["map", "query_id", "planner_config"])["min_clearance_m"].median()
    return (per_query >= radius - 1e-9).groupby("planner_config").sum()


def _footprint_counts(runs: pd.DataFrame) -> pd.Series:
    """Queries on which most of a configuration's solved runs keep the footprint clear."""
    solved = runs[runs["solved"]].assign(share=lambda r: r["footprint_feasible"].astype(float))
    per_query = solved.groupby(["map", "query_id", "planner_config"])["share"].median()
    return (per_query > 0.5).groupby("planner_config").sum()


def test_the_indoor_report_answers_for_its_robot(study_results):
    runs, paths, manifest = load_results(study_results / "indoor")
    assert set(runs["robot"]) == {"Pudu BellaBot"} and set(runs["robot_radius_m"]) == {0.27}
    assert set(runs["cell_size_m"]) == {0.1}
    doc = build_report(runs, paths, manifest).document
    text = doc.markdown()
    assert "## For this robot: which planner keeps it clear, at what cost" in text
    found = re.search(
        r"`([^`]+)` keeps the robot clear of every obstacle \(its footprint, swept along the "
        r"path.*?: (\d+) of (\d+)",
        text,
    )
    assert found, text
    best, clear, queries = found.group(1), int(found.group(2)), int(found.group(3))
    counts = _footprint_counts(runs)
    assert clear == counts.get(best, 0) == counts.max()
    assert queries == runs[["map", "query_id"]].drop_duplicates().shape[0]
    # ... and the inscribed radius's reading beside it, for the same configuration.
    disc = re.search(
        rf"By the inscribed radius alone.*?`{re.escape(best)}` would keep it "
        r"clear on (\d+) of",
        text,
    )
    assert disc and int(disc.group(1)) == _clear_counts(runs, 0.27).get(best, 0)
    assert "Kendall's τ" in text
    names = {figure.name for figure in doc.figures()}
    assert {f"robot-{m}" for m in set(runs.loc[runs["solved"], "map"])} <= names


def test_the_paper_report_compares_the_smoothers_of_the_hybrids_search(study_results):
    text = (study_results / "paper" / "report.md").read_text()
    assert "## Smoothers on the same cell paths" in text
    section = text.split("## Smoothers on the same cell paths")[1].split("\n## ")[0]
    for config, smoothing in [
        ("hybrid-no-smoothing", "none"),
        ("improved-hybrid-astar", "paper"),
        ("hybrid-shortcut-arcs", "shortcut-arcs"),
        ("hybrid-nav2-simple", "nav2-simple"),
        ("hybrid-ompl-shortcut-bspline", "ompl shortcut-bspline"),
    ]:
        assert re.search(rf"\| `{config}` \| {re.escape(smoothing)} \|", section), config
    runs = pd.read_parquet(study_results / "paper" / "runs.parquet")
    # The configurations of one search share their search_config, and their searches agree.
    group = runs[
        runs["planner_config"].isin(
            ["hybrid-no-smoothing", "hybrid-nav2-simple", "hybrid-ompl-shortcut-bspline"]
        )
    ]
    assert group["search_config"].nunique() == 1 and group["planner_config"].nunique() == 3
    nodes = group.groupby(["map", "query_id"])["expanded_nodes"].nunique()
    assert (nodes == 1).all()
