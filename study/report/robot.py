"""The robot's question: for a robot of this size, which planner keeps it clear of obstacles, at
what cost in path length and time.

Where the experiment's robot has a footprint, a path keeps it clear when the footprint swept
along the path (turning in place at its corners, :mod:`study.robot.sweep`; to the planned
headings for the planners of its pose, :mod:`study.robot.se2`) enters no blocked
cell, and its trip under the robot's limits is timed (:mod:`study.robot.trip`). Beside it
stands the reading Nav2's 2D planners use, and the only one for a robot without a footprint: a
path keeps a round robot of inscribed radius r clear when its minimum clearance (the exact least
distance from the path to a blocked cell, in metres) is at least r; below r the robot's body
certainly meets one; for a robot that is not round it is necessary, not sufficient. Every
number is per query: a query's value
is the median of its solved runs, and a configuration's figure is over the queries (maps
pooled) it solved; a length is compared with the shortest path any configuration found on the
same query.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd
from scipy import stats as scipy_stats

from planners.baselines import BASELINES
from study import stats
from study.figures.style import budget_bound
from study.report import human
from study.stats import Rule

# The clearance and the robot's radius are both in metres; a path exactly at the radius keeps
# the robot clear (distances come out of square roots: allow their rounding).
_TOLERANCE_M = 1e-9


# How configurations are ranked for the robot: each key (ascending?) breaks the ties of those
# before it.
RANKING = {"clear": False, "unclear": True, "length_ratio": True, "ompl_time_s": True}


@dataclass(frozen=True)
class Robot:
    """The robot that results were planned for (the rows' ``robot`` and ``robot_radius_m``;
    ``body``: whether the rows hold its footprint's sweep and its trip)."""

    name: str
    radius_m: float
    body: bool = False

    @property
    def title(self) -> str:
        """The robot as the report names it."""
        size = f"inscribed radius {human.sig(self.radius_m)} m"
        return f"the {self.name} ({size})" if self.name else f"a robot of {size}"


def robot_of(runs: pd.DataFrame) -> Robot | None:
    """The robot of the results, or ``None`` where they name none or several.

    >>> robot_of(pd.DataFrame({"robot": ["Bot", "Bot"], "robot_radius_m": [0.27, 0.27]}))
    Robot(name='Bot', radius_m=0.27, body=False)
    >>> robot_of(pd.DataFrame({"robot": [""], "robot_radius_m": [float("nan")]})) is None
    True
    """
    if "robot_radius_m" not in runs:
        return None
    pairs = runs[["robot", "robot_radius_m"]].drop_duplicates()
    if len(pairs) != 1 or human.missing(pairs["robot_radius_m"].iloc[0]):
        return None
    body = "footprint_feasible" in runs and bool(runs["footprint_feasible"].notna().any())
    return Robot(str(pairs["robot"].iloc[0]), float(pairs["robot_radius_m"].iloc[0]), body)


def per_query_view(runs: pd.DataFrame, robot: Robot) -> pd.DataFrame:
    """One row per solved (map, query, configuration): the medians of its solved runs' least
    clearance (m), length (cells) and time to solution, the length over the shortest any
    configuration found on the query, whether the path keeps the robot clear (``clear``: its
    footprint's sweep where the robot has a body, on most of the query's solved runs; else the
    disc) and whether it keeps the disc of the inscribed radius clear (``disc_clear``); with a
    body, the median travel time too."""
    keys = ["map", "query_id", "planner_config"]
    metrics = ["min_clearance_m", "length_cells", "ompl_time_s"]
    if robot.body:
        metrics.append("travel_time_s")
        runs = runs.assign(footprint_share=runs["footprint_feasible"].astype(float))
        metrics.append("footprint_share")
    view = stats.per_query(runs, metrics[0])
    for metric in metrics[1:]:
        view = view.merge(stats.per_query(runs, metric), on=keys)
    shortest = view.groupby(["map", "query_id"])["length_cells"].transform("min")
    disc = view["min_clearance_m"] >= robot.radius_m - _TOLERANCE_M
    view = view.assign(length_ratio=view["length_cells"] / shortest, disc_clear=disc)
    if not robot.body:
        return view.assign(clear=disc)
    return view.assign(clear=view.pop("footprint_share") > 0.5)


def robot_frame(runs: pd.DataFrame, robot: Robot) -> pd.DataFrame:
    """Per configuration (maps pooled): the queries it ran and solved, the queries on which its
    path keeps the robot clear, the paths it returned that do not (``unclear``: a robot cannot
    follow them), and its medians over the solved queries of least clearance (m), length over
    the shortest found and time to solution; ordered safest first (most queries clear, then
    fewest paths that are not, then shorter, then faster)."""
    return _frame(runs, per_query_view(runs, robot))


def _frame(runs: pd.DataFrame, view: pd.DataFrame) -> pd.DataFrame:
    """:func:`robot_frame` from the runs and their :func:`per_query_view`."""
    queries = runs.groupby("planner_config")[["map", "query_id"]].apply(
        lambda rows: len(rows.drop_duplicates())
    )
    grouped = view.groupby("planner_config")
    frame = pd.DataFrame(
        {
            "queries": queries,
            "solved": grouped.size(),
            "clear": grouped["clear"].sum(),
            "disc_clear": grouped["disc_clear"].sum(),
            "min_clearance_m": grouped["min_clearance_m"].median(),
            "length_ratio": grouped["length_ratio"].median(),
            "ompl_time_s": grouped["ompl_time_s"].median(),
        }
    )
    if "travel_time_s" in view:
        frame["travel_time_s"] = grouped["travel_time_s"].median()
    counts = ["solved", "clear", "disc_clear"]
    frame[counts] = frame[counts].fillna(0).astype(int)
    frame["unclear"] = frame["solved"] - frame["clear"]
    frame["budget_bound"] = frame.index.isin(budget_bound(runs))
    frame = frame.sort_values(list(RANKING), ascending=list(RANKING.values()), kind="stable")
    return frame.rename_axis("planner_config").reset_index()


def _clear_test(runs: pd.DataFrame, view: pd.DataFrame, a: str, b: str, rule: Rule) -> dict:
    """``b`` against ``a`` on keeping the robot clear, query by query (a failed query keeps
    nobody clear): the paired sign test of :func:`study.stats.compare_success` (``view``: the
    runs' :func:`per_query_view`)."""
    everyone = runs[["map", "query_id", "planner_config"]].drop_duplicates()
    scored = everyone.merge(
        view[["map", "query_id", "planner_config", "clear"]], how="left", on=list(everyone)
    )
    scored["solved"] = scored["clear"].astype("boolean").fillna(False).astype(bool)
    return stats.compare_success(scored, a, b, alpha=rule.alpha)


def _against_next(runs: pd.DataFrame, view: pd.DataFrame, frame: pd.DataFrame, rule: Rule) -> str:
    """How the first of ``frame`` compares with the second: the paired sign test where one
    keeps the robot clear more often, the tie-break where they do it as often."""
    best, second = frame.index[0], frame.index[1]
    a, b = frame.loc[best], frame.loc[second]
    of = f"{int(b['clear'])} of {int(b['queries'])}"
    if a["clear"] == b["clear"]:
        if a["unclear"] != b["unclear"]:
            why = (
                f"fewer paths the robot cannot follow ({int(a['unclear'])} against "
                f"{int(b['unclear'])})"
            )
        elif a["length_ratio"] != b["length_ratio"]:
            why = (
                f"shorter paths ({human.ratio(a['length_ratio'])} against "
                f"{human.ratio(b['length_ratio'])})"
            )
        else:
            why = f"its time ({_time(a)} against {_time(b)})"
        return (
            f"`{second}` keeps it clear as often ({of}, {_time(b)}); `{best}` comes first "
            f"for {why}."
        )
    test = _clear_test(runs, view, second, best, rule)
    if test["verdict"] == "better":
        how = "significantly more often"
    elif test["verdict"] == "inconclusive":
        how = "more often, inconclusively (too few queries differ to decide),"
    else:
        how = "more often, not significantly,"
    return (
        f"It keeps the robot clear {how} than the next, `{second}` ({of}; sign test on the "
        f"{test['a_more'] + test['b_more']} queries where one of the two does and the other "
        f"not: {test['b_more']} against {test['a_more']}, p = {human.p_value(test['p'])})."
    )


def _time(row: pd.Series) -> str:
    text = human.duration(row["ompl_time_s"])
    return f"{text}, its time limit" if row["budget_bound"] else text


def plans_poses(runs: pd.DataFrame) -> bool:
    """Whether any of ``runs``' planners plans the robot's pose (its paths carry headings)."""
    names = [p for p in runs["planner"].dropna().unique() if p in BASELINES]
    return any(BASELINES[p].needs_footprint for p in names)


def recommendation(runs: pd.DataFrame, robot: Robot, rule: Rule = Rule()) -> str:
    """The paragraph that answers the robot's question from the numbers: the configuration
    that keeps the robot clear on the most queries, what it costs in length and time, whether
    the next safest is significantly less safe, the shortest-path planner's safety, and the
    queries on which no configuration keeps the robot clear."""
    view = per_query_view(runs, robot)
    frame = _frame(runs, view).set_index("planner_config")
    if frame.empty or frame["solved"].sum() == 0:
        return f"No configuration solved a query, so nothing can be said for {robot.title}."
    n = int(runs[["map", "query_id"]].drop_duplicates().shape[0])
    best = frame.index[0]
    top = frame.loc[best]
    how = f"minimum clearance at least {human.sig(robot.radius_m)} m"
    if robot.body:
        how = "its footprint, swept along the path and turning in place at its corners"
        if plans_poses(runs):
            how = (
                "its footprint, swept along the motion it makes: turning in place at a path's "
                "corners, or to the planned headings on a path of poses"
            )
    sentences = [
        f"For {robot.title}, over {n} queries on {runs['map'].nunique()} maps, "
        f"`{best}` keeps the robot clear of every obstacle ({how}) on the most queries: "
        f"{int(top['clear'])} of {int(top['queries'])}"
        + (
            f" (it finds no path on {int(top['queries'] - top['solved'])})"
            if top["solved"] < top["queries"]
            else ""
        )
        + f", with a median least clearance of {human.sig(top['min_clearance_m'])} m, paths a "
        f"median {human.ratio(top['length_ratio'])} the shortest found on each query, in a "
        f"median {_time(top)}"
        + (
            f", and trips of a median {human.duration(top['travel_time_s'])} under the robot's "
            "limits."
            if robot.body
            else "."
        )
    ]
    if robot.body:
        sentences.append(_disc_reading(frame, best))
    if len(frame) > 1:
        sentences.append(_against_next(runs, view, frame, rule))
    solved = frame[frame["solved"] > 0]
    shortest = solved["length_ratio"].idxmin()
    if shortest != best:
        row = solved.loc[shortest]
        sentences.append(
            f"The shortest paths, `{shortest}`'s (median {human.ratio(row['length_ratio'])}), "
            f"keep it clear on {int(row['clear'])} of {int(row['queries'])} queries (median "
            f"least clearance {human.sig(row['min_clearance_m'])} m), in a median {_time(row)}."
        )
    nobody = n - view[view["clear"]][["map", "query_id"]].drop_duplicates().shape[0]
    if nobody:
        sentences.append(
            f"On {nobody} of the {n} queries no configuration keeps the robot clear: the start "
            "or goal is closer to an obstacle than the robot's radius, the free space between "
            "them is narrower than the robot, or every planner cuts too close."
        )
    if robot.body:
        sentences.append(_rankings_words(view))
    return " ".join(sentences)


def _disc_reading(frame: pd.DataFrame, best: str) -> str:
    """What the inscribed radius alone, as Nav2's 2D planners check a path, says beside the
    footprint."""
    top = frame.loc[best]
    passed = int((frame["disc_clear"] - frame["clear"]).clip(lower=0).sum())
    return (
        f"By the inscribed radius alone, the reading of Nav2's 2D planners, `{best}` would keep "
        f"it clear on {int(top['disc_clear'])} of {int(top['queries'])}; over every "
        f"configuration that reading passes {passed} query paths whose footprint meets an "
        "obstacle."
    )


def rank_agreement(view: pd.DataFrame) -> dict[str, float]:
    """Per map, Kendall's τ between the configurations ranked by median path length and by
    median travel time (``view``: :func:`per_query_view` of a robot with a body), both over the
    queries of the map that every one of its configurations solved, so that a configuration's
    failures do not change the sample the others are ranked on; NaN where there are fewer than
    two configurations or no such query.

    >>> view = pd.DataFrame({"map": ["m"] * 3, "query_id": ["q"] * 3,
    ...                      "planner_config": ["a", "b", "c"],
    ...                      "length_cells": [1.0, 2.0, 3.0], "travel_time_s": [3.0, 2.0, 1.0]})
    >>> rank_agreement(view)
    {'m': -1.0}
    """
    taus = {}
    for map_name, rows in view.groupby("map", sort=True):
        rows = rows.dropna(subset=["length_cells", "travel_time_s"])
        configs = rows["planner_config"].nunique()
        shared = rows.groupby("query_id")["planner_config"].transform("nunique") == configs
        medians = rows[shared].groupby("planner_config")[["length_cells", "travel_time_s"]]
        medians = medians.median()
        if len(medians) < 2:
            taus[str(map_name)] = float("nan")
            continue
        tau = scipy_stats.kendalltau(medians["length_cells"], medians["travel_time_s"])
        taus[str(map_name)] = float(tau.statistic)
    return taus


def _rankings_words(view: pd.DataFrame) -> str:
    """How far ranking by travel time departs from ranking by length, per map."""
    taus = rank_agreement(view)
    parts = [
        f"{name} {'n/a' if human.missing(tau) else f'{tau:.2f}'}" for name, tau in taus.items()
    ]
    return (
        "Ranked by median travel time instead of median length, the configurations keep "
        f"their order with Kendall's τ of {', '.join(parts)} (1: the same order; turns in place "
        "and curves taken slowly make a shorter path a slower trip)."
    )


def robot_table(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` (:func:`robot_frame`) in human units."""
    return pd.DataFrame(
        {
            "configuration": [f"`{c}`" for c in frame["planner_config"]],
            "robot clear on": [
                f"{c} of {q}" for c, q in zip(frame["clear"], frame["queries"], strict=True)
            ],
            "solved": [
                f"{s} of {q}" for s, q in zip(frame["solved"], frame["queries"], strict=True)
            ],
            **(
                {
                    "inscribed radius clear on": [
                        f"{c} of {q}"
                        for c, q in zip(frame["disc_clear"], frame["queries"], strict=True)
                    ],
                    "travel time, median": [human.duration(v) for v in frame["travel_time_s"]],
                }
                if "travel_time_s" in frame
                else {}
            ),
            "least clearance (m), median": [human.sig(v) for v in frame["min_clearance_m"]],
            "length / shortest found, median": [human.ratio(v) for v in frame["length_ratio"]],
            "time to solution, median": [_time(row) for _, row in frame.iterrows()],
        }
    )
