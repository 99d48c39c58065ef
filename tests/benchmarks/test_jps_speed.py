"""The JPS speed benchmark's order of runs."""

import itertools
from collections import Counter

import pytest

from benchmarks.jps_speed import run_order


@pytest.mark.parametrize("query", range(5))
def test_a_configuration_does_not_follow_the_same_one_in_most_repeats(query):
    # A configuration's best run is read off its repeats; had one predecessor most of them, what
    # that one leaves in the caches would decide it (a rotated order: the same in 6 of 7).
    order = run_order(10, 7, query, in_a_row=False)
    assert [sorted(order[i : i + 10]) for i in range(0, 70, 10)] == [list(range(10))] * 7
    before: dict[int, Counter] = {k: Counter() for k in range(10)}
    for a, b in itertools.pairwise(order):
        before[b][a] += 1
    assert all(max(c.values()) <= 3 for c in before.values())
