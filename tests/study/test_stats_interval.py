"""The ratio's interval is the inversion of the very test that gives the pair's p-value."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats

from study import stats
from study.report import human

METRIC = "expanded_nodes"


def _family(seed: int, planners: int) -> pd.DataFrame:
    """One reference planner ``R`` and ``planners`` others, each on its own random subset of
    up to 60 of R's queries (1 to 60: exact and approximate tests), with ties (ratios from a
    short list, as deterministic planners give), zero log-ratios (equal values, 0 / 0) and
    infinite ones (``x / 0``)."""
    rng = np.random.default_rng(seed)
    queries = 60
    base = rng.integers(0, 400, queries).astype(float)  # some zeros: 0 / 0 and x / 0
    frames = [_runs("R", np.arange(queries), base)]
    for k in range(planners):
        n = int(rng.integers(1, queries + 1))
        solved = rng.choice(queries, n, replace=False)
        shift = rng.normal(0.0, 0.3)
        style = k % 3
        if style == 0:  # continuous ratios: no ties
            ratio = np.exp(shift + rng.normal(0.0, 0.4, n))
        elif style == 1:  # a few distinct ratios: ties
            ratio = rng.choice([0.5, 0.8, 1.0, 1.25, 2.0], n) * np.exp(shift).round(1)
        else:  # mostly equal values: many zero log-ratios
            ratio = np.where(rng.random(n) < 0.6, 1.0, np.exp(shift + rng.normal(0, 0.5, n)))
        frames.append(_runs(f"P{k:04d}", solved, (base[solved] * ratio).round()))
    return pd.concat(frames, ignore_index=True)


def _runs(planner: str, queries: np.ndarray, values: np.ndarray) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "map": "m",
            "query_id": [f"q{i:02d}" for i in queries],
            "planner_config": planner,
            "run": 0,
            "solved": True,
            METRIC: values,
        }
    )


@pytest.mark.parametrize("confidence", [0.95, 0.9])
def test_interval_excludes_ratio_one_exactly_when_the_test_rejects(confidence):
    # 2,400 pairs of varied size, ties and zeros, against one reference: the pair table's
    # interval and its p-value must say the same thing about ratio 1, pair by pair.
    runs = _family(seed=24, planners=1200)
    pairs = stats.compare(runs, METRIC, against="R", confidence=confidence).pairs
    assert len(pairs) == 1200 and pairs["n"].min() >= 1 and pairs["n"].max() > 50
    contains_one = (pairs["ratio_low"] <= 1.0) & (pairs["ratio_high"] >= 1.0)
    accepts = pairs["p_raw"] >= 1.0 - confidence
    disagree = pairs[contains_one != accepts]
    assert disagree.empty, disagree[["n", "n_nonzero", "p_raw", "ratio_low", "ratio_high"]]
    # the sample covers every kind of interval there is in such data
    assert {"exact", "normal", "too few"} <= set(pairs["ratio_kind"])


def _scipy_p(d: np.ndarray) -> float:
    """The study's test by scipy itself: zeros dropped, exact without ties up to 50, else
    the normal approximation with tie correction."""
    nonzero = d[d != 0]
    if nonzero.size == 0:
        return 1.0
    ties = np.unique(np.abs(nonzero)).size < nonzero.size
    method = "exact" if nonzero.size <= 50 and not ties else "approx"
    return float(scipy_stats.wilcoxon(nonzero, method=method).pvalue)


def test_the_interval_is_the_hull_of_the_shifts_the_test_accepts():
    # Whole-number differences, so that d - δ is exact at every Walsh average: test every
    # Walsh average and every gap between them with scipy's Wilcoxon, and take the hull of
    # the accepted shifts (on the side the test of d points to where it rejects 0).
    rng = np.random.default_rng(7)
    for trial in range(150):
        n = int(rng.integers(2, 11))
        d = rng.integers(-6, 9, n).astype(float)
        if trial % 4 == 0:
            d[: n // 2] = 0.0
        alpha = 0.05 if trial % 2 else 0.1
        cuts = np.unique(
            [(d[i] + d[j]) / 2 for i, j in itertools.combinations_with_replacement(range(n), 2)]
        )
        gaps = [(lo, hi) for lo, hi in zip(np.r_[-np.inf, cuts], np.r_[cuts, np.inf], strict=True)]
        inside = [
            (lo + hi) / 2 if np.isfinite(lo + hi) else (hi - 1 if np.isfinite(hi) else lo + 1)
            for lo, hi in gaps
        ]
        accepted = [g for g, x in zip(gaps, inside, strict=True) if _scipy_p(d - x) >= alpha]
        accepted += [(c, c) for c in cuts if _scipy_p(d - c) >= alpha]
        p = _scipy_p(d)
        if p < alpha:
            up = np.sum(scipy_stats.rankdata(np.abs(d[d != 0])) * np.sign(d[d != 0])) > 0
            if up:
                accepted = [(max(lo, 0.0), hi) for lo, hi in accepted if hi > 0]
            else:
                accepted = [(lo, min(hi, 0.0)) for lo, hi in accepted if lo < 0]
        result = stats.hodges_lehmann(d, 1 - alpha)
        if not accepted:
            assert result.kind == "empty", (d, result)
            continue
        low, high = min(lo for lo, _ in accepted), max(hi for _, hi in accepted)
        assert result.low == pytest.approx(low, abs=1e-12), (d, alpha, result)
        assert result.high == pytest.approx(high, abs=1e-12), (d, alpha, result)
        assert (result.low <= 0 <= result.high) == (p >= alpha)


def _exact_acceptance(n: int, alpha: float) -> float:
    """The null probability that scipy's exact test of n distinct differences has p >= alpha,
    by enumerating every sign assignment of the ranks 1..n."""
    signs = np.array(list(itertools.product([-1, 1], repeat=n)))
    ranks = np.arange(1, n + 1)
    accepted = [scipy_stats.wilcoxon(s * ranks, method="exact").pvalue >= alpha for s in signs]
    return float(np.mean(accepted))


@pytest.mark.parametrize("n", [6, 7, 9, 10])
def test_an_exact_interval_attains_at_least_its_nominal_level(n):
    d = np.random.default_rng(n).normal(0.0, 1.0, n)  # distinct: the exact test
    result = stats.hodges_lehmann(d, 0.95)
    assert result.kind == "exact"
    assert result.level == pytest.approx(_exact_acceptance(n, 0.05), abs=1e-12)
    assert result.level >= 0.95


def test_exact_levels_never_fall_below_nominal_and_coverage_follows():
    for n in range(6, 51):
        for confidence in (0.9, 0.95, 0.99):
            result = stats.hodges_lehmann(np.arange(1.0, n + 1.0) * 1.37 - 7.0, confidence)
            if result.kind == "exact":
                assert result.level >= confidence, (n, confidence, result.level)
    # coverage of a true centre 0.3 by 3,000 intervals of 8 draws: at least the level,
    # within three standard errors
    rng = np.random.default_rng(11)
    hits, level = 0, None
    for _ in range(3000):
        result = stats.hodges_lehmann(0.3 + rng.standard_t(3, 8), 0.95)
        level = result.level
        hits += result.low <= 0.3 <= result.high
    se = np.sqrt(level * (1 - level) / 3000)
    assert hits / 3000 >= level - 3 * se


def test_too_few_queries_is_a_kind_not_an_interval():
    # three queries cannot reject any ratio at 95 %: no interval, and the report says so
    a, b = [100.0, 200.0, 400.0], [60.0, 150.0, 200.0]
    ratio = stats.ratio_estimate(a, b)
    assert ratio.kind == "too few" and ratio.level == 1.0
    assert (ratio.low, ratio.high) == (0.0, np.inf)
    runs = pd.concat(
        [_runs("astar", np.arange(3), np.array(a)), _runs("hybrid", np.arange(3), np.array(b))]
    )
    reduction = stats.reduction(runs, METRIC, "astar", "hybrid")
    assert reduction.kind == "too few"
    assert (reduction.range_low, reduction.range_high) == (25.0, 50.0)
    assert human.ratio_interval(ratio.low, ratio.high, ratio.kind) == (
        "too few queries for an interval"
    )
    pair = stats.compare(runs, METRIC).pairs.iloc[0]
    assert (pair["ratio_kind"], pair["ratio_level"]) == ("too few", 1.0)


def test_no_data_and_bad_input():
    assert stats.hodges_lehmann([]).kind == "no data"
    with pytest.raises(ValueError, match="confidence must be in"):
        stats.hodges_lehmann([1.0, 2.0], 1.5)
    with pytest.raises(ValueError, match="without NaN"):
        stats.hodges_lehmann([1.0, np.nan])


def test_a_test_that_rejects_every_ratio_says_so():
    # 23 equal values and 4 doubled: the zero-dropping test rejects ratio 1 (p = 0.046 on
    # the four tied log-ratios), and every other ratio too (shifted, the 23 zeros count)
    d = np.r_[np.zeros(23), np.full(4, 2.0)]
    for shift in (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, -1.0):
        assert _scipy_p(d - shift) < 0.05
    result = stats.hodges_lehmann(d)
    assert (result.kind, result.estimate) == ("empty", 0.0)
    assert np.isnan(result.low) and np.isnan(result.high) and np.isnan(result.level)
    assert human.ratio_interval(result.low, result.high, result.kind) == (
        "no interval: the test accepts no ratio"
    )


def test_changes_all_infinite_one_way_have_that_infinity_as_their_interval():
    # A baseline of 0 on every query against a positive candidate: every log-ratio is +inf.
    # No finite ratio is accepted; the interval is the one the data leave, not "no interval".
    result = stats.hodges_lehmann(np.full(12, np.inf))
    assert (result.estimate, result.low, result.high) == (np.inf, np.inf, np.inf)
    assert result.kind in ("exact", "normal") and result.level >= 0.95
    down = stats.hodges_lehmann(np.full(12, -np.inf))
    assert (down.low, down.high) == (-np.inf, -np.inf)
    assert stats.hodges_lehmann(np.full(3, np.inf)).kind == "too few"  # p cannot reach 0.05
