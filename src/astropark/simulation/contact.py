"""The hand-wall contact law (spec section 5, eq. 30, Table II): ADAMS IMPACT plus friction.

Pure mathematics on floats (no MuJoCo); :mod:`astropark.simulation.hand_contact` applies it
to the robot. The constants are :class:`astropark.config.ContactParams`.

Normal force on the hand, from the penetration delta = x_tip - x_wall (> 0 inside the wall)
and its rate:

    f_n = max(0, k delta^e + STEP(delta, 0, 0, d, c_max) * d(delta)/dt),  0 if delta <= 0

with ADAMS's cubic STEP(x, x0, h0, x1, h1) = h0 + (h1 - h0) u^2 (3 - 2u),
u = clip((x - x0)/(x1 - x0), 0, 1).

Tangential force (eqs. 14-15): ADAMS's contact friction, mu(v) f_n with the signed
coefficient of :func:`friction_coefficient`: through zero slip with a slope (-1.5 mu_s / v_s,
a stiff viscous region that holds a stuck hand), -mu_s at the stiction transition speed v_s,
stepping to -mu_k at the friction transition speed v_d and beyond (signs for positive slip).

Transition speeds (engineering choice, from a study of v_s in 1e-3..1e-1 m/s with v_d = 2.5 v_s
at the default physics step): v_s = 3e-3 m/s, v_d = 7.5e-3 m/s. The slope through zero slip
acts like a tangential damper of 1.5 mu_s f_n / v_s at the tip, 4e4 N s/m at 100 N: far too
stiff for an explicit step, it is integrated implicitly (:mod:`.hand_contact`). A smaller v_s
holds a stuck hand with less creep (B.4: 6.8 mm of hand slip at 3e-3 m/s, 16.5 mm at 0.1 m/s).
"""

from __future__ import annotations

import math

from ..config import ContactParams
from .contact_kernels import palm_solve


def step(x: float, x0: float, h0: float, x1: float, h1: float) -> float:
    """ADAMS STEP: cubic from (x0, h0) to (x1, h1), flat outside, C1-smooth."""
    if x <= x0:
        return h0
    if x >= x1:
        return h1
    u = (x - x0) / (x1 - x0)
    return h0 + (h1 - h0) * u * u * (3.0 - 2.0 * u)


def normal_force(delta_m: float, delta_rate_m_s: float, p: ContactParams) -> float:
    """IMPACT normal force, N (>= 0): zero without penetration."""
    if delta_m <= 0.0:
        return 0.0
    f = p.k_n_per_m_e * delta_m**p.exponent + step(delta_m, 0.0, 0.0, p.depth_m, p.c_max_n_s_per_m) * delta_rate_m_s
    return f if f > 0.0 else 0.0


def _step_slope(x: float, x0: float, h0: float, x1: float, h1: float) -> float:
    """d STEP / dx."""
    if x <= x0 or x >= x1:
        return 0.0
    u = (x - x0) / (x1 - x0)
    return (h1 - h0) * 6.0 * u * (1.0 - u) / (x1 - x0)


def friction_coefficient(slip_m_s: float, contact: ContactParams) -> float:
    """ADAMS's signed friction coefficient mu(v) of the slip velocity ``slip_m_s``, m/s.

    The tangential force on the hand is mu(v) f_n along the slip axis:

    - ``STEP(v, -v_s, mu_s, v_s, -mu_s)`` for |v| < v_s: through zero with a slope, so
      mu(v_s) = -mu_s and mu(-v_s) = +mu_s;
    - ``-sign(v) STEP(|v|, v_s, mu_s, v_d, mu_k)`` for v_s <= |v| < v_d;
    - ``-sign(v) mu_k`` beyond v_d.
    """
    v, vs, vd = slip_m_s, contact.v_stiction_m_s, contact.v_friction_m_s
    a = abs(v)
    if a < vs:
        return step(v, -vs, contact.mu_s, vs, -contact.mu_s)
    sign = 1.0 if v > 0 else -1.0
    if a < vd:
        return -sign * step(a, vs, contact.mu_s, vd, contact.mu_k)
    return -sign * contact.mu_k


def friction_slope(slip_m_s: float, contact: ContactParams) -> float:
    """d mu / d v of :func:`friction_coefficient`, s/m (-1.5 mu_s / v_s at zero slip)."""
    v, vs, vd = slip_m_s, contact.v_stiction_m_s, contact.v_friction_m_s
    a = abs(v)
    if a < vs:
        return _step_slope(v, -vs, contact.mu_s, vs, -contact.mu_s)
    if a < vd:
        return -_step_slope(a, vs, contact.mu_s, vd, contact.mu_k)
    return 0.0


def tangential_force(slip_m_s: float, f_n: float, contact: ContactParams) -> float:
    """Friction force along the wall on the hand, N: mu(v) f_n, opposing the slip."""
    if f_n <= 0.0:
        return 0.0
    return friction_coefficient(slip_m_s, contact) * f_n


def make_hand_force(p: ContactParams):
    """A fast, closure-compiled version of the law: ``f(delta, delta_rate, slip) -> (f_n, f_t)``.

    Same mathematics as :func:`normal_force` and :func:`tangential_force` (the tests check them
    equal on a grid); the constants are bound once because the simulator calls this twice per
    physics step.
    """
    k, e, c_max, d = p.k_n_per_m_e, p.exponent, p.c_max_n_s_per_m, p.depth_m
    sqrt = math.sqrt
    mu_s, mu_k, v_s, v_d = p.mu_s, p.mu_k, p.v_stiction_m_s, p.v_friction_m_s

    def hand_force(delta: float, delta_rate: float, slip: float) -> tuple[float, float]:
        if delta <= 0.0:
            return 0.0, 0.0
        if delta >= d:
            c = c_max
        else:
            u = delta / d
            c = c_max * u * u * (3.0 - 2.0 * u)
        f_n = k * (delta * sqrt(delta) if e == 1.5 else delta**e) + c * delta_rate
        if f_n <= 0.0:
            return 0.0, 0.0
        v = slip if slip >= 0.0 else -slip
        if v < v_s:  # STEP(slip, -v_s, mu_s, v_s, -mu_s): through zero with a slope
            u = (slip + v_s) / (2.0 * v_s)
            return f_n, (mu_s - 2.0 * mu_s * u * u * (3.0 - 2.0 * u)) * f_n
        if v < v_d:
            u = (v - v_s) / (v_d - v_s)
            mu = mu_s + (mu_k - mu_s) * u * u * (3.0 - 2.0 * u)
        else:
            mu = mu_k
        return f_n, (-mu * f_n if slip > 0.0 else mu * f_n)

    return hand_force


# --- The compliant palm: a massless pad in series with the IMPACT law -------------------------
#
# (the pad's parameters and its spring: :class:`astropark.control.palm.Palm`)
# A pad of travel L on each hand tip: its surface is what meets the wall, through the IMPACT law
# above, and its compression e (0 <= e < L) carries the same force to the hand:
#
#     P(e, e') = (2 k L / pi) tan(pi e / (2 L)) + lam e e'
#
# a progressive spring (stiffness k at e = 0, rising without bound toward the travel L, so the pad
# never bottoms out hard) and a Hunt-Crossley damper (zero at first touch, so the touchdown has no
# force jump; it grows with the compression). The pad is massless: at every instant the IMPACT
# force on its surface equals P. With the hand tip's penetration past the wall plane delta_h (the
# pad surface sits at the tip when relaxed), the surface's penetration is delta_h - e.


def make_palm_solver(p: ContactParams, stiffness_n_per_m: float, damping_n_s_per_m2: float, travel_m: float, h: float):
    """The series pad-wall balance over one physics step of ``h`` seconds, backward Euler in the
    pad's compression: ``solve(delta_h, delta_h_rate, e0, r0) -> (force_n, e1, r)``.

    Unknown: the pad's compression rate r over the step, e1 = e0 + h r (within [0, L)). The
    surface's penetration is delta_h + h delta_h_rate - e1 (the tip's at the end of the step) and
    its rate delta_h_rate - r; r is the root of g(r) = IMPACT(surface) - P(e1, r), which
    decreases in r on the bracket where P >= 0. Newton's method from ``r0`` (the last step's
    rate), kept inside the bracket by bisection, to 1e-9 m/s. A surface out of the wall at the
    bracket's lower end carries no force: the pad relaxes there with P = 0. (The arithmetic is
    :func:`astropark.simulation.contact_kernels.palm_solve`, compiled.)
    """
    law = (stiffness_n_per_m, damping_n_s_per_m2, travel_m, p.k_n_per_m_e, p.exponent, p.c_max_n_s_per_m, p.depth_m)

    def solve(delta_h: float, delta_h_rate: float, e0: float, r0: float) -> tuple[float, float, float]:
        return palm_solve(delta_h, delta_h_rate, e0, r0, h, *law)

    return solve


def explicit_step_limit_s(mass_kg: float, normal_force_n: float, p: ContactParams) -> float:
    """The largest physics step at which the law, applied explicitly, is stable on a body of
    ``mass_kg`` pressed with ``normal_force_n``, s.

    The law's stiffest terms are dampers: the IMPACT damping ``c_max`` along the normal, and the
    friction's slope through zero slip, 1.5 mu_s f_n / v_s, along the wall. Explicit (Euler)
    integration of m v' = -c v is stable for dt < 2 m / c; the limit is that of the stiffer of
    the two. (The spring k delta^e is far softer at the forces of a parking.)
    """
    damping = max(p.c_max_n_s_per_m, 1.5 * p.mu_s * max(normal_force_n, 0.0) / p.v_stiction_m_s)
    return 2.0 * mass_kg / damping
