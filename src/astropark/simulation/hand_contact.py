"""The contact law applied to the robot's two hand tips, between ``mj_step1`` and ``mj_step2``.

:class:`HandContact` owns its buffers (the stacked tip Jacobians, forces and velocities) and
writes the generalized contact forces J^T F into ``qfrc_applied``. It is the simulator's hot
path (called every physics step), so its work is bound once in :meth:`HandContact.__init__`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..config import ContactParams
from ..constants import ARMS
from ..control.palm import Palm
from .contact import make_hand_force, make_palm_solver, tangential_force

#: How far out of the wall a tip that had touched must be to have left it, m: the IMPACT law's
#: damping depth d (0.1 mm), the scale below which the contact is still forming.
BOUNCE_CLEARANCE_M = 1e-4


class _ContactRecords:
    """What both hand-contact classes record for the simulator (see :class:`HandContact`)."""

    def __init__(self) -> None:
        self.normal_force_n = {a: 0.0 for a in ARMS}
        self.tangential_force_n = {a: 0.0 for a in ARMS}
        self.peak_total_normal_n = 0.0
        self.touched_at_s: dict[str, float] = {}
        self.lost_contact = {a: False for a in ARMS}
        #: per hand, the compliant palm's compression, m (0 without a palm)
        self.palm_compression_m = {a: 0.0 for a in ARMS}
        #: per hand, the palm's compression rate over the last step, m/s
        self.palm_rate_m_s = {a: 0.0 for a in ARMS}

    def reset_peak(self) -> None:
        """Start a new window for :attr:`peak_total_normal_n` and :attr:`lost_contact`."""
        self.peak_total_normal_n = 0.0
        for a in ARMS:
            self.lost_contact[a] = False


class HandContact(_ContactRecords):
    """IMPACT + friction at both hand tips of one ``MjData``.

    After each :meth:`apply`: ``normal_force_n`` and ``tangential_force_n`` hold the last
    step's per-hand forces (on the hand; normal pushes away from the wall, tangential along
    +y), and ``peak_total_normal_n`` the largest total normal force since :meth:`reset_peak`.
    ``touched_at_s`` holds each hand's first step with a force (its start time, s) and
    ``lost_contact`` whether the tip of a hand that had touched was more than
    :data:`BOUNCE_CLEARANCE_M` out of the wall in a step since :meth:`reset_peak`; a tip that
    only grazes the surface (within the law's damping depth) has not left it.
    :class:`ImplicitHandContact` keeps the same records.

    Args:
        model, data: the compiled robot and its state.
        tip_site_ids: site ids of the left and right hand tips.
        wall_x_m: the wall's position along x, m.
        params: contact constants.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        tip_site_ids: tuple[int, int],
        wall_x_m: float,
        params: ContactParams,
        palm: Palm | None = None,
    ) -> None:
        super().__init__()
        touched, lost = self.touched_at_s, self.lost_contact
        clearance = BOUNCE_CLEARANCE_M
        jac6 = np.zeros((6, model.nv))  # both hands' (x, y, z) Jacobian rows, stacked
        jac_l, jac_r = jac6[0:3], jac6[3:6]
        force6 = np.zeros(6)
        vel6 = np.zeros(6)
        qfrc, qvel, site_xpos = data.qfrc_applied, data.qvel, data.site_xpos
        tip_l, tip_r = tip_site_ids
        wall = wall_x_m
        rigid = make_hand_force(params)

        def hand_force(delta: float, delta_rate: float, slip: float, arm: str) -> tuple[float, float]:
            return rigid(delta, delta_rate, slip)

        with_palm = palm is not None and palm.compliant
        if with_palm:
            hand_force = self._palm_hand_force(params, palm, float(model.opt.timestep))  # type: ignore[arg-type]
        jac_site, dot = mujoco.mj_jacSite, np.dot
        fn, ft = self.normal_force_n, self.tangential_force_n
        comp = self.palm_compression_m
        h = float(model.opt.timestep)

        def apply() -> None:
            d_l = site_xpos[tip_l, 0] - wall
            d_r = site_xpos[tip_r, 0] - wall
            if d_l <= 0.0 and d_r <= 0.0 and comp["left"] <= 0.0 and comp["right"] <= 0.0:
                qfrc[:] = 0.0
                fn["left"] = fn["right"] = ft["left"] = ft["right"] = 0.0
                for a, d in (("left", d_l), ("right", d_r)):
                    if d < -clearance and a in touched:
                        lost[a] = True
                return
            # a rigid hand out of the wall carries no force: no Jacobian (a palm's solve needs
            # the tip's rate whatever its position)
            if d_l > 0.0 or with_palm:
                jac_site(model, data, jac_l, None, tip_l)
            else:
                jac_l[:] = 0.0
            if d_r > 0.0 or with_palm:
                jac_site(model, data, jac_r, None, tip_r)
            else:
                jac_r[:] = 0.0
            dot(jac6, qvel, out=vel6)
            fn_l, ft_l = hand_force(d_l, vel6[0], vel6[1], "left")
            fn_r, ft_r = hand_force(d_r, vel6[3], vel6[4], "right")
            # the wall pushes each hand in -x; friction acts along y
            force6[0], force6[1], force6[3], force6[4] = -fn_l, ft_l, -fn_r, ft_r
            dot(force6, jac6, out=qfrc)
            fn["left"], fn["right"], ft["left"], ft["right"] = fn_l, fn_r, ft_l, ft_r
            if fn_l + fn_r > self.peak_total_normal_n:
                self.peak_total_normal_n = fn_l + fn_r
            for a, f, d, v in (("left", fn_l, d_l, vel6[0]), ("right", fn_r, d_r, vel6[3])):
                if f > 0.0 and a not in touched:
                    touched[a] = float(data.time)
                elif d + (h * v - comp[a] if comp[a] > 0.0 else 0.0) < -clearance and a in touched:
                    lost[a] = True  # the tip (or its palm's surface) is out of the wall

        #: Apply the law at the current kinematics (call after ``mj_step1``).
        self.apply = apply
        #: Nothing to record after the step: the forces above are the ones applied.
        self.after_step = lambda: None

    def _palm_hand_force(self, params: ContactParams, palm: Palm, h: float):
        """The law through each hand's compliant palm: (delta, rate, slip, arm) -> (f_n, f_t);
        advances the palm's compression by one step."""
        solve = make_palm_solver(params, palm.stiffness_n_per_m, palm.damping_n_s_per_m2, palm.travel_m, h)
        comp, rate = self.palm_compression_m, self.palm_rate_m_s

        def hand_force(delta: float, delta_rate: float, slip: float, arm: str) -> tuple[float, float]:
            f, comp[arm], rate[arm] = solve(delta, delta_rate, comp[arm], rate[arm])
            return f, tangential_force(slip, f, params)

        return hand_force


#: Weight of the end-of-step velocity in the IMPACT damping and spring (0.5: the trapezoidal
#: rule, second order; 1.0: backward Euler, first order, which lags the touchdown by about two
#: steps and cost 1.2 % of B.1's peak force at 1e-4 s, against 0.4 % for 0.5). The friction
#: slope stays backward Euler: its stiffness needs L-stability (the trapezoidal rule rang there).
NORMAL_DAMPING_THETA = 0.5


class ImplicitHandContact(_ContactRecords):
    """The same law through the hand-contact actuators of ``physics.mode = "implicit"``.

    Each physics step, after ``mj_step1`` (which computes the actuators' lengths and
    velocities: the tip's penetration delta, its rate v and its slip velocity w in the wall
    frame), with c = STEP(delta, 0, 0, d, c_max), K = e k delta^(e-1) and theta =
    :data:`NORMAL_DAMPING_THETA`:

    - normal actuator: force on the hand -(k delta^e + c v_theta) with v_theta = theta v_end +
      (1 - theta) v_start, the IMPACT law with its damping on the trapezoidal rule, carried as
      ``ctrl = -(k delta^e + (1 - theta) c v)`` and a velocity bias ``-(theta c + theta h K)``
      that ``implicitfast`` integrates implicitly (the h K term evaluates the spring at the end
      of the step, k(delta + h v) ~ k(delta) + h K v);
    - tangential actuator: the ADAMS friction linearised about the current slip w0,
      mu(w) f_n ~ mu(w0) f_n - D (w - w0) with D = -mu'(w0) f_n >= 0: ``ctrl = mu(w0) f_n + D w0``
      and velocity bias ``-D`` (backward Euler; the slope through zero slip is the stiff part;
      the destabilising negative slope between v_s and v_d stays explicit, D = 0 there);
    - unilateral: a tip out of the wall, or whose law would pull (k delta^e + c v <= 0 at the
      start of the step), gets no force at all.

    After :meth:`after_step` (call it after ``mj_step2``), ``normal_force_n`` and
    ``tangential_force_n`` hold the forces the step applied, as the implicit integrator used them.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        actuator_ids: dict[str, int],
        params: ContactParams,
        palm: Palm | None = None,
    ) -> None:
        super().__init__()
        touched, lost = self.touched_at_s, self.lost_contact
        clearance = BOUNCE_CLEARANCE_M
        h = float(model.opt.timestep)
        length, velocity, ctrl, bias = data.actuator_length, data.actuator_velocity, data.ctrl, model.actuator_biasprm
        k, e, c_max, depth = params.k_n_per_m_e, params.exponent, params.c_max_n_s_per_m, params.depth_m
        theta = NORMAL_DAMPING_THETA
        h_e_theta = theta * float(model.opt.timestep) * e
        mu_s, mu_k, vs, vd = params.mu_s, params.mu_k, params.v_stiction_m_s, params.v_friction_m_s
        # the zero-slip STEP(w, -vs, mu_s, vs, -mu_s) = mu_s - 2 mu_s u^2 (3 - 2 u), u = (w + vs) / (2 vs)
        two_vs, d_mu = 2.0 * vs, mu_k - mu_s
        hands = [(a, actuator_ids[f"contact_normal_{a}"], actuator_ids[f"contact_tangential_{a}"]) for a in ARMS]
        fn, ft = self.normal_force_n, self.tangential_force_n
        # per hand, the law as set for the step under way: (explicit normal force, normal implicit
        # damping, friction offset, friction damping); its applied value is known at the step's end
        applied = {a: (0.0, 0.0, 0.0, 0.0) for a in ARMS}
        # The implicit step uses the start-of-step Jacobian: the force it applied is the law at
        # J(q_start) v_end, not at the next step's J(q_end) v_end (their difference, the arm's
        # curvature times h, is worth several newtons through the contact damping).
        jac6 = np.zeros((6, model.nv))
        jac_rows = (jac6[0:3], jac6[3:6])
        vel6 = np.zeros(6)
        qvel = data.qvel
        tips = [actuator_ids[f"tip_{a}"] for a in ARMS]
        jac_site, dot = mujoco.mj_jacSite, np.dot
        # a compliant palm: its surface meets the wall; the force it carries is applied
        # explicitly (the pad is soft: its damping over the hand's mass is far from stiff)
        palm_solve = None
        if palm is not None and palm.compliant:
            palm_solve = make_palm_solver(params, palm.stiffness_n_per_m, palm.damping_n_s_per_m2, palm.travel_m, h)
        comp, comp_rate = self.palm_compression_m, self.palm_rate_m_s

        def after_step() -> None:
            dot(jac6, qvel, out=vel6)
            vel = vel6.tolist()
            total = 0.0
            for (arm, _, _), off in zip(hands, (0, 3), strict=True):
                f_exp0, c_imp0, off0, d_imp0 = applied[arm]
                if c_imp0 == 0.0 and f_exp0 == 0.0:
                    fn[arm] = ft[arm] = 0.0
                    continue
                f_prev = f_exp0 + c_imp0 * vel[off]
                fn[arm] = f_prev if f_prev > 0.0 else 0.0
                ft[arm] = off0 - d_imp0 * vel[off + 1]
                total += fn[arm]
                if arm not in touched and fn[arm] > 0.0:
                    touched[arm] = float(data.time) - h  # the step's start
            if total > self.peak_total_normal_n:
                self.peak_total_normal_n = total

        def apply() -> None:
            vel, lengths = velocity.tolist(), length.tolist()
            for (arm, n, t), tip, rows in zip(hands, tips, jac_rows, strict=True):
                v = vel[n]
                w = vel[t]
                delta = lengths[n]
                if palm_solve is not None:
                    f, comp[arm], comp_rate[arm] = palm_solve(delta, v, comp[arm], comp_rate[arm])
                    if delta + h * v - comp[arm] < -clearance and arm in touched:
                        lost[arm] = True  # the palm's surface is out of the wall
                    f_exp, c_imp = f, 0.0
                elif delta > 0.0:
                    if delta >= depth:
                        c = c_max
                    else:
                        u = delta / depth
                        c = c_max * u * u * (3.0 - 2.0 * u)
                    spring = k * delta**e
                    f = spring + c * v
                    f_exp = spring + (1.0 - theta) * c * v
                    c_imp = theta * c + h_e_theta * spring / delta
                else:
                    f = 0.0
                    if delta < -clearance and arm in touched:
                        lost[arm] = True  # the tip is out of the wall
                if f <= 0.0:
                    ctrl[n] = ctrl[t] = 0.0
                    bias[n, 2] = bias[t, 2] = 0.0
                    applied[arm] = (0.0, 0.0, 0.0, 0.0)
                    continue
                jac_site(model, data, rows, None, tip)
                ctrl[n] = -f_exp
                bias[n, 2] = -c_imp
                # ADAMS friction and its slope at the current slip w
                a = w if w >= 0.0 else -w
                if a < vs:
                    u = (w + vs) / two_vs
                    mu = mu_s - 2.0 * mu_s * u * u * (3.0 - 2.0 * u)
                    d_imp = 6.0 * mu_s * u * (1.0 - u) / vs * f  # -mu'(w) f_n >= 0
                elif a < vd:
                    u = (a - vs) / (vd - vs)
                    mu = mu_s + d_mu * u * u * (3.0 - 2.0 * u)
                    if w > 0.0:
                        mu = -mu
                    d_imp = 0.0  # negative damping: explicit
                else:
                    mu = -mu_k if w > 0.0 else mu_k
                    d_imp = 0.0
                off = mu * f + d_imp * w
                ctrl[t] = off
                bias[t, 2] = -d_imp
                applied[arm] = (f_exp, c_imp, off, d_imp)

        #: Set the actuators from the current kinematics (call after ``mj_step1``).
        self.apply = apply
        #: Record the forces the step applied (call after ``mj_step2``).
        self.after_step = after_step
