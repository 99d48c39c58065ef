"""Each claim of the paper about its method against traditional A*, decided as the paper
states it, on every query of each of its maps.

A claim is one of three kinds, and each kind is tested for what it asserts:

* **absolute** ("the path keeps the safety distance", "finds an optimum path"): a property
  of each path. On each map, on how many queries the path has it (with a Clopper–Pearson
  interval); the map "holds" where the share is at least :data:`NEARLY_EVERY`, "does not
  hold" where the interval's upper end is below it, and is inconclusive otherwise.
* **quantitative** ("reduced by 67 %", "by about one grid cell"): two verdicts, direction and
  size. The direction comes from one paired test against A* (Wilcoxon on the per-query
  log-ratios, Holm across the maps, beyond the practical threshold). The size is decided on
  the interval of the change over the map's queries: "reached" where the whole interval is
  at least the claimed size, "not reached" where the interval excludes it, "undecided" where
  it holds the claimed size.
* **directional** ("smoother", "longer"): the direction alone.

A claim holds when it holds on every map; "holds in part" names the maps where it does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from study import stats
from study.paper import (
    CLAIMED_NODE_REDUCTION_PCT,
    CLAIMED_TIME_REDUCTION_PCT,
    IMPROVED,
    PAPER_QUERY,
    TABLE_II,
    TRADITIONAL,
    UNSMOOTHED,
)
from study.report import human
from study.stats import Rule

# An absolute claim holds on a map when its paths have the property on at least this share of
# the map's queries ("nearly every query": one miss in twenty is allowed, two in twenty-one
# are not).
NEARLY_EVERY = 0.95
# "About one grid cell" is reached by a change of at least half a cell (what rounds to one).
ABOUT_ONE_CELL = 0.5
# Within this (cells) a clearance counts as at the safety distance, whatever rounding says.
CLEARANCE_EPS = 1e-9

HOLDS, NOT_HOLDS, UNDECIDED = "holds", "does not hold", "inconclusive"
REACHED, NOT_REACHED, SIZE_UNDECIDED = "reached", "not reached", "undecided"


@dataclass(frozen=True)
class ClaimCheck:
    """One of the paper's claims, what we measured, and the verdict.

    Attributes
    ----------
    claim : str
        The claim as the paper makes it, with its source.
    measured : list of str
        One line per map: the numbers it was decided on and the map's verdict.
    verdict : str
        The headline verdict; a reason, where there is one, follows ``": "``.
    metric : str
        The runs-table column the claim was decided on.
    candidate : str
        The configuration compared with traditional A*.
    kind : str
        ``"absolute"``, ``"quantitative"`` or ``"directional"``.
    cells : dict
        Map → what was measured there, in a few words (the claims table's cells): the share
        of queries with the property, or the change from A* with its 95 % interval.
    found : dict
        Map → the paired test's verdict of the candidate against A* ("better", "worse", "no
        difference" or "inconclusive"); empty for an absolute claim.
    """

    claim: str
    measured: list[str]
    verdict: str
    metric: str = ""
    candidate: str = IMPROVED
    kind: str = "directional"
    cells: dict[str, str] = field(default_factory=dict)
    found: dict[str, str] = field(default_factory=dict)


def across_maps(maps: Sequence[str], states: Sequence[str]) -> str:
    """A claim's verdict from its maps' ones (``"holds"``, ``"does not hold"`` or
    ``"inconclusive"`` each): it holds where it holds on every map, holds in part where on
    some, does not hold where on none and every map decided.

    >>> across_maps(["a", "b"], ["holds", "holds"])
    'holds'
    >>> across_maps(["a", "b", "c"], ["holds", "does not hold", "inconclusive"])
    'holds in part (on a; not on b; undecided on c)'
    >>> across_maps(["a", "b"], ["does not hold", "inconclusive"])
    'does not hold (not on a; undecided on b)'
    >>> across_maps(["a", "b"], ["inconclusive", "inconclusive"])
    'inconclusive: too few queries to decide on a, b'
    """
    held = [m for m, s in zip(maps, states, strict=True) if s == HOLDS]
    failed = [m for m, s in zip(maps, states, strict=True) if s == NOT_HOLDS]
    open_ = [m for m, s in zip(maps, states, strict=True) if s == UNDECIDED]
    if len(held) == len(maps):
        return HOLDS
    if not held:
        if open_ and failed:  # one map refutes a claim made for every map
            return f"{NOT_HOLDS} (not on {', '.join(failed)}; undecided on {', '.join(open_)})"
        if open_:
            return f"{UNDECIDED}: too few queries to decide on {', '.join(open_)}"
        return NOT_HOLDS
    parts = [f"on {', '.join(held)}"]
    if failed:
        parts.append(f"not on {', '.join(failed)}")
    if open_:
        parts.append(f"undecided on {', '.join(open_)}")
    return f"holds in part ({'; '.join(parts)})"


def sizes_across_maps(maps: Sequence[str], sizes: Sequence[str]) -> str:
    """The size half of a quantitative claim's verdict, from its maps' ones.

    >>> sizes_across_maps(["a", "b", "c"], ["not reached"] * 3)
    'not in size (reached on 0 of 3 maps)'
    >>> sizes_across_maps(["a", "b"], ["reached", "undecided"])
    'size undecided (reached on 1 of 2 maps, undecided on 1)'
    """
    reached = sum(s == REACHED for s in sizes)
    tally = f"reached on {reached} of {len(maps)} maps"
    if reached == len(maps):
        return f"in size ({tally})"
    undecided = sum(s == SIZE_UNDECIDED for s in sizes)
    if undecided:
        # which maps: their cells and the appendix say (the headline stays short)
        return f"size undecided ({tally}, undecided on {undecided})"
    return f"not in size ({tally})"


def _direction_state(found: str, want: str) -> str:
    if found == "inconclusive":
        return UNDECIDED
    return HOLDS if found == want else NOT_HOLDS


def _reached_where_held(size: str, direction: str) -> str:
    """A size "reached" only on a map where the direction holds: the size's 95 % interval is
    not the direction's test (α after Holm's factor), and a claimed reduction cannot be
    reached where its direction is undecided. "Not reached" stands either way."""
    return SIZE_UNDECIDED if size == REACHED and direction != HOLDS else size


def _size_state(kind: str, low: float, high: float, each: np.ndarray, claimed: float) -> str:
    """Reached where the interval ``[low, high]`` of the change is at least ``claimed``; not
    reached where it lies wholly below (both in the claim's direction, larger is more).

    An interval of kind "empty" (`stats.ShiftEstimate`: most queries do not change and the
    others change one way, so the test accepts no shift at all) decides nothing; there the
    per-query changes ``each`` do: the size is reached where every query reaches it, not
    reached where none does. "too few" (no interval at this confidence) and "no data" leave
    it undecided.
    """
    if kind == "empty" and each.size:
        low, high = float(each.min()), float(each.max())
    elif kind in ("too few", "empty", "no data"):
        return SIZE_UNDECIDED
    if low >= claimed:
        return REACHED
    if high < claimed:
        return NOT_REACHED
    return SIZE_UNDECIDED


def _pair(runs: pd.DataFrame, metric: str, map_name: str, lower_is_better: bool) -> pd.Series:
    comparison = stats.compare(
        runs,
        metric,
        map=map_name,
        planners=[TRADITIONAL, IMPROVED],
        lower_is_better=lower_is_better,
    )
    return comparison.pairs.iloc[0]


def _direction(
    runs: pd.DataFrame, metric: str, want: str, lower_is_better: bool, rule: Rule
) -> tuple[list[pd.Series], np.ndarray, list[str], list[str]]:
    """Per paper map: the pair of A* and the hybrid, its Holm p over the maps, its verdict
    and the map's direction state."""
    maps = [paper.map_name for paper in TABLE_II]
    rows = [_pair(runs, metric, m, lower_is_better) for m in maps]
    p_maps = stats.holm([row["p_raw"] for row in rows])
    # Whether each map's Holm p could reach alpha at all, given the other maps' p-values
    # (Holm steps down) and the smallest p its own differences allow (ties included).
    can_decide = stats.decidable_family(
        [row["p_raw"] for row in rows], [row["p_min"] for row in rows], rule.alpha
    )
    found = [
        stats.verdict(
            p_maps[i],
            row["ratio"],
            alpha=rule.alpha,
            threshold=rule.threshold,
            lower_is_better=lower_is_better,
            decidable=bool(can_decide[i]),
        )
        for i, row in enumerate(rows)
    ]
    return rows, p_maps, found, [_direction_state(f, want) for f in found]


def _median_line(metric: str, map_name: str, row: pd.Series) -> str:
    return (
        f"{map_name}: A* {human.metric_value(metric, row['median_a'])}, hybrid "
        f"{human.metric_value(metric, row['median_b'])} (medians over queries, n = {row['n']})"
    )


def _change_cell(runs: pd.DataFrame, metric: str, map_name: str) -> str:
    """The change from A* to the hybrid on one map: the Hodges–Lehmann estimate of the
    per-query ratio as a percentage, its 95 % interval and the queries."""
    red = stats.reduction(runs, metric, TRADITIONAL, IMPROVED, map=map_name)
    # as a change (the hybrid against A*, negative where it is lower): the reduction mirrored
    each = -np.array([red.range_high, red.range_low])
    spread = _spread(red.kind, -red.high, -red.low, each, human.percent)
    return f"{human.percent(-red.percent)} ({spread}), n = {red.n}"


def _signed(value: float) -> str:
    return f"{value:+.2f}"


def _spread(kind: str, low: float, high: float, each: np.ndarray, fmt) -> str:
    """The 95 % interval ``low to high`` in ``fmt``, or where the test gives none (its
    ``kind``, `stats.ShiftEstimate`: too few queries, or a test that accepts no shift) the
    range of the per-query values ``each``, said so."""
    if kind in ("too few", "empty") and each.size:
        return f"range {fmt(each.min())} to {fmt(each.max())}"
    if kind == "no data":
        return "no queries"
    return f"{fmt(low)} to {fmt(high)}"


def _spread_words(kind: str, spread: str) -> str:
    """`_spread`'s text for the appendix: what the interval is, or why there is none."""
    if kind == "too few":
        return f"no 95 % CI from so few queries, {spread}"
    if kind == "empty":
        return f"no 95 % CI: most queries unchanged, the rest one way, {spread}"
    return f"95 % CI {spread}"


def _reduction_spread(red: stats.Reduction) -> str:
    """`_spread_words` of a reduction in percent."""
    each = np.array([red.range_low, red.range_high])
    return _spread_words(red.kind, _spread(red.kind, red.low, red.high, each, human.percent))


def _test_words(p: float, row: pd.Series, found: str) -> str:
    return (
        f"p = {p:.2g} (Holm over the three maps), paired dominance "
        f"{row['effect_size']:+.2f}: {found}"
    )


def _directional_claim(
    runs: pd.DataFrame,
    claim: str,
    metric: str,
    *,
    want: str,
    lower_is_better: bool = True,
    rule: Rule = Rule(),
) -> ClaimCheck:
    """A claimed direction of change against A* on each paper map (one paired test)."""
    maps = [paper.map_name for paper in TABLE_II]
    rows, p_maps, found, states = _direction(runs, metric, want, lower_is_better, rule)
    measured = [
        f"{_median_line(metric, m, row)}; {_test_words(p_maps[i], row, found[i])}"
        for i, (m, row) in enumerate(zip(maps, rows, strict=True))
    ]
    cells = {m: _change_cell(runs, metric, m) for m in maps}
    verdict = across_maps(maps, states)
    tests = dict(zip(maps, found, strict=True))
    return ClaimCheck(
        claim, measured, verdict, metric, kind="directional", cells=cells, found=tests
    )


def _reduction_claim(
    runs: pd.DataFrame,
    claim: str,
    metric: str,
    claimed_pct: Sequence[int],
    rule: Rule = Rule(),
) -> ClaimCheck:
    """A claimed percentage reduction against A* per paper map: its direction (one paired
    test) and its size, reached where the whole interval of the reduction over the map's
    queries is at least the claimed one (less the practical threshold's share of it)."""
    maps = [paper.map_name for paper in TABLE_II]
    rows, p_maps, found, states = _direction(runs, metric, "better", True, rule)
    measured, sizes = [], []
    for i, (map_name, row) in enumerate(zip(maps, rows, strict=True)):
        red = stats.reduction(runs, metric, TRADITIONAL, IMPROVED, map=map_name)
        # the claimed ratio widened by the practical threshold, as a reduction in percent
        needed = 100.0 * (1.0 - (1.0 - claimed_pct[i] / 100.0) * (1.0 + rule.threshold))
        each = np.array([red.range_low, red.range_high])
        size = _reached_where_held(
            _size_state(red.kind, red.low, red.high, each, needed), states[i]
        )
        sizes.append(size)
        ours = _paper_query_reduction(runs, metric, map_name)
        measured.append(
            f"{_median_line(metric, map_name, row)}; a reduction of "
            f"{human.percent(red.percent)} over its queries (Hodges–Lehmann estimate of the "
            f"per-query ratio, {_reduction_spread(red)}; "
            f"{human.percent(ours)} on the paper's query), the paper's {claimed_pct[i]} %: "
            f"size {size}; {_test_words(p_maps[i], row, found[i])}"
        )
    cells = {m: _change_cell(runs, metric, m) for m in maps}
    verdict = _two_verdicts(across_maps(maps, states), sizes_across_maps(maps, sizes))
    tests = dict(zip(maps, found, strict=True))
    return ClaimCheck(
        claim, measured, verdict, metric, kind="quantitative", cells=cells, found=tests
    )


def _two_verdicts(direction: str, size: str) -> str:
    """A quantitative claim's headline: its direction's verdict and its size's, with the
    direction's maps (in brackets) after its verdict and its reason (after ``": "``) last.

    >>> _two_verdicts("holds in part (on a; not on b)", "not in size (reached on 0 of 2 maps)")
    'holds in part in direction (on a; not on b), not in size (reached on 0 of 2 maps)'
    """
    head, _, reason = direction.partition(": ")
    word, _, maps = head.partition(" (")
    where = f" ({maps}" if maps else ""
    return f"{word} in direction{where}, {size}" + (f": {reason}" if reason else "")


def _difference_size_claim(
    runs: pd.DataFrame,
    claim: str,
    metric: str,
    claimed: float,
    rule: Rule = Rule(),
) -> ClaimCheck:
    """A claimed increase of ``metric`` by about ``claimed`` (its units) per paper map: its
    direction (one paired test) and its size, from the Hodges–Lehmann estimate of the
    per-query differences (hybrid − A*) and its interval."""
    maps = [paper.map_name for paper in TABLE_II]
    rows, p_maps, found, states = _direction(runs, metric, "better", False, rule)
    measured, sizes, cells = [], [], {}
    for i, (map_name, row) in enumerate(zip(maps, rows, strict=True)):
        both = _per_query_pairs(runs, metric, map_name, IMPROVED)
        differences = (both[IMPROVED] - both[TRADITIONAL]).to_numpy()
        shift = stats.hodges_lehmann(differences)
        size = _reached_where_held(
            _size_state(shift.kind, shift.low, shift.high, differences, claimed), states[i]
        )
        sizes.append(size)
        gains = differences.max() if differences.size else math.nan
        spread = _spread(shift.kind, shift.low, shift.high, differences, _signed)
        cells[map_name] = f"{shift.estimate:+.2f} ({spread}), n = {differences.size}"
        measured.append(
            f"{_median_line(metric, map_name, row)}; a change of {shift.estimate:+.2f} "
            f"(Hodges–Lehmann estimate of the per-query differences, "
            f"{_spread_words(shift.kind, spread)}; largest gain "
            f"{gains:+.2f}), at least {claimed:g} needed: size "
            f"{size}; {_test_words(p_maps[i], row, found[i])}"
        )
    verdict = _two_verdicts(across_maps(maps, states), sizes_across_maps(maps, sizes))
    tests = dict(zip(maps, found, strict=True))
    return ClaimCheck(
        claim, measured, verdict, metric, kind="quantitative", cells=cells, found=tests
    )


def share_state(k: int, n: int) -> tuple[str, float, float]:
    """An absolute claim's state on a map whose paths have the property on ``k`` of ``n``
    queries, and the Clopper–Pearson 95 % interval of that share.

    >>> share_state(21, 21)[0], share_state(0, 21)[0], share_state(19, 21)[0]
    ('holds', 'does not hold', 'inconclusive')
    """
    if n == 0:
        return UNDECIDED, math.nan, math.nan
    ci = scipy_stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    if k / n >= NEARLY_EVERY:
        state = HOLDS
    elif ci.high < NEARLY_EVERY:
        state = NOT_HOLDS
    else:
        state = UNDECIDED
    return state, float(ci.low), float(ci.high)


def _absolute_claim(
    claim: str,
    metric: str,
    candidate: str,
    property_words: str,
    per_map: Sequence[tuple[str, np.ndarray, np.ndarray]],
) -> ClaimCheck:
    """An absolute claim from, per map, whether each query's path of ``candidate`` (and of
    A*, for comparison) has the property."""
    maps, states, measured, cells = [], [], [], {}
    for map_name, has, astar_has in per_map:
        k, n = int(has.sum()), has.size
        state, low, high = share_state(k, n)
        maps.append(map_name)
        states.append(state)
        share = human.percent(100 * k / n) if n else human.NO_VALUE
        cells[map_name] = f"{k} of {n} queries ({share})"
        measured.append(
            f"{map_name}: the path of `{candidate}` {property_words} on {k} of {n} queries "
            f"({share}, 95 % CI {human.percent(100 * low)} to {human.percent(100 * high)}; "
            f"A*'s on {int(astar_has.sum())} of {astar_has.size}): {state}"
        )
    verdict = across_maps(maps, states)
    return ClaimCheck(claim, measured, verdict, metric, candidate, "absolute", cells)


def _keeps_safety_distance(runs: pd.DataFrame) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Per paper map, whether each query's path keeps the unit's safety distance: its least
    clearance (exact, the start and goal cells left out) is at least that distance."""
    out = []
    for paper in TABLE_II:
        on_map = runs[runs["map"] == paper.map_name]
        clearance = _per_query_pairs(runs, "min_clearance_cells", paper.map_name, IMPROVED)
        distance = on_map.groupby("query_id")["safety_distance_cells"].max()
        needed = distance.reindex(clearance.index).to_numpy(dtype=float) - CLEARANCE_EPS
        out.append(
            (
                paper.map_name,
                clearance[IMPROVED].to_numpy() >= needed,
                clearance[TRADITIONAL].to_numpy() >= needed,
            )
        )
    return out


def _paper_query_reduction(runs: pd.DataFrame, metric: str, map_name: str) -> float:
    """100 · (1 - hybrid / A*) on the paper's own query: medians over its runs."""
    both = _per_query_pairs(runs, metric, map_name, IMPROVED)
    if PAPER_QUERY not in both.index:
        return math.nan
    before, after = both.loc[PAPER_QUERY, TRADITIONAL], both.loc[PAPER_QUERY, IMPROVED]
    return 100.0 * (1.0 - after / before) if before else math.nan


def _per_query_pairs(runs: pd.DataFrame, metric: str, map_name: str, other: str) -> pd.DataFrame:
    """Per-query values of A* and ``other`` on one map, the queries both solved."""
    table = stats.per_query(runs[runs["map"] == map_name], metric)
    wide = table.pivot(index="query_id", columns="planner_config", values=metric)
    return wide[[TRADITIONAL, other]].dropna()


def paper_claims(runs: pd.DataFrame, rule: Rule = Rule()) -> list[ClaimCheck]:
    """The paper's claims about its method against traditional A*, each decided as it is
    stated (module docstring), on every query of the paper's maps."""
    checks = [
        _reduction_claim(
            runs,
            "Search time is reduced by 67 %, 77 % and 95 % on the 10×10, 20×20 and 50×50 maps "
            "(abstract, Table II).",
            "search_time_s",
            CLAIMED_TIME_REDUCTION_PCT,
            rule,
        ),
        _reduction_claim(
            runs,
            "The number of search nodes is reduced by 80 %, 76 % and 95 % (abstract, Table II).",
            "expanded_nodes",
            CLAIMED_NODE_REDUCTION_PCT,
            rule,
        ),
        _difference_size_claim(
            runs,
            "The distance between the robot and the obstacles is increased, by about one grid "
            "cell (abstract, §III.B): the minimum clearance of the path, at least half a cell "
            "more than A*'s.",
            "min_clearance_cells",
            ABOUT_ONE_CELL,
            rule,
        ),
        _absolute_claim(
            "The path keeps the safety distance from obstacles (§II.C, §III.B): its least "
            "clearance, the start and goal cells left out, is at least the safety distance "
            f"(one cell), on at least {NEARLY_EVERY * 100:.0f} % of each map's queries.",
            "min_clearance_cells",
            IMPROVED,
            "keeps the safety distance",
            _keeps_safety_distance(runs),
        ),
        _directional_claim(
            runs,
            "The path is smoother (§III.B, conclusion): the total turning along the path (the "
            "sum of absolute heading changes, the same for a curve whatever its vertices; the "
            "maximum curvature is in the report's tables).",
            "total_turning_rad",
            want="better",
            rule=rule,
        ),
        _directional_claim(
            runs,
            "The path is longer than traditional A*'s (Table II, §III.B).",
            "length_cells",
            want="worse",
            rule=rule,
        ),
    ]
    # Optimality is a property of the search's cell path; the spline changes the length by
    # itself, so the unsmoothed configuration answers where the experiment has it.
    searched = UNSMOOTHED if UNSMOOTHED in set(runs["planner_config"]) else IMPROVED
    optimal = []
    for paper in TABLE_II:
        both = _per_query_pairs(runs, "length_cells", paper.map_name, searched)
        shortest = np.isclose(both[searched], both[TRADITIONAL], rtol=1e-9, atol=1e-9)
        optimal.append((paper.map_name, shortest, np.ones(len(both), bool)))
    checks.append(
        _absolute_claim(
            "The method finds an optimum path while ensuring safety (§III.B): its cell path "
            f"is as short as A*'s (the optimum) on at least {NEARLY_EVERY * 100:.0f} % of each "
            "map's queries.",
            "length_cells",
            searched,
            "is as short as A*'s",
            optimal,
        )
    )
    return checks
