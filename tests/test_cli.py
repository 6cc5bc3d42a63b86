"""The command line: JSON contracts and one-line errors with exit status 2."""

from __future__ import annotations

import json

import pytest

from astropark.cli import main
from astropark.reference import generate_trial
from astropark.trial import write_trial_csv

FEATURE_KEYS = {"v0_m_s", "peak_force_n", "peak_time_s", "stabilization_time_s", "parking_distance_m",
                "velocity_fluctuation_m_s2"}


def run(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    cap = capsys.readouterr()
    return exc.value.code, cap.out, cap.err


def test_fit_json_contract(capsys):
    code, out, err = run(["fit", "--json", "--method", "paper"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["method"] == "paper"
    assert set(doc["parameters"]) == {"k_n_per_m", "t_s_s", "c_ts_n_s_per_m", "s_c_n_s_per_m2", "mass_kg", "v0_m_s"}
    assert set(doc["trial"]) == FEATURE_KEYS and set(doc["model"]) == FEATURE_KEYS
    assert doc["gamma"] > 1.0


def test_fit_table_output(capsys):
    code, out, _ = run(["fit"], capsys)
    assert code == 0
    assert "SYNTHETIC" in out and "refined" in out and "Gamma" in out


def test_evaluate_json_contract(tmp_path, capsys):
    run_file = write_trial_csv(generate_trial(seed=3), tmp_path / "run.csv")
    human = write_trial_csv(generate_trial(seed=4), tmp_path / "human.csv")
    code, out, err = run(["evaluate", str(run_file), "--human", str(human), "--json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc) == {"gamma", "gamma_f", "gamma_t", "gamma_s", "gamma_v", "failed", "reason"}
    assert abs(doc["gamma"] - 1.0) < 0.02 and doc["failed"] is False


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["fit", "--method", "magic"], "--method"),
        (["fit", "--bogus"], "No such option"),
        (["fit", "/no/such/file.csv"], "not found"),
        (["fit", "--mass-kg", "-3"], "mass_kg"),
        (["fit", "--mass-kg", "abc"], "--mass-kg"),
        (["evaluate"], "Missing argument"),
        (["frobnicate"], "No such command"),
    ],
)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2
    assert err.count("\n") == 1 and needle in err
    assert "Traceback" not in err


def test_bad_trial_file_cli(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("# mass_kg: 80\ntime_s,force_n\n0,1\n")
    code, _, err = run(["fit", str(bad)], capsys)
    assert code == 2 and "missing required column" in err and err.count("\n") == 1
