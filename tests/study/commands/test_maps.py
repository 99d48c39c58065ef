"""``study maps list`` / ``study maps show`` and the one-line error contract."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import maps
from study.cli import main


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_list_paper_family(capsys):
    status, out, err = run(capsys, "maps", "list", "--family", "paper")
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].split()[:2] == ["name", "family"]
    assert [line.split()[0] for line in lines[1:]] == ["paper-10x10", "paper-20x20", "paper-50x50"]
    free = int(lines[1].split()[3])
    assert free == maps.load("paper-10x10").free_cells


def test_show_renders_obstacles_black(tmp_path, capsys):
    png = tmp_path / "m.png"
    status, out, _ = run(capsys, "maps", "show", "paper-10x10", "--png", str(png), "--scale", "3")
    assert status == 0 and "paper-10x10 10x10 cells" in out
    image = np.asarray(Image.open(png).convert("L"))
    assert image.shape == (30, 30)
    occupancy = maps.load("paper-10x10").occupancy
    # sample each cell's centre pixel
    np.testing.assert_array_equal(image[1::3, 1::3] == 0, occupancy)


def test_show_a_file_with_loader_options(tmp_path, capsys):
    path = tmp_path / "m.npy"
    np.save(path, np.eye(3, dtype=bool))
    png = tmp_path / "m.png"
    status, _, err = run(
        capsys, "maps", "show", str(path), "--png", str(png), "-o", "resolution_m=0.1"
    )
    assert status == 0 and err == ""
    assert Image.open(png).size[0] > 0


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (("maps", "show", "no-such-map", "--png", "x.png"), "no such file or catalogue map"),
        (("maps", "show", "paper-10x10", "--png", "x.png", "-o", "oops"), "must be KEY=VALUE"),
        (("maps", "show", "paper-10x10", "--png", "x.png", "-o", "level=L1"), "does not apply"),
        (("maps", "show", "paper-10x10", "--png", "/no/such/dir/x.png"), "cannot write"),
    ],
)
def test_user_errors_are_one_line_with_status_2(capsys, argv, fragment):
    status, _, err = run(capsys, *argv)
    assert status == 2
    assert err.count("\n") == 1 and fragment in err and "Traceback" not in err


def test_bad_map_file_through_the_installed_command(tmp_path):
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 1\nwidth 2\nmap\n.x\n")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "study.cli",
            "maps",
            "show",
            str(bad),
            "--png",
            str(tmp_path / "o.png"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().endswith(
        f"{bad}:5: unknown terrain character 'x' at column 1; "
        "expected one of '.', 'G' (free), '@', 'O', 'T' (blocked), "
        "'S' (swamp), 'W' (water)"
    )
    assert proc.stderr.count("\n") == 1
