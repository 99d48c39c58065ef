"""Statistics of the study's reports: summaries with spread, success rates, paired comparisons.

The input is the runner's long table, one row per run, with at least the columns ``map``,
``query_id``, ``planner_config``, ``run`` and ``solved`` plus numeric metric columns (see
`DEFAULT_METRICS`); the metric values of unsolved runs are NaN.

The unit of every statistic is the **query**, not the run: `per_query` first collapses the
repeats of a query to the median of its solved runs. A deterministic planner is repeated only to
sample its time, so its repeats are one observation measured several times; counting them as
independent samples would multiply ``n`` and shrink every p-value and interval for nothing.

Comparisons follow asv: two planners differ only if the test says so (Holm-adjusted Wilcoxon
p below ``alpha``) *and* the median per-query ratio is beyond a noise threshold. Conventions:

* Bootstrap intervals are **percentile** intervals (`scipy.stats.bootstrap`,
  ``method="percentile"``) of the median, resampling queries, seeded. BCa is not used: its
  jackknife acceleration is unreliable for a non-smooth statistic such as the median and comes
  out undefined (NaN, with a warning) when many values tie, as path lengths of optimal planners
  do. A single query has no interval (NaN); equal values give a point interval.
* The **ratio** of a pair is ``b / a`` per query, with ``0 / 0 = 1`` and ``x / 0 = inf`` for
  ``x > 0`` (metrics such as turning or unsafe samples are often zero). Its interval is
  bootstrapped on the share ``b / (a + b)``, a monotone map of the ratio that stays finite, and
  mapped back, so infinite ratios cannot break the quantiles.
* The **effect size** is the paired Cliff's δ,
  ``(#{q : b_q > a_q} - #{q : b_q < a_q}) / n`` over the ``n`` paired queries (ties count as
  neither): the probability that ``b`` is larger on a random query minus the probability that
  it is smaller, in ``[-1, 1]``; like the ratio, positive means ``b`` is larger.
* **Holm**'s step-down adjustment is `holm` (six lines) rather than statsmodels'
  ``multipletests``, which would add a dependency and runs a full ``gc.collect()`` per call.
* **Wilcoxon** uses scipy's defaults (``zero_method="wilcox"``: zero differences are dropped);
  a pair whose differences are all zero has ``p = 1``, as has a Friedman test on which every
  query ties across all planners.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
import pandas as pd
from scipy import stats

from study.columns import DEFAULT_METRICS

"""The metric columns that `summarize` reports when not told otherwise."""

KEYS: tuple[str, ...] = ("map", "query_id", "planner_config")
"""The columns that name one query of one planner configuration: the unit of the statistics."""

N_RESAMPLES = 9999
"""Bootstrap resamples (scipy's default)."""

# scipy's documentation: the χ² approximation of Friedman's p-value is reliable from about ten
# blocks on; below that the test is skipped rather than reported with a misleading p.
FRIEDMAN_MIN_QUERIES = 10

Verdict = Literal["better", "worse", "no difference"]

PAIR_COLUMNS = (
    "planner_a",
    "planner_b",
    "n",
    "median_a",
    "median_b",
    "ratio",
    "ratio_low",
    "ratio_high",
    "p_raw",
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
        Queries solved by every compared planner: the paired sample of every test.
    n_excluded : int
        Queries run by some compared planner but not solved (with a value) by all of them.
    friedman_statistic, friedman_p : float
        Friedman's χ² statistic and p-value across all planners; NaN when skipped.
    friedman_skipped : str or None
        Why the Friedman test was not run, or None if it was.
    pairs : pandas.DataFrame
        One row per pair ``(planner_a, planner_b)`` with columns `PAIR_COLUMNS`. ``ratio`` is
        the median over queries of ``b / a`` with its bootstrap interval
        ``[ratio_low, ratio_high]``; ``p_holm`` is the Wilcoxon p-value Holm-adjusted over all
        pairs; ``verdict`` says how ``planner_b`` does against ``planner_a``.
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

    ``percent`` is the median over paired queries of ``100 · (1 - candidate / baseline)``:
    positive when the candidate's value is lower. ``[low, high]`` is its bootstrap interval at
    ``confidence``; ``n`` is the number of queries both planners solved.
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
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> pd.DataFrame:
    """Median, quartiles and a bootstrap interval of the median, per group and metric.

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
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap; each interval starts from it afresh, so it does not depend on
        which other groups are summarized.

    Returns
    -------
    pandas.DataFrame
        Columns ``*by, metric, n, median, q1, q3, ci_low, ci_high``: ``n`` queries, the median,
        the first and third quartiles (linear interpolation) and the percentile-bootstrap
        interval of the median (NaN for fewer than two queries).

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
            low, high = _median_ci(x, confidence, n_resamples, seed)
            q1, median, q3 = np.percentile(x, [25, 50, 75]) if x.size else (np.nan,) * 3
            rows.append(
                (*key, metric, x.size, median, q1, q3, low, high),
            )
    columns = [*by, "metric", "n", "median", "q1", "q3", "ci_low", "ci_high"]
    return pd.DataFrame(rows, columns=columns)


def success_rate(
    df: pd.DataFrame, by: Sequence[str] = ("map", "planner_config"), *, confidence: float = 0.95
) -> pd.DataFrame:
    """Solved runs over all runs per group, with a Wilson score interval.

    Trials are runs. The repeats of a deterministic planner all end alike, so for such a
    planner the interval is as narrow as if every repeat were a new query; read it together
    with the number of queries.

    Parameters
    ----------
    df : pandas.DataFrame
        Run rows with a ``solved`` column and the ``by`` columns.
    by : sequence of str
        Grouping columns (any columns of ``df``).
    confidence : float
        Confidence level of the interval.

    Returns
    -------
    pandas.DataFrame
        Columns ``*by, successes, trials, rate, ci_low, ci_high``, sorted by ``by``.

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({"map": "m", "planner_config": "rrtstar", "solved": [True] * 7 +
    ...                      [False] * 3})
    >>> success_rate(runs).round(4)
      map planner_config  successes  trials  rate  ci_low  ci_high
    0   m        rrtstar          7      10   0.7  0.3968   0.8922
    """
    by = list(by)
    _require_columns(df, [*by, "solved"])
    solved = pd.Series(df["solved"].to_numpy(dtype=bool, na_value=False), index=df.index)
    counts = solved.groupby([df[c] for c in by], sort=True, observed=True).agg(["sum", "size"])
    out = counts.reset_index().rename(columns={"sum": "successes", "size": "trials"})
    out["rate"] = out["successes"] / out["trials"]
    bounds = [
        stats.binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
        for k, n in zip(out["successes"], out["trials"], strict=True)
    ]
    out["ci_low"] = [b.low for b in bounds]
    out["ci_high"] = [b.high for b in bounds]
    return out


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
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
    against: str | None = None,
) -> Comparison:
    """Compare planner configurations on one metric over the queries all of them solved.

    A Friedman test across all planners (with at least three planners and
    `FRIEDMAN_MIN_QUERIES` paired queries), and for every pair a Wilcoxon signed-rank test,
    Holm-adjusted over all pairs, with the median ratio and the paired Cliff's δ (definitions
    in the module docstring). Holm controls the family-wise error by itself, so the pairs are
    tested whatever Friedman's p; it is reported beside them.

    ``planner_b`` is "better" than ``planner_a`` if ``p_holm < alpha`` and the median ratio
    ``b / a`` is below ``1 / (1 + threshold)`` (above ``1 + threshold`` if higher is better),
    "worse" for the mirror case, and "no difference" otherwise. The threshold is symmetric on a
    log scale, as asv's factor, so swapping the planners mirrors the verdict.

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
        Confidence level of the ratio's bootstrap interval.
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap (each pair starts from it afresh).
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
    names, paired, n_excluded = _paired(df, metric, planners, map)
    k, n = len(names), len(paired)
    statistic, p, skipped = _friedman(paired.to_numpy(), k, n)
    if against is not None and against not in names:
        raise ValueError(f"{against!r} is not among the compared planners {list(names)}")
    combinations = (
        [(against, other) for other in names if other != against]
        if against is not None
        else itertools.combinations(names, 2)
    )
    pairs = pd.DataFrame(
        [_pair(a, b, paired, confidence, n_resamples, seed) for a, b in combinations]
    )
    pairs["p_holm"] = holm(pairs["p_raw"])
    pairs["verdict"] = [
        verdict(p_adj, r, alpha=alpha, threshold=threshold, lower_is_better=lower_is_better)
        for p_adj, r in zip(pairs["p_holm"], pairs["ratio"], strict=True)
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


def reduction(
    df: pd.DataFrame,
    metric: str,
    baseline: str,
    candidate: str,
    *,
    map: str | None = None,
    confidence: float = 0.95,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> Reduction:
    """The median percent reduction per query from ``baseline`` to ``candidate``.

    For a claim such as "the hybrid expands X % fewer nodes than A* (95 % CI …, n = …)":
    over the queries both planners solved, ``100 · (1 - candidate / baseline)`` per query,
    its median and a percentile-bootstrap interval (the ratio conventions of the module
    docstring; a baseline of 0 against a positive candidate is a reduction of ``-inf``).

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
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap.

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
    >>> r.n, round(r.percent, 1)
    (3, 40.0)
    """
    _, paired, _ = _paired(df, metric, (baseline, candidate), map)
    ratio, low, high = _ratio_ci(
        paired[baseline].to_numpy(), paired[candidate].to_numpy(), confidence, n_resamples, seed
    )
    return Reduction(
        metric=metric,
        map=map,
        baseline=baseline,
        candidate=candidate,
        n=len(paired),
        percent=100.0 * (1.0 - ratio),
        low=100.0 * (1.0 - high),
        high=100.0 * (1.0 - low),
        confidence=confidence,
    )


def holm(p_values: npt.ArrayLike) -> np.ndarray:
    """Holm's step-down adjustment of p-values for the family-wise error rate.

    The ``i``-th smallest of ``m`` p-values is multiplied by ``m - i + 1``; the products are made
    non-decreasing in that order and capped at 1 (Holm 1979). NaN stays NaN and does not count
    in ``m``.

    Parameters
    ----------
    p_values : array_like
        One-dimensional p-values.

    Returns
    -------
    numpy.ndarray
        The adjusted p-values, in the input's order.

    Examples
    --------
    >>> holm([0.01, 0.04, 0.03, 0.005])
    array([0.03, 0.06, 0.06, 0.02])
    """
    p = np.asarray(p_values, dtype=float)
    out = np.full(p.shape, np.nan)
    index = np.flatnonzero(~np.isnan(p))
    order = index[np.argsort(p[index], kind="stable")]
    m = order.size
    out[order] = np.minimum(np.maximum.accumulate(p[order] * (m - np.arange(m))), 1.0)
    return out


def _require_columns(df: pd.DataFrame, columns: Sequence[str]) -> None:
    missing = [c for c in dict.fromkeys(columns) if c not in df.columns]
    if missing:
        raise ValueError(f"result table lacks the column(s) {missing}; it has {list(df.columns)}")


def _paired(
    df: pd.DataFrame, metric: str, planners: Sequence[str] | None, map: str | None
) -> tuple[tuple[str, ...], pd.DataFrame, int]:
    """Per-query values of the planners, one column each, on the queries all of them solved."""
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
    paired = wide.reindex(columns=list(names)).dropna()
    n_queries = len(df.loc[:, ["map", "query_id"]].drop_duplicates())
    return names, paired, n_queries - len(paired)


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


def _pair(
    a: str, b: str, paired: pd.DataFrame, confidence: float, n_resamples: int, seed: int
) -> dict[str, object]:
    """The columns of one pair that need no other pair (all but ``p_holm`` and ``verdict``)."""
    x, y = paired[a].to_numpy(), paired[b].to_numpy()
    ratio, low, high = _ratio_ci(x, y, confidence, n_resamples, seed)
    empty = x.size == 0
    return {
        "planner_a": a,
        "planner_b": b,
        "n": x.size,
        "median_a": np.nan if empty else float(np.median(x)),
        "median_b": np.nan if empty else float(np.median(y)),
        "ratio": ratio,
        "ratio_low": low,
        "ratio_high": high,
        "p_raw": _wilcoxon_p(x, y),
        "effect_size": np.nan if empty else float(np.mean(np.sign(y - x))),
    }


def _wilcoxon_p(a: np.ndarray, b: np.ndarray) -> float:
    if a.size == 0:
        return np.nan
    # scipy warns and returns NaN when every difference is zero: no evidence, p = 1.
    if np.all(a == b):
        return 1.0
    return float(stats.wilcoxon(a, b).pvalue)


def _median_ci(
    x: np.ndarray, confidence: float, n_resamples: int, seed: int
) -> tuple[float, float]:
    if x.size < 2:
        return np.nan, np.nan
    result = stats.bootstrap(
        (x,),
        np.median,
        vectorized=True,
        confidence_level=confidence,
        n_resamples=n_resamples,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def _ratio_ci(
    a: np.ndarray, b: np.ndarray, confidence: float, n_resamples: int, seed: int
) -> tuple[float, float, float]:
    """Median of ``b / a`` over queries and its interval (conventions in the module docstring)."""
    if a.size == 0:
        return np.nan, np.nan, np.nan
    total = a + b
    both_zero = total == 0
    ratios = np.divide(b, a, out=np.full(a.shape, np.inf), where=a > 0)
    ratios[both_zero] = 1.0
    shares = np.divide(b, total, out=np.full(a.shape, 0.5), where=~both_zero)
    bounds = np.array(_median_ci(shares, confidence, n_resamples, seed))
    with np.errstate(divide="ignore"):  # a share of 1 is an infinite ratio
        low, high = bounds / (1.0 - bounds)
    return float(np.median(ratios)), float(low), float(high)


def verdict(
    p_holm: float,
    ratio: float,
    *,
    alpha: float = 0.01,
    threshold: float = 0.05,
    lower_is_better: bool = True,
) -> Verdict:
    """asv's rule: "better" or "worse" only if ``p_holm < alpha`` and the ratio ``b / a`` is
    beyond ``1 + threshold`` (or below ``1 / (1 + threshold)``); "no difference" otherwise.

    >>> verdict(0.001, 0.8), verdict(0.001, 0.99), verdict(0.2, 0.5)
    ('better', 'no difference', 'no difference')
    """
    # Written so that NaN p-values and ratios fall through to "no difference".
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
