"""The estimators and tests behind every comparison: Hodges–Lehmann shifts of paired
log-ratios with the inversion of their own signed-rank test, distribution-free intervals of a
median, the smallest p a sample can attain, Holm's adjustment and the family that can decide,
Wilson intervals of clustered success. Functions of arrays; the tables are
:mod:`study.stats.comparisons`'.
"""

from __future__ import annotations

import functools
from typing import Literal, NamedTuple

import numpy as np
import numpy.typing as npt
from scipy import stats

IntervalKind = Literal["exact", "normal", "too few", "empty", "no data"]
"""What the interval of a ratio is (`ShiftEstimate`)."""


# A distribution-free 95 % interval of a median needs this many values: with n values the
# widest one, [min, max], covers the median with probability 1 - 2 / 2**n.
MIN_QUERIES_FOR_INTERVAL = 6


def effective_trials(successes: np.ndarray, runs: np.ndarray) -> float:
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


def wilson_interval(rate: float, n: float, confidence: float) -> tuple[float, float]:
    """Wilson's score interval of a rate over ``n`` (possibly effective, non-whole) trials."""
    z = stats.norm.ppf(0.5 + confidence / 2)
    centre = (rate + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z * np.sqrt(rate * (1 - rate) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    return float(centre - half), float(centre + half)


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
    return exp_centre(log_ratios(a, b), confidence)


def exp_centre(d: np.ndarray, confidence: float) -> ShiftEstimate:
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
    """The smallest p-value the signed-rank test (`signed_rank_p`) could give paired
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
    return signed_rank_p(np.abs(d))


def sign_test_min_p(n_differing: int) -> float:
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


def signed_rank_p(d: np.ndarray) -> float:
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
    and the interval that inverts the signed-rank test (`signed_rank_p`): the hull of the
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
