"""The convergence section of any experiment with anytime planners, the paper's method or not."""

from __future__ import annotations

import numpy as np
import pandas as pd

from study.report.build import _convergence_section
from study.report.document import Document


def experiment_without_the_method():
    """A user's experiment: A* and RRT-Connect (one answer each), and RRT* on two maps of two
    queries each, with no reference lengths; RRT*'s costs halve at 0.2 s, to A*'s length."""
    runs, progress = [], []
    for map_name in ("lab", "office"):
        for q, a_star in (("q0", 20.0), ("q1", 30.0)):
            for config, planner, length in (
                ("astar", "astar", a_star),
                ("rrtc", "ompl-rrtconnect", 1.4 * a_star),
                ("rrt*", "ompl-rrtstar", a_star),
            ):
                for run in range(2):
                    runs.append((map_name, q, config, planner, run, length))
            for run in range(2):
                run_id = f"{map_name}-{q}-{run}"
                for t, factor in ((0.01, 2.0), (0.2, 1.0)):
                    progress.append((map_name, q, "rrt*", run_id, t, factor * a_star))
    runs = pd.DataFrame(
        runs, columns=["map", "query_id", "planner_config", "planner", "run", "length_cells"]
    ).assign(solved=True, ompl_time_s=0.01, reference_length_cells=np.nan, time_limit_s=0.25)
    progress = pd.DataFrame(
        progress, columns=["map", "query_id", "planner_config", "run_id", "time_s", "best_cost"]
    )
    return runs, progress


def test_an_experiment_without_the_paper_method_gets_its_convergence_section():
    runs, progress = experiment_without_the_method()
    doc = Document("results")
    _convergence_section(doc, progress, runs)
    text = doc.markdown()
    assert "## Convergence of the anytime planners" in text
    assert "the query's shortest path" in text
    # Normalised by each query's shortest path (A*'s and RRT*'s final length): 2, then 1.
    assert "lab, `rrt*` (4 runs): median 1.00" in text
    (figure,) = doc.figures()
    drawn = figure.draw()
    assert [ax.get_title() for ax in drawn.axes if ax.get_visible()][:2] == ["lab", "office"]
