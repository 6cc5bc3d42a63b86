"""The compliant palm in series with the IMPACT law: the per-step solve against its balance,
against an independent rigid-wall model and against a finer step."""

from __future__ import annotations

import pytest

from astropark.control.palm import Palm, catch
from astropark.simulation.contact import ContactParams, make_palm_solver, normal_force

P = ContactParams()
PALM = Palm(stiffness_n_per_m=1500.0, damping_n_s_per_m2=1e4, travel_m=0.03)


def _solver(h: float):
    return make_palm_solver(P, PALM.stiffness_n_per_m, PALM.damping_n_s_per_m2, PALM.travel_m, h)


def test_a_relaxed_pad_out_of_reach_carries_nothing():
    solve = _solver(1e-4)
    assert solve(-0.01, 1.0, 0.0, 0.0) == (0.0, 0.0, 0.0)


def test_static_balance_the_wall_and_the_pad_carry_the_same_force():
    solve = _solver(1e-4)
    e, r = 0.0, 0.0
    for _ in range(20000):  # the tip held 20 mm past the wall plane until the pad settles
        f, e, r = solve(0.02, 0.0, e, r)
    assert abs(r) < 1e-5  # settled (the damper lets it creep at micrometres per second)
    assert f == pytest.approx(PALM.elastic_force_n(e) + PALM.damping_n_s_per_m2 * e * r, rel=1e-9)
    assert f == pytest.approx(PALM.elastic_force_n(e), rel=1e-4)
    assert f == pytest.approx(normal_force(0.02 - e, -r, P), rel=1e-6)  # the same force on the wall
    assert 0.0 < 0.02 - e < 1e-3  # the IMPACT side gives well under a millimetre


def test_a_pad_whose_hand_backs_off_relaxes_and_leaves_the_wall():
    solve = _solver(1e-4)
    e, r = 0.0, 0.0
    for _ in range(200):
        f, e, r = solve(0.01, 0.0, e, r)
    assert f > 0.0
    for _ in range(2000):  # the tip pulled back behind the wall plane
        f, e, r = solve(-0.005, 0.0, e, r)
    assert f == 0.0
    assert e == 0.0


def _land(h: float, u: float = 1.07, m: float = 2.9, push: float = 10.0) -> float:
    solve = _solver(h)
    x, v, e, r, t, peak = -1e-4, u, 0.0, 0.0, 0.0, 0.0
    while t < 0.1:
        f, e, r = solve(x, v, e, r)
        v += h * (push - f) / m
        x += h * v
        t += h
        peak = max(peak, f)
    return peak


def test_a_landing_converges_with_the_step_and_matches_the_rigid_wall_model():
    coarse, fine = _land(1e-4), _land(1e-5)
    assert coarse == pytest.approx(fine, rel=5e-3)
    # the wall's own compliance is well under a millimetre: the rigid-wall catch is within 2 %
    assert fine == pytest.approx(catch(PALM, 2.9, 1.07, push_n=10.0).peak_force_n, rel=2e-2)
