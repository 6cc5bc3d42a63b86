"""The planar lateral bound against closed forms and a rigid-body oracle."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.errors import ParameterError
from astropark.metrics.lateral import lateral_bound_ratio, other_hand_impulse_n_s


def test_hands_straight_ahead_give_the_lever_ratio():
    assert lateral_bound_ratio(0.55, 0.2) == pytest.approx(0.2 / 0.55)


def test_a_full_lead_raises_the_bound_by_the_room():
    assert lateral_bound_ratio(0.6, 0.2, 0.15) == pytest.approx(0.35 / 0.6)
    # half the full lead: d_y >= k d_x0 / 2 while k d_x0 is within the room
    assert lateral_bound_ratio(0.6, 0.2, 1.0, 0.5) == pytest.approx(0.2 / 0.3)
    # ... and the room caps it once the full lead is beyond it
    assert lateral_bound_ratio(0.6, 0.2, 0.1, 0.5) == pytest.approx(0.25 / 0.6)


def _angular_impulse_needed(k: float, d_x0: float, d_y: float, mass: float, v_x: float) -> tuple[float, float]:
    """A rigid body stopped by a proportional push (f_t = k f_n, so y = k x) with the right hand
    unloaded: the angular impulse about the centre of mass the left hand's normal force can give,
    and what the friction takes, integrated along a decelerating trajectory with folding levers."""
    t = np.linspace(0.0, 0.5, 20001)
    v = v_x * np.cos(np.pi * t / 1.0)  # any decelerating profile reaching 0 at t = 0.5
    f = -mass * np.gradient(v, t)  # total normal force
    s = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))))
    available = np.trapezoid(f * (d_y - k * s), t)  # the left lever shortens as the body drifts
    taken = np.trapezoid(k * f * (d_x0 - s), t)  # the friction's lever shortens as the arms fold
    return float(available), float(taken)


@pytest.mark.parametrize("k", [0.2, 0.3, 0.33, 0.4])
def test_the_bound_holds_whatever_the_fold_and_drift(k):
    """The folding gain and the drift's loss cancel: the left hand alone can cancel the friction's
    moment exactly when k <= d_y / d_x0, whatever the force profile."""
    d_x0, d_y, mass, v_x = 0.6, 0.2, 80.0, 1.0
    available, taken = _angular_impulse_needed(k, d_x0, d_y, mass, v_x)
    # and the right hand's normal impulse closes the difference, from the angular momentum
    # about the left hand's contact point
    impulse = other_hand_impulse_n_s(mass, v_x, k * v_x, d_x0, d_y, 2 * d_y)
    assert (available - taken) == pytest.approx(impulse * 2 * d_y, rel=2e-3, abs=1e-3)
    assert (impulse >= 0) == (k <= lateral_bound_ratio(d_x0, d_y) + 1e-12)


def test_the_built_in_robot_leads_its_hands_within_its_reach():
    import astropark as ap
    from astropark.simulation import build_robot_for

    cfg = ap.ParkingConfig().replace({"scenario.v_y_m_s": 0.3, "scenario.v_x_m_s": 1.0716})
    robot = build_robot_for(cfg)
    d_x0, d_y = robot.hand_lever_m
    assert d_y == pytest.approx(0.2)
    # the full lead, (v_y / v_x) d_x0, is within the arm's room
    assert robot.lateral_lead_m == pytest.approx(0.3 / 1.0716 * d_x0)
    assert robot.lateral_room_m > 0.1
    straight = build_robot_for(cfg.replace({"touchdown.lateral_lead_share": 0.0}))
    assert straight.lateral_lead_m == 0.0


def test_bad_arguments_are_refused():
    with pytest.raises(ParameterError, match="d_y_m"):
        lateral_bound_ratio(0.5, 0.0)
    with pytest.raises(ParameterError, match="lead_share"):
        lateral_bound_ratio(0.5, 0.2, 0.1, 1.5)
