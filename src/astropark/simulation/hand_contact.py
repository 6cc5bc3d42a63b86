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
from .contact_kernels import LAW_FIELDS, StepBuffers, contact_record, contact_step, law_vector
from .contact_spatial import Rail
from .grasp import RailGrasp

#: How far out of the wall a tip that had touched must be to have left it, m: the IMPACT law's
#: damping depth d (0.1 mm), the scale below which the contact is still forming.
BOUNCE_CLEARANCE_M = 1e-4


class _ContactRecords:
    """What both hand-contact classes record for the simulator (see :class:`HandContact`)."""

    def __init__(self) -> None:
        #: per hand (left, right), the last step's normal and tangential forces, N
        self._fn = np.zeros(2)
        self._ft = np.zeros(2)
        #: per hand, the last step's vertical friction (a spatial robot's hands; not logged), N
        self._fz = np.zeros(2)
        self.peak_total_normal_n = 0.0
        self.touched_at_s: dict[str, float] = {}
        self.lost_contact = {a: False for a in ARMS}
        #: the hands' grips on a rail (a spatial robot with ``controller.grasp = "grip"``)
        self.grasp: RailGrasp | None = None

    @property
    def normal_force_n(self) -> dict[str, float]:
        """Per hand, the last step's normal force on it, N (>= 0; it pushes away from the wall)."""
        left, right = self._fn.tolist()
        return {"left": left, "right": right}

    @property
    def tangential_force_n(self) -> dict[str, float]:
        """Per hand, the last step's friction on it along +y, N."""
        left, right = self._ft.tolist()
        return {"left": left, "right": right}

    @property
    def forces_n(self) -> tuple[float, float, float, float]:
        """The last step's (normal left, normal right, tangential left, tangential right), N."""
        fn, ft = self._fn, self._ft
        return float(fn[0]), float(fn[1]), float(ft[0]), float(ft[1])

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
        #: per hand, the compliant palm's compression, m (0 without a palm)
        self.palm_compression_m = {a: 0.0 for a in ARMS}
        #: per hand, the palm's compression rate over the last step, m/s
        self.palm_rate_m_s = {a: 0.0 for a in ARMS}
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
        fn, ft = self._fn, self._ft
        comp = self.palm_compression_m
        h = float(model.opt.timestep)

        def apply() -> None:
            d_l = site_xpos[tip_l, 0] - wall
            d_r = site_xpos[tip_r, 0] - wall
            if d_l <= 0.0 and d_r <= 0.0 and comp["left"] <= 0.0 and comp["right"] <= 0.0:
                qfrc[:] = 0.0
                fn[:] = 0.0
                ft[:] = 0.0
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
            fn[0], fn[1], ft[0], ft[1] = fn_l, fn_r, ft_l, ft_r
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
        #: :meth:`after_step` then :meth:`apply`: here the apply alone.
        self.record_and_apply = apply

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

    @property
    def palm_compression_m(self) -> dict[str, float]:
        """Per hand, the compliant palm's compression, m (0 without a palm)."""
        return dict(zip(ARMS, self._palm_state[:, 0].tolist(), strict=True))

    @property
    def palm_rate_m_s(self) -> dict[str, float]:
        """Per hand, the palm's compression rate over the last step, m/s."""
        return dict(zip(ARMS, self._palm_state[:, 1].tolist(), strict=True))

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        actuator_ids: dict[str, int],
        params: ContactParams,
        palm: Palm | None = None,
        grasp: RailGrasp | None = None,
        rail: Rail | None = None,
        bulkhead_depth_m: float = 0.0,
    ) -> None:
        super().__init__()
        touched, lost = self.touched_at_s, self.lost_contact
        h = float(model.opt.timestep)
        compliant = palm is not None and palm.compliant
        self.grasp = grasp
        pad = palm if palm is not None and compliant else Palm()  # travel 0: rigid hands
        law = law_vector(
            {
                **{name: getattr(params, name) for name in LAW_FIELDS[:8]},
                "timestep_s": h,
                "theta": NORMAL_DAMPING_THETA,
                "clearance_m": BOUNCE_CLEARANCE_M,
                # a compliant palm: its surface meets the wall; the force it carries is applied
                # explicitly (the pad is soft: its damping over the hand's mass is far from stiff)
                "palm_stiffness_n_per_m": pad.stiffness_n_per_m,
                "palm_damping_n_s_per_m2": pad.damping_n_s_per_m2,
                "palm_travel_m": pad.travel_m,
                # a closed hand's hold on the rail against a pull (none with open hands)
                "grip_pull_stiffness_n_per_m": grasp.settings.pull_stiffness_n_per_m if grasp else 0.0,
                "grip_pull_damping_n_s_per_m": grasp.settings.pull_damping_n_s_per_m if grasp else 0.0,
                "grip_release_m": grasp.settings.release_m if grasp else 0.0,
                # a spatial robot's rail (none: the wall everywhere); the actuators' reference
                # (the wall's site) is the rail's front at y = 0, z = 0
                "rail_half_length_m": 0.5 * rail.length_m if rail else 0.0,
                "rail_radius_m": rail.radius_m if rail else 0.0,
                "rail_height_m": rail.center_m[2] if rail else 0.0,
                "rail_depth_m": bulkhead_depth_m if rail else 0.0,
            }
        )
        # a spatial robot's hands also carry a vertical friction actuator (isotropic friction)
        axes = ["normal", "tangential"] + (["vertical"] if actuator_ids.get("contact_vertical_left", -1) >= 0 else [])
        acts = np.array([[actuator_ids[f"contact_{axis}_{a}"] for axis in axes] for a in ARMS], dtype=np.int64)
        # the kernels' state, in two buffers of which these are views (the pad's compression, m,
        # and its rate, m/s, per hand: read by the properties above)
        buffers = StepBuffers(law, acts, model.nv)
        buf, ibuf = buffers.buf, buffers.ibuf
        self._fn, self._ft, self._fz = buffers.fn, buffers.ft, buffers.fz
        self._palm_state = buffers.palm_state
        #: per hand (left, right), 1.0 while its tip is on the rail (set every step)
        self.on_rail = buffers.on_rail
        #: per hand, the law as set for the step under way (2, 6): explicit normal force, N, normal
        #: implicit damping, N s/m, friction offset, N, and damping, N s/m, along the wall, the
        #: same vertically
        self.step_law = buffers.applied
        fn2 = buffers.fn
        if grasp is not None:
            buffers.squeeze[:] = grasp.squeeze_n
            grasp.squeeze_n = buffers.squeeze  # the grasp sets its squeeze where the law reads it
            grasp.applied = buffers.applied
            grasp.on_rail = buffers.on_rail
        length, velocity, ctrl, bias = data.actuator_length, data.actuator_velocity, data.ctrl, model.actuator_biasprm
        qvel, moment = data.qvel, data.actuator_moment
        rowadr, rownnz, colind = data.moment_rowadr, data.moment_rownnz, data.moment_colind
        step = contact_step

        def recorded(total: float) -> None:
            """A step's record, its Python side (``total`` > 0): first touches and the peak."""
            if len(touched) < 2:
                for arm, f in zip(ARMS, fn2.tolist(), strict=True):
                    if f > 0.0 and arm not in touched:
                        touched[arm] = float(data.time) - h  # the step's start
            if total > self.peak_total_normal_n:
                self.peak_total_normal_n = total

        def left_wall(mask: int) -> None:
            """A step's apply, its Python side (``mask`` with a hand off the wall)."""
            for i, arm in enumerate(ARMS):
                if mask & (2 << 2 * i) and arm in touched:
                    lost[arm] = True  # the tip (its palm's surface) is out of the wall

        def after_step() -> None:
            total = contact_record(qvel, buf, ibuf)
            if total > 0.0:
                recorded(total)

        def apply() -> None:
            if grasp is not None:
                grasp.update(float(data.time), touched, fn2)
            mask = step(qvel, moment, rowadr, rownnz, colind, length, velocity, ctrl, bias, buf, ibuf, False)
            if mask & 0b1010 and touched:
                left_wall(mask)

        def record_and_apply() -> None:
            mask = step(qvel, moment, rowadr, rownnz, colind, length, velocity, ctrl, bias, buf, ibuf, True)
            if mask & 16:
                recorded(buf[-1])
            if mask & 0b1010 and touched:
                left_wall(mask)

        #: Set the actuators from the current kinematics (call after ``mj_step1``).
        self.apply = apply
        #: Record the forces the step applied (call after ``mj_step2``).
        self.after_step = after_step

        def record_then_apply() -> None:  # a grasp updates between the two (in Python)
            after_step()
            apply()

        #: :meth:`after_step` for the last step, then :meth:`apply` for this one, in one call
        #: (call after ``mj_step1``, which leaves the velocities as the last step ended them)
        self.record_and_apply = record_and_apply if grasp is None else record_then_apply
