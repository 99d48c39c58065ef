"""Results pages and the README summary, written by the commands from the report itself."""

from __future__ import annotations

import json
import re
import shutil
from datetime import UTC, datetime
from pathlib import Path

import pytest

from study.cli import build_parser, main
from study.commands.reproduce import targets
from study.errors import UsageError
from study.experiment import load_experiment
from study.report import build_report
from study.report.page import (
    apply_summary,
    figures_folder,
    runs_words,
    summary_markdown,
    summary_markers,
    write_page,
)
from study.results import load_results
from study.run.runner import MANIFEST
from tests.study.test_report_command_input import tiny_run

WRITTEN = datetime(2026, 1, 2, 3, 4, tzinfo=UTC)
SUMMARY_START, SUMMARY_END = summary_markers("paper")


def section_table(markdown: str, heading: str) -> list[str]:
    """The first table's lines under ``## heading``."""
    lines = markdown.split(f"## {heading}\n")[1].split("\n## ")[0].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    table = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        table.append(line)
    return table


@pytest.fixture(scope="module")
def paper_page(study_results, tmp_path_factory):
    """The paper's results page, from the quick reproduction's report and figures."""
    folder = study_results / "paper"
    runs, paths, manifest = load_results(folder)
    report = build_report(runs, paths, manifest)
    page = tmp_path_factory.mktemp("docs") / "results" / "paper.md"
    figures_folder(page).mkdir(parents=True)
    (figures_folder(page) / "gone.png").write_bytes(b"an earlier page's figure")
    written = write_page(
        report, manifest, folder, page, command="study reproduce --quick", written=WRITTEN
    )
    return page, written, report, runs, manifest


def test_the_page_has_the_reports_claims_and_table_ii_and_a_header(paper_page, study_results):
    page, _, _, _, manifest = paper_page
    text = page.read_text()
    report_md = (study_results / "paper" / "report.md").read_text()
    # One source: the page's tables are the report's, line for line.
    for heading in ("The paper's claims", "Table II beside the paper's"):
        assert section_table(text, heading) == section_table(report_md, heading)
    assert len(section_table(text, "The paper's claims")) == 2 + 7
    prov = manifest["provenance"]
    header = text.split("\n## ")[0]
    assert header.startswith("# The paper study\n")
    assert "- **Written by**: `study reproduce --quick`, 2026-01-02 03:04 UTC" in header
    clean = "with uncommitted changes" if prov["dirty"] else "no uncommitted changes"
    assert f"- **Code**: commit `{prov['commit'][:12]}` ({clean})" in header
    assert f"{prov['cpu']}, {prov['cpu_count']} cores" in header
    assert "narrowing: the first 3 queries of each map, 1 run each" in header
    assert manifest["started_at"] in header and manifest["finished_at"] in header
    # The report's appendix (CSV links, collapsed sections) stays in the report.
    assert "## Appendix" not in text and ".csv" not in text and "<details" not in text
    assert not re.search(r"\]\(#", text)  # no links to the report's own anchors


def test_the_pages_figures_are_beside_it_and_only_those(paper_page):
    page, written, *_ = paper_page
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", page.read_text())
    assert links and all((page.parent / link).stat().st_size > 0 for link in links)
    assert all(link.startswith("paper-figures/") for link in links)
    assert sorted(p.name for p in figures_folder(page).iterdir()) == sorted(
        Path(link).name for link in links
    )
    assert {f"pareto-{m}.png" for m in ("paper-10x10", "paper-50x50")} <= {
        Path(link).name for link in links
    }
    assert written[-1] == page and len(written) == len(links) + 1


def test_the_page_builds_in_sphinx_without_warnings(paper_page, tmp_path):
    sphinx = pytest.importorskip("sphinx.cmd.build")
    pytest.importorskip("myst_parser")
    page, *_ = paper_page
    source = tmp_path / "docs"
    shutil.copytree(page.parent, source / "results")
    (source / "conf.py").write_text('project = "t"\nextensions = ["myst_parser"]\n')
    (source / "index.md").write_text("# T\n\n```{toctree}\nresults/paper\n```\n")
    assert (
        sphinx.build_main(["-W", "-n", "-q", "-b", "html", str(source), str(tmp_path / "out")]) == 0
    )
    built = (tmp_path / "out" / "results" / "paper.html").read_text()
    assert built.count("<img") == len(re.findall(r"!\[", page.read_text()))


def test_the_summary_goes_between_the_markers_and_nothing_else_changes(paper_page, tmp_path):
    _, _, report, runs, manifest = paper_page
    readme = tmp_path / "README.md"
    before, after = "# Project\n\nIntro.\n\n", "\n\n## More\n\nText.\n"
    readme.write_text(f"{before}{SUMMARY_START}\nold words\n{SUMMARY_END}{after}")
    summary = summary_markdown(
        report, runs_words(runs), manifest, command="study reproduce", link="docs/results/paper.md"
    )
    apply_summary(readme, summary, "paper")
    text = readme.read_text()
    assert text == f"{before}{SUMMARY_START}\n{summary}{SUMMARY_END}{after}"
    assert "old words" not in text
    apply_summary(readme, summary, "paper")  # applied again, the same file
    assert readme.read_text() == text
    lines = summary.splitlines()
    assert lines[0].startswith("The `paper` study as `study reproduce` last wrote it: 9 queries")
    assert "[The results page](docs/results/paper.md)" in lines[0]
    verdicts = [line for line in lines if line.startswith("- **")]
    assert [v.split("**")[1] for v in verdicts] == list(report.claims["verdict"])
    assert [v.split("**: ")[1] for v in verdicts] == [f"{c}." for c in report.claims["claim"]]
    # The robot section's answer, as the report words it, closes the summary.
    assert len(report.findings) == 1 and lines[-1] == report.findings[0]


@pytest.mark.parametrize(
    "text",
    ["no markers\n", f"{SUMMARY_END}\n{SUMMARY_START}\n", f"{SUMMARY_START}\n{SUMMARY_START}\n"],
)
def test_a_file_without_its_markers_in_order_is_refused_unchanged(tmp_path, text):
    readme = tmp_path / "README.md"
    readme.write_text(text)
    with pytest.raises(UsageError, match=r"README\.md") as error:
        apply_summary(readme, "summary\n", "paper")
    assert "\n" not in str(error.value)
    assert readme.read_text() == text


def parsed(*words: str):
    parser, _ = build_parser(["reproduce"])
    return parser.parse_args(["reproduce", *words])


def test_reproduce_writes_the_checkouts_page_only_for_the_full_study(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert targets(parsed()) == (None, None)  # not a checkout: no docs/
    (tmp_path / "docs").mkdir()
    assert targets(parsed()) == (Path("docs/results/paper.md"), None)  # README without markers
    (tmp_path / "README.md").write_text(f"{SUMMARY_START}\n{SUMMARY_END}\n")
    page = (Path("docs/results/paper.md"), Path("README.md"))
    assert targets(parsed()) == targets(parsed("--reuse")) == page
    # A quick run, or one into another folder, leaves the checkout's page alone.
    assert targets(parsed("--quick")) == targets(parsed("--out", "x")) == (None, None)
    assert targets(parsed("--quick", "--page", "p.md")) == (Path("p.md"), None)
    with pytest.raises(UsageError, match=r"--readme notes\.md: not a readable"):
        targets(parsed("--readme", "notes.md"))


def test_reproduce_reuse_in_a_checkout_writes_its_page_and_readme(tmp_path, monkeypatch, capsys):
    (tmp_path / "tiny").mkdir()
    results = tiny_run(tmp_path / "tiny")
    checkout = tmp_path / "checkout"
    (checkout / "docs").mkdir(parents=True)
    shutil.copytree(results, checkout / "results" / "paper")
    manifest_file = checkout / "results" / "paper" / MANIFEST
    manifest = json.loads(manifest_file.read_text())
    paper = load_experiment("paper")
    manifest["experiment"].update(name="paper", file=str(paper.path), sha256=paper.text_sha256)
    manifest_file.write_text(json.dumps(manifest))
    (checkout / "README.md").write_text(f"# R\n\n{SUMMARY_START}\n{SUMMARY_END}\n\nEnd.\n")
    monkeypatch.chdir(checkout)
    assert main(["reproduce", "--reuse"]) == 0
    page = (checkout / "docs" / "results" / "paper.md").read_text()
    assert "- **Written by**: `study reproduce --reuse`" in page
    readme = (checkout / "README.md").read_text()
    assert "[The results page](docs/results/paper.md)" in readme
    assert readme.startswith("# R\n\n") and readme.endswith(f"{SUMMARY_END}\n\nEnd.\n")
    printed = capsys.readouterr().out.splitlines()
    assert "docs/results/paper.md" in printed and "README.md" in printed


def test_report_writes_the_indoor_page(study_results, tmp_path, capsys):
    page = tmp_path / "docs" / "results" / "indoor.md"
    out = tmp_path / "indoor"
    results = study_results / "indoor"
    assert main(["report", str(results), "--out", str(out), "--page", str(page)]) == 0
    text = page.read_text()
    assert text.startswith("# The indoor study\n")
    assert f"`study report {results} --out {out} --page {page}`" in text
    assert "## For this robot: which planner keeps it clear, at what cost" in text
    assert "Table II" not in text
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
    assert any("robot-" in link for link in links)
    assert all((page.parent / link).exists() for link in links)
    assert str(page) in capsys.readouterr().out.splitlines()


def test_report_writes_each_study_s_summary_between_its_own_markers(study_results, tmp_path):
    results = study_results / "indoor"
    page = tmp_path / "docs" / "results" / "indoor.md"
    readme = tmp_path / "README.md"
    paper_block = f"{SUMMARY_START}\nthe paper's words\n{SUMMARY_END}\n"
    indoor_start, indoor_end = summary_markers("indoor")
    readme.write_text(f"# R\n\n{paper_block}\n{indoor_start}\n{indoor_end}\n")
    out = tmp_path / "report"
    args = ["report", str(results), "--out", str(out), "--page", str(page), "--readme"]
    assert main([*args, str(readme)]) == 0
    text = readme.read_text()
    assert paper_block in text  # another study's summary is left alone
    block = text.split(indoor_start)[1].split(indoor_end)[0]
    assert block.lstrip().startswith("The `indoor` study as `study report ")
    assert "[The results page](docs/results/indoor.md)" in block
    # The robot's answer, as the page has it.
    answer = block.strip().splitlines()[-1]
    assert answer.startswith("For ") and answer in page.read_text()


def test_a_readme_without_the_study_s_markers_is_refused_before_the_report(
    study_results, tmp_path, capsys
):
    readme = tmp_path / "README.md"
    readme.write_text(f"{SUMMARY_START}\n{SUMMARY_END}\n")  # the paper's, not the indoor's
    out = tmp_path / "report"
    status = main(
        ["report", str(study_results / "indoor"), "--out", str(out), "--readme", str(readme)]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1
    assert "results-summary:indoor:start" in err[0] and str(readme) in err[0]
    assert not out.exists()
