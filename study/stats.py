"""Statistics of the study's reports: summaries with spread, success rates, paired comparisons.

The input is the runner's long table, one row per run, with at least the columns ``map``,
``query_id``, ``planner_config``, ``run`` and ``solved`` plus numeric metric columns (see
`DEFAULT_METRICS`); the metric values of unsolved runs are NaN.

The unit of every statistic is the **query**, not the run: `per_query` first collapses the
repeats of a query to the median of its solved runs. A deterministic planner is repeated only to
sample its time, so its repeats are one observation measured several times; counting them as
independent samples would multiply ``n`` and shrink every p-value and interval for nothing.

Comparisons follow asv: two planners differ only if the test says so (Holm-adjusted Wilcoxon
p below ``alpha``) *and* the ratio is beyond a noise threshold, and both come from one test, so
they cannot point two ways. Conventions:

* The interval of a **median** is the distribution-free order-statistic interval
  (`scipy.stats.quantile_test`): its coverage is at least the nominal one for any
  distribution, where a percentile bootstrap of a median of 3 covers about 75 %. Below
  `MIN_QUERIES_FOR_INTERVAL` queries no such interval exists; the summary then gives the range
  and says so (``ci_kind``).
* The **ratio** of a pair is ``b / a`` per query, with ``0 / 0 = 1`` and ``x / 0 = inf`` for
  ``x > 0`` (metrics such as turning or unsafe samples are often zero). A pair is tested by the
  Wilcoxon signed-rank test on the log-ratios, and its ratio is ``exp`` of their
  Hodges–Lehmann estimate: the estimate of that very test, so a significant test and the
  ratio always agree in direction (a median of per-query ratios next to a test of raw
  differences can disagree). Its interval is the inversion of the same test, ties, zeros and
  approximation included (`hodges_lehmann`), so it excludes ratio 1 exactly when
  ``p < 1 - confidence``; it comes with the level it attains and its kind, "too few" where
  no ratio can be rejected at all (then there is no interval, only the whole line).
* Each **pair** is compared on the queries both of its planners solved, whatever other
  planners failed; failures are compared on their own (`compare_success`). A pair that no
  signs of its differences could make significant — its smallest attainable p
  (`min_attainable_p`: same magnitudes, same ties, same test) Holm-adjusted beside the other
  pairs' actual p-values, step-down included — is "inconclusive" (`decidable_family`), never
  "no difference".
* The **effect size** is the paired Cliff's δ,
  ``(#{q : b_q > a_q} - #{q : b_q < a_q}) / n`` over the ``n`` paired queries (ties count as
  neither): the probability that ``b`` is larger on a random query minus the probability that
  it is smaller, in ``[-1, 1]``; like the ratio, positive means ``b`` is larger.
* **Holm**'s step-down adjustment is `holm` (six lines) rather than statsmodels'
  ``multipletests``, which would add a dependency and runs a full ``gc.collect()`` per call.
* **Wilcoxon** drops zero differences (scipy's ``zero_method="wilcox"``) and is exact up to 50
  differences without ties, the normal approximation with tie correction otherwise;
  a pair whose differences are all zero has ``p = 1``, as has a Friedman test on which every
  query ties across all planners. The Friedman test, across all compared planners, uses the
  queries every one of them solved.
* **Success** is counted per query and run. Runs of one query are clustered — a
  deterministic planner's repeats all end alike — so its Wilson interval uses the effective
  number of trials ``runs / (1 + (m - 1) ρ)`` (Kish's design effect, ``ρ`` the intra-query
  correlation of success): ``ρ = 1`` for a deterministic planner, whose trials are its queries.
  One query is one trial, however many runs it has: nothing estimates ``ρ`` from one cluster.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
import numpy.typing as npt
import pandas as pd
from scipy import stats

from study.columns import DEFAULT_METRICS

"""The metric columns that `summarize` reports when not told otherwise."""

KEYS: tuple[str, ...] = ("map", "query_id", "planner_config")
"""The columns that name one query of one planner configuration: the unit of the statistics."""

# A distribution-free 95 % interval of a median needs this many values: with n values the
# widest one, [min, max], covers the median with probability 1 - 2 / 2**n.
MIN_QUERIES_FOR_INTERVAL = 6

# scipy's documentation: the χ² approximation of Friedman's p-value is reliable from about ten
# blocks on; below that the test is skipped rather than reported with a misleading p.
FRIEDMAN_MIN_QUERIES = 10

Verdict = Literal["better", "worse", "no difference", "inconclusive"]

IntervalKind = Literal["exact", "normal", "too few", "empty", "no data"]
"""What the interval of a ratio is (`ShiftEstimate`)."""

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
        n_eff = _effective_trials(per_query["sum"].to_numpy(), per_query["size"].to_numpy())
        low, high = _wilson(successes / trials, n_eff, confidence)
        kind = "one query" if len(per_query) == 1 else "wilson"
        key = key if isinstance(key, tuple) else (key,)
        rate = successes / trials
        rows.append((*key, successes, trials, len(per_query), n_eff, rate, low, high, kind))
    columns = [*by, "successes", "trials", "queries", "effective_trials", "rate"]
    return pd.DataFrame(rows, columns=[*columns, "ci_low", "ci_high", "ci_kind"])


def _effective_trials(successes: np.ndarray, runs: np.ndarray) -> float:
    """Kish's effective sample size of clustered binary trials (clusters: queries); one
    cluster is one trial (``ρ`` cannot be estimated from it)."""
    total, k = runs.sum(), runs.size
    if k == 1:
        return 1.0
    if total == k:
        return float(total)
    p = successes.sum() / total
    rates = successes / runs
    between = np.sum(runs * (rates - p) ** 2) / (k - 1)
    within = np.sum(runs * rates * (1 - rates)) / (total - k)
    m0 = (total - np.sum(runs**2) / total) / (k - 1)
    denominator = between + (m0 - 1) * within
    # no variation at all (every run solved, or none): the runs of a query are alike
    rho = 1.0 if denominator == 0 else float(np.clip((between - within) / denominator, 0, 1))
    return float(total / (1 + (m0 - 1) * rho))


def _wilson(rate: float, n: float, confidence: float) -> tuple[float, float]:
    """Wilson's score interval of a rate over ``n`` (possibly effective, non-whole) trials."""
    z = stats.norm.ppf(0.5 + confidence / 2)
    centre = (rate + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z * np.sqrt(rate * (1 - rate) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    return float(centre - half), float(centre + half)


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
        "p_min": _sign_test_min_p(differing),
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
        decidable = _sign_test_min_p(a_more + b_more) < alpha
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
    ratio = _exp_centre(d, confidence)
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
    ratio = _exp_centre(d, confidence)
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
        "p_raw": np.nan if empty else _signed_rank_p(d),
        "p_min": np.nan if empty else min_attainable_p(d),
        "effect_size": np.nan if empty else float(np.mean(np.sign(y - x))),
    }


class ShiftEstimate(NamedTuple):
    """A Hodges–Lehmann estimate with the interval that inverts the signed-rank test
    (`hodges_lehmann`), or the same in ratio space (`ratio_estimate`).

    Attributes
    ----------
    estimate : float
        The median of the Walsh averages.
    low, high : float
        The interval: every shift the test accepts lies in ``[low, high]``, and it contains
        0 (ratio 1) exactly when the test of ``d`` itself has ``p >= 1 - confidence``.
        ``(-inf, inf)`` (ratios ``(0, inf)``) when ``kind`` is "too few", NaN when "empty"
        or "no data".
    level : float
        The confidence the interval attains: for "exact", that of the discrete exact
        distribution (at least the nominal one); for "normal", the nominal one (the normal
        approximation's); 1 for "too few" (the whole line); NaN for "empty" and "no data".
    kind : {"exact", "normal", "too few", "empty", "no data"}
        "exact" or "normal": the test the interval inverts; "too few": no shift can be
        rejected at this confidence (too few differences, or too many ties), so there is no
        interval, only the whole line; "empty": the test rejects every shift (most
        differences are zero and the others go one way: the zero-dropping test and a shift
        model disagree); "no data": no differences.
    """

    estimate: float
    low: float
    high: float
    level: float
    kind: IntervalKind


def ratio_estimate(a: npt.ArrayLike, b: npt.ArrayLike, confidence: float = 0.95) -> ShiftEstimate:
    """The ratio ``b / a`` of paired values and its interval: ``exp`` of the Hodges–Lehmann
    estimate of the log-ratios (`log_ratios`, `hodges_lehmann`).

    Four equal ratios 0.5: the test rejects ratio 1 (``p = 0.046``, normal approximation
    for the tied log-ratios), and the only ratio it accepts is 0.5.

    >>> r = ratio_estimate([1.0, 2.0, 4.0, 8.0], [0.5, 1.0, 2.0, 4.0])
    >>> [round(v, 3) for v in r[:4]], r.kind
    ([0.5, 0.5, 0.5, 0.95], 'normal')
    """
    return _exp_centre(log_ratios(a, b), confidence)


def _exp_centre(d: np.ndarray, confidence: float) -> ShiftEstimate:
    """`hodges_lehmann` of log-ratios ``d`` in ratio space: ``exp`` of its three values."""
    shift = hodges_lehmann(d, confidence)
    low, high = np.exp(shift.low), np.exp(shift.high)
    # exp rounds log-ratios within 1e-16 of 0 to 1: an interval that excludes 0 must still
    # exclude ratio 1.
    if shift.low > 0.0:
        low = max(low, _ABOVE_ONE)
    if shift.high < 0.0:
        high = min(high, _BELOW_ONE)
    return shift._replace(estimate=float(np.exp(shift.estimate)), low=float(low), high=float(high))


def median_interval(x: npt.ArrayLike, confidence: float = 0.95) -> tuple[float, float, str]:
    """A distribution-free interval of the median of ``x``: ``(low, high, "ci")``, or the
    range ``(min, max, "range")`` when ``x`` has fewer than `MIN_QUERIES_FOR_INTERVAL` values
    (for a 95 % interval), and NaN without values.

    >>> median_interval([3.0, 1.0, 2.0])
    (1.0, 3.0, 'range')
    >>> median_interval(range(1, 21))
    (6.0, 15.0, 'ci')
    """
    x = np.sort(np.asarray(x, dtype=float))
    if x.size == 0:
        return np.nan, np.nan, "range"
    ci = stats.quantile_test(x, q=float(np.median(x)), p=0.5).confidence_interval(confidence)
    low, high = float(ci.low), float(ci.high)
    if not (np.isfinite(low) and np.isfinite(high)):
        return float(x[0]), float(x[-1]), "range"
    return low, high, "ci"


def min_attainable_p(d: npt.ArrayLike) -> float:
    """The smallest p-value the signed-rank test (`_signed_rank_p`) could give paired
    differences of the magnitudes of ``d``: its p with every non-zero difference of one sign.

    The same magnitudes keep the same ties, and so the same method (exact or the normal
    approximation): with ties, the minimum can exceed the exact test's ``2 / 2**n``.

    Parameters
    ----------
    d : array_like
        Paired differences (log-ratios); zeros are dropped, as by the test, and infinite
        values rank largest.

    Returns
    -------
    float
        1 when no difference is non-zero.

    Examples
    --------
    Seven distinct differences: the exact test's ``2 / 2**7``; ten at two magnitudes: the
    normal approximation's, above ``2 / 2**10``.

    >>> min_attainable_p([0.1, -0.2, 0.3, 0.4, 0.5, 0.6, 0.0, -0.7])
    0.015625
    >>> round(min_attainable_p([0.5] * 5 + [-1.0] * 5), 4)
    0.004
    """
    d = np.asarray(d, dtype=float)
    if d.ndim != 1 or np.isnan(d).any():
        raise ValueError(f"differences must be one-dimensional without NaN, not {d!r}")
    return _signed_rank_p(np.abs(d))


def _sign_test_min_p(n_differing: int) -> float:
    """The smallest two-sided p of an exact sign test of ``n_differing`` queries: all one way."""
    return 1.0 if n_differing == 0 else float(stats.binomtest(n_differing, n_differing).pvalue)


def decidable_family(p_raw: npt.ArrayLike, p_min: npt.ArrayLike, alpha: float = 0.01) -> np.ndarray:
    """Which tests of a Holm family (`holm`) could reach ``alpha`` at all.

    A test is decidable if its Holm-adjusted p-value, computed with its own p-value replaced
    by the smallest it could attain (``p_min``: `min_attainable_p`, or the sign test's for
    success) and the other tests' p-values as they are, is below ``alpha``. Holm's adjusted
    p-value of a test does not decrease with its own p-value, so no outcome of its data (same
    magnitudes, same ties) could make it significant when this one is not; Holm is
    step-down, so a test's factor depends on where it falls among the others, not on the
    family's size alone. A test that is not decidable is "inconclusive", never
    "no difference".

    Parameters
    ----------
    p_raw, p_min : array_like
        The unadjusted p-values of the family and the smallest each test could attain, in
        the same order; NaN (no data) is not decidable and does not count in the family.
    alpha : float
        The significance level of the adjusted p-values.

    Returns
    -------
    numpy.ndarray of bool

    Examples
    --------
    Nine differences all one way (``p_min = 2 / 2**9``) beside two very small p-values:
    Holm's factor for the third-smallest is 1, so it can be decided at 0.01 (three times
    ``p_min`` could not); beside two large p-values it cannot.

    >>> decidable_family([1e-9, 1e-9, 0.2], [1e-9, 1e-9, 2 / 2**9])
    array([ True,  True,  True])
    >>> decidable_family([0.5, 0.5, 0.2], [1e-9, 1e-9, 2 / 2**9])
    array([ True,  True, False])
    """
    p = np.asarray(p_raw, dtype=float)
    q = np.asarray(p_min, dtype=float)
    if p.ndim != 1 or p.shape != q.shape:
        raise ValueError(
            f"p_raw and p_min must be one-dimensional of one length, not {p.shape} and {q.shape}"
        )
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must be in (0, 1), not {alpha!r}")
    out = np.zeros(p.shape, dtype=bool)
    for i in range(p.size):
        if np.isnan(p[i]):
            continue
        best = p.copy()
        best[i] = q[i]
        out[i] = bool(holm(best)[i] < alpha)
    return out


def log_ratios(a: npt.ArrayLike, b: npt.ArrayLike) -> np.ndarray:
    """``log(b / a)`` per query, with ``0 / 0`` = 1 (log 0) and ``x / 0`` = inf for ``x > 0``.

    The logarithm of the quotient, not a difference of logarithms: equal ratios of whole
    numbers (counts, cells) are equal quotients, so they stay ties for the signed-rank test
    (``log(1) - log(2)`` and ``log(2) - log(4)`` differ in the last bit).

    >>> log_ratios([1.0, 0.0, 0.0, 2.0], [2.0, 0.0, 3.0, 0.0]).round(3)
    array([0.693, 0.   ,   inf,  -inf])
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.log(b / a)
    out[(a == 0) & (b == 0)] = 0.0
    return out


# The exact signed-rank distribution is used up to this many differences without ties (as
# scipy's): 2**50 sign assignments still count exactly in int64.
EXACT_MAX_DIFFERENCES = 50

# The end of an interval that is open at 0 (ratio 1): the smallest log-ratio whose ratio
# exceeds 1 in floating point, and the ratios next to 1.
_ABOVE_ZERO = float(np.log(np.nextafter(1.0, 2.0)))
_ABOVE_ONE, _BELOW_ONE = float(np.nextafter(1.0, 2.0)), float(np.nextafter(1.0, 0.0))


@functools.cache
def _signed_rank_cumulative(n: int) -> np.ndarray:
    """``c[t]`` = the number of the ``2**n`` sign assignments of ranks ``1..n`` whose positive
    ranks sum to at most ``t`` (the exact null distribution, by counting subsets)."""
    counts = np.zeros(n * (n + 1) // 2 + 1, dtype=np.int64)
    counts[0] = 1
    for rank in range(1, n + 1):
        counts[rank:] = counts[rank:] + counts[:-rank]
    cumulative = np.cumsum(counts)
    cumulative.setflags(write=False)
    return cumulative


def _is_exact(n: npt.ArrayLike, ties: npt.ArrayLike) -> np.ndarray:
    """Whether the test of ``n`` non-zero differences with tie term ``ties`` is exact."""
    return (np.asarray(n) <= EXACT_MAX_DIFFERENCES) & (np.asarray(ties) == 0)


def _rank_sum_p(r_plus: npt.ArrayLike, n: npt.ArrayLike, ties: npt.ArrayLike) -> np.ndarray:
    """Two-sided p-values of positive rank sums ``r_plus`` of ``n`` non-zero differences
    whose tie groups have ``ties = Σ (t³ - t)`` (broadcast together): the exact distribution
    where `_is_exact`, the normal approximation with tie correction otherwise (scipy's
    ``wilcoxon`` with ``method="exact"`` and ``"approx"``, written out to take many rank sums
    at once); 1 without differences."""
    r, n, ties = np.broadcast_arrays(
        np.asarray(r_plus, dtype=float), np.asarray(n, dtype=np.int64), np.asarray(ties, float)
    )
    p = np.ones(r.shape)
    exact = _is_exact(n, ties) & (n > 0)
    for size in np.unique(n[exact]):
        at = exact & (n == size)
        cumulative = _signed_rank_cumulative(int(size))
        at_most = cumulative[np.ceil(r[at]).astype(np.int64)]
        below = np.floor(r[at]).astype(np.int64) - 1
        at_least = cumulative[-1] - np.where(below >= 0, cumulative[np.maximum(below, 0)], 0)
        p[at] = np.minimum(1.0, 2.0 * np.minimum(at_most, at_least) / float(cumulative[-1]))
    normal = ~exact & (n > 0)
    m, t = n[normal].astype(float), ties[normal]
    se = np.sqrt((m * (m + 1) * (2 * m + 1) - t / 2.0) / 24.0)
    p[normal] = np.minimum(1.0, 2.0 * stats.norm.sf(np.abs(r[normal] - m * (m + 1) / 4) / se))
    return p


def _tie_term_of_counts(counts: np.ndarray) -> float:
    """``Σ (t³ - t)`` over groups of ``t`` tied values."""
    t = np.asarray(counts, dtype=float)
    return float(np.sum(t**3 - t))


def _signed_rank_statistic(d: np.ndarray) -> tuple[float, int, float]:
    """The positive rank sum, the number and the tie term of the non-zero differences of
    ``d`` (zeros dropped; infinite differences rank largest, tied with each other)."""
    nonzero = d[d != 0]
    magnitudes = np.abs(nonzero)
    ranks = stats.rankdata(magnitudes)
    ties = _tie_term_of_counts(np.unique(magnitudes, return_counts=True)[1])
    return float(ranks[nonzero > 0].sum()), int(nonzero.size), ties


def _signed_rank_p(d: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of differences ``d`` (zeros dropped, scipy's rule);
    infinite differences keep their rank as the largest. The exact distribution up to
    `EXACT_MAX_DIFFERENCES` differences without ties; otherwise the normal approximation
    with scipy's tie correction (where scipy's own choice, a 9999-resample permutation test,
    costs a second a pair, and deterministic planners' equal ratios make ties the rule).
    Written out rather than calling ``scipy.stats.wilcoxon`` (1–2 ms a call) because the
    ratio's interval inverts this very test over every shift (`hodges_lehmann`)."""
    r_plus, n, ties = _signed_rank_statistic(d)
    return float(_rank_sum_p(r_plus, n, ties))


@functools.cache
def _exact_level(n: int, alpha: float) -> float:
    """The null probability that the exact two-sided test of ``n`` differences accepts at
    ``alpha`` (``p >= alpha``): the confidence its inverted interval attains."""
    cumulative = _signed_rank_cumulative(n)
    counts = np.diff(cumulative, prepend=0)
    p = _rank_sum_p(np.arange(cumulative.size), n, 0.0)
    return float(counts[p >= alpha].sum() / cumulative[-1])


def hodges_lehmann(d: npt.ArrayLike, confidence: float = 0.95) -> ShiftEstimate:
    """The Hodges–Lehmann estimate of the centre of paired differences ``d`` (the median of
    their Walsh averages ``(d_i + d_j) / 2``, ``i <= j``; opposite infinities average to 0)
    and the interval that inverts the signed-rank test (`_signed_rank_p`): the hull of the
    shifts ``δ`` for which the test of ``d - δ`` has ``p >= 1 - confidence``.

    The test of ``d - δ`` changes only where ``δ`` crosses a Walsh average. Between two of
    them it sees no zero and no new tie, and its positive rank sum is the number of Walsh
    averages above ``δ``; on one, it drops the differences equal to ``δ`` and ties those
    symmetric about it. Both are counted from the Walsh averages for every gap and every
    Walsh average at once (in exact arithmetic: a tie is a Walsh average, not a
    floating-point coincidence), with the exact distribution or the normal approximation as
    the test itself would choose. At ``δ = 0`` (ratio 1) the test is the one reported for
    ``d``: where it accepts, 0 is in the interval; where it rejects, the interval keeps only
    the accepted shifts on the side the test points to, and an end that would be 0 is just
    above it (the set is open there). So the interval excludes 0 exactly when
    ``p < 1 - confidence``.

    Parameters
    ----------
    d : array_like
        Paired differences (log-ratios), possibly infinite, without NaN.
    confidence : float
        The nominal confidence, in (0, 1).

    Returns
    -------
    ShiftEstimate
        ``(estimate, low, high, level, kind)``: see `ShiftEstimate`. Where most
        differences are zero the estimate can lie outside the interval: the estimate keeps
        the zeros, the test drops them.

    Examples
    --------
    Ten distinct differences: the exact test, whose 95 % interval attains 95.1 %.

    >>> r = hodges_lehmann([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0])
    >>> r.estimate, r.low, r.high, round(r.level, 4), r.kind
    (5.5, 3.0, 8.0, 0.9512, 'exact')
    >>> hodges_lehmann([0.3, -0.1, 0.2]).kind
    'too few'
    """
    d = np.asarray(d, dtype=float)
    if d.ndim != 1 or np.isnan(d).any():
        raise ValueError(f"differences must be one-dimensional without NaN, not {d!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), not {confidence!r}")
    n = d.size
    if n == 0:
        return ShiftEstimate(np.nan, np.nan, np.nan, np.nan, "no data")
    alpha = 1.0 - confidence
    i, j = np.triu_indices(n)
    with np.errstate(invalid="ignore"):
        walsh = (d[i] + d[j]) / 2.0
    opposite = np.isnan(walsh)  # +inf with -inf
    estimate = float(np.median(np.where(opposite, 0.0, walsh)))
    # Each Walsh average above δ counts 1 in the positive rank sum of d - δ, one equal to δ
    # 1/2 (two differences tied in magnitude, of opposite signs), and so does, at every δ, a
    # pair of opposite infinities (every infinity ranks largest, tied with the others).
    walsh = np.sort(walsh[~opposite])
    infinities = int(np.sum(np.isinf(d)))
    opposite_half = np.sum(d == np.inf) * np.sum(d == -np.inf) / 2.0
    values, counts = np.unique(d[np.isfinite(d)], return_counts=True)
    ties_gap = _tie_term_of_counts(np.r_[counts, infinities])
    cuts = np.unique(walsh[np.isfinite(walsh)])
    # Gaps: below cuts[0], between consecutive cuts, above cuts[-1].
    lefts, rights = np.r_[-np.inf, cuts], np.r_[cuts, np.inf]
    r_gap = walsh.size - np.searchsorted(walsh, lefts, side="right") + opposite_half
    # On a cut w: the z differences equal to w are dropped, with the Walsh averages they
    # form (w with each other, above w with each of the p larger differences); values u < v
    # symmetric about w tie, adding 3 c_u c_v (c_u + c_v) to the tie term.
    z = np.zeros(cuts.size)
    index = np.minimum(np.searchsorted(values, cuts), max(values.size - 1, 0))
    hit = values[index] == cuts if values.size else np.zeros(cuts.size, dtype=bool)
    z[hit] = counts[index[hit]]
    larger = n - np.searchsorted(np.sort(d), cuts, side="right")
    above = walsh.size - np.searchsorted(walsh, cuts, side="right")
    equal = walsh.size - above - np.searchsorted(walsh, cuts, side="left")
    r_cut = above - z * larger + (equal - z * (z + 1) / 2.0) / 2.0 + opposite_half
    u, v = np.triu_indices(values.size, k=1)
    symmetric = np.searchsorted(cuts, (values[u] + values[v]) / 2.0)
    cu, cv = counts[u].astype(float), counts[v].astype(float)
    cross = np.bincount(symmetric, weights=3 * cu * cv * (cu + cv), minlength=cuts.size)
    ties_cut = ties_gap - (z**3 - z) + cross
    in_gap = _rank_sum_p(r_gap, n, ties_gap) >= alpha
    on_cut = _rank_sum_p(r_cut, n - z, ties_cut) >= alpha
    segments = [*zip(lefts[in_gap], rights[in_gap], strict=True)]
    segments += [(w, w) for w in cuts[on_cut]]
    r_zero, n_zero, ties_zero = _signed_rank_statistic(d)
    if _rank_sum_p(r_zero, n_zero, ties_zero) >= alpha:
        segments.append((0.0, 0.0))
    elif r_zero > n_zero * (n_zero + 1) / 4.0:
        segments = [(max(lo, min(_ABOVE_ZERO, hi)), hi) for lo, hi in segments if hi > 0.0]
    else:
        segments = [(lo, min(hi, max(-_ABOVE_ZERO, lo))) for lo, hi in segments if lo < 0.0]
    exact = _is_exact(n, ties_gap)
    if not segments and np.isinf(d).all() and (d == d[0]).all():
        # Every change infinite, one way (a baseline of 0 on every query): no finite shift
        # is accepted, and the only one the data leave is that infinity.
        level = _exact_level(n, alpha) if exact else confidence
        return ShiftEstimate(
            estimate, float(d[0]), float(d[0]), level, "exact" if exact else "normal"
        )
    if not segments:
        return ShiftEstimate(estimate, np.nan, np.nan, np.nan, "empty")
    low = float(min(lo for lo, _ in segments))
    high = float(max(hi for _, hi in segments))
    if np.isinf(low) and np.isinf(high) and _rank_sum_p(n * (n + 1) / 2.0, n, ties_gap) >= alpha:
        return ShiftEstimate(estimate, low, high, 1.0, "too few")
    if exact:
        return ShiftEstimate(estimate, low, high, _exact_level(n, alpha), "exact")
    return ShiftEstimate(estimate, low, high, confidence, "normal")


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
