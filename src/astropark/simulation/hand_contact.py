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
from .contact import make_hand_force


class HandContact:
    """IMPACT + friction at both hand tips of one ``MjData``.

    After each :meth:`apply`: ``normal_force_n`` and ``tangential_force_n`` hold the last
    step's per-hand forces (on the hand; normal pushes away from the wall, tangential along
    +y), and ``peak_total_normal_n`` the largest total normal force since :meth:`reset_peak`.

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
    ) -> None:
        self.normal_force_n = {a: 0.0 for a in ARMS}
        self.tangential_force_n = {a: 0.0 for a in ARMS}
        self.peak_total_normal_n = 0.0
        jac6 = np.zeros((6, model.nv))  # both hands' (x, y, z) Jacobian rows, stacked
        jac_l, jac_r = jac6[0:3], jac6[3:6]
        force6 = np.zeros(6)
        vel6 = np.zeros(6)
        qfrc, qvel, site_xpos = data.qfrc_applied, data.qvel, data.site_xpos
        tip_l, tip_r = tip_site_ids
        wall = wall_x_m
        hand_force = make_hand_force(params)
        jac_site, dot = mujoco.mj_jacSite, np.dot
        fn, ft = self.normal_force_n, self.tangential_force_n

        def apply() -> None:
            d_l = site_xpos[tip_l, 0] - wall
            d_r = site_xpos[tip_r, 0] - wall
            if d_l <= 0.0 and d_r <= 0.0:
                qfrc[:] = 0.0
                fn["left"] = fn["right"] = ft["left"] = ft["right"] = 0.0
                return
            if d_l > 0.0:
                jac_site(model, data, jac_l, None, tip_l)
            else:
                jac_l[:] = 0.0
            if d_r > 0.0:
                jac_site(model, data, jac_r, None, tip_r)
            else:
                jac_r[:] = 0.0
            dot(jac6, qvel, out=vel6)
            fn_l, ft_l = hand_force(d_l, vel6[0], vel6[1])
            fn_r, ft_r = hand_force(d_r, vel6[3], vel6[4])
            # the wall pushes each hand in -x; friction acts along y
            force6[0], force6[1], force6[3], force6[4] = -fn_l, ft_l, -fn_r, ft_r
            dot(force6, jac6, out=qfrc)
            fn["left"], fn["right"], ft["left"], ft["right"] = fn_l, fn_r, ft_l, ft_r
            if fn_l + fn_r > self.peak_total_normal_n:
                self.peak_total_normal_n = fn_l + fn_r

        #: Apply the law at the current kinematics (call after ``mj_step1``).
        self.apply = apply

    def reset_peak(self) -> None:
        """Start a new window for :attr:`peak_total_normal_n`."""
        self.peak_total_normal_n = 0.0


class ImplicitHandContact:
    """The same law through the hand-contact actuators of ``physics.mode = "implicit"``.

    Each physics step, after ``mj_step1`` (which computes the actuators' lengths and
    velocities: the tip's penetration delta, its rate and its slip velocity in the wall frame):

    - normal actuator: ``ctrl = -k delta^e`` and velocity bias ``-(c + h K)`` with
      c = STEP(delta, 0, 0, d, c_max) and K = e k delta^(e-1) the spring's stiffness: its force
      on the hand is -(k delta^e + c delta_rate), the IMPACT law, with the damping integrated
      implicitly by ``implicitfast`` and the spring by backward Euler (evaluated at the end of
      the step, k(delta + h v) ~ k(delta) + h K v);
    - tangential actuator: the friction law linearised about the current slip v0,
      mu(v) f_n ~ mu(v0) f_n + mu'(v0) f_n (v - v0): ``ctrl = mu(v0) f_n + D v0`` and velocity
      bias ``-D`` with D = -mu'(v0) f_n >= 0 (the stiff slope through zero slip, implicit; the
      destabilising negative slope between v_s and v_d stays explicit);
    - unilateral: a tip out of the wall, or whose law would pull (k delta^e + c delta_rate <= 0 at
      the start of the step), gets no force at all.

    ``normal_force_n`` and ``tangential_force_n`` hold the forces applied over the step just
    integrated, evaluated with its end-of-step velocities as the implicit integrator used them.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, actuator_ids: dict[str, int],
                 params: ContactParams) -> None:
        from .contact import friction_coefficient, friction_slope

        self.normal_force_n = {a: 0.0 for a in ARMS}
        self.tangential_force_n = {a: 0.0 for a in ARMS}
        self.peak_total_normal_n = 0.0
        length, velocity, ctrl, bias = data.actuator_length, data.actuator_velocity, data.ctrl, model.actuator_biasprm
        k, e, c_max, depth = params.k_n_per_m_e, params.exponent, params.c_max_n_s_per_m, params.depth_m
        h = float(model.opt.timestep)
        hands = [(a, actuator_ids[f"contact_normal_{a}"], actuator_ids[f"contact_tangential_{a}"]) for a in ARMS]
        fn, ft = self.normal_force_n, self.tangential_force_n
        mu_of, slope_of = friction_coefficient, friction_slope

        # the law as set for the step under way: per hand (spring, normal damping, friction
        # offset, friction damping); the force applied over that step is known only at its end
        applied = {a: (0.0, 0.0, 0.0, 0.0) for a in ARMS}

        def apply() -> None:
            total = 0.0
            for arm, n, t in hands:
                # the forces of the step just integrated, at its end-of-step velocities (implicit)
                spring0, damp0, off0, fdamp0 = applied[arm]
                f_prev = spring0 + damp0 * velocity[n]
                fn[arm] = f_prev if f_prev > 0.0 else 0.0
                ft[arm] = off0 - fdamp0 * velocity[t] if f_prev > 0.0 else 0.0
                total += fn[arm]
                delta = length[n]
                f = 0.0
                if delta > 0.0:
                    if delta >= depth:
                        c = c_max
                    else:
                        u = delta / depth
                        c = c_max * u * u * (3.0 - 2.0 * u)
                    spring = k * delta**e
                    f = spring + c * velocity[n]
                    # backward Euler on the spring too: k(delta_next) ~ k(delta) + K h v_next with
                    # K = e k delta^(e-1), i.e. an extra implicit damping h K
                    stiff_damping = h * e * spring / delta
                if f <= 0.0:
                    ctrl[n] = ctrl[t] = 0.0
                    bias[n, 2] = bias[t, 2] = 0.0
                    applied[arm] = (0.0, 0.0, 0.0, 0.0)
                    continue
                ctrl[n] = -spring
                bias[n, 2] = -(c + stiff_damping)
                v0 = velocity[t]
                mu = mu_of(v0, params)
                damping = -slope_of(v0, params) * f
                if damping < 0.0:
                    damping = 0.0
                ctrl[t] = mu * f + damping * v0
                bias[t, 2] = -damping
                applied[arm] = (spring, c + stiff_damping, mu * f + damping * v0, damping)
            if total > self.peak_total_normal_n:
                self.peak_total_normal_n = total

        #: Set the actuators from the current kinematics (call after ``mj_step1``).
        self.apply = apply

    def reset_peak(self) -> None:
        """Start a new window for :attr:`peak_total_normal_n`."""
        self.peak_total_normal_n = 0.0
