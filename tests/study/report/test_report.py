"""Reports: Table II against the paper, the claims, the promised files of `study reproduce`."""

from __future__ import annotations

import base64
import re

import numpy as np
import pandas as pd
import pytest

from planners.lookup import planner_spec
from study.cli import build_parser, main
from study.commands.report import rule_from
from study.figures.style import configurations, lineup
from study.paper import IMPROVED, TRADITIONAL
from study.paper.tables import table2, table2_markdown
from study.report import build_report, human, write_report
from study.report.document import Document
from study.results import load_results
from study.stats import Rule
from tests.browser import Browser, needs_chromium
from tests.study.report.planted import PAPER_MAPS, planted

PAPER_FIGURES = ["fig1", "fig2", "fig3", "fig4", "fig7", "fig8", "fig9"]


def test_reproduce_quick_writes_every_promised_file(study_results):
    out = study_results / "paper"
    promised = [
        "results.db",
        "runs.parquet",
        "paths.parquet",
        "manifest.json",
        "table2.csv",
        "table2.md",
        "report.md",
        "report.html",
    ]
    promised += [f"figures/{name}.{ext}" for name in PAPER_FIGURES for ext in ("png", "pdf")]
    promised += [f"figures/ablation.{ext}" for ext in ("png", "pdf")]
    promised += [f"figures/{kind}-ompl_time_s.png" for kind in ("ecdf", "box")]
    promised += [f"figures/{kind}-expanded_nodes.png" for kind in ("ecdf", "box")]
    promised += [f"figures/pareto-{m}.png" for m in PAPER_MAPS] + ["figures/convergence.png"]
    promised += [f"tables/{name}.csv" for name in ("metrics", "success", "pairs-length_cells")]
    promised += [f"tables/against-{IMPROVED}-ompl_time_s.csv"]
    for name in promised:
        assert (out / name).stat().st_size > 0, name


def test_the_first_screen_answers_and_the_appendix_holds_the_detail(study_results):
    out = study_results / "paper"
    md = (out / "report.md").read_text()
    headings = re.findall(r"^## (.+)$", md, flags=re.M)
    assert headings[:7] == [
        "The paper's claims",
        "Table II beside the paper's",
        "For this robot: which planner keeps it clear, at what cost",
        "Which planner: time against path quality",
        "Convergence of the anytime planners",
        "Ablation: each component's contribution",
        "Smoothers on the same cell paths",
    ]
    assert headings[-1] == "Appendix: every table and figure"
    first, appendix = md.split("## Appendix: every table and figure")
    assert "Every planner against" not in first and "Every planner against" in appendix
    # Every CSV the report links is beside it, and every one written is linked.
    linked = set(re.findall(r"\]\((tables/[^)]+\.csv)\)", md))
    assert linked == {f"tables/{p.name}" for p in (out / "tables").glob("*.csv")}
    html = (out / "report.html").read_text()
    assert html.count("<details>") >= 5 and html.count("<details>") == html.count("</details>")
    for target in re.findall(r'<a href="#([^"]+)"', html):
        assert f'id="{target}"' in html, target


def test_tables_a_person_reads_have_no_scientific_notation(study_results):
    md = (study_results / "paper" / "report.md").read_text()
    rows = [line for line in md.splitlines() if line.startswith("|")]
    assert len(rows) > 50
    assert not [r for r in rows if re.search(r"\d[eE][+-]?\d", r)]
    assert any(" µs" in r for r in rows) and any(" ms" in r for r in rows)
    assert any("cells (" in r and " m)" in r for r in rows)  # metres beside cells


def test_budget_bound_times_say_so_and_get_no_verdict(study_results):
    out = study_results / "paper"
    runs = pd.read_parquet(out / "runs.parquet")
    anytime = {c for c, p in configurations(runs).items() if planner_spec(p).anytime}
    assert anytime
    md = (out / "report.md").read_text()
    section = md.split("## Time to solution")[1].split("\n## ")[0]
    # The time table is the section's first table (the first-solution table follows it).
    times = "| " + section.split("\n\n| ", 1)[1].split("\n\n")[0]
    for line in [line for line in times.splitlines() if line.startswith("| ")][1:]:
        config = line.split(" | ")[1]
        if config in anytime:
            assert line.count("budget-bound") == 3 and line.count("no verdict") == 3, line
        else:
            assert "budget-bound" not in line, line
    # The table lists the configurations grouped, as every figure does.
    listed = [line.split(" | ")[1] for line in times.splitlines() if line.startswith("| ")][1:]
    assert listed == lineup(runs)
    against = pd.read_csv(out / "tables" / f"against-{IMPROVED}-ompl_time_s.csv")
    bound = against["planner_a"].isin(anytime) | against["planner_b"].isin(anytime)
    assert (against.loc[bound, "verdict"] == "budget-bound").all()
    assert not (against.loc[~bound, "verdict"] == "budget-bound").any()
    pairs = pd.read_csv(out / "tables" / "pairs-ompl_time_s.csv")
    assert not (pairs["planner_a"].isin(anytime) | pairs["planner_b"].isin(anytime)).any()


def test_the_time_section_says_what_a_grid_planners_time_holds(study_results):
    out = study_results / "paper"
    runs = pd.read_parquet(out / "runs.parquet")
    grid = runs[runs["overhead_time_s"].notna()]
    assert not grid.empty
    parts = grid["search_time_in_run_s"] + grid["smoothing_time_s"] + grid["overhead_time_s"]
    np.testing.assert_allclose(parts, grid["ompl_time_s"], atol=1e-9)
    section = (out / "report.md").read_text().split("## Time to solution")[1].split("\n## ")[0]
    overhead = grid.groupby("planner_config")["overhead_time_s"].median()
    expected = (
        f"{human.duration(grid['overhead_time_s'].median())} of the rest per run (the rest "
        f"{human.duration(overhead.min())} to {human.duration(overhead.max())} by configuration)"
    )
    assert expected in " ".join(section.split())


@needs_chromium
def test_report_html_as_chromium_shows_it(study_results, tmp_path):
    html = study_results / "paper" / "report.html"
    with Browser(width=1280, height=800) as browser:
        browser.open(html.resolve().as_uri())
        images = browser.evaluate(
            "Promise.all([...document.images].map(i => i.decode().then(() => i.naturalWidth,"
            " () => 0)))",
            wait=True,
        )
        assert len(images) >= len(PAPER_FIGURES) and all(w > 0 for w in images)
        assert browser.evaluate("document.documentElement.scrollWidth") <= 1280
        # The claims' verdicts are on the first screen, before any scrolling.
        verdicts = browser.evaluate(
            "[...document.querySelectorAll('#the-paper-s-claims ~ table')][0]"
            ".querySelectorAll('tbody tr')"
            ".length"
        )
        bottoms = browser.evaluate(
            "[...[...document.querySelectorAll('#the-paper-s-claims ~ table')][0]"
            ".querySelectorAll('tbody td:first-child')]"
            ".map(td => [td.innerText, td.getBoundingClientRect().bottom])"
        )
        assert verdicts == 7 and len(bottoms) == 7
        assert all(text and bottom <= 800 for text, bottom in bottoms), bottoms
        shot = browser.screenshot(tmp_path / "report.png")
    png = shot.read_bytes()
    assert png.startswith(b"\x89PNG")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert width == 1280 and height > 2000  # the whole page, not one screen


def test_table2_has_the_paper_values_beside_ours(study_results):
    table = pd.read_csv(study_results / "paper" / "table2.csv")
    assert table["map"].tolist() == PAPER_MAPS
    assert table["paper A* time ms"].tolist() == pytest.approx([82, 198, 1211])
    assert table["paper hybrid nodes"].tolist() == [12, 33, 42]
    assert table["paper time reduction %"].tolist() == [67, 77, 95]
    assert table["paper node reduction %"].tolist() == [80, 76, 95]
    assert table["paper hybrid length"].tolist() == pytest.approx([23.1, 29.9, 87.0])
    ours = ["A* time ms", "hybrid time ms", "A* nodes", "hybrid nodes", "A* min clearance"]
    assert np.isfinite(table[ours].to_numpy(float)).all()
    assert (table["hybrid nodes"] < table["A* nodes"]).all()
    text = (study_results / "paper" / "table2.md").read_text()
    assert "| paper-50x50 |" in text and "(787)" in text


def test_report_html_is_self_contained_and_md_links_exist(study_results):
    out = study_results / "paper"
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= len(PAPER_FIGURES)
    assert 'src="figures/' not in html
    md = (out / "report.md").read_text()
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", md)
    assert links and all((out / link).exists() for link in links)
    assert "The paper's claims" in md and "inconclusive" in md  # three queries per map


def test_building_and_benchmark_reports(study_results, tmp_path):
    text = build_report(*load_results(study_results / "movingai")).document.markdown()
    assert "Table II" not in text and "Success per map family" in text
    files = write_report(study_results / "indoor", tmp_path / "indoor")
    assert all(path.stat().st_size > 0 for path in files)
    md = (tmp_path / "indoor" / "report.md").read_text()
    assert "Table II" not in md and "Success per map" in md
    assert "## Which planner: time against path quality" in md
    indoor = pd.read_parquet(study_results / "indoor" / "runs.parquet")
    for map_name in set(indoor["map"]):
        assert (tmp_path / "indoor" / "figures" / f"paths-{map_name}.png").exists()


def test_table2_reads_the_paper_query_only():
    runs = planted().assign(query_id="paper")
    runs = pd.concat([runs, planted().assign(expanded_nodes=1e6)], ignore_index=True)
    table = table2(runs)
    paper = runs[(runs["query_id"] == "paper") & (runs["planner_config"] == TRADITIONAL)]
    assert table["A* nodes"].tolist() == pytest.approx(
        paper.groupby("map")["expanded_nodes"].median().loc[PAPER_MAPS].tolist()
    )


def test_document_renders_markdown_and_embedded_html(tmp_path):
    png = tmp_path / "figures" / "f.png"
    png.parent.mkdir()
    png.write_bytes(b"\x89PNG fake")
    doc = Document("T <1>")
    doc.heading("A & B")
    doc.paragraph("use `x < y` and **bold**")
    doc.bullets(["one"])
    doc.table(pd.DataFrame({"v": [np.nan, 2.0], "s": ["a|b", None]}))
    drawn = []
    doc.figure("f", "cap", lambda: drawn.append(1))
    md = doc.markdown()
    assert "| — | a\\|b |" in md and "![cap](figures/f.png)" in md
    assert not drawn and [f.name for f in doc.figures()] == ["f"]  # building draws nothing
    html = doc.html(tmp_path)
    assert "<h1>T &lt;1&gt;</h1>" in html and "<code>x &lt; y</code>" in html
    assert "<strong>bold</strong>" in html
    assert base64.b64encode(png.read_bytes()).decode() in html


def test_report_errors_are_one_line(tmp_path, capsys):
    assert main(["report", str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a `study run` folder?" in err
    assert main(["reproduce", "--reuse", "--out", str(tmp_path / "none")]) == 2
    assert "no results to reuse" in capsys.readouterr().err


def test_report_options_are_checked(study_results, tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["report", str(study_results / "paper"), "--alpha", "2"])
    assert "between 0 and 1" in capsys.readouterr().err
    parser, _ = build_parser()
    args = parser.parse_args(["report", str(study_results / "paper"), "--alpha", "0.001"])
    assert rule_from(args) == Rule(alpha=0.001)
    text = build_report(*load_results(study_results / "paper"), rule_from(args)).document
    assert "p < 0.001 after Holm" in text.markdown()


def test_an_incomplete_run_says_so_and_lists_its_failures(study_results):
    runs, paths, manifest = load_results(study_results / "paper")
    failures = [{"benchmark": "paper/paper-10x10/random-9", "error": "lost"}]
    manifest = {**manifest, "complete": False, "failures": failures}
    md = build_report(runs, paths, manifest).document.markdown()
    assert "**Incomplete results**" in md and "`paper/paper-10x10/random-9`: lost" in md


def test_table2_gives_lengths_and_clearances_in_metres_where_the_runs_know_them():
    runs = planted().assign(query_id="paper")
    runs = runs.assign(length_m=runs["length_cells"] * 0.25)
    readable = table2_markdown(table2(runs))
    length = readable["length, A* (paper)"].iloc[0]
    assert length.endswith(")") and " cells, " in length and " m (" in length
    assert readable["min clearance, A* / hybrid"].iloc[0].endswith(" m)")
    without = table2_markdown(table2(runs.drop(columns=["length_m"])))
    assert " m" not in without["length, A* (paper)"].iloc[0]
