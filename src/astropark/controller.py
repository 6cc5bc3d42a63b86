"""The humanoid parking controller (spec section 6, eqs. 12-23), from sensor readings only.

Four separate pieces behind one small interface (:class:`ParkingController`):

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
   or after t_s): up to the peak the force is mapped open loop (lambda = 1). A soft touchdown stops the hands and forearms, so the robot carries
   8 % less momentum than the expected model's 80 kg point mass (73.3 kg x v0); a velocity
   loop running from contact cuts the force by that much to follow the model's velocity, and
   the human-like peak force is lost (B.1: -5 % with the mapping from contact, +0.2 % from the
   peak; B.2 at 2 m/s travel-limited: -10 % from t_s, -0.9 % from the peak). **Wind-up**: the incremental law
   has no integral action, so it is implemented in its exactly equivalent positional form
   lambda_k = 1 + k_p e_k + k_d (e_k - e_{k-1}) and only the output is clamped to
   [lambda_min, lambda_max]; clamping the increment's state instead (the literal reading)
   leaves a permanent offset after every saturation.

**Rest** (engineering choice): a parking is over when the robot has stopped after the force
peak (torso speed below v_stop). The controller then
ramps the mapped force down to zero over ``rest_ramp_s`` and holds only a damping force
b max(v_x, 0) that soaks up residual approach speed; it never keeps pushing a body at rest
(which would push it off the wall).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .constants import ARMS
from .errors import ParameterError, require_non_negative, require_positive
from .expected_model import ExpectedModelParams, model_state, model_state_at



@dataclass(frozen=True)
class SensorReadings:
    """What the controller may see at one control tick (SI units).

    Attributes:
        time_s: time since contact, s.
        torso_yaw_rad, torso_omega_rad_s: torso attitude and rate.
        torso_position_m: torso centre (x, y) in the world frame.
        torso_velocity_m_s: torso (v_x, v_y) in the world frame.
        q_rad, qd_rad_s: per arm (shoulder, elbow, wrist) angles and rates, keys "left"/"right".
        normal_force_n: measured hand normal force per arm.
    """

    time_s: float
    torso_yaw_rad: float
    torso_omega_rad_s: float
    torso_position_m: tuple[float, float]
    torso_velocity_m_s: tuple[float, float]
    q_rad: dict[str, tuple[float, float, float]]
    qd_rad_s: dict[str, tuple[float, float, float]]
    normal_force_n: dict[str, float]


@dataclass(frozen=True)
class ArmKinematics:
    """Planar arm geometry as the controller knows it (link lengths, shoulder offset, m)."""

    upper_arm_m: float
    forearm_m: float
    hand_m: float
    shoulder_y_m: float = 0.2

    def _shoulder(self, arm: str, xy: tuple[float, float], yaw_rad: float) -> tuple[float, float]:
        sy = self.shoulder_y_m if arm == "left" else -self.shoulder_y_m
        return xy[0] - sy * math.sin(yaw_rad), xy[1] + sy * math.cos(yaw_rad)

    def tip_world(self, arm: str, xy: tuple[float, float], yaw_rad: float, q: tuple[float, float, float]) -> np.ndarray:
        """Hand tip position in the world frame, m."""
        sx, sy = self._shoulder(arm, xy, yaw_rad)
        ox, oy = self.tip_offset(yaw_rad, q)
        return np.array([sx + ox, sy + oy])

    def tip_velocity(
        self, arm: str, xy: tuple[float, float], v_xy: tuple[float, float], yaw_rad: float, omega: float,
        q: tuple[float, float, float], qd: tuple[float, float, float],
    ) -> np.ndarray:
        """Hand tip velocity in the world frame, m/s (rigid-body kinematics of the chain)."""
        a1 = yaw_rad + q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        # link vectors, and the absolute rate of each link
        l1x, l1y = self.upper_arm_m * math.cos(a1), self.upper_arm_m * math.sin(a1)
        l2x, l2y = self.forearm_m * math.cos(a2), self.forearm_m * math.sin(a2)
        l3x, l3y = self.hand_m * math.cos(a3), self.hand_m * math.sin(a3)
        sx, sy = self._shoulder(arm, xy, yaw_rad)
        w1 = omega + qd[0]
        w2 = w1 + qd[1]
        w3 = w2 + qd[2]
        rx, ry = sx - xy[0], sy - xy[1]  # shoulder relative to the torso centre
        vx = v_xy[0] - omega * ry - w1 * l1y - w2 * l2y - w3 * l3y
        vy = v_xy[1] + omega * rx + w1 * l1x + w2 * l2x + w3 * l3x
        return np.array([vx, vy])

    def tip_offset(self, yaw_rad: float, q: tuple[float, float, float]) -> tuple[float, float]:
        """Hand tip position relative to the shoulder, world frame, m."""
        a1 = yaw_rad + q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        return (
            self.upper_arm_m * math.cos(a1) + self.forearm_m * math.cos(a2) + self.hand_m * math.cos(a3),
            self.upper_arm_m * math.sin(a1) + self.forearm_m * math.sin(a2) + self.hand_m * math.sin(a3),
        )

    def tip_jacobian(self, yaw_rad: float, q: tuple[float, float, float]) -> np.ndarray:
        """2x2 Jacobian of the hand tip (x, y) over (shoulder, elbow) in the world frame."""
        a1 = yaw_rad + q[0]
        a2 = a1 + q[1]
        a3 = a2 + q[2]
        l1, l2, l3 = self.upper_arm_m, self.forearm_m, self.hand_m
        # d tip / d q2 = rotation of links 2 and 3; d tip / d q1 adds link 1
        j2 = np.array([-l2 * math.sin(a2) - l3 * math.sin(a3), l2 * math.cos(a2) + l3 * math.cos(a3)])
        j1 = j2 + np.array([-l1 * math.sin(a1), l1 * math.cos(a1)])
        return np.column_stack((j1, j2))


@dataclass(frozen=True)
class NormalForceMap:
    """Desired normal force and velocity from the expected model (eqs. 12-13).

    Elastic phase: the model's force trajectory k x_model(t). Damping phase (engineering
    choice, ``damping_law=True``): the model's damping law applied to the measured torso
    velocity, c(t) max(v, 0). It equals the model's force whenever the robot follows the
    model; it keeps braking a robot that lags behind the model after the model's own force has
    faded (where a multiplicative lambda has no authority left); and it vanishes when the
    robot stops, so a stopped robot is never pushed off the wall.
    """

    params: ExpectedModelParams
    damping_law: bool = True

    @property
    def peak_time_s(self) -> float:
        """Time of the model's force peak (at or after t_s), s."""
        t = np.linspace(0.0, max(5.0 * self.params.t_s_s, 1.5), 6001)
        f, _, _, _ = model_state(self.params, t)
        return float(t[int(np.argmax(f))])

    def desired(self, time_s: float, v_m_s: float | None = None) -> tuple[float, float]:
        """(total normal force N, expected torso velocity m/s) at ``time_s`` after contact."""
        force, _, v_d, _ = model_state_at(self.params, time_s)
        p = self.params
        if self.damping_law and v_m_s is not None and time_s >= p.t_s_s:
            force = (p.c_ts_n_s_per_m + p.s_c_n_s_per_m2 * (time_s - p.t_s_s)) * max(v_m_s, 0.0)
        return force, v_d


@dataclass(frozen=True)
class TangentialControl:
    """f_y = k_f f_x, the wall's reaction opposing the torso's tangential velocity (eqs. 14-16).

    k_f (engineering choice) follows eq. 16 read as a feedback law: k_f = v_y / v_x, so that
    the tangential and normal speeds fall in proportion and reach zero together (the paper's
    "v_y = k_f v_x"). It is capped by ``k_f_max`` (< mu_k, so the hands never slide) and by the
    yaw-moment budget the controller passes in: the friction at hands d_x ahead of the torso
    turns it, and the differential normal force over the hands' lateral spacing can cancel at
    most f_y <= f_x d_y / d_x of it. That budget (about 0.27 for this robot's arms) is the
    physical reason for the paper's remark that about 30 % of v_x can be parked.
    """

    k_f_max: float = 0.5
    v_min_m_s: float = 0.05

    def __post_init__(self) -> None:
        require_non_negative("k_f_max", self.k_f_max)
        require_positive("v_min_m_s", self.v_min_m_s)

    def k_f(self, v_x_m_s: float, v_y_m_s: float, budget: float = math.inf) -> float:
        """Signed ratio f_y / f_x (positive pushes the wall along +y)."""
        cap = min(self.k_f_max, budget)
        ratio = v_y_m_s / max(v_x_m_s, self.v_min_m_s)
        return max(-cap, min(cap, ratio))

    def force_y(self, f_x_n: float, v_x_m_s: float, v_y_m_s: float, budget: float = math.inf) -> float:
        """Tangential force the hands exert on the wall, N."""
        return f_x_n * self.k_f(v_x_m_s, v_y_m_s, budget)


@dataclass(frozen=True)
class AttitudeControl:
    """Differential normal force delta_f = k_n theta + k_d omega (eqs. 17-19)."""

    k_n_n_per_rad: float = 2000.0
    k_d_n_s_per_rad: float = 200.0
    min_share: float = 0.02

    def __post_init__(self) -> None:
        require_non_negative("k_n_n_per_rad", self.k_n_n_per_rad)
        require_non_negative("k_d_n_s_per_rad", self.k_d_n_s_per_rad)
        if not 0.0 <= self.min_share < 0.5:
            raise ParameterError(f"min_share must be in [0, 0.5), got {self.min_share!r}")

    def split(
        self, f_x_n: float, yaw_rad: float, omega_rad_s: float, moment_ff_n_m: float = 0.0, half_spacing_m: float = 0.2
    ) -> dict[str, float]:
        """Per-arm normal forces, each >= 0, summing to ``f_x_n`` where possible.

        ``moment_ff_n_m`` is a yaw moment (counter-clockwise positive) the split must cancel,
        e.g. the tangential forces' moment; hands ``half_spacing_m`` either side of the torso.
        """
        # the wall's reaction f at lateral offset +-y turns the torso by +-y f: left CCW
        df = self.k_n_n_per_rad * yaw_rad + self.k_d_n_s_per_rad * omega_rad_s + moment_ff_n_m / (2 * half_spacing_m)
        half = 0.5 * f_x_n
        # each hand keeps at least min_share of the load: an unloaded hand lifts off the wall
        # and its re-touchdown is an impact (B.4: a 21 N spike on top of the peak force)
        lim = half - self.min_share * f_x_n
        df = max(-lim, min(lim, df))
        return {"left": half - df, "right": half + df}


@dataclass(frozen=True)
class HandHold:
    """Task-space impedance that holds each hand tip at its contact point (engineering choice).

    J^T F alone leaves the arm's own closed-chain dynamics uncompensated: while the torso
    advances, the folding arm needs inertial forces, and where the mapped force cannot supply
    them (it starts from zero at contact) the hand is pulled off the wall and chatters. This
    PD on the tip's deviation from the point where it touched the wall (from kinematics and
    sensor readings) supplies them; at the wall it only adds -K times the penetration.
    """

    k_n_per_m: float = 4000.0
    d_n_s_per_m: float = 60.0
    k_tangential_n_per_m: float = 0.0
    d_tangential_n_s_per_m: float = 60.0

    def __post_init__(self) -> None:
        for name in ("k_n_per_m", "d_n_s_per_m", "k_tangential_n_per_m", "d_tangential_n_s_per_m"):
            require_non_negative(name, getattr(self, name))

    def force(self, tip: np.ndarray, tip_velocity: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Hold force on the wall (x normal, y tangential), N.

        Along the wall the hold is a damper by default: a spring to the first contact point
        would, once friction has let the hand creep a few mm, push the wall the wrong way and
        undo the tangential braking (B.4: v_y left at 0.22 m/s with a 4000 N/m spring).
        """
        e = tip - anchor
        return np.array([
            -self.k_n_per_m * e[0] - self.d_n_s_per_m * tip_velocity[0],
            -self.k_tangential_n_per_m * e[1] - self.d_tangential_n_s_per_m * tip_velocity[1],
        ])


#: The paper's velocity-mapping gains (Section V.B.2): k_p = 20.0, k_d = 0.01.
PAPER_VELOCITY_KP_S_PER_M = 20.0
PAPER_VELOCITY_KD_S_PER_M = 0.01


@dataclass
class VelocityMapping:
    """Adaptive compensation factor lambda (eqs. 20-23), positional form, output clamped.

    Defaults are the paper's gains, k_p = 20 s/m and k_d = 0.01 s/m, acting on
    e = v - r_0 v_d: the robot's velocity against the model's velocity profile scaled by the
    ratio r_0 = v / v_d at the moment the mapping starts (:meth:`start`; lambda_0 = 1 there, as
    in eq. 23). The scaled profile keeps the model's deceleration shape and reaches zero with
    the model, so a robot that lags at the end is still braked.
    """

    k_p_s_per_m: float = PAPER_VELOCITY_KP_S_PER_M
    k_d_s_per_m: float = PAPER_VELOCITY_KD_S_PER_M
    lambda_min: float = 0.0
    lambda_max: float = 3.0
    _e_prev: float = field(default=0.0, init=False)
    _r0: float = field(default=1.0, init=False)
    value: float = field(default=1.0, init=False)

    def __post_init__(self) -> None:
        require_non_negative("k_p_s_per_m", self.k_p_s_per_m)
        require_non_negative("k_d_s_per_m", self.k_d_s_per_m)
        require_non_negative("lambda_min", self.lambda_min)
        if not self.lambda_max > max(1.0, self.lambda_min):
            raise ParameterError(f"lambda_max must exceed 1 and lambda_min, got {self.lambda_max!r}")

    def reset(self) -> None:
        self._e_prev = 0.0
        self._r0 = 1.0
        self.value = 1.0

    def start(self, v_m_s: float, v_expected_m_s: float) -> None:
        """(Re)start the mapping here: lambda = 1, reference profile scaled to the current velocity."""
        self.reset()
        if v_expected_m_s > 1e-6:
            self._r0 = v_m_s / v_expected_m_s

    def update(self, v_m_s: float, v_expected_m_s: float) -> float:
        e = v_m_s - self._r0 * v_expected_m_s
        lam = 1.0 + self.k_p_s_per_m * e + self.k_d_s_per_m * (e - self._e_prev)
        self._e_prev = e
        self.value = min(self.lambda_max, max(self.lambda_min, lam))
        return self.value


@dataclass(frozen=True)
class ControlOutput:
    """Joint torques (shoulder, elbow per arm, N m) and the controller's internals."""

    torque_n_m: dict[str, tuple[float, float]]
    force_command_n: dict[str, tuple[float, float]]
    expected_force_n: float
    expected_velocity_m_s: float
    lam: float
    resting: bool


@dataclass
class ParkingController:
    """Normal force mapping + tangential + attitude control + velocity mapping, with rest."""

    expected: NormalForceMap
    kinematics: ArmKinematics
    tangential: TangentialControl = field(default_factory=TangentialControl)
    attitude: AttitudeControl = field(default_factory=AttitudeControl)
    velocity: VelocityMapping = field(default_factory=VelocityMapping)
    hold: HandHold = field(default_factory=HandHold)
    v_stop_m_s: float = 0.01
    rest_ramp_s: float = 0.05
    rest_damping_n_s_per_m: float = 300.0
    mapping_from_peak: bool = True
    yaw_budget: float = 0.9
    _rest_since: float | None = field(default=None, init=False)
    _peak_seen: bool = field(default=False, init=False)
    _anchors: dict[str, np.ndarray] = field(default_factory=dict, init=False)
    _mapping_start_s: float | None = field(default=None, init=False)

    def reset(self) -> None:
        self.velocity.reset()
        self._rest_since = None
        self._peak_seen = False
        self._anchors = {}

    def compute(self, s: SensorReadings) -> ControlOutput:
        v_x, v_y = s.torso_velocity_m_s
        f_x, v_d = self.expected.desired(s.time_s, v_x)
        if s.time_s >= self.expected.params.t_s_s:
            self._peak_seen = True
        if self._rest_since is None and self._peak_seen and abs(v_x) < self.v_stop_m_s:
            self._rest_since = s.time_s
        if self._mapping_start_s is None:
            self._mapping_start_s = max(self.expected.params.t_s_s, self.expected.peak_time_s)
        if self.mapping_from_peak and s.time_s < self._mapping_start_s:
            self.velocity.start(v_x, v_d)  # elastic phase: open-loop force mapping, lambda = 1
            lam = 1.0
        else:
            lam = self.velocity.update(v_x, v_d)
        total = lam * f_x
        resting = self._rest_since is not None
        if resting:
            w = max(0.0, 1.0 - (s.time_s - self._rest_since) / self.rest_ramp_s)
            total = w * total + (1.0 - w) * self.rest_damping_n_s_per_m * max(v_x, 0.0)
        kin = self.kinematics
        tips = {a: kin.tip_world(a, s.torso_position_m, s.torso_yaw_rad, s.q_rad[a]) for a in ARMS}
        # hands' lever arms about the torso centre: ahead (d_x) and half their spacing (d_y)
        d_x = max(0.5 * (tips["left"][0] + tips["right"][0]) - s.torso_position_m[0], 1e-3)
        d_y = max(0.5 * (tips["left"][1] - tips["right"][1]), 1e-3)
        f_y_total = self.tangential.force_y(total, v_x, v_y, budget=self.yaw_budget * (1.0 - 2.0 * self.attitude.min_share) * d_y / d_x)
        # the reaction -f_y at d_x ahead turns the torso by -d_x f_y; cancel it with the split
        per_arm = self.attitude.split(total, s.torso_yaw_rad, s.torso_omega_rad_s, -d_x * f_y_total, d_y)
        torques: dict[str, tuple[float, float]] = {}
        commands: dict[str, tuple[float, float]] = {}
        for arm in ARMS:
            fx = per_arm[arm]
            # each hand pushes along the wall in proportion to its own normal force (eq. 16 per
            # arm), so neither exceeds k_f < mu of its own load; the total and its moment about
            # the torso (both hands d_x ahead) are the same as for an even split
            fy = f_y_total * (fx / total) if total > 0 else 0.0
            tip = tips[arm]
            if arm not in self._anchors:
                self._anchors[arm] = tip
            tip_v = kin.tip_velocity(arm, s.torso_position_m, s.torso_velocity_m_s, s.torso_yaw_rad,
                                     s.torso_omega_rad_s, s.q_rad[arm], s.qd_rad_s[arm])
            f_hold = self.hold.force(tip, tip_v, self._anchors[arm])
            jac = kin.tip_jacobian(s.torso_yaw_rad, s.q_rad[arm])
            tau = jac.T @ (np.array([fx, fy]) + f_hold)
            torques[arm] = (float(tau[0]), float(tau[1]))
            commands[arm] = (fx, fy)
        return ControlOutput(torques, commands, f_x, v_d, lam, resting)
