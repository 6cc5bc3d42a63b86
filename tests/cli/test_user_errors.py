"""What a new user trips over: each mistake ends with one line naming it (exit 2), work is
never done before the inputs are checked, and a run folder can be scored."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hands import RIGID_TOML

from astropark.cli import main


def run(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    cap = capsys.readouterr()
    return exc.value.code, cap.out, cap.err


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("run") / "b1"
    with pytest.raises(SystemExit) as exc:
        main(["run", "--out", str(d), "--json"])
    assert exc.value.code == 0  # B.1 parks and the default robot meets its human-likeness bar
    return d


def one_line_exit_2(argv, capsys, needle):
    code, _, err = run(argv, capsys)
    assert code == 2, err
    assert err.count("\n") == 1, err
    assert needle in err, err
    assert "Traceback" not in err, err
    return err


def test_evaluate_scores_a_run_folder_against_its_own_human(run_dir, capsys):
    code, out, err = run(["evaluate", str(run_dir), "--json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    summary = json.loads((run_dir / "summary.json").read_text())
    assert doc["human"].startswith("the run's human")
    assert doc["s_max_m"] == summary["s_max_m"]
    # `run` scores the robot cleaned like a measured trial: evaluate of its folder agrees
    # (up to the CSV's rounding of the signals)
    assert doc["gamma"] == pytest.approx(summary["robot"]["gamma"], abs=2e-3)
    # and `run` shows the cleaned features its Gamma comes from: the ones evaluate finds
    for key, value in summary["robot_cleaned"].items():
        if isinstance(value, float):
            assert doc["features"][key] == pytest.approx(value, rel=2e-3, abs=1e-4), key


def test_evaluate_defaults_to_the_embedded_reference(run_dir, capsys):
    code, out, _ = run(["evaluate", str(run_dir / "robot_trial.csv")], capsys)
    assert code == 0
    assert "embedded SYNTHETIC reference" in out


def test_evaluate_not_a_run_folder(tmp_path, capsys):
    one_line_exit_2(["evaluate", str(tmp_path)], capsys, "is not a run folder")


def test_animate_format_and_out_must_agree(run_dir, capsys):
    one_line_exit_2(
        ["animate", str(run_dir), "--format", "gif", "--out", str(run_dir / "a.mp4")], capsys, "does not end in .gif"
    )


def test_run_out_must_be_a_folder_checked_before_work(tmp_path, capsys):
    one_line_exit_2(["run", "--out", str(tmp_path / "x.txt")], capsys, "looks like a file name")
    existing = tmp_path / "exists"
    existing.write_text("")
    one_line_exit_2(["run", "--out", str(existing)], capsys, "exists and is not a folder")


def test_invalid_mujoco_gl_stops_only_what_needs_mujoco():
    """A fresh process (MuJoCo reads MUJOCO_GL when it is imported): commands that do not
    simulate work, and one that does ends with one line and exit status 2."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "MUJOCO_GL": "bogus"}

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "astropark", *args], env=env, capture_output=True, text=True, timeout=120
        )

    for args in (["--help"], ["config", "show"]):
        done = cli(*args)
        assert done.returncode == 0, done.stderr
    done = cli("run", "--duration-s", "0.1")
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "MUJOCO_GL='bogus' is not a value MuJoCo accepts" in lines[0]


def test_make_reference_refuses_to_overwrite(tmp_path, capsys):
    target = tmp_path / "ref.csv"
    target.write_text("keep me")
    one_line_exit_2(["make-reference", "--out", str(target)], capsys, "pass --force")
    assert target.read_text() == "keep me"
    code, _, _ = run(["make-reference", "--out", str(target), "--force"], capsys)
    assert code == 0
    assert target.read_text().startswith("#")


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["run", "--v0", "-1"], "--v0 (scenario.v_x_m_s) must be a finite number > 0, got -1"),
        (["study", "B.1", "--jobs", "0"], "--jobs must be >= 1"),
        (["sweep", "examples/sweep_small.toml", "--workers", "0"], "--workers must be >= 1"),
        (["compare", "--fault-draws", "-1"], "--fault-draws must be >= 0, got -1"),
        (["compare", "--samples", "0"], "--samples must be >= 1, got 0"),
    ],
)
def test_errors_name_the_option_typed_and_round_numbers(argv, needle, capsys):
    err = one_line_exit_2(argv, capsys, needle)
    assert "np.float64" not in err


def test_c3d_with_empty_point_units(tmp_path, capsys):
    import ezc3d
    import numpy as np

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("STERNUM",)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [""]
    pts = np.zeros((4, 1, 200))
    pts[3] = 1.0
    c3d["data"]["points"] = pts
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [1000.0]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ("F",)
    c3d["data"]["analogs"] = np.zeros((1, 1, 2000))
    path = tmp_path / "empty_units.c3d"
    c3d.write(str(path))
    one_line_exit_2(
        ["fit", str(path), "--marker", "STERNUM", "--force-channel", "F", "--mass-kg", "80"],
        capsys,
        "POINT:UNITS is empty; pass --position-units",
    )


def test_json_is_a_flag_in_help(capsys):
    code, out, _ = run(["run", "--help"], capsys)
    assert code == 0
    assert "--json " in out
    assert "<bool>" not in out


def test_explicit_matplotlib_renderer_is_not_called_a_fallback(run_dir, capsys):
    code, out, _ = run(
        ["animate", str(run_dir), "--renderer", "matplotlib", "--format", "gif", "--out", str(run_dir / "m.gif")],
        capsys,
    )
    assert code == 0
    assert "matplotlib renderer" in out
    assert "no GL context" not in out


def test_table_iv_fits_80_columns(tmp_path):
    import os
    import subprocess
    import sys

    env = dict(os.environ, COLUMNS="80")
    done = subprocess.run(
        # rigid hands: B.1 misses its bar, so the verdict line is the long one
        [sys.executable, "-m", "astropark", "run", "--config", str(RIGID_TOML), "--out", str(tmp_path / "r")],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert done.returncode == 3, done.stderr  # parked, the bar missed
    lines = done.stdout.splitlines()
    # every line fits, but the verdict: one logical line, for `tail -1` and scripts
    assert lines[-1].startswith("PARKED, quality bar missed:")
    assert max(len(line) for line in lines[:-1]) <= 80
    assert "…" not in done.stdout
    for label in ("f_max (N)", "t_d (s)", "s (m)", "Gamma"):
        assert any(label in line for line in lines), label


def test_outputs_are_checked_before_the_work(tmp_path, capsys):
    """An --out that cannot be written fails before simulating or rendering, and an existing
    run folder is not overwritten without --force."""
    one_line_exit_2(["study", "B.1", "--out", "/proc/astropark-x"], capsys, "cannot be written")
    one_line_exit_2(["animate", str(tmp_path), "--out", "/proc/x.mp4"], capsys, "its folder /proc cannot be written")
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "summary.json").write_text("{}")
    (run_dir / "animation.gif").write_text("old")
    one_line_exit_2(["run", "--out", str(run_dir)], capsys, "already holds a run; pass --force")
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    one_line_exit_2(["run", "--out", str(other), "--force"], capsys, "other files in it")
    assert (other / "notes.txt").read_text() == "keep me"


def test_force_replaces_a_run_and_leaves_nothing_stale(tmp_path, capsys):
    from astropark.cli.main import main

    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "summary.json").write_text("{}")
    (run_dir / "animation.gif").write_text("old")
    with pytest.raises(SystemExit):
        main(["run", "--set", "scenario.start=catch", "--out", str(run_dir), "--force"])
    capsys.readouterr()
    assert not (run_dir / "animation.gif").exists()
    assert json.loads((run_dir / "summary.json").read_text())["config"]["scenario"]["start"] == "catch"


def test_importing_the_package_changes_no_global_state():
    """`import astropark` and its report modules set no environment variable and leave
    matplotlib's backend as the program chose it (a fresh process)."""
    import os
    import subprocess
    import sys

    code = (
        "import os, matplotlib\n"
        "import astropark, astropark.reporting.report, astropark.reporting.plotting\n"
        "print('MUJOCO_GL' in os.environ, matplotlib.get_backend())\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"} | {"MPLBACKEND": "pdf"}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "pdf"]


@pytest.mark.parametrize(
    "key",
    ["scenario.v_z_m_s=0.3", "scenario.roll_rad=0.05", "scenario.pitch_rad=-0.05", "scenario.pitch_rate_rad_s=0.1"],
)
def test_a_planar_robot_refuses_an_arrival_out_of_its_plane(key, capsys, tmp_path):
    one_line_exit_2(["run", "--set", key, "--out", str(tmp_path / "r")], capsys, "must be 0 for a planar robot")
    assert not (tmp_path / "r").exists()  # refused before any work


def test_out_of_plane_angles_and_rates_are_bounded_like_yaw(capsys, tmp_path):
    one_line_exit_2(["run", "--set", "scenario.roll_rad=0.9", "--out", str(tmp_path / "r")], capsys, "+-0.5 rad")
    one_line_exit_2(["run", "--set", "scenario.roll_rate_rad_s=3", "--out", str(tmp_path / "r")], capsys, "+-2 rad/s")
