"""The hand-wall contact law against its definition and an independent ODE solution."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from astropark.errors import ParameterError
from astropark.simulation.contact import ContactParams, friction_coefficient, normal_force, step, tangential_force

P = ContactParams()


def test_step_values_and_smoothness():
    assert step(-1, 0, 0, 1, 5) == 0
    assert step(2, 0, 0, 1, 5) == 5
    assert step(0.5, 0, 0, 1, 5) == pytest.approx(2.5)
    x = np.linspace(-0.2, 1.2, 14001)
    y = np.array([step(v, 0, 0, 1, 1) for v in x])
    dy = np.diff(y) / np.diff(x)
    assert np.max(np.abs(np.diff(dy))) < 1e-2  # C1: no jump in the slope
    assert np.all(np.diff(y) >= 0)


def test_zero_force_without_penetration():
    assert normal_force(0.0, -1.0, P) == 0.0
    assert normal_force(-1e-3, 5.0, P) == 0.0


def test_normal_force_is_impact_law_and_non_negative():
    d = 5e-4
    assert normal_force(d, 0.0, P) == pytest.approx(P.k_n_per_m_e * d**1.5)
    assert normal_force(d, 0.01, P) == pytest.approx(P.k_n_per_m_e * d**1.5 + P.c_max_n_s_per_m * 0.01)
    assert normal_force(d, -10.0, P) == 0.0  # fast separation: clipped at 0, never pulls


@pytest.mark.parametrize("slip", [-1.0, -0.03, -0.005, -1e-4, 1e-4, 0.005, 0.03, 1.0])
def test_friction_opposes_slip_in_every_regime(slip):
    f = tangential_force(slip, 100.0, P)
    assert np.sign(f) == -np.sign(slip)
    assert f == pytest.approx(friction_coefficient(slip, P) * 100.0)
    assert abs(f) <= P.mu_s * 100.0 + 1e-12


def _adams_mu(v: float, mu_s: float, mu_k: float, vs: float, vd: float) -> float:
    """ADAMS's contact friction coefficient, written out independently of the package's STEP."""

    def step3(x, x0, h0, x1, h1):
        if x <= x0:
            return h0
        if x >= x1:
            return h1
        r = (x - x0) / (x1 - x0)
        return h0 + (h1 - h0) * r * r * (3 - 2 * r)

    if abs(v) < vs:
        return step3(v, -vs, mu_s, vs, -mu_s)
    if abs(v) < vd:
        return -np.sign(v) * step3(abs(v), vs, mu_s, vd, mu_k)
    return -np.sign(v) * mu_k


@pytest.mark.parametrize("vs,vd", [(0.02, 0.05), (1e-3, 1e-2), (0.1, 1.0)])
def test_friction_is_adams_point_by_point(vs, vd):
    p = ContactParams(v_stiction_m_s=vs, v_friction_m_s=vd)
    for v in np.concatenate((np.linspace(-3 * vd, 3 * vd, 2001), [-vd, -vs, 0.0, vs, vd])):
        assert friction_coefficient(float(v), p) == pytest.approx(_adams_mu(v, p.mu_s, p.mu_k, vs, vd), abs=1e-12)
    assert friction_coefficient(vs, p) == pytest.approx(-p.mu_s)
    assert friction_coefficient(-vs, p) == pytest.approx(p.mu_s)
    assert friction_coefficient(2 * vd, p) == pytest.approx(-p.mu_k)


def test_friction_slope_at_zero_and_continuity():
    from astropark.simulation.contact import friction_slope

    vs, vd = P.v_stiction_m_s, P.v_friction_m_s
    eps = 1e-7
    # through zero with a slope: -1.5 mu_s / v_s (ADAMS), not flat as a ramp on |v| would be
    numeric = (friction_coefficient(eps, P) - friction_coefficient(-eps, P)) / (2 * eps)
    assert numeric == pytest.approx(-1.5 * P.mu_s / vs, rel=1e-6)
    assert friction_slope(0.0, P) == pytest.approx(-1.5 * P.mu_s / vs, rel=1e-12)
    for v in (vs, vd, -vs, -vd):  # continuous across the transitions
        assert friction_coefficient(v - 1e-12, P) == pytest.approx(friction_coefficient(v + 1e-12, P), abs=1e-9)
    for v in np.linspace(-0.1, 0.1, 401):
        if min(abs(abs(v) - vs), abs(abs(v) - vd)) < 1e-6:
            continue
        num = (friction_coefficient(v + 1e-8, P) - friction_coefficient(v - 1e-8, P)) / 2e-8
        assert friction_slope(float(v), P) == pytest.approx(num, rel=1e-5, abs=1e-6)


def test_friction_coefficient_is_exported():
    import astropark

    assert astropark.friction_coefficient is friction_coefficient
    assert astropark.ContactParams is ContactParams
    assert {"mu_s", "mu_k", "v_stiction_m_s", "v_friction_m_s"} <= set(ContactParams.__dataclass_fields__)


@pytest.mark.parametrize(
    "kwargs,match",
    [({"mu_k": 0.9}, "mu_k"), ({"k_n_per_m_e": -1.0}, "k_n_per_m_e"), ({"v_friction_m_s": 1e-4}, "v_friction_m_s")],
)
def test_bad_contact_params(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ContactParams(**kwargs)


@pytest.mark.parametrize("v_in", [0.05, 0.2, 1.0])
def test_free_body_drop_matches_solve_ivp(v_in):
    """A 0.5 kg body hits the wall: symplectic Euler of our law (as in the simulator) vs LSODA.

    Compared: maximum penetration, the time the force falls below 1 % of its peak (contact duration;
    the overdamped IMPACT contact lets go when the rate term cancels the spring) and the
    rebound speed at that time.
    """
    m, t_end = 0.5, 0.01

    def rhs(t, y):
        return [y[1], -normal_force(y[0], y[1], P) / m]

    sol = integrate.solve_ivp(
        rhs, (0, t_end), [0.0, v_in], method="LSODA", rtol=1e-10, atol=1e-13, max_step=2e-7, dense_output=True
    )
    t_ref = np.arange(0, t_end, 1e-7)
    x_ref, v_ref = sol.sol(t_ref)
    f_ref = np.array([normal_force(x, v, P) for x, v in zip(x_ref, v_ref, strict=False)])
    dt, n = 1e-7, t_ref.size
    x, v = 0.0, v_in
    xs, vs, fs = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        xs[k], vs[k] = x, v
        fs[k] = normal_force(x, v, P)
        v += -fs[k] / m * dt
        x += v * dt

    def release(f):
        i_pk = int(np.argmax(f))
        return i_pk + int(np.flatnonzero(f[i_pk:] <= 0.01 * f[i_pk])[0])

    i_ref, i_eul = release(f_ref), release(fs)
    assert xs.max() == pytest.approx(x_ref.max(), rel=1e-3)
    assert t_ref[i_eul] == pytest.approx(t_ref[i_ref], rel=0.02)
    assert vs[i_eul] == pytest.approx(v_ref[i_ref], rel=0.05, abs=1e-5)
    assert abs(v_ref[i_ref]) < v_in  # the damper dissipates


def test_fast_law_equals_reference_law():
    from astropark.simulation.contact import make_hand_force

    fast = make_hand_force(P)
    rng = np.random.default_rng(0)
    for delta, rate, slip in zip(
        rng.uniform(-2e-4, 2e-3, 3000), rng.normal(0, 0.2, 3000), rng.normal(0, 0.05, 3000), strict=False
    ):
        f_n = normal_force(delta, rate, P)
        f_t = tangential_force(slip, f_n, P)
        assert fast(delta, rate, slip) == pytest.approx((f_n, f_t), rel=1e-12, abs=1e-12)
