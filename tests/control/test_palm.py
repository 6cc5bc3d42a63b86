"""The compliant palm's spring and the catch model the touchdown plan can use."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.control.palm import Palm, catch
from astropark.errors import ParameterError

PALM = Palm(stiffness_n_per_m=1500.0, damping_n_s_per_m2=1e4, travel_m=0.03)


def test_compression_inverts_the_spring_and_stiffens_toward_the_travel():
    for f in (0.5, 10.0, 120.0, 900.0, 5e4):
        e = PALM.compression_m(f)
        assert 0.0 < e < PALM.travel_m
        assert PALM.elastic_force_n(e) == pytest.approx(f, rel=1e-9)
    h = 1e-7
    assert (PALM.elastic_force_n(h) - 0.0) / h == pytest.approx(1500.0, rel=1e-4)  # k at first touch
    assert math.isinf(PALM.elastic_force_n(PALM.travel_m))
    assert PALM.elastic_force_n(-1e-3) == 0.0
    assert PALM.compression_m(-5.0) == 0.0


def test_rigid_hand_has_no_compression():
    assert not Palm().compliant
    assert Palm().compression_m(100.0) == 0.0


@pytest.mark.parametrize(
    "kwargs",
    [
        {"stiffness_n_per_m": -1.0},
        {"damping_n_s_per_m2": math.nan},
        {"travel_m": 0.03, "stiffness_n_per_m": 0.0},
    ],
)
def test_impossible_palms_are_refused(kwargs):
    with pytest.raises(ParameterError, match="palm"):
        Palm(**kwargs)


def test_undamped_catch_is_the_linear_oscillator_and_rebounds():
    # small compression (spring near linear): peak u sqrt(k m), and with no damping it rebounds
    palm = Palm(stiffness_n_per_m=1500.0, damping_n_s_per_m2=0.0, travel_m=1.0)
    m, u = 2.9, 0.05
    c = catch(palm, m, u)
    assert c.peak_force_n == pytest.approx(u * math.sqrt(1500.0 * m), rel=5e-3)
    assert c.max_compression_m == pytest.approx(u * math.sqrt(m / 1500.0), rel=5e-3)
    assert c.bounced


def test_damped_catch_holds_the_hand_within_its_travel():
    c = catch(PALM, 2.9, 1.07, push_n=10.0)
    assert not c.bounced
    assert c.max_compression_m < PALM.travel_m
    # softer than the rigid hand by two orders of magnitude (spec: about 5 kN per m/s per hand)
    assert c.peak_force_n < 200.0
    peaks = [catch(PALM, 2.9, u, push_n=10.0).peak_force_n for u in np.linspace(0.1, 2.0, 6)]
    assert np.all(np.diff(peaks) > 0)  # a faster landing is a harder one


def test_the_landing_speed_fills_the_pads_share_of_its_travel():
    """At the landing speed the pad stops the hand at the asked share of its travel (checked
    against the slower, independent :func:`catch`); the undamped pad's energy bound
    (1/2 m u^2 = the spring's work to that depth) is a lower bound, since the damper helps."""
    from astropark.control.palm import deepest_compression_m, landing_speed_m_s

    palm = Palm(1500.0, 1e4, 0.03)
    u = landing_speed_m_s(palm, 2.9, 0.7)
    assert catch(palm, 2.9, u).max_compression_m == pytest.approx(0.021, rel=2e-3)
    assert deepest_compression_m(palm, 2.9, u) == pytest.approx(0.021, rel=2e-3)
    k, L = palm.stiffness_n_per_m, palm.travel_m
    work = (2 * k * L / math.pi) * (2 * L / math.pi) * -math.log(math.cos(0.5 * math.pi * 0.7))
    assert u > math.sqrt(2.0 * work / 2.9)
    undamped = Palm(1500.0, 0.0, 0.03)
    assert landing_speed_m_s(undamped, 2.9, 0.7) == pytest.approx(math.sqrt(2.0 * work / 2.9), rel=2e-3)
    assert landing_speed_m_s(palm, 5.8, 0.7) < u  # a heavier hand lands slower
