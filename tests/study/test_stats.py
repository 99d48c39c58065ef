"""The study's statistics against hand computations, scipy called directly, and planted data."""

from __future__ import annotations

import contextlib
import math
import warnings

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from study.stats import (
    DEFAULT_METRICS,
    compare,
    compare_success,
    holm,
    median_interval,
    min_attainable_p,
    per_query,
    reduction,
    success_rate,
    summarize,
)

METRIC = "expanded_nodes"


def runs(values: dict[str, np.ndarray], *, map: str = "m", repeats: int = 1) -> pd.DataFrame:
    """One row per run: planner ``p``'s value on query ``i`` is ``values[p][i]``; NaN = unsolved."""
    frames = []
    for planner, column in values.items():
        column = np.asarray(column, dtype=float)
        for run in range(repeats):
            frames.append(
                pd.DataFrame(
                    {
                        "map": map,
                        "query_id": [f"q{i}" for i in range(column.size)],
                        "planner_config": planner,
                        "run": run,
                        "solved": ~np.isnan(column),
                        METRIC: column,
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def planted(ratios: dict[str, float], *, n: int = 30, noise: float = 0.05, seed: int = 0):
    """Planner ``p``'s value is a shared per-query base times ``ratios[p]`` times noise."""
    rng = np.random.default_rng(seed)
    base = rng.uniform(100, 1000, n)
    return {p: base * r * rng.normal(1, noise, n) for p, r in ratios.items()}


@contextlib.contextmanager
def no_warnings():
    """A context in which any warning is an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def test_per_query_takes_the_median_of_solved_runs():
    df = pd.DataFrame(
        {
            "map": "m",
            "query_id": ["q0"] * 4 + ["q1"] * 2,
            "planner_config": "astar",
            "run": [0, 1, 2, 3, 0, 1],
            # Metric values of unsolved runs are NaN by contract; the 99 checks `solved` is used.
            "solved": [True, True, True, False, False, False],
            METRIC: [4.0, 1.0, 2.0, 99.0, np.nan, np.nan],
        }
    )
    median = per_query(df, METRIC)
    assert median[["query_id", METRIC]].values.tolist() == [["q0", 2.0]]
    assert per_query(df, METRIC, how="min")[METRIC].tolist() == [1.0]
    with pytest.raises(ValueError, match="how"):
        per_query(df, METRIC, how="max")


def test_summarize_by_hand():
    # Five queries, each repeated three times with timing noise around the query's value.
    values = np.array([3.0, 1.0, 4.0, 1.0, 5.0])
    df = runs({"astar": values}, repeats=3)
    df[METRIC] += (df["run"] - 1) * 0.5
    row = summarize(df, [METRIC]).iloc[0]
    # Sorted: 1 1 3 4 5. Linear quartiles sit at positions (n - 1) · 0.25 = 1 and 3 exactly.
    assert (row["map"], row["planner_config"], row["metric"], row["n"]) == ("m", "astar", METRIC, 5)
    assert (row["median"], row["q1"], row["q3"]) == (3.0, 1.0, 4.0)
    # per_query sorts by query id, which here is the order of `values`.
    expected = stats.bootstrap(
        (values,), np.median, method="percentile", rng=np.random.default_rng(0)
    ).confidence_interval
    assert (row["ci_low"], row["ci_high"]) == (expected.low, expected.high)
    assert 1.0 <= row["ci_low"] <= 3.0 <= row["ci_high"] <= 5.0


def test_summarize_groups_and_degenerate_cases_without_warnings():
    df = pd.concat(
        [
            runs({"one-query": [7.0]}),
            runs({"all-equal": [2.0, 2.0, 2.0]}),
            runs({"never-solved": [np.nan, np.nan]}),
            runs({"astar": [1.0, 2.0]}, map="other"),
        ],
        ignore_index=True,
    )
    with no_warnings():
        table = summarize(df, [METRIC])
    table = table.set_index(["map", "planner_config"])
    assert table.loc[("m", "one-query"), ["n", "median", "q1", "q3"]].tolist() == [1, 7, 7, 7]
    # too few queries for a 95 % interval of a median: the range, said so
    assert table.loc[("m", "one-query"), ["ci_low", "ci_high", "ci_kind"]].tolist() == [
        7,
        7,
        "range",
    ]
    assert table.loc[("m", "all-equal"), ["median", "ci_low", "ci_high"]].tolist() == [2, 2, 2]
    never = table.loc[("m", "never-solved")]
    assert never["n"] == 0
    assert never[["median", "q1", "q3", "ci_low", "ci_high"]].isna().all()
    assert len(table) == 4
    pooled = summarize(df, [METRIC], by=("planner_config",))
    assert pooled["planner_config"].tolist() == sorted(df["planner_config"].unique())


def test_summarize_checks_its_arguments():
    df = runs(planted({"astar": 1.0, "jps": 0.5}, n=12))
    with pytest.raises(ValueError, match="lacks the column"):
        summarize(df)  # the default metrics are not in this table
    with pytest.raises(ValueError, match="subset"):
        summarize(df, [METRIC], by=("run",))
    assert METRIC in DEFAULT_METRICS


def test_wilson_interval_for_7_of_10_matches_the_formula():
    # ten queries of one run each: ten trials
    df = pd.DataFrame(
        {
            "map": "m",
            "query_id": [f"q{i}" for i in range(10)],
            "planner_config": "prm",
            "solved": [True] * 7 + [False] * 3,
        }
    )
    row = success_rate(df).iloc[0]
    assert (row["successes"], row["trials"], row["rate"]) == (7, 10, 0.7)
    # Wilson (1927): (p + z²/2n ± z √(p(1-p)/n + z²/4n²)) / (1 + z²/n).
    n, p, z = 10, 0.7, stats.norm.ppf(0.975)
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    assert row["ci_low"] == pytest.approx(centre - half, abs=1e-12)
    assert row["ci_high"] == pytest.approx(centre + half, abs=1e-12)
    assert row["ci_low"] == pytest.approx(0.3968, abs=1e-4)


def test_success_rate_counts_runs_and_clusters_them_in_queries():
    df = runs({"rrt": [1.0, np.nan, 3.0], "astar": [1.0, 2.0, 3.0]}, repeats=4)
    table = success_rate(df).set_index("planner_config")
    assert table.loc["rrt", ["successes", "trials", "queries"]].tolist() == [8, 12, 3]
    assert table.loc["astar", ["successes", "trials", "ci_high"]].tolist() == [12, 12, 1.0]
    # identical repeats are one trial per query: the interval of 2 / 3, not of 8 / 12
    assert table.loc["rrt", "effective_trials"] == pytest.approx(3.0)
    once = success_rate(runs({"rrt": [1.0, np.nan, 3.0]})).iloc[0]
    assert table.loc["rrt", "ci_low"] == pytest.approx(once["ci_low"])
    # runs that vary independently of their query count in full
    rng = np.random.default_rng(0)
    solved = rng.random(400) < 0.7
    stochastic = pd.DataFrame(
        {
            "map": "m",
            "query_id": [f"q{i // 4}" for i in range(400)],
            "planner_config": "rrt",
            "solved": solved,
        }
    )
    assert success_rate(stochastic).iloc[0]["effective_trials"] > 300


def test_friedman_and_wilcoxon_agree_with_scipy():
    values = planted({"astar": 1.0, "jps": 0.9, "hybrid": 1.02}, noise=0.1, seed=5)
    result = compare(runs(values), METRIC, planners=["astar", "jps", "hybrid"])
    expected = stats.friedmanchisquare(values["astar"], values["jps"], values["hybrid"])
    assert result.friedman_skipped is None
    assert result.friedman_statistic == expected.statistic
    assert result.friedman_p == expected.pvalue
    pairs = result.pairs.set_index(["planner_a", "planner_b"])
    assert list(pairs.index) == [("astar", "jps"), ("astar", "hybrid"), ("jps", "hybrid")]
    for a, b in pairs.index:
        log_ratios = np.log(values[b]) - np.log(values[a])
        assert pairs.loc[(a, b), "p_raw"] == pytest.approx(stats.wilcoxon(log_ratios).pvalue)
        assert pairs.loc[(a, b), "median_a"] == np.median(values[a])


def test_planted_difference_is_found():
    values = planted({"astar": 1.0, "hybrid": 0.8}, n=30)
    result = compare(runs(values), METRIC, planners=["astar", "hybrid"])
    pair = result.pairs.iloc[0]
    assert list(result.pairs.columns) == [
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
    ]
    assert pair["verdict"] == "better"
    assert pair["n"] == 30
    assert pair["p_holm"] < 0.01
    assert pair["ratio_low"] < 0.8 < pair["ratio_high"] < 0.9
    assert pair["effect_size"] == -1.0  # hybrid is lower on every query
    assert result.friedman_skipped == "fewer than 3 planners"
    assert math.isnan(result.friedman_p)
    swapped = compare(runs(values), METRIC, planners=["hybrid", "astar"]).pairs.iloc[0]
    assert swapped["verdict"] == "worse"
    assert swapped["p_raw"] == pair["p_raw"]
    higher = compare(runs(values), METRIC, planners=["astar", "hybrid"], lower_is_better=False)
    assert higher.pairs.iloc[0]["verdict"] == "worse"


def test_identical_planners_show_no_difference_without_warnings():
    base = planted({"astar": 1.0}, n=12)["astar"]
    # twelve identical queries cannot show a difference: no non-zero difference to test
    df = runs({"astar": base, "dijkstra": base, "jps": base})
    with no_warnings():
        result = compare(df, METRIC)
    assert result.pairs["verdict"].tolist() == ["inconclusive"] * 3
    assert result.pairs["p_raw"].tolist() == [1.0] * 3
    assert result.pairs["p_holm"].tolist() == [1.0] * 3
    assert result.pairs["ratio"].tolist() == [1.0] * 3
    assert result.pairs["effect_size"].tolist() == [0.0] * 3
    assert (result.friedman_statistic, result.friedman_p) == (0.0, 1.0)


def test_small_significant_difference_is_below_the_threshold():
    values = planted({"astar": 1.0, "jps": 1.01}, n=30, noise=0.001)
    pair = compare(runs(values), METRIC).pairs.iloc[0]
    assert pair["p_holm"] < 1e-6
    assert pair["ratio"] == pytest.approx(1.01, abs=0.002)
    assert pair["verdict"] == "no difference"
    loose = compare(runs(values), METRIC, threshold=0.005).pairs.iloc[0]
    assert loose["verdict"] == "worse"


def test_repeats_are_collapsed():
    values = planted({"astar": 1.0, "jps": 0.95, "hybrid": 0.9}, noise=0.05, seed=2)
    once = compare(runs(values), METRIC)
    five = compare(runs(values, repeats=5), METRIC)
    pd.testing.assert_frame_equal(once.pairs, five.pairs)
    assert five.friedman_statistic == once.friedman_statistic
    assert five.n_queries == 30


def test_holm_matches_hand_computation():
    # Sorted 0.005 · 4, 0.01 · 3, 0.03 · 2, 0.04 · 1 = 0.02, 0.03, 0.06, 0.04; made non-decreasing.
    np.testing.assert_allclose(holm([0.01, 0.04, 0.03, 0.005]), [0.03, 0.06, 0.06, 0.02])
    # Tied p-values get one value, NaN does not count in m, products above 1 are capped.
    np.testing.assert_allclose(holm([0.3, np.nan, 0.3, 0.6]), [0.9, np.nan, 0.9, 0.9])
    np.testing.assert_allclose(holm([0.6, 0.7]), [1.0, 1.0])
    assert holm([]).size == 0
    values = planted({"a": 1.0, "b": 0.97, "c": 0.9, "d": 1.1}, n=20, noise=0.08, seed=9)
    pairs = compare(runs(values), METRIC).pairs
    assert len(pairs) == 6
    np.testing.assert_array_equal(pairs["p_holm"], holm(pairs["p_raw"]))
    assert pairs["p_holm"].min() == pytest.approx(6 * pairs["p_raw"].min(), rel=1e-12)


def test_unsolved_runs_are_excluded_from_pairing():
    values = planted({"astar": 1.0, "rrt": 0.8}, n=30, seed=4)
    failed = [3, 10, 17]
    values["rrt"][failed] = np.nan
    df = runs(values)
    # A stochastic planner that fails in some repeats keeps the median of its solved ones.
    retry = df[df["planner_config"] == "rrt"].assign(run=1, solved=False)
    retry[METRIC] = np.nan
    result = compare(pd.concat([df, retry], ignore_index=True), METRIC)
    assert (result.n_queries, result.n_excluded) == (27, 3)
    dropped = df[~df["query_id"].isin([f"q{i}" for i in failed])]
    pd.testing.assert_frame_equal(result.pairs, compare(dropped, METRIC).pairs)
    kept = {p: np.delete(v, failed) for p, v in values.items()}
    expected = stats.wilcoxon(np.log(kept["rrt"]) - np.log(kept["astar"])).pvalue
    assert result.pairs.iloc[0]["p_raw"] == pytest.approx(expected)


def test_comparison_of_one_map_and_of_pooled_maps():
    first = planted({"astar": 1.0, "jps": 0.8}, n=15, seed=1)
    second = planted({"astar": 1.0, "jps": 0.8}, n=15, seed=2)
    df = pd.concat([runs(first, map="m1"), runs(second, map="m2")], ignore_index=True)
    pooled = compare(df, METRIC)
    assert pooled.n_queries == 30  # query ids repeat across maps but are paired per map
    one = compare(df, METRIC, map="m2")
    assert (one.map, one.n_queries) == ("m2", 15)
    expected = stats.wilcoxon(np.log(second["jps"]) - np.log(second["astar"])).pvalue
    assert one.pairs.iloc[0]["p_raw"] == pytest.approx(expected)


def test_zero_values_give_defined_ratios_without_warnings():
    a = np.array([0.0, 0.0, 2.0, 4.0, 5.0])
    b = np.array([0.0, 3.0, 1.0, 4.0, 10.0])
    with no_warnings():
        pair = compare(runs({"a": a, "b": b}), METRIC).pairs.iloc[0]
    # Log-ratios 0 (0/0), inf (3/0), log 0.5, 0, log 2: their Hodges–Lehmann centre is the
    # median of the Walsh averages, (0 + log 2) / 2.
    assert pair["ratio"] == pytest.approx(math.sqrt(2))
    assert pair["ratio_low"] <= 1.0 <= pair["ratio_high"]
    assert pair["effect_size"] == pytest.approx((2 - 1) / 5)
    with no_warnings():
        result = compare(runs({"a": [0.0, 0.0, 0.0, 1.0], "b": [1.0, 2.0, 3.0, 1.0]}), METRIC)
    assert result.pairs.iloc[0][["ratio", "ratio_high"]].tolist() == [np.inf, np.inf]


def test_reduction_by_hand():
    df = runs({"astar": [100.0, 200.0, 400.0, 50.0], "hybrid": [60.0, 150.0, 200.0, np.nan]})
    result = reduction(df, METRIC, "astar", "hybrid")
    # Ratios 0.6, 0.75, 0.5; the fourth query is unsolved by the hybrid. The Walsh averages
    # of the log-ratios have the median (log 0.6 + (log 0.75 + log 0.5) / 2) / 2.
    assert (result.n, result.baseline, result.candidate) == (3, "astar", "hybrid")
    centre = (math.log(0.6) + (math.log(0.75) + math.log(0.5)) / 2) / 2
    assert result.percent == pytest.approx(100 * (1 - math.exp(centre)))
    assert result.low <= result.percent <= result.high
    values = planted({"astar": 1.0, "hybrid": 0.65}, n=30, seed=8)
    planted_result = reduction(runs(values), METRIC, "astar", "hybrid")
    ratio = compare(runs(values), METRIC).pairs.iloc[0]
    assert planted_result.percent == pytest.approx(100 * (1 - ratio["ratio"]))
    assert planted_result.low == pytest.approx(100 * (1 - ratio["ratio_high"]))
    assert planted_result.low < 35 < planted_result.high


def test_invalid_comparisons_are_refused():
    df = runs(planted({"astar": 1.0, "jps": 0.9}, n=5))
    with pytest.raises(ValueError, match="at least two"):
        compare(df, METRIC, planners=["astar"])
    with pytest.raises(ValueError, match="no runs of planner"):
        compare(df, METRIC, planners=["astar", "rrt"])
    with pytest.raises(ValueError, match="no runs on map"):
        compare(df, METRIC, map="elsewhere")
    with pytest.raises(ValueError, match="negative"):
        compare(df.assign(**{METRIC: -df[METRIC]}), METRIC)


def test_friedman_is_skipped_with_few_queries():
    values = planted({"astar": 1.0, "jps": 0.5, "hybrid": 0.4}, n=6)
    result = compare(runs(values), METRIC)
    assert result.friedman_skipped == "6 paired queries, fewer than 10"
    assert math.isnan(result.friedman_statistic)
    # Six queries cannot reach p < 0.01 in an exact two-sided Wilcoxon test (minimum 2/64).
    assert result.pairs["verdict"].tolist() == ["inconclusive"] * 3


def test_no_paired_queries_give_nan_not_errors():
    df = runs({"astar": [1.0, np.nan], "jps": [np.nan, 2.0]})
    with no_warnings():
        result = compare(df, METRIC)
    assert (result.n_queries, result.n_excluded) == (0, 2)
    pair = result.pairs.iloc[0]
    assert pair[["ratio", "p_raw", "p_holm", "effect_size"]].isna().all()
    assert pair["verdict"] == "inconclusive"


def test_direction_and_significance_come_from_one_test():
    # B 10 % lower on 51 small queries and doubled on 50 large ones: the ranks say B is
    # larger (rank sums 3825 against 1326), and so must the verdict.
    a = np.r_[np.linspace(10, 20, 51), np.linspace(1000, 2000, 50)]
    b = np.r_[a[:51] * 0.9, a[51:] * 2.0]
    pair = compare(runs({"A": a, "B": b}), METRIC, planners=["A", "B"]).pairs.iloc[0]
    assert pair["verdict"] == "worse" and pair["ratio"] > 1.0 and pair["p_holm"] < 0.01
    # the ratio's interval is the test's: it excludes 1 exactly when the test rejects
    assert pair["ratio_low"] > 1.0


def test_each_pair_keeps_its_own_queries():
    values = planted({"A": 1.0, "B": 0.8}, n=30, noise=0.3, seed=3)
    alone = compare(runs(values), METRIC, planners=["A", "B"]).pairs.iloc[0]
    values["C"] = values["A"].copy()
    values["C"][:15] = np.nan  # C fails on half the queries
    beside = compare(runs(values), METRIC, planners=["A", "B", "C"]).pairs
    pair = beside.set_index(["planner_a", "planner_b"]).loc[("A", "B")]
    assert pair["n"] == alone["n"] == 30
    assert pair["ratio"] == alone["ratio"] and pair["p_raw"] == alone["p_raw"]


def test_inconclusive_counts_holm_and_zero_differences():
    # 9 queries, Holm over three maps: the smallest attainable p is 3 · 2 / 2**9 > 0.01
    assert min_attainable_p(np.arange(1.0, 10.0)) == 2 / 2**9  # nine distinct differences
    a = np.arange(1.0, 13.0)
    b = a.copy()
    b[:4] *= 0.5  # only four queries differ: not enough for p < 0.01
    pair = compare(runs({"a": a, "b": b}), METRIC).pairs.iloc[0]
    assert (pair["n"], pair["n_nonzero"], pair["verdict"]) == (12, 4, "inconclusive")


def test_median_intervals_have_their_nominal_coverage():
    rng = np.random.default_rng(5)
    for n in (6, 9, 20):
        hits = 0
        for _ in range(400):
            low, high, kind = median_interval(rng.exponential(1.0, n))
            assert kind == "ci"
            hits += low <= math.log(2) <= high
        assert hits / 400 >= 0.93  # 95 % nominal; at least that for any n (binomial bound)
    assert median_interval([1.0, 2.0, 3.0])[2] == "range"


def test_many_to_one_comparisons_test_only_the_reference_pairs():
    values = planted({"astar": 1.0, "hybrid": 0.8, "jps": 0.95, "rrt": 1.3}, n=30)
    everything = compare(runs(values), METRIC, planners=list(values))
    against = compare(runs(values), METRIC, planners=list(values), against="hybrid")
    assert list(against.pairs["planner_a"]) == ["hybrid"] * 3
    assert list(against.pairs["planner_b"]) == ["astar", "jps", "rrt"]
    # the same raw p-values as in the all-pairs table, Holm-adjusted over three pairs only
    raw = everything.pairs.set_index(["planner_a", "planner_b"])["p_raw"]
    assert against.pairs["p_raw"].iloc[0] == raw["astar", "hybrid"]
    np.testing.assert_allclose(against.pairs["p_holm"], holm(against.pairs["p_raw"]))
    assert against.friedman_p == everything.friedman_p
    with pytest.raises(ValueError, match="'nope' is not among"):
        compare(runs(values), METRIC, against="nope")


def test_failures_are_compared_on_their_own():
    # B fails on 15 of 30 queries where A solves all: its metric pairs shrink to 15 queries,
    # and its success is compared by a paired test of its own
    values = planted({"A": 1.0, "B": 0.8}, n=30, seed=6)
    values["B"][:15] = np.nan
    df = runs(values, repeats=3)
    pair = compare(df, METRIC).pairs.iloc[0]
    assert pair["n"] == 15
    success = compare_success(df, "A", "B")
    assert (success["n"], success["a_more"], success["b_more"]) == (30, 15, 0)
    assert success["verdict"] == "worse" and success["p"] == pytest.approx(2 / 2**15)
    assert (success["rate_a"], success["rate_b"]) == (1.0, 0.5)
    few = compare_success(df[df["query_id"].isin([f"q{i}" for i in range(5)])], "A", "B")
    assert few["verdict"] == "inconclusive"  # five differing queries cannot reach 0.01
