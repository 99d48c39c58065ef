"""Damaged and unwritable results folders: one line naming the file and what to do, exit
status 2, the data left as it was — through the `study` command line."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from study.cli import main
from study.experiment import load_experiment
from study.run.provenance import provenance
from study.run.runner import run_study
from tests.study.run.test_interrupts import EXPERIMENT, InProcessBackend, in_process_backend


@pytest.fixture(scope="module")
def experiment_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("experiment") / "small.yaml"
    path.write_text(EXPERIMENT)
    return path


@pytest.fixture(scope="module")
def finished(experiment_file, tmp_path_factory) -> Path:
    """A complete results folder of the small experiment."""
    out = tmp_path_factory.mktemp("finished") / "out"
    assert not run_study(load_experiment(experiment_file), out, InProcessBackend()).failures
    return out


@pytest.fixture()
def in_process(monkeypatch):
    in_process_backend(monkeypatch)


def snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def one_line_error(capsys, command: str, *needles: str) -> str:
    err = capsys.readouterr().err
    assert err.startswith(f"study {command}: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, err
    return err


def damage_part(out: Path) -> Path:
    path = sorted((out / "units").glob("*.parquet"))[0]
    path.write_bytes(b"PAR1 not really")
    return path


def damage_database(out: Path) -> Path:
    path = out / "results.db"
    path.write_bytes(b"SQLite format 3\x00" + b"\xff" * 200)
    return path


def damage_manifest(out: Path) -> Path:
    path = out / "manifest.json"
    path.write_text('{"experiment": ')
    return path


def list_manifest(out: Path) -> Path:
    path = out / "manifest.json"
    path.write_text("[1, 2]\n")
    return path


@pytest.mark.parametrize("damage", [damage_part, damage_database, damage_manifest, list_manifest])
@pytest.mark.parametrize("command", ["run", "report"])
def test_a_damaged_file_is_one_line_and_the_folder_stays(
    finished, experiment_file, tmp_path, capsys, in_process, damage, command
):
    out = tmp_path / "out"
    shutil.copytree(finished, out)
    damaged = damage(out)
    before = snapshot(out)
    if command == "run":
        args = ["run", str(experiment_file), "--out", str(out), "--resume"]
    else:
        args = ["report", str(out), "--out", str(tmp_path / "report")]
    assert main(args) == 2
    one_line_error(capsys, command, str(damaged), "restore it")
    assert snapshot(out) == before


def test_out_under_a_regular_file_is_refused_in_one_line(experiment_file, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("a file, not a folder\n")
    out = blocker / "results"
    assert main(["run", str(experiment_file), "--out", str(out)]) == 2
    one_line_error(capsys, "run", str(blocker), "choose another --out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_an_out_path_that_is_not_utf8_is_refused_in_one_line(experiment_file, tmp_path, capsys):
    out = Path(os.fsdecode(os.fsencode(tmp_path) + b"/results-\xff"))
    assert main(["run", str(experiment_file), "--out", str(out)]) == 2
    one_line_error(capsys, "run", "results-\\xff", "not UTF-8", "choose another --out")
    assert list(tmp_path.iterdir()) == []


def test_a_refused_out_is_left_as_it_was(finished, experiment_file, tmp_path, capsys):
    # Not empty, no --resume: refused, and without a lock file left behind.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("my own file\n")
    assert main(["run", str(experiment_file), "--out", str(mine)]) == 2
    one_line_error(capsys, "run", str(mine), "--resume")
    assert sorted(p.name for p in mine.iterdir()) == ["notes.txt"]
    # A results folder resumed with another experiment file: refused, left as it was.
    out = tmp_path / "out"
    shutil.copytree(finished, out)
    (out / ".writer.lock").unlink()
    before = snapshot(out)
    other = tmp_path / "other.yaml"
    other.write_text(EXPERIMENT.replace("seed: 3", "seed: 4"))
    assert main(["run", str(other), "--out", str(out), "--resume"]) == 2
    one_line_error(capsys, "run", "different experiment")
    assert snapshot(out) == before


def without_root_powers(command: list[str]) -> list[str]:
    """``command`` run so that permission bits bind it: as root, without the capabilities that
    let root ignore them (``setpriv``, util-linux)."""
    if os.geteuid() != 0:
        return command
    if shutil.which("setpriv") is None:
        pytest.skip("running as root without setpriv, which the permission checks need")
    return ["setpriv", "--bounding-set=-dac_override,-dac_read_search", "--", *command]


def run_command(args: list[str]) -> subprocess.CompletedProcess:
    command = without_root_powers([sys.executable, "-P", "-m", "study.cli", *args])
    return subprocess.run(command, capture_output=True, text=True, timeout=300, check=False)


def as_of_now(out: Path) -> None:
    """Record the working tree as it is now in ``out``'s manifest: other people's edits since
    the folder was made would make the resuming process refuse it as other code."""
    manifest = json.loads((out / "manifest.json").read_text())
    facts = provenance.__wrapped__()  # not the cached facts of this process's start
    manifest["code"] = {"commit": facts["commit"], "diff_sha256": facts["diff_sha256"]}
    (out / "manifest.json").write_text(json.dumps(manifest))


def test_a_read_only_folder_is_refused_in_one_line(experiment_file, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    out.chmod(0o555)
    try:
        done = run_command(["run", str(experiment_file), "--out", str(out)])
    finally:
        out.chmod(0o755)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and str(out) in done.stderr, done.stderr
    assert "choose another --out" in done.stderr and list(out.iterdir()) == []


def test_a_read_only_database_is_refused_in_one_line(finished, experiment_file, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(finished, out)
    as_of_now(out)
    (out / "results.db").chmod(0o444)
    before = snapshot(out)
    done = run_command(["run", str(experiment_file), "--out", str(out), "--resume"])
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert f"{out / 'results.db'}: cannot be written" in done.stderr
    assert snapshot(out) == before
