"""The sections of a run's configuration: one frozen, validated dataclass each, SI units.

Every section validates its own fields in ``__post_init__``; an error names the dotted key
(``scenario.mass_kg``), the rule broken and the value. The defaults are the package's defaults,
written here once: the controller pieces, the robot builder and the expected-model provenance
read them from these classes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..constants import (
    CONTACT_C_N_S_PER_M,
    CONTACT_DEPTH_M,
    CONTACT_EXPONENT,
    CONTACT_K_N_PER_M_E,
    CONTROL_PERIOD_S,
    FRICTION_MU_K,
    FRICTION_MU_S,
    PAPER_HUMAN_MASS_KG,
    PAPER_HUMAN_V0_M_S,
    RK4_REFUSAL,
    V_STOP_M_S,
)
from ..errors import ParameterError, show


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


class _Section:
    """Validation helpers shared by the sections (errors name ``section.field``)."""

    SECTION: ClassVar[str] = ""

    def _key(self, name: str) -> str:
        return f"{self.SECTION}.{name}" if self.SECTION else name

    def _fail(self, name: str, rule: str) -> None:
        raise ParameterError(f"{self._key(name)} must be {rule}, got {show(getattr(self, name))}")

    def _positive(self, *names: str) -> None:
        for n in names:
            v = getattr(self, n)
            if not _number(v) or not math.isfinite(v) or v <= 0:
                self._fail(n, "a finite number > 0")

    def _non_negative(self, *names: str) -> None:
        for n in names:
            v = getattr(self, n)
            if not _number(v) or not math.isfinite(v) or v < 0:
                self._fail(n, "a finite number >= 0")

    def _finite(self, *names: str) -> None:
        for n in names:
            v = getattr(self, n)
            if not _number(v) or not math.isfinite(v):
                self._fail(n, "a finite number")

    def _optional_positive(self, *names: str) -> None:
        for n in names:
            if getattr(self, n) is not None:
                self._positive(n)

    def _flag(self, *names: str) -> None:
        for n in names:
            if not isinstance(getattr(self, n), bool):
                self._fail(n, "true or false")

    def _choice(self, name: str, choices: tuple[str, ...]) -> None:
        if getattr(self, name) not in choices:
            self._fail(name, "one of " + ", ".join(choices))


#: How a run starts: from free flight (``approach``) or at contact (``catch``).
STARTS = ("approach", "catch")


#: The scenario's keys that leave the plane of motion (x, y, yaw): refused by a planar robot
#: unless 0.
OUT_OF_PLANE_KEYS = ("v_z_m_s", "roll_rad", "pitch_rad", "roll_rate_rad_s", "pitch_rate_rad_s")


@dataclass(frozen=True)
class ScenarioConfig(_Section):
    """The parking to simulate.

    Attributes:
        mass_kg: robot total mass, kg (every body of the robot is scaled in proportion).
        v_x_m_s: speed toward the wall before contact, m/s: in free flight (``approach``) the
            whole body's (its centre of mass's, so the momentum is mass times it); at ``catch``
            the torso's.
        v_y_m_s: speed along the wall before contact (the same body as ``v_x_m_s``), m/s.
        yaw_rad: torso yaw at the start, rad (counter-clockwise positive).
        yaw_rate_rad_s: torso yaw rate at the start, rad/s (counter-clockwise positive). In free
            flight the whole robot turns rigidly at this rate about its centre of mass.
        v_z_m_s: speed along the wall's vertical (world z) before contact, m/s.
        roll_rad, pitch_rad: torso roll (about x, the wall normal) and pitch (about y) at the
            start, rad (right-handed), with their rates ``roll_rate_rad_s`` and
            ``pitch_rate_rad_s``, rad/s. These five leave the plane of motion: a run refuses any
            of them that is not 0 (:meth:`require_in_plane`, :data:`OUT_OF_PLANE_KEYS`).
        duration_s: simulated time after the first contact, s. Unset (the default): what the
            expected model needs, its stabilization time t_d with a margin
            (max(1.2, 1.25 t_d + 0.2) s). A duration shorter than t_d + 0.1 s is refused
            before the run: the robot could not be seen to stop.
        start: ``approach`` (default): the robot starts in free flight, its nearest hand tip
            ``approach_gap_m`` from the wall, and the touchdown is simulated; ``catch``: it
            starts at the instant of contact with its hand tips at rest on the wall.
        approach_gap_m: distance of the nearest hand tip from the wall at the start of an
            approach, m.
        rail_diameter_m, rail_length_m, rail_height_m, rail_standoff_m: the spatial robot's
            handrail, a horizontal cylinder along the wall (world y), centred on the robot's
            start: its diameter (0.025 m) and length (1.054 m, 41.5 in), both from NASA's
            Astrobee models of ISS handrails; the height of its axis above the hands' start
            height, m (0: level with them); and the gap between it and the bulkhead behind it,
            m (0.04, an assumption). A hand tip meets the rail's front within the rail's length
            and radius, the bulkhead elsewhere. A planar robot meets a bulkhead only.
    """

    SECTION: ClassVar[str] = "scenario"
    mass_kg: float = PAPER_HUMAN_MASS_KG
    v_x_m_s: float = PAPER_HUMAN_V0_M_S
    v_y_m_s: float = 0.0
    yaw_rad: float = 0.0
    yaw_rate_rad_s: float = 0.0
    v_z_m_s: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    roll_rate_rad_s: float = 0.0
    pitch_rate_rad_s: float = 0.0
    rail_diameter_m: float = 0.025
    rail_length_m: float = 1.054
    rail_height_m: float = 0.0
    rail_standoff_m: float = 0.04
    duration_s: float | None = None
    start: str = "approach"
    approach_gap_m: float = 0.10

    def __post_init__(self) -> None:
        self._positive("mass_kg", "v_x_m_s", "approach_gap_m", "rail_diameter_m", "rail_length_m")
        self._finite("rail_height_m")
        self._non_negative("rail_standoff_m")
        if self.duration_s is not None:
            self._positive("duration_s")
        self._finite("v_y_m_s", "yaw_rad", "yaw_rate_rad_s", *OUT_OF_PLANE_KEYS)
        self._choice("start", STARTS)
        for angle in ("yaw_rad", "roll_rad", "pitch_rad"):
            if abs(getattr(self, angle)) > 0.5:
                self._fail(angle, "within +-0.5 rad for the hands to reach the wall")
        for rate in ("yaw_rate_rad_s", "roll_rate_rad_s", "pitch_rate_rad_s"):
            if abs(getattr(self, rate)) > 2.0:
                self._fail(rate, "within +-2 rad/s (a faster spin is no parking)")

    def require_in_plane(self, robot_model: str = "planar") -> None:
        """Refuse an arrival out of the x-y plane: any of :data:`OUT_OF_PLANE_KEYS` that is not
        0 (:class:`ParameterError` naming the first). A planar robot cannot leave the plane; the
        spatial robot may arrive with any of them from free flight, and is caught level."""
        keys: tuple[str, ...] = OUT_OF_PLANE_KEYS
        why = "0 for a planar robot (it moves in x, y and yaw only)"
        if robot_model == "spatial":  # from free flight it may arrive turned; caught, it is level
            keys = OUT_OF_PLANE_KEYS[1:] if self.start == "catch" else ()
            why = "0 for a catch (the spatial robot is caught level, not turning about x or y)"
        for key in keys:
            if getattr(self, key) != 0.0:
                self._fail(key, why)


#: The built-in robot's asset, as ``robot.mjcf`` names it.
BUILTIN_ROBOT = "builtin"
#: The hands' grasp (``controller.grasp``).
GRASPS = ("none", "grip")
#: The kinds of robot (``robot.model``).
ROBOT_MODELS = ("planar", "spatial")


@dataclass(frozen=True)
class RobotConfig(_Section):
    """The robot: an MJCF file, its contact pose, and optional changes to it.

    Attributes:
        mjcf: ``builtin`` (the package's robot astronaut) or the path of your own MJCF file
            (see the README for the names it must have).
        model: ``planar`` (default: the torso slides and turns in the x-y plane) or ``spatial``
            (a free-floating torso and a second shoulder joint per arm; the built-in one is
            ``assets/spatial_astronaut.xml``). An MJCF file of your own must be of this kind.
        initial_elbow_flexion_rad: elbow bend in the contact pose, rad (0 = straight arm). The
            default gives the built-in robot the paper's s_max = 0.433 m.
        hand_offset_m: how far outside the shoulder line each hand touches the wall, m.
        catch_tangential: the touchdown catch also stops the hands along the wall.
        upper_arm_m, forearm_m, hand_m: link lengths, m; unset (``None``): as in the MJCF. A
            set length rewrites that link as a uniform rod of its mass.
        elbow_limit_rad: elbow flexion limit, rad; unset: the MJCF's joint range.
        wrist_stiffness_n_m_per_rad: passive wrist spring, N m/rad; unset: the MJCF's.
        wrist_damping_n_m_s_per_rad: passive wrist damper, N m s/rad; unset: the MJCF's.
        palm_stiffness_n_per_m, palm_damping_n_s_per_m2, palm_travel_m: the compliant palm on
            each hand tip (:mod:`astropark.control.palm`): its stiffness at first touch, its
            Hunt-Crossley damping and its travel; unset: the MJCF's custom numerics of the same
            names (none: a rigid hand). ``palm_travel_m = 0`` makes the hand rigid.
    """

    SECTION: ClassVar[str] = "robot"
    mjcf: str = BUILTIN_ROBOT
    model: str = "planar"
    initial_elbow_flexion_rad: float = 0.8766502
    hand_offset_m: float = 0.0
    catch_tangential: bool = True
    upper_arm_m: float | None = None
    forearm_m: float | None = None
    hand_m: float | None = None
    elbow_limit_rad: float | None = None
    wrist_stiffness_n_m_per_rad: float | None = None
    wrist_damping_n_m_s_per_rad: float | None = None
    palm_stiffness_n_per_m: float | None = None
    palm_damping_n_s_per_m2: float | None = None
    palm_travel_m: float | None = None

    def __post_init__(self) -> None:
        for name in ("palm_stiffness_n_per_m", "palm_damping_n_s_per_m2", "palm_travel_m"):
            if getattr(self, name) is not None:
                self._non_negative(name)
        if not isinstance(self.mjcf, str) or not self.mjcf:
            self._fail("mjcf", f"'{BUILTIN_ROBOT}' or the path of an MJCF file")
        self._choice("model", ROBOT_MODELS)
        self._optional_positive("upper_arm_m", "forearm_m", "hand_m", "elbow_limit_rad")
        for name in ("wrist_stiffness_n_m_per_rad", "wrist_damping_n_m_s_per_rad"):
            if getattr(self, name) is not None:
                self._non_negative(name)
        self._non_negative("hand_offset_m")
        self._flag("catch_tangential")
        self._finite("initial_elbow_flexion_rad")
        limit = math.pi if self.elbow_limit_rad is None else self.elbow_limit_rad
        if not 0 < self.initial_elbow_flexion_rad < limit:
            self._fail("initial_elbow_flexion_rad", f"in (0, {limit:.4g}) rad (the elbow limit)")
        if self.elbow_limit_rad is not None and self.elbow_limit_rad >= math.pi:
            self._fail("elbow_limit_rad", "below pi rad")


@dataclass(frozen=True)
class ContactParams(_Section):
    """Hand-wall contact: ADAMS IMPACT constants (Table II) and friction (Section V.B.4), SI.

    Attributes:
        k_n_per_m_e: stiffness k_a, N/m^e.
        exponent: e_a.
        c_max_n_s_per_m: maximum damping c_a, N s/m.
        depth_m: penetration d at which the damping is full, m.
        mu_s, mu_k: static and kinetic friction coefficients.
        v_stiction_m_s: stiction transition speed v_s, m/s (3e-3: chosen from the v_s study in the
            README; below it B.4 holds its hands with less creep, and 1e-3 still parks).
        v_friction_m_s: friction transition speed v_d, m/s (the rule v_d = 2.5 v_s).
    """

    SECTION: ClassVar[str] = "contact"
    k_n_per_m_e: float = CONTACT_K_N_PER_M_E
    exponent: float = CONTACT_EXPONENT
    c_max_n_s_per_m: float = CONTACT_C_N_S_PER_M
    depth_m: float = CONTACT_DEPTH_M
    mu_s: float = FRICTION_MU_S
    mu_k: float = FRICTION_MU_K
    v_stiction_m_s: float = 3e-3
    v_friction_m_s: float = 7.5e-3

    def __post_init__(self) -> None:
        self._positive("k_n_per_m_e", "exponent", "depth_m", "v_stiction_m_s", "v_friction_m_s")
        self._non_negative("c_max_n_s_per_m", "mu_s", "mu_k")
        if self.mu_k > self.mu_s:
            self._fail(
                "mu_k",
                f"<= contact.mu_s = {show(self.mu_s)} (kinetic friction cannot exceed static; "
                f"set contact.mu_k too, e.g. --set contact.mu_k={show(0.95 * self.mu_s)})",
            )
        if self.v_friction_m_s <= self.v_stiction_m_s:
            self._fail("v_friction_m_s", f"> contact.v_stiction_m_s = {show(self.v_stiction_m_s)}")


#: The parking policies ``controller.kind`` names (see :mod:`astropark.control.policies`).
CONTROLLER_KINDS = ("humanoid", "paper", "impedance", "min-force", "tau-dot")


@dataclass(frozen=True)
class ControllerConfig(_Section):
    """The humanoid parking controller's settings (defaults: the paper's gains where it gives them).

    Attributes:
        control_period_s: controller period, s (a whole multiple of ``physics.timestep_s``).
        velocity_kp_s_per_m, velocity_kd_s_per_m: velocity-mapping PD gains on the speed error.
        lambda_min, lambda_max: clamp of the compensation factor lambda.
        mapping_from_peak: start velocity mapping at the expected model's force peak (else at
            contact).
        damping_law: in the damping phase, apply the model's damping law c(t) v to the measured
            velocity (else the model's force trajectory).
        attitude_kn_n_per_rad, attitude_kd_n_s_per_rad: yaw PD of the differential normal force.
        attitude_latency_s: the loop latency (delays plus half the control period) up to which
            the yaw PD's damping gain is used as set, s; beyond, it is scaled by this over the
            latency (engineering choice, measured on the fault study's shared draws: at 10 ms
            of sensing delay 200 N s/rad parks 1 of 20, 100 parks 15; without delay both park
            18-19, and the envelope's turning arrivals need the 200).
        grip_attitude_latency_s: the same with closed hands (``grasp = "grip"``), s: the grips'
            pull lets the normal-force difference reach further, and the delayed yaw damping
            rang. On the spatial envelope's first 40 draws at 5, 10 and 20 ms of sensing delay
            2 ms parks 40, 38 and 3; 3 ms 40, 39 and 9; 4 ms 39, 34 and 11; 5 ms (the open
            hands') 37, 32 and 13.
        attitude_min_share: smallest share of the normal load each hand keeps.
        attitude_min_force_n: smallest normal force each landed hand keeps under the heuristic
            split, N (the hand's share of the moment-free split when that is less, so that the
            hands share a fading push at the end of a parking rather than one of them lifting
            off). Beyond ``attitude_latency_s`` of loop latency it grows with the square of the
            latency over it (22 N at 10 ms of delay).
        k_f_max: cap of the tangential-to-normal force ratio k_f.
        tangential_v_min_m_s: floor of v_x in k_f = v_y / v_x, m/s.
        yaw_budget: fraction of the differential-force yaw capacity the tangential force may use.
        hold_k_n_per_m, hold_d_n_s_per_m: hand hold along the wall normal.
        hold_k_tangential_n_per_m, hold_d_tangential_n_s_per_m: hand hold along the wall. The
            damper trades hand slip against a slow loop (engineering choice, 60 N s/m): at 150
            the envelope's 200 draws slip less (median 3.5 against 3.9 mm) and park as many
            within noise, but at 10 ms of delay 35 of the fault study's 40 draws park, against
            40. At 300 the envelope parks 195 of 200 against 196 with a median slip of 2.6
            against 3.4 mm, and sideways arrivals at 0.35 v_x up to B.1's speed slip under 5 mm;
            but rigid hands caught yawed bounce, and B.1 at 2 ms of delay and gripped turned
            spatial arrivals fail, even with the damper scaled down beyond 2 ms of loop lag.
        hold_d_tangential_landing_n_s_per_m, hold_landing_fade_s: an extra damper along the
            wall on each hand as it lands from free flight, N s/m, fading linearly to nothing
            over ``hold_landing_fade_s`` after its contact (0: none). The first hand of a
            sideways arrival slides within 15 ms of its landing (7.9 mm at 0.5 m/s with v_y =
            0.35 v_x, 6.7 mm at B.1's speed with 0.3 m/s). Alone, the damper holds it but adds
            normal force at touchdown through the oblique arm (at 440 N s/m B.4 from free flight
            peaks +9.7 % of the model's, past its bar, and no longer converges with the physics
            step); with ``hold_d_normal_landing_n_s_per_m`` it is the default at 300 N s/m
            (B.4 +2.8 %, 2.3 mm; the sideways arrivals 2.5 and 3.9 mm). It is scaled down
            beyond ``hold_latency_s``.
        hold_d_normal_landing_n_s_per_m, hold_normal_landing_fade_s: an extra damper on a
            padded hand's compression rate as it lands from free flight, N s/m, fading linearly
            to nothing over ``hold_normal_landing_fade_s`` after its contact (0: none;
            engineering choice, 25 N s/m over 50 ms). The arm's drives, not the pad, then take
            part of the arm's momentum at touchdown, and the touchdown peak falls, with the
            normal force the damper along the wall adds. Much more of it takes so much of the
            early impulse that the controlled peak later overshoots the model's: B.4 from free
            flight, without the damper along the wall, peaks at 216 N at touchdown without it
            and at 157 N at 100 N s/m over 60 ms, where its controlled peak, 8 ms after the
            model's, is +3.5 % of the model's. It is scaled down beyond ``hold_latency_s`` as
            the damper along the wall is.
        hold_k_tangential_rest_n_per_m: at rest, a spring along the wall on each landed open
            hand, N/m, anchored where the hand was when the rest began and growing with the
            rest's ramp (0: none; engineering choice, 500 N/m). With the push ramped out the
            hands are unloaded, and as the pads spring back and the arms' fold stops, the torso
            takes a turn that the joint brake carries the hands along with: a sideways arrival
            at 80 kg, 0.86 m/s with 0.3 m/s along the wall, slid its hands 5.9 mm, nearly all
            of it after its landing. The spring keeps the hands where they rest and lets the
            torso turn under them instead (3.5 mm, the final yaw 0.86 against 0.69 deg). At
            1000 N/m the hands slip less (3.2 mm) but the torso turns more, and more fast
            yawed arrivals of the envelope drift off the wall at the end (191 of 200 parked
            against 196 without the spring, 194 at 500). It is held by the hold along the wall
            at rest, so it scales down with the loop's lag as that does (``hold_latency_s``).
        hold_latency_s: the loop latency (delays plus half the control period) up to which the
            landing's dampers and the hold along the wall at rest are held whole, s; from twice
            it on neither acts (the hold gives way at rest as the push along the wall does),
            and in between both scale down linearly. With the damper held whole, 5 and 10 ms
            of sensing delay parked 35 and 18 of the fault study's 40 draws (40 without it);
            with both scaled as this over the latency, squared or not, 39 and 34.
        hold_anchor: where the hold's normal spring is anchored: ``first-contact`` (the point
            of first contact, for the whole run; a link-length error e drifts it by about e
            times the arm's fold, and the spring then pushes or pulls steadily) or ``pad`` (the
            tip's sensed position while its force pad reads it pressed, so the spring acts only
            on a hand that lifts; it also drops the spring's pull of K times the penetration;
            the default: on the fault study's 20 shared draws a 1 % link-length error parks 18
            with it and none with ``first-contact``).
        allocation: how the hands' wall forces are chosen each tick: ``qp`` (the default: one
            quadratic program over both hands: the policy's normal force, the attitude moment
            and the tangential task within the friction cone, a floor on each landed hand's
            load and the torque bounds; :mod:`astropark.control.contact_qp`) or ``heuristic``
            (the paper's attitude split of the normal force, the tangential force in proportion,
            then the drives' limits, the normal part first). Until both hands have landed the
            heuristic split is used either way.
        friction_margin: share of ``contact.mu_s`` the ``qp`` allocation lets a hand's
            tangential force use.
        qp_min_share: share of the total normal force each landed hand keeps under the ``qp``
            allocation, in [0, 0.5): the attitude gets only what the rest of the load can give,
            and no hand is unloaded for it.
        v_stop_m_s: torso speed below which the parking is over, m/s.
        rest_ramp_s: time over which the push is ramped out at rest, s.
        rest_damping_n_s_per_m: damping force held at rest, N s/m.
        rest_joint_damping_n_m_s_per_rad: the joint brake the arms' drives apply once at rest
            (faded in over the rest ramp), N m s/rad: it stops the torso and the arms turning
            against each other when the push is gone (an internal motion the wall cannot see;
            B.4 with the hands led toward the drift turned on at 0.064 rad/s without it). Scaled
            down as the yaw PD's damping is beyond ``attitude_latency_s`` of loop latency (with
            10 ms of delay the full brake lifted a hand at rest).
        pitch_hold_kp_n_m_per_rad, pitch_hold_kd_n_m_s_per_rad: the spatial robot's shoulder-pitch
            drives hold each arm at the pitch it starts the run with (in the torso's x-y plane,
            or aimed at the rail, ``touchdown.aim_at_rail``) with this joint PD (within the
            shoulder's torque and speed limits): the arms' stiffness out of that plane, through
            which the hands' vertical friction stops a vertical drift.
        grasp: ``none`` (default: open hands) or ``grip`` (the spatial robot only): each hand
            closes on the rail once it has landed (:mod:`astropark.simulation.grasp`).
        grip_force_n: the most a closed hand squeezes the rail with, N (340: a human's mean
            maximum power grip, 34.55 kgf on a Jamar dynamometer in the middle of the three body
            mass groups of 200 adults, Liao, Middle East J. Rehabil. Health Stud. 3(1), 2016; a
            human-like hand, not a datasheet's).
        grip_close_s: time from a hand's first contact to its full squeeze, s.
        grip_stiffness_n_m_per_rad, grip_damping_n_m_s_per_rad: the grasp's rotational spring
            and damper about the rail's axis, held within the squeeze's friction bound (with the
            torso held level the body swings on them about the rail, about 0.8 s a period: a
            damper of 30 left the turned arrival of the 3D study bobbing at +-0.02 m/s; 60 does
            not; 150 let it end turned 8-14 deg).
        grip_pull_stiffness_n_per_m, grip_pull_damping_n_s_per_m, grip_release_m: a closed
            hand drawn off the rail is held by a spring and damper on its gap, the pull at most
            the squeeze (1e5 N/m: 2 mm at a 200 N pull; 300 N s/m: about 0.7 of critical on a
            0.5 kg hand); drawn further than the squeeze over the stiffness plus
            ``grip_release_m`` (5 mm), it has slid off the rail.
        grip_attitude_kp_n_m_per_rad, grip_attitude_kd_n_m_s_per_rad: once a hand has closed,
            its shoulder-pitch drive holds the torso's pitch and roll (from the torso's own
            attitude and rates, not the joint's angle) with this PD, in place of the arm-in-plane
            hold: the arms then turn on the rail while the torso stays level (0: keep the joint
            hold).
        grip_rest_damping_n_s_per_m: with closed hands, the rest's damping, N s/m, acting both
            ways (a pull within the grips' squeeze): it takes the place of
            ``rest_damping_n_s_per_m``. A body that stops its vertical drift by turning its arms
            on the rail swings out from it (B.1 with v_z 0.3 m/s drifted back at 0.023 m/s with
            300 N s/m, a rebound, and parked with 1000; the turned arrival of the 3D study, v_y
            and v_z 0.3 m/s and 3 deg about each axis, rebounded at 0.022 m/s with 1000 and
            parks with 3000).
        grip_lateral_damping_n_s_per_m: with closed hands, a damping on the body's drift along
            the rail, N s/m, added to the tangential control's push (which, k_f f_x, fades with
            the normal force): the grips' friction stops what is left of a lateral drift once
            the push is over (scaled down with the loop's lag as the rest's damping is, and
            within the QP's friction cones).
        kind: the parking policy (:mod:`astropark.control.policies`): ``humanoid`` (this
            package's controller), ``paper`` (the paper's controller as printed),
            ``impedance`` (a critically damped spring-damper tuned to the expected travel) or
            ``min-force`` (the constant-deceleration stop within the expected travel) or
            ``tau-dot`` (time-to-contact braking after Lee 1976, dtau/dt held at -``tau_dot``).
        tau_dot: k of the ``tau-dot`` policy, in (0, 0.5]: 0.5 is the min-force stop, less
            arrives at rest more softly with a higher peak, (1 - k) m v0^2 / s.
        latency_s: the loop latency the controller is designed for, s (unset: the configured
            sensing and actuation delays, which the designer measured). The approach servo
            predicts the gap that far ahead and caps its rate to fit it
            (``touchdown.latency_phase_rad``).
        mass_error, length_error: how wrong the controller's own model of the robot is, as
            fractions: it believes the mass (and the arms' apparent masses) is (1 + mass_error)
            times the plant's and every link (1 + length_error) times as long.
        velocity_feedback: the velocity the force mapping and velocity mapping follow: ``com``
            (the whole robot's centre of mass, which carries the expected point-mass model's
            momentum), ``torso``, or ``auto``: ``com`` from free flight where the hands are drawn
            back to under half the body's speed before touchdown (they pass their momentum to
            the torso: rigid hands at 0.02 m/s leave it 9 % faster than the body's centre of
            mass), ``torso`` where they land with the body or nearly (a compliant palm) and
            for a catch (the start state has the hands at rest on the wall and the torso at
            v0).
    """

    SECTION: ClassVar[str] = "controller"
    control_period_s: float = CONTROL_PERIOD_S
    velocity_kp_s_per_m: float = 20.0
    velocity_kd_s_per_m: float = 0.01
    lambda_min: float = 0.0
    lambda_max: float = 3.0
    mapping_from_peak: bool = True
    damping_law: bool = True
    attitude_kn_n_per_rad: float = 2000.0
    attitude_kd_n_s_per_rad: float = 200.0
    attitude_latency_s: float = 0.005
    grip_attitude_latency_s: float = 0.003
    attitude_min_share: float = 0.02
    attitude_min_force_n: float = 5.0
    k_f_max: float = 0.5
    tangential_v_min_m_s: float = 0.05
    yaw_budget: float = 0.9
    hold_k_n_per_m: float = 4000.0
    hold_d_n_s_per_m: float = 60.0
    hold_k_tangential_n_per_m: float = 0.0
    hold_d_tangential_n_s_per_m: float = 60.0
    hold_d_tangential_landing_n_s_per_m: float = 300.0
    hold_landing_fade_s: float = 0.3
    hold_d_normal_landing_n_s_per_m: float = 25.0
    hold_normal_landing_fade_s: float = 0.05
    hold_k_tangential_rest_n_per_m: float = 500.0
    hold_latency_s: float = 0.002
    hold_anchor: str = "pad"
    allocation: str = "qp"
    friction_margin: float = 0.8
    qp_min_share: float = 0.2
    v_stop_m_s: float = V_STOP_M_S
    rest_ramp_s: float = 0.05
    rest_damping_n_s_per_m: float = 300.0
    rest_joint_damping_n_m_s_per_rad: float = 20.0
    pitch_hold_kp_n_m_per_rad: float = 1000.0
    pitch_hold_kd_n_m_s_per_rad: float = 60.0
    grasp: str = "none"
    grip_force_n: float = 340.0
    grip_close_s: float = 0.05
    grip_stiffness_n_m_per_rad: float = 500.0
    grip_damping_n_m_s_per_rad: float = 60.0
    grip_pull_stiffness_n_per_m: float = 1e5
    grip_pull_damping_n_s_per_m: float = 300.0
    grip_release_m: float = 0.005
    grip_attitude_kp_n_m_per_rad: float = 1000.0
    grip_attitude_kd_n_m_s_per_rad: float = 60.0
    grip_rest_damping_n_s_per_m: float = 3000.0
    grip_lateral_damping_n_s_per_m: float = 1000.0
    velocity_feedback: str = "auto"
    kind: str = "humanoid"
    mass_error: float = 0.0
    length_error: float = 0.0
    latency_s: float | None = None
    tau_dot: float = 0.4

    def __post_init__(self) -> None:
        self._finite("tau_dot")
        if not 0.0 < self.tau_dot <= 0.5:
            self._fail("tau_dot", "in (0, 0.5]")
        self._finite("mass_error", "length_error")
        if self.latency_s is not None and not (math.isfinite(self.latency_s) and 0.0 <= self.latency_s <= 0.2):
            self._fail("latency_s", "unset or in [0, 0.2] s")
        for name in ("mass_error", "length_error"):
            if not -0.5 < getattr(self, name) < 0.5:
                self._fail(name, "a fraction in (-0.5, 0.5)")
        self._choice("velocity_feedback", ("auto", "com", "torso"))
        self._choice("hold_anchor", ("pad", "first-contact"))
        self._choice("allocation", ("heuristic", "qp"))
        if not 0.0 < self.friction_margin <= 1.0:
            self._fail("friction_margin", "in (0, 1]")
        if not 0.0 <= self.qp_min_share < 0.5:
            self._fail("qp_min_share", "in [0, 0.5)")
        self._choice("kind", CONTROLLER_KINDS)
        self._positive(
            "control_period_s",
            "tangential_v_min_m_s",
            "v_stop_m_s",
            "rest_ramp_s",
            "attitude_latency_s",
            "grip_attitude_latency_s",
            "hold_landing_fade_s",
            "hold_normal_landing_fade_s",
            "hold_latency_s",
        )
        self._non_negative(
            "velocity_kp_s_per_m",
            "velocity_kd_s_per_m",
            "lambda_min",
            "attitude_kn_n_per_rad",
            "attitude_kd_n_s_per_rad",
            "k_f_max",
            "yaw_budget",
            "hold_k_n_per_m",
            "hold_d_n_s_per_m",
            "hold_k_tangential_n_per_m",
            "hold_d_tangential_n_s_per_m",
            "hold_d_tangential_landing_n_s_per_m",
            "hold_d_normal_landing_n_s_per_m",
            "hold_k_tangential_rest_n_per_m",
            "rest_damping_n_s_per_m",
            "rest_joint_damping_n_m_s_per_rad",
            "attitude_min_force_n",
            "pitch_hold_kp_n_m_per_rad",
            "pitch_hold_kd_n_m_s_per_rad",
            "grip_force_n",
            "grip_stiffness_n_m_per_rad",
            "grip_damping_n_m_s_per_rad",
            "grip_pull_stiffness_n_per_m",
            "grip_pull_damping_n_s_per_m",
            "grip_release_m",
            "grip_attitude_kp_n_m_per_rad",
            "grip_attitude_kd_n_m_s_per_rad",
            "grip_rest_damping_n_s_per_m",
            "grip_lateral_damping_n_s_per_m",
        )
        self._positive("grip_close_s")
        self._choice("grasp", GRASPS)
        self._finite("lambda_max")
        if not self.lambda_max > max(1.0, self.lambda_min):
            self._fail("lambda_max", "> 1 and > controller.lambda_min")
        if not 0.0 <= self.attitude_min_share < 0.5:
            self._fail("attitude_min_share", "in [0, 0.5)")
        self._flag("mapping_from_peak", "damping_law")


@dataclass(frozen=True)
class SensingConfig(_Section):
    """What the controller's readings get wrong: white Gaussian noise (standard deviations),
    biases and a loop delay, SI units.

    Attributes:
        velocity_noise_m_s: torso (and centre-of-mass) linear velocity.
        velocity_bias_m_s: a constant error on the velocity toward the wall (an IMU estimate's
            drift), m/s.
        position_noise_m: torso position.
        angle_noise_rad: joint angles and torso yaw.
        angular_rate_noise_rad_s: joint rates and torso yaw rate.
        force_noise_n: each hand's force pad.
        force_bias_n: a constant offset on each force pad, N.
        delay_s: sensing-to-actuation delay, s (rounded down to whole control periods): the
            controller acts on readings this old.
        estimator: ``truth`` (the torso's velocity is read, with the noise and bias above) or
            ``kalman`` (it is estimated from the IMU's accelerometer and the pose sensor by
            :class:`astropark.control.estimator.VelocityEstimator`).
        accel_noise_m_s2, accel_bias_m_s2: the accelerometer's white noise and constant bias.
        hand_kinematics: with the ``kalman`` estimator, also fuse the torso's velocity toward
            the wall that the arm's kinematics give while a hand's pad reads it pressed.
        preroll_s: with the ``kalman`` estimator, how long the robot has tracked its drift
            before the run starts, s (the filter runs over that drift's readings first).
        seed: noise seed (same seed, same run).
    """

    SECTION: ClassVar[str] = "sensing"
    velocity_noise_m_s: float = 0.0
    velocity_bias_m_s: float = 0.0
    position_noise_m: float = 0.0
    angle_noise_rad: float = 0.0
    angular_rate_noise_rad_s: float = 0.0
    force_noise_n: float = 0.0
    force_bias_n: float = 0.0
    delay_s: float = 0.0
    estimator: str = "truth"
    accel_noise_m_s2: float = 0.0
    accel_bias_m_s2: float = 0.0
    hand_kinematics: bool = True
    preroll_s: float = 2.0
    seed: int = 0

    def __post_init__(self) -> None:
        self._non_negative(
            "velocity_noise_m_s",
            "position_noise_m",
            "angle_noise_rad",
            "angular_rate_noise_rad_s",
            "force_noise_n",
            "delay_s",
            "accel_noise_m_s2",
            "preroll_s",
        )
        self._finite("velocity_bias_m_s", "force_bias_n", "accel_bias_m_s2", "preroll_s")
        self._choice("estimator", ("truth", "kalman"))
        self._flag("hand_kinematics")
        if self.delay_s > 0.1:
            self._fail("delay_s", "at most 0.1 s")
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            self._fail("seed", "an integer >= 0")

    @property
    def active(self) -> bool:
        """True if any reading is noisy or biased."""
        return any(
            (
                self.velocity_noise_m_s,
                self.velocity_bias_m_s,
                self.position_noise_m,
                self.angle_noise_rad,
                self.angular_rate_noise_rad_s,
                self.force_noise_n,
                self.force_bias_n,
                self.accel_noise_m_s2,
                self.accel_bias_m_s2,
                self.estimator != "truth",
            )
        )


#: The embedded synthetic reference human, as ``expected.human_trial`` names it.
REFERENCE_HUMAN = "reference"
IDENTIFICATIONS = ("refined", "paper")
SCALINGS = ("paper", "travel-limited")


@dataclass(frozen=True)
class ExpectedConfig(_Section):
    """Where the robot's expected model comes from.

    Attributes:
        human_trial: ``reference`` (the embedded synthetic human) or a trial CSV file.
        human_mass_kg: the human's total moving mass, kg; unset: the file's ``# mass_kg:``.
        identification: ``refined`` or ``paper`` (eqs. 9-11) fit of the human.
        scaling: ``paper`` or ``travel-limited``: the model away from the human's own mass and
            speed. The scaling carries the fitted human's damping growth.
        travel_target_fraction: the travel-limited model's travel, as a fraction of s_max.
    """

    SECTION: ClassVar[str] = "expected"
    human_trial: str = REFERENCE_HUMAN
    human_mass_kg: float | None = None
    identification: str = "refined"
    scaling: str = "paper"
    travel_target_fraction: float = 0.9

    def __post_init__(self) -> None:
        if not isinstance(self.human_trial, str) or not self.human_trial:
            self._fail("human_trial", f"'{REFERENCE_HUMAN}' or the path of a trial CSV file")
        if self.human_trial.lower().endswith(".c3d"):
            self._fail(
                "human_trial",
                "a CSV trial (read a C3D trial with astropark.read_trial and save it with astropark.write_trial_csv)",
            )
        self._optional_positive("human_mass_kg")
        self._choice("identification", IDENTIFICATIONS)
        self._choice("scaling", SCALINGS)
        self._positive("travel_target_fraction")
        if self.travel_target_fraction > 1.0:
            self._fail("travel_target_fraction", "<= 1")


INTEGRATORS = ("euler", "implicitfast")
PHYSICS_MODES = ("implicit", "reference")
#: The explicit reference: the contact law as applied forces at a 10 us Euler step.
#: Default physics steps, s: implicit contact damping, and the explicit reference (converged
#: from free flight).
IMPLICIT_TIMESTEP_S = 1e-4
REFERENCE_TIMESTEP_S = 2.5e-6


@dataclass(frozen=True)
class PhysicsConfig(_Section):
    """The physics step and how the contact law is integrated.

    Attributes:
        mode: ``implicit`` (default): the contact law's stiff terms, the IMPACT damping and the
            friction slope near zero slip, are carried by actuators at the hand tips whose
            velocity derivatives MuJoCo's ``implicitfast`` integrates implicitly, so the step can
            be large. ``reference``: the whole law applied explicitly as forces, the check
            (see :meth:`reference`); a step beyond the explicit law's stability limit on the
            robot's hands is refused before the run.
        timestep_s: physics step, s; unset: :attr:`step_s`'s default for the mode. In
            ``implicit`` mode 1e-4 s keeps B.1, B.2 at 3.5 m/s and B.4 within 0.4 % of the
            converged reference in peak force, t_d and s (``benchmarks/step_convergence.py``);
            2e-4 s is unstable for B.4. In ``reference`` mode 2.5e-6 s is converged from free
            flight (B.1's peak force agrees with 5e-6 s; 1e-5 s is stable but 8 % low).
        integrator: ``implicitfast`` (needed by ``implicit`` mode) or ``euler`` (MuJoCo's
            semi-implicit Euler). RK4 cannot be split into ``mj_step1``/``mj_step2``.
    """

    SECTION: ClassVar[str] = "physics"
    mode: str = "implicit"
    timestep_s: float | None = None
    integrator: str = "implicitfast"

    def __post_init__(self) -> None:
        self._choice("mode", PHYSICS_MODES)
        if self.timestep_s is not None:
            self._positive("timestep_s")
        if self.integrator == "rk4":
            self._fail("integrator", f"euler or implicitfast ({RK4_REFUSAL})")
        self._choice("integrator", INTEGRATORS)
        if self.mode == "implicit" and self.integrator != "implicitfast":
            self._fail("integrator", "implicitfast in physics.mode = 'implicit' (the contact damping is implicit)")

    @property
    def step_s(self) -> float:
        """The physics step, s: ``timestep_s`` if set, else the mode's default (1e-4 s implicit,
        2.5e-6 s reference)."""
        if self.timestep_s is not None:
            return self.timestep_s
        return REFERENCE_TIMESTEP_S if self.mode == "reference" else IMPLICIT_TIMESTEP_S

    @classmethod
    def reference(cls) -> PhysicsConfig:
        """The explicit reference physics: Euler at its converged step, the contact law as
        applied forces."""
        return cls(mode="reference", integrator="euler")
