"""Each claim of the paper about its method against traditional A*, checked on every query
with a verdict: the direction from one paired test, the size against the paper's number."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from study import stats
from study.paper import (
    CLAIMED_NODE_REDUCTION_PCT,
    CLAIMED_TIME_REDUCTION_PCT,
    IMPROVED,
    PAPER_QUERY,
    TABLE_II,
    TRADITIONAL,
    UNSMOOTHED,
)
from study.stats import Rule


@dataclass(frozen=True)
class ClaimCheck:
    """One of the paper's claims, what we measured, and the verdict: ``metric`` of
    ``candidate`` against traditional A* is what it was decided on."""

    claim: str
    measured: list[str]
    verdict: str
    metric: str = ""
    candidate: str = IMPROVED


def _pair(runs: pd.DataFrame, metric: str, map_name: str, lower_is_better: bool) -> pd.Series:
    comparison = stats.compare(
        runs,
        metric,
        map=map_name,
        planners=[TRADITIONAL, IMPROVED],
        lower_is_better=lower_is_better,
    )
    return comparison.pairs.iloc[0]


def _verdict(hits: Sequence[bool], decidable: Sequence[bool] = ()) -> str:
    if all(hits):
        return "holds"
    if not all(decidable):
        return "inconclusive: too few queries for the test to reach α on some map"
    return "holds in part" if any(hits) else "does not hold"


def _difference_claim(
    runs: pd.DataFrame,
    claim: str,
    metric: str,
    *,
    want: str,
    lower_is_better: bool = True,
    claimed_pct: Sequence[int] | None = None,
    claimed_difference: float | None = None,
    rule: Rule = Rule(),
) -> ClaimCheck:
    """Check a claimed difference on each paper map: its direction (paired Wilcoxon on the
    log-ratios, Holm across the maps, beyond the practical threshold; "inconclusive" where the
    map's queries cannot reach α) and, where the paper gives one, its size, like with like:
    the paper's percentage, measured on its one query, against ours on that query (reached
    when ours is at least the claimed reduction, within the practical threshold); the
    interval over every query of the map is reported beside it as the different quantity it
    is. A claimed difference in the metric's units is reached by the median per-query
    difference."""
    maps = [paper.map_name for paper in TABLE_II]
    rows = [_pair(runs, metric, m, lower_is_better) for m in maps]
    p_maps = stats.holm([row["p_raw"] for row in rows])
    measured, hits, sized, decidable = [], [], [], []
    for i, (map_name, row) in enumerate(zip(maps, rows, strict=True)):
        can_decide = stats.decidable(int(row["n_nonzero"]), len(maps), rule.alpha)
        found = stats.verdict(
            p_maps[i],
            row["ratio"],
            alpha=rule.alpha,
            threshold=rule.threshold,
            lower_is_better=lower_is_better,
            decidable=can_decide,
        )
        red = stats.reduction(runs, metric, TRADITIONAL, IMPROVED, map=map_name)
        text = (
            f"{map_name}: A* {row['median_a']:.4g}, hybrid {row['median_b']:.4g} (median per "
            f"query, n = {row['n']}); over all its queries a reduction of {red.percent:.0f} % "
            f"(95 % CI {red.low:.0f} to {red.high:.0f})"
        )
        if claimed_pct is not None:
            ours = _paper_query_reduction(runs, metric, map_name)
            claimed_ratio = 1.0 - claimed_pct[i] / 100.0
            reached = (1.0 - ours / 100.0) <= claimed_ratio * (1.0 + rule.threshold)
            sized.append(bool(reached))
            text += (
                f"; on the paper's query {ours:.0f} %, the paper's {claimed_pct[i]} % "
                f"({'reached' if reached else 'not reached'})"
            )
        if claimed_difference is not None:
            difference = _median_difference(runs, metric, map_name)
            sized.append(difference >= claimed_difference / 2)
            text += f"; median difference {difference:+.2f}"
        measured.append(
            f"{text}; p = {p_maps[i]:.2g} (Holm over the three maps), paired dominance "
            f"{row['effect_size']:+.2f}: {found}"
        )
        hits.append(found == want)
        decidable.append(can_decide)
    verdict = _verdict(hits, decidable)
    if verdict == "holds" and not all(sized):
        off = ", ".join(m for m, ok in zip(maps, sized, strict=True) if not ok)
        verdict = f"holds in direction; not in size on {off}"
    return ClaimCheck(claim, measured, verdict, metric)


def _paper_query_reduction(runs: pd.DataFrame, metric: str, map_name: str) -> float:
    """100 · (1 - hybrid / A*) on the paper's own query: medians over its runs."""
    both = _per_query_pairs(runs, metric, map_name, IMPROVED)
    if PAPER_QUERY not in both.index:
        return math.nan
    before, after = both.loc[PAPER_QUERY, TRADITIONAL], both.loc[PAPER_QUERY, IMPROVED]
    return 100.0 * (1.0 - after / before) if before else math.nan


def _per_query_pairs(runs: pd.DataFrame, metric: str, map_name: str, other: str) -> pd.DataFrame:
    """Per-query values of A* and ``other`` on one map, the queries both solved."""
    table = stats.per_query(runs[runs["map"] == map_name], metric)
    wide = table.pivot(index="query_id", columns="planner_config", values=metric)
    return wide[[TRADITIONAL, other]].dropna()


def _median_difference(runs: pd.DataFrame, metric: str, map_name: str) -> float:
    """The median over queries of the hybrid's value minus A*'s (per-query medians)."""
    both = _per_query_pairs(runs, metric, map_name, IMPROVED)
    return float((both[IMPROVED] - both[TRADITIONAL]).median()) if len(both) else math.nan


def paper_claims(runs: pd.DataFrame, rule: Rule = Rule()) -> list[ClaimCheck]:
    """The paper's claims about its method against traditional A*, checked on every query."""
    checks = [
        _difference_claim(
            runs,
            "Search time is reduced by 67 %, 77 % and 95 % on the 10×10, 20×20 and 50×50 maps "
            "(abstract, Table II).",
            "search_time_s",
            want="better",
            claimed_pct=CLAIMED_TIME_REDUCTION_PCT,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The number of search nodes is reduced by 80 %, 76 % and 95 % (abstract, Table II).",
            "expanded_nodes",
            want="better",
            claimed_pct=CLAIMED_NODE_REDUCTION_PCT,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The distance between the robot and the obstacles is increased, by about one grid "
            "cell (abstract, §III.B): the minimum clearance of the path.",
            "min_clearance_cells",
            want="better",
            lower_is_better=False,
            claimed_difference=1.0,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The path keeps the safety distance (one cell) from obstacles: the share of the "
            "path's length inside it.",
            "unsafe_fraction",
            want="better",
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The path is smoother (§III.B, conclusion): the total turning along the path (the "
            "sum of absolute heading changes, the same for a curve whatever its vertices; the "
            "maximum curvature, per one-cell stretch, is in the report's tables).",
            "total_turning_rad",
            want="better",
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The path is longer than traditional A*'s (Table II, §III.B).",
            "length_cells",
            want="worse",
            rule=rule,
        ),
    ]
    # Optimality is a property of the search's cell path; the spline changes the length by
    # itself, so the unsmoothed configuration answers where the experiment has it.
    searched = UNSMOOTHED if UNSMOOTHED in set(runs["planner_config"]) else IMPROVED
    measured, hits = [], []
    for paper in TABLE_II:
        both = _per_query_pairs(runs, "length_cells", paper.map_name, searched)
        optimal = np.isclose(both[searched], both[TRADITIONAL], rtol=1e-9, atol=1e-9)
        measured.append(
            f"{paper.map_name}: the cell path of `{searched}` is as short as A*'s (the "
            f"optimum) on {int(optimal.sum())} of {len(both)} queries"
        )
        hits.append(bool(optimal.all()) and len(both) > 0)
    checks.append(
        ClaimCheck(
            "The method finds an optimum path while ensuring safety (§III.B).",
            measured,
            _verdict(hits),
            "length_cells",
            searched,
        )
    )
    return checks
