"""The replanning section of a report: how each configuration copes when the map changes.

From a replanning results folder's tables (:mod:`study.replan.store`): per configuration the
replanning latency, the work beside a fresh A*'s, how often and how far the path moves, its
switches of side and oscillations, and the executed trip against the hindsight optimum; then
each measure compared with a reference configuration, paired over episodes, by
:func:`study.stats.compare` (the episode is the sample, as the query is elsewhere; verdicts by
the same rule); and a figure of one episode tick by tick. Nothing here runs a planner.
"""

from __future__ import annotations

import json
from functools import partial

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from study import stats
from study.figures.style import FONT_PT, GOAL, PAGE_IN, PATH, START
from study.report import human
from study.report.document import Document
from study.stats import Rule
from study.units import load_run_map

# Measures compared pair by pair: (episodes column, words, lower is better).
COMPARED = (
    ("latency_median_s", "median replanning latency", True),
    ("expansions", "expansions over the episode", True),
    ("path_moves", "path changes", True),
    ("path_moves_unchanged", "path changes on an unchanged map", True),
    ("frechet_median_m", "median path change (Fréchet, m)", True),
    ("oscillations", "oscillations", True),
    ("length_ratio", "executed length / hindsight optimum", True),
)
# Panels of the tick-by-tick figure: the first replans after tick 0.
FIGURE_TICKS = 4
OLD_PATH = "#888888"
EVENT = "#e31a1c"


def _as_runs(episodes: pd.DataFrame) -> pd.DataFrame:
    """The episode summaries in :mod:`study.stats`' long format: an episode is a query and a
    reached goal a solved run."""
    return episodes.assign(
        query_id=episodes["episode"],
        planner_config=episodes["configuration"],
        run=0,
        solved=episodes["reached"].astype(bool),
    )


def reference_of(episodes: pd.DataFrame) -> str:
    """The configuration the others are compared with: ``astar`` where it ran, else the
    first."""
    names = list(dict.fromkeys(episodes["configuration"]))
    return "astar" if "astar" in names else names[0]


def summary_frame(ticks: pd.DataFrame, episodes: pd.DataFrame) -> pd.DataFrame:
    """Per configuration, as numbers: episodes and reached, replans, latency (median and 99th
    percentile over every replan after tick 0), expansions per replan and their ratio to a
    fresh A*'s, path changes and their Fréchet distance, switches, oscillations, and the
    medians over reached episodes of the executed trip's length and time ratios."""
    replans = ticks[ticks["replanned"].astype(bool) & (ticks["tick"] > 0)]
    rows = []
    for name, own in episodes.groupby("configuration", sort=False):
        mine = replans[replans["configuration"] == name]
        moved = mine[mine["moved"].astype(bool)]
        rows.append(
            {
                "configuration": name,
                "episodes": len(own),
                "reached": int(own["reached"].sum()),
                "replans": len(mine),
                "latency_median_s": mine["time_s"].median(),
                "latency_p99_s": mine["time_s"].quantile(0.99) if len(mine) else np.nan,
                "expansions_per_replan": mine["expansions"].mean(),
                "work_vs_astar": mine["expansions"].sum() / max(mine["astar_expansions"].sum(), 1),
                "path_changes": len(moved),
                "changes_unchanged_map": int(own["path_moves_unchanged"].sum()),
                "frechet_median_m": moved["frechet_m"].median(),
                "switches": int(own["switches"].sum()),
                "oscillations": int(own["oscillations"].sum()),
                "length_ratio_median": own["length_ratio"].median(),
                "time_ratio_median": own["time_ratio"].median(),
            }
        )
    return pd.DataFrame(rows)


def summary_table(frame: pd.DataFrame) -> pd.DataFrame:
    """:func:`summary_frame` for reading."""
    return pd.DataFrame(
        {
            "configuration": [f"`{n}`" for n in frame["configuration"]],
            "reached": [
                f"{r} / {e}" for r, e in zip(frame["reached"], frame["episodes"], strict=True)
            ],
            "replans": [human.count(v) for v in frame["replans"]],
            "latency: median": [human.duration(v) for v in frame["latency_median_s"]],
            "latency: 99th pct.": [human.duration(v) for v in frame["latency_p99_s"]],
            "expansions per replan": [human.sig(v) for v in frame["expansions_per_replan"]],
            "work / fresh A*": [human.ratio(v) for v in frame["work_vs_astar"]],
            "path changes": [human.count(v) for v in frame["path_changes"]],
            "of them on an unchanged map": [human.count(v) for v in frame["changes_unchanged_map"]],
            "change: median Fréchet": [
                f"{human.sig(v)} m" if v == v else human.NO_VALUE for v in frame["frechet_median_m"]
            ],
            "side switches": [human.count(v) for v in frame["switches"]],
            "oscillations": [human.count(v) for v in frame["oscillations"]],
            "trip length / optimum": [human.ratio(v) for v in frame["length_ratio_median"]],
            "trip time / optimum": [human.ratio(v) for v in frame["time_ratio_median"]],
        }
    )


def comparisons_frame(episodes: pd.DataFrame, rule: Rule = Rule()) -> pd.DataFrame:
    """Each configuration against :func:`reference_of` on each of :data:`COMPARED`, paired
    over the episodes both reached, Holm-corrected over the configurations, as numbers."""
    runs = _as_runs(episodes)
    reference = reference_of(episodes)
    frames = []
    for metric, words, lower in COMPARED:
        with_values = runs.dropna(subset=[metric])
        names = list(dict.fromkeys(with_values["planner_config"]))
        if reference not in names or len(names) < 2:
            continue
        result = stats.compare(
            with_values,
            metric,
            planners=names,
            against=reference,
            alpha=rule.alpha,
            threshold=rule.threshold,
            lower_is_better=lower,
        )
        frames.append(result.pairs.assign(metric=metric, measure=words))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def comparisons_table(frame: pd.DataFrame) -> pd.DataFrame:
    """:func:`comparisons_frame` for reading."""
    return pd.DataFrame(
        {
            "measure": frame["measure"],
            "configuration": [f"`{n}`" for n in frame["planner_b"]],
            "episodes": frame["n"],
            "ratio to reference": [human.ratio(v) for v in frame["ratio"]],
            "95 % interval": [
                human.ratio_interval(lo, hi, kind, fmt=human.ratio)
                for lo, hi, kind in zip(
                    frame["ratio_low"], frame["ratio_high"], frame["ratio_kind"], strict=True
                )
            ],
            "p (Holm)": [human.p_value(p) for p in frame["p_holm"]],
            "verdict": frame["verdict"],
        }
    )


def figure_choice(ticks: pd.DataFrame) -> tuple[str, str, str] | None:
    """``(map, episode, configuration)`` of the figure: the run whose path moved most often
    (ties: the first in the table); ``None`` if no path ever moved."""
    moved = ticks[ticks["replanned"].astype(bool) & ticks["moved"].fillna(False).astype(bool)]
    if moved.empty:
        return None
    counts = moved.groupby(["map", "episode", "configuration"], sort=False).size()
    return tuple(counts.idxmax())


def episode_figure(
    ticks: pd.DataFrame, changes: pd.DataFrame, episodes: pd.DataFrame, choice
) -> Figure:
    """One episode tick by tick: for each of its first :data:`FIGURE_TICKS` replans after
    tick 0, the map as it was, the old remaining path (grey, dashed), the cells the tick's
    events blocked (red), the new path (green) and the robot (blue)."""
    map_name, episode, config = choice
    key = (ticks["map"] == map_name) & (ticks["episode"] == episode)
    mine = ticks[key & (ticks["configuration"] == config)].sort_values("tick")
    events = changes[
        (changes["map"] == map_name)
        & (changes["episode"] == episode)
        & (changes["configuration"] == config)
    ]
    info = episodes[(episodes["map"] == map_name) & (episodes["episode"] == episode)].iloc[0]
    grid = load_run_map(info["map_source"], json.loads(info["map_options"]), info["resolution_m"])
    occupancy = np.asarray(grid.occupancy, dtype=bool).copy()
    replans = mine[mine["replanned"].astype(bool)]
    shown = replans[replans["tick"] > 0].head(FIGURE_TICKS)
    paths = {
        int(t): np.asarray(p, dtype=int).reshape(-1, 2)
        for t, p in zip(replans["tick"], replans["path"], strict=True)
    }
    every = np.concatenate([p for p in paths.values() if len(p)] or [np.zeros((1, 2), int)])
    pad = 10
    x0, y0 = np.maximum(every.min(axis=0) - pad, 0)
    x1 = min(every[:, 0].max() + pad, grid.width - 1)
    y1 = min(every[:, 1].max() + pad, grid.height - 1)
    n = max(len(shown), 1)
    aspect = (y1 - y0 + 1) / (x1 - x0 + 1)
    fig, axes = plt.subplots(
        1, n, figsize=(PAGE_IN, PAGE_IN / n * aspect + 0.8), squeeze=False, layout="constrained"
    )
    previous = paths.get(0)
    last_tick = 0
    for ax, (_, row) in zip(axes[0], shown.iterrows(), strict=True):
        tick = int(row["tick"])
        for _, change in events[(events["tick"] > last_tick) & (events["tick"] <= tick)].iterrows():
            cells = np.asarray(change["cells"], dtype=int).reshape(-1, 2)
            occupancy[cells[:, 1], cells[:, 0]] = change["action"] == "block"
        now = events[(events["tick"] == tick) & (events["action"] == "block")]
        ax.imshow(
            occupancy[y0 : y1 + 1, x0 : x1 + 1],
            cmap="Greys",
            vmin=0,
            vmax=1.6,
            extent=(x0 - 0.5, x1 + 0.5, y1 + 0.5, y0 - 0.5),
            interpolation="nearest",
        )
        for cells in now["cells"]:
            c = np.asarray(cells, dtype=int).reshape(-1, 2)
            ax.scatter(c[:, 0], c[:, 1], s=4, marker="s", color=EVENT, linewidths=0)
        robot = (row["robot_x"], row["robot_y"])
        if previous is not None and len(previous):
            at = np.flatnonzero((previous[:, 0] == robot[0]) & (previous[:, 1] == robot[1]))
            old = previous[at[0] :] if len(at) else previous
            ax.plot(old[:, 0], old[:, 1], "--", color=OLD_PATH, lw=1.2, label="old path")
        new = paths.get(tick)
        if new is not None and len(new):
            ax.plot(new[:, 0], new[:, 1], "-", color=PATH, lw=1.2, label="new path")
            previous = new
        ax.plot(*robot, "o", color=START, ms=4)
        goal = every[-1] if new is None or not len(new) else new[-1]
        ax.plot(*goal, "*", color=GOAL, ms=6)
        ax.set_title(f"tick {tick}", fontsize=FONT_PT)
        ax.set_xticks([])
        ax.set_yticks([])
        last_tick = tick
    handles, labels = axes[0][-1].get_legend_handles_labels()
    fig.legend(
        handles, labels, loc="outside lower center", ncols=2, fontsize=FONT_PT - 1, frameon=False
    )
    fig.suptitle(f"{map_name} / {episode}: {config}", fontsize=FONT_PT)
    return fig


def _verdict(comparisons: pd.DataFrame, metric: str, name: str) -> str:
    """The verdict of ``name`` against the reference on ``metric``, with its ratio and p."""
    if comparisons.empty:
        return "not compared"
    row = comparisons[(comparisons["metric"] == metric) & (comparisons["planner_b"] == name)]
    if row.empty:
        return "not compared"
    row = row.iloc[0]
    p = human.p_value(row["p_holm"])
    return f"{row['verdict']}: {human.ratio(row['ratio'])}, p {p if p[0] in '<>' else '= ' + p}"


def _when(episodes: pd.DataFrame) -> str:
    """When the configurations replanned, in words (the episodes' ``replan``)."""
    modes = set(episodes["replan"]) if "replan" in episodes else {"on-change"}
    if modes == {"every-tick"}:
        return "at every tick"
    if modes == {"on-change"}:
        return "at every tick whose events changed the map"
    return "at every tick (or, in the episodes set to replan on change, only when the map changed)"


def replanning_answer(
    frame: pd.DataFrame, comparisons: pd.DataFrame, n_episodes: int, n_maps: int, reference: str
) -> str:
    """What the section finds, in a few sentences made from :func:`summary_frame` and
    :func:`comparisons_frame` against ``reference``: the quickest replanner, the incremental
    planners' work beside a fresh A*'s, the steadiest path, oscillations and the trips."""
    by_name = frame.set_index("configuration")
    fastest = by_name["latency_median_s"].idxmin()
    steadiest = by_name["path_changes"].idxmin()
    latencies = by_name["latency_median_s"]
    lead = f"Over {n_episodes} replanning episodes on {n_maps} maps, "
    if fastest == reference:
        # The reference itself is quickest: say how the next compares with it.
        runner_up = latencies.drop(reference).idxmin() if len(latencies) > 1 else None
        text = (
            f"`{reference}`, the reference, has the lowest median replanning latency "
            f"({human.duration(latencies[reference])}"
        )
        if runner_up is not None:
            text += (
                f"; the next, `{runner_up}`, {human.duration(latencies[runner_up])}: "
                f"{_verdict(comparisons, 'latency_median_s', runner_up)}"
            )
        sentences = [lead + text + ")."]
    else:
        sentences = [
            lead + f"`{fastest}` has the lowest median replanning latency ("
            f"{human.duration(latencies[fastest])} against "
            f"{human.duration(latencies[reference])} for `{reference}`; "
            f"{_verdict(comparisons, 'latency_median_s', fastest)})."
        ]
    # Expansions are one unit of work only on A*'s graph: a JPS expansion scans many cells.
    incremental = [n for n in ("dstar-lite", "lpa-star") if n in by_name.index]
    latency = latencies[reference]
    for name in incremental:
        row = by_name.loc[name]
        sentences.append(
            f"`{name}` expands {human.ratio(row['work_vs_astar'])} a fresh A*'s nodes per "
            f"replan at {human.ratio(row['latency_median_s'] / latency)} `{reference}`'s "
            "median latency."
        )
    changes = by_name["path_changes"]
    sentences.append(
        f"The path moves least with `{steadiest}`: {human.count(changes[steadiest])} changes "
        f"in {human.count(by_name.loc[steadiest, 'replans'])} replans, against "
        f"{human.count(changes[reference])} for `{reference}` (per episode: "
        f"{_verdict(comparisons, 'path_moves', steadiest)})."
    )
    unsteady = [f"`{n}` ({v})" for n, v in by_name["changes_unchanged_map"].items() if v > 0]
    if unsteady:
        sentences.append(
            "On ticks whose map did not change, the path still moved for "
            + ", ".join(unsteady)
            + f" and for none of the other {len(by_name) - len(unsteady)}."
        )
    oscillating = [f"`{n}` ({v})" for n, v in by_name["oscillations"].items() if v > 0]
    sentences.append(
        "Oscillations: " + ", ".join(oscillating) + "."
        if oscillating
        else "No configuration oscillated (a switch back round the same obstacle)."
    )
    reached = by_name["reached"] == by_name["episodes"]
    ratios = by_name.loc[reached, "length_ratio_median"]
    if len(ratios):
        sentences.append(
            f"{int(reached.sum())} of {len(by_name)} configurations reached the goal in every "
            f"episode, their executed trips a median {human.ratio(ratios.min())}–"
            f"{human.ratio(ratios.max())} the hindsight optimum's length."
        )
    return " ".join(sentences)


def replanning_section(
    doc: Document,
    ticks: pd.DataFrame,
    changes: pd.DataFrame,
    episodes: pd.DataFrame,
    rule: Rule = Rule(),
) -> str | None:
    """Add the replanning section to ``doc`` (nothing without episodes); returns what it
    finds (:func:`replanning_answer`)."""
    if episodes.empty:
        return None
    reference = reference_of(episodes)
    n_episodes = episodes[["map", "episode"]].drop_duplicates().shape[0]
    doc.heading("Replanning when the map changes")
    doc.paragraph(
        f"{n_episodes} episodes on {episodes['map'].nunique()} maps, each driven by every "
        f"configuration's own robot ({episodes['configuration'].nunique()} configurations): "
        f"{_when(episodes)} the configuration replans from its robot's cell, and a fresh A* "
        "plans the same query beside it. Latency is the planner's own search time (an "
        "incremental planner's repair of the changes included); a path change is a replan "
        "whose path differs from the old remaining one, measured by their discrete Fréchet "
        "distance, and a change on an unchanged map one on a tick whose events changed no "
        "cell (the path's own instability); a side switch is a replan that passes an "
        "obstacle the events placed on the other side; an oscillation is a switch back "
        "round the same obstacle within the window. The trip ratios are the executed trip "
        "over a fresh A* from start to goal on the episode's final map, over the episodes "
        "whose goal was reached. Expansions are each planner's own: a JPS expansion scans "
        "many cells, so work against a fresh A*'s compares like with like for the planners "
        "on A*'s graph (A*, LPA*, D* Lite)."
    )
    frame = summary_frame(ticks, episodes)
    comparisons = comparisons_frame(episodes, rule)
    answer = replanning_answer(frame, comparisons, n_episodes, episodes["map"].nunique(), reference)
    doc.paragraph(answer)
    doc.table(summary_table(frame))
    doc.attach("tables/replanning.csv", frame)
    if not comparisons.empty:
        doc.paragraph(
            f"Each configuration against `{reference}`, paired over the episodes both "
            "reached the goal in: the Hodges–Lehmann estimate of the per-episode ratio with "
            "its 95 % interval and the Holm-corrected Wilcoxon p; "
            f"a verdict needs p below {rule.alpha:g} and a ratio beyond "
            f"{1 + rule.threshold:g}× either way."
        )
        doc.details("Every comparison with the reference")
        doc.table(comparisons_table(comparisons))
        doc.end_details()
        doc.attach("tables/replanning_comparisons.csv", comparisons)
    choice = figure_choice(ticks)
    if choice is not None:
        doc.figure(
            "replanning-episode",
            f"{choice[0]} / {choice[1]}, `{choice[2]}` tick by tick: the old remaining path "
            "(grey, dashed), the cells the tick's events blocked (red) and the new path "
            "(green); the run whose path changed most often",
            partial(episode_figure, ticks, changes, episodes, choice),
        )
    return answer
