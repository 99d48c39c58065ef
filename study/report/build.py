"""The report as a pure function of results: tables and words from the numbers, figures as
functions that a writer draws (:mod:`study.report.write`).

Every number comes from a results folder written by ``study run`` (its runs and paths tables);
nothing runs a planner. Statistics are per query (the median of a query's solved runs): a
deterministic planner's repeated runs are timing samples of one query, never independent
observations (:mod:`study.stats`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import pandas as pd

from study import figures
from study.columns import REPORT_METRICS, words
from study.paper import IMPROVED, TABLE_II, TRADITIONAL
from study.paper.claims import paper_claims
from study.paper.figures import PAPER_FIGURES
from study.paper.tables import ablation_table, table2, table2_markdown
from study.report.document import Document
from study.report.tables import (
    comparison_table,
    family_view,
    success_comparison_table,
    success_table,
    summary_table,
)
from study.stats import Rule
from study.units import row_map


@dataclass
class Report:
    """A built report: the document and, where the results hold the paper's maps, Table II
    (its numbers, and the document of ``table2.md``)."""

    document: Document
    table2: pd.DataFrame | None = None
    table2_document: Document | None = None


def _distribution_figures(drawn: list[tuple], runs: pd.DataFrame) -> None:
    for metric in ("search_time_s", "ompl_time_s", "expanded_nodes", "length_cells"):
        if runs[metric].notna().any():
            what = words(metric)
            drawn.append(
                (
                    f"ecdf-{metric}",
                    f"ECDF of {what} over queries",
                    partial(figures.ecdf_figure, runs, metric),
                )
            )
            drawn.append(
                (
                    f"box-{metric}",
                    f"Box plot of {what} over queries",
                    partial(figures.box_figure, runs, metric),
                )
            )


def _indoor_figures(drawn: list[tuple], runs: pd.DataFrame, paths: pd.DataFrame) -> None:
    """Each planner's path on each map of a building family (the first query of each map)."""
    for map_name in sorted(set(runs.loc[runs["map_family"].isin(("ros", "rmf")), "map"])):
        query = sorted(set(paths.loc[paths["map"] == map_name, "query_id"]))[0]
        records = paths[(paths["map"] == map_name) & (paths["query_id"] == query)]
        title = f"{map_name}, query {query}: every planner's path"
        draw = partial(figures.paths_figure, row_map(runs, map_name), records, title=title)
        drawn.append((f"paths-{map_name}", title, draw))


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


def build_report(
    runs: pd.DataFrame, paths: pd.DataFrame, manifest: dict, rule: Rule = Rule()
) -> Report:
    """The report of a results folder's tables (:func:`study.results.load_results`).

    For results of the paper's maps it has Table II, the paper's claims, the ablation and the
    paper's figures; for every experiment, success rates, summaries, comparisons and the
    distributions. Nothing is drawn: figures are :class:`~study.report.document.FigureBlock`
    entries of the document.
    """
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
        "of it. A median's interval is the distribution-free 95 % interval over queries, or the "
        "range where there are too few queries for one (it says which); a ratio is the "
        "Hodges–Lehmann estimate of the per-query log-ratios with its interval, from the "
        "same Wilcoxon test that gives p, so the two never disagree (success: Wilson intervals "
        "over the effective number of trials). Each pair of planners is compared on the "
        "queries both solved. Two planners are called different only when the paired "
        f"Wilcoxon test gives p < {rule.alpha:g} after Holm's correction (over the three maps "
        "of a claim; over the pairs of a table) and the ratio is beyond "
        f"{100 * rule.threshold:g} %; 'inconclusive' where the queries were too few for the "
        "test to reach that p at all. 'Paired dominance' is "
        "the share of queries on which the second planner's value is larger minus the share "
        "on which it is smaller."
    )
    report = Report(doc)
    # (name, caption, drawer) of each figure, all shown at the end
    drawn: list[tuple] = []
    paper_maps = {p.map_name for p in TABLE_II}
    if paper_maps <= set(runs["map"]) and {TRADITIONAL, IMPROVED} <= set(runs["planner_config"]):
        report.table2 = table2(runs)
        doc.heading("Table II")
        doc.paragraph(
            "The paper's query on each map; ours first, the paper's in parentheses. Times: the "
            "search's own timer in ms (the paper's MATLAB times in s × 1000). The last column "
            "pools every query of the map."
        )
        readable = table2_markdown(report.table2)
        doc.table(readable)
        report.table2_document = Document("Table II, regenerated")
        report.table2_document.paragraph(
            "Ours on the reconstructed maps and the paper's query, the paper's value in "
            "parentheses; times are the search's own timer in ms, median over the query's runs."
        )
        report.table2_document.table(readable)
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
        for name, (plan, caption) in PAPER_FIGURES.items():
            draw = plan(runs, paths)
            if draw is not None:
                drawn.append((name, caption, draw))
    grouped, unit = _grouping(runs)
    doc.heading(f"Success per {unit}")
    doc.table(success_table(grouped))
    doc.heading(f"Metrics per {unit} and planner")
    doc.paragraph("Median [IQR] (95 % CI of the median, or the range) over queries.")
    doc.table(summary_table(grouped, [m for m in REPORT_METRICS if m in grouped.columns]))
    if IMPROVED in set(runs["planner_config"]):
        successes = success_comparison_table(grouped, IMPROVED, rule)
        if len(successes):
            doc.heading(f"Success against {IMPROVED}, query by query")
            doc.table(successes)
        for metric in ("ompl_time_s", "length_cells", "min_clearance_cells"):
            table = comparison_table(grouped, metric, IMPROVED, rule)
            if len(table):
                doc.heading(f"Every planner against {IMPROVED}: {words(metric)}")
                doc.table(table)
    _distribution_figures(drawn, grouped)
    _indoor_figures(drawn, runs, paths)
    doc.heading("Figures")
    for name, caption, draw in drawn:
        doc.figure(name, caption, draw)
    return report
