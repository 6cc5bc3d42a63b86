"""`study --out` keeps every finished run: Ctrl-C says what was kept and a rerun resumes; its
tables fit 80 and 120 columns without splitting a number or a word."""

from __future__ import annotations

import json
import re

import pytest

from astropark.cli import main

STUDY = '[study]\nname = "S"\n\n[[case]]\nname = "b1-catch"\nscenario.start = "catch"\n'


def _cli(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    cap = capsys.readouterr()
    return exc.value.code, cap.out, cap.err


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    """A study of two runs interrupted after the first, as Ctrl-C would."""
    from astropark.experiments import studies

    d = tmp_path_factory.mktemp("study")
    (d / "s.toml").write_text(STUDY)
    real, calls = studies._row_only, []

    def once_then_ctrl_c(*args):
        calls.append(args)
        if len(calls) > 1:
            raise KeyboardInterrupt
        return real(*args)

    mp = pytest.MonkeyPatch()
    mp.setattr(studies, "_row_only", once_then_ctrl_c)
    try:
        with pytest.raises(SystemExit) as exc:
            main(["study", str(d / "s.toml"), "--out", str(d / "out")])
    finally:
        mp.undo()
    return d, exc.value.code


def test_ctrl_c_keeps_the_finished_runs_and_a_rerun_resumes(interrupted, capsys):
    d, code = interrupted
    capsys.readouterr()
    assert code == 130
    kept = json.loads((d / "out" / "study.json").read_text())
    assert len(kept) == 1
    assert kept[0]["scaling"] == "paper"
    code2, out, _ = _cli(["study", str(d / "s.toml"), "--out", str(d / "out")], capsys)
    assert "1 of 2 runs reused from" in out
    rows = json.loads((d / "out" / "study.json").read_text())
    assert [r["scaling"] for r in rows] == ["paper", "travel-limited"]
    assert rows[0] == kept[0]  # the stored run is reused, not run again
    assert code2 == (1 if any(r["failed"] for r in rows) else 0 if all(r["bar_passed"] for r in rows) else 3)


@pytest.mark.parametrize("width", [80, 120])
def test_study_tables_fit_without_splitting_numbers(interrupted, capsys, monkeypatch, width):
    from astropark.cli import common
    from astropark.cli.experiments import _print_study

    d, _ = interrupted
    main_rows = json.loads((d / "out" / "study.json").read_text())
    rows = main_rows + [dict(main_rows[0], scaling="travel-limited")]
    monkeypatch.setattr(common.out, "width", width)
    capsys.readouterr()
    _print_study(rows)
    out = capsys.readouterr().out
    lines = out.splitlines()
    table_lines = [line for line in lines if line[:1] in "┏┃┡│└"]
    assert table_lines
    assert max(len(line) for line in table_lines) <= width
    assert "travel-limited" in out
    assert "travel-li" not in out.replace("travel-limited", "")
    gamma = rows[0]["gamma"]
    assert re.search(rf"\b{re.escape(f'{gamma:.4g}')}\b", out), f"Gamma {gamma:.4g} split or missing"
    for r in rows:
        assert f"{r['robot']['peak_force_n']:.4g}" in out
