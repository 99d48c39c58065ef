"""The report as a pure function of results: tables and words from the numbers, figures as
functions that a writer draws (:mod:`study.report.write`).

Every number comes from a results folder written by ``study run`` (its runs and paths tables,
and the database's progress table); nothing runs a planner. Statistics are per query (the
median of a query's solved runs): a deterministic planner's repeated runs are timing samples
of one query, never independent observations (:mod:`study.stats`).

The first screen answers the study's questions: the paper's claims one line each, Table II
beside the paper's, and the figures (time against path quality per map, the anytime planners'
convergence, the ablation). Everything else — full tables, every comparison, the distribution
and path figures — is in the appendix's collapsible sections and in CSV files beside the
report. Every sentence of interpretation is made here from the numbers it states.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import pandas as pd

from study import figures, stats
from study.columns import BUDGETS_MS, REPORT_METRICS, label, length_at, words
from study.figures import interactive
from study.figures.convergence import convergence_curves
from study.figures.pareto import QUALITY_METRICS, TIME_METRIC, pareto_points
from study.figures.style import budget_bound, configurations, planner_styles
from study.paper import IMPROVED, TABLE_II, TRADITIONAL
from study.paper.claims import NEARLY_EVERY, paper_claims
from study.paper.figures import PAPER_FIGURES
from study.paper.tables import ablation_table, table2, table2_markdown
from study.report import human
from study.report.document import Document
from study.report.notmeasured import checker_handicap, grid_time_parts, not_measured
from study.report.robot import recommendation, robot_frame, robot_of, robot_table
from study.report.smoothers import smoother_frame, smoother_groups, smoother_table, smoother_words
from study.report.tables import (
    comparison_frame,
    comparison_table,
    family_view,
    map_order,
    pairwise_frame,
    resolutions,
    success_comparison_table,
    success_frame,
    success_overview,
    success_table,
    summary_frame,
    summary_table,
    time_table,
)
from study.stats import Rule
from study.units import row_map

# The metrics compared pair by pair in the CSV files (every pair of configurations, per map;
# on time, the pairs of configurations whose time is a time to solution).
PAIRWISE_METRICS = ("ompl_time_s", "length_cells", "min_clearance_cells")

_NO_PROGRESS = pd.DataFrame(
    columns=["map", "query_id", "planner_config", "run_id", "time_s", "best_cost"]
)


@dataclass
class Report:
    """A built report: the document and, where the results hold the paper's maps, Table II
    (its numbers, and the document of ``table2.md``) and the claims' table."""

    document: Document
    table2: pd.DataFrame | None = None
    table2_document: Document | None = None
    # The paper's claims, one line each (:func:`claims_table`), where the results hold them.
    claims: pd.DataFrame | None = None
    # What the report finds in words, for a summary of it: the robot section's answer
    # (:func:`study.report.robot.recommendation`), where the results are of a robot.
    findings: tuple[str, ...] = ()


def _grouping(runs: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Per map for a handful of maps; per map family (queries pooled) beyond that."""
    if runs["map"].nunique() <= 6:
        return runs, "map"
    return family_view(runs), "map family"


def _short(claim: str) -> str:
    """A claim's statement without its source and explanation (what precedes " (")."""
    return claim.split(" (")[0].rstrip(".:")


def claims_table(runs: pd.DataFrame, rule: Rule = Rule()) -> tuple[pd.DataFrame, list]:
    """One line per claim of :func:`study.paper.claims.paper_claims`: its verdict, the claim,
    what was measured on each paper map (the share of queries with the property for an
    absolute claim; otherwise the change from A* to the paper's method with its 95 %
    interval and the number of queries) and what it was measured on; and the checks."""
    checks = paper_claims(runs, rule)
    rows = []
    for check in checks:
        # The verdict's reason ("inconclusive: too few queries …") is said below the table.
        row = {"verdict": check.verdict.partition(": ")[0], "claim": _short(check.claim)}
        for paper in TABLE_II:
            row[paper.map_name] = check.cells.get(paper.map_name, human.NO_VALUE)
        row["measured on"] = f"{label(check.metric)} of `{check.candidate}` against `{TRADITIONAL}`"
        rows.append(row)
    return pd.DataFrame(rows), checks


def pareto_named(points: pd.DataFrame, bound: frozenset[str]) -> dict[str, str | None]:
    """The configurations one map's time-against-quality figure names: the fastest whose
    time is a time to solution (``None``: none is), the shortest path and the largest minimum
    clearance (``points``: :func:`study.figures.pareto.pareto_points`)."""
    timed = points[~points.index.isin(bound)]
    return {
        "fastest": timed[TIME_METRIC].idxmin() if len(timed) else None,
        "shortest": points["length_cells"].idxmin(),
        "widest": points["min_clearance_cells"].idxmax(),
    }


def pareto_words(points: pd.DataFrame, bound: frozenset[str], res: float | None) -> str:
    """What one map's time-against-quality figure shows, in numbers: the fastest planner
    whose time is a time to solution, the shortest path and the largest minimum clearance
    (``points``: :func:`study.figures.pareto.pareto_points`; ``res``: metres per cell)."""
    named = pareto_named(points, bound)
    fastest, shortest, widest = named["fastest"], named["shortest"], named["widest"]

    def budget(name: str) -> str:
        return " — its time is its budget" if name in bound else ""

    parts = []
    if fastest is not None:
        parts.append(
            f"fastest to a solution: `{fastest}` "
            f"({human.duration(points.loc[fastest, TIME_METRIC])})"
        )
    parts.append(
        f"shortest path: `{shortest}` ({human.cells(points.loc[shortest, 'length_cells'], res)}"
        f"{budget(shortest)})"
    )
    parts.append(
        f"largest minimum clearance: `{widest}` "
        f"({human.cells(points.loc[widest, 'min_clearance_cells'], res)}{budget(widest)})"
    )
    return "Medians over queries: " + "; ".join(parts) + "."


# The configurations every figure labels where they are drawn: the paper's method and the
# search it improves on.
ALWAYS_NAMED = (IMPROVED, TRADITIONAL)


def _pareto_section(doc: Document, grouped: pd.DataFrame, unit: str) -> None:
    doc.heading("Which planner: time against path quality")
    doc.paragraph(
        f"Per {unit}: every configuration's median time to solution (OMPL's clock, the same "
        "for every planner) against its median path length and minimum clearance; a hollow "
        "marker is a budget-bound time (an anytime planner runs to its time limit), the dashed "
        "line the front of the others (no other configuration is both faster and better). "
        "The front and the configurations named below are labelled; in report.html, hovering "
        "any point names it."
    )
    bound = budget_bound(grouped)
    metres = resolutions(grouped)
    for map_name in map_order(grouped):
        on_map = grouped[grouped["map"] == map_name]
        points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
        if points.empty:
            continue
        named = [*ALWAYS_NAMED, *filter(None, pareto_named(points, bound).values())]
        doc.figure(
            f"pareto-{map_name}",
            f"{map_name}: time to solution against path length and minimum clearance",
            partial(figures.pareto_figure, grouped, map_name, named=named),
            interactive=partial(interactive.pareto_plot, grouped, map_name),
        )
        doc.paragraph(pareto_words(points, bound, metres.get(map_name)))


def _robot_section(doc: Document, runs: pd.DataFrame, rule: Rule) -> str | None:
    """The robot section, where the results are of a robot; returns its answer."""
    robot = robot_of(runs)
    if robot is None or "min_clearance_m" not in runs:
        return None
    doc.heading("For this robot: which planner keeps it clear, at what cost")
    answer = recommendation(runs, robot, rule)
    doc.paragraph(answer)
    frame = robot_frame(runs, robot)
    doc.table(robot_table(frame))
    planners = configurations(runs)
    bound = budget_bound(runs)
    # The recommendation's safest configuration and its shortest paths' one.
    solved = frame[frame["solved"] > 0]
    named = [*ALWAYS_NAMED, *frame["planner_config"].iloc[:1]]
    if len(solved):
        named.append(solved.loc[solved["length_ratio"].idxmin(), "planner_config"])
    for map_name in map_order(runs):
        points = robot_frame(runs[runs["map"] == map_name], robot).set_index("planner_config")
        points = points[points["solved"] > 0]
        if points.empty:
            continue
        title = f"{map_name}: length against least clearance for {robot.title}"
        doc.figure(
            f"robot-{map_name}",
            f"{title}; marker area by time to solution",
            partial(
                figures.robot_figure,
                points,
                robot.radius_m,
                planners,
                bound,
                title=title,
                named=named,
            ),
            interactive=partial(
                interactive.robot_plot, points, robot.radius_m, planners, bound, title=title
            ),
        )
    return answer


def _convergence_section(doc: Document, progress: pd.DataFrame, runs: pd.DataFrame) -> None:
    # By each query's shortest path, which every experiment has (not by one planner's).
    curves, normalised_by = convergence_curves(progress, runs, normaliser=None)
    if not any(curves.values()):
        return
    doc.heading("Convergence of the anytime planners")
    doc.paragraph(
        "OMPL's progress table (its samples every 5 ms, and every change of the best cost that "
        "the checkers saw, for the planners that tell it): each run's best cost over time "
        f"divided by {normalised_by} on "
        "its query, so that queries combine; the median over every run of every query of the "
        "map, the interquartile range as a band, and the grid planners as points at their "
        "median time and length."
    )
    doc.figure(
        "convergence",
        "The anytime planners' best cost over time, per map",
        partial(figures.convergence_figure, progress, runs, normaliser=None),
    )
    sentences = []
    for map_name, by_planner in curves.items():
        for name, curve in by_planner.items():
            final = curve.median[-1]
            reached = curve.first_at_or_below(1.0)
            when = (
                f"at or below 1 from {human.duration(reached)} on"
                if reached == reached
                else "never at or below 1"
            )
            sentences.append(
                f"{map_name}, `{name}` ({curve.runs} runs): median {human.sig(final)} at "
                f"{human.duration(curve.times_s[-1])}, {when}"
            )
    doc.bullets(sentences)


def _ablation_section(doc: Document, runs: pd.DataFrame, paths: pd.DataFrame) -> None:
    plan, caption = PAPER_FIGURES["ablation"]
    draw = plan(runs, paths)
    table = ablation_table(runs)
    if draw is None or table.empty:
        return
    doc.heading("Ablation: each component's contribution")
    doc.paragraph(
        "The Hodges–Lehmann estimate of the per-query ratio of the method without one "
        "component to the full method "
        "(above 1: the component reduces the metric), and of the method under another reading "
        "of a rule the paper leaves open."
    )
    doc.figure("ablation", caption, draw)
    readable = table.copy()
    for column in [c for c in table.columns if c.endswith(" ratio")]:
        readable[column] = [human.ratio(v) for v in table[column]]
    doc.table(
        readable.rename(
            columns={
                c: f"{label(c.removesuffix(' ratio'))}: ratio"
                for c in readable.columns
                if c.endswith(" ratio")
            }
        )
    )


def _smoother_section(doc: Document, runs: pd.DataFrame) -> None:
    groups = smoother_groups(runs)
    if not groups:
        return
    doc.heading("Smoothers on the same cell paths")
    doc.paragraph(
        "Configurations whose searches are identical (the same planner and search parameters, "
        "so the same cell path on every query) and whose paths differ only in their smoothing: "
        "medians over the queries on which every one of them returned an exactly valid path; "
        "a smoother whose curve meets a blocked cell loses that run, counted under valid paths."
    )
    for group in groups:
        frame = smoother_frame(runs, group)
        doc.table(smoother_table(runs, frame))
        doc.paragraph(smoother_words(frame))


def _first_solutions(runs: pd.DataFrame, anytime: list[str]) -> pd.DataFrame | None:
    """What the budget-bound planners' times hide, per map: the median over queries of when
    they first had a path, and of its length after the longest budget their limit reached
    (the ``progress`` columns; a query's value is the median of its solved runs)."""
    if not anytime or "first_solution_time_s" not in runs:
        return None
    budgets = [ms for ms in BUDGETS_MS if ms / 1000 <= runs["time_limit_s"].min()]
    on = runs[runs["planner_config"].isin(anytime)]
    first = stats.per_query(on, "first_solution_time_s")
    first = first.groupby(["planner_config", "map"])["first_solution_time_s"].median()
    at = None
    if budgets:
        column = length_at(budgets[-1])
        at = stats.per_query(on, column).groupby(["planner_config", "map"])[column].median()
    table = {}
    for config in anytime:
        row = {}
        for map_name in map_order(runs):
            if (config, map_name) not in first.index:
                continue
            text = human.duration(first[(config, map_name)])
            if at is not None and (config, map_name) in at.index:
                text += f"; {human.sig(at[(config, map_name)])} cells at {budgets[-1]} ms"
            row[map_name] = text
        table[f"`{config}`"] = row
    frame = pd.DataFrame.from_dict(table, orient="index")
    return frame.rename_axis("configuration").reset_index() if len(frame) else None


def _lead(manifest: dict, runs: pd.DataFrame) -> str:
    looks = planner_styles(configurations(runs))
    groups: dict[str, int] = {}
    for look in looks.values():
        groups[look.group.title] = groups.get(look.group.title, 0) + 1
    grouped = ", ".join(f"{n} {title}" for title, n in groups.items())
    maps = map_order(runs)
    shown = ", ".join(maps[:6]) + (f" and {len(maps) - 6} more" if len(maps) > 6 else "")
    return (
        f"{runs['unit_key'].nunique()} queries on {len(maps)} maps ({shown}); "
        f"{len(looks)} planner configurations ({grouped}); {len(runs)} runs. "
        f"Machine `{manifest.get('provenance', {}).get('host')}`, run "
        f"{manifest.get('started_at')}."
    )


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
        f"Machine `{prov.get('host')}`: {prov.get('cpu')}, {prov.get('cpu_count')} CPUs; backend: "
        f"{manifest.get('engine')}; run {manifest.get('started_at')} to "
        f"{manifest.get('finished_at')}",
    ]


def _method_paragraph(rule: Rule) -> str:
    return (
        "Statistics are per query: a query's value is the median of its solved runs. The grid "
        "planners are deterministic, so their repeated runs are timing samples of one query, "
        "never independent observations; the sampling planners' runs are independent samplings "
        "of it. A median's interval is the distribution-free 95 % interval over queries, or the "
        "range where there are too few queries for one; a ratio is the Hodges–Lehmann estimate "
        "of the per-query log-ratios with its interval, from the same Wilcoxon test that gives "
        "p, so the two never disagree (success: Wilson intervals over the effective number of "
        "trials). Each pair of planners is compared on the queries both solved. Two planners "
        f"are called different only when the paired Wilcoxon test gives p < {rule.alpha:g} "
        "after Holm's correction (over the three maps of a claim; over the pairs of a table) "
        f"and the ratio is beyond {100 * rule.threshold:g} %; 'inconclusive' where the queries "
        "were too few for the test to reach that p at all. 'Paired dominance' is the share of "
        "queries on which the second planner's value is larger minus the share on which it is "
        "smaller."
    )


def _appendix(
    doc: Document,
    runs: pd.DataFrame,
    paths: pd.DataFrame,
    grouped: pd.DataFrame,
    unit: str,
    checks: list,
    against: dict[str, pd.DataFrame],
    rule: Rule,
) -> None:
    doc.appendix("Appendix: every table and figure")
    metrics = [m for m in REPORT_METRICS if m in grouped.columns]
    summary = summary_frame(grouped, metrics)
    links = [
        doc.attach("tables/metrics.csv", summary),
        doc.attach("tables/success.csv", success_frame(grouped)),
    ]
    for metric in PAIRWISE_METRICS:
        if metric in grouped.columns and grouped[metric].notna().any():
            links.append(
                doc.attach(
                    f"tables/pairs-{metric}.csv", partial(pairwise_frame, grouped, metric, rule)
                )
            )
    for metric, frame in against.items():
        if len(frame):
            links.append(doc.attach(f"tables/against-{IMPROVED}-{metric}.csv", frame))
    doc.paragraph(
        "CSV files beside this report (every digit; every pair of configurations per "
        f"{unit}, Holm over the pairs of a {unit}): " + ", ".join(links) + "."
    )
    doc.paragraph(_method_paragraph(rule))
    if checks:
        doc.details("How each of the paper's claims was decided")
        for check in checks:
            doc.paragraph(f"**{check.verdict}** — {check.claim}")
            doc.bullets(check.measured)
        doc.end_details()
    doc.details(f"Success per {unit} and planner, with Wilson 95 % intervals")
    doc.table(success_table(grouped))
    doc.end_details()
    doc.details(f"Metrics per {unit} and planner: median [interquartile range] over queries")
    doc.table(summary_table(grouped, metrics, summary))
    doc.end_details()
    if IMPROVED in set(grouped["planner_config"]):
        successes = success_comparison_table(grouped, IMPROVED, rule)
        if len(successes):
            doc.details(f"Success against {IMPROVED}, query by query")
            doc.table(successes)
            doc.end_details()
        for metric in PAIRWISE_METRICS:
            table = comparison_table(grouped, metric, IMPROVED, rule, against.get(metric))
            if len(table):
                doc.details(f"Every planner against {IMPROVED}: {words(metric)}")
                doc.table(table)
                doc.end_details()
    doc.details("Distributions over queries (ECDF and box plots)")
    for metric in ("search_time_s", "ompl_time_s", "expanded_nodes", "length_cells"):
        if grouped[metric].notna().any():
            what = words(metric)
            doc.figure(
                f"ecdf-{metric}",
                f"ECDF of {what} over queries",
                partial(figures.ecdf_figure, grouped, metric),
            )
            doc.figure(
                f"box-{metric}",
                f"Box plot of {what} over queries",
                partial(figures.box_figure, grouped, metric),
            )
    doc.end_details()
    paper_figures = [
        (name, caption, plan(runs, paths))
        for name, (plan, caption) in PAPER_FIGURES.items()
        if name != "ablation"
    ]
    paper_figures = [f for f in paper_figures if f[2] is not None]
    if paper_figures:
        doc.details("The paper's figures, regenerated (Figs. 1–4, 7–9)")
        for name, caption, draw in paper_figures:
            doc.figure(name, caption, draw)
        doc.end_details()
    buildings = sorted(set(runs.loc[runs["map_family"].isin(("ros", "rmf")), "map"]))
    if buildings:
        doc.details("Every planner's path on each building map (its first query)")
        for map_name in buildings:
            query = sorted(set(paths.loc[paths["map"] == map_name, "query_id"]))[0]
            records = paths[(paths["map"] == map_name) & (paths["query_id"] == query)]
            title = f"{map_name}, query {query}: every planner's path"
            draw = partial(figures.paths_figure, row_map(runs, map_name), records, title=title)
            doc.figure(f"paths-{map_name}", title, draw)
        doc.end_details()


def build_report(
    runs: pd.DataFrame,
    paths: pd.DataFrame,
    manifest: dict,
    rule: Rule = Rule(),
    progress: pd.DataFrame | None = None,
) -> Report:
    """The report of a results folder's tables (:func:`study.results.load_results`) and its
    progress rows (:func:`study.report.ompl_progress.load_progress`; none: no convergence figure).

    For results of the paper's maps it has the paper's claims, Table II and the ablation; for
    every experiment, the time-against-quality figures, the convergence of the anytime
    planners, times to solution, success, what was not measured, and the appendix. Nothing is
    drawn: figures are :class:`~study.report.document.FigureBlock` entries of the document.
    """
    progress = _NO_PROGRESS if progress is None else progress
    doc = Document(f"{manifest['experiment']['name']}: results")
    if not manifest.get("complete"):
        doc.paragraph(
            "**Incomplete results**: the run was interrupted, is still going, or had units "
            "that failed twice; the statistics below cover the committed units only."
        )
    doc.paragraph(_lead(manifest, runs))
    doc.contents()
    report = Report(doc)
    paper_maps = {p.map_name for p in TABLE_II}
    checks: list = []
    is_paper = paper_maps <= set(runs["map"]) and {TRADITIONAL, IMPROVED} <= set(
        runs["planner_config"]
    )
    if is_paper:
        claims, checks = claims_table(runs, rule)
        report.claims = claims
        doc.heading("The paper's claims")
        doc.table(claims)
        # How to read it after the table: the verdicts stay on the first screen.
        doc.paragraph(
            "Each claim decided as it is stated, on every query of the paper's maps as "
            "reconstructed here. An absolute claim (a property of each path) holds on a map "
            f"where its paths have it on at least {NEARLY_EVERY * 100:.0f} % of the queries: "
            "its cells say on how many. A quantitative claim has two verdicts, its direction "
            "(one paired test against A*) and its size (reached where the 95 % interval of the "
            "change lies wholly at the claimed size or beyond, not reached where it lies wholly "
            "short of it); its cells give the change: the Hodges–Lehmann estimate of the "
            "per-query ratio as a percentage (of the per-query differences, in cells, for the "
            "clearance) with its 95 % interval, or the range of the per-query changes where "
            "the test gives no interval (too few queries, or most unchanged and the rest one "
            "way). How each was decided: the appendix."
        )
        reasons = sorted({c.verdict for c in checks if ": " in c.verdict})
        if reasons:
            doc.paragraph(
                "; ".join(f"**{r.partition(': ')[0]}**: {r.partition(': ')[2]}" for r in reasons)
                + "."
            )
        report.table2 = table2(runs)
        readable = table2_markdown(report.table2)
        doc.heading("Table II beside the paper's")
        doc.paragraph(
            "The paper's query on each map; ours first, the paper's in parentheses. Times: the "
            "search alone (its expansions and path reconstruction, timed apart from the runs "
            "after an untimed warm-up; no argument checks, result building or smoothing), "
            "beside a one-step query's on the same map, the floor under every query's time "
            "(the paper's MATLAB times include its smoothing). The security matrix counts the "
            "cells beyond the map's edge as obstacles (`outside: blocked`), which the paper "
            "does not say; `hybrid-edge-free` runs the other reading. The last column pools "
            "every query of the map."
        )
        doc.table(readable)
        report.table2_document = Document("Table II, regenerated")
        report.table2_document.paragraph(
            "Ours on the reconstructed maps and the paper's query, the paper's value in "
            "parentheses; times are the search alone, timed apart from the runs, median over "
            "the query's runs, beside a one-step query's on the same map. The security matrix "
            "counts cells beyond the map's edge as obstacles (`outside: blocked`); "
            "`hybrid-edge-free` runs the other reading."
        )
        report.table2_document.table(readable)
    answer = _robot_section(doc, runs, rule)
    report.findings = (answer,) if answer else ()
    grouped, unit = _grouping(runs)
    _pareto_section(doc, grouped, unit)
    _convergence_section(doc, progress, runs)
    if is_paper:
        _ablation_section(doc, runs, paths)
    _smoother_section(doc, runs)
    doc.heading("Time to solution")
    bound = sorted(budget_bound(grouped))
    reference = IMPROVED if IMPROVED in set(grouped["planner_config"]) else None
    limits = sorted(set(grouped["time_limit_s"])) if "time_limit_s" in grouped else []
    compared = (
        f"with its ratio to `{reference}` and the verdict of the paired test"
        if reference is not None
        else f"with no ratio or paired test: the reference planner `{IMPROVED}` did not run"
    )
    doc.paragraph(
        "Median over queries of OMPL's time per run (the same clock for every planner), "
        f"{compared}; the grid planners' own search timer is in the appendix's metrics table. "
        + (
            f"{', '.join(f'`{b}`' for b in bound)} run until their time limit "
            f"({', '.join(human.duration(x) for x in limits)}): their time is the budget, not "
            "a time to solution, and no time verdict is drawn from it."
            if bound
            else "No configuration is budget-bound (none is an anytime planner)."
        )
    )
    # Each comparison against the paper's method is made once, for its table and its CSV.
    against = {
        metric: comparison_frame(grouped, metric, reference, rule)
        for metric in PAIRWISE_METRICS
        if reference is not None
    }
    doc.table(time_table(grouped, reference, rule, against.get("ompl_time_s")))
    anytime = _first_solutions(grouped, bound)
    if anytime is not None:
        doc.paragraph(
            "The anytime planners' median time to a first solution over queries (RRT*, "
            "Informed RRT* and BIT* as the checkers saw their best cost change, to within "
            "0.1 ms; PRM and PRM* from OMPL's progress samples, every 5 ms), and their path's "
            "length after the longest budget their time limit reached:"
        )
        doc.table(anytime)
    parts = grid_time_parts(runs)
    if parts:
        doc.paragraph(parts)
    handicap = checker_handicap(runs)
    if handicap:
        doc.paragraph(handicap)
    doc.heading(f"Success per {unit}")
    doc.table(success_overview(grouped))
    doc.heading("What was not measured")
    doc.bullets(not_measured(runs, manifest, checkers_measured=handicap is not None))
    doc.heading("Provenance")
    doc.bullets(_provenance_bullets(manifest, runs))
    if manifest.get("failures"):
        doc.paragraph("Failed units (no rows in the results):")
        doc.bullets([f"`{f['benchmark']}`: {f['error']}" for f in manifest["failures"]])
    _appendix(doc, runs, paths, grouped, unit, checks, against, rule)
    return report
