"""The paper's claims, each decided as it is stated: absolute claims per path, quantitative
ones in direction and size, directional ones by one paired test; on planted data whose
answer is known, mixed maps included."""

from __future__ import annotations

import numpy as np
import pytest

from study.paper import IMPROVED
from study.paper.claims import across_maps, paper_claims, share_state, sizes_across_maps
from study.stats import Rule
from tests.study.report.planted import PAPER_MAPS, planted

TIME, NODES, CLEARANCE, SAFETY, TURNING, LENGTH, OPTIMUM = range(7)


def verdicts(runs, rule=Rule()):
    return [check.verdict for check in paper_claims(runs, rule)]


def test_each_kind_of_claim_on_planted_differences():
    checks = paper_claims(planted())
    found = [c.verdict for c in checks]
    # a 50 % time reduction everywhere: the direction holds, none of 67 / 77 / 95 % is reached
    assert found[TIME] == "holds in direction, not in size (reached on 0 of 3 maps)"
    # an 80 % node reduction reaches the claimed 80 % and 76 % (within the 5 % threshold), not 95 %
    assert found[NODES] == "holds in direction, not in size (reached on 2 of 3 maps)"
    assert "size reached" in checks[NODES].measured[0]
    assert "size not reached" in checks[NODES].measured[2]
    # three times A*'s clearance of 0.5-1 cell: a gain of 1-2 cells
    assert found[CLEARANCE] == "holds in direction, in size (reached on 3 of 3 maps)"
    assert found[SAFETY] == "holds" and found[TURNING] == "holds" and found[LENGTH] == "holds"
    assert found[OPTIMUM] == "does not hold"  # the hybrid's paths are 10 % longer
    assert [c.kind for c in checks] == [
        "quantitative",
        "quantitative",
        "quantitative",
        "absolute",
        "directional",
        "directional",
        "absolute",
    ]
    assert all(len(c.measured) == 3 for c in checks)


def test_keeping_the_safety_distance_is_a_property_of_each_path_not_a_gain_over_astar():
    # The hybrid is safer than A* on every query, yet enters the one-cell distance on two
    # thirds of them (queries 0-2, 5-7, 10, 11 of each map): 0.1 cell more than A*'s 0.4-0.8
    # cell there, 1.2 cells elsewhere. (Rows alternate A*, hybrid, query by query.)
    runs = planted()
    astar = runs["planner_config"] == "astar"
    runs.loc[astar, "min_clearance_cells"] *= 0.8
    enters = runs.groupby("map").cumcount().floordiv(2).mod(5).lt(3).to_numpy()
    hybrid_rows = runs.index[~astar.to_numpy()]
    runs.loc[hybrid_rows, "min_clearance_cells"] = [
        runs.at[i - 1, "min_clearance_cells"] + 0.1 if enters[i] else 1.2 for i in hybrid_rows
    ]
    check = paper_claims(runs)[SAFETY]
    assert check.verdict == "does not hold"
    assert all(line.endswith(": does not hold") for line in check.measured)
    assert "keeps the safety distance on 4 of 12 queries" in check.measured[0]


def test_a_clearance_gain_of_a_tenth_of_a_cell_is_refuted_in_size_not_undecided():
    found = verdicts(planted(clearance_gain=0.1))
    assert found[CLEARANCE] == "holds in direction, not in size (reached on 0 of 3 maps)"


def test_clearance_unchanged_on_most_queries_and_a_little_larger_on_some_is_not_reached():
    # The paper study's shape: the least clearance half a cell on most queries for both, a
    # quarter of a cell larger for the hybrid on a few. The test accepts no shift (23
    # differences are zero, 4 go one way): no interval, and no query gains even half a cell,
    # so the size is not reached.
    runs = planted(n_queries=27)
    runs["min_clearance_cells"] = 0.5
    hybrid = runs["planner_config"] == IMPROVED
    some = runs["query_id"].isin(["q1", "q2", "q3", "q4"])
    runs.loc[hybrid & some, "min_clearance_cells"] = 0.75
    check = paper_claims(runs)[CLEARANCE]
    assert "not in size (reached on 0 of 3 maps)" in check.verdict
    assert all("(range +0.00 to +0.25)" in cell for cell in check.cells.values())
    assert all("no 95 % CI: most queries unchanged" in line for line in check.measured)


def test_a_significant_reduction_a_third_of_the_claimed_size_is_not_reached():
    found = verdicts(planted(factors={"search_time_s": 1 - 0.67 / 3}))
    assert found[TIME] == "holds in direction, not in size (reached on 0 of 3 maps)"


def test_a_reduction_of_the_claimed_size_is_reached_on_every_map():
    found = verdicts(planted(factors={"search_time_s": 0.04, "expanded_nodes": 0.04}))
    assert found[TIME] == "holds in direction, in size (reached on 3 of 3 maps)"
    assert found[NODES] == found[TIME]


def test_a_size_inside_a_wide_interval_is_undecided():
    # the node ratio spread over 0.05-0.35 per query (median 0.2): the interval of the
    # reduction holds 80 % on each map, and 76 %; 95 % lies outside it
    runs = planted()
    hybrid = runs["planner_config"] == "improved-hybrid-astar"
    spread = 1.0 + 0.75 * ((runs.index % 5) - 2) / 2
    runs.loc[hybrid, "expanded_nodes"] *= spread[hybrid]
    check = paper_claims(runs)[NODES]
    assert check.verdict.startswith("holds in direction, size undecided (reached on 0 of 3")
    assert "size undecided" in check.measured[0] and "size not reached" in check.measured[2]


def test_a_claim_that_holds_on_one_map_only_holds_in_part():
    # on 20×20 and 50×50 the hybrid is no faster than A*, its clearance no higher and its
    # paths as straight (2 %, within the practical threshold): the direction holds on 10×10 alone
    same = {"search_time_s": 1.02, "min_clearance_cells": 1.02, "total_turning_rad": 1.02}
    runs = planted(per_map={m: same for m in PAPER_MAPS[1:]})
    found = verdicts(runs)
    rest = ", ".join(PAPER_MAPS[1:])
    assert found[TIME].startswith(f"holds in part in direction (on {PAPER_MAPS[0]}; not on {rest})")
    assert found[TURNING] == f"holds in part (on {PAPER_MAPS[0]}; not on {rest})"
    # the safety distance is kept where the clearance is tripled, not where it is A*'s
    assert found[SAFETY] == f"holds in part (on {PAPER_MAPS[0]}; not on {rest})"


def test_too_few_queries_leave_the_direction_inconclusive():
    # seven queries a map, their changes all equal (tied: the normal approximation, whose
    # smallest p is 0.0081), Holm over three maps: p cannot go below 3 · 0.0081 > 0.01
    checks = paper_claims(planted(n_queries=7))
    assert checks[TIME].verdict.startswith("inconclusive in direction")
    assert "too few queries" in checks[TIME].verdict
    assert checks[TURNING].verdict.startswith("inconclusive")
    assert "inconclusive" in checks[TIME].measured[0]


def test_the_rule_decides_what_counts():
    strict = verdicts(planted(), Rule(alpha=0.01, threshold=1.5))
    # a 50 % time reduction is a ratio of 0.5, not beyond 1 / 2.5: no longer a difference
    assert strict[TIME].startswith("does not hold in direction")
    assert strict[NODES].startswith("holds in direction")  # nodes: a ratio of 0.2


@pytest.mark.parametrize(
    ("k", "n", "state"),
    [
        (21, 21, "holds"),
        (20, 21, "holds"),
        (19, 21, "inconclusive"),
        (15, 21, "does not hold"),
        (3, 3, "holds"),
        (2, 3, "inconclusive"),
        (0, 63, "does not hold"),
    ],
)
def test_an_absolute_claim_holds_on_nearly_every_query(k, n, state):
    assert share_state(k, n)[0] == state


def test_a_size_is_not_reached_where_the_direction_is_undecided():
    # Six queries a map, node reductions of 85-90 %, all one way: each map's 95 % interval
    # lies beyond the claimed size, but six queries cannot reach alpha after Holm's factor.
    runs = planted(n_queries=6, factors={"expanded_nodes": 0.12})
    rng = np.random.default_rng(1)
    hybrid = runs["planner_config"] == IMPROVED
    runs.loc[hybrid, "expanded_nodes"] *= rng.uniform(0.85, 1.25, hybrid.sum())
    verdict = paper_claims(runs)[NODES].verdict
    assert verdict.startswith("inconclusive in direction, size undecided"), verdict


def test_one_map_that_refutes_a_claim_for_every_map_decides_it():
    maps = ["a", "b", "c"]
    state = across_maps(maps, ["does not hold", "inconclusive", "inconclusive"])
    assert state == "does not hold (not on a; undecided on b, c)"


def test_the_verdict_across_maps_needs_every_map():
    maps = ["a", "b", "c"]
    assert across_maps(maps, ["holds"] * 3) == "holds"
    assert across_maps(maps, ["holds", "does not hold", "does not hold"]).startswith(
        "holds in part"
    )
    assert across_maps(maps, ["does not hold"] * 3) == "does not hold"
    assert sizes_across_maps(maps, ["reached", "reached", "not reached"]) == (
        "not in size (reached on 2 of 3 maps)"
    )
