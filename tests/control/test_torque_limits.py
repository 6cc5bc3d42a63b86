"""Saturation-aware torques: the normal force first, every joint within its envelope."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from astropark.control.torque_limits import JointLimits, allocate, scale_within

LIM = JointLimits((100.0, 60.0), (20.0, 20.0))
torque = st.floats(-400.0, 400.0)
rate = st.floats(-25.0, 25.0)


def test_within_limits_is_untouched():
    tau, cut = allocate((30.0, -20.0), (5.0, 4.0), LIM, (0.0, 0.0))
    assert tau == (35.0, -16.0)
    assert not cut


def test_tangential_part_goes_first():
    # the normal part alone fits; the tangential part is scaled until the elbow is at its limit
    tau, cut = allocate((50.0, 50.0), (20.0, 20.0), LIM, (0.0, 0.0))
    assert cut
    assert tau[1] == pytest.approx(60.0)
    assert tau[0] == pytest.approx(60.0)


def test_normal_part_alone_too_big_is_scaled_and_tangential_dropped():
    tau, cut = allocate((200.0, 30.0), (10.0, 10.0), LIM, (0.0, 0.0))
    assert cut
    assert tau == pytest.approx((100.0, 15.0))


def test_envelope_driving_vs_braking():
    # at half the no-load speed a driving torque gets half the peak, a braking one all of it
    assert LIM.available_n_m(1.0, 0, 10.0) == pytest.approx(50.0)
    assert LIM.available_n_m(-1.0, 0, 10.0) == pytest.approx(100.0)
    assert LIM.available_n_m(1.0, 0, 30.0) == 0.0


@given(n0=torque, n1=torque, t0=torque, t1=torque, q0=rate, q1=rate)
def test_allocation_respects_the_envelope(n0, n1, t0, t1, q0, q1):
    tau, _ = allocate((n0, n1), (t0, t1), LIM, (q0, q1))
    for i, q in enumerate((q0, q1)):
        peak = LIM.torque_n_m[i]
        assert abs(tau[i]) <= peak + 1e-9
        if tau[i] * q > 0:  # driving: the speed-reduced limit
            assert abs(tau[i]) <= peak * max(0.0, 1.0 - abs(q) / 20.0) + 1e-6 or abs(tau[i]) <= 1e-9


@given(w0=torque, w1=torque)
def test_scale_within_keeps_direction(w0, w1):
    tau, cut = scale_within((w0, w1), LIM, (0.0, 0.0))
    assert abs(tau[0]) <= 100.0 + 1e-9
    assert abs(tau[1]) <= 60.0 + 1e-9
    if cut:
        assert math.isclose(tau[0] * w1, tau[1] * w0, rel_tol=1e-9, abs_tol=1e-6)
