"""The embedded synthetic reference trial is calibrated to the paper's human."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.constants import TABLE_IV
from astropark.trials.reference import (
    DEFAULT_SEED,
    ArmModelParams,
    calibrate,
    clean_reference_features,
    generate_trial,
    reference_trial,
)


def test_reference_is_labelled_synthetic():
    trial = reference_trial()
    assert trial.metadata["synthetic"] == "true"
    assert "synthetic" in trial.source
    assert trial.mass_kg == 80.0


def test_reference_features_match_paper_human(prepared_reference):
    f = prepared_reference.features
    assert f.v0_m_s == pytest.approx(1.0716, rel=0.01)
    assert f.peak_force_n == pytest.approx(TABLE_IV["peak_force_n"][0], rel=0.01)
    assert f.stabilization_time_s == pytest.approx(TABLE_IV["stabilization_time_s"][0], rel=0.01)
    assert f.parking_distance_m == pytest.approx(TABLE_IV["parking_distance_m"][0], rel=0.01)
    assert f.velocity_fluctuation_m_s2 == pytest.approx(TABLE_IV["velocity_fluctuation_m_s2"][0], rel=0.05)


def test_embedded_file_is_regenerable_from_its_seed():
    embedded = reference_trial()
    fresh = generate_trial(seed=int(embedded.metadata["seed"]))
    assert int(embedded.metadata["seed"]) == DEFAULT_SEED
    np.testing.assert_allclose(embedded.force_n, fresh.force_n, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(embedded.position_m, fresh.position_m, rtol=1e-8, atol=1e-9)


def test_generator_is_deterministic_per_seed():
    a, b, c = generate_trial(seed=3), generate_trial(seed=3), generate_trial(seed=4)
    assert np.array_equal(a.force_n, b.force_n)
    assert not np.array_equal(a.force_n, c.force_n)


def test_arm_model_is_not_the_expected_model_and_stops_for_real():
    rec = __import__("astropark.trials.reference", fromlist=["simulate_arm"]).simulate_arm(ArmModelParams())
    # the body comes to a real stop (velocity ~0), not an exponential creep
    assert abs(rec.velocity_m_s[-1]) < 1e-4
    assert rec.force_n[-1] < 1e-2


def test_default_parameters_are_the_calibrated_ones():
    clean = clean_reference_features()
    assert clean.peak_force_n == pytest.approx(247.0, rel=1e-3)
    assert clean.stabilization_time_s == pytest.approx(0.785, rel=1e-3)
    assert clean.parking_distance_m == pytest.approx(0.3373, rel=1e-3)


@pytest.mark.slow
def test_calibration_reproduces_defaults():
    start = ArmModelParams(k_n_per_m=700.0, c0_n_s_per_m=120.0, yield_force_n=14.0, handover_s=0.22)
    p = calibrate(start)
    f = clean_reference_features(p)
    assert f.peak_force_n == pytest.approx(247.0, rel=2e-3)
    assert f.parking_distance_m == pytest.approx(0.3373, rel=2e-3)
