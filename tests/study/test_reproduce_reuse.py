"""``study reproduce --reuse``: only a run of the paper experiment, with the same narrowing."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from study.cli import main
from study.experiment import load_experiment
from study.run.runner import MANIFEST
from tests.study.test_report_command_input import tiny_run


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    """A results folder of another experiment than the paper's, with no narrowing."""
    return tiny_run(tmp_path_factory.mktemp("tiny"))


def relabelled(results: Path, folder: Path, **experiment) -> Path:
    """A copy of ``results`` whose manifest names ``experiment`` (name, file, sha256)."""
    copy = folder / "copy"
    shutil.copytree(results, copy)
    manifest = json.loads((copy / MANIFEST).read_text())
    manifest["experiment"].update(experiment)
    (copy / MANIFEST).write_text(json.dumps(manifest))
    return copy


def test_reuse_refuses_the_results_of_another_experiment(results, capsys):
    assert main(["reproduce", "--reuse", "--out", str(results)]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"study reproduce: error: {results} holds a run of the experiment 'tiny', not 'paper': "
        "choose the folder of a `study reproduce` run with --out\n"
    )
    assert not (results / "report.md").exists()


def test_reuse_refuses_another_version_of_the_paper_experiment(results, tmp_path, capsys):
    paper = load_experiment("paper")
    copy = relabelled(results, tmp_path, name="paper", file=str(paper.path), sha256="0" * 64)
    assert main(["reproduce", "--reuse", "--out", str(copy)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert (
        f"{copy} holds a run of another version of {paper.path} (SHA-256 0000000000000000…" in err
    )
    assert not (copy / "report.md").exists()
    manifest = json.loads((copy / MANIFEST).read_text())
    manifest["experiment"]["sha256"] = paper.text_sha256
    (copy / MANIFEST).write_text(json.dumps(manifest))
    # The paper experiment's identity: --quick narrows it otherwise; without, it is reported.
    assert main(["reproduce", "--reuse", "--quick", "--out", str(copy)]) == 2
    assert "holds a run with other settings" in capsys.readouterr().err
    assert main(["reproduce", "--reuse", "--out", str(copy)]) == 0
    assert (copy / "report.md").exists()
