"""The humanoid parking controller (spec section 6, eqs. 12-23), from sensor readings only.

Four pieces, one module each, behind one small interface (:class:`ParkingController`):

1. :class:`NormalForceMap`: the expected model, started at contact, gives the desired total
   normal force f_x(t) and the expected torso velocity v_d(t); per arm tau = J^T F (eq. 13).
2. :class:`TangentialControl`: f_y = k_f f_x, pushed along the torso's tangential velocity so
   the wall's reaction opposes it (eqs. 14-16); smoothed through zero speed with tanh.
3. :class:`AttitudeControl`: delta_f = k_n theta + k_d omega. A counter-clockwise yaw (theta
   > 0) is reduced by pushing harder with the *right* hand (y < 0):
   f_left = f/2 - delta_f, f_right = f/2 + delta_f (checked in the tests).
4. :class:`VelocityMapping`: tau_out = lambda tau with the incremental PD law of eq. 22 on
   e = v - v_d (robot faster than expected -> lambda grows), the paper's gains. It starts at
   the expected model's force peak (engineering choice, ``mapping_from_peak``; the peak is at
   or after t_s): up to the peak the force is mapped open loop (lambda = 1). A soft touchdown
   stops the hands and forearms, so the robot carries
   8 % less momentum than the expected model's 80 kg point mass (73.3 kg x v0); a velocity
   loop running from contact cuts the force by that much to follow the model's velocity, and
   the human-like peak force is lost (B.1: -5 % with the mapping from contact, +0.2 % from the
   peak; B.2 at 2 m/s travel-limited: -10 % from t_s, -0.9 % from the peak). **Wind-up**: the incremental law
   has no integral action, so it is implemented in its exactly equivalent positional form
   lambda_k = 1 + k_p e_k + k_d (e_k - e_{k-1}) and only the output is clamped to
   [lambda_min, lambda_max]; clamping the increment's state instead (the literal reading)
   leaves a permanent offset after every saturation.

**Policies** (:mod:`.policies`, ``controller.kind``): the total normal force comes from a
:class:`~astropark.control.policies.ForceLaw`; pieces 1 and 4 below are the default humanoid
law, and the paper's controller, an impedance and a min-force stop are the others.

**Touchdown** (:mod:`.touchdown`): until a hand's contact is detected from its force pad, it
follows the approach servo; the expected model's time starts at the first detected contact, and
each hand joins the parking force when its own contact is detected.

**Compliant palm** (:mod:`.palm`, optional): a landed hand's pad gives by its compression,
which the range sensor reads (the tip sits that far past the wall); the hand hold then acts on
the pad's surface, so it neither pulls a compressed hand off the wall nor brakes the pad.

**Torque limits** (:mod:`.torque_limits`): each arm's J^T F is shared out within its drives'
torque-speed envelope, the normal force first; a tick where any torque was cut is reported.

**Rest** (engineering choice): a parking is over when the robot has stopped after the force
peak (torso speed below v_stop). The controller then
ramps the mapped force down to zero over ``rest_ramp_s`` and holds only a damping force
b max(v_x, 0) that soaks up residual approach speed; it never keeps pushing a body at rest
(which would push it off the wall).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from ..config import ControllerConfig, TouchdownConfig
from ..constants import ARMS, FRICTION_MU_S
from ..expected.model import ExpectedModelParams
from .attitude import AttitudeControl
from .contact_qp import ContactQP, ContactWeights
from .force_map import NormalForceMap
from .hand_hold import HandHold
from .kinematics import ArmKinematics, normal_gap_m
from .palm import Palm
from .pitch_hold import PitchHold
from .policies import ForceLaw, HumanoidLaw, RestRamp, build_force_law
from .protocol import ControllerDeclaration
from .tangential import TangentialControl
from .torque_limits import JointLimits, allocate, scale_within
from .touchdown import TouchdownControl, loop_lag_s
from .velocity_mapping import VelocityMapping

_DEFAULTS = ControllerConfig()

#: The share of a pad's own spring-back speed a padded hand may be drawn back at (engineering
#: choice, on the envelope's 200 draws: without the limit 51 hands lift and 73 % park; at 0.8,
#: 23 lift and 80 % park; at 0.5, 16 lift, but the slower releases add impulse and 2 m/s
#: arrivals end drifting back off the wall at 0.011 m/s).
PAD_RELEASE_SHARE = 0.8
#: The time over which the hand hold's spring brakes a faster release, s (its push is the
#: spring's stiffness times this times the excess speed).
PAD_RELEASE_BRAKE_S = 0.02


@dataclass(frozen=True)
class SensorReadings:
    """What the controller may see at one control tick (SI units).

    Attributes:
        time_s: time since contact, s.
        torso_yaw_rad, torso_omega_rad_s: torso attitude and rate.
        torso_position_m: torso centre (x, y) in the world frame.
        torso_velocity_m_s: torso (v_x, v_y) in the world frame.
        q_rad, qd_rad_s: per arm (shoulder, elbow, wrist) angles and rates, keys "left"/"right".
        hand_force_n: per arm, the normal force its force pad reads, N.
        hand_range_m: per arm, the range sensor's distance to the wall along the hand, m
            (None: nothing in range).
        com_velocity_m_s: the whole robot's centre-of-mass velocity (x, y), world frame, m/s
            (from the robot's model, its encoders and the torso's motion).
        arm_pitch_rad, arm_pitch_rate_rad_s: per arm, its plane's pitch out of the world's x-y
            plane (the torso's pitch plus the shoulder-pitch joint's angle) and its rate (0 on a
            planar robot): a spatial robot's arm turned on the rail reaches less far along x.
        shoulder_pitch_rad, shoulder_pitch_rate_rad_s: per arm, a spatial robot's
            shoulder-pitch joint angle and rate (0 on a planar robot).
        torso_roll_rad, torso_pitch_rad, torso_roll_rate_rad_s, torso_pitch_rate_rad_s: a
            spatial robot's torso attitude out of the plane (z-y-x Euler angles) and its rates
            about world x and y (0 on a planar robot).
        rail_offset_m, rail_offset_rate_m_s: per arm, a spatial robot's sight of the rail: the
            height of the rail's axis above the hand tip (world z), m, and its rate, m/s (None:
            no rail in sight, and on a planar robot).
    """

    time_s: float
    torso_yaw_rad: float
    torso_omega_rad_s: float
    torso_position_m: tuple[float, float]
    torso_velocity_m_s: tuple[float, float]
    q_rad: dict[str, tuple[float, float, float]]
    qd_rad_s: dict[str, tuple[float, float, float]]
    hand_force_n: dict[str, float] = field(default_factory=lambda: {a: 0.0 for a in ARMS})
    com_velocity_m_s: tuple[float, float] | None = None
    hand_range_m: dict[str, float | None] = field(default_factory=lambda: {a: None for a in ARMS})
    arm_pitch_rad: dict[str, float] = field(default_factory=lambda: {a: 0.0 for a in ARMS})
    arm_pitch_rate_rad_s: dict[str, float] = field(default_factory=lambda: {a: 0.0 for a in ARMS})
    shoulder_pitch_rad: dict[str, float] = field(default_factory=lambda: {a: 0.0 for a in ARMS})
    shoulder_pitch_rate_rad_s: dict[str, float] = field(default_factory=lambda: {a: 0.0 for a in ARMS})
    torso_roll_rad: float = 0.0
    torso_pitch_rad: float = 0.0
    torso_roll_rate_rad_s: float = 0.0
    torso_pitch_rate_rad_s: float = 0.0
    rail_offset_m: dict[str, float] | None = None
    rail_offset_rate_m_s: dict[str, float] | None = None


@dataclass(frozen=True)
class ControlOutput:
    """Joint torques (shoulder, elbow per arm, N m) and the controller's internals, as logged.

    Attributes:
        torque_n_m: per arm (shoulder, elbow) torque, N m.
        expected_force_n: the force mapping's desired total normal force, N.
        expected_velocity_m_s: the expected model's torso velocity, m/s.
        lam: the velocity mapping's compensation factor lambda.
        limited: some torque was cut to the drives' limits this tick.
        contact: per arm, whether the controller has detected its contact.
        attitude_limited: the yaw moment the attitude control asked for was out of the hands'
            reach this tick (``qp`` allocation only).
        pitch_torque_n_m: per arm, a spatial robot's shoulder-pitch torque, N m (None: a planar
            robot, or no drive on those joints).
    """

    torque_n_m: dict[str, tuple[float, float]]
    expected_force_n: float
    expected_velocity_m_s: float
    lam: float
    limited: bool = False
    contact: dict[str, bool] = field(default_factory=lambda: {a: True for a in ARMS})
    attitude_limited: bool = False
    pitch_torque_n_m: dict[str, float] | None = None


#: The least closing speed the rail aim's time to go is taken at, m/s (a hand nearly at rest
#: toward the wall would otherwise aim at where the drift takes the rail seconds ahead).
AIM_MIN_CLOSING_M_S = 0.05


@dataclass
class ParkingController:
    """The parking controller: the touchdown, then a policy's total normal force (``law``; by
    default the humanoid force mapping + velocity mapping + rest) shared out by the tangential
    and attitude control, held by the hand hold and mapped to torques within the limits."""

    expected: NormalForceMap
    kinematics: ArmKinematics
    tangential: TangentialControl = field(default_factory=TangentialControl)
    attitude: AttitudeControl = field(default_factory=AttitudeControl)
    velocity: VelocityMapping = field(default_factory=VelocityMapping)
    hold: HandHold = field(default_factory=HandHold)
    touchdown: TouchdownControl | None = None
    limits: dict[str, JointLimits] | None = None
    com_velocity: bool = False
    v_stop_m_s: float = _DEFAULTS.v_stop_m_s
    rest_ramp_s: float = _DEFAULTS.rest_ramp_s
    rest_damping_n_s_per_m: float = _DEFAULTS.rest_damping_n_s_per_m
    mapping_from_peak: bool = _DEFAULTS.mapping_from_peak
    yaw_budget: float = _DEFAULTS.yaw_budget
    #: the policy that sets the total normal force (default: the humanoid law built from
    #: ``expected``, ``velocity`` and the rest settings above)
    law: ForceLaw | None = None
    #: where the hand hold's normal spring is anchored: ``pad`` (at the tip's sensed position
    #: while its force pad reads it pressed, so it acts only on a hand that lifts) or
    #: ``first-contact`` (at the point of first contact for the whole run)
    hold_anchor: str = _DEFAULTS.hold_anchor
    #: the hands' compliant palms as the controller knows them: a landed hand's tip is held at
    #: its anchor plus the pad's compression its range sensor reads (rigid: no offset)
    palm: Palm = field(default_factory=Palm)
    #: how the wall forces are chosen: ``heuristic`` or ``qp`` (:mod:`.contact_qp`)
    allocation: str = _DEFAULTS.allocation
    #: the hand-wall static friction coefficient the ``qp`` allocation's cone uses
    mu_s: float = FRICTION_MU_S
    #: the ``qp`` allocation's weights and margins
    contact_weights: ContactWeights = field(default_factory=ContactWeights)
    #: the share of the total normal force each landed hand keeps under the ``qp`` allocation
    qp_min_share: float = _DEFAULTS.qp_min_share
    #: the joint brake once at rest, N m s/rad (:class:`~astropark.config.ControllerConfig`)
    rest_joint_damping_n_m_s_per_rad: float = _DEFAULTS.rest_joint_damping_n_m_s_per_rad
    #: the share of a landed open hand's hold along the wall kept at rest, in [0, 1] (the rest
    #: of it gives way to the joint brake, as the push along the wall does)
    rest_hold_share: float = 1.0
    #: the squeeze each hand closes on a rail with once landed, N (0: open hands), reached
    #: ``grip_close_s`` after its contact: the ``qp`` allocation's grasp constraints
    grip_n: float = 0.0
    grip_close_s: float = _DEFAULTS.grip_close_s
    #: with closed hands, the damping on the body's drift along the rail, N s/m, added to the
    #: tangential push in proportion to the squeeze reached
    grip_lateral_damping_n_s_per_m: float = 0.0
    #: a spatial robot's shoulder-pitch drives (:mod:`.pitch_hold`; None: a planar robot): each
    #: arm held in the torso's plane, and once its hand has closed on the rail, the torso level
    pitch_hold: PitchHold | None = None
    #: servo each hand not yet landed to meet the rail it sees (:meth:`_pitch_torques`)
    aim_at_rail: bool = False
    _anchors: dict[str, tuple[float, float]] = field(default_factory=dict, init=False)
    #: per landed open hand, its tip's position along the wall when the rest began, m
    _rest_anchors: dict[str, float] = field(default_factory=dict, init=False)
    #: per arm, the shoulder pitch its drive holds until its hand closes on the rail: the
    #: pitch read at the run's first tick (the reach-out pose's, aimed at the rail), rad
    _pitch_ref: dict[str, float] = field(default_factory=dict, init=False)
    _palm_est: dict[str, tuple[float, float]] = field(default_factory=dict, init=False)
    #: per landed padded hand this tick: its pad's compression (m) and its rate (m/s)
    _palm_now: dict[str, tuple[float, float]] = field(default_factory=dict, init=False)
    _pressed_n: float = field(default=0.0, init=False)
    _pressed_gap_m: float = field(default=0.0, init=False)
    _travel: tuple[float, float, float] | None = field(default=None, init=False)
    _qp: ContactQP = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._qp = ContactQP(self.contact_weights)
        td = self.touchdown if self.touchdown is not None else TouchdownConfig()
        self._pressed_n, self._pressed_gap_m = td.contact_force_n, td.contact_gap_m
        if self.law is None:
            rest = RestRamp(self.v_stop_m_s, self.rest_ramp_s, self.rest_damping_n_s_per_m)
            self.law = HumanoidLaw(self.expected, self.velocity, rest, mapping_from_peak=self.mapping_from_peak)

    @property
    def declaration(self) -> ControllerDeclaration:
        """What this controller declares to the simulator (:class:`.protocol.Controller`)."""
        return ControllerDeclaration(
            kinematics=self.kinematics,
            contact_force_n=self._pressed_n,
            contact_gap_m=self._pressed_gap_m,
            v_stop_m_s=self.v_stop_m_s,
            latency_s=self.touchdown.latency_s if self.touchdown is not None else 0.0,
        )

    def reset(self, *, in_contact: bool = True) -> None:
        """Forget the run; ``in_contact``: the run starts with both hands on the wall (catch)."""
        if self.touchdown is not None:
            self.touchdown.reset(in_contact=in_contact)
        self.law.reset()  # type: ignore[union-attr]
        self._anchors = {}
        self._rest_anchors = {}
        self._pitch_ref = {}
        self._palm_est = {}
        self._palm_now = {}
        self._travel = None

    def compute(self, s: SensorReadings) -> ControlOutput:
        """One control tick, phase by phase: the velocity the policy follows, contact detection
        (free flight ends here with the approach servo), the policy's total normal force, the
        landed hands' holds, their wall forces (the split or the QP), and tau = J^T F within
        the drives' limits."""
        v_x, v_y = self._followed_velocity(s)
        kin = self.kinematics
        xy, vxy, yaw, omega = s.torso_position_m, s.torso_velocity_m_s, s.torso_yaw_rad, s.torso_omega_rad_s
        pitch, pitch_rate = s.arm_pitch_rad, s.arm_pitch_rate_rad_s
        states = {
            a: kin.arm_state(a, xy, vxy, yaw, omega, s.q_rad[a], s.qd_rad_s[a], pitch[a], pitch_rate[a]) for a in ARMS
        }
        t_contact = self._detect_contact(s)
        if t_contact is None:
            return replace(self._free_flight(s, states, v_x), pitch_torque_n_m=self._pitch_torques(s, None, states))
        time_s = s.time_s - t_contact  # the expected model's time, from the first contact
        total, f_x, v_d, lam = self._parking_force(s, time_s, v_x)
        rest = getattr(self.law, "rest", None)
        resting = rest.share(time_s) if isinstance(rest, RestRamp) else 0.0  # how far the rest has gone
        td = self.touchdown
        contact = {a: td is None or a in td.contact_time_s for a in ARMS}
        # each landed hand's extra push at its tip besides its share of the wall force: the
        # touchdown's handover and the hand hold (world x, y), N
        extra = {a: self._hand_hold_n(a, states[a], s, td, resting) for a in ARMS if contact[a]}
        pitch_drives = self._pitch_torques(s, contact, states)
        vertical = self._vertical_force_n(pitch_drives, states, xy, yaw)
        wall, attitude_limited = self._wall_forces(s, states, contact, extra, total, v_x, v_y, time_s, vertical)
        torques, limited = self._joint_torques(s, states, contact, wall, extra, resting)
        return ControlOutput(torques, f_x, v_d, lam, limited, contact, attitude_limited, pitch_drives)

    def _pitch_torques(
        self,
        s: SensorReadings,
        contact: Mapping[str, bool] | None = None,
        states: Mapping[str, tuple[float, ...]] | None = None,
    ) -> dict[str, float] | None:
        """A spatial robot's shoulder-pitch torques, N m. A hand not yet landed that sees the
        rail (``aim_at_rail``) is servoed to meet it: the joint PD acts on the angle that would
        close the rail's height above its tip as predicted at touchdown (the offset plus its
        rate times the time to go, the range over the closing speed), over the tip's reach
        ahead of the torso. Otherwise each arm holds its pitch: the pitch of its pose at the run's
        first tick, or, once its hand has landed, the pitch it landed at. An arm whose hand has
        closed on the rail (landed, with a grip) holds the torso level instead, both arms
        together in pitch and against each other in roll."""
        hold = self.pitch_hold
        if hold is None:
            return None
        if not self._pitch_ref:
            self._pitch_ref = dict(s.shoulder_pitch_rad)
        out = {}
        for side, arm in zip((-1.0, 1.0), ARMS, strict=True):
            landed = contact is not None and contact[arm]
            if self.grip_n > 0.0 and hold.holds_torso and landed:
                out[arm] = hold.torso_torque_n_m(
                    side, s.torso_roll_rad, s.torso_pitch_rad, s.torso_roll_rate_rad_s, s.torso_pitch_rate_rad_s
                )
                continue
            offsets, rates, range_m = s.rail_offset_m, s.rail_offset_rate_m_s, s.hand_range_m[arm]
            # the aim servo takes over once the other hand has landed: before that the flight is
            # the arrival's, for which the reach-out pose is aimed
            other_landed = contact is not None and any(contact.values())
            aiming = not landed and other_landed and self.aim_at_rail
            if aiming and states is not None and offsets is not None and rates is not None and range_m is not None:
                offset, rate = offsets[arm], rates[arm]
                v = s.com_velocity_m_s[0] if s.com_velocity_m_s is not None else s.torso_velocity_m_s[0]
                t_go = max(range_m, 0.0) / max(v, AIM_MIN_CLOSING_M_S)
                reach = max(states[arm][0] - s.torso_position_m[0], 0.1)
                out[arm] = hold.torque_n_m((offset + rate * t_go) / reach, s.shoulder_pitch_rate_rad_s[arm])
                self._pitch_ref[arm] = s.shoulder_pitch_rad[arm]  # held from here once it lands
                continue
            out[arm] = hold.torque_n_m(
                s.shoulder_pitch_rad[arm] - self._pitch_ref[arm], s.shoulder_pitch_rate_rad_s[arm]
            )
        return out

    def _vertical_force_n(
        self,
        pitch_n_m: Mapping[str, float] | None,
        states: Mapping[str, tuple[float, ...]],
        xy: tuple[float, float],
        yaw: float,
    ) -> dict[str, float]:
        """Per arm, the vertical force its shoulder-pitch torque asks of an open hand on the
        wall, N: the torque over the hand's reach along x from the shoulder (an open hand
        carries no torsion, so all of it is wall force). The QP's friction pyramid spends that
        much of the hand's friction first. None for a closed hand, whose grip's torsion takes an
        unknown part of it (counting all of it as force made the QP push harder for friction,
        and turned arrivals touched down at up to 5.5 times the expected peak), and none in the
        plane."""
        if pitch_n_m is None or self.grip_n > 0.0:
            return {}
        out = {}
        for arm in ARMS:
            reach = states[arm][0] - (xy[0] + self.kinematics.shoulder_x_m(arm, yaw))
            out[arm] = pitch_n_m[arm] / max(reach, 0.1)
        return out

    def _followed_velocity(self, s: SensorReadings) -> tuple[float, float]:
        """The velocity the policy follows, m/s: the torso's, or along the wall normal the
        centre of mass's (``com_velocity``: the expected model is a point mass)."""
        v_x, v_y = s.torso_velocity_m_s
        if self.com_velocity and s.com_velocity_m_s is not None:
            v_x = s.com_velocity_m_s[0]
        return v_x, v_y

    def _detect_contact(self, s: SensorReadings) -> float | None:
        """The first contact's time, s (0 without a touchdown: the run starts in contact; None:
        still in free flight)."""
        td = self.touchdown
        if td is None:
            return 0.0
        td.detect(s.time_s, s.hand_force_n, s.hand_range_m)
        return td.first_contact_s

    def _free_flight(self, s: SensorReadings, states: Mapping[str, tuple[float, ...]], v_x: float) -> ControlOutput:
        """Both hands on the approach servo."""
        approach: dict[str, tuple[float, float]] = {}
        limited = False
        for arm in ARMS:
            approach[arm], cut = self._approach_torque(arm, states[arm], s)
            limited = limited or cut
        return ControlOutput(approach, 0.0, v_x, 1.0, limited, {a: False for a in ARMS})

    def _parking_force(self, s: SensorReadings, time_s: float, v_x: float) -> tuple[float, float, float, float]:
        """The policy's (total normal force, the model's force, its velocity, lambda) at
        ``time_s`` from contact, for the followed velocity ``v_x``."""
        # the travel since contact of the body the policy follows: its velocity integrated
        if self._travel is None:
            self._travel = (time_s, v_x, 0.0)
        else:
            t_prev, v_prev, x_prev = self._travel
            self._travel = (time_s, v_x, x_prev + 0.5 * (v_prev + v_x) * (time_s - t_prev))
        # the parking is over when the body and the torso have both stopped: following the
        # centre of mass alone, the rest would start while the torso still closes on the wall
        # and the arms still fold, and the hands, unloaded, would lift off the wall
        v_torso = s.torso_velocity_m_s[0]
        rest_v = v_x if abs(v_x) >= abs(v_torso) else v_torso
        return self.law.total_force(time_s, v_x, self._travel[2], rest_v_m_s=rest_v)  # type: ignore[union-attr]

    def _wall_forces(
        self,
        s: SensorReadings,
        states: Mapping[str, tuple[float, ...]],
        contact: dict[str, bool],
        extra: dict[str, tuple[float, float, float]],
        total: float,
        v_x: float,
        v_y: float,
        time_s: float,
        vertical: Mapping[str, float],
    ) -> tuple[dict[str, tuple[float, float]], bool]:
        """Each hand's wall force (normal, tangential), N, and whether the attitude's moment was
        out of reach: the QP once both hands have landed and the handover is over, else the
        heuristic split (during the touchdown the arms' momentum, not the allocation, sets the
        contact forces); ``vertical``: an open spatial hand's vertical force, N, by arm."""
        td = self.touchdown
        xy, yaw, omega = s.torso_position_m, s.torso_yaw_rad, s.torso_omega_rad_s
        left, right = states["left"], states["right"]
        # hands' lever arms about the torso centre: ahead (d_x) and half their spacing (d_y)
        d_x = max(0.5 * (left[0] + right[0]) - xy[0], 1e-3)
        d_y = max(0.5 * (left[1] - right[1]), 1e-3)
        # the press: until the model's force peak, every landed hand pushes at least
        # press_force_n (keeps a hand on the wall while the model's force is still rising)
        pressing = td is not None and td.press_force_n > 0.0 and time_s < self.law.press_until_s  # type: ignore[union-attr]
        press_n = td.press_force_n if pressing and td is not None else 0.0
        settled = td is None or all(
            a in td.contact_time_s and s.time_s - td.contact_time_s[a] >= td.handover_s for a in ARMS
        )
        if self.allocation == "qp" and extra and settled:
            grip = self._grip_n(s.time_s)
            return self._qp_wall_forces(
                states, extra, total, v_x, v_y, yaw, omega, d_y, press_n, xy, s.qd_rad_s, grip, vertical
            )
        ys = {a: states[a][1] - xy[1] for a in ARMS}  # the hands along the wall, from the torso
        return self._heuristic_wall_forces(contact, total, v_x, v_y, yaw, omega, d_x, ys, press_n)

    def _joint_torques(
        self,
        s: SensorReadings,
        states: Mapping[str, tuple[float, ...]],
        contact: dict[str, bool],
        wall: dict[str, tuple[float, float]],
        extra: dict[str, tuple[float, float, float]],
        resting: float,
    ) -> tuple[dict[str, tuple[float, float]], bool]:
        """tau = J^T F per arm within the drives' limits (a hand not yet landed stays on the
        approach servo), with each pad's hold and, at rest (``resting``: the rest's share),
        the joint brake; and whether any was cut."""
        brake = self.rest_joint_damping_n_m_s_per_rad * resting
        torques: dict[str, tuple[float, float]] = {}
        limited = False
        for arm in ARMS:
            if not contact[arm]:  # this hand has not landed yet
                torques[arm], cut = self._approach_torque(arm, states[arm], s)
                limited = limited or cut
                continue
            j11, j12, j21, j22 = states[arm][4:]
            (fx, fy), (handover, hx, hy) = wall[arm], extra[arm]
            if arm in self._palm_now:
                fx += self._pad_hold_n(arm, fx, self._since_landing_s(arm, s.time_s))
            fx += handover
            gx, gy = fx + hx, fy + hy
            qd = s.qd_rad_s[arm]
            if brake > 0.0 and self.grip_n <= 0.0:
                # at rest the push along the wall gives way to a brake on the arms' joints: with
                # the push gone, nothing else stops the torso turning one way while the arms
                # swing the other (closed hands keep their push along the rail: their grips'
                # lateral damping). The hand hold stays, as much as the loop's lag allows
                # (rest_hold_share): without it an unloaded hand drifted along the wall as the
                # arms folded (2 m/s drifting at 0.3 m/s: 5.3 mm, 4.3 with)
                gy = (1.0 - resting) * fy + (1.0 - resting * (1.0 - self.rest_hold_share)) * hy
            b1, b2 = self._swing_brake_n_m(arm, brake, s.q_rad[arm], qd) if brake > 0.0 else (0.0, 0.0)
            if self.limits is None:
                torques[arm] = (j11 * gx + j21 * gy + b1, j12 * gx + j22 * gy + b2)  # tau = J^T F
                continue
            torques[arm], cut = allocate(
                (j11 * gx + b1, j12 * gx + b2), (j21 * gy, j22 * gy), self.limits[arm], (qd[0], qd[1])
            )  # tau = J^T F within the limits, the normal force first
            limited = limited or cut
        return torques, limited

    def _swing_brake_n_m(
        self, arm: str, brake: float, q: tuple[float, ...], qd: tuple[float, ...]
    ) -> tuple[float, float]:
        """The rest's joint brake, N m: a damper of ``brake`` N m s/rad on the arm's swing, the
        turn of its shoulder-wrist line relative to the torso, and not on its length. Braking the
        swing stops the torso turning one way while the arms turn the other; leaving the length
        free lets the hand hold keep a hand on the wall (a brake on both joints held the arm's
        length against it, and the pads' spring-back drifted the body off the wall)."""
        l1, l2 = self.kinematics.upper_arm_m, self.kinematics.forearm_m
        c = math.cos(q[1])
        # the line's angle is q1 + atan2(l2 sin q2, l1 + l2 cos q2)
        dphi = (l2 * l2 + l1 * l2 * c) / (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c)
        rate = qd[0] + dphi * qd[1]
        return -brake * rate, -brake * rate * dphi

    @staticmethod
    def _normal_gap_m(arm: str, s: SensorReadings) -> float | None:
        """A landed hand's gap along the wall normal, m (:func:`.kinematics.normal_gap_m`).
        Before landing the hand is within a few degrees of the normal, and the approach servo
        and the contact gate use the distance along the hand."""
        return normal_gap_m(s.hand_range_m[arm], s.torso_yaw_rad, s.q_rad[arm], s.arm_pitch_rad[arm])

    def _hand_hold_n(
        self, arm: str, state: tuple[float, ...], s: SensorReadings, td: TouchdownControl | None, resting: float
    ) -> tuple[float, float, float]:
        """A landed hand's extra push besides its wall force, N: the touchdown's handover along
        the wall normal, and the hand hold at its contact point (x, y), with, for an open hand
        at rest (``resting``: the rest's share), the rest's spring along the wall."""
        tip_x, tip_y, vx, vy = state[:4]
        hand_x = td.handover_force_n(arm, s.time_s, self._wrist_vx(arm, s)) if td is not None else 0.0
        # the pad's compression: the tip sits that far past the wall (the range sensor's
        # negative gap) while the pad's surface stays where it touched (rigid hands: 0)
        e, e_rate = 0.0, 0.0
        gap = self._normal_gap_m(arm, s) if self.palm.compliant else None
        if gap is not None:
            e = min(max(-gap, 0.0), self.palm.travel_m)
            t_prev, e_prev = self._palm_est.get(arm, (s.time_s, e))
            e_rate = (e - e_prev) / (s.time_s - t_prev) if s.time_s > t_prev else 0.0
            self._palm_est[arm] = (s.time_s, e)
            self._palm_now[arm] = (e, e_rate)
        else:  # nothing in range (or no pad): no compression to hold this tick
            self._palm_now.pop(arm, None)
        if arm not in self._anchors:
            self._anchors[arm] = (tip_x - e, tip_y)
        elif self.hold_anchor == "pad" and s.hand_force_n[arm] > self._pressed_n:
            # the pad says this hand is on the wall: that is where the wall is, whatever the
            # arm's model says (a wrong link length would drift a fixed anchor by its error
            # times the fold and turn the spring into a steady push or pull)
            self._anchors[arm] = (tip_x - e, self._anchors[arm][1])
        ax, ay = self._anchors[arm]
        # the hold acts on the pad's surface, so it pulls only on a hand that lifts
        ax += e
        # the hand hold: a PD to the contact point, the tangential part a damper (with the
        # landing's extra damper for a hand that landed from free flight)
        hx, hy = self.hold.force_n((tip_x - ax, tip_y - ay), (vx - e_rate, vy), self._since_landing_s(arm, s.time_s))
        if resting > 0.0 and self.grip_n <= 0.0:
            # at rest the unloaded hand is held where the rest found it: as the pads spring back
            # and the arms' fold stops, the torso then turns under the hands rather than
            # carrying them along the wall with it
            hy += self.hold.rest_force_n(resting, tip_y - self._rest_anchors.setdefault(arm, tip_y))
        return hand_x, hx, hy

    def _since_landing_s(self, arm: str, time_s: float) -> float | None:
        """How long ago this hand landed from free flight, s (None: it has not, or the run
        started at contact)."""
        td = self.touchdown
        return time_s - td.contact_time_s[arm] if td is not None and arm in td.contact_time_s else None

    def _pad_hold_n(self, arm: str, force_n: float, since_landing_s: float | None = None) -> float:
        """A padded hand's hold along the normal, N: the hand hold's spring and damper on the
        pad's compression against the compression its share ``force_n`` of the wall force
        asks for. The arm then squeezes the pad to its force rather than letting it spring
        back by itself, and a release slows as it nears zero: the folding arm's momentum
        neither unloads the pad early nor throws the hand off the wall. ``since_landing_s``
        after a landing from free flight the landing's damper on the compression rate adds."""
        e, e_rate = self._palm_now[arm]
        # readings are the loop's latency old: hold the compression the pad has now
        latency = self.touchdown.latency_s if self.touchdown is not None else 0.0
        e = min(max(e + e_rate * latency, 0.0), self.palm.travel_m)
        e_wanted = self.palm.compression_m(max(force_n, 0.0))
        d = self.hold.d_n_s_per_m + self.hold.d_normal_landing_at(since_landing_s)
        f = -self.hold.k_n_per_m * (e - e_wanted) - d * e_rate
        lam_e = self.palm.damping_n_s_per_m2 * e
        if lam_e > 0.0:
            # a pad springs back at most as fast as its spring beats its damper (P >= 0 needs
            # e' >= -P_el(e) / (lam e)); a hand drawn back faster leaves the pad's surface
            # behind, off the wall: a release faster than PAD_RELEASE_SHARE of that is braked
            floor = -PAD_RELEASE_SHARE * self.palm.elastic_force_n(e) / lam_e
            if e_rate < floor:
                f = max(f, self.hold.k_n_per_m * PAD_RELEASE_BRAKE_S * (floor - e_rate))
        return f

    def _heuristic_wall_forces(
        self,
        contact: dict[str, bool],
        total: float,
        v_x: float,
        v_y: float,
        yaw: float,
        omega: float,
        d_x: float,
        ys: dict[str, float],
        press_n: float,
    ) -> tuple[dict[str, tuple[float, float]], bool]:
        """The heuristic split: the attitude control's normal-force difference (cancelling the
        tangential force's moment within the yaw budget), each hand's tangential push in
        proportion to its own load, and the press on every landed hand."""
        levers = (ys["left"], ys["right"])
        bounds = self.attitude.tangential_bounds(levers, d_x, self.yaw_budget, total)
        f_y_total = self.tangential.force_y(total, v_x, v_y, budget=bounds)
        # the reaction -f_y at d_x ahead turns the torso by -d_x f_y; cancel it with the split
        per_arm = self.attitude.split(total, yaw, omega, -d_x * f_y_total, levers)
        # both raised alike so that the attitude control's difference is kept
        landed = [per_arm[a] for a in ARMS if contact[a]]
        press = max(0.0, press_n - min(landed)) if press_n > 0.0 and landed else 0.0
        out = {}
        for arm in ARMS:
            share = per_arm[arm]
            # each hand pushes along the wall in proportion to its own normal force (eq. 16 per
            # arm), so neither exceeds k_f < mu of its own load; the total and its moment about
            # the torso (both hands d_x ahead) are the same as for an even split
            out[arm] = (share + press, f_y_total * (share / total) if total > 0 else 0.0)
        return out, False

    def _qp_wall_forces(
        self,
        states: Mapping[str, tuple[float, ...]],
        extra: dict[str, tuple[float, float, float]],
        total: float,
        v_x: float,
        v_y: float,
        yaw: float,
        omega: float,
        d_y: float,
        press_n: float,
        xy: tuple[float, float],
        qd: Mapping[str, tuple[float, ...]],
        grip_n: float = 0.0,
        vertical: Mapping[str, float] | None = None,
    ) -> tuple[dict[str, tuple[float, float]], bool]:
        """The landed hands' wall forces from one QP (:mod:`.contact_qp`); ``grip_n``: the
        hands' squeeze on a rail, N (a pull asked for, total < 0, is shared within it);
        ``vertical``: an open spatial hand's vertical force, N (:meth:`_vertical_force_n`)."""
        arms = [a for a in ARMS if a in extra]
        rows = self._qp.hand_rows(len(arms))
        limits = self.limits
        for i, arm in enumerate(arms):
            tip_x, tip_y, _, _, j11, j12, j21, j22 = states[arm]
            (lo1, hi1), (lo2, hi2) = (-math.inf, math.inf), (-math.inf, math.inf)
            if limits is not None:
                lim, (qd1, qd2) = limits[arm], qd[arm][:2]
                (lo1, hi1), (lo2, hi2) = lim.bounds(0, qd1), lim.bounds(1, qd2)
            handover, hx, hy = extra[arm]
            f_z = vertical.get(arm, 0.0) if vertical else 0.0
            rows[i] = (tip_x - xy[0], tip_y - xy[1], j11, j12, j21, j22, handover + hx, hy, lo1, hi1, lo2, hi2, f_z)
        # the attitude task as a yaw moment on the torso (the split's difference across 2 d_y)
        moment = -2.0 * d_y * (self.attitude.k_n_n_per_rad * yaw + self.attitude.k_d_n_s_per_rad * omega)
        # no open hand is unloaded for the attitude: each keeps a share of the load (and the
        # press). A closed hand may pull, within its grip, once the press is over: at rest, with
        # a small total either way, the push-pull pair across the hands is the attitude's lever.
        # (Held to a share of a small push, the QP turned to the hands' squeeze along the rail,
        # whose lever is the few millimetres between their reaches: a gripped turned arrival
        # wound it up to +-224 N, the drives to their 120 N m, and slid along the rail.)
        pull = grip_n > 0.0 and press_n <= 0.0
        floor = -grip_n if pull else max(press_n, self.qp_min_share * total)  # the QP holds it >= -grip_n
        tangential = self.tangential.force_y(total, v_x, v_y)
        if grip_n > 0.0:
            tangential += self._grip_lateral_n(grip_n, v_y)
        xs, given, _ = self._qp.forces(rows, total, tangential, moment, self.mu_s, floor, grip_n)
        out = {a: (0.0, 0.0) for a in ARMS}
        for i, arm in enumerate(arms):
            out[arm] = (xs[2 * i], xs[2 * i + 1])
        return out, self._qp.moment_limited(given, moment)

    def _grip_lateral_n(self, grip_n: float, v_y: float) -> float:
        """The closed hands' push along the wall against the drift ``v_y``, N: the grip's
        lateral damping, in proportion to the squeeze ``grip_n`` reached (0 for open hands)."""
        if self.grip_n <= 0.0:
            return 0.0
        return self.grip_lateral_damping_n_s_per_m * (grip_n / self.grip_n) * v_y

    def _grip_n(self, time_s: float) -> float:
        """The squeeze every landed hand has reached at ``time_s``, N: each closes linearly
        over ``grip_close_s`` from its detected contact (0 for open hands)."""
        td = self.touchdown
        if self.grip_n <= 0.0 or td is None or not td.contact_time_s:
            return self.grip_n if td is None else 0.0
        t0 = max(td.contact_time_s.values())
        return self.grip_n * min(1.0, max(0.0, (time_s - t0) / self.grip_close_s))

    def _wrist_vx(self, arm: str, s: SensorReadings) -> float:
        return self.kinematics.wrist_state(
            arm, s.torso_velocity_m_s, s.torso_yaw_rad, s.torso_omega_rad_s, s.q_rad[arm], s.qd_rad_s[arm]
        )[0]

    def _approach_torque(
        self, arm: str, state: tuple[float, ...], s: SensorReadings
    ) -> tuple[tuple[float, float], bool]:
        """The approach servo's tau = J^T F for a hand not yet on the wall, within the limits."""
        # the servo drives the wrist point (the end of the actuated chain); along the wall
        # normal the tip moves with it, the hand on its passive wrist
        kin, v, yaw, omega, q = (
            self.kinematics,
            s.torso_velocity_m_s,
            s.torso_yaw_rad,
            s.torso_omega_rad_s,
            s.q_rad[arm],
        )
        vx, vy, j11, j12, j21, j22 = kin.wrist_state(arm, v, yaw, omega, q, s.qd_rad_s[arm])
        # the body's velocity at this wrist point, the arm locked (v + omega x r): a turning
        # torso carries its arms round with it, as a human's does; servoing the hands to the
        # torso's translation alone would hold them still against the turn, and the torso
        # would spin up to keep the angular momentum (0.2 -> 0.66 rad/s on the built-in robot)
        body = kin.wrist_state(arm, v, yaw, omega, q, (0.0, 0.0, 0.0))[:2]
        fx, fy = self.touchdown.force(arm, s.hand_range_m[arm], body, (vx, vy))  # type: ignore[union-attr]
        wish = (j11 * fx + j21 * fy, j12 * fx + j22 * fy)
        if self.limits is None:
            return wish, False
        qd = s.qd_rad_s[arm]
        return scale_within(wish, self.limits[arm], (qd[0], qd[1]))


def build_controller(
    settings: ControllerConfig,
    expected: ExpectedModelParams,
    kinematics: ArmKinematics,
    *,
    touchdown: TouchdownControl | None = None,
    limits: dict[str, JointLimits] | None = None,
    com_velocity: bool = False,
    palm: Palm | None = None,
    mu_s: float = FRICTION_MU_S,
    latency_s: float = 0.0,
    spatial: bool = False,
    aim_at_rail: bool = False,
) -> ParkingController:
    """The parking controller for ``settings``, following ``expected`` on arms of ``kinematics``;
    ``touchdown`` brings the hands to the wall from free flight, ``limits`` are the drives';
    ``com_velocity``: follow the model with the centre-of-mass velocity (else the torso's);
    ``latency_s``: the loop's delays it is designed for, s (the attitude's damping is scaled
    down beyond ``settings.attitude_latency_s`` of latency, half the control period included, and
    so is the joint brake at rest); ``spatial``: the robot has shoulder-pitch drives;
    ``aim_at_rail``: they servo each hand not yet landed to meet the rail it sees."""
    s = settings
    lag = loop_lag_s(latency_s, s.control_period_s)
    # damping gains act on rates the loop's lag has aged: beyond attitude_latency_s they scale down
    slow = min(1.0, s.attitude_latency_s / lag)
    # with closed hands the yaw damping scales down from a shorter lag (their pulls widen the
    # normal-force difference's reach, and the delayed damping rang)
    gripped = s.grasp == "grip"
    k_d = s.attitude_kd_n_s_per_rad * (min(1.0, s.grip_attitude_latency_s / lag) if gripped else slow)
    # the hand hold's landing dampers (along the wall and on the pad) and its hold at rest act
    # on tip rates the lag has aged: whole up to hold_latency_s, nothing from twice that on,
    # linear in between. (Scaled as hold_latency_s over the lag, squared or not, they left 6 of
    # the fault study's 40 draws unparked at 10 ms of delay and 1 at 5 ms; a 16 N s/m landing
    # damper still bounced two.)
    hold_share = min(1.0, max(0.0, 2.0 - lag / s.hold_latency_s))
    return ParkingController(
        NormalForceMap(expected, damping_law=s.damping_law),
        kinematics,
        tangential=TangentialControl(k_f_max=s.k_f_max, v_min_m_s=s.tangential_v_min_m_s),
        # and the hands' floor grows with the lag squared: a slow loop releases a landed pad late
        # and too far (at 10 ms of delay 5 N left 6 of the fault study's 40 draws bouncing, 20 N
        # none), and keeps more of the push even at the cost of the yaw's range
        attitude=AttitudeControl(
            s.attitude_kn_n_per_rad, k_d, s.attitude_min_share, s.attitude_min_force_n / min(1.0, slow) ** 2
        ),
        velocity=VelocityMapping(
            k_p_s_per_m=s.velocity_kp_s_per_m,
            k_d_s_per_m=s.velocity_kd_s_per_m,
            lambda_min=s.lambda_min,
            lambda_max=s.lambda_max,
        ),
        hold=HandHold(
            s.hold_k_n_per_m,
            s.hold_d_n_s_per_m,
            s.hold_k_tangential_n_per_m,
            s.hold_d_tangential_n_s_per_m,
            s.hold_d_tangential_landing_n_s_per_m * hold_share,
            s.hold_landing_fade_s,
            s.hold_d_normal_landing_n_s_per_m * hold_share,
            s.hold_normal_landing_fade_s,
            s.hold_k_tangential_rest_n_per_m,
        ),
        v_stop_m_s=s.v_stop_m_s,
        rest_ramp_s=s.rest_ramp_s,
        rest_damping_n_s_per_m=s.rest_damping_n_s_per_m,
        mapping_from_peak=s.mapping_from_peak,
        yaw_budget=s.yaw_budget,
        touchdown=touchdown,
        limits=limits,
        com_velocity=com_velocity,
        # the grip's two-way rest damping scales down with the lag as the yaw damping does (at
        # 10 ms of delay the full 3000 N s/m left 10 of 40 spatial draws ringing at 0.013-0.027
        # m/s, scaled 2 of 40)
        law=build_force_law(s, expected, grip_damping_scale=slow),
        hold_anchor=s.hold_anchor,
        palm=palm or Palm(),
        allocation=s.allocation,
        mu_s=mu_s,
        contact_weights=ContactWeights(friction_margin=s.friction_margin),
        qp_min_share=s.qp_min_share,
        rest_joint_damping_n_m_s_per_rad=s.rest_joint_damping_n_m_s_per_rad * slow,
        rest_hold_share=hold_share,
        grip_n=s.grip_force_n if s.grasp == "grip" else 0.0,
        grip_close_s=s.grip_close_s,
        grip_lateral_damping_n_s_per_m=s.grip_lateral_damping_n_s_per_m * slow,
        pitch_hold=(
            PitchHold(
                s.pitch_hold_kp_n_m_per_rad,
                s.pitch_hold_kd_n_m_s_per_rad,
                s.grip_attitude_kp_n_m_per_rad if s.grasp == "grip" else 0.0,
                s.grip_attitude_kd_n_m_s_per_rad if s.grasp == "grip" else 0.0,
            )
            if spatial
            else None
        ),
        aim_at_rail=aim_at_rail and spatial,
    )
