"""The shipped replanning experiment at its quick size, end to end: the tables, the report
section and its figure, a resumed run that changes nothing, and the results page and README
summary the command writes."""

from __future__ import annotations

import argparse
import shutil

import pandas as pd
import pytest

from study.commands import replan
from study.errors import UsageError
from study.experiment import load_experiment
from study.replan.store import CHANGES, SUMMARIES, TICKS
from study.report.page import summary_markers


def command(*words: str) -> int:
    parser = argparse.ArgumentParser()
    replan.register(parser.add_subparsers())
    args = parser.parse_args(["replan", *words])
    return args.func(args)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("replanning") / "results"
    assert command("replanning", "--quick", "--out", str(out)) == 0
    return out


def test_the_quick_experiment_writes_the_tables(quick):
    experiment = load_experiment("replanning")
    ticks, changes, episodes = (pd.read_parquet(quick / n) for n in (TICKS, CHANGES, SUMMARIES))
    names = [c.name for c in experiment.planner_configs] + [
        h.name for h in experiment.episodes.hysteresis
    ]
    hand = [e.id for e in experiment.episodes.episodes]
    # Every hand-written episode and one random one per map, each run by every configuration.
    assert set(episodes["configuration"]) == set(names)
    assert set(hand) <= set(episodes["episode"])
    per_map = episodes[episodes["episode"].str.startswith("random-")].groupby("map")["episode"]
    assert set(per_map.nunique()) == {1} and len(per_map) == len(experiment.maps)
    assert len(episodes) == len(names) * episodes[["map", "episode"]].drop_duplicates().shape[0]
    # One tick row per configuration, episode and tick, from 0 to the last.
    keys = ["map", "episode", "configuration"]
    last = ticks.groupby(keys)["tick"].agg(["min", "max", "count"])
    assert (last["min"] == 0).all() and (last["count"] == last["max"] + 1).all()
    # The doors close (and open again) and the carts come, on every configuration's map.
    assert {"door", "cart_m"} <= set(changes["kind"]) and {"block", "free"} == set(
        changes["action"]
    )
    replans = ticks[ticks["replanned"]]
    assert (replans["time_s"] > 0).all() and (replans["astar_expansions"] > 0).all()
    reached = episodes[episodes["reached"]]
    assert len(reached) and (reached["length_ratio"] >= 1 - 1e-9).all()
    assert reached["executed_time_s"].notna().all()


def test_the_quick_experiment_writes_its_report_section_and_figure(quick):
    report = (quick / "report.md").read_text()
    assert "## Replanning when the map changes" in report
    assert "| `dstar-lite` |" in report and "| `astar+hysteresis-1.1` |" in report
    assert "against `astar`" in report
    assert (quick / "figures" / "replanning-episode.png").stat().st_size > 0
    assert (quick / "tables" / "replanning.csv").is_file()


def test_a_resumed_run_keeps_its_episodes_and_a_new_one_needs_resume(quick):
    before = pd.read_parquet(quick / SUMMARIES)
    assert command("replanning", "--quick", "--out", str(quick), "--resume") == 0
    pd.testing.assert_frame_equal(pd.read_parquet(quick / SUMMARIES), before)
    with pytest.raises(UsageError, match="is not empty: pass --resume"):
        command("replanning", "--quick", "--out", str(quick))
    with pytest.raises(UsageError, match="holds a run of a different narrowing"):
        command("replanning", "--max-queries", "2", "--out", str(quick), "--resume")


def test_the_page_and_the_readme_summary_say_what_the_report_finds(quick, tmp_path):
    page = tmp_path / "docs" / "results" / "replanning.md"
    readme = tmp_path / "README.md"
    start, end = summary_markers("replanning")
    readme.write_text(f"# R\n\n{start}\n{end}\n")
    out = tmp_path / "results"
    shutil.copytree(quick, out)  # resumed: every episode is done, nothing runs again
    words = ["--quick", "--out", str(out), "--resume", "--page", str(page), "--readme"]
    assert command("replanning", *words, str(readme)) == 0
    text = page.read_text()
    assert text.startswith("# The replanning study\n")
    assert "## Replanning when the map changes" in text and "- **Code**: commit" in text
    block = readme.read_text().split(start)[1].split(end)[0].strip().splitlines()
    assert block[0].startswith("The `replanning` study as `study replan replanning --quick")
    assert "[The results page](docs/results/replanning.md)" in block[0]
    assert block[-1].startswith("Over ") and block[-1] in text


def test_a_readme_without_the_markers_is_refused_before_any_episode_runs(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# R\n")
    out = tmp_path / "results"
    with pytest.raises(UsageError, match="results-summary:replanning:start"):
        command("replanning", "--quick", "--out", str(out), "--readme", str(readme))
    assert not out.exists()
