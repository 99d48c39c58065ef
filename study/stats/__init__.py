"""Statistics of the study's reports: summaries with spread, success rates, paired comparisons.

The tables are :mod:`study.stats.comparisons`; the estimators and tests they are made of,
:mod:`study.stats.estimators`. Every public name of both is importable from here.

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

from study.columns import DEFAULT_METRICS
from study.stats.comparisons import (
    FRIEDMAN_MIN_QUERIES,
    KEYS,
    PAIR_COLUMNS,
    Comparison,
    Reduction,
    Rule,
    Verdict,
    compare,
    compare_success,
    per_query,
    reduction,
    success_rate,
    success_verdict,
    summarize,
    verdict,
)
from study.stats.estimators import (
    EXACT_MAX_DIFFERENCES,
    MIN_QUERIES_FOR_INTERVAL,
    IntervalKind,
    ShiftEstimate,
    decidable_family,
    hodges_lehmann,
    holm,
    log_ratios,
    median_interval,
    min_attainable_p,
    ratio_estimate,
)

__all__ = [
    "DEFAULT_METRICS",
    "EXACT_MAX_DIFFERENCES",
    "FRIEDMAN_MIN_QUERIES",
    "KEYS",
    "MIN_QUERIES_FOR_INTERVAL",
    "PAIR_COLUMNS",
    "Comparison",
    "IntervalKind",
    "Reduction",
    "Rule",
    "ShiftEstimate",
    "Verdict",
    "compare",
    "compare_success",
    "decidable_family",
    "hodges_lehmann",
    "holm",
    "log_ratios",
    "median_interval",
    "min_attainable_p",
    "per_query",
    "ratio_estimate",
    "reduction",
    "success_rate",
    "success_verdict",
    "summarize",
    "verdict",
]
