"""Features on synthetic signals whose answers are known by construction."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.errors import FeatureError
from astropark.trials.features import StopThresholds, extract_features
from astropark.trials.record import ParkingRecord


def _record(t, f, x, v, a=None):
    return ParkingRecord(t, f, x, v, np.gradient(v, t) if a is None else a, 80.0)


def test_triangle_force_and_linear_speed_decay():
    t = np.linspace(0, 2, 2001)
    f = np.where(t < 0.2, 1000 * t, np.maximum(200 - 250 * (t - 0.2), 0))  # peak 200 N at 0.2 s, 0 at 1.0 s
    v = np.maximum(1.0 - t, 0.0)  # speed 0.01 at t = 0.99
    x = np.cumsum(v) * (t[1] - t[0])
    feats = extract_features(_record(t, f, x, v, a=-f / 80.0))
    assert feats.peak_force_n == pytest.approx(200.0)
    assert feats.peak_time_s == pytest.approx(0.2)
    assert feats.v0_m_s == pytest.approx(1.0)
    assert feats.stop_rule == "speed"
    assert feats.stabilization_time_s == pytest.approx(0.99, abs=1e-9)
    assert feats.velocity_fluctuation_m_s2 == pytest.approx(-200 / 80.0)
    assert feats.parking_distance_m == pytest.approx(float(np.interp(0.99, t, x)), abs=1e-9)


def test_force_rule_when_force_drops_first():
    t = np.linspace(0, 1, 1001)
    f = np.where(t < 0.3, 100 * t, np.maximum(30 - 100 * (t - 0.3), 0))  # 0 at 0.6 s
    v = 1.0 - 0.5 * t  # never below 0.01
    feats = extract_features(_record(t, f, np.cumsum(v) * 1e-3, v), StopThresholds(f_stop_n=5.0))
    assert feats.stop_rule == "force"
    assert feats.stabilization_time_s == pytest.approx(0.55, abs=1e-9)


def test_no_stop_gives_nan_and_whole_record_distance():
    t = np.linspace(0, 1, 101)
    v = np.full_like(t, 0.5)
    f = 10 * np.sin(np.pi * t) + 1.0
    feats = extract_features(_record(t, f, 0.5 * t, v))
    assert math.isnan(feats.stabilization_time_s)
    assert not feats.stopped
    assert feats.parking_distance_m == pytest.approx(0.5)


def test_no_force_is_an_error():
    t = np.linspace(0, 1, 101)
    with pytest.raises(FeatureError, match="no contact force"):
        extract_features(_record(t, np.zeros_like(t), t, np.ones_like(t)))
