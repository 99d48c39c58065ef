"""The shipped replanning experiment at its quick size, end to end: the tables, the report
section and its figure, and a resumed run that changes nothing."""

from __future__ import annotations

import argparse

import pandas as pd
import pytest

from study.commands import replan
from study.errors import UsageError
from study.experiment import load_experiment
from study.replan.store import CHANGES, SUMMARIES, TICKS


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
