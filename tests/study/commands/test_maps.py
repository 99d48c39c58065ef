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


def flow_aliases(levels: int) -> str:
    """A YAML flow list whose last item stands for 9**levels ones, through nested aliases."""
    items = ["&a0 [" + ", ".join(["1"] * 9) + "]"]
    items += [f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, levels)]
    return "[" + ", ".join(items) + "]"


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (("--scale", "0"), "--scale must be at least 1 pixel per cell, got 0"),
        (("--scale", "-3"), "--scale must be at least 1 pixel per cell, got -3"),
        (
            ("--scale", "100000"),
            "a 3x3 map at 100000 pixels a cell is a 90,000,000,000-pixel picture, more than "
            "the 67,108,864 allowed; --scale 2730 or less fits",
        ),
        # About 600,000 values, under the loader's budget: read, then refused in a short line.
        (("-o", f"resolution_m={flow_aliases(6)}"), "resolution_m must be a positive number"),
        # Nine levels, 387 million values: refused before anything is built.
        (("-o", f"resolution_m={flow_aliases(9)}"), "aliases expand to more than 2,000,000"),
    ],
    ids=["scale-0", "scale-negative", "scale-huge", "aliased-option", "alias-bomb-option"],
)
def test_hostile_show_arguments_are_one_short_line(tmp_path, capsys, extra, fragment):
    path = tmp_path / "m.npy"
    np.save(path, np.eye(3, dtype=bool))
    png = tmp_path / "m.png"
    argv = ("maps", "show", str(path), "--png", str(png), "-o", "resolution_m=0.1", *extra)
    if extra[0] == "-o":  # the option replaces the valid resolution
        argv = ("maps", "show", str(path), "--png", str(png), *extra)
    status, _, err = run(capsys, *argv)
    assert status == 2 and not png.exists()
    assert err.count("\n") == 1 and fragment in err and len(err) < 500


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
