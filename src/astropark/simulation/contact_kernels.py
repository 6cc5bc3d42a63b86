"""The contact law compiled (numba) for the simulator's hot path, called every physics step.

Same mathematics as :mod:`astropark.simulation.contact` (the tests hold them equal):

- :func:`palm_solve`: the compliant palm's series balance with the IMPACT law over one step
  (what :func:`astropark.simulation.contact.make_palm_solver` binds);
- :func:`friction_and_slope`: ADAMS's friction coefficient and its damping -mu'(w) f_n;
- :func:`friction_2d`: the same, isotropic in a wall's plane (a spatial robot's hands);
- :func:`implicit_contact_apply`: both hands' contact actuators of ``physics.mode = "implicit"``
  set for the step under way, in one call (see
  :class:`astropark.simulation.hand_contact.ImplicitHandContact`);
- :func:`implicit_contact_record`: the forces a step applied, read from MuJoCo's own moment
  rows right after ``mj_step2`` (the record's reference);
- :func:`contact_step` and :func:`contact_record`: what the simulator calls, once per physics
  step, on :class:`StepBuffers`: the last step's record (from the moment rows saved at its
  start) and this step's apply together. The tests hold them to the two functions above.

Every function is plain Python under ``numba.njit``: ``fn.py_func`` runs it uncompiled. Compiled
code is cached beside the module, so only the first process after an install compiles it.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _palm_residual(end, rate_h, e0, r, h, k, lam, spring_scale, phase, k_a, ex, c_max, d):
    """g(r) = IMPACT(surface) - P(e1, r) and dg/dr, for a compression rate r over the step."""
    e1 = e0 + h * r
    t = math.tan(phase * e1)
    pad = spring_scale * t + lam * e1 * r
    pad_slope = h * k * (1.0 + t * t) + lam * (h * r + e1)
    delta = end - e1
    rate = rate_h - r
    if delta <= 0.0:
        return -pad, -pad_slope
    if delta >= d:
        c = c_max
        dc = 0.0
    else:
        u = delta / d
        c = c_max * u * u * (3.0 - 2.0 * u)
        dc = c_max * 6.0 * u * (1.0 - u) / d
    imp = k_a * delta**ex + c * rate
    if imp <= 0.0:
        return -pad, -pad_slope
    return imp - pad, -(h * (k_a * ex * delta ** (ex - 1.0) + dc * rate) + c) - pad_slope


@_jit
def palm_solve(delta_h, delta_h_rate, e0, r0, h, k, lam, travel, k_a, ex, c_max, d):
    """One step of the pad in series with the IMPACT law -> (force_n, e1, r).

    ``delta_h`` and ``delta_h_rate``: the hand tip's penetration past the wall plane, m, and its
    rate, m/s; ``e0``, ``r0``: the pad's compression, m, and the last step's compression rate,
    m/s (the warm start); ``h`` the step, s; ``k``, ``lam``, ``travel``: the pad's stiffness
    N/m, damping N s/m^2 and travel m; ``k_a``, ``ex``, ``c_max``, ``d``: the IMPACT law's.
    The method is :func:`astropark.simulation.contact.make_palm_solver`'s.
    """
    spring_scale = 2.0 * k * travel / math.pi
    phase = 0.5 * math.pi / travel
    e_top = travel * (1.0 - 1e-6)
    end = delta_h + h * delta_h_rate
    if end <= 0.0 and e0 <= 0.0:
        return 0.0, 0.0, 0.0  # a relaxed pad, out of reach of the wall
    lo = -e0 / h
    if lam > 0.0 and e0 > 0.0:  # a free pad relaxes at -s(e)/(lam e) (first order)
        lo = max(lo, -spring_scale * math.tan(phase * e0) / (lam * e0))
    g_lo = _palm_residual(end, delta_h_rate, e0, lo, h, k, lam, spring_scale, phase, k_a, ex, c_max, d)[0]
    if g_lo <= 0.0:
        return 0.0, max(e0 + h * lo, 0.0), lo  # the surface is off the wall
    hi = (e_top - e0) / h
    r = min(max(r0, lo), hi)
    for _ in range(50):
        g, slope = _palm_residual(end, delta_h_rate, e0, r, h, k, lam, spring_scale, phase, k_a, ex, c_max, d)
        if g > 0.0:
            lo = r
        else:
            hi = r
        step = -g / slope if slope < 0.0 else 0.0
        nxt = r + step
        if not lo < nxt < hi:
            nxt = 0.5 * (lo + hi)
        if abs(nxt - r) < 1e-9 or hi - lo < 1e-9:
            r = nxt
            break
        r = nxt
    e1 = e0 + h * r
    pad = spring_scale * math.tan(phase * e1) + lam * e1 * r
    return (pad if pad > 0.0 else 0.0), e1, r


@_jit
def friction_and_slope(w, f_n, mu_s, mu_k, vs, vd):
    """ADAMS's friction at slip ``w`` (m/s) under ``f_n`` (N) -> (mu(w), D): the signed
    coefficient of :func:`astropark.simulation.contact.friction_coefficient` and the damping
    D = -mu'(w) f_n >= 0 through zero slip (0 elsewhere: the negative slope between v_s and v_d
    stays explicit)."""
    a = w if w >= 0.0 else -w
    if a < vs:  # STEP(w, -vs, mu_s, vs, -mu_s), u = (w + vs) / (2 vs)
        u = (w + vs) / (2.0 * vs)
        return mu_s - 2.0 * mu_s * u * u * (3.0 - 2.0 * u), 6.0 * mu_s * u * (1.0 - u) / vs * f_n
    if a < vd:
        u = (a - vs) / (vd - vs)
        mu = mu_s + (mu_k - mu_s) * u * u * (3.0 - 2.0 * u)
        return (-mu if w > 0.0 else mu), 0.0
    return (-mu_k if w > 0.0 else mu_k), 0.0


@_jit
def friction_2d(wy, wz, f_n, mu_s, mu_k, vs, vd):
    """Isotropic ADAMS friction at the slip (``wy``, ``wz``) on a wall, m/s, under ``f_n``, N
    -> (f_y, f_z, D_yy, D_zz): the force mu(|w|) f_n along the slip (its signed coefficient of
    the slip speed, :func:`friction_and_slope`) and the diagonal of its damping matrix -df/dw.

    That matrix is D_t u u^T + D_s (1 - u u^T) with u the slip's direction, D_s = -mu(|w|) f_n
    / |w| >= 0 across it (the secant) and along it the slope -mu'(|w|) f_n, or the secant where
    that is larger (past the stiction speed, where the planar law leaves the slope explicit);
    the off-diagonal terms stay explicit. At zero slip both are the slope through zero,
    1.5 mu_s f_n / v_s.

    The secant along the slip keeps a sliding hand from chattering: left explicit, kinetic
    friction reverses a slip slower than mu_k f_n h / m within one step (0.06 m/s for a 0.5 kg
    hand under a 200 N grip's 400 N at 1e-4 s), and the hand then rattles at +-mu_k f_n from
    step to step; implicit, the step's friction at most ends the slip. (The planar law keeps
    its explicit slope: its loads are the hand's push alone.)"""
    s = math.sqrt(wy * wy + wz * wz)
    if s == 0.0:
        d0 = 1.5 * mu_s / vs * f_n
        return 0.0, 0.0, d0, d0
    mu, d_t = friction_and_slope(s, f_n, mu_s, mu_k, vs, vd)
    d_s = -mu * f_n / s
    if d_t < d_s:
        d_t = d_s
    uy = wy / s
    uz = wz / s
    f = mu * f_n
    return f * uy, f * uz, d_t * uy * uy + d_s * uz * uz, d_t * uz * uz + d_s * uy * uy


#: :func:`implicit_contact_apply`'s ``law`` vector: its entries, in order.
LAW_FIELDS = (
    "k_n_per_m_e",
    "exponent",
    "c_max_n_s_per_m",
    "depth_m",
    "mu_s",
    "mu_k",
    "v_stiction_m_s",
    "v_friction_m_s",
    "timestep_s",
    "theta",
    "clearance_m",
    "palm_stiffness_n_per_m",
    "palm_damping_n_s_per_m2",
    "palm_travel_m",
    "grip_pull_stiffness_n_per_m",
    "grip_pull_damping_n_s_per_m",
    "grip_release_m",
    "rail_half_length_m",
    "rail_radius_m",
    "rail_height_m",
    "rail_depth_m",
)


@_jit
def implicit_contact_apply(length, velocity, ctrl, bias, acts, law, palm_state, applied, squeeze, on_rail):
    """Set both hands' contact actuators for the step under way (after ``mj_step1``).

    ``length``, ``velocity``, ``ctrl``: the model's actuator arrays; ``bias``: its
    ``actuator_biasprm``; ``acts`` (2, 2): each hand's (normal, tangential) actuator ids, or
    (2, 3) with a vertical one (a spatial robot: the friction is isotropic in the wall's plane,
    :func:`friction_2d`); ``law``: the values of :data:`LAW_FIELDS` (a palm travel of 0: rigid
    hands); ``palm_state`` (2, 2): each hand's pad compression, m, and rate, m/s, advanced here;
    ``applied`` (2, 6): each hand's (explicit normal force, implicit normal damping, friction
    offset and damping along the wall, the same vertically), set here; ``squeeze`` (2,): each
    hand's grip on a rail, N (a spatial robot's: its friction acts on f_n + 2 squeeze);
    ``on_rail`` (2,): set here to 1.0 for a hand whose tip is on the rail, 0.0 otherwise.

    **The rail** (a spatial robot's, ``rail_half_length_m`` > 0; 0: a wall everywhere, as the
    planar robot's). The actuators' reference is the rail's front: the tip's normal length is
    its penetration past it, and its tangential and vertical lengths its place along the wall
    (y, from the rail's middle) and up it (z). A tip within the rail's length and within its
    radius of the rail's axis height (``rail_height_m``) meets the rail's front; elsewhere it
    passes the rail and meets the bulkhead ``rail_depth_m`` (the rail's diameter plus its
    standoff) further on. A gripped hand (squeeze > 0) stays on the rail until it slides past
    an end: wrapped round it, it turns about the rail rather than leaving it up or down. The
    front is flat across the rail's height (its curvature is not modelled).

    A gripped hand (squeeze G > 0) pulled off the rail is held by the grip: a spring and damper
    on its gap (the tip's, or its pad's surface's), the pull at most G, out to G / k plus
    ``grip_release_m``; beyond that the hand has slid off the rail and the grip holds nothing.

    Returns a bit mask: bit 2i, hand i carries a force this step (its Jacobian is needed); bit
    2i + 1, hand i (its pad's surface, with a palm) is out of the wall by more than the clearance.
    """
    k, e, c_max, depth = law[0], law[1], law[2], law[3]
    mu_s, mu_k, vs, vd = law[4], law[5], law[6], law[7]
    h, theta, clearance = law[8], law[9], law[10]
    pk, plam, ptravel = law[11], law[12], law[13]
    gk, gc, grelease = law[14], law[15], law[16]
    half_length, rail_r, rail_z, rail_depth = law[17], law[18], law[19], law[20]
    mask = 0
    for i in range(2):
        n = acts[i, 0]
        t = acts[i, 1]
        v = velocity[n]
        w = velocity[t]
        delta = length[n]
        on_rail[i] = 0.0
        if half_length > 0.0 and acts.shape[1] == 3:
            along = length[t]
            if along < 0.0:
                along = -along
            up = length[acts[i, 2]] - rail_z
            if up < 0.0:
                up = -up
            if along <= half_length and (up <= rail_r or squeeze[i] > 0.0):
                on_rail[i] = 1.0
            else:
                delta -= rail_depth  # past the rail: the bulkhead behind it
        f = 0.0
        f_exp = 0.0
        c_imp = 0.0
        if ptravel > 0.0:
            e0, r0 = palm_state[i, 0], palm_state[i, 1]
            f, e1, r = palm_solve(delta, v, e0, r0, h, pk, plam, ptravel, k, e, c_max, depth)
            palm_state[i, 0] = e1
            palm_state[i, 1] = r
            if delta + h * v - e1 < -clearance:
                mask |= 2 << (2 * i)  # the palm's surface is out of the wall
            f_exp = f
        elif delta > 0.0:
            if delta >= depth:
                c = c_max
            else:
                u = delta / depth
                c = c_max * u * u * (3.0 - 2.0 * u)
            spring = k * delta**e
            f = spring + c * v
            f_exp = spring + (1.0 - theta) * c * v
            c_imp = theta * c + theta * h * e * spring / delta
        elif delta < -clearance:
            mask |= 2 << (2 * i)  # the tip is out of the wall
        grip = squeeze[i]
        pulled = False
        if grip > 0.0 and gk > 0.0:
            # the grip's pull on a hand drawn off the rail: the surface's gap at the step's end
            # (negative: out; the pad's force there is nil)
            gap = delta + h * v - palm_state[i, 0] if ptravel > 0.0 else delta
            hold = grip / gk + grelease
            if -hold <= gap < 0.0:
                mask &= ~(2 << (2 * i))  # held on the rail: not off it
                pull = gk * gap + gc * v
                if pull < -grip:
                    pull = -grip
                if pull < 0.0:
                    f = pull
                    f_exp = pull
                    c_imp = 0.0
                    pulled = True
        if f <= 0.0 and not pulled:
            for col in range(acts.shape[1]):
                ctrl[acts[i, col]] = 0.0
                bias[acts[i, col], 2] = 0.0
            for col in range(6):
                applied[i, col] = 0.0
            continue
        mask |= 1 << (2 * i)
        ctrl[n] = -f_exp
        bias[n, 2] = -c_imp
        applied[i, 0] = f_exp
        applied[i, 1] = c_imp
        if acts.shape[1] == 2:
            mu, d_imp = friction_and_slope(w, f, mu_s, mu_k, vs, vd)
            off = mu * f + d_imp * w
            ctrl[t] = off
            bias[t, 2] = -d_imp
            applied[i, 2] = off
            applied[i, 3] = d_imp
        else:
            z = acts[i, 2]
            wz = velocity[z]
            f_y, f_z, d_y, d_z = friction_2d(w, wz, max(f, 0.0) + 2.0 * squeeze[i], mu_s, mu_k, vs, vd)
            off_y = f_y + d_y * w
            off_z = f_z + d_z * wz
            ctrl[t] = off_y
            bias[t, 2] = -d_y
            ctrl[z] = off_z
            bias[z, 2] = -d_z
            applied[i, 2] = off_y
            applied[i, 3] = d_y
            applied[i, 4] = off_z
            applied[i, 5] = d_z
    return mask


@_jit
def implicit_contact_record(qvel, moment, rowadr, rownnz, colind, acts, applied, fn, ft, fz):
    """The forces the step applied (after ``mj_step2``): each hand's normal force into ``fn``
    (N, >= 0), its friction along the wall into ``ft`` and (``acts`` with a vertical actuator)
    vertically into ``fz``, N. Returns the total normal force, N.

    The implicit step used the start-of-step transmission: the force it applied is the law at
    the actuator's moment row (still the step's start, ``actuator_moment`` with its sparse
    ``rowadr``, ``rownnz``, ``colind``) times the end-of-step ``qvel``, not at the next step's
    (their difference, the arm's curvature times h, is worth several newtons through the
    contact damping). ``acts`` and ``applied`` as in :func:`implicit_contact_apply`.

    The simulator's loop records through :func:`contact_step` instead, after the next
    ``mj_step1``, from the rows saved at the step's start; this is its reference."""
    total = 0.0
    for i in range(2):
        f_exp0, c_imp0, off0, d_imp0 = applied[i, 0], applied[i, 1], applied[i, 2], applied[i, 3]
        if c_imp0 == 0.0 and f_exp0 == 0.0:
            fn[i] = 0.0
            ft[i] = 0.0
            fz[i] = 0.0
            continue
        v = 0.0
        w = 0.0
        n = acts[i, 0]
        for j in range(rowadr[n], rowadr[n] + rownnz[n]):
            v += moment[j] * qvel[colind[j]]
        t = acts[i, 1]
        for j in range(rowadr[t], rowadr[t] + rownnz[t]):
            w += moment[j] * qvel[colind[j]]
        f = f_exp0 + c_imp0 * v
        fn[i] = f if f > 0.0 else 0.0
        ft[i] = off0 - d_imp0 * w
        if acts.shape[1] == 3:
            z = acts[i, 2]
            wz = 0.0
            for j in range(rowadr[z], rowadr[z] + rownnz[z]):
                wz += moment[j] * qvel[colind[j]]
            fz[i] = applied[i, 4] - applied[i, 5] * wz
        total += fn[i]
    return total


@_jit
def _views(buf, ibuf):
    """:class:`StepBuffers`' arrays as views of its two buffers (the layout is its)."""
    n_law, n_axes, nv = ibuf[0], ibuf[1], ibuf[2]
    o = n_law
    law = buf[0:o]
    palm_state = buf[o : o + 4].reshape((2, 2))
    applied = buf[o + 4 : o + 16].reshape((2, 6))
    squeeze = buf[o + 16 : o + 18]
    on_rail = buf[o + 18 : o + 20]
    fn = buf[o + 20 : o + 22]
    ft = buf[o + 22 : o + 24]
    fz = buf[o + 24 : o + 26]
    rows = buf[o + 26 : o + 26 + 6 * nv].reshape((2, 3, nv))
    acts = ibuf[3 : 3 + 2 * n_axes].reshape((2, n_axes))
    counts = ibuf[9:15].reshape((2, 3))
    cols = ibuf[15 : 15 + 6 * nv].reshape((2, 3, nv))
    return law, palm_state, applied, squeeze, on_rail, fn, ft, fz, rows, acts, counts, cols


@_jit
def _row_rate(qvel, rows, counts, cols, i, axis):
    """Hand ``i``'s actuator ``axis``'s velocity: its saved moment row times ``qvel``."""
    r = 0.0
    for j in range(counts[i, axis]):
        r += rows[i, axis, j] * qvel[cols[i, axis, j]]
    return r


@_jit
def _record_from_rows(qvel, acts, applied, fn, ft, fz, rows, counts, cols):
    """:func:`implicit_contact_record` with the step's moment rows as saved at its start."""
    total = 0.0
    for i in range(2):
        if applied[i, 1] == 0.0 and applied[i, 0] == 0.0:
            fn[i] = 0.0
            ft[i] = 0.0
            fz[i] = 0.0
            continue
        f = applied[i, 0] + applied[i, 1] * _row_rate(qvel, rows, counts, cols, i, 0)
        fn[i] = f if f > 0.0 else 0.0
        ft[i] = applied[i, 2] - applied[i, 3] * _row_rate(qvel, rows, counts, cols, i, 1)
        if acts.shape[1] == 3:
            fz[i] = applied[i, 4] - applied[i, 5] * _row_rate(qvel, rows, counts, cols, i, 2)
        total += fn[i]
    return total


@_jit
def contact_record(qvel, buf, ibuf):
    """The forces the last step applied, into :class:`StepBuffers`' ``fn``, ``ft``, ``fz``
    (after ``mj_step2``, or after the next ``mj_step1``: the moment rows are those saved at
    the step's start, the velocity ``qvel`` its end's). Returns the total normal force, N."""
    _, _, applied, _, _, fn, ft, fz, rows, acts, counts, cols = _views(buf, ibuf)
    return _record_from_rows(qvel, acts, applied, fn, ft, fz, rows, counts, cols)


@_jit
def contact_step(qvel, moment, rowadr, rownnz, colind, length, velocity, ctrl, bias, buf, ibuf, record):
    """One call per physics step, after ``mj_step1``: with ``record``, first the forces the
    previous step applied (:func:`contact_record`; ``mj_step1`` leaves ``qvel`` as that step
    ended), then this step's actuators (:func:`implicit_contact_apply`), and the hands' moment
    rows saved for this step's record. Returns the apply's bit mask plus, with ``record`` and a
    force in the previous step, 16 (the total is then in ``buf``'s last entry, N)."""
    law, palm_state, applied, squeeze, on_rail, fn, ft, fz, rows, acts, counts, cols = _views(buf, ibuf)
    flag = 0
    if record:
        total = _record_from_rows(qvel, acts, applied, fn, ft, fz, rows, counts, cols)
        buf[buf.shape[0] - 1] = total
        if total > 0.0:
            flag = 16
    mask = implicit_contact_apply(length, velocity, ctrl, bias, acts, law, palm_state, applied, squeeze, on_rail)
    for i in range(2):
        if mask & (1 << (2 * i)):
            for axis in range(acts.shape[1]):
                a = acts[i, axis]
                start = rowadr[a]
                n = rownnz[a]
                counts[i, axis] = n
                for j in range(n):
                    rows[i, axis, j] = moment[start + j]
                    cols[i, axis, j] = colind[start + j]
    return mask | flag


class StepBuffers:
    """The state :func:`contact_step` and :func:`contact_record` work on, in two buffers (one
    float, one integer), so that a call passes two of them rather than ten arrays (the call's
    overhead, not its arithmetic, was most of the contact law's cost per step); the attributes
    are views of them, written in place by the kernels.

    Args:
        law: :func:`law_vector`'s values.
        acts: (2, 2) or (2, 3) per hand, the contact actuators' ids (normal, tangential[,
            vertical]).
        nv: the model's degrees of freedom (the longest moment row).
    """

    def __init__(self, law: np.ndarray, acts: np.ndarray, nv: int) -> None:
        n_law, n_axes = len(law), acts.shape[1]
        self.buf = np.zeros(n_law + 26 + 6 * nv + 1)
        self.ibuf = np.zeros(15 + 6 * nv, dtype=np.int64)
        self.ibuf[:3] = (n_law, n_axes, nv)
        self.ibuf[3 : 3 + acts.size] = acts.ravel()
        views = _views(self.buf, self.ibuf)
        self.law, self.palm_state, self.applied, self.squeeze, self.on_rail, self.fn, self.ft, self.fz = views[:8]
        self.acts = views[9]
        self.law[:] = law


def law_vector(values: dict[str, float]) -> np.ndarray:
    """:func:`implicit_contact_apply`'s ``law`` from named values (all of :data:`LAW_FIELDS`)."""
    return np.array([float(values[name]) for name in LAW_FIELDS])
