"""Gamma (eqs. 24-28): identity, the paper's Table IV, failure and properties."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from astropark.constants import ETA, TABLE_IV
from astropark.expected.model import ExpectedModelParams, simulate
from astropark.metrics.score import gamma_t, score, score_features
from astropark.trials.features import Features, extract_features


def _features(col: int) -> Features:
    return Features(
        v0_m_s=1.0716,
        peak_force_n=TABLE_IV["peak_force_n"][col],
        peak_time_s=0.2,
        peak_position_m=0.15,
        stabilization_time_s=TABLE_IV["stabilization_time_s"][col],
        stop_rule="speed",
        parking_distance_m=TABLE_IV["parking_distance_m"][col],
        velocity_fluctuation_m_s2=TABLE_IV["velocity_fluctuation_m_s2"][col],
        f_stop_n=0.01,
        v_stop_m_s=0.01,
    )


@pytest.mark.parametrize("col", [1, 2], ids=["expected", "robot"])
def test_table_iv(col):
    s = score_features(_features(col), _features(0), gamma_v=ETA)
    assert s.gamma == pytest.approx(TABLE_IV["gamma"][col], abs=0.002)


def test_self_score_is_exactly_one(prepared_reference):
    rec = prepared_reference.record
    s = score(rec, rec, human_features=prepared_reference.features)
    assert s.gamma == 1.0
    assert not s.failed


def test_model_self_score_is_exactly_one():
    rec = simulate(ExpectedModelParams(80.0, 1.0716, 1615.0, 0.13, 241.6, 900.0))
    assert score(rec, rec).gamma == 1.0


def test_gamma_t_grows_when_slower():
    assert gamma_t(0.9, 0.785) > gamma_t(0.8, 0.785) > gamma_t(0.785, 0.785) == pytest.approx(0.2)


def test_travel_beyond_limit_fails():
    s = score_features(replace(_features(2), parking_distance_m=0.44), _features(0), gamma_v=ETA)
    assert s.failed
    assert math.isinf(s.gamma)
    assert "s_max" in s.reason


def test_no_stop_fails():
    s = score_features(replace(_features(2), stabilization_time_s=math.nan), _features(0), gamma_v=ETA)
    assert s.failed
    assert s.reason == "did not stop within the record"


def test_producer_failure_and_rebound():
    p = ExpectedModelParams(80.0, 1.0716, 1615.0, 0.13, 241.6, 900.0)
    human = simulate(p)
    from astropark.metrics.failure import FailureKind, torso_hit_wall

    s = score(human, human, failure=torso_hit_wall(0.5))
    assert s.failed
    assert s.failure.kind is FailureKind.TORSO_HIT_WALL
    assert s.reason.startswith("torso touched the wall")
    v = human.velocity_m_s.copy()
    v[-2000:] = -0.1
    rebound = replace(human, velocity_m_s=v)
    assert score(rebound, human).failure.kind is FailureKind.REBOUND


@settings(max_examples=40, deadline=None)
@given(scale_f=st.floats(0.2, 5.0))
def test_gamma_at_least_one_when_only_peak_force_differs(scale_f):
    h = _features(0)
    r = replace(h, peak_force_n=h.peak_force_n * scale_f)
    assert score_features(r, h, gamma_v=ETA).gamma >= 1.0 - 1e-12


@settings(max_examples=15, deadline=None)
@given(factor=st.floats(0.7, 1.3))
def test_gamma_v_of_scaled_velocity_is_ratio_driven(factor):
    """Scaling the velocity by k scales the variance by k^2 and the acceleration range by k."""
    p = ExpectedModelParams(80.0, 1.0, 1500.0, 0.13, 240.0, 800.0)
    h = simulate(p)
    hf = extract_features(h)
    r = replace(h, velocity_m_s=h.velocity_m_s * factor, acceleration_m_s2=h.acceleration_m_s2 * factor)
    rf = replace(hf, stabilization_time_s=hf.stabilization_time_s)
    from astropark.metrics.score import velocity_ratios

    var_ratio, range_ratio = velocity_ratios(r, rf, h, hf)
    assert var_ratio == pytest.approx(factor**2, rel=1e-9)
    assert range_ratio == pytest.approx(factor, rel=1e-9)


def test_two_sided_gamma_cannot_be_cancelled():
    """A robot that travels less than the human can score a paper Gamma below 1; the two-sided
    Gamma stays >= 1 and is exactly 1 only for a copy."""
    from astropark.metrics.score import gamma_f, gamma_t, gamma_two_sided
    from astropark.trials.features import Features

    human = Features(1.07, 247.0, 0.2, 0.15, 0.785, "speed", 0.337, -3.2, 0.01, 0.01)
    same = gamma_two_sided(human, human, gamma_f(247.0, 247.0), gamma_t(0.785, 0.785), (1.0, 1.0))
    assert same == pytest.approx(1.0)
    shorter = Features(1.07, 247.0, 0.2, 0.15, 0.785, "speed", 0.25, -3.2, 0.01, 0.01)
    paper = gamma_f(247.0, 247.0) + gamma_t(0.785, 0.785) + 0.25 * 0.25 / 0.337 + 0.15 * 0.5 * (0.8 + 0.9)
    two = gamma_two_sided(shorter, human, gamma_f(247.0, 247.0), gamma_t(0.785, 0.785), (0.8, 0.9))
    assert paper < 1.0 < two
    assert two == pytest.approx(1.0 + 0.25 * (1 - 0.25 / 0.337) + 0.075 * (0.2 + 0.1))
