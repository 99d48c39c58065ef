""" "Inconclusive" means what it says: the test actually run, ties and Holm's step-down
included, could not have reached alpha."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats

from study import stats
from study.report.tables import success_comparison_table
from study.stats import Rule

METRIC = "expanded_nodes"


def _runs(values: dict[str, np.ndarray]) -> pd.DataFrame:
    """One run per query; planner ``p``'s value on query ``i`` is ``values[p][i]``, NaN =
    unsolved."""
    frames = []
    for planner, column in values.items():
        column = np.asarray(column, dtype=float)
        frames.append(
            pd.DataFrame(
                {
                    "map": "m",
                    "query_id": [f"q{i:02d}" for i in range(column.size)],
                    "planner_config": planner,
                    "run": 0,
                    "solved": ~np.isnan(column),
                    METRIC: column,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def test_holm_steps_down_so_a_significant_pair_is_decided():
    # B differs from A on 8 queries only, all one way (ratio about 0.73): exact p = 2 / 2**8
    # = 0.0078. C and D differ on all 40 with p ~ 1e-12, so Holm's factor for B is 1 and its
    # adjusted p, 0.0078, is below 0.01: "better", not "inconclusive" (3 · 0.0078 > 0.01 is
    # the factor of the smallest p, not of B's).
    rng = np.random.default_rng(3)
    a = rng.uniform(100, 1000, 40)
    b = np.full(40, np.nan)
    b[:8] = a[:8] * 0.73 * np.linspace(0.97, 1.03, 8)
    values = {"A": a, "B": b, "C": a * 0.5 * rng.uniform(0.9, 1.1, 40), "D": a * 1.6}
    pairs = stats.compare(_runs(values), METRIC, against="A").pairs.set_index("planner_b")
    assert pairs.loc["B", "p_raw"] == pytest.approx(2 / 2**8)
    assert pairs.loc["B", "p_holm"] == pytest.approx(2 / 2**8)
    assert pairs.loc["B", "ratio"] == pytest.approx(0.73, rel=0.01)
    assert pairs.loc["B", "verdict"] == "better"
    assert list(pairs["verdict"]) == ["better", "better", "worse"]


def test_ties_keep_the_smallest_attainable_p_above_alpha():
    # B's 10 ratios take two values, 0.5 and 0.25, all one way: tied log-ratios, so the test
    # is the normal approximation, whose smallest p is 0.0040 (twice the exact 2 / 2**10).
    # Beside two pairs that do not differ, Holm's factor is 3: 0.012 > 0.01 whatever the
    # signs, so B is "inconclusive", not "no difference".
    a = np.arange(1.0, 11.0) * 64.0
    b = a * np.repeat([0.5, 0.25], 5)
    d = np.log(b / a)
    p_min = scipy_stats.wilcoxon(np.abs(d), method="approx").pvalue
    assert stats.min_attainable_p(d) == pytest.approx(p_min, rel=1e-12)
    assert stats.min_attainable_p(d) == pytest.approx(0.0040, abs=5e-5)
    assert stats.min_attainable_p(d) > 2 * (2 / 2**10)
    rng = np.random.default_rng(1)
    same = [a * rng.uniform(0.98, 1.02, 10) for _ in range(2)]
    values = {"A": a, "B": b, "C": same[0], "D": same[1]}
    pairs = stats.compare(_runs(values), METRIC, against="A").pairs.set_index("planner_b")
    assert pairs.loc["B", "p_min"] == pytest.approx(p_min, rel=1e-12)
    assert pairs.loc["B", "p_holm"] > 0.01
    assert pairs.loc["B", "verdict"] == "inconclusive"
    assert pairs.loc["C", "verdict"] == pairs.loc["D", "verdict"] == "no difference"


def test_min_attainable_p_is_the_exact_minimum_without_ties():
    assert stats.min_attainable_p([0.1, -0.2, 0.3, 0.4, 0.5, 0.6, 0.0, -0.7]) == 2 / 2**7
    assert stats.min_attainable_p([0.0, 0.0]) == 1.0
    assert stats.min_attainable_p([]) == 1.0
    with pytest.raises(ValueError, match="without NaN"):
        stats.min_attainable_p([np.nan, 1.0])


def test_a_significant_pair_is_never_called_undecidable():
    # For any family: an adjusted p below alpha means the test was decidable, and where each
    # test already shows its smallest p, decidable is the same as significant.
    rng = np.random.default_rng(5)
    for _ in range(500):
        m = int(rng.integers(1, 12))
        p_min = 10.0 ** rng.uniform(-6, 0, m)
        p_raw = np.minimum(1.0, p_min * 10.0 ** rng.uniform(0, 3, m))
        alpha = float(rng.choice([0.01, 0.05]))
        can = stats.decidable_family(p_raw, p_min, alpha)
        assert np.all(can[stats.holm(p_raw) < alpha])
        np.testing.assert_array_equal(
            stats.decidable_family(p_min, p_min, alpha), stats.holm(p_min) < alpha
        )


def test_decidable_family_by_hand_and_bad_input():
    # 9 differences all one way (p_min = 2 / 2**9 = 0.0039): beside two tiny p-values Holm's
    # factor for it is 1, beside two large ones it is 3 (0.0117 > 0.01)
    p_min = [1e-9, 1e-9, 2 / 2**9]
    assert stats.decidable_family([1e-9, 1e-9, 0.2], p_min).tolist() == [True, True, True]
    assert stats.decidable_family([0.5, 0.5, 0.2], p_min).tolist() == [True, True, False]
    # no data: not decidable, and not in the family
    assert stats.decidable_family([np.nan, 0.2], [np.nan, 0.005]).tolist() == [False, True]
    with pytest.raises(ValueError, match="one length"):
        stats.decidable_family([0.1, 0.2], [0.1])
    with pytest.raises(ValueError, match="alpha must be in"):
        stats.decidable_family([0.1], [0.1], alpha=0.0)


def test_success_comparisons_step_down_too():
    # X fails on 8 of the 30 queries the reference solves (sign test p = 2 / 2**8 = 0.0078);
    # Y and Z fail on all 30 (p ~ 2e-9): Holm's factor for X is 1, so X is "worse".
    solved = np.ones(30)
    x = solved.copy()
    x[:8] = np.nan
    runs = _runs({"R": solved, "X": x, "Y": np.full(30, np.nan), "Z": np.full(30, np.nan)})
    runs["planner"] = runs["planner_config"]
    table = success_comparison_table(runs, "R", Rule(alpha=0.01)).set_index("planner_config")
    assert table.loc["X", "verdict"] == "worse"
    assert table.loc[["Y", "Z"], "verdict"].tolist() == ["worse", "worse"]
    single = stats.compare_success(runs, "R", "X")
    assert single["p"] == single["p_min"] == pytest.approx(2 / 2**8)
