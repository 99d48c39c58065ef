"""A user's mistake is one line on stderr, whatever the names it quotes."""

from __future__ import annotations

from study import cli


def test_a_file_name_with_a_line_break_stays_on_one_line(tmp_path, capsys):
    missing = tmp_path / "two\nlines.map"
    status = cli.main(["maps", "show", str(missing), "--png", str(tmp_path / "x.png")])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1 and "two\\nlines.map" in err
