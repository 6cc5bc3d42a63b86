"""The touchdown: from free flight to both hands on the wall (engineering choice, human-like).

A human reaching for a handrail holds the arms out ahead, and in the last centimetres draws the
hands back against the body's motion so that they meet the rail almost at rest; the arms then
fold under the parking force. A hand that meets a stiff, strongly damped wall at speed u is
stopped within a fraction of a millisecond, with a spike of about its apparent mass times u over
that time (spec section 10), so the speed at touchdown is what decides the spike: about 5 kN per
m/s per hand for the built-in arm, whose apparent mass at the tip is 2.9 kg.

**The plan** (:func:`plan_approach`, made before the run from the approach speed v, which the
robot knows from its free flight): the hand tip slows at a constant rate a from v to the
touchdown speed u over the match distance g = (v^2 - u^2) / (2 a), then coasts at u for T =
``coast_s``. Meanwhile the torso keeps moving at v, so the arm folds by
R = (v - u)^2 / (2 a) + (v - u) T. The robot starts in a reach-out pose R ahead of its contact
pose, so that the hands land in the contact pose. Two limits shape the plan:

- the drives: a is at most ``drive_share`` of what the drives can give at the wrist, where
  their torque-speed envelope leaves them torque at the folding rate of the catch
  (``decel_max_m_s2``, from the robot);
- the reach: R is at most what the arm can reach out (``reach_room_m``); beyond, the touchdown
  speed u is raised until the fold fits. A faster touchdown is a harder one, and the run says so.

**The servo** (:class:`TouchdownControl`, per hand, from the hand's range sensor, the torso's
velocity and the arm's encoders): the desired tip speed toward the wall is v far from the wall,
sqrt(u^2 + 2 a (gap - g_c)) in the match zone and max(u, gap / T) in the last g_c = u T; a
force F = Lambda (a_d + K (v_d - v)) at the wrist point, the end of the actuated chain (Lambda
its apparent mass, the controller's model from the robot: for its motion relative to the torso
while v_d is the body's velocity, for a force at the wrist on the plan's profile; K =
``servo_rate_per_s``), tau = J^T F. Along the wall each hand sheds ``lateral_match_share`` of the body's speed at its
wrist over the same match distance (whatever the draw-back along the normal), so that it lands
at rest along the wall, as a human's hand meets a rail. A hand that lands moving sideways is
stopped by friction in the first milliseconds, with the arm's momentum behind it: arriving at
1.0716 m/s with v_y = 0.3 m/s, the first hand slid at kinetic friction and the other lifted off
(a bounce, 29.6 mm of slip); matched, the same arrival parks with 7.5 mm (the ``qp``
allocation). Slowing the hands before contact turns the torso the other way, as friction would
at contact (the hands' angular momentum about the centre of mass goes to the torso: about 0.5
rad/s before B.4 lands); the attitude control takes it out after contact, with the hands held.
Shedding only the torso's drift, and keeping the turn's part of the body's speed (omega x r),
let the hands follow that turn: 21.6 mm of slip.

**Latency** (engineering choice): a velocity servo of rate K whose readings are tau old (its
delays plus half the control period, the zero-order hold) lags K tau radians at its bandwidth,
so K is capped at ``latency_phase_rad`` / tau, and the gap it acts on is predicted tau ahead
with the hand's (equally old) velocity. With no delay at a 1 ms period nothing changes (the cap
is 1200 1/s); with 2 ms of delay the rate is 240 1/s.

**Contact**: a hand is in contact once its force pad reads more than ``contact_force_n``
while its range sensor puts the tip within ``contact_gap_m`` of the wall (latched): the pad
alone, with 1 N of noise, would detect a contact in free flight. The expected model starts at
the first detected contact. The other hand keeps its own approach, never faster toward the wall
than the body at its wrist: reaching it out on the plan's schedule once the first had landed
(``trailing_reach_out``) drove it at the plan's touchdown speed while the first hand braked the
body, and the arm, extending into the wall, bottomed its pad out and bounced off (an arrival at
1.025 m/s, yawed -0.092 rad and turning at -0.122 rad/s with v_y -0.242 m/s, 80.8 kg: the
trailing hand landed 47 ms after the first at 1.0 m/s, with 264 N against the 35 N asked). A
landed hand's servo fades out over ``handover_s`` (holding the hand at rest on the wall), and
each hand pushes at least ``press_force_n`` until the model's force peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import TouchdownConfig
from ..config.touchdown import RIGID_HAND_SPEED_M_S
from ..constants import ARMS, CONTROL_PERIOD_S
from ..errors import require_positive
from .protocol import is_pressed

_DEFAULTS = TouchdownConfig()


@dataclass(frozen=True)
class ApproachPlan:
    """How the hands are brought to the wall (see the module docstring), SI units.

    Attributes:
        v_x_m_s: the approach speed v.
        hand_speed_m_s: the touchdown speed u.
        decel_m_s2: the hand's deceleration a relative to the wall (0: no draw-back).
        match_distance_m: g, the gap over which the hand slows.
        coast_s: T, the coast at u.
        fold_m: R, how far the arm folds before touchdown.
        limited_by: ``none``, ``drives`` (a was cut to the drives' budget) or ``reach`` (u was
            raised so the fold fits what the arm can reach out).
        pad_landing_speed_m_s: the fastest landing the hands' compliant palms absorb (0: rigid
            hands).
    """

    v_x_m_s: float
    hand_speed_m_s: float
    decel_m_s2: float
    match_distance_m: float
    coast_s: float
    fold_m: float
    limited_by: str = "none"
    pad_landing_speed_m_s: float = 0.0

    def to_json_dict(self) -> dict[str, float | str]:
        return {
            "approach_speed_m_s": self.v_x_m_s,
            "touchdown_speed_m_s": self.hand_speed_m_s,
            "draw_back_decel_m_s2": self.decel_m_s2,
            "match_distance_m": self.match_distance_m,
            "fold_m": self.fold_m,
            "plan_limited_by": self.limited_by,
            "pad_landing_speed_m_s": self.pad_landing_speed_m_s,
        }


def plan_approach(
    v_x_m_s: float,
    settings: TouchdownConfig,
    *,
    decel_max_m_s2: float = math.inf,
    reach_room_m: float = math.inf,
    landing_speed_m_s: float | None = None,
) -> ApproachPlan:
    """The approach plan at speed ``v_x_m_s`` (module docstring); ``landing_speed_m_s``: the
    fastest landing the hands' compliant palms absorb (None: rigid hands), used where
    ``settings.hand_speed_m_s`` is unset."""
    require_positive("v_x_m_s", v_x_m_s)
    v, t = v_x_m_s, settings.coast_s
    wanted = settings.hand_speed_m_s
    if wanted is None:
        wanted = RIGID_HAND_SPEED_M_S if landing_speed_m_s is None else landing_speed_m_s
    u = min(wanted, v)
    pad = 0.0 if landing_speed_m_s is None else landing_speed_m_s
    if u >= v:  # the hands meet the wall with the body: no draw-back
        return ApproachPlan(v, v, 0.0, 0.0, t, 0.0, "none", pad)
    a = (v * v - u * u) / (2.0 * settings.match_distance_m)
    limited = "none"
    if a > decel_max_m_s2:
        a, limited = max(decel_max_m_s2, 0.0), "drives"
    if a <= 0.0:  # the drives cannot draw the hands back at all
        return ApproachPlan(v, v, 0.0, 0.0, t, 0.0, "drives", pad)

    def fold(u_: float) -> float:
        return (v - u_) ** 2 / (2.0 * a) + (v - u_) * t

    if fold(u) > reach_room_m:
        x = a * (-t + math.sqrt(t * t + 2.0 * max(reach_room_m, 0.0) / a))  # v - u at R = room
        u, limited = max(u, v - x), "reach"
    return ApproachPlan(v, u, a, (v * v - u * u) / (2.0 * a), t, fold(u), limited, pad)


@dataclass
class TouchdownControl:
    """Approach servo and contact detection of both hands (see the module docstring).

    Attributes:
        tip_inertia_kg: per arm, the apparent mass matrix at the wrist point over world (x, y),
            ((m_xx, m_xy), (m_yx, m_yy)), kg.
        plan: the approach plan.
        servo_rate_per_s, contact_force_n, press_force_n, handover_s, lateral_match_share: as
            in :class:`~astropark.config.TouchdownConfig` (the rate after the latency cap,
            the match share after its latency scaling).
        latency_s: the loop's delay the servo predicts the gap over, s.
        relative_tip_inertia_kg: per arm, the apparent mass at the wrist point for its motion
            relative to the torso under the arm's joint torques, kg (None: ``tip_inertia_kg``):
            the servo's mass while its target is the body's velocity at the wrist.
    """

    tip_inertia_kg: dict[str, tuple[tuple[float, float], tuple[float, float]]]
    plan: ApproachPlan
    relative_tip_inertia_kg: dict[str, tuple[tuple[float, float], tuple[float, float]]] | None = None
    servo_rate_per_s: float = _DEFAULTS.servo_rate_per_s
    contact_force_n: float = _DEFAULTS.contact_force_n
    contact_gap_m: float = _DEFAULTS.contact_gap_m
    press_force_n: float = _DEFAULTS.press_force_n
    handover_s: float = _DEFAULTS.handover_s
    latency_s: float = 0.0
    lateral_match_share: float = _DEFAULTS.lateral_match_share
    #: the gap over which a hand sheds its speed along the wall, m (the configured match distance)
    lateral_match_m: float = _DEFAULTS.match_distance_m
    #: once a hand has landed, the other follows the plan's speed profile uncapped by the body's
    #: speed at its wrist (``TouchdownConfig.trailing_reach_out``)
    trailing_reach_out: bool = _DEFAULTS.trailing_reach_out
    #: per arm, the time its contact was detected, s (absent: not yet)
    contact_time_s: dict[str, float] = field(default_factory=dict, init=False)

    def reset(self, *, in_contact: bool = False) -> None:
        """Forget the run; ``in_contact``: both hands start on the wall (the catch) at t = 0."""
        self.contact_time_s = {a: 0.0 for a in ARMS} if in_contact else {}

    @property
    def first_contact_s(self) -> float | None:
        """Time of the first detected contact, s (None before)."""
        return min(self.contact_time_s.values()) if self.contact_time_s else None

    def detect(
        self, time_s: float, normal_force_n: dict[str, float], gap_m: dict[str, float | None] | None = None
    ) -> None:
        """Latch each hand whose pad reads more than the threshold while its range sensor
        (``gap_m``, per arm; None: not gated) puts the tip near the wall. A range sensor that
        sees nothing (None) does not veto: the tip may be past the wall's surface."""
        for arm in ARMS:
            gap = gap_m.get(arm) if gap_m is not None else None
            if arm not in self.contact_time_s and is_pressed(
                normal_force_n[arm], gap, self.contact_force_n, self.contact_gap_m
            ):
                self.contact_time_s[arm] = time_s - self.latency_s

    def handover_force_n(self, arm: str, time_s: float, wrist_vx_m_s: float) -> float:
        """The servo's hold of a landed hand, fading over ``handover_s`` after its detection: a
        push that stops the wrist point on the wall (N, along +x), added to the parking force."""
        since = time_s - self.contact_time_s.get(arm, -math.inf)
        if self.handover_s <= 0.0 or since >= self.handover_s:
            return 0.0
        w = 1.0 - since / self.handover_s
        return w * self.tip_inertia_kg[arm][0][0] * self.servo_rate_per_s * (0.0 - wrist_vx_m_s)

    def desired_tip(
        self, gap_m: float | None, body_v: tuple[float, float], tip_v: tuple[float, float]
    ) -> tuple[float, float, float, float]:
        """(v_x, v_y, a_x, a_y) the hand should have, world frame, SI (along the wall: the body's
        at the wrist, less the share it sheds before it lands)."""
        return self._target(gap_m, body_v, tip_v)[:4]

    def _target(
        self, gap_m: float | None, body_v: tuple[float, float], tip_v: tuple[float, float]
    ) -> tuple[float, float, float, float, bool]:
        """:meth:`desired_tip`, and whether it is the body's velocity at the wrist (the hand
        held still relative to the torso) rather than the plan's profile."""
        v, vy = body_v
        p = self.plan
        u, a = p.hand_speed_m_s, p.decel_m_s2
        g_c = u * p.coast_s
        shed = False
        if gap_m is not None and self.lateral_match_share > 0.0:
            # along the wall: from the body's speed at g_c + g to (1 - share) of it at g_c
            ramp = min(max(1.0 - (gap_m - g_c) / self.lateral_match_m, 0.0), 1.0)
            vy *= 1.0 - self.lateral_match_share * ramp
            shed = ramp > 0.0
        # the other hand is on the wall: with ``trailing_reach_out``, reach out, uncapped
        landed = self.trailing_reach_out and bool(self.contact_time_s)
        if gap_m is None or a <= 0.0 or (not landed and (gap_m >= g_c + p.match_distance_m or v <= u)):
            return v, vy, 0.0, 0.0, not shed
        if gap_m <= g_c:
            # coast: at least u, and fast enough to close the gap within T
            return (max(u, gap_m / p.coast_s) if p.coast_s > 0 else u), vy, 0.0, 0.0, False
        vd = math.sqrt(u * u + 2.0 * a * (gap_m - g_c))
        if not landed:
            vd = min(v, vd)
        return vd, vy, -a * max(tip_v[0], 0.0) / vd, 0.0, False

    def force(
        self, arm: str, gap_m: float | None, body_v: tuple[float, float], tip_v: tuple[float, float]
    ) -> tuple[float, float]:
        """The force the arm should apply at its wrist point (world x, y), N: the apparent mass
        times the servo's acceleration. While the hand tracks the body's velocity at its wrist,
        the error is a velocity relative to the torso, which the arm's torques change through
        the relative mass (``relative_tip_inertia_kg``); on the plan's profile, an absolute one."""
        if gap_m is not None and self.latency_s > 0.0:
            gap_m -= tip_v[0] * self.latency_s  # where the hand is now, not where it was read
        vx, vy, ax, ay, tracking_body = self._target(gap_m, body_v, tip_v)
        k = self.servo_rate_per_s
        cx = ax + k * (vx - tip_v[0])
        cy = ay + k * (vy - tip_v[1])
        masses = self.relative_tip_inertia_kg if tracking_body and self.relative_tip_inertia_kg else self.tip_inertia_kg
        (m11, m12), (m21, m22) = masses[arm]
        return m11 * cx + m12 * cy, m21 * cx + m22 * cy


def loop_lag_s(latency_s: float, control_period_s: float) -> float:
    """How old the loop's readings are when its command acts, s: its delays plus half the
    control period (the zero-order hold)."""
    require_positive("control_period_s", control_period_s)
    return latency_s + 0.5 * control_period_s


def servo_rate_per_s(settings: TouchdownConfig, latency_s: float, control_period_s: float) -> float:
    """The approach servo's rate: ``settings.servo_rate_per_s`` within the latency cap
    ``latency_phase_rad`` / (latency + half the control period), 1/s."""
    return min(settings.servo_rate_per_s, settings.latency_phase_rad / loop_lag_s(latency_s, control_period_s))


def build_touchdown(
    settings: TouchdownConfig,
    tip_inertia_kg: dict[str, tuple[tuple[float, float], tuple[float, float]]],
    plan: ApproachPlan,
    *,
    relative_tip_inertia_kg: dict[str, tuple[tuple[float, float], tuple[float, float]]] | None = None,
    latency_s: float = 0.0,
    control_period_s: float = CONTROL_PERIOD_S,
    match_latency_s: float = math.inf,
) -> TouchdownControl:
    """The touchdown control for ``settings`` with the robot's apparent masses and its plan,
    for a loop of ``latency_s`` delay at ``control_period_s``; beyond ``match_latency_s`` of
    loop latency (the delay plus half the period) the share of the sideways speed the hands shed
    is scaled down by it over the latency, as the attitude's damping is (the turn the match
    gives the torso is the attitude's to take out after contact)."""
    s = settings
    match = s.lateral_match_share * min(1.0, match_latency_s / loop_lag_s(latency_s, control_period_s))
    return TouchdownControl(
        tip_inertia_kg,
        plan,
        relative_tip_inertia_kg=relative_tip_inertia_kg,
        servo_rate_per_s=servo_rate_per_s(s, latency_s, control_period_s),
        latency_s=latency_s,
        contact_force_n=s.contact_force_n,
        contact_gap_m=s.contact_gap_m,
        press_force_n=s.press_force_n,
        handover_s=s.handover_s,
        lateral_match_share=match,
        lateral_match_m=s.match_distance_m,
        trailing_reach_out=s.trailing_reach_out,
    )
