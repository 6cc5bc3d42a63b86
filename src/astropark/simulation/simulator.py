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
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from ..config import ContactParams, SensingConfig
from ..constants import ACTUATED_JOINTS, ARMS, CONTROL_PERIOD_S, RK4_REFUSAL
from ..control.controller import ControlOutput, SensorReadings
from ..control.protocol import Controller
from ..control.torque_limits import available_torque_n_m
from ..errors import ParameterError, PhysicsError, require_positive, require_whole_multiple
from ..metrics.failure import Failure, no_contact, torso_hit_wall
from .delays import DelayLine, whole_ticks
from .grasp import GripSettings
from .hand_contact import HandContact, ImplicitHandContact
from .log import TickLogger, Trajectory, TrajectoryLog
from .robot import APPROACH_KEY, Robot, rail_depth_m
from .sensing import SensorReader

#: MuJoCo's flag that skips its sensor computations (set for all but a period's last step)
_SENSORS_OFF = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
_BAD_QACC = int(mujoco.mjtWarning.mjWARN_BADQACC)


class Simulator:
    """Runs one parking of ``robot`` under ``controller``.

    Args:
        robot: the compiled robot (its model's timestep is the physics step).
        controller: the parking controller (any :class:`~astropark.control.protocol.Controller`:
            the simulator uses only its ``reset``, ``compute`` and ``declaration``).
        contact: contact-law constants.
        control_period_s: controller period, a whole multiple of the physics step, s.
        sensing: noise on the controller's readings (none by default).
        actuation_delay_s: time from a torque command to the drives, s (rounded down to whole
            control periods; the drives give no torque until the first command arrives).
        on_step: called with the state after every physics step (for checks and probes).
    """

    def __init__(
        self,
        robot: Robot,
        controller: Controller,
        *,
        contact: ContactParams | None = None,
        control_period_s: float = CONTROL_PERIOD_S,
        sensing: SensingConfig | None = None,
        actuation_delay_s: float = 0.0,
        on_step: Callable[[mujoco.MjData], None] | None = None,
        grip: GripSettings | None = None,
    ) -> None:
        require_positive("control_period_s", control_period_s)
        if not (math.isfinite(actuation_delay_s) and actuation_delay_s >= 0.0):
            raise ParameterError(f"actuation_delay_s must be >= 0, got {actuation_delay_s!r}")
        dt = float(robot.model.opt.timestep)
        self.substeps = require_whole_multiple("control_period_s", control_period_s, dt)
        if robot.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
            raise ParameterError(f"integrator {RK4_REFUSAL}")
        self.robot = robot
        self.controller = controller
        self.contact = contact or ContactParams()
        self.control_period_s = control_period_s
        self.sensing = sensing
        self.actuation_delay_s = actuation_delay_s
        self.on_step = on_step
        #: the MuJoCo state the period's checks last read, and its (qpos, qvel, warning counts)
        self._state_views: tuple | None = None
        #: the hands' range sensors' sites (left, right)
        self._range_sites = tuple(
            mujoco.mj_name2id(robot.model, mujoco.mjtObj.mjOBJ_SITE, f"hand_range_{a}") for a in ARMS
        )
        #: the spatial robot's grasp of the rail (None: open hands)
        self.grip = grip

    def start_state(self) -> mujoco.MjData:
        """A fresh start state (the robot's ``approach`` or ``contact`` keyframe, as
        ``scenario.start`` says), kinematics computed."""
        model = self.robot.model
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, self.robot.ids[f"{self.robot.start_key}_key"])
        mujoco.mj_forward(model, data)
        return data

    @property
    def approaching(self) -> bool:
        """True if the run starts in free flight."""
        return self.robot.start_key == APPROACH_KEY

    def _max_ticks(self, duration_s: float) -> int:
        """Control ticks to allocate: the duration after contact, plus (approach) three times
        the free-flight time to the wall, after which a run without contact ends."""
        extra = 0.0
        if self.approaching:
            sc = self.robot.scenario
            extra = 3.0 * (sc.approach_gap_m + self.robot.reach_out_m) / sc.v_x_m_s
        return whole_ticks(duration_s + extra, self.control_period_s)

    def step_control_period(self, data: mujoco.MjData, hands: HandContact | ImplicitHandContact) -> None:
        """Advance one control period: ``substeps`` physics steps with the contact law.

        Raises:
            PhysicsError: time did not advance, the state is not finite, or MuJoCo reported
                unstable accelerations.
        """
        model = self.robot.model
        step1, step2, apply, after = mujoco.mj_step1, mujoco.mj_step2, hands.apply, hands.after_step
        before = data.time
        probe = self.on_step
        if probe is None:
            # the sensors are read once per period, after it: MuJoCo computes them only in its
            # last step (their values feed nothing in the dynamics, so the state is the same to
            # the bit; the accelerometer's pass alone costs a few microseconds per step)
            # Each step's record is taken with the next step's apply, in one call (the same
            # numbers: the call's overhead was most of the contact law's cost)
            record_and_apply, n = hands.record_and_apply, self.substeps
            if n > 1:
                flags = model.opt.disableflags
                model.opt.disableflags = flags | _SENSORS_OFF
                try:
                    step1(model, data)
                    apply()
                    step2(model, data)
                    for _ in range(n - 2):
                        step1(model, data)
                        record_and_apply()
                        step2(model, data)
                finally:
                    model.opt.disableflags = flags
                step1(model, data)
                record_and_apply()
            else:
                step1(model, data)
                apply()
            step2(model, data)
            after()
        else:
            for _ in range(self.substeps):
                step1(model, data)
                apply()
                step2(model, data)
                after()
                probe(data)
        if not data.time > before:
            raise PhysicsError(f"simulation time did not advance at t = {before:.6f} s")
        views = self._state_views
        if views is None or views[0] is not data:  # MuJoCo's arrays as views, made once per state
            views = self._state_views = (data, data.qpos, data.qvel, data.warning.number)
        _, qpos, qvel, warnings = views
        # a non-finite entry (or one beyond 1e154, far past any parking) makes the sum of squares non-finite
        if not math.isfinite(qpos.dot(qpos) + qvel.dot(qvel)):
            raise PhysicsError(f"non-finite state at t = {data.time:.6f} s (diverged)")
        if warnings[_BAD_QACC]:
            raise PhysicsError(f"MuJoCo warning mjWARN_BADQACC (unstable accelerations) at t = {data.time:.6f} s")

    def _hands(self, data: mujoco.MjData) -> HandContact | ImplicitHandContact:
        """The contact law at both hand tips, as the model's physics mode says."""
        model, ids = self.robot.model, self.robot.ids
        tips = (ids["hand_tip_left"], ids["hand_tip_right"])
        if ids.get("contact_normal_left", -1) >= 0:
            grasp = self.grip.build(model, data, (ids["hand_left"], ids["hand_right"])) if self.grip else None
            return ImplicitHandContact(
                model,
                data,
                ids | {"tip_left": tips[0], "tip_right": tips[1]},
                self.contact,
                self.robot.palm,
                grasp,
                self.robot.rail,
                rail_depth_m(self.robot.scenario),
            )
        return HandContact(model, data, tips, self.robot.wall_x_m, self.contact, self.robot.palm)

    def _sensors(self) -> SensorReader:
        """The controller's sensors, with its estimator on its own model of the arms."""
        declared = self.controller.declaration
        return SensorReader(
            self.robot.model,
            self.sensing,
            kinematics=declared.kinematics,
            contact_force_n=declared.contact_force_n,
            contact_gap_m=declared.contact_gap_m,
            period_s=self.control_period_s,
            compliant_hands=self.robot.palm.compliant,
            rail_z_m=self.robot.rail.center_m[2] if self.robot.rail is not None else None,
        )

    def _meta(
        self,
        touched: dict[str, float],
        detected: dict[str, float],
        bounce: tuple[str, float] | None,
        act_ticks: int,
    ) -> dict[str, object]:
        """What a trajectory records about its run besides the table (times from the start)."""
        robot = self.robot
        return {
            "timestep_s": float(robot.model.opt.timestep),
            "control_period_s": self.control_period_s,
            "actuation_delay_s": act_ticks * self.control_period_s,
            "wall_x_m": robot.wall_x_m,
            "start": "approach" if self.approaching else "catch",
            "first_contact_time_s": min(touched.values()) if touched else (0.0 if not self.approaching else math.nan),
            "contact_time_s": touched,
            "detected_contact_time_s": dict(detected) if self.approaching else {},
            "bounce": bounce,
            "torque_limits_n_m": dict(robot.torque_limits_n_m),
            "speed_limits_rad_s": dict(robot.speed_limits_rad_s),
        }

    def run(self, duration_s: float, *, progress: Callable[[float, float], None] | None = None) -> Trajectory:
        """Simulate from the start state until ``duration_s`` seconds after the first contact
        (a run that never touches the wall ends after :meth:`_max_ticks`) and return the log:
        :meth:`reset`, then :meth:`step` until the run ends, then :meth:`trajectory`."""
        self.reset(duration_s)
        k = 0
        while not self.step().done:
            k += 1
            if progress is not None and k % 50 == 0:
                ep = self._episode
                progress(ep.t, ep.t_end if ep.t_end is not None else ep.t + duration_s)
        if progress is not None:
            progress(self._episode.t, self._episode.t)
        return self.trajectory()

    def reset(self, duration_s: float) -> SensorReadings:
        """Start a run of ``duration_s`` seconds after the first contact from the start state:
        the controller is reset, and the readings of the first control tick are returned."""
        require_positive("duration_s", duration_s)
        robot = self.robot
        data = self.start_state()
        hands = self._hands(data)
        n_max = self._max_ticks(duration_s) if self.approaching else whole_ticks(duration_s, self.control_period_s)
        log = TrajectoryLog(n_max + 1)
        act_ticks = whole_ticks(self.actuation_delay_s, self.control_period_s)
        ep = _Episode(
            data=data,
            hands=hands,
            sensors=self._sensors(),
            # the controller acts now on what it sensed that many ticks ago (its clock is current)
            sensed=DelayLine[SensorReadings](
                whole_ticks(self.sensing.delay_s, self.control_period_s) if self.sensing else 0
            ),
            # the commands on their way to the drives; none has arrived at the start
            commanded=DelayLine[_Command](act_ticks, fill=(_NO_TORQUE, None)),
            act_ticks=act_ticks,
            n_max=n_max,
            log=log,
            logger=TickLogger(log, robot.ids, robot.wall_x_m, robot.model.nq, robot.model.nv),
            drives=_Drives(robot, data),
            t0=float(data.time),
            warn0=int(sum(w.number for w in data.warning)),
            t_end=None if self.approaching else duration_s,
            duration_s=duration_s,
            x_dof=robot.ids["torso_x_dof"],
            front_site=robot.ids["torso_front"],
            v_stop_m_s=self.controller.declaration.v_stop_m_s,
            sensordata=data.sensordata,
            site_xpos=data.site_xpos,
        )
        self._episode = ep
        self.controller.reset(in_contact=not self.approaching)
        ep.readings = self._read(ep)
        return ep.readings

    def _read(self, ep: _Episode) -> SensorReadings:
        """The controller's readings at the current state (delayed as the sensing says)."""
        t = float(ep.data.time) - ep.t0
        readings = ep.sensors.read(ep.sensordata, t, ep.hands.normal_force_n, self._closed_hand_ranges(ep))
        if ep.sensed.ticks:
            readings = replace(ep.sensed(readings), time_s=t)
        return readings

    def _closed_hand_ranges(self, ep: _Episode) -> dict[str, float] | None:
        """A closed hand's range sensor distance, m, along the hand to the rail's front plane
        (by arm; None without a grasp): its fingers wrap the rail, so the rail's front is
        before it wherever its tip has slid up or down it (the contact law's reading, in
        which a closed hand stays on the rail), not only within the rail's height as the
        model's rangefinder sees it."""
        grasp = ep.hands.grasp
        if grasp is None or not grasp.squeeze_n.any():
            return None
        data, wall = ep.data, self.robot.wall_x_m
        out = {}
        for i, arm in enumerate(ARMS):
            if grasp.squeeze_n[i] > 0.0:
                site = self._range_sites[i]
                o_x, d_x = float(data.site_xpos[site, 0]), float(data.site_xmat[site, 2])  # the site's z axis, x part
                out[arm] = (wall - o_x) / d_x if d_x > 1e-6 and wall >= o_x else -1.0
        return out

    def step(
        self,
        torque_n_m: dict[str, tuple[float, float]] | None = None,
        *,
        extra_torque_n_m: dict[str, tuple[float, float]] | None = None,
    ) -> StepResult:
        """One control tick: the controller computes from the current readings, its torques (or
        ``torque_n_m`` in their place, plus ``extra_torque_n_m``; per arm (shoulder, elbow),
        N m) go to the drives within their limits, the tick is logged and checked, and the
        physics advances one control period.

        Returns:
            The controller's output, the next readings, and whether the run has ended (its
            duration after contact is up, the torso touched the wall, or no contact came).

        Raises:
            PhysicsError: the simulation diverged.
            RuntimeError: no run was started with :meth:`reset`, or it has ended.
        """
        ep = getattr(self, "_episode", None)
        if ep is None or ep.done:
            raise RuntimeError("no run in progress: call reset() first")
        data, hands, readings = ep.data, ep.hands, ep.readings
        t = float(data.time) - ep.t0
        out = self.controller.compute(readings)
        if torque_n_m is not None:
            out = replace(out, torque_n_m=torque_n_m)
        if extra_torque_n_m is not None:
            tau = out.torque_n_m
            out = replace(
                out,
                torque_n_m={a: (tau[a][0] + extra_torque_n_m[a][0], tau[a][1] + extra_torque_n_m[a][1]) for a in ARMS},
            )
        for a in ARMS:
            if out.contact[a] and a not in ep.detected:
                ep.detected[a] = readings.time_s
        applied = ep.drives.set(*ep.commanded((out.torque_n_m, out.pitch_torque_n_m)))
        ep.logger.write(ep.k, t, data, out, hands, applied, readings)
        ep.rows = ep.k + 1
        if ep.bounce is None:
            for a in ARMS:
                # a hand off the wall while the robot still approaches it: a bounce
                if hands.lost_contact[a] and data.qvel[ep.x_dof] > ep.v_stop_m_s:
                    ep.bounce = (a, t)
        hands.reset_peak()
        if ep.t_end is None and hands.touched_at_s:
            ep.t_end = min(hands.touched_at_s.values()) - ep.t0 + ep.duration_s
        ep.t = t
        if ep.k == ep.n_max or (ep.t_end is not None and t >= ep.t_end - 1e-9):
            ep.done = True
        elif ep.site_xpos[ep.front_site, 0] >= self.robot.wall_x_m:
            ep.failure = torso_hit_wall(t)
            ep.done = True
        else:
            self.step_control_period(data, hands)
            ep.k += 1
            ep.readings = self._read(ep)
            ep.t = float(data.time) - ep.t0
        return StepResult(out, ep.readings, ep.done)

    @property
    def bounce(self) -> tuple[str, float] | None:
        """The run's first bounce so far (the hand and its time, s), or ``None``."""
        ep = getattr(self, "_episode", None)
        return None if ep is None else ep.bounce

    def last_row(self) -> dict[str, float]:
        """The log's row of the last control tick, by column name (SI units in the names)."""
        ep = self._episode
        ep.logger.fill(ep.rows)
        return dict(zip(ep.log.columns, ep.log.data[max(ep.rows - 1, 0)].tolist(), strict=True))

    def trajectory(self) -> Trajectory:
        """The log of the run so far (the whole run once :meth:`step` said it ended).

        Raises:
            PhysicsError: MuJoCo warned during the run.
        """
        ep = self._episode
        data, hands = ep.data, ep.hands
        if int(sum(w.number for w in data.warning)) > ep.warn0:
            names = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
            raise PhysicsError(f"MuJoCo warning(s) during the run: {', '.join(names)}")
        touched = {a: v - ep.t0 for a, v in hands.touched_at_s.items()}
        meta = self._meta(touched, ep.detected, ep.bounce, ep.act_ticks)
        meta["grasp"] = hands.grasp.summary() if hands.grasp is not None else None
        failure = ep.failure
        if self.approaching and not touched and failure is None and ep.done:
            failure = no_contact(float(data.time) - ep.t0)
        ep.logger.fill(ep.rows)
        return Trajectory(
            data=ep.log.data[: ep.rows].copy(),
            mass_kg=self.robot.total_mass_kg,
            s_max_m=self.robot.s_max_m,
            failure=failure,
            meta=meta,  # type: ignore[arg-type]
        )


@dataclass(frozen=True)
class StepResult:
    """What one control tick gave: the controller's output, the readings of the next tick, and
    whether the run has ended."""

    output: ControlOutput
    readings: SensorReadings
    done: bool


@dataclass(eq=False)
class _Episode:
    """The state of one run between :meth:`Simulator.reset` and its end."""

    data: mujoco.MjData
    hands: HandContact | ImplicitHandContact
    sensors: SensorReader
    sensed: DelayLine[SensorReadings]
    commanded: DelayLine[_Command]
    act_ticks: int
    n_max: int
    log: TrajectoryLog
    logger: TickLogger
    drives: _Drives
    t0: float
    warn0: int
    t_end: float | None
    duration_s: float
    #: ids and the controller's stop speed, looked up once per run (the step is the hot path)
    x_dof: int
    front_site: int
    v_stop_m_s: float
    #: MuJoCo's sensor readings and site positions (views of the state, made once per run)
    sensordata: np.ndarray
    site_xpos: np.ndarray
    readings: SensorReadings | None = None
    k: int = 0
    rows: int = 0
    t: float = 0.0
    done: bool = False
    failure: Failure | None = None
    bounce: tuple[str, float] | None = None
    detected: dict[str, float] = field(default_factory=dict)


_NO_TORQUE = {a: (0.0, 0.0) for a in ARMS}
#: what the controller sends the drives each tick: the arms' planar torques, and a spatial
#: robot's shoulder-pitch torques (None: a planar robot)
_Command = tuple[dict[str, tuple[float, float]], dict[str, float] | None]


class _Drives:
    """The arm drives: the controller's torques within each joint's torque-speed envelope, as
    MuJoCo ``ctrl`` (the ``ctrlrange`` clamps the peak torque again), held for the control
    period. Returns the four torques given, N m (shoulder, elbow; left, right). A spatial
    robot's shoulder-pitch drives take the controller's pitch torques within the shoulder's
    limits (none given: no torque)."""

    def __init__(self, robot: Robot, data: mujoco.MjData) -> None:
        ids = robot.ids
        self._ctrl = data.ctrl
        self._qvel = data.qvel
        # the spatial robot's shoulder-pitch drives, within the shoulder's limits
        self._pitch = [
            (
                a,
                ids[f"shoulder_pitch_{a}_motor"],
                ids[f"shoulder_pitch_{a}_dof"],
                robot.torque_limits_n_m.get(f"shoulder_{a}", math.inf),
                robot.speed_limits_rad_s.get(f"shoulder_{a}", math.inf),
            )
            for a in ARMS
            if ids.get(f"shoulder_pitch_{a}_motor", -1) >= 0
        ]
        self._slots = [
            (
                ids[f"{j}_{a}_motor"],
                ids[f"{j}_{a}_dof"],
                robot.torque_limits_n_m.get(f"{j}_{a}", math.inf),
                robot.speed_limits_rad_s.get(f"{j}_{a}", math.inf),
            )
            for a in ARMS
            for j in ACTUATED_JOINTS
        ]

    def set(
        self, torque_n_m: dict[str, tuple[float, float]], pitch_n_m: dict[str, float] | None = None
    ) -> tuple[float, ...]:
        wish = (*torque_n_m["left"], *torque_n_m["right"])
        given = []
        for (motor, dof, peak, top), tau in zip(self._slots, wish, strict=True):
            if math.isfinite(peak):
                cap = available_torque_n_m(tau, self._qvel[dof], peak, top)
                tau = max(-cap, min(cap, tau))
            self._ctrl[motor] = tau
            given.append(tau)
        for arm, motor, dof, peak, top in self._pitch:
            tau = pitch_n_m[arm] if pitch_n_m is not None else 0.0
            if math.isfinite(peak):
                cap = available_torque_n_m(tau, self._qvel[dof], peak, top)
                tau = max(-cap, min(cap, tau))
            self._ctrl[motor] = tau
        return tuple(given)
