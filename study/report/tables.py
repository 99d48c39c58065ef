"""The report's general tables: success, metric summaries, times and paired comparisons, per map
or per map family.

Each table comes twice: for reading (``*_table``: human units from :mod:`study.report.human`,
planners grouped and ordered as in every figure, :func:`study.figures.style.lineup`) and as
numbers (``*_frame``: the CSV files beside the report, every digit kept).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from study import stats
from study.columns import COLUMNS, HIGHER_IS_BETTER
from study.figures.style import (
    _natural_key,
    budget_bound,
    configurations,
    lineup,
    planner_styles,
)
from study.report import human
from study.stats import Rule

BUDGET_BOUND = "budget-bound"


def _is_time(metric: str) -> bool:
    return metric in COLUMNS and COLUMNS[metric].unit == "s"


def family_view(runs: pd.DataFrame) -> pd.DataFrame:
    """Runs grouped by map family: the family stands in the ``map`` column, and query ids are
    made unique across the family's maps, so that statistics pool the family's queries.

    >>> runs = pd.DataFrame({"map": ["a", "b"], "map_family": "ros", "query_id": ["q", "q"]})
    >>> family_view(runs)[["map", "query_id"]].values.tolist()
    [['ros', 'a/q'], ['ros', 'b/q']]
    """
    return runs.assign(map=runs["map_family"], query_id=runs["map"] + "/" + runs["query_id"])


def resolutions(runs: pd.DataFrame) -> dict[str, float | None]:
    """Each map's resolution in metres per cell: the ``cell_size_m`` its rows record, or for
    results without that column the ratio its runs measured (path length in metres over length
    in cells); ``None`` where neither is known.

    >>> resolutions(pd.DataFrame({"map": ["a", "b"], "length_cells": [10.0, 4.0],
    ...                           "length_m": [5.0, float("nan")]}))
    {'a': 0.5, 'b': None}
    >>> resolutions(pd.DataFrame({"map": ["a"], "cell_size_m": [0.05], "length_cells": [0.0],
    ...                           "length_m": [0.0]}))
    {'a': 0.05}
    """
    out: dict[str, float | None] = {}
    for map_name, rows in runs.groupby("map", sort=False):
        per_cell = float("nan")
        if "cell_size_m" in rows:
            per_cell = rows["cell_size_m"].median()
        if human.missing(per_cell) and "length_m" in rows:
            ok = rows["length_cells"].gt(0) & rows["length_m"].notna()
            per_cell = (rows.loc[ok, "length_m"] / rows.loc[ok, "length_cells"]).median()
        out[str(map_name)] = None if human.missing(per_cell) else float(round(per_cell, 9))
    return out


def map_order(runs: pd.DataFrame) -> list[str]:
    """The maps of ``runs`` in natural order (paper-10x10 before paper-100x100)."""
    return sorted(set(runs["map"].astype(str)), key=_natural_key)


def _ordered(frame: pd.DataFrame, runs: pd.DataFrame, column: str = "planner_config"):
    """``frame``'s rows by map (as the runs list them), then planner in the report's order,
    with the planner's group beside it."""
    order = {name: i for i, name in enumerate(lineup(runs))}
    maps = {name: i for i, name in enumerate(map_order(runs))}
    looks = planner_styles(configurations(runs))
    frame = frame.assign(
        _m=frame["map"].map(maps), _p=frame[column].map(order).fillna(len(order))
    ).sort_values(["_m", "_p"], kind="stable")
    group = frame[column].map(lambda c: looks[c].group.title if c in looks else "")
    frame = frame.drop(columns=["_m", "_p"])
    frame.insert(frame.columns.get_loc(column), "group", group)
    return frame.reset_index(drop=True)


def summary_frame(runs: pd.DataFrame, metrics: Sequence[str]) -> pd.DataFrame:
    """Median, quartiles and the 95 % interval of the median (or the range) over queries, per
    map, configuration and metric (`study.stats.summarize`), as numbers."""
    summary = stats.summarize(runs, metrics, by=("map", "planner_config"))
    return _ordered(summary[summary["n"] > 0], runs)


def summary_table(
    runs: pd.DataFrame, metrics: Sequence[str], summary: pd.DataFrame | None = None
) -> pd.DataFrame:
    """Median [interquartile range] over queries in human units, per map and configuration
    (from ``summary``, :func:`summary_frame`, where given); a budget-bound configuration's
    times say so."""
    summary = summary_frame(runs, metrics) if summary is None else summary
    metres = resolutions(runs)
    bound = budget_bound(runs)
    text = []
    for row in summary.itertuples(index=False):
        res = metres.get(row.map)

        def fmt(v, metric=row.metric, res=res):
            return human.metric_value(metric, v, res)

        cell = f"{fmt(row.median)} [{fmt(row.q1)} to {fmt(row.q3)}]"
        if row.planner_config in bound and _is_time(row.metric):
            cell = f"{BUDGET_BOUND}: {cell}"
        text.append(cell)
    summary = summary.assign(value=text)
    wide = summary.pivot_table(
        index=["map", "group", "planner_config"], columns="metric", values="value", aggfunc="first"
    ).reset_index()
    wide = _ordered(wide.drop(columns="group"), runs)
    wide = wide[["map", "group", "planner_config", *[m for m in metrics if m in wide.columns]]]
    return wide.rename(columns={m: COLUMNS[m].label if m in COLUMNS else m for m in metrics})


def success_frame(runs: pd.DataFrame) -> pd.DataFrame:
    """Success rates per map and configuration with Wilson 95 % intervals over the effective
    number of trials (`stats.success_rate`), as numbers."""
    return _ordered(stats.success_rate(runs, by=("map", "planner_config")), runs)


def success_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Success per map and configuration, for reading."""
    table = success_frame(runs)
    return table.assign(
        success=[
            f"{s}/{t} runs, {q} queries: {human.percent(100 * r)} "
            f"(CI {human.percent(100 * lo)} to {human.percent(100 * hi)}"
            f"{', one query: its runs are one trial' if kind == 'one query' else ''})"
            for s, t, q, r, lo, hi, kind in zip(
                table["successes"],
                table["trials"],
                table["queries"],
                table["rate"],
                table["ci_low"],
                table["ci_high"],
                table["ci_kind"],
                strict=True,
            )
        ]
    )[["map", "group", "planner_config", "success"]]


def comparison_frame(
    runs: pd.DataFrame, metric: str, reference: str, rule: Rule = Rule()
) -> pd.DataFrame:
    """Every configuration against ``reference`` on ``metric``, per map: many-to-one paired
    tests, Holm-corrected over those pairs, with Friedman's test across all of them; as
    numbers. On a time metric, a pair with a budget-bound configuration has no verdict
    (``budget-bound``): its time is its limit, not a time to solution."""
    frames = []
    lower = metric not in HIGHER_IS_BETTER
    timing = _is_time(metric)
    bound = budget_bound(runs)
    for map_name in map_order(runs):
        sub = runs[runs["map"] == map_name]
        if reference not in set(sub["planner_config"]) or sub[metric].notna().sum() == 0:
            continue
        with_values = _measured(sub, metric)
        if reference not in with_values or len(with_values) < 2:
            continue
        result = stats.compare(
            sub,
            metric,
            planners=with_values,
            lower_is_better=lower,
            against=reference,
            alpha=rule.alpha,
            threshold=rule.threshold,
        )
        pairs = result.pairs.assign(map=map_name, friedman_p=result.friedman_p)
        if timing:
            either = pairs["planner_a"].isin(bound) | pairs["planner_b"].isin(bound)
            pairs.loc[either, "verdict"] = BUDGET_BOUND
        frames.append(
            pairs[["map", *(c for c in stats.PAIR_COLUMNS if c != "p_raw"), "friedman_p"]]
        )
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def comparison_table(
    runs: pd.DataFrame,
    metric: str,
    reference: str,
    rule: Rule = Rule(),
    pairs: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """:func:`comparison_frame` (or ``pairs``, where given) for reading: the other planner,
    its median and the reference's, the ratio with its interval, Holm's p and the verdict."""
    if pairs is None:
        pairs = comparison_frame(runs, metric, reference, rule)
    if pairs.empty:
        return pairs
    metres = resolutions(runs)
    other = np.where(pairs["planner_a"] == reference, pairs["planner_b"], pairs["planner_a"])
    # The pairs name the reference first or second; the ratio is b / a either way.
    flip = (pairs["planner_b"] == reference).to_numpy()
    ratio = np.where(flip, 1 / pairs["ratio"], pairs["ratio"])
    low = np.where(flip, 1 / pairs["ratio_high"], pairs["ratio_low"])
    high = np.where(flip, 1 / pairs["ratio_low"], pairs["ratio_high"])
    kinds = pairs["ratio_kind"]
    mine = np.where(flip, pairs["median_a"], pairs["median_b"])
    theirs = np.where(flip, pairs["median_b"], pairs["median_a"])
    table = pd.DataFrame(
        {
            "map": pairs["map"],
            "planner_config": other,
            "queries": pairs["n"],
            "its median": [
                human.metric_value(metric, v, metres.get(m))
                for v, m in zip(mine, pairs["map"], strict=True)
            ],
            f"{reference}'s": [
                human.metric_value(metric, v, metres.get(m))
                for v, m in zip(theirs, pairs["map"], strict=True)
            ],
            f"ratio to {reference} (95 % CI)": [
                f"{human.ratio(r)} ({human.ratio_interval(lo, hi, kind)})"
                for r, lo, hi, kind in zip(ratio, low, high, kinds, strict=True)
            ],
            "p (Holm)": [human.p_value(p) for p in pairs["p_holm"]],
            "verdict": pairs["verdict"].where(
                pairs["verdict"] != BUDGET_BOUND, "no verdict: budget-bound time"
            ),
        }
    )
    return _ordered(table, runs)


def _measured(runs: pd.DataFrame, metric: str) -> list[str]:
    """The configurations of ``runs`` with a value of ``metric``, in the report's order."""
    return [c for c in lineup(runs) if runs.loc[runs["planner_config"] == c, metric].notna().any()]


def pairwise_frame(runs: pd.DataFrame, metric: str, rule: Rule = Rule()) -> pd.DataFrame:
    """Every pair of configurations on ``metric``, per map (Holm over the pairs of a map), as
    numbers; on a time metric, the budget-bound configurations are left out (their time is
    their limit, so no time comparison is drawn from it)."""
    frames = []
    lower = metric not in HIGHER_IS_BETTER
    timing = _is_time(metric)
    bound = budget_bound(runs)
    for map_name in map_order(runs):
        sub = runs[runs["map"] == map_name]
        names = [c for c in _measured(sub, metric) if not (timing and c in bound)]
        if len(names) < 2:
            continue
        result = stats.compare(
            sub,
            metric,
            planners=names,
            lower_is_better=lower,
            alpha=rule.alpha,
            threshold=rule.threshold,
        )
        pairs = result.pairs.assign(map=map_name, metric=metric)
        frames.append(pairs[["map", "metric", *stats.PAIR_COLUMNS]])
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def _wide(cells: dict[tuple[str, str], str], runs: pd.DataFrame) -> pd.DataFrame:
    """One row per configuration (grouped, in the report's order), one column per map; the
    group is named on its first row only."""
    looks = planner_styles(configurations(runs))
    maps = map_order(runs)
    rows, last = [], None
    for config, look in looks.items():
        if not any((m, config) in cells for m in maps):
            continue
        group = look.group.title if look.group.title != last else ""
        last = look.group.title
        row = {"group": group, "planner_config": config}
        row.update({m: cells.get((m, config), human.NO_VALUE) for m in maps})
        rows.append(row)
    return pd.DataFrame(rows)


def time_table(
    runs: pd.DataFrame,
    reference: str | None,
    rule: Rule = Rule(),
    pairs: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """Time to solution per configuration (rows) and map (columns): the median over queries
    of OMPL's time per run (every planner alike), with the ratio to ``reference`` and its
    verdict (from ``pairs``, :func:`comparison_frame` on ``ompl_time_s``, where given). A
    budget-bound configuration's cell says so, with its limit, and has no ratio or verdict."""
    bound = budget_bound(runs)
    verdicts = {}
    if reference is not None and reference in set(runs["planner_config"]):
        readable = comparison_table(runs, "ompl_time_s", reference, rule, pairs)
        ratio_column = f"ratio to {reference} (95 % CI)"
        for row in readable.to_dict("records"):
            ratio = row[ratio_column].split(" (")[0]
            verdicts[row["map"], row["planner_config"]] = f"{ratio}, {row['verdict']}"
    cells = {}
    for map_name in map_order(runs):
        sub = runs[runs["map"] == map_name]
        limit = sub["time_limit_s"].median() if "time_limit_s" in sub else float("nan")
        medians = stats.per_query(sub, "ompl_time_s").groupby("planner_config")["ompl_time_s"]
        for config, value in medians.median().items():
            time = human.duration(value)
            if config in bound:
                cells[map_name, config] = (
                    f"{BUDGET_BOUND}: {time} (limit {human.duration(limit)}), no verdict"
                )
            elif config == reference:
                cells[map_name, config] = f"{time} (reference)"
            elif (map_name, config) in verdicts:
                cells[map_name, config] = f"{time} ({verdicts[map_name, config]})"
            else:
                cells[map_name, config] = time
    return _wide(cells, runs)


def success_overview(runs: pd.DataFrame) -> pd.DataFrame:
    """Each configuration's success rate over its runs, per map: one row per configuration,
    one column per map (the intervals: :func:`success_table`)."""
    table = success_frame(runs)
    cells = {
        (row.map, row.planner_config): (
            f"{human.percent(100 * row.rate)} ({row.successes}/{row.trials} runs)"
        )
        for row in table.itertuples(index=False)
    }
    return _wide(cells, runs)


def success_comparison_table(
    runs: pd.DataFrame, reference: str, rule: Rule = Rule()
) -> pd.DataFrame:
    """Every configuration's success against ``reference``, per map: the paired sign test of
    `stats.compare_success`, Holm-corrected over the configurations of a map (failures are
    scored here, never by shrinking the metric comparisons' samples)."""
    rows = []
    for map_name in map_order(runs):
        sub = runs[runs["map"] == map_name]
        others = [c for c in lineup(sub) if c != reference]
        if reference not in set(sub["planner_config"]) or not others:
            continue
        found = [stats.compare_success(sub, reference, other) for other in others]
        adjusted = stats.holm([f["p"] for f in found])
        can_decide = stats.decidable_family(
            [f["p"] for f in found], [f["p_min"] for f in found], rule.alpha
        )
        for result, p_holm, decides in zip(found, adjusted, can_decide, strict=True):
            verdict = stats.success_verdict(
                p_holm,
                result["a_more"],
                result["b_more"],
                alpha=rule.alpha,
                decidable=bool(decides),
            )
            rows.append(
                {
                    "map": map_name,
                    "planner_config": result["planner_b"],
                    "queries": result["n"],
                    f"{reference} solves more": result["a_more"],
                    "it solves more": result["b_more"],
                    "p (Holm)": human.p_value(p_holm),
                    "verdict": verdict,
                }
            )
    table = pd.DataFrame(rows)
    return _ordered(table, runs) if len(table) else table
