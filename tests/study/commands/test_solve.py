"""``study solve`` through the real command-line entry point."""

from __future__ import annotations

import json

import pytest
from PIL import Image

from study import cli
from study.figures import style


def run(capsys, *argv):
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_solve_json(capsys):
    status, out, err = run(
        capsys, "solve", "arena", "--start", "1,11", "--goal", "40,40", "--planner", "jps", "--json"
    )
    # A cold cache announces its compilation; nothing else is said.
    assert status == 0 and not [line for line in err.splitlines() if "compiling" not in line]
    data = json.loads(out)
    assert data["solved"] is True and data["planner"] == "jps"
    assert data["path"][0] == [1, 11] and data["path"][-1] == [40, 40]
    for key in ("waypoints", "cost", "length_cells", "expansions", "generated", "time_s"):
        assert key in data
    assert data["length_m"] == pytest.approx(data["length_cells"] * data["resolution_m"])


def test_solve_summary_and_params(capsys):
    status, out, _ = run(
        capsys,
        "solve",
        "arena",
        "--start",
        "1,11",
        "--goal",
        "40,40",
        "--planner",
        "bidirectional-astar",
        "--param",
        "movement=4",
        "--param",
        "stop=first-meeting",
    )
    assert status == 0
    assert out.startswith("bidirectional-astar on arena: solved, cost ")


def test_unreachable_goal_exits_zero(capsys, tmp_path):
    path = tmp_path / "split.map"
    path.write_text("type octile\nheight 3\nwidth 3\nmap\n.@.\n.@.\n.@.\n")
    status, out, _ = run(
        capsys,
        "solve",
        str(path),
        "--start",
        "0,0",
        "--goal",
        "2,2",
        "--planner",
        "astar",
        "--json",
    )
    assert status == 0
    data = json.loads(out)
    assert data["solved"] is False and data["status"] == "no-path" and data["cost"] is None


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--planner", "a-star"], "unknown planner 'a-star'; valid planners: dijkstra, astar"),
        (["--planner", "jps", "--param", "speed=fast"], "no parameter 'speed'"),
        (["--planner", "jps", "--param", "movement"], "must be KEY=VALUE"),
        (["--planner", "jps", "--param", "movement=6"], "valid values: '4', '8'"),
        (["--planner", "jps", "--start", "0,0"], "start (0, 0) is on a blocked cell"),
        (["--planner", "jps", "--goal", "99,1"], "goal (99, 1) is outside the 49x49 map"),
        (["--planner", "jps", "--start", "1;11"], "--start must be X,Y"),
    ],
)
def test_user_errors_are_one_line_and_status_2(capsys, argv, message):
    base = {"--start": "1,11", "--goal": "40,40"}
    for flag in ("--start", "--goal"):
        if flag in argv:
            base.pop(flag)
    args = ["solve", "arena", *[x for kv in base.items() for x in kv], *argv]
    status, out, err = run(capsys, *args)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and message in err


def test_unknown_map_is_a_user_error(capsys):
    status, _, err = run(
        capsys, "solve", "nowhere", "--start", "0,0", "--goal", "1,1", "--planner", "jps"
    )
    assert status == 2 and err.count("\n") == 1 and "nowhere" in err


def test_png(capsys, tmp_path):
    png = tmp_path / "search.png"
    status, _, _ = run(
        capsys,
        "solve",
        "paper-20x20",
        "--start",
        "0,0",
        "--goal",
        "19,19",
        "--planner",
        "astar",
        "--png",
        str(png),
    )
    assert status == 0
    with Image.open(png) as image:
        assert image.size == (800, 800)
        colours = {c for _, c in image.getcolors(maxcolors=10_000)}
    rgb = {
        name: tuple(int(getattr(style, name)[i : i + 2], 16) for i in (1, 3, 5))
        for name in ("PATH", "SEARCHED", "START", "GOAL")
    }
    # the figures' colours: the start blue, apart from the green path
    assert set(rgb.values()) <= colours and rgb["START"] != rgb["PATH"]
