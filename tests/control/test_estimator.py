"""The velocity estimator against a known trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.control.estimator import VelocityEstimator


def test_kalman_tracks_a_braked_body_through_noise_and_bias():
    """A body drifting at 1.07 m/s, then braked at 3 m/s^2: with a 0.1 m/s^2 accelerometer bias,
    0.05 m/s^2 accelerometer noise and 0.5 mm pose noise the estimate converges within 0.1 s,
    then stays within 1 cm/s of the truth, and the filter learns the bias."""
    rng = np.random.default_rng(3)
    est = VelocityEstimator(accel_std_m_s2=0.05, position_std_m=5e-4)
    dt, x, v = 1e-3, 0.0, 1.0716
    errors = []
    for k in range(1500):
        t = k * dt
        a = -3.0 if 0.2 <= t < 0.55 else 0.0
        v_est = est.update(t, (a + 0.1 + rng.normal(0, 0.05), 0.0), (x + rng.normal(0, 5e-4), 0.0))[0]
        if t >= 0.1:
            errors.append(v_est - v)
        v += a * dt
        x += v * dt
    assert np.max(np.abs(errors)) < 0.01
    assert abs(np.mean(errors)) < 0.002
    assert abs(est.axes[0].x[2] - 0.1) < 0.02


def test_preroll_enters_the_run_converged():
    """Two seconds of a uniform drift (accelerometer bias 0.1 m/s^2, noise 0.05 m/s^2, pose
    noise 2 mm): the filter ends within 5 mm/s of the drift's velocity on both axes and has
    learned most of the bias; without the pre-roll its first estimate is 0."""
    est = VelocityEstimator(accel_std_m_s2=0.05, position_std_m=2e-3)
    v = est.preroll(
        duration_s=2.0,
        period_s=1e-3,
        velocity_m_s=(1.0716, -0.12),
        position_m=(0.3, 0.05),
        accel_bias_m_s2=0.1,
        accel_noise_m_s2=0.05,
        position_noise_m=2e-3,
        rng=np.random.default_rng(0),
    )
    assert abs(v[0] - 1.0716) < 5e-3
    assert abs(v[1] + 0.12) < 5e-3
    assert abs(est.position_m[0] - 0.3) < 2e-3
    assert abs(est.position_m[1] - 0.05) < 2e-3
    assert abs(est.axes[0].x[2] - 0.1) < 0.05
    cold = VelocityEstimator(accel_std_m_s2=0.05, position_std_m=2e-3)
    assert cold.update(0.0, (0.0, 0.0), (0.3, 0.05)) == (0.0, 0.0)


def test_a_velocity_measurement_is_a_kalman_correction():
    """Fusing a direct velocity reading (the pressed hands' kinematics) moves the estimate by the
    Kalman gain P_vv / (P_vv + R) toward it and shrinks its variance by the same factor."""
    est = VelocityEstimator(accel_std_m_s2=0.05, position_std_m=1e-3)
    est.update(0.0, (0.0, 0.0), (0.0, 0.0))
    est.update(1e-3, (0.0, 0.0), (1e-3, 0.0))
    ax = est.axes[0]
    v0, p_vv = float(ax.x[1]), float(ax.p[1, 1])
    r = 0.01**2
    v1 = ax.correct_velocity(0.5, 0.01)
    gain = p_vv / (p_vv + r)
    assert v1 == pytest.approx(v0 + gain * (0.5 - v0), rel=1e-12)
    assert ax.p[1, 1] == pytest.approx(p_vv * (1.0 - gain), rel=1e-9)
    # repeated readings of a body at rest relative to the wall pull the estimate to them
    for k in range(2, 1000):
        est.update(k * 1e-3, (0.0, 0.0), (1e-3, 0.0), wall_vx_m_s=0.0, wall_vx_std_m_s=0.01)
    assert abs(est.axes[0].x[1]) < 2e-3
