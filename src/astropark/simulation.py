"""The simulation loop: MuJoCo physics, the contact law at both hands, the controller.

Each physics step: ``mj_step1`` (kinematics at the current state), the contact law at both
hand tips from the fresh tip positions and velocities, the forces mapped to joint space with
the tip Jacobians into ``qfrc_applied``, then ``mj_step2`` (integration). The controller runs
every ``control_period_s`` (a whole multiple of the physics step) from sensor readings only and
its torques are held in between (zero-order hold). Divergence (non-finite state, a MuJoCo
warning, time not advancing) raises :class:`~astropark.errors.PhysicsError`; a torso-wall
contact ends the run as a failed parking.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd

from .contact import ContactParams, make_hand_force
from .constants import ARMS
from .controller import ControlOutput, ParkingController, SensorReadings
from .errors import ParameterError, PhysicsError, require_non_negative, require_positive, require_whole_multiple
from .record import ParkingRecord
from .robot import Robot

LOG_COLUMNS = (
    "time_s", "torso_x_m", "torso_y_m", "torso_yaw_rad", "torso_vx_m_s", "torso_vy_m_s", "torso_omega_rad_s",
    "q_shoulder_left_rad", "q_elbow_left_rad", "q_wrist_left_rad",
    "q_shoulder_right_rad", "q_elbow_right_rad", "q_wrist_right_rad",
    "qd_shoulder_left_rad_s", "qd_elbow_left_rad_s", "qd_wrist_left_rad_s",
    "qd_shoulder_right_rad_s", "qd_elbow_right_rad_s", "qd_wrist_right_rad_s",
    "tau_shoulder_left_n_m", "tau_elbow_left_n_m", "tau_shoulder_right_n_m", "tau_elbow_right_n_m",
    "fn_left_n", "fn_right_n", "ft_left_n", "ft_right_n", "gap_left_m", "gap_right_m",
    "tip_y_left_m", "tip_y_right_m", "fn_max_in_period_n",
    "expected_force_n", "expected_velocity_m_s", "lambda",
)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated parking, one row per control tick (columns in :data:`LOG_COLUMNS`).

    ``gap_*_m`` is the hand tip's distance from the wall (negative = penetration).
    ``failure`` is set when the run ended as a failed parking (e.g. torso-wall contact).
    """

    data: np.ndarray
    mass_kg: float
    s_max_m: float
    failure: str | None = None
    meta: dict[str, float | str] = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        return self.data[:, LOG_COLUMNS.index(name)]

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame(self.data, columns=list(LOG_COLUMNS))

    def to_parquet(self, path: str | Path) -> Path:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        self.to_dataframe().to_parquet(p, index=False)
        return p

    def to_record(self, label: str = "robot") -> ParkingRecord:
        """The robot's parking as a :class:`ParkingRecord` (total normal force, torso x)."""
        t = self.column("time_s")
        v = self.column("torso_vx_m_s")
        return ParkingRecord(
            time_s=t,
            force_n=self.column("fn_left_n") + self.column("fn_right_n"),
            position_m=self.column("torso_x_m") - self.column("torso_x_m")[0],
            velocity_m_s=v,
            acceleration_m_s2=np.gradient(v, t),
            mass_kg=self.mass_kg,
            label=label,
            failure=self.failure,
        )


@dataclass(frozen=True)
class SensorNoise:
    """White Gaussian noise on the controller's sensor readings (standard deviations, SI).

    Attributes:
        velocity_m_s: torso linear velocity.
        position_m: torso position.
        angle_rad: joint angles and torso yaw.
        angular_rate_rad_s: joint rates and torso yaw rate.
        seed: noise seed (same seed, same run).
    """

    velocity_m_s: float = 0.0
    position_m: float = 0.0
    angle_rad: float = 0.0
    angular_rate_rad_s: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("velocity_m_s", "position_m", "angle_rad", "angular_rate_rad_s"):
            require_non_negative(f"sensor noise {name}", getattr(self, name))

    @property
    def active(self) -> bool:
        return any((self.velocity_m_s, self.position_m, self.angle_rad, self.angular_rate_rad_s))


def _noisy(s: SensorReadings, n: SensorNoise, rng: np.random.Generator) -> SensorReadings:
    from dataclasses import replace

    g = rng.normal
    return replace(
        s,
        torso_yaw_rad=s.torso_yaw_rad + g(0, n.angle_rad) if n.angle_rad else s.torso_yaw_rad,
        torso_omega_rad_s=s.torso_omega_rad_s + g(0, n.angular_rate_rad_s) if n.angular_rate_rad_s else s.torso_omega_rad_s,
        torso_position_m=tuple(v + g(0, n.position_m) for v in s.torso_position_m) if n.position_m else s.torso_position_m,
        torso_velocity_m_s=tuple(v + g(0, n.velocity_m_s) for v in s.torso_velocity_m_s) if n.velocity_m_s else s.torso_velocity_m_s,
        q_rad={a: tuple(v + g(0, n.angle_rad) for v in q) for a, q in s.q_rad.items()} if n.angle_rad else s.q_rad,
        qd_rad_s={a: tuple(v + g(0, n.angular_rate_rad_s) for v in q) for a, q in s.qd_rad_s.items()}
        if n.angular_rate_rad_s else s.qd_rad_s,
    )


class Simulator:
    """Runs one parking of ``robot`` under ``controller``.

    Args:
        robot: the compiled robot (its model's timestep is the physics step).
        controller: the parking controller.
        contact: contact-law constants.
        control_period_s: controller period, a whole multiple of the physics step.
        sensor_noise: noise added to the controller's readings (none by default).
    """

    def __init__(
        self,
        robot: Robot,
        controller: ParkingController,
        *,
        contact: ContactParams | None = None,
        control_period_s: float = 1e-3,
        sensor_noise: SensorNoise | None = None,
    ) -> None:
        require_positive("control_period_s", control_period_s)
        dt = float(robot.model.opt.timestep)
        substeps = require_whole_multiple("control_period_s", control_period_s, dt)
        if robot.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise ParameterError("integrator rk4 cannot be split into mj_step1/mj_step2; use euler or implicitfast")
        self.robot = robot
        self.controller = controller
        self.contact = contact or ContactParams()
        self.substeps = substeps
        self.control_period_s = control_period_s
        self.sensor_noise = sensor_noise if sensor_noise is not None and sensor_noise.active else None

    def _sensor_slices(self) -> dict[str, slice]:
        m = self.robot.model
        out = {}
        for sid in range(m.nsensor):
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SENSOR, sid)
            out[name] = slice(int(m.sensor_adr[sid]), int(m.sensor_adr[sid] + m.sensor_dim[sid]))
        return out

    @staticmethod
    def _readings(sd: np.ndarray, sl: dict[str, slice], t: float, fn: dict[str, float]) -> SensorReadings:
        """Sensor readings (as of the last ``mj_step1``, one physics step old) and hand forces."""
        lin = sd[sl["torso_linvel"]]
        pos = sd[sl["torso_pos"]]
        q = {a: tuple(float(sd[sl[f"{j}_{a}_pos"]][0]) for j in ("shoulder", "elbow", "wrist")) for a in ARMS}
        qd = {a: tuple(float(sd[sl[f"{j}_{a}_vel"]][0]) for j in ("shoulder", "elbow", "wrist")) for a in ARMS}
        return SensorReadings(
            time_s=t,
            torso_yaw_rad=float(sd[sl["torso_yaw_pos"]][0]),
            torso_omega_rad_s=float(sd[sl["torso_angvel"]][2]),
            torso_position_m=(float(pos[0]), float(pos[1])),
            torso_velocity_m_s=(float(lin[0]), float(lin[1])),
            q_rad=q,  # type: ignore[arg-type]
            qd_rad_s=qd,  # type: ignore[arg-type]
            normal_force_n=dict(fn),
        )

    def run(self, duration_s: float, *, progress: Callable[[float], None] | None = None) -> Trajectory:
        """Simulate ``duration_s`` seconds from contact and return the trajectory."""
        require_positive("duration_s", duration_s)
        robot, model = self.robot, self.robot.model
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, robot.ids["contact_key"])
        mujoco.mj_forward(model, data)
        ids = robot.ids
        tips = [ids[f"hand_tip_{a}"] for a in ARMS]
        front = ids["torso_front"]
        wall = robot.wall_x_m
        cp = self.contact
        n_ctrl = int(math.floor(duration_s / self.control_period_s + 1e-9))
        jac6 = np.zeros((6, model.nv))  # both hands' (x, y, z) Jacobian rows, stacked
        jac_rows = (jac6[0:3], jac6[3:6])
        force6 = np.zeros(6)
        vel6 = np.zeros(6)
        sl = self._sensor_slices()
        act = {a: (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"shoulder_{a}_motor"),
                   mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"elbow_{a}_motor")) for a in ARMS}
        qadr = [ids[f"{j}_{a}_qpos"] for a in ARMS for j in ("shoulder", "elbow", "wrist")]
        dadr = [ids[f"{j}_{a}_dof"] for a in ARMS for j in ("shoulder", "elbow", "wrist")]
        log = np.zeros((n_ctrl + 1, len(LOG_COLUMNS)))
        failure: str | None = None
        self.controller.reset()
        out: ControlOutput | None = None
        fn_max = 0.0
        qfrc = data.qfrc_applied

        site_xpos = data.site_xpos
        hand_force = make_hand_force(cp)
        qvel = data.qvel

        last = [0.0, 0.0, 0.0, 0.0]  # f_n left, f_n right, f_t left, f_t right of the last step
        tip_l, tip_r = tips
        jac_l, jac_r = jac_rows
        jac_site, dot = mujoco.mj_jacSite, np.dot  # bound once: this is the hot path

        def contact_step() -> None:
            """Contact law at both tips; hot path (two calls per physics step), kept lean."""
            nonlocal fn_max
            d_l = site_xpos[tip_l, 0] - wall
            d_r = site_xpos[tip_r, 0] - wall
            if d_l <= 0.0 and d_r <= 0.0:
                qfrc[:] = 0.0
                last[0] = last[1] = last[2] = last[3] = 0.0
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
            last[0], last[1], last[2], last[3] = fn_l, fn_r, ft_l, ft_r
            if fn_l + fn_r > fn_max:
                fn_max = fn_l + fn_r

        def record(row: int, t: float) -> None:
            assert out is not None
            log[row, 0] = t
            log[row, 1:4] = data.qpos[[ids["torso_x_qpos"], ids["torso_y_qpos"], ids["torso_yaw_qpos"]]]
            log[row, 4:7] = data.qvel[[ids["torso_x_dof"], ids["torso_y_dof"], ids["torso_yaw_dof"]]]
            log[row, 7:13] = data.qpos[qadr]
            log[row, 13:19] = data.qvel[dadr]
            log[row, 19:23] = (*out.torque_n_m["left"], *out.torque_n_m["right"])
            log[row, 23:35] = (last[0], last[1], last[2], last[3], wall - site_xpos[tip_l, 0],
                               wall - site_xpos[tip_r, 0], site_xpos[tip_l, 1], site_xpos[tip_r, 1], fn_max,
                               out.expected_force_n,
                               out.expected_velocity_m_s, out.lam)

        step1, step2, substeps = mujoco.mj_step1, mujoco.mj_step2, range(self.substeps)
        noise = self.sensor_noise
        rng = np.random.default_rng(noise.seed) if noise is not None else None
        t0 = float(data.time)
        badqacc = data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)]
        warn0 = int(sum(w.number for w in data.warning))
        rows = 0
        for k in range(n_ctrl + 1):
            t = float(data.time) - t0
            readings = self._readings(data.sensordata, sl, t, {"left": last[0], "right": last[1]})
            if noise is not None:
                readings = _noisy(readings, noise, rng)
            out = self.controller.compute(readings)
            for a in ARMS:
                data.ctrl[act[a][0]], data.ctrl[act[a][1]] = out.torque_n_m[a]
            record(k, t)
            rows = k + 1
            fn_max = 0.0
            if k == n_ctrl:
                break
            if data.site_xpos[front, 0] >= wall:
                failure = f"torso touched the wall at t = {t:.3f} s"
                break
            before = data.time
            for _ in substeps:
                step1(model, data)
                contact_step()
                step2(model, data)
            if not data.time > before:
                raise PhysicsError(f"simulation time did not advance at t = {t:.6f} s")
            if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
                raise PhysicsError(f"non-finite state at t = {t:.6f} s (diverged)")
            if badqacc.number:
                raise PhysicsError(f"MuJoCo warning mjWARN_BADQACC (unstable accelerations) at t = {t:.6f} s")
            if progress is not None and k % 50 == 0:
                progress(t)
        if progress is not None:
            progress(float(data.time) - t0)
        if int(sum(w.number for w in data.warning)) > warn0:
            names = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
            raise PhysicsError(f"MuJoCo warning(s) during the run: {', '.join(names)}")
        return Trajectory(
            data=log[:rows].copy(), mass_kg=robot.total_mass_kg, s_max_m=robot.s_max_m, failure=failure,
            meta={"timestep_s": float(model.opt.timestep), "control_period_s": self.control_period_s,
                  "integrator": robot.config.integrator, "wall_x_m": wall},
        )
