"""The commands that the pages tell a reader to type, run exactly as the pages show them.

Each tested block is a MyST ``code-block`` with a ``:name:``; its lines are read from the page's
source and run one by one with bash, in a fresh folder that holds the checkout's ``.venv``,
``maps`` and ``docs`` (as links), so that they run as from the checkout without writing into it.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
TIMEOUT_S = 600


def page_commands(page: str, name: str) -> list[str]:
    """The command lines of the code block called ``name`` on ``page`` (a path under docs/)."""
    text = (DOCS / page).read_text(encoding="utf-8")
    match = re.search(
        r"^```\{code-block\} sh\n:name: " + re.escape(name) + r"\n\n(.*?)^```$",
        text,
        flags=re.DOTALL | re.MULTILINE,
    )
    assert match, f"{page} has no code block named {name!r}"
    lines = [line for line in match.group(1).splitlines() if line.strip()]
    assert lines, f"the block {name!r} of {page} is empty"
    return lines


@pytest.fixture
def checkout_copy(tmp_path: Path) -> Path:
    if not (ROOT / ".venv" / "bin" / "study").exists():
        pytest.skip("the pages' commands run .venv/bin/study: run `make .venv` first")
    for name in (".venv", "maps", "docs"):
        (tmp_path / name).symlink_to(ROOT / name)
    return tmp_path


def run_lines(lines: list[str], folder: Path) -> None:
    for line in lines:
        done = subprocess.run(
            ["bash", "-c", line], cwd=folder, capture_output=True, text=True, timeout=TIMEOUT_S
        )
        assert done.returncode == 0, f"{line}\nexit {done.returncode}\n{done.stdout}\n{done.stderr}"


def test_quick_start_runs_as_shown(checkout_copy):
    lines = page_commands("getting-started/quickstart.md", "quick-start-commands")
    run_lines(lines, checkout_copy)
    # What the page tells the reader to open.
    report = checkout_copy / "results" / "first" / "report.html"
    assert report.is_file() and 'id="the-paper-s-claims"' in report.read_text(encoding="utf-8")


def test_own_building_walkthrough_checks_as_shown(checkout_copy):
    lines = page_commands("own-building.md", "own-building-look")
    lines += page_commands("own-building.md", "own-building-plan")
    run_lines(lines, checkout_copy)
    for png in ("small-house.png", "hotel-L1.png"):
        assert (checkout_copy / png).read_bytes().startswith(b"\x89PNG")
