"""The planar lateral bound against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.errors import ParameterError
from astropark.metrics.lateral import lateral_bound_ratio


def test_no_fold_gives_the_lever_ratio():
    t = np.linspace(0.0, 1.0, 101)
    assert lateral_bound_ratio(0.55, 0.2, t, np.full_like(t, 100.0), np.zeros_like(t)) == pytest.approx(0.2 / 0.55)


def test_folding_under_a_constant_force_halves_the_mean_lever():
    # s(t) = d_x0 t / T: the mean lever under a constant force is d_x0 / 2, so the bound doubles
    t = np.linspace(0.0, 1.0, 10001)
    ratio = lateral_bound_ratio(0.6, 0.2, t, np.full_like(t, 50.0), 0.6 * t)
    assert ratio == pytest.approx(2 * 0.2 / 0.6, rel=1e-6)


def test_the_force_weights_the_lever():
    # all the force while the lever is d_x0 - 0.2
    t = np.linspace(0.0, 1.0, 1001)
    f = np.where(t > 0.5, 10.0, 0.0)
    s = np.where(t > 0.5, 0.2, 0.0)
    assert lateral_bound_ratio(0.6, 0.2, t, f, s) == pytest.approx(0.2 / 0.4, rel=2e-3)


def test_the_built_in_robot_is_bounded_between_contact_and_full_fold():
    import astropark as ap
    from astropark.simulation import build_robot_for

    cfg = ap.ParkingConfig().replace({"scenario.start": "catch"})
    d_x0, d_y = build_robot_for(cfg).hand_lever_m  # the contact pose's levers about the centre of mass
    assert d_y == pytest.approx(0.2)
    assert 0.5 < d_x0 < 0.7
    s = ap.run_parking(cfg).summary
    assert d_y / d_x0 < s.lateral_bound_ratio < d_y / (d_x0 - s.expected_travel_m)
    assert not s.beyond_lateral_bound


def test_bad_profiles_are_refused():
    t = np.linspace(0, 1, 5)
    with pytest.raises(ParameterError, match="d_y_m"):
        lateral_bound_ratio(0.5, 0.0, t, t, t)
    with pytest.raises(ParameterError, match="no impulse"):
        lateral_bound_ratio(0.5, 0.2, t, np.zeros(5), t)
