"""Contact detection, filtering and features on noisy data vs the clean signal."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.errors import FeatureError, ParameterError
from astropark.trials.preprocess import PreprocessOptions, noise_std, prepare_trial
from astropark.trials.reference import ArmModelParams, clean_reference_features, generate_trial
from astropark.trials.trial import Trial

ARM_VARIANTS = [
    ArmModelParams(),
    ArmModelParams(mass_kg=70.0, v0_m_s=0.8),
    ArmModelParams(mass_kg=95.0, v0_m_s=1.3, k_n_per_m=900.0),
]


@pytest.mark.parametrize("arm", ARM_VARIANTS, ids=["reference", "light-slow", "heavy-fast"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_noisy_features_match_clean(arm, seed):
    clean = clean_reference_features(arm)
    trial = generate_trial(arm, seed=seed, force_noise_n=0.3, position_noise_m=1e-4, rate_hz=1000)
    prep = prepare_trial(trial)
    f = prep.features
    assert abs(prep.onset_time_s - float(trial.metadata["true_contact_time_s"])) < 2e-3
    assert f.v0_m_s == pytest.approx(clean.v0_m_s, rel=0.02)
    assert f.peak_force_n == pytest.approx(clean.peak_force_n, rel=0.02)
    assert f.parking_distance_m == pytest.approx(clean.parking_distance_m, rel=0.02)
    assert abs(f.peak_time_s - clean.peak_time_s) <= 0.010
    assert f.stabilization_time_s == pytest.approx(clean.stabilization_time_s, rel=0.03)


def test_noise_floor_estimates_and_thresholds_above_it():
    trial = generate_trial(seed=5, force_noise_n=0.3, position_noise_m=1e-4)
    prep = prepare_trial(trial)
    assert prep.force_noise_n == pytest.approx(0.3, rel=0.1)
    assert prep.position_noise_m == pytest.approx(1e-4, rel=0.1)
    # 0.01 N is far below the noise: the applied force threshold is raised and reported
    assert prep.thresholds.f_stop_n > 0.1
    assert prep.thresholds.v_stop_m_s >= 0.01
    assert prep.features.f_stop_n == prep.thresholds.f_stop_n


def test_sensor_offset_is_removed():
    trial = generate_trial(seed=6, force_offset_n=2.0)
    prep = prepare_trial(trial)
    assert prep.force_offset_n == pytest.approx(2.0, abs=0.05)


def test_velocity_column_is_used_when_present():
    trial = generate_trial(seed=7)
    v = np.gradient(trial.position_m, trial.time_s)
    with_v = Trial(trial.time_s, trial.force_n, trial.position_m, trial.mass_kg, velocity_m_s=v, source="v")
    prep = prepare_trial(with_v)
    assert prep.features.v0_m_s == pytest.approx(1.0716, rel=0.02)


def test_noise_std_of_white_noise():
    rng = np.random.default_rng(0)
    assert noise_std(rng.normal(0, 0.5, 20000) + np.linspace(0, 10, 20000)) == pytest.approx(0.5, rel=0.05)


def test_no_contact_found():
    t = np.arange(0, 1, 1e-3)
    rng = np.random.default_rng(1)
    trial = Trial(t, rng.normal(0, 0.3, t.size), t * 1.0, 80.0, source="flat")
    with pytest.raises(FeatureError, match="no contact found"):
        prepare_trial(trial)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"force_cutoff_hz": -1.0}, "force_cutoff_hz"),
        ({"filter_order": 0}, "filter_order"),
        ({"onset_low_fraction": 0.5, "onset_high_fraction": 0.2}, "onset_low_fraction"),
    ],
)
def test_bad_options(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        PreprocessOptions(**kwargs)


@pytest.mark.parametrize("lead_in_s", [0.02, 0.03, 0.05])
@pytest.mark.parametrize("abrupt", [False, True], ids=["smooth-stop", "abrupt-stop"])
def test_short_lead_in_keeps_features_within_1_percent(lead_in_s, abrupt):
    """A record that starts 20-50 ms before contact: no filter start-up transient in v0, f_max, s."""
    from astropark.trials.reference import ArmModelParams, clean_reference_features, generate_trial

    p = ArmModelParams(yield_force_n=3.0 * ArmModelParams().yield_force_n) if abrupt else ArmModelParams()
    clean = clean_reference_features(p)
    for seed in (1, 2):
        f = prepare_trial(generate_trial(p, seed=seed, pre_contact_s=lead_in_s, post_contact_s=1.0)).features
        for key in ("v0_m_s", "peak_force_n", "parking_distance_m"):
            assert getattr(f, key) == pytest.approx(getattr(clean, key), rel=0.01), (key, seed)
