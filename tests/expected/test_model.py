"""Expected model: closed forms against independent numerical integration and conservation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from astropark.errors import ParameterError
from astropark.expected.model import ExpectedModelParams, model_features, model_state, simulate, speed_stop_time_s

P = ExpectedModelParams(80.0, 1.0716, 1615.0, 0.13, 241.6, 900.0)


def test_elastic_phase_matches_harmonic_oscillator_closed_form():
    t = np.linspace(0, P.t_s_s * 0.999, 200)
    f, x, v, a = model_state(P, t)
    w = math.sqrt(P.k_n_per_m / P.mass_kg)
    np.testing.assert_allclose(x, P.v0_m_s / w * np.sin(w * t), rtol=0, atol=1e-14)
    np.testing.assert_allclose(v, P.v0_m_s * np.cos(w * t), rtol=0, atol=1e-14)
    np.testing.assert_allclose(f, P.k_n_per_m * x)
    # energy of the undamped phase is conserved
    energy = 0.5 * P.mass_kg * v**2 + 0.5 * P.k_n_per_m * x**2
    np.testing.assert_allclose(energy, 0.5 * P.mass_kg * P.v0_m_s**2, rtol=1e-12)


def test_whole_model_matches_solve_ivp():
    def rhs(t, y):
        force = P.k_n_per_m * y[0] if t < P.t_s_s else (P.c_ts_n_s_per_m + P.s_c_n_s_per_m2 * (t - P.t_s_s)) * y[1]
        return [y[1], -force / P.mass_kg]

    t_eval = np.linspace(0, 1.2, 601)
    s1 = integrate.solve_ivp(rhs, (0, P.t_s_s), [0, P.v0_m_s], rtol=1e-12, atol=1e-14, dense_output=True)
    s2 = integrate.solve_ivp(rhs, (P.t_s_s, 1.2), s1.y[:, -1], rtol=1e-12, atol=1e-14, dense_output=True)
    y = np.where(t_eval < P.t_s_s, s1.sol(np.minimum(t_eval, P.t_s_s)), s2.sol(np.maximum(t_eval, P.t_s_s)))
    _, x, v, _ = model_state(P, t_eval)
    np.testing.assert_allclose(x, y[0], atol=1e-9)
    np.testing.assert_allclose(v, y[1], atol=1e-9)


def test_damping_phase_momentum_balance():
    t = np.linspace(P.t_s_s, 1.5, 200_001)
    f, _, v, _ = model_state(P, t)
    impulse = integrate.trapezoid(f, t)
    assert impulse == pytest.approx(P.mass_kg * (v[0] - v[-1]), rel=1e-8)


def test_force_continuous_at_t_s():
    f, _, _, _ = model_state(P, np.array([P.t_s_s - 1e-9, P.t_s_s]))
    c_continuous = P.k_n_per_m * P.x_ts_m / P.v_ts_m_s
    q = P.replace(c_ts_n_s_per_m=c_continuous)
    f, _, _, _ = model_state(q, np.array([q.t_s_s - 1e-12, q.t_s_s]))
    assert f[0] == pytest.approx(f[1], rel=1e-9)


def test_no_stiffness_growth_limit():
    q = P.replace(s_c_n_s_per_m2=0.0)
    t = np.array([0.5, 1.0])
    _, x, v, _ = model_state(q, t)
    a = q.c_ts_n_s_per_m / q.mass_kg
    tau = t - q.t_s_s
    np.testing.assert_allclose(v, q.v_ts_m_s * np.exp(-a * tau))
    np.testing.assert_allclose(x, q.x_ts_m + q.v_ts_m_s * (1 - np.exp(-a * tau)) / a)


def test_speed_stop_time_closed_form_matches_features():
    feats = model_features(P, rate_hz=20_000)
    assert feats.stop_rule == "speed"
    assert feats.stabilization_time_s == pytest.approx(speed_stop_time_s(P, 0.01), abs=1e-6)


def test_sampling_converges():
    coarse = model_features(P, rate_hz=1000)
    fine = model_features(P, rate_hz=50_000)
    assert coarse.parking_distance_m == pytest.approx(fine.parking_distance_m, rel=1e-4)
    assert coarse.peak_force_n == pytest.approx(fine.peak_force_n, rel=2e-3)


@pytest.mark.parametrize(
    "field,value",
    [
        ("mass_kg", -1.0),
        ("mass_kg", 0.0),
        ("v0_m_s", -0.5),
        ("k_n_per_m", 0.0),
        ("t_s_s", -0.1),
        ("c_ts_n_s_per_m", -1.0),
        ("s_c_n_s_per_m2", -2.0),
        ("t_s_s", 5.0),
        ("mass_kg", float("nan")),
    ],
)
def test_invalid_parameters_are_named(field, value):
    with pytest.raises(ParameterError, match=field):
        P.replace(**{field: value})


def test_simulate_rejects_bad_rate():
    with pytest.raises(ParameterError, match="rate_hz"):
        simulate(P, rate_hz=0)


@settings(max_examples=25, deadline=None)
@given(v0=st.floats(0.3, 3.0), dv=st.floats(0.05, 1.0))
def test_travel_grows_with_v0(v0, dv):
    """With the same parameters, a faster contact travels farther."""
    p1 = ExpectedModelParams(80.0, v0, 1500.0, 0.1, 200.0, 800.0)
    p2 = p1.replace(v0_m_s=v0 + dv)
    s1 = model_features(p1, rate_hz=2000).parking_distance_m
    s2 = model_features(p2, rate_hz=2000).parking_distance_m
    assert s2 > s1


def test_scalar_state_equals_vector_state():
    from astropark.expected.model import model_state_at

    t = np.linspace(0, 1.5, 301)
    f, x, v, a = model_state(P, t)
    for i, ti in enumerate(t):
        assert model_state_at(P, ti) == pytest.approx((f[i], x[i], v[i], a[i]), rel=1e-12, abs=1e-12)
