"""Sweeps: spec validation, dispersion, storage and resume, cluster back ends."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from astropark.experiments.sweep import (
    SweepSpecError,
    execute_run,
    load_spec,
    read_results,
    run_sweep,
    stored_keys,
    summarize,
)

SMALL = """
[sweep]
name = "t"
seed = 5
samples = {samples}

[fixed]
scenario.duration_s = {duration}
expected.scaling = "travel-limited"

[random]
scenario.v_x_m_s = {{ uniform = [0.8, 1.3] }}
scenario.v_y_m_s = {{ uniform = [0.0, 0.1] }}
scenario.mass_kg = {{ uniform = [70.0, 90.0] }}
"""


def _spec(tmp_path: Path, samples: int = 4, duration: float = 0.15, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(SMALL.format(samples=samples, duration=duration))
    return p


@pytest.mark.parametrize(
    "body,match",
    [
        ("[fixed]\nscenario.warp_speed = 9.0\n", "unknown configuration key 'scenario.warp_speed'"),
        ("[fixed]\nwarp.speed = 9.0\n", "unknown configuration section 'warp'"),
        ("[fixed]\nmu_s = 0.5\n", "former name; use 'contact.mu_s'"),
        ("[fixed]\nscenario.mass_kg = -80.0\n", "scenario.mass_kg"),
        ("[fixed]\ncontroller.control_period_s = 0.0010025\n", "whole multiple"),
        ("[fixed]\ncontact.mu_s = 0.5\ncontact.mu_k = 0.7\n", "contact.mu_k"),
        ("[grid]\nscenario.mass_kg = []\n", "non-empty list"),
        ("[random]\nscenario.v_x_m_s = { triangle = [1, 2] }\n", "uniform"),
        ("[random]\nscenario.v_x_m_s = { uniform = [2.0, 1.0] }\n", "low < high"),
        ("[fixed]\nexpected.scaling = 'magic'\n", "expected.scaling"),
        ("[fixed]\nscenario.mass_kg = 80.0\n[grid]\nscenario.mass_kg = [60.0]\n", "both"),
        ("[sweep]\nsamples = 0\n", "samples"),
        ("[extra]\nx = 1\n", "unknown table"),
        ("[random]\nscenario.v_y_m_s = { uniform = [0, 1], per = 'scenario.v_x_m_s' }\n", "per must name"),
        ("[random]\nscenario.v_x_m_s = { uniform = [0, 1], within = [1, 0] }\n", "within needs low < high"),
        ("[random]\nscenario.v_x_m_s = { uniform = [0.5, 1], clip = 2 }\n", "unknown key.*clip"),
        ("[random]\nscenario.v_x_m_s = { uniform = [0.5, 1], within = [3, 4] }\n", "no draw within"),
    ],
)
def test_bad_specs_rejected_before_running(tmp_path, body, match):
    p = tmp_path / "bad.toml"
    p.write_text(body)
    with pytest.raises(SweepSpecError, match=match):
        load_spec(p)


def test_a_draw_per_another_within_bounds_is_uniform_over_the_region_left(tmp_path):
    """v_y as a share of v_x, redrawn until within +-0.3 m/s: every draw in the region, and
    the region filled (the share spans its range where v_x leaves it room)."""
    p = tmp_path / "per.toml"
    p.write_text(
        "[sweep]\nseed = 3\nsamples = 400\n[random]\n"
        "scenario.v_x_m_s = { uniform = [0.3, 2.0] }\n"
        "scenario.v_y_m_s = { uniform = [-0.35, 0.35], per = 'scenario.v_x_m_s', within = [-0.3, 0.3] }\n"
    )
    runs = load_spec(p).runs()
    vx = pd.Series([r.scenario.v_x_m_s for r in runs])
    vy = pd.Series([r.scenario.v_y_m_s for r in runs])
    share = vy / vx
    assert (share.abs() <= 0.35 + 1e-12).all()
    assert (vy.abs() <= 0.3).all()
    slow = vx < 0.8  # 0.35 v_x < 0.3: the share alone bounds v_y
    assert share[slow].min() < -0.3
    assert share[slow].max() > 0.3
    assert vy[~slow].abs().max() > 0.28
    assert [r.hash for r in runs] == [r.hash for r in load_spec(p).runs()]  # the same draws again


def test_runs_are_deterministic_and_keyed(tmp_path):
    a = load_spec(_spec(tmp_path, samples=6)).runs()
    b = load_spec(_spec(tmp_path, samples=6, name="t2.toml")).runs()
    assert [r.hash for r in a] == [r.hash for r in b]
    assert len({r.hash for r in a}) == 6


def test_grid_times_draws(tmp_path):
    p = tmp_path / "g.toml"
    p.write_text(
        SMALL.format(samples=3, duration=0.1)
        + "\n[grid]\ncontact.mu_s = [0.8, 0.9]\nsensing.angle_noise_rad = [0.0, 0.001]\n"
    )
    runs = load_spec(p).runs()
    assert len(runs) == 12
    assert {r.contact.mu_s for r in runs} == {0.8, 0.9}


def test_dispersion_reaches_the_simulation(tmp_path):
    runs = load_spec(_spec(tmp_path, samples=3, duration=0.1)).runs()
    rows = [execute_run(r) for r in runs]
    for r, row in zip(runs, rows, strict=False):
        # the sampled free-flight speed reaches the robot: its torso meets the wall at it (the
        # padded hands land with the body up to 1.14 m/s), or faster by the momentum of the
        # arms drawn back before touchdown above that (up to 7-10 %)
        assert 0.99 < row["robot_v0_m_s"] / r.scenario.v_x_m_s < 1.12
        assert row["key"] == r.hash
        assert row["scenario.mass_kg"] == r.scenario.mass_kg
    # the sampled mass reaches the expected model (its force scales with m v0)
    assert len({round(row["robot_v0_m_s"], 6) for row in rows}) == 3
    forces = [row["expected_peak_force_n"] for row in rows]
    assert len(set(round(f, 6) for f in forces)) == 3


def test_noise_and_contact_parameters_reach_the_simulation():
    from astropark.config import ParkingConfig

    base = ParkingConfig().replace({"scenario.duration_s": 0.1, "scenario.v_x_m_s": 1.0, "sensing.seed": 1})
    quiet = execute_run(base)
    noisy = execute_run(base.replace({"sensing.velocity_noise_m_s": 0.05}))
    stiff = execute_run(base.replace({"contact.k_n_per_m_e": 5e6}))
    assert noisy["robot_peak_force_n"] != quiet["robot_peak_force_n"]
    assert stiff["robot_peak_force_n"] != quiet["robot_peak_force_n"]


def test_resume_skips_finished_and_refuses_changed_spec(tmp_path):
    spec = load_spec(_spec(tmp_path, samples=3, duration=0.1))
    out = tmp_path / "out"
    assert run_sweep(spec, out) == (0, 3)
    assert run_sweep(spec, out) == (3, 0)
    df = read_results(out)
    assert sorted(df["key"]) == sorted(r.hash for r in spec.runs())
    other_path = _spec(tmp_path, samples=4, duration=0.1, name="other.toml")
    other_path.write_text(other_path.read_text().replace("seed = 5", "seed = 6"))
    other = load_spec(other_path)
    with pytest.raises(SweepSpecError, match="different sweep.*3 stored runs are not runs of this spec"):
        run_sweep(other, out)
    assert run_sweep(other, out, restart=True) == (0, 4)
    assert summarize(read_results(out))["runs"] == 4


def test_growing_a_sweep_keeps_the_stored_runs(tmp_path):
    """Raising samples from 3 to 5 runs only the 2 new draws; the first 3 keep their keys."""
    out = tmp_path / "grow"
    small = load_spec(_spec(tmp_path, samples=3, duration=0.1))
    big = load_spec(_spec(tmp_path, samples=5, duration=0.1, name="big.toml"))
    assert [r.hash for r in big.runs()[:3]] == [r.hash for r in small.runs()]
    assert run_sweep(small, out) == (0, 3)
    assert run_sweep(big, out) == (3, 2)
    assert len(read_results(out)) == 5


def test_code_fingerprint_ignores_comments_docstrings_and_reporting(tmp_path):
    from astropark.experiments.sweep_store import RESULT_CODE, _code_text

    a, b, c = (tmp_path / n for n in ("a.py", "b.py", "c.py"))
    a.write_text('"""Doc."""\n\ndef f(x):\n    return 2 * x\n')
    b.write_text('"""Other doc."""\n# a comment\n\ndef f(x):\n    """Twice."""\n    return 2 * x  # why\n')
    c.write_text("def f(x):\n    return 3 * x\n")
    assert _code_text(a) == _code_text(b) != _code_text(c)
    assert not any(part.startswith(("reporting", "cli")) for part in RESULT_CODE)


@pytest.mark.slow
def test_unreachable_dask_scheduler_leaves_nothing_behind(tmp_path):
    spec = load_spec(_spec(tmp_path, samples=1, duration=0.05))
    out = tmp_path / "nowhere"
    with pytest.raises(OSError):
        run_sweep(spec, out, cluster="tcp://127.0.0.1:9")
    assert not out.exists()


@pytest.mark.slow
def test_interrupted_sweep_says_how_to_resume(tmp_path):
    spec_path = _spec(tmp_path, samples=40, duration=1.0)  # several seconds of runs: the signal lands mid-sweep
    out = tmp_path / "int"
    cmd = [sys.executable, "-m", "astropark", "sweep", str(spec_path), "--out", str(out), "--workers", "1"]
    # as a terminal's Ctrl-C: a process started in the background of a non-interactive shell (as
    # CI may start the tests) inherits SIGINT ignored, and Python then never raises KeyboardInterrupt
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.time() + 120
    while time.time() < deadline and len(stored_keys(out)) < 1:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert len(stored_keys(out)) < 40, "the sweep finished before the signal: the test did not interrupt it"
    assert proc.returncode == 130
    assert "interrupted:" in err
    assert "runs are stored in" in err
    assert "again to resume" in err
    assert "Traceback" not in err


@pytest.mark.slow
def test_killed_sweep_resumes_without_loss_or_duplicates(tmp_path):
    spec_path = _spec(tmp_path, samples=40, duration=1.0)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "astropark", "sweep", str(spec_path), "--out", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(stored_keys(out)) < 2:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = stored_keys(out)
    expected = {r.hash for r in load_spec(spec_path).runs()}
    assert 2 <= len(partial) < len(expected), "the kill should land mid-sweep"
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    files = list((out / "parts").glob("run-*.parquet"))
    assert stored_keys(out) == expected
    assert len(files) == len(expected)
    assert not list((out / "parts").glob(".tmp-*"))
    df = read_results(out)
    assert df["key"].is_unique
    assert set(df["key"]) == expected


NUMERIC = ["robot_peak_force_n", "robot_stabilization_time_s", "robot_parking_distance_m", "gamma"]


def _compare(a: pd.DataFrame, b: pd.DataFrame) -> None:
    a = a.sort_values("key").reset_index(drop=True)
    b = b.sort_values("key").reset_index(drop=True)
    assert list(a["key"]) == list(b["key"])
    pd.testing.assert_frame_equal(a[NUMERIC], b[NUMERIC])


@pytest.mark.slow
def test_dask_local_cluster_gives_identical_results(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    spec = load_spec(_spec(tmp_path, samples=3, duration=0.1))
    run_sweep(spec, tmp_path / "local", workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as lc:
        run_sweep(spec, tmp_path / "dask", cluster=lc.scheduler_address)
    _compare(read_results(tmp_path / "local"), read_results(tmp_path / "dask"))


@pytest.mark.slow
def test_local_ray_gives_identical_results(tmp_path):
    pytest.importorskip("ray")
    spec = load_spec(_spec(tmp_path, samples=3, duration=0.1))
    run_sweep(spec, tmp_path / "local", workers=1)
    run_sweep(spec, tmp_path / "ray", cluster="ray")
    _compare(read_results(tmp_path / "local"), read_results(tmp_path / "ray"))


def test_outcome_classes():
    from astropark.experiments.sweep import outcome

    base = {"failed": False, "failure_kind": None, "final_vx_m_s": 0.001, "final_vy_m_s": 0.002, "final_yaw_deg": 0.5}
    assert outcome(base) == "parked"
    # at rest and square is part of the run's own verdict (its failure), not re-judged here
    unsettled = base | {"failed": True, "failure_kind": "NOT_SETTLED", "final_vy_m_s": 0.05}
    assert outcome(unsettled) == "not at rest and square at the end"
    assert outcome(base | {"failed": True, "failure_kind": "HAND_LEFT_WALL"}) == "a hand left the wall"
    assert outcome(base | {"failed": True, "failure_kind": "TRAVEL_LIMIT"}) == "travel beyond s_max"


def test_summary_cli(tmp_path, capsys):
    import json as _json

    from astropark.cli import main

    spec = load_spec(_spec(tmp_path, samples=2, duration=0.1))
    run_sweep(spec, tmp_path / "o")
    with pytest.raises(SystemExit) as exc:
        main(["sweep-summary", str(tmp_path / "o"), "--json"])
    assert exc.value.code == 0
    doc = _json.loads(capsys.readouterr().out)
    assert set(doc) == {"runs", "parked", "bar_passed", "failed_by_reason", "gamma_quantiles", "figures"}
    assert doc["runs"] == 2
    assert len(doc["figures"]) == 2
    assert all(Path(f).exists() for f in doc["figures"])


def test_sweep_cli_bad_spec_is_one_line(tmp_path, capsys):
    from astropark.cli import main

    p = tmp_path / "bad.toml"
    p.write_text("[fixed]\nscenario.foo = 1\n")
    with pytest.raises(SystemExit) as exc:
        main(["sweep", str(p), "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert err.count("\n") == 1
    assert "unknown configuration key 'scenario.foo'" in err


def test_results_of_different_code_are_not_mixed(tmp_path, monkeypatch):
    import astropark.experiments.sweep_store as sw

    spec = load_spec(_spec(tmp_path, samples=1, duration=0.05))
    run_sweep(spec, tmp_path / "o")
    monkeypatch.setattr(sw, "code_fingerprint", lambda: "changed-code")
    with pytest.raises(SweepSpecError, match="different code"):
        run_sweep(spec, tmp_path / "o")
    assert run_sweep(spec, tmp_path / "o", restart=True) == (0, 1)


@pytest.mark.parametrize("cluster,name", [("tcp://127.0.0.1:1", "Dask"), ("ray", "Ray")])
def test_a_missing_cluster_extra_is_one_line_with_the_install(tmp_path, monkeypatch, capsys, cluster, name):
    """Without the cluster extra, --cluster ends with one line naming the back end and the
    install command, exit status 2, and nothing written."""
    import importlib.util

    from astropark.cli.main import main

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util,
        "find_spec",
        lambda mod, *a: None if mod.split(".")[0] in ("dask", "ray") else real(mod, *a),
    )
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exc:
        main(["sweep", str(_spec(tmp_path, samples=1)), "--out", str(out), "--cluster", cluster])
    err = capsys.readouterr().err.strip().splitlines()
    assert exc.value.code == 2
    assert len(err) == 1
    assert name in err[0]
    assert 'pip install -e ".[cluster]"' in err[0]
    assert not (out / "parts").exists() or not any((out / "parts").iterdir())


def test_a_spec_written_by_to_toml_reads_back_equal(tmp_path):
    """Specs built in code are written as files that load to the same spec (strings escaped)."""
    from astropark.experiments.sweep_spec import spec_from_tables

    spec = spec_from_tables(
        {
            "sweep": {"name": 'odd "name"\\x', "seed": 3, "samples": 2},
            "fixed": {"expected.scaling": "travel-limited", "robot.mjcf": "builtin"},
            "grid": {"contact.mu_s": [0.8, 0.9]},
            "random": {
                "scenario.v_x_m_s": {"uniform": [0.6, 1.6]},
                "scenario.v_y_m_s": {"uniform": [-0.3, 0.3], "per": "scenario.v_x_m_s", "within": [-0.2, 0.2]},
            },
        }
    )
    path = tmp_path / "s.toml"
    path.write_text(spec.to_toml())
    back = load_spec(path)
    assert back == spec
    assert [r.hash for r in back.runs()] == [r.hash for r in spec.runs()]


def test_fewer_samples_are_the_first_draws_of_the_spec():
    """`with_samples(n)` keeps the spec's first n draws and seeds (the report's short envelope
    is a prefix of the full one)."""
    spec = load_spec("envelope")
    short = spec.with_samples(12)
    assert short.samples == 12
    assert short.fingerprint != spec.fingerprint
    assert [r.hash for r in short.runs()] == [r.hash for r in spec.runs()][:12]


def test_rows_say_how_far_apart_the_hands_landed():
    from types import SimpleNamespace

    from astropark.experiments.sweep import _stagger_s

    assert _stagger_s(SimpleNamespace(contact_time_s={"left": 0.120, "right": 0.165})) == pytest.approx(0.045)
    assert _stagger_s(SimpleNamespace(contact_time_s={"left": 0.120})) is None
    assert _stagger_s(None) is None
