"""Wrong units, a wrong mass and odd CSV exports are caught with the likely cause, not accepted."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.errors import FeatureError
from astropark.trials.consistency import TrialConsistencyError
from astropark.trials.preprocess import prepare_trial
from astropark.trials.reference import generate_trial
from astropark.trials.trial import read_trial, read_trial_csv, write_trial_csv


@pytest.fixture(scope="module")
def trial():
    return generate_trial(seed=4)


def _csv(tmp_path, trial, *, position_scale=1.0, force_scale=1.0, comments=(), velocity=False, name="t.csv"):
    df = trial.to_dataframe()
    df["position_m"] *= position_scale
    df["force_n"] *= force_scale
    if velocity:
        df["velocity_m_s"] = np.gradient(df["position_m"].to_numpy(), df["time_s"].to_numpy())
    p = tmp_path / name
    head = "".join(f"# {c}\n" for c in comments) + f"# mass_kg: {trial.mass_kg}\n"
    p.write_text(head + df.to_csv(index=False))
    return p


def test_position_in_millimetres_is_named(tmp_path, trial):
    p = _csv(tmp_path, trial, position_scale=1e3)
    with pytest.raises(TrialConsistencyError, match="position looks like millimetres.*# position_units: mm"):
        prepare_trial(read_trial_csv(p))
    fixed = prepare_trial(read_trial(p, position_units="mm")).features
    meta = prepare_trial(
        read_trial_csv(_csv(tmp_path, trial, position_scale=1e3, comments=["position_units: mm"]))
    ).features
    ref = prepare_trial(trial).features
    for f in (fixed, meta):
        assert f.v0_m_s == pytest.approx(ref.v0_m_s, rel=1e-9)
        assert f.parking_distance_m == pytest.approx(ref.parking_distance_m, rel=1e-9)


def test_force_in_kilonewtons_is_named(tmp_path, trial):
    p = _csv(tmp_path, trial, force_scale=1e-3)
    with pytest.raises(TrialConsistencyError, match="force looks like kilonewtons.*--force-units kN"):
        prepare_trial(read_trial_csv(p))
    ok = prepare_trial(read_trial_csv(p, force_units="kN")).features
    assert ok.peak_force_n == pytest.approx(prepare_trial(trial).features.peak_force_n, rel=1e-6)


def test_wrong_mass_is_named_and_the_check_can_be_overridden(tmp_path, trial):
    p = _csv(tmp_path, trial)
    with pytest.raises(TrialConsistencyError, match="check the mass"):
        prepare_trial(read_trial_csv(p, mass_kg=8.0))
    assert prepare_trial(read_trial_csv(p, mass_kg=8.0), check_consistency=False).features.peak_force_n > 200


def test_velocity_column_of_the_same_data_gives_the_same_features(tmp_path, trial):
    a = prepare_trial(read_trial_csv(_csv(tmp_path, trial)))
    b = prepare_trial(read_trial_csv(_csv(tmp_path, trial, velocity=True, name="v.csv")))
    assert b.thresholds.v_stop_m_s == pytest.approx(a.thresholds.v_stop_m_s, rel=0.01)
    for key in ("v0_m_s", "peak_force_n", "stabilization_time_s", "parking_distance_m"):
        assert getattr(b.features, key) == pytest.approx(getattr(a.features, key), rel=0.01), key


def test_utf8_byte_order_mark_is_accepted(tmp_path, trial):
    p = write_trial_csv(trial, tmp_path / "plain.csv")
    bom = tmp_path / "excel.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + p.read_bytes())
    np.testing.assert_array_equal(read_trial_csv(bom).force_n, read_trial_csv(p).force_n)


def test_compression_logged_as_negative_force_is_named(tmp_path, trial):
    p = _csv(tmp_path, trial, force_scale=-1.0)
    with pytest.raises(FeatureError, match="logs compression as negative; negate the force column"):
        prepare_trial(read_trial_csv(p))


def test_bad_unit_names_the_source(tmp_path, trial):
    from astropark.errors import ParameterError

    with pytest.raises(ParameterError, match="'# position_units:' in t.csv must be one of mm, cm, m"):
        read_trial_csv(_csv(tmp_path, trial, comments=["position_units: inch"]))
    with pytest.raises(ParameterError, match="--force-units must be one of N, kN"):
        read_trial_csv(_csv(tmp_path, trial), force_units="lbf")
