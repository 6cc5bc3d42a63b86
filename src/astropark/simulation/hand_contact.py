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
