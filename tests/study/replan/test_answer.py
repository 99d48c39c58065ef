"""The replanning section's finding in words names the configurations its table supports:
the quickest, the incremental planners' work, the steadiest path, oscillations, the trips."""

from __future__ import annotations

import pandas as pd

from study.report.replanning import replanning_answer


def planted(**changes) -> pd.DataFrame:
    frame = pd.DataFrame(
        {
            "configuration": ["astar", "jps", "dstar-lite", "astar+hysteresis-1.1"],
            "episodes": [10, 10, 10, 10],
            "reached": [10, 10, 9, 10],
            "replans": [40, 40, 40, 40],
            "latency_median_s": [100e-6, 20e-6, 300e-6, 110e-6],
            "work_vs_astar": [1.0, 0.01, 0.25, 1.0],
            "path_changes": [30, 31, 28, 12],
            "changes_unchanged_map": [0, 3, 0, 0],
            "oscillations": [0, 0, 0, 0],
            "length_ratio_median": [1.02, 1.03, 1.10, 1.04],
        }
    )
    return frame.assign(**changes)


COMPARISONS = pd.DataFrame(
    {
        "metric": ["latency_median_s", "path_moves"],
        "planner_b": ["jps", "astar+hysteresis-1.1"],
        "verdict": ["better", "better"],
        "ratio": [0.2, 0.4],
        "p_holm": [0.0001, 0.004],
    }
)


def test_the_finding_names_what_the_table_shows():
    text = replanning_answer(planted(), COMPARISONS, 10, 2, "astar")
    assert text.startswith(
        "Over 10 replanning episodes on 2 maps, `jps` has the lowest median replanning latency"
    )
    assert "20.0 µs against 100 µs for `astar`; better: 0.200×" in text
    assert "`dstar-lite` expands 0.250× a fresh A*'s nodes per replan at 3.00×" in text
    assert "moves least with `astar+hysteresis-1.1`: 12 changes in 40 replans, against 30" in text
    assert (
        "On ticks whose map did not change, the path still moved for `jps` (3) and for none "
        "of the other 3." in text
    )
    assert "No configuration oscillated" in text
    # dstar-lite missed one goal: the trips are of the three that reached every goal.
    assert "3 of 4 configurations reached the goal in every episode" in text
    assert "1.02×–1.04×" in text


def test_oscillations_are_named_with_their_count():
    text = replanning_answer(planted(oscillations=[2, 0, 1, 0]), COMPARISONS, 10, 2, "astar")
    assert "Oscillations: `astar` (2), `dstar-lite` (1)." in text


def test_where_the_reference_is_quickest_the_next_is_compared_with_it():
    frame = planted(latency_median_s=[20e-6, 25e-6, 300e-6, 110e-6])
    comparisons = COMPARISONS.assign(verdict=["no difference", "better"], p_holm=[0.4, 0.004])
    text = replanning_answer(frame, comparisons, 10, 2, "astar")
    assert (
        "`astar`, the reference, has the lowest median replanning latency (20.0 µs; the next, "
        "`jps`, 25.0 µs: no difference: 0.200×, p = 0.40)." in text
    )
