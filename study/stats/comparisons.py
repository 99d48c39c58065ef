"""The study's tables of statistics, from the runner's long table: per-query values, summaries
with spread, success rates, paired comparisons of planners with their verdicts, reductions
against a reference, and the rule that says when a difference counts. The conventions are
:mod:`study.stats`'.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd
from scipy import stats

from study.columns import DEFAULT_METRICS
from study.stats.estimators import (
    IntervalKind,
    decidable_family,
    effective_trials,
    exp_centre,
    holm,
    log_ratios,
    median_interval,
    min_attainable_p,
    sign_test_min_p,
    signed_rank_p,
    wilson_interval,
)

KEYS: tuple[str, ...] = ("map", "query_id", "planner_config")
"""The columns that name one query of one planner configuration: the unit of the statistics."""


# scipy's documentation: the χ² approximation of Friedman's p-value is reliable from about ten
# blocks on; below that the test is skipped rather than reported with a misleading p.
FRIEDMAN_MIN_QUERIES = 10


Verdict = Literal["better", "worse", "no difference", "inconclusive"]


PAIR_COLUMNS = (
    "planner_a",
    "planner_b",
    "n",
    "n_nonzero",
    "median_a",
    "median_b",
    "ratio",
    "ratio_low",
    "ratio_high",
    "ratio_level",
    "ratio_kind",
    "p_raw",
    "p_min",
    "p_holm",
    "effect_size",
    "verdict",
)


@dataclass(frozen=True, eq=False)
class Comparison:
    """The result of `compare`: a Friedman test across planners and a table of pairs.

    Attributes
    ----------
    metric : str
        The metric compared.
    map : str or None
        The map the comparison is restricted to; None pools every map (queries stay paired by
        ``(map, query_id)``).
    planners : tuple of str
        The planner configurations compared, in the order of the pairs.
    n_queries : int
        Queries solved by every compared planner: the sample of the Friedman test (each pair
        has its own, ``n`` in `pairs`).
    n_excluded : int
        Queries run by some compared planner but not solved (with a value) by all of them.
    friedman_statistic, friedman_p : float
        Friedman's χ² statistic and p-value across all planners; NaN when skipped.
    friedman_skipped : str or None
        Why the Friedman test was not run, or None if it was.
    pairs : pandas.DataFrame
        One row per pair ``(planner_a, planner_b)`` with columns `PAIR_COLUMNS`: ``n`` queries
        both solved, ``n_nonzero`` of them with different values; ``ratio`` is ``b / a`` as the
        Hodges–Lehmann estimate of the log-ratios, with the interval ``[ratio_low,
        ratio_high]`` that inverts the pair's test, the confidence it attains
        (``ratio_level``) and its kind (``ratio_kind``, see `ShiftEstimate`); ``p_raw`` is
        the Wilcoxon p-value, ``p_min`` the smallest it could be with the same magnitudes
        (`min_attainable_p`) and ``p_holm`` it Holm-adjusted over all pairs; ``verdict`` says
        how ``planner_b`` does against ``planner_a``.
    alpha, threshold, lower_is_better, confidence
        The settings the verdicts were made with.
    """

    metric: str
    map: str | None
    planners: tuple[str, ...]
    n_queries: int
    n_excluded: int
    friedman_statistic: float
    friedman_p: float
    friedman_skipped: str | None
    pairs: pd.DataFrame
    alpha: float
    threshold: float
    lower_is_better: bool
    confidence: float


@dataclass(frozen=True)
class Reduction:
    """The median percent reduction of a metric from a baseline to a candidate (`reduction`).

    ``percent`` is ``100 · (1 - r)`` for the ratio ``r`` = candidate / baseline of `compare`:
    positive when the candidate's value is lower. ``[low, high]`` is its interval at
    ``confidence``, the inversion of the test that gives the pair's p-value, and ``level``
    and ``kind`` are those of `ShiftEstimate`: where ``kind`` is "too few" no interval
    exists (``low`` is ``-inf`` and ``high`` 100) and a report gives the range of the
    per-query reductions, ``[range_low, range_high]``, instead. ``n`` is the number of
    queries both planners solved.
    """

    metric: str
    map: str | None
    baseline: str
    candidate: str
    n: int
    percent: float
    low: float
    high: float
    confidence: float
    level: float
    kind: IntervalKind
    range_low: float
    range_high: float


def per_query(
    df: pd.DataFrame, metric: str, *, how: Literal["median", "mean", "min"] = "median"
) -> pd.DataFrame:
    """Collapse the repeats of each query to one value per planner configuration.

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows with the columns `KEYS`, ``solved`` and ``metric``.
    metric : str
        The metric column.
    how : {"median", "mean", "min"}
        How the solved runs of a query are combined.

    Returns
    -------
    pandas.DataFrame
        Columns ``map, query_id, planner_config, <metric>``, sorted by the keys; queries
        without a solved run that has a value are left out.

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({
    ...     "map": "m", "query_id": ["q0", "q0", "q0", "q1"], "planner_config": "astar",
    ...     "run": [0, 1, 2, 0], "solved": [True, True, False, True],
    ...     "search_time_s": [1.0, 3.0, float("nan"), 2.0],
    ... })
    >>> per_query(runs, "search_time_s")
      map query_id planner_config  search_time_s
    0   m       q0          astar            2.0
    1   m       q1          astar            2.0
    """
    if how not in ("median", "mean", "min"):
        raise ValueError(f"how must be 'median', 'mean' or 'min', not {how!r}")
    _require_columns(df, [*KEYS, "solved", metric])
    solved = df["solved"].to_numpy(dtype=bool, na_value=False)
    values = df[metric].to_numpy(dtype=float, na_value=np.nan)
    frame = df.loc[:, list(KEYS)].assign(**{metric: np.where(solved, values, np.nan)})
    grouped = frame.groupby(list(KEYS), sort=True, observed=True)[metric]
    return grouped.agg(how).dropna().reset_index()


def summarize(
    df: pd.DataFrame,
    metrics: Sequence[str] = DEFAULT_METRICS,
    *,
    by: Sequence[str] = ("map", "planner_config"),
    confidence: float = 0.95,
) -> pd.DataFrame:
    """Median, quartiles and an interval of the median, per group and metric.

    Every statistic is computed on per-query values (`per_query`). Each group of ``df``
    appears for each metric, with ``n = 0`` and NaN values where no query has a value.

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows (see the module docstring).
    metrics : sequence of str
        The metric columns, `DEFAULT_METRICS` by default.
    by : sequence of str
        Grouping columns, a subset of ``("map", "planner_config")``; ``("planner_config",)``
        pools the queries of all maps.
    confidence : float
        Confidence level of the interval.

    Returns
    -------
    pandas.DataFrame
        Columns ``*by, metric, n, median, q1, q3, ci_low, ci_high, ci_kind``: ``n`` queries,
        the median, the first and third quartiles (linear interpolation) and the interval of
        `median_interval`; ``ci_kind`` says whether it is a confidence interval (``"ci"``) or,
        with fewer queries than that needs, the range (``"range"``; NaN without a query).

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({
    ...     "map": "m", "query_id": ["q0", "q1", "q2", "q3"], "planner_config": "astar",
    ...     "run": 0, "solved": True, "length_cells": [10.0, 12.0, 14.0, 20.0],
    ... })
    >>> table = summarize(runs, ["length_cells"])
    >>> table[["planner_config", "metric", "n", "median", "q1", "q3"]]
      planner_config        metric  n  median    q1    q3
    0          astar  length_cells  4    13.0  11.5  15.5
    >>> bool((table["ci_low"] <= table["median"]).all())
    True
    """
    by = list(by)
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if not by or not set(by) <= {"map", "planner_config"}:
        raise ValueError(f"by must be a non-empty subset of ('map', 'planner_config'), not {by}")
    _require_columns(df, [*KEYS, "solved", *metrics])
    groups = list(df.loc[:, by].drop_duplicates().sort_values(by).itertuples(index=False))
    rows = []
    for metric in metrics:
        values = {
            key: group[metric].to_numpy()
            for key, group in per_query(df, metric).groupby(by, sort=True)
        }
        for key in groups:
            x = values.get(tuple(key), np.empty(0))
            low, high, kind = median_interval(x, confidence)
            q1, median, q3 = np.percentile(x, [25, 50, 75]) if x.size else (np.nan,) * 3
            rows.append((*key, metric, x.size, median, q1, q3, low, high, kind))
    columns = [*by, "metric", "n", "median", "q1", "q3", "ci_low", "ci_high", "ci_kind"]
    return pd.DataFrame(rows, columns=columns)


def success_rate(
    df: pd.DataFrame, by: Sequence[str] = ("map", "planner_config"), *, confidence: float = 0.95
) -> pd.DataFrame:
    """Solved runs over all runs per group, with a Wilson interval for clustered trials.

    The runs of one query are not independent trials: a deterministic planner's repeats all
    end alike. The interval is Wilson's with the effective number of trials of Kish's design
    effect, ``runs / (1 + (m - 1) ρ)``, where ``m`` is the runs per query and ``ρ`` the
    intra-query correlation of success (one-way ANOVA estimate, clipped to ``[0, 1]``): a
    deterministic planner's trials are its queries, a planner whose runs vary independently
    has all its runs as trials. A group of one query has no between-query variation to
    estimate ``ρ`` from, and its runs say nothing about other queries: it is one trial
    (``ρ = 1``, the fewest trials any ``ρ`` gives), however many runs it has, and its
    ``ci_kind`` says "one query".

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows with ``solved``, ``map``, ``query_id`` and the ``by`` columns.
    by : sequence of str
        Grouping columns (any columns of ``df``).
    confidence : float
        Confidence level of the interval.

    Returns
    -------
    pandas.DataFrame
        Columns ``*by, successes, trials, queries, effective_trials, rate, ci_low, ci_high,
        ci_kind``, sorted by ``by``; ``ci_kind`` is "wilson" (the interval over
        ``effective_trials``), or "one query" where the group has a single query (the
        interval of one trial).

    Examples
    --------
    Five identical repeats of 21 queries, 20 of them solved: the interval of 20 / 21.

    >>> import pandas as pd
    >>> runs = pd.DataFrame({"map": "m", "planner_config": "astar", "run": list(range(5)) * 21,
    ...                      "query_id": [f"q{i // 5}" for i in range(105)],
    ...                      "solved": [i < 100 for i in range(105)]})
    >>> table = success_rate(runs)
    >>> table[["successes", "trials", "effective_trials", "ci_low", "ci_high"]].round(3)
       successes  trials  effective_trials  ci_low  ci_high
    0        100     105              21.0   0.773    0.992

    Five identical runs of one query are one trial, not five:

    >>> one = success_rate(runs[runs["query_id"] == "q0"])
    >>> one[["successes", "trials", "effective_trials", "ci_low", "ci_high", "ci_kind"]].round(3)
       successes  trials  effective_trials  ci_low  ci_high    ci_kind
    0          5       5               1.0   0.207      1.0  one query
    """
    by = list(by)
    _require_columns(df, [*by, "map", "query_id", "solved"])
    frame = df.loc[:, list(dict.fromkeys([*by, "map", "query_id"]))].assign(
        solved=df["solved"].to_numpy(dtype=bool, na_value=False)
    )
    rows = []
    for key, group in frame.groupby(by, sort=True, observed=True):
        per_query = group.groupby(["map", "query_id"], observed=True)["solved"].agg(["sum", "size"])
        successes, trials = int(per_query["sum"].sum()), int(per_query["size"].sum())
        n_eff = effective_trials(per_query["sum"].to_numpy(), per_query["size"].to_numpy())
        low, high = wilson_interval(successes / trials, n_eff, confidence)
        kind = "one query" if len(per_query) == 1 else "wilson"
        key = key if isinstance(key, tuple) else (key,)
        rate = successes / trials
        rows.append((*key, successes, trials, len(per_query), n_eff, rate, low, high, kind))
    columns = [*by, "successes", "trials", "queries", "effective_trials", "rate"]
    return pd.DataFrame(rows, columns=[*columns, "ci_low", "ci_high", "ci_kind"])


def compare(
    df: pd.DataFrame,
    metric: str,
    *,
    map: str | None = None,
    planners: Sequence[str] | None = None,
    alpha: float = 0.01,
    threshold: float = 0.05,
    lower_is_better: bool = True,
    confidence: float = 0.95,
    against: str | None = None,
) -> Comparison:
    """Compare planner configurations on one metric, each pair on the queries both solved.

    A Friedman test across all planners (with at least three planners and
    `FRIEDMAN_MIN_QUERIES` queries that all of them solved), and for every pair a Wilcoxon
    signed-rank test on the per-query log-ratios, Holm-adjusted over all pairs, with the
    ratio of its Hodges–Lehmann estimate and the paired Cliff's δ (definitions in the module
    docstring). Holm controls the family-wise error by itself, so the pairs are tested whatever
    Friedman's p; it is reported beside them.

    ``planner_b`` is "better" than ``planner_a`` if ``p_holm < alpha`` and the ratio ``b / a``
    is below ``1 / (1 + threshold)`` (above ``1 + threshold`` if higher is better), "worse" for
    the mirror case, "inconclusive" if no signs of the pair's differences could bring its
    Holm-adjusted p below ``alpha``, the other pairs' p-values as they are
    (`decidable_family`), and "no difference" otherwise. The
    threshold is symmetric on a log scale, as asv's factor, so swapping the planners mirrors
    the verdict.

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows (see the module docstring). The metric must not be negative.
    metric : str
        The metric column.
    map : str, optional
        Restrict to one map; by default every map is used, queries paired by
        ``(map, query_id)``.
    planners : sequence of str, optional
        At least two planner configurations, in the order of the pairs; by default all of
        ``df``'s, sorted.
    alpha : float
        Significance level for the Holm-adjusted p-values.
    threshold : float
        Relative change of the median ratio below which a difference does not count.
    lower_is_better : bool
        False for metrics such as ``min_clearance_cells``.
    confidence : float
        Confidence level of the ratio's interval.
    against : str, optional
        Test only the pairs of this planner with each other one (many-to-one comparisons,
        Holm-adjusted over those ``k - 1`` pairs, ``planner_a`` = ``against``) instead of all
        ``k (k - 1) / 2`` pairs.

    Returns
    -------
    Comparison

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> rng = np.random.default_rng(1)
    >>> a = rng.uniform(100, 200, 30)
    >>> runs = pd.DataFrame({
    ...     "map": "m", "query_id": np.tile([f"q{i}" for i in range(30)], 2),
    ...     "planner_config": np.repeat(["astar", "jps"], 30), "run": 0, "solved": True,
    ...     "expanded_nodes": np.r_[a, a * rng.uniform(0.75, 0.85, 30)],
    ... })
    >>> result = compare(runs, "expanded_nodes")
    >>> result.n_queries, result.pairs.loc[0, "verdict"]
    (30, 'better')
    >>> result.friedman_skipped
    'fewer than 3 planners'
    """
    names, values, n_excluded = _per_planner(df, metric, planners, map)
    every = values.dropna()
    k, n = len(names), len(every)
    statistic, p, skipped = _friedman(every.to_numpy(), k, n)
    if against is not None and against not in names:
        raise ValueError(f"{against!r} is not among the compared planners {list(names)}")
    combinations = (
        [(against, other) for other in names if other != against]
        if against is not None
        else list(itertools.combinations(names, 2))
    )
    pairs = pd.DataFrame([_pair(a, b, values, confidence) for a, b in combinations])
    pairs["p_holm"] = holm(pairs["p_raw"])
    can_decide = decidable_family(pairs["p_raw"], pairs["p_min"], alpha)
    pairs["verdict"] = [
        verdict(
            p_adj,
            r,
            alpha=alpha,
            threshold=threshold,
            lower_is_better=lower_is_better,
            decidable=bool(decides),
        )
        for p_adj, r, decides in zip(pairs["p_holm"], pairs["ratio"], can_decide, strict=True)
    ]
    pairs = pairs.loc[:, list(PAIR_COLUMNS)]
    return Comparison(
        metric=metric,
        map=map,
        planners=names,
        n_queries=n,
        n_excluded=n_excluded,
        friedman_statistic=statistic,
        friedman_p=p,
        friedman_skipped=skipped,
        pairs=pairs,
        alpha=alpha,
        threshold=threshold,
        lower_is_better=lower_is_better,
        confidence=confidence,
    )


def compare_success(
    df: pd.DataFrame,
    planner_a: str,
    planner_b: str,
    *,
    map: str | None = None,
    alpha: float = 0.01,
) -> dict[str, object]:
    """Compare two planners' success, query by query: the share of each query's runs that
    each solved, and an exact sign test on the queries where the shares differ (McNemar's
    exact test when every query has one run or deterministic repeats).

    A pair's metric comparison (`compare`) uses only the queries both solved; this is where
    the failures are scored.

    Returns
    -------
    dict
        ``planner_a``, ``planner_b``, ``n`` (queries both ran), ``rate_a``, ``rate_b`` (mean
        per-query shares), ``b_more`` and ``a_more`` (queries where that planner solved the
        larger share), ``p`` (two-sided), ``p_min`` (the smallest ``p`` the sign test of
        this many differing queries could give: all of them one way) and ``verdict`` of
        ``planner_b`` ("better" when it solves more, "inconclusive" when the differing queries
        are too few for ``alpha``).

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({"map": "m", "query_id": [f"q{i}" for i in range(12)] * 2,
    ...                      "planner_config": ["a"] * 12 + ["b"] * 12,
    ...                      "solved": [True] * 12 + [False] * 12})
    >>> result = compare_success(runs, "a", "b")
    >>> result["a_more"], result["b_more"], result["verdict"]
    (12, 0, 'worse')
    """
    _require_columns(df, ["map", "query_id", "planner_config", "solved"])
    if map is not None:
        df = df[df["map"] == map]
    solved = df.assign(solved=df["solved"].to_numpy(dtype=bool, na_value=False))
    share = solved.groupby(["map", "query_id", "planner_config"], observed=True)["solved"].mean()
    wide = share.unstack("planner_config")
    missing = [p for p in (planner_a, planner_b) if p not in wide.columns]
    if missing:
        raise ValueError(f"no runs of planner(s) {missing}; the table has {list(wide.columns)}")
    both = wide[[planner_a, planner_b]].dropna()
    a, b = both[planner_a].to_numpy(), both[planner_b].to_numpy()
    b_more, a_more = int(np.sum(b > a)), int(np.sum(a > b))
    differing = a_more + b_more
    p = 1.0 if differing == 0 else float(stats.binomtest(b_more, differing).pvalue)
    return {
        "planner_a": planner_a,
        "planner_b": planner_b,
        "n": len(both),
        "rate_a": float(a.mean()) if a.size else np.nan,
        "rate_b": float(b.mean()) if b.size else np.nan,
        "b_more": b_more,
        "a_more": a_more,
        "p": p,
        "p_min": sign_test_min_p(differing),
        "verdict": success_verdict(p, a_more, b_more, alpha=alpha),
    }


def success_verdict(
    p: float, a_more: int, b_more: int, *, alpha: float = 0.01, decidable: bool | None = None
) -> Verdict:
    """The verdict of a success comparison (`compare_success`) whose p-value, Holm-adjusted
    over its family where it has one, is ``p``: "inconclusive" where the test could not reach
    ``alpha`` at all.

    Parameters
    ----------
    p : float
        The (adjusted) p-value.
    a_more, b_more : int
        The queries on which each planner solved the larger share of runs.
    alpha : float
        The significance level.
    decidable : bool, optional
        Whether the test could reach ``alpha``: for a member of a Holm family,
        `decidable_family` of the family's ``p`` and ``p_min``; by default the test is on its
        own, and decidable if its smallest p (every differing query one way) is below
        ``alpha``.

    Returns
    -------
    {"better", "worse", "no difference", "inconclusive"}

    Examples
    --------
    >>> success_verdict(0.001, 0, 12), success_verdict(0.5, 8, 8), success_verdict(1.0, 2, 0)
    ('better', 'no difference', 'inconclusive')
    """
    if decidable is None:
        decidable = sign_test_min_p(a_more + b_more) < alpha
    if not decidable:
        return "inconclusive"
    if p < alpha:
        return "better" if b_more > a_more else "worse"
    return "no difference"


def reduction(
    df: pd.DataFrame,
    metric: str,
    baseline: str,
    candidate: str,
    *,
    map: str | None = None,
    confidence: float = 0.95,
) -> Reduction:
    """The percent reduction from ``baseline`` to ``candidate`` over the queries both solved.

    For a claim such as "the hybrid expands X % fewer nodes than A* (95 % CI …, n = …)":
    ``100 · (1 - r)`` with ``r`` the ratio candidate / baseline of `compare` (the
    Hodges–Lehmann estimate of the per-query log-ratios) and its interval (a baseline of 0
    against a positive candidate is a reduction of ``-inf``).

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows (see the module docstring). The metric must not be negative.
    metric : str
        The metric column.
    baseline, candidate : str
        Planner configurations.
    map : str, optional
        Restrict to one map; by default every map, paired by ``(map, query_id)``.
    confidence : float
        Confidence level of the interval.

    Returns
    -------
    Reduction

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({
    ...     "map": "m", "query_id": ["q0", "q1", "q2"] * 2,
    ...     "planner_config": ["astar"] * 3 + ["hybrid"] * 3, "run": 0, "solved": True,
    ...     "expanded_nodes": [100.0, 200.0, 400.0, 60.0, 150.0, 200.0],
    ... })
    >>> r = reduction(runs, "expanded_nodes", "astar", "hybrid")
    >>> r.n, round(r.percent, 1)  # ratios 0.6, 0.75, 0.5: their Hodges–Lehmann centre 0.606
    (3, 39.4)
    >>> r.kind, r.range_low, r.range_high  # three queries: no 95 % interval, their range
    ('too few', 25.0, 50.0)
    """
    _, values, _ = _per_planner(df, metric, (baseline, candidate), map)
    paired = values.dropna()
    d = log_ratios(paired[baseline].to_numpy(), paired[candidate].to_numpy())
    ratio = exp_centre(d, confidence)
    each = 100.0 * (1.0 - np.exp(d))
    return Reduction(
        metric=metric,
        map=map,
        baseline=baseline,
        candidate=candidate,
        n=len(paired),
        percent=100.0 * (1.0 - ratio.estimate),
        low=100.0 * (1.0 - ratio.high),
        high=100.0 * (1.0 - ratio.low),
        confidence=confidence,
        level=ratio.level,
        kind=ratio.kind,
        range_low=float(each.min()) if each.size else np.nan,
        range_high=float(each.max()) if each.size else np.nan,
    )


def _require_columns(df: pd.DataFrame, columns: Sequence[str]) -> None:
    missing = [c for c in dict.fromkeys(columns) if c not in df.columns]
    if missing:
        raise ValueError(f"result table lacks the column(s) {missing}; it has {list(df.columns)}")


def _per_planner(
    df: pd.DataFrame, metric: str, planners: Sequence[str] | None, map: str | None
) -> tuple[tuple[str, ...], pd.DataFrame, int]:
    """Per-query values of the planners, one column each (NaN where a planner has none), and
    how many queries some planner lacks."""
    _require_columns(df, [*KEYS, "solved", metric])
    if map is not None:
        if not (df["map"] == map).any():
            raise ValueError(f"no runs on map {map!r}")
        df = df[df["map"] == map]
    present = sorted(df["planner_config"].unique())
    names = tuple(present if planners is None else dict.fromkeys(planners))
    unknown = [p for p in names if p not in present]
    if unknown:
        raise ValueError(f"no runs of planner(s) {unknown}; the table has {present}")
    if len(names) < 2:
        raise ValueError(f"a comparison needs at least two planners, not {list(names)}")
    df = df[df["planner_config"].isin(names)]
    values = per_query(df, metric)
    if (values[metric] < 0).any():
        raise ValueError(f"{metric} has negative values; ratios need non-negative ones")
    wide = values.pivot(index=["map", "query_id"], columns="planner_config", values=metric)
    queries = pd.MultiIndex.from_frame(df.loc[:, ["map", "query_id"]].drop_duplicates())
    wide = wide.reindex(index=queries, columns=list(names))
    return names, wide, len(wide) - len(wide.dropna())


def _friedman(blocks: np.ndarray, k: int, n: int) -> tuple[float, float, str | None]:
    if k < 3:
        return np.nan, np.nan, "fewer than 3 planners"
    if n < FRIEDMAN_MIN_QUERIES:
        return np.nan, np.nan, f"{n} paired queries, fewer than {FRIEDMAN_MIN_QUERIES}"
    # scipy warns and returns NaN when every query ties; no rank differences: statistic 0, p = 1.
    if np.all(blocks == blocks[:, :1]):
        return 0.0, 1.0, None
    result = stats.friedmanchisquare(*blocks.T)
    return float(result.statistic), float(result.pvalue), None


def _pair(a: str, b: str, values: pd.DataFrame, confidence: float) -> dict[str, object]:
    """The columns of one pair that need no other pair (all but ``p_holm`` and ``verdict``),
    on the queries both planners solved."""
    both = values[[a, b]].dropna()
    x, y = both[a].to_numpy(), both[b].to_numpy()
    d = log_ratios(x, y)
    ratio = exp_centre(d, confidence)
    empty = x.size == 0
    return {
        "planner_a": a,
        "planner_b": b,
        "n": x.size,
        "n_nonzero": int(np.count_nonzero(d)),
        "median_a": np.nan if empty else float(np.median(x)),
        "median_b": np.nan if empty else float(np.median(y)),
        "ratio": ratio.estimate,
        "ratio_low": ratio.low,
        "ratio_high": ratio.high,
        "ratio_level": ratio.level,
        "ratio_kind": ratio.kind,
        "p_raw": np.nan if empty else signed_rank_p(d),
        "p_min": np.nan if empty else min_attainable_p(d),
        "effect_size": np.nan if empty else float(np.mean(np.sign(y - x))),
    }


def verdict(
    p_holm: float,
    ratio: float,
    *,
    alpha: float = 0.01,
    threshold: float = 0.05,
    lower_is_better: bool = True,
    decidable: bool = True,
) -> Verdict:
    """asv's rule: "better" or "worse" only if ``p_holm < alpha`` and the ratio ``b / a`` is
    beyond ``1 + threshold`` (or below ``1 / (1 + threshold)``); "inconclusive" where the test
    could not have reached ``alpha`` (`decidable`); "no difference" otherwise.

    >>> verdict(0.001, 0.8), verdict(0.001, 0.99), verdict(0.2, 0.5)
    ('better', 'no difference', 'no difference')
    >>> verdict(0.25, 0.5, decidable=False)
    'inconclusive'
    """
    # A test that could not reach alpha with exact p-values is not trusted to by an
    # approximation either. Written so that NaN p-values and ratios give "no difference".
    if not decidable:
        return "inconclusive"
    beyond = ratio > 1.0 + threshold or ratio * (1.0 + threshold) < 1.0
    if not (p_holm < alpha and beyond):
        return "no difference"
    return "better" if (ratio < 1.0) == lower_is_better else "worse"


@dataclass(frozen=True)
class Rule:
    """When a difference counts (asv's rule): significant at ``alpha`` after Holm's correction
    *and* a median ratio beyond ``1 + threshold`` (or below its inverse)."""

    alpha: float = 0.01
    threshold: float = 0.05
