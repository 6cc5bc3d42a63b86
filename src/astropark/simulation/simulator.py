"""The simulation loop: MuJoCo physics, the contact law at both hands, the controller.

Each physics step: ``mj_step1`` (kinematics at the current state), the contact law at both
hand tips from the fresh tip positions and velocities (:class:`HandContact`), the forces
mapped to joint space with the tip Jacobians into ``qfrc_applied``, then ``mj_step2``
(integration). The controller runs every ``control_period_s`` (a whole multiple of the
physics step) from sensor readings only and its torques are held in between (zero-order
hold). Divergence (non-finite state, a MuJoCo warning, time not advancing) raises
:class:`~astropark.errors.PhysicsError`; a torso-wall contact ends the run as a failed parking.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from ..config import ContactParams, SensingConfig
from ..constants import ARMS
from ..control.controller import ParkingController
from ..errors import ParameterError, PhysicsError, require_positive, require_whole_multiple
from ..metrics.failure import Failure, torso_hit_wall
from .hand_contact import HandContact, ImplicitHandContact
from .log import TickLogger, Trajectory, TrajectoryLog
from .robot import Robot
from .sensing import SensorReader


class Simulator:
    """Runs one parking of ``robot`` under ``controller``.

    Args:
        robot: the compiled robot (its model's timestep is the physics step).
        controller: the parking controller.
        contact: contact-law constants.
        control_period_s: controller period, a whole multiple of the physics step, s.
        sensing: noise on the controller's readings (none by default).
    """

    def __init__(
        self,
        robot: Robot,
        controller: ParkingController,
        *,
        contact: ContactParams | None = None,
        control_period_s: float = 1e-3,
        sensing: SensingConfig | None = None,
    ) -> None:
        require_positive("control_period_s", control_period_s)
        dt = float(robot.model.opt.timestep)
        self.substeps = require_whole_multiple("control_period_s", control_period_s, dt)
        if robot.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise ParameterError("integrator rk4 cannot be split into mj_step1/mj_step2; use euler or implicitfast")
        self.robot = robot
        self.controller = controller
        self.contact = contact or ContactParams()
        self.control_period_s = control_period_s
        self.sensing = sensing

    def reset(self) -> mujoco.MjData:
        """A fresh state at first contact (the robot's ``contact`` keyframe), kinematics computed."""
        model = self.robot.model
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, self.robot.ids["contact_key"])
        mujoco.mj_forward(model, data)
        return data

    def step_control_period(self, data: mujoco.MjData, hands: HandContact | ImplicitHandContact) -> None:
        """Advance one control period: ``substeps`` physics steps with the contact law.

        Raises:
            PhysicsError: time did not advance, the state is not finite, or MuJoCo reported
                unstable accelerations.
        """
        model = self.robot.model
        step1, step2, apply, after = mujoco.mj_step1, mujoco.mj_step2, hands.apply, hands.after_step
        before = data.time
        for _ in range(self.substeps):
            step1(model, data)
            apply()
            step2(model, data)
            after()
        if not data.time > before:
            raise PhysicsError(f"simulation time did not advance at t = {before:.6f} s")
        if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
            raise PhysicsError(f"non-finite state at t = {data.time:.6f} s (diverged)")
        if data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number:
            raise PhysicsError(f"MuJoCo warning mjWARN_BADQACC (unstable accelerations) at t = {data.time:.6f} s")

    def run(self, duration_s: float, *, progress: Callable[[float], None] | None = None) -> Trajectory:
        """Simulate ``duration_s`` seconds from contact and return the trajectory."""
        require_positive("duration_s", duration_s)
        robot, model = self.robot, self.robot.model
        ids = robot.ids
        data = self.reset()
        wall = robot.wall_x_m
        tips = (ids["hand_tip_left"], ids["hand_tip_right"])
        front = ids["torso_front"]
        if ids.get("contact_normal_left", -1) >= 0:
            hands: HandContact | ImplicitHandContact = ImplicitHandContact(
                model, data, ids | {"tip_left": tips[0], "tip_right": tips[1]}, self.contact
            )
        else:
            hands = HandContact(model, data, tips, wall, self.contact)
        sensors = SensorReader(model, self.sensing)
        n_ctrl = int(math.floor(duration_s / self.control_period_s + 1e-9))
        log = TrajectoryLog(n_ctrl + 1)
        logger = TickLogger(log, ids, wall)
        motors = {a: (ids[f"shoulder_{a}_motor"], ids[f"elbow_{a}_motor"]) for a in ARMS}
        site_xpos = data.site_xpos
        failure: Failure | None = None
        self.controller.reset()
        t0 = float(data.time)
        warn0 = int(sum(w.number for w in data.warning))
        rows = 0
        for k in range(n_ctrl + 1):
            t = float(data.time) - t0
            out = self.controller.compute(sensors.read(data.sensordata, t))
            for a in ARMS:
                data.ctrl[motors[a][0]], data.ctrl[motors[a][1]] = out.torque_n_m[a]
            logger.write(k, t, data, out, hands)
            rows = k + 1
            hands.reset_peak()
            if k == n_ctrl:
                break
            if site_xpos[front, 0] >= wall:
                failure = torso_hit_wall(t)
                break
            self.step_control_period(data, hands)
            if progress is not None and k % 50 == 0:
                progress(t)
        if progress is not None:
            progress(float(data.time) - t0)
        if int(sum(w.number for w in data.warning)) > warn0:
            names = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
            raise PhysicsError(f"MuJoCo warning(s) during the run: {', '.join(names)}")
        return Trajectory(
            data=log.data[:rows].copy(),
            mass_kg=robot.total_mass_kg,
            s_max_m=robot.s_max_m,
            failure=failure,
            meta={"timestep_s": float(model.opt.timestep), "control_period_s": self.control_period_s, "wall_x_m": wall},
        )
