"""Identification of the expected model: paper equations, refined fit, recovery of known values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.errors import ParameterError
from astropark.expected.identification import fit_expected_model
from astropark.expected.model import ExpectedModelParams, simulate
from astropark.trials.preprocess import prepare_trial
from astropark.trials.reference import ArmModelParams, generate_trial
from astropark.trials.trial import Trial


def test_paper_method_follows_eqs_9_to_11(prepared_reference):
    fit = fit_expected_model(prepared_reference, method="paper")
    f = prepared_reference.features
    p = fit.params
    assert p.t_s_s == pytest.approx(0.75 * f.peak_time_s)
    assert p.k_n_per_m == pytest.approx(f.peak_force_n / f.peak_position_m)
    assert p.c_ts_n_s_per_m == pytest.approx(p.k_n_per_m * p.x_ts_m / p.v_ts_m_s)
    # eq. 11 momentum balance, recomputed independently
    rec = prepared_reference.record
    sel = (rec.time_s >= p.t_s_s) & (rec.time_s <= f.stabilization_time_s)
    t, v = rec.time_s[sel], rec.velocity_m_s[sel]
    s_c = (
        rec.mass_kg * np.interp(p.t_s_s, rec.time_s, rec.velocity_m_s) - p.c_ts_n_s_per_m * np.trapezoid(v, t)
    ) / np.trapezoid((t - p.t_s_s) * v, t)
    assert p.s_c_n_s_per_m2 == pytest.approx(s_c, rel=0.01)
    assert math.isfinite(fit.c_ts_data_n_s_per_m)


def test_refined_fit_scores_close_to_one_on_reference(refined_reference):
    assert abs(refined_reference.score.gamma - 1.0) <= 0.02
    assert refined_reference.paper_params is not refined_reference.params


@pytest.mark.parametrize(
    "arm,seed",
    [
        (ArmModelParams(mass_kg=70.0, v0_m_s=0.85), 11),
        (ArmModelParams(mass_kg=90.0, v0_m_s=1.25), 12),
        (ArmModelParams(k_n_per_m=900.0, c0_n_s_per_m=160.0), 13),
    ],
    ids=["70kg-0.85", "90kg-1.25", "stiffer"],
)
def test_refined_fit_on_other_human_like_trials(arm, seed):
    prep = prepare_trial(generate_trial(arm, seed=seed))
    fit = fit_expected_model(prep, method="refined")
    assert abs(fit.score.gamma - 1.0) <= 0.02, fit.score


def test_refined_fit_recovers_known_parameters_from_noisy_model_data():
    """Synthetic data made by the expected model itself: the fit must find its parameters."""
    truth = ExpectedModelParams(80.0, 1.0, 1500.0, 0.14, 260.0, 700.0)
    rec = simulate(truth, duration_s=1.4, rate_hz=1000)
    rng = np.random.default_rng(0)
    pre = np.arange(-300, 0) / 1000.0
    t = np.concatenate((pre, rec.time_s)) + 5.0 + 0.0004
    f = np.concatenate((np.zeros(pre.size), rec.force_n)) + rng.normal(0, 0.3, t.size)
    x = np.concatenate((pre * truth.v0_m_s, rec.position_m)) + rng.normal(0, 1e-4, t.size)
    prep = prepare_trial(Trial(t, f, x, 80.0, source="model-made"))
    fit = fit_expected_model(prep, method="refined", curve_weight=1.0)
    assert abs(fit.score.gamma - 1.0) <= 0.01
    p = fit.params
    assert p.k_n_per_m == pytest.approx(truth.k_n_per_m, rel=0.05)
    assert p.t_s_s == pytest.approx(truth.t_s_s, rel=0.05)
    assert p.c_ts_n_s_per_m == pytest.approx(truth.c_ts_n_s_per_m, rel=0.08)
    assert p.s_c_n_s_per_m2 == pytest.approx(truth.s_c_n_s_per_m2, rel=0.15)


def test_unknown_method(prepared_reference):
    with pytest.raises(ParameterError, match="method"):
        fit_expected_model(prepared_reference, method="magic")  # type: ignore[arg-type]


def test_refined_fit_failure_says_what_failed(monkeypatch, prepared_reference):
    """When no candidate parks, the error names why, in words a user can act on."""
    import astropark.expected.identification as ident
    from astropark.errors import FitError
    from astropark.metrics.failure import did_not_stop
    from astropark.metrics.score import ParkingScore

    def never_stops(params, prepared):
        return None, ParkingScore(float("inf"), 0.4, float("inf"), float("inf"), float("inf"), did_not_stop())

    monkeypatch.setattr(ident, "_evaluate", never_stops)
    with pytest.raises(
        FitError,
        match=r"no expected model that parks like this trial: did not stop \(\d+ of \d+ "
        r"tried\).*--method paper",
    ):
        ident.fit_expected_model(prepared_reference, method="refined", max_evaluations=200)
