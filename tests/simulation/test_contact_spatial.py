"""The hand-rail contact in 3D against the planar law, geometry by hand, and the grasp's bounds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.config import ContactParams
from astropark.errors import ParameterError
from astropark.simulation.contact import make_hand_force
from astropark.simulation.contact_spatial import (
    GraspLimits,
    Rail,
    hand_rail_force,
    rail_contact,
    spatial_friction,
    torsion_about_axis_n_m,
)

P = ContactParams()
# a horizontal rail along y, its axis 0.8 m ahead of the origin, 17 mm in radius
RAIL = Rail(center_m=(0.8, 0.0, 0.0), axis=(0.0, 2.0, 0.0), radius_m=0.017, length_m=1.0)
PAD = 0.02


def _rotation(angle: float, axis: np.ndarray) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


@pytest.mark.parametrize("slip", [-0.02, -4e-3, -1e-3, 0.0, 2e-3, 5e-3, 0.3])
@pytest.mark.parametrize("f_n", [0.0, 10.0, 150.0])
def test_along_one_tangent_it_is_the_planar_law(slip, f_n):
    planar = make_hand_force(P)
    # the planar law at a penetration giving this normal force (rate 0): its friction for the slip
    delta = (f_n / P.k_n_per_m_e) ** (1 / P.exponent) if f_n > 0 else -1.0
    fn_planar, ft_planar = planar(delta, 0.0, slip)
    f = spatial_friction(np.array([0.0, slip, 0.0]), fn_planar, P)
    assert f[1] == pytest.approx(ft_planar, rel=1e-12, abs=1e-12)
    assert f[0] == f[2] == 0.0


@pytest.mark.parametrize("direction", [(0, 1, 0), (0, 0, 1), (0, 1, 1), (0, -3, 1)])
@pytest.mark.parametrize("speed", [1e-3, 5e-3, 0.1])
def test_friction_is_isotropic_and_opposes_the_slip(direction, speed):
    s = speed * np.array(direction, dtype=float) / np.linalg.norm(direction)
    f = spatial_friction(s, 80.0, P)
    ref = spatial_friction(np.array([0.0, speed, 0.0]), 80.0, P)
    assert np.linalg.norm(f) == pytest.approx(np.linalg.norm(ref), rel=1e-12)  # the same in any direction
    assert f @ s < 0.0  # it takes power out
    np.testing.assert_allclose(np.cross(f, s), 0.0, atol=1e-12)  # along the slip
    assert np.linalg.norm(f) <= P.mu_s * 80.0 * (1 + 1e-12)


def test_friction_is_continuous_through_zero_slip():
    tiny = spatial_friction(np.array([0.0, 1e-9, 1e-9]), 100.0, P)
    assert np.linalg.norm(tiny) < 1e-4
    np.testing.assert_array_equal(spatial_friction(np.zeros(3), 100.0, P), 0.0)


def test_geometry_by_hand():
    # the pad 30 mm from the axis along -x, at y = 0.2, moving at (0.5, 0.1, -0.2)
    point = np.array([0.8 - 0.03, 0.2, 0.0])
    c = rail_contact(RAIL, point, np.array([0.5, 0.1, -0.2]), PAD)
    assert c is not None
    np.testing.assert_allclose(c.normal, (-1.0, 0.0, 0.0))
    assert c.delta_m == pytest.approx(0.017 + 0.02 - 0.03)
    assert c.delta_rate_m_s == pytest.approx(0.5)
    np.testing.assert_allclose(c.slip_m_s, (0.0, 0.1, -0.2))
    assert c.axial_m == pytest.approx(0.2)
    # beyond the rail's ends: no contact
    assert rail_contact(RAIL, point + np.array([0.0, 0.4, 0.0]), np.zeros(3), PAD) is None


def test_the_law_turns_with_the_rail():
    """Rotate the rail, the pad and its velocity together: the force rotates with them."""
    point, vel = np.array([0.8 - 0.03, 0.1, 0.005]), np.array([0.4, 0.05, -0.02])
    f_n, f = hand_rail_force(rail_contact(RAIL, point, vel, PAD), P)
    assert f_n > 0.0
    rot = _rotation(0.7, np.array([0.3, -1.0, 0.5]))
    center = np.asarray(RAIL.center_m)
    turned = Rail(tuple(rot @ center), tuple(rot @ np.asarray(RAIL.axis)), RAIL.radius_m, RAIL.length_m)
    f_n2, f2 = hand_rail_force(rail_contact(turned, rot @ point, rot @ vel, PAD), P)
    assert f_n2 == pytest.approx(f_n, rel=1e-9)
    np.testing.assert_allclose(f2, rot @ f, rtol=1e-9, atol=1e-9)


def test_torsion_is_the_circumferential_friction_times_the_radius():
    c = rail_contact(RAIL, np.array([0.8 - 0.03, 0.0, 0.0]), np.zeros(3), PAD)
    # at the rail's -x side, a force along +z turns it right-handed about its axis +y: +R f_z
    t = torsion_about_axis_n_m(RAIL, c, np.array([0.0, 0.0, 10.0]))
    assert t == pytest.approx(RAIL.radius_m * 10.0)
    # a force along the axis or along the normal has no moment about the axis
    assert torsion_about_axis_n_m(RAIL, c, np.array([3.0, 7.0, 0.0])) == pytest.approx(0.0)


def test_grasp_bounds():
    g = GraspLimits(grip_force_n=100.0, mu=0.5, radius_m=0.017)
    assert g.tangential_n(0.0) == pytest.approx(100.0)  # mu 2 G
    assert g.tangential_n(40.0) == pytest.approx(120.0)
    assert g.torsion_n_m(0.0) == pytest.approx(1.7)  # mu 2 G R
    assert g.pull_n == 100.0
    assert g.holds(-100.0, 0.0) and not g.holds(-100.1, 0.0)
    assert g.holds(0.0, 99.9) and not g.holds(0.0, 100.1)
    open_hand = GraspLimits(0.0, 0.5, 0.017)
    assert open_hand.tangential_n(50.0) == pytest.approx(25.0)  # the friction cone of the push alone
    assert not open_hand.holds(-1e-6, 0.0)  # an open hand cannot pull


def test_bad_rails_and_grasps_are_refused():
    with pytest.raises(ParameterError, match="axis"):
        Rail((0.8, 0.0, 0.0), (0.0, 0.0, 0.0), 0.017, 1.0)
    with pytest.raises(ParameterError, match="radius_m"):
        Rail((0.8, 0.0, 0.0), (0.0, 1.0, 0.0), -0.01, 1.0)
    with pytest.raises(ParameterError, match="grip_force_n"):
        GraspLimits(-1.0, 0.5, 0.017)
