"""The report's general tables: success, metric summaries and paired comparisons, per map or
per map family."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from study import stats
from study.columns import HIGHER_IS_BETTER
from study.stats import Rule


def family_view(runs: pd.DataFrame) -> pd.DataFrame:
    """Runs grouped by map family: the family stands in the ``map`` column, and query ids are
    made unique across the family's maps, so that statistics pool the family's queries.

    >>> runs = pd.DataFrame({"map": ["a", "b"], "map_family": "ros", "query_id": ["q", "q"]})
    >>> family_view(runs)[["map", "query_id"]].values.tolist()
    [['ros', 'a/q'], ['ros', 'b/q']]
    """
    return runs.assign(map=runs["map_family"], query_id=runs["map"] + "/" + runs["query_id"])


def summary_table(runs: pd.DataFrame, metrics: Sequence[str]) -> pd.DataFrame:
    """Median [IQR] with the 95 % interval of the median (or, with too few queries for one,
    the range), per map and planner configuration."""
    summary = stats.summarize(runs, metrics, by=("map", "planner_config"))
    summary = summary[summary["n"] > 0]
    text = [
        f"{m:.4g} [{q1:.4g}, {q3:.4g}] ({'CI' if kind == 'ci' else 'range'} {lo:.4g}–{hi:.4g})"
        for m, q1, q3, lo, hi, kind in zip(
            summary["median"],
            summary["q1"],
            summary["q3"],
            summary["ci_low"],
            summary["ci_high"],
            summary["ci_kind"],
            strict=True,
        )
    ]
    summary = summary.assign(value=text)
    wide = summary.pivot_table(
        index=["map", "planner_config"], columns="metric", values="value", aggfunc="first"
    )
    return wide[[m for m in metrics if m in wide.columns]].reset_index()


def success_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Success rates per map and configuration, with Wilson 95 % intervals over the effective
    number of trials (a deterministic planner's repeats count once: `stats.success_rate`)."""
    table = stats.success_rate(runs, by=("map", "planner_config"))
    return table.assign(
        success=[
            f"{s}/{t} runs, {q} queries = {r:.0%} (CI {lo:.0%}–{hi:.0%})"
            for s, t, q, r, lo, hi in zip(
                table["successes"],
                table["trials"],
                table["queries"],
                table["rate"],
                table["ci_low"],
                table["ci_high"],
                strict=True,
            )
        ]
    )[["map", "planner_config", "success"]]


def comparison_table(
    runs: pd.DataFrame, metric: str, reference: str, rule: Rule = Rule()
) -> pd.DataFrame:
    """Every configuration against ``reference`` on ``metric``, per map: many-to-one paired
    tests, Holm-corrected over those pairs, with Friedman's test across all of them."""
    frames = []
    lower = metric not in HIGHER_IS_BETTER
    for map_name in sorted(set(runs["map"])):
        sub = runs[runs["map"] == map_name]
        if reference not in set(sub["planner_config"]) or sub[metric].notna().sum() == 0:
            continue
        with_values = sorted(c for c, g in sub.groupby("planner_config") if g[metric].notna().any())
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
        pairs = result.pairs
        frames.append(
            pairs.assign(map=map_name, friedman_p=result.friedman_p)[
                ["map", *(c for c in stats.PAIR_COLUMNS if c != "p_raw"), "friedman_p"]
            ]
        )
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def success_comparison_table(
    runs: pd.DataFrame, reference: str, rule: Rule = Rule()
) -> pd.DataFrame:
    """Every configuration's success against ``reference``, per map: the paired sign test of
    `stats.compare_success`, Holm-corrected over the configurations of a map (failures are
    scored here, never by shrinking the metric comparisons' samples)."""
    rows = []
    for map_name in sorted(set(runs["map"])):
        sub = runs[runs["map"] == map_name]
        others = sorted(set(sub["planner_config"]) - {reference})
        if reference not in set(sub["planner_config"]) or not others:
            continue
        found = [stats.compare_success(sub, reference, other) for other in others]
        adjusted = stats.holm([f["p"] for f in found])
        for result, p_holm in zip(found, adjusted, strict=True):
            verdict = stats.success_verdict(
                p_holm,
                result["a_more"],
                result["b_more"],
                family_size=len(found),
                alpha=rule.alpha,
            )
            rows.append(
                {
                    "map": map_name,
                    "planner": result["planner_b"],
                    "queries": result["n"],
                    f"{reference} solves more": result["a_more"],
                    "it solves more": result["b_more"],
                    "p_holm": p_holm,
                    "verdict": verdict,
                }
            )
    return pd.DataFrame(rows)
