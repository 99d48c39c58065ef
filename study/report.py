"""The study's reports: Table II against the paper, the paper's claims checked, statistics.

Every number here comes from a results folder written by ``study run`` (its ``runs.parquet``
and ``paths.parquet``); nothing runs a planner. Statistics are per query (the median of a
query's solved runs): a deterministic planner's repeated runs are timing samples of one query,
never independent observations (:mod:`study.stats`).

* :func:`table2` — the paper's Table II for its three maps, on the paper's own query: search
  time, searched nodes and path length of traditional A* and the improved hybrid A*, with the
  paper's values beside ours, the reductions in percent beside the paper's, and the minimum
  clearance the paper describes but does not tabulate.
* :func:`paper_claims` — each claim of the paper, what we measured (medians over all queries
  with bootstrap intervals) and whether it holds: a claim of a difference holds on a map when
  the paired test finds it (Holm-adjusted Wilcoxon p below α) *and* it is larger than the
  practical threshold, in the claimed direction.
* :func:`write_report` — ``report.md`` and a self-contained ``report.html`` for any experiment;
  for the paper experiment also Table II, the claims and the paper's figures.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from maps.grid import GridMap
from study import figures, stats
from study.benchmark import load_run_map
from study.document import Document
from study.paper import CLAIMED_NODE_REDUCTION_PCT, CLAIMED_TIME_REDUCTION_PCT, TABLE_II
from study.storage import ResultStore

TRADITIONAL = "astar"
IMPROVED = "improved-hybrid-astar"
UNSMOOTHED = "hybrid-no-smoothing"
PAPER_QUERY = "paper"
# The improved method with one component switched off (configurations of the paper experiment).
ABLATIONS = {
    "hybrid-no-bidirectional": "without bidirectional search",
    "hybrid-no-jps": "without JPS",
    "hybrid-no-safety": "without the security matrix",
    "hybrid-no-smoothing": "without the spline",
}
# Metrics of which more is better (all others: less is better).
HIGHER_IS_BETTER = frozenset(
    {"min_clearance_cells", "mean_clearance_cells", "min_clearance_m", "mean_clearance_m"}
)
# The metrics each report summarises, with the words used for them.
REPORT_METRICS = {
    "search_time_s": "search time (s, the planner's own timer)",
    "ompl_time_s": "OMPL time (s, with the framework's overhead)",
    "expanded_nodes": "searched nodes",
    "length_cells": "path length (cells)",
    "min_clearance_cells": "minimum clearance (cells)",
    "unsafe_fraction": "share of the path inside the safety distance",
    "unsafe_samples": "path samples (0.1 cell apart) inside the safety distance",
    "safety_cost": "safety cost (the paper's m·d summed over entered cells)",
    "total_turning_rad": "total turning (rad)",
    "max_curvature": "maximum curvature (1/cell)",
}


class ResultsError(ValueError):
    """A folder that is not a complete ``study run`` results folder."""


def load_results(folder: str | Path) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """``runs``, ``paths`` and the manifest of a results folder (written by ``study run``).

    ``runs`` gains ``unsafe_fraction``: the share of a path's samples inside the safety
    distance (``unsafe_samples / samples``), comparable between paths of different lengths.
    """
    store = ResultStore(folder)
    manifest_path = store.root / "manifest.json"
    if not manifest_path.exists():
        raise ResultsError(f"{manifest_path}: not found; is {folder} a `study run` folder?")
    manifest = json.loads(manifest_path.read_text())
    # The committed units themselves, not runs.parquet: that is rewritten only at a run's end.
    runs, paths = store.read_runs(), store.read_paths()
    if runs.empty:
        raise ResultsError(f"{folder}: no committed runs to report on")
    runs["unsafe_fraction"] = runs["unsafe_samples"].astype(float) / runs["samples"].astype(float)
    return runs, paths, manifest


def _median(runs: pd.DataFrame, map_name: str, config: str, metric: str) -> float:
    rows = runs[
        (runs["map"] == map_name)
        & (runs["query_id"] == PAPER_QUERY)
        & (runs["planner_config"] == config)
        & runs["solved"]
    ]
    return float(rows[metric].astype(float).median()) if len(rows) else math.nan


def _reduction_pct(before: float, after: float) -> float:
    return 100.0 * (1.0 - after / before) if before else math.nan


def table2(runs: pd.DataFrame) -> pd.DataFrame:
    """Table II on the paper's query of each paper map, ours beside the paper's.

    Times are in milliseconds (the paper's seconds × 1000): ours are the search's own timer,
    the median over the runs of the query. Lengths are in cells. The last two columns give the
    node reduction over *all* queries of the map (median per query, bootstrap 95 % interval).
    """
    rows = []
    for paper, claimed_time, claimed_nodes in zip(
        TABLE_II, CLAIMED_TIME_REDUCTION_PCT, CLAIMED_NODE_REDUCTION_PCT, strict=True
    ):
        m = paper.map_name
        ours = {
            (config, metric): _median(runs, m, config, metric)
            for config in (TRADITIONAL, IMPROVED)
            for metric in (
                "search_time_s",
                "smoothing_time_s",
                "expanded_nodes",
                "length_cells",
                "min_clearance_cells",
            )
        }
        everywhere = stats.reduction(runs, "expanded_nodes", TRADITIONAL, IMPROVED, map=m)
        rows.append(
            {
                "map": m,
                "A* time ms": 1e3 * ours[TRADITIONAL, "search_time_s"],
                "paper A* time ms": 1e3 * paper.time_s[0],
                "hybrid time ms": 1e3 * ours[IMPROVED, "search_time_s"],
                "paper hybrid time ms": 1e3 * paper.time_s[1],
                # The paper's times are its method's whole; ours with the spline as well.
                "hybrid search + smoothing ms": 1e3
                * (ours[IMPROVED, "search_time_s"] + ours[IMPROVED, "smoothing_time_s"]),
                "time reduction %": _reduction_pct(
                    ours[TRADITIONAL, "search_time_s"], ours[IMPROVED, "search_time_s"]
                ),
                "paper time reduction %": float(claimed_time),
                "A* nodes": ours[TRADITIONAL, "expanded_nodes"],
                "paper A* nodes": paper.nodes[0],
                "hybrid nodes": ours[IMPROVED, "expanded_nodes"],
                "paper hybrid nodes": paper.nodes[1],
                "node reduction %": _reduction_pct(
                    ours[TRADITIONAL, "expanded_nodes"], ours[IMPROVED, "expanded_nodes"]
                ),
                "paper node reduction %": float(claimed_nodes),
                "A* length": ours[TRADITIONAL, "length_cells"],
                "paper A* length": paper.length[0],
                "hybrid length": ours[IMPROVED, "length_cells"],
                "paper hybrid length": paper.length[1],
                "A* min clearance": ours[TRADITIONAL, "min_clearance_cells"],
                "hybrid min clearance": ours[IMPROVED, "min_clearance_cells"],
                "node reduction % all queries": everywhere.percent,
                "node reduction % all queries low": everywhere.low,
                "node reduction % all queries high": everywhere.high,
                "queries": everywhere.n,
            }
        )
    return pd.DataFrame(rows)


# The readable Table II: heading, our column, the paper's column, digits.
_TABLE2_PAIRS = (
    ("search time ms, A* (paper)", "A* time ms", "paper A* time ms", 3),
    ("search time ms, hybrid (paper)", "hybrid time ms", "paper hybrid time ms", 3),
    ("time reduction % (paper)", "time reduction %", "paper time reduction %", 0),
    ("nodes, A* (paper)", "A* nodes", "paper A* nodes", 0),
    ("nodes, hybrid (paper)", "hybrid nodes", "paper hybrid nodes", 0),
    ("node reduction % (paper)", "node reduction %", "paper node reduction %", 0),
    ("length, A* (paper)", "A* length", "paper A* length", 2),
    ("length, hybrid (paper)", "hybrid length", "paper hybrid length", 2),
)


def table2_markdown(table: pd.DataFrame) -> pd.DataFrame:
    """Table II for reading: ours and the paper's side by side in one cell each."""
    out = pd.DataFrame({"map": table["map"]})
    for heading, ours, paper, digits in _TABLE2_PAIRS:
        out[heading] = [
            f"{a:.{digits}f} ({b:.{digits}f})" if not math.isnan(a) else "—"
            for a, b in zip(table[ours], table[paper], strict=True)
        ]
    out["hybrid search + smoothing ms"] = [
        f"{v:.3f}" for v in table["hybrid search + smoothing ms"]
    ]
    out["min clearance, A* / hybrid"] = [
        f"{a:.2f} / {b:.2f}"
        for a, b in zip(table["A* min clearance"], table["hybrid min clearance"], strict=True)
    ]
    out["node reduction %, all queries (95 % CI)"] = [
        f"{p:.0f} ({lo:.0f}–{hi:.0f}), n = {n}"
        for p, lo, hi, n in zip(
            table["node reduction % all queries"],
            table["node reduction % all queries low"],
            table["node reduction % all queries high"],
            table["queries"],
            strict=True,
        )
    ]
    return out


@dataclass(frozen=True)
class Rule:
    """When a difference counts (asv's rule): significant at ``alpha`` after Holm's correction
    *and* a median ratio beyond ``1 + threshold`` (or below its inverse)."""

    alpha: float = 0.01
    threshold: float = 0.05


@dataclass(frozen=True)
class ClaimCheck:
    """One of the paper's claims, what we measured, and the verdict."""

    claim: str
    measured: list[str]
    verdict: str


def _pair(runs: pd.DataFrame, metric: str, map_name: str, lower_is_better: bool) -> pd.Series:
    comparison = stats.compare(
        runs,
        metric,
        map=map_name,
        planners=[TRADITIONAL, IMPROVED],
        lower_is_better=lower_is_better,
    )
    return comparison.pairs.iloc[0]


def _verdict(hits: Sequence[bool], decidable: Sequence[bool] = ()) -> str:
    if all(hits):
        return "holds"
    if not all(decidable):
        return "inconclusive: too few queries for the test to reach α on some map"
    return "holds in part" if any(hits) else "does not hold"


def _decidable(n: int, alpha: float = 0.01) -> bool:
    """Whether ``n`` paired queries can reach ``p < alpha`` at all: the smallest two-sided
    Wilcoxon p-value of ``n`` pairs is ``2 / 2**n`` (every difference of one sign)."""
    return n > 0 and 2.0 / 2.0**n < alpha


def _difference_claim(
    runs: pd.DataFrame,
    claim: str,
    metric: str,
    *,
    want: str,
    lower_is_better: bool = True,
    claimed_pct: Sequence[int] | None = None,
    claimed_difference: float | None = None,
    rule: Rule = Rule(),
) -> ClaimCheck:
    """Check a claimed difference on each paper map: its direction (paired Wilcoxon, Holm
    across the maps, beyond the practical threshold) and, where the paper gives one, its size
    (the claimed percentage inside our 95 % interval; a claimed difference in the metric's
    units reached by the median per-query difference)."""
    maps = [paper.map_name for paper in TABLE_II]
    rows = [_pair(runs, metric, m, lower_is_better) for m in maps]
    p_maps = stats.holm([row["p_raw"] for row in rows])
    measured, hits, sized, decidable = [], [], [], []
    for i, (map_name, row) in enumerate(zip(maps, rows, strict=True)):
        found = stats.verdict(
            p_maps[i],
            row["ratio"],
            alpha=rule.alpha,
            threshold=rule.threshold,
            lower_is_better=lower_is_better,
        )
        red = stats.reduction(runs, metric, TRADITIONAL, IMPROVED, map=map_name)
        text = (
            f"{map_name}: A* {row['median_a']:.4g}, hybrid {row['median_b']:.4g} (median per "
            f"query, n = {row['n']}); reduction {red.percent:.0f} % (95 % CI {red.low:.0f} to "
            f"{red.high:.0f})"
        )
        if claimed_pct is not None:
            inside = red.low <= claimed_pct[i] <= red.high
            sized.append(inside)
            text += f"; the paper: {claimed_pct[i]} % ({'inside' if inside else 'outside'} it)"
        if claimed_difference is not None:
            difference = _median_difference(runs, metric, map_name)
            sized.append(difference >= claimed_difference / 2)
            text += f"; median difference {difference:+.2f}"
        measured.append(
            f"{text}; p = {p_maps[i]:.2g} (Holm over the three maps), paired dominance "
            f"{row['effect_size']:+.2f}: {found}"
        )
        hits.append(found == want)
        decidable.append(_decidable(int(row["n"]), rule.alpha))
    verdict = _verdict(hits, decidable)
    if verdict == "holds" and not all(sized):
        off = ", ".join(m for m, ok in zip(maps, sized, strict=True) if not ok)
        verdict = f"holds in direction; not in size on {off}"
    return ClaimCheck(claim, measured, verdict)


def _per_query_pairs(runs: pd.DataFrame, metric: str, map_name: str, other: str) -> pd.DataFrame:
    """Per-query values of A* and ``other`` on one map, the queries both solved."""
    table = stats.per_query(runs[runs["map"] == map_name], metric)
    wide = table.pivot(index="query_id", columns="planner_config", values=metric)
    return wide[[TRADITIONAL, other]].dropna()


def _median_difference(runs: pd.DataFrame, metric: str, map_name: str) -> float:
    """The median over queries of the hybrid's value minus A*'s (per-query medians)."""
    both = _per_query_pairs(runs, metric, map_name, IMPROVED)
    return float((both[IMPROVED] - both[TRADITIONAL]).median()) if len(both) else math.nan


def paper_claims(runs: pd.DataFrame, rule: Rule = Rule()) -> list[ClaimCheck]:
    """The paper's claims about its method against traditional A*, checked on every query."""
    checks = [
        _difference_claim(
            runs,
            "Search time is reduced by 67 %, 77 % and 95 % on the 10×10, 20×20 and 50×50 maps "
            "(abstract, Table II).",
            "search_time_s",
            want="better",
            claimed_pct=CLAIMED_TIME_REDUCTION_PCT,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The number of search nodes is reduced by 80 %, 76 % and 95 % (abstract, Table II).",
            "expanded_nodes",
            want="better",
            claimed_pct=CLAIMED_NODE_REDUCTION_PCT,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The distance between the robot and the obstacles is increased, by about one grid "
            "cell (abstract, §III.B): the minimum clearance of the path.",
            "min_clearance_cells",
            want="better",
            lower_is_better=False,
            claimed_difference=1.0,
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The path keeps the safety distance (one cell) from obstacles: the share of the "
            "path (samples 0.1 cell apart) inside it.",
            "unsafe_fraction",
            want="better",
            rule=rule,
        ),
        _difference_claim(
            runs,
            "The path is smoother (§III.B, conclusion): the total turning along the path (the "
            "sum of absolute heading changes, which compares a polyline with a curve; peak "
            "curvature does not, a polyline's corner having none).",
            "total_turning_rad",
            want="better",
            rule=rule,
        ),
        _difference_claim(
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
    measured, hits = [], []
    for paper in TABLE_II:
        both = _per_query_pairs(runs, "length_cells", paper.map_name, searched)
        optimal = np.isclose(both[searched], both[TRADITIONAL], rtol=1e-9, atol=1e-9)
        measured.append(
            f"{paper.map_name}: the cell path of `{searched}` is as short as A*'s (the "
            f"optimum) on {int(optimal.sum())} of {len(both)} queries"
        )
        hits.append(bool(optimal.all()) and len(both) > 0)
    checks.append(
        ClaimCheck(
            "The method finds an optimum path while ensuring safety (§III.B).",
            measured,
            _verdict(hits),
        )
    )
    return checks


def ablation_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Each component's contribution: the median per-query ratio ablation / full method."""
    rows = []
    present = set(runs["planner_config"])
    for map_name in sorted(set(runs["map"]) & {p.map_name for p in TABLE_II}):
        for config, label in ABLATIONS.items():
            if config not in present or IMPROVED not in present:
                continue
            row = {"map": map_name, "configuration": config, "component": label}
            for metric in (
                "expanded_nodes",
                "search_time_s",
                "min_clearance_cells",
                "length_cells",
            ):
                pair = stats.compare(
                    runs, metric, map=map_name, planners=[IMPROVED, config]
                ).pairs.iloc[0]
                row[f"{metric} ratio"] = pair["ratio"]
            rows.append(row)
    return pd.DataFrame(rows)


def family_view(runs: pd.DataFrame) -> pd.DataFrame:
    """Runs grouped by map family: the family stands in the ``map`` column, and query ids are
    made unique across the family's maps, so that statistics pool the family's queries."""
    return runs.assign(map=runs["map_family"], query_id=runs["map"] + "/" + runs["query_id"])


def summary_table(runs: pd.DataFrame, metrics: Sequence[str]) -> pd.DataFrame:
    """Median [IQR] with the bootstrap 95 % interval, per map and planner configuration."""
    summary = stats.summarize(runs, metrics, by=("map", "planner_config"))
    summary = summary[summary["n"] > 0]
    text = [
        f"{m:.4g} [{q1:.4g}, {q3:.4g}] (CI {lo:.4g}–{hi:.4g})"
        for m, q1, q3, lo, hi in zip(
            summary["median"],
            summary["q1"],
            summary["q3"],
            summary["ci_low"],
            summary["ci_high"],
            strict=True,
        )
    ]
    summary = summary.assign(value=text)
    wide = summary.pivot_table(
        index=["map", "planner_config"], columns="metric", values="value", aggfunc="first"
    )
    return wide[[m for m in metrics if m in wide.columns]].reset_index()


def success_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Success rates per map and configuration with Wilson 95 % intervals (per run)."""
    table = stats.success_rate(runs, by=("map", "planner_config"))
    return table.assign(
        success=[
            f"{s}/{t} = {r:.0%} (CI {lo:.0%}–{hi:.0%})"
            for s, t, r, lo, hi in zip(
                table["successes"],
                table["trials"],
                table["rate"],
                table["ci_low"],
                table["ci_high"],
                strict=True,
            )
        ]
    )[["map", "planner_config", "success"]]


def comparison_table(
    runs: pd.DataFrame, metric: str, reference: str, rule: Rule = Rule()
) -> pd.DataFrame:
    """Every configuration against ``reference`` on ``metric``, per map: many-to-one paired
    tests, Holm-corrected over those pairs, with Friedman's test across all of them."""
    frames = []
    lower = metric not in HIGHER_IS_BETTER
    for map_name in sorted(set(runs["map"])):
        sub = runs[runs["map"] == map_name]
        if reference not in set(sub["planner_config"]) or sub[metric].notna().sum() == 0:
            continue
        with_values = sorted(c for c, g in sub.groupby("planner_config") if g[metric].notna().any())
        if reference not in with_values or len(with_values) < 2:
            continue
        result = stats.compare(
            sub,
            metric,
            planners=with_values,
            lower_is_better=lower,
            against=reference,
            alpha=rule.alpha,
            threshold=rule.threshold,
        )
        pairs = result.pairs
        frames.append(
            pairs.assign(map=map_name, friedman_p=result.friedman_p)[
                ["map", *(c for c in stats.PAIR_COLUMNS if c != "p_raw"), "friedman_p"]
            ]
        )
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def run_map(runs: pd.DataFrame, map_name: str) -> GridMap:
    """The grid a map's runs were planned on (loader options and resampling from the rows)."""
    row = runs[runs["map"] == map_name].iloc[0]
    return load_run_map(map_name, json.loads(row["map_options"]), float(row["resolution_m"]))


def first_path(paths: pd.DataFrame, map_name: str, query_id: str, config: str) -> pd.Series | None:
    """The first run's path record of ``config`` on a query (``None`` if it is not there)."""
    rows = paths[
        (paths["map"] == map_name)
        & (paths["query_id"] == query_id)
        & (paths["planner_config"] == config)
    ]
    return rows.iloc[0] if len(rows) else None


def _paper_figures(runs: pd.DataFrame, paths: pd.DataFrame) -> list[tuple]:
    """The paper's figures from our results: (name, caption, figure) for each one drawn."""
    out = []
    show_map = "paper-20x20"
    grid = run_map(runs, show_map)
    for name, config, title in (
        ("fig1", TRADITIONAL, "Traditional A*"),
        ("fig2", "bidirectional-jps-first-meeting", "A* with JPS and bidirectional search"),
    ):
        record = first_path(paths, show_map, PAPER_QUERY, config)
        if record is not None:
            caption = f"Fig. {name[3:]}: {title} on {show_map}, searched nodes in pink"
            out.append((name, caption, figures.search_figure(grid, record, title=title)))
    for name, config, title in (
        ("fig3", TRADITIONAL, "Traditional A*: unsafe nodes X"),
        ("fig4", "safe-astar-paper", "A* with the security weight square matrix"),
    ):
        record = first_path(paths, show_map, PAPER_QUERY, config)
        if record is not None:
            caption = f"Fig. {name[3:]}: {title} on {show_map} (safety distance 1 cell)"
            out.append((name, caption, figures.safety_figure(grid, record, title=title)))
    for name, paper in zip(("fig7", "fig8", "fig9"), TABLE_II, strict=True):
        left = first_path(paths, paper.map_name, PAPER_QUERY, TRADITIONAL)
        right = first_path(paths, paper.map_name, PAPER_QUERY, IMPROVED)
        if left is not None and right is not None:
            fig = figures.comparison_figure(
                run_map(runs, paper.map_name),
                left,
                right,
                titles=("(a) traditional A*", "(b) improved hybrid A*"),
            )
            caption = (
                f"Fig. {name[3:]}: {paper.map_name}, traditional A* against the improved hybrid A*"
            )
            out.append((name, caption, fig))
    if {IMPROVED, *ABLATIONS} <= set(runs["planner_config"]):
        fig = figures.ablation_figure(runs, full=IMPROVED, ablations=ABLATIONS)
        out.append(
            (
                "ablation",
                "Each component's contribution: ablation / full method, median per query "
                "with its 95 % CI",
                fig,
            )
        )
    return out


def _distribution_figures(runs: pd.DataFrame) -> list[tuple]:
    out = []
    for metric in ("search_time_s", "ompl_time_s", "expanded_nodes", "length_cells"):
        if runs[metric].notna().any():
            words = REPORT_METRICS[metric]
            out.append(
                (
                    f"ecdf-{metric}",
                    f"ECDF of {words} over queries",
                    figures.ecdf_figure(runs, metric),
                )
            )
            out.append(
                (
                    f"box-{metric}",
                    f"Box plot of {words} over queries",
                    figures.box_figure(runs, metric),
                )
            )
    return out


def _indoor_figures(runs: pd.DataFrame, paths: pd.DataFrame) -> list[tuple]:
    """Each planner's path on each map of a building family (the first query of each map)."""
    out = []
    for map_name in sorted(set(runs.loc[runs["map_family"].isin(("ros", "rmf")), "map"])):
        query = sorted(set(paths.loc[paths["map"] == map_name, "query_id"]))[0]
        records = paths[(paths["map"] == map_name) & (paths["query_id"] == query)]
        title = f"{map_name}, query {query}: every planner's path"
        fig = figures.paths_figure(run_map(runs, map_name), records, title=title)
        out.append((f"paths-{map_name}", title, fig))
    return out


def _grouping(runs: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Per map for a handful of maps; per map family (queries pooled) beyond that."""
    if runs["map"].nunique() <= 6:
        return runs, "map"
    return family_view(runs), "map family"


def _provenance_bullets(manifest: dict, runs: pd.DataFrame) -> list[str]:
    prov = manifest.get("provenance", {})
    counts = manifest.get("counts", {})
    dirty = " (with uncommitted changes)" if prov.get("dirty") else ""
    return [
        f"Experiment `{manifest['experiment']['name']}` from `{manifest['experiment']['file']}` "
        f"(SHA-256 `{manifest['experiment']['sha256'][:16]}…`), narrowing "
        f"{manifest.get('narrowing')}",
        f"{runs['unit_key'].nunique()} units ((map, query) pairs), {len(runs)} runs, "
        f"{runs['planner_config'].nunique()} planner configurations; "
        f"{counts.get('units_failed', 0)} units failed",
        f"Code `{prov.get('commit', 'unknown')[:12]}`{dirty}, OMPL {prov.get('ompl_version')}, "
        f"numpy {prov.get('numpy_version')}, numba {prov.get('numba_version')}, Python "
        f"{prov.get('python_version')}",
        f"Machine `{prov.get('host')}`: {prov.get('cpu')}, {prov.get('cpu_count')} CPUs; engine: "
        f"{manifest.get('engine')}; run {manifest.get('started_at')} to "
        f"{manifest.get('finished_at')}",
    ]


def write_report(
    folder: str | Path, out: str | Path | None = None, rule: Rule = Rule()
) -> list[Path]:
    """Write ``report.md``, ``report.html`` and ``figures/`` for a results folder.

    For results of the paper's maps it also writes ``table2.csv`` and ``table2.md`` and the
    paper's figures (``fig1`` … ``fig9``, PNG and PDF). Returns every file written.
    """
    runs, paths, manifest = load_results(folder)
    out = Path(out or folder)
    figure_dir = out / "figures"
    written: list[Path] = []
    doc = Document(f"{manifest['experiment']['name']}: results")
    if not manifest.get("complete"):
        doc.paragraph(
            "**Incomplete results**: the run was interrupted, is still going, or had units "
            "that failed twice; the statistics below cover the committed units only."
        )
    doc.heading("Provenance")
    doc.bullets(_provenance_bullets(manifest, runs))
    if manifest.get("failures"):
        doc.heading("Failed units (no rows in the results)")
        doc.bullets([f"`{f['benchmark']}`: {f['error']}" for f in manifest["failures"]])
    doc.paragraph(
        "Statistics are per query: a query's value is the median of its solved runs. The grid "
        "planners are deterministic, so their repeated runs are timing samples of one query, "
        "never independent observations; the sampling planners' runs are independent samplings "
        "of it. Intervals are bootstrap 95 % intervals of the median over queries (success: "
        "Wilson intervals over runs). Two planners are called different only when the paired "
        f"Wilcoxon test gives p < {rule.alpha:g} after Holm's correction (over the three maps "
        "of a claim; over the pairs of a table) and the median ratio is beyond "
        f"{100 * rule.threshold:g} %. 'Paired dominance' is "
        "the share of queries on which the second planner's value is larger minus the share "
        "on which it is smaller."
    )
    drawn: list[tuple] = []
    paper_maps = {p.map_name for p in TABLE_II}
    if paper_maps <= set(runs["map"]) and {TRADITIONAL, IMPROVED} <= set(runs["planner_config"]):
        table = table2(runs)
        out.mkdir(parents=True, exist_ok=True)
        table.to_csv(out / "table2.csv", index=False)
        pretty = table2_markdown(table)
        table_doc = Document("Table II, regenerated")
        table_doc.paragraph(
            "Ours on the reconstructed maps and the paper's query, the paper's value in "
            "parentheses; times are the search's own timer in ms, median over the query's runs."
        )
        table_doc.table(pretty)
        (out / "table2.md").write_text(table_doc.markdown())
        written += [out / "table2.csv", out / "table2.md"]
        doc.heading("Table II")
        doc.paragraph(
            "The paper's query on each map; ours first, the paper's in parentheses. Times: the "
            "search's own timer in ms (the paper's MATLAB times in s × 1000). The last column "
            "pools every query of the map."
        )
        doc.table(pretty)
        doc.heading("The paper's claims")
        for check in paper_claims(runs, rule):
            doc.paragraph(f"**{check.verdict}** — {check.claim}")
            doc.bullets(check.measured)
        ablations = ablation_table(runs)
        if len(ablations):
            doc.heading("Ablation: each component's contribution")
            doc.paragraph(
                "Median per-query ratio of the method without one component to the full "
                "method (above 1: the component reduces the metric)."
            )
            doc.table(ablations)
        drawn += _paper_figures(runs, paths)
    grouped, unit = _grouping(runs)
    doc.heading(f"Success per {unit}")
    doc.table(success_table(grouped))
    doc.heading(f"Metrics per {unit} and planner")
    doc.paragraph("Median [IQR] (bootstrap 95 % CI of the median) over queries.")
    metrics = [m for m in REPORT_METRICS if m in grouped.columns]
    doc.table(summary_table(grouped, metrics))
    if IMPROVED in set(runs["planner_config"]):
        for metric in ("ompl_time_s", "length_cells", "min_clearance_cells"):
            table = comparison_table(grouped, metric, IMPROVED, rule)
            if len(table):
                doc.heading(f"Every planner against {IMPROVED}: {REPORT_METRICS[metric]}")
                doc.table(table)
    drawn += _distribution_figures(grouped)
    drawn += _indoor_figures(runs, paths)
    doc.heading("Figures")
    for name, caption, fig in drawn:
        files = figures.save_figure(fig, figure_dir, name)
        written += files
        doc.figure(files[0], caption, relative_to=out)
    (out / "report.md").write_text(doc.markdown())
    (out / "report.html").write_text(doc.html())
    return [*written, out / "report.md", out / "report.html"]
