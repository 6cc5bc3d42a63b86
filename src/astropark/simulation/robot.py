"""The robot astronaut: an MJCF file, checked for the names it must have, varied through
``mujoco.MjSpec``, with its contact pose stored as the keyframe ``contact``.

Any planar dual-arm robot can be used (``robot.mjcf``). It must have, by these names:

- body ``torso`` on three base joints: slide ``torso_x`` (axis x, toward the wall), slide
  ``torso_y`` and hinge ``torso_yaw`` (axis z);
- per arm (``left`` at +y, ``right`` at -y): hinges ``shoulder_{arm}``, ``elbow_{arm}`` and a
  passive ``wrist_{arm}`` (axis z), each link lying along its body's x axis, the elbow with a
  range (left flexes to negative angles, right to positive);
- sites ``hand_tip_{arm}`` (on the hand's x axis) and ``torso_front`` (the point that must not
  reach the wall);
- motors ``shoulder_{arm}_motor`` and ``elbow_{arm}_motor``.

The sensors the controller reads, the ``torso_center`` site and the wall are added where the
file does not have them. Link lengths, the shoulder spacing, the elbow limit and the masses
are read from the file; the configuration may override the lengths, the elbow limit and the
wrist stiffness, and scales every mass to ``scenario.mass_kg``.

Built-in robot (``assets/robot_astronaut.xml``; spec section 4): upper arm 0.34 m, forearm
0.33 m, hand 0.08 m (a tall adult's proportions), shoulders 0.20 m either side, elbow limit
150 deg. With the elbows bent 50.2 deg at contact, the travel limit computed from this
geometry is the paper's s_max = 0.433 m. Shorter, average-adult arms (0.31 / 0.29 m) would
have to start 21.5 deg from straight and fold at 19 rad/s at contact; these fold at 7.5 rad/s.

Wrist (engineering choice): a passive spring of 150 N m/rad, relaxed in the contact pose. The
hand is a 0.08 m strut pushed end-on against the wall, which buckles at k / L = 375 N per hand
with 30 N m/rad; 150 N m/rad moves that to 1.9 kN.

Two start states are stored in the model as keyframes:

- ``approach`` (``scenario.start = "approach"``, the default): free flight. The arms are held
  in a reach-out pose, the contact pose with the hand tips further forward by the retraction the
  touchdown strategy will use (:func:`astropark.control.touchdown.plan_approach`), so that the hands land in the
  contact pose; the whole robot drifts at (v_x, v_y) with its yaw, the nearest hand tip
  ``scenario.approach_gap_m`` from the wall.
- ``contact`` (``scenario.start = "catch"``): the instant the hand tips meet the wall at zero
  normal speed, the torso moving at v0, with arm joint rates that keep the hand tips at rest
  along the wall normal (J qdot = -v_base).

Each hand carries a range sensor (``hand_range_{arm}``, a MuJoCo rangefinder along the hand
toward the wall, 1 cm behind the tip) for the approach. The motors' torque limits are the ``actuators`` section's
(MuJoCo ``ctrlrange``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

from ..config import (
    BUILTIN_ROBOT,
    ActuatorConfig,
    ParkingConfig,
    PhysicsConfig,
    RobotConfig,
    ScenarioConfig,
    TouchdownConfig,
)
from ..constants import ACTUATED_JOINTS, ARM_JOINTS, ARMS
from ..control.palm import Palm, landing_speed_m_s
from ..control.touchdown import ApproachPlan, plan_approach
from ..errors import ParameterError, show
from .arm_geometry import ArmGeometry, arm_ik, normal_reach, travel_limit_m
from .contact_spatial import Rail
from .start_state import (
    approach_decel_max_m_s2,
    approach_state,
    braking_energy_j,
    contact_state,
    hand_lever_m,
    lateral_lead_m,
    lead_room_m,
    push_capacity_n,
    reach_room_m,
    relative_tip_inertia_kg,
    tip_impact_mass_kg,
    tip_inertia_kg,
)
from .torso import FREE_TORSO_JOINT, PLANAR_TORSO_JOINTS, has_free_torso, torso_ids

ASSET = "robot_astronaut.xml"
#: The built-in spatial robot's asset (``robot.model = "spatial"``).
SPATIAL_ASSET = "spatial_astronaut.xml"
#: Name of the keyframe holding the state at first contact (the catch start).
CONTACT_KEY = "contact"
#: Name of the keyframe holding the free-flight start.
APPROACH_KEY = "approach"
JOINTS = ARM_JOINTS
#: Radii of the uniform-rod model used where a link length is overridden, m.
LINK_RADIUS_M = {"upper_arm": 0.04, "forearm": 0.035, "hand": 0.02}
INTEGRATORS = {"euler": mujoco.mjtIntegrator.mjINT_EULER, "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}

_OBJ = mujoco.mjtObj
REQUIRED_NAMES: dict[str, tuple[str, ...]] = {
    "body": ("torso",),
    # and the torso's joints: PLANAR_TORSO_JOINTS, or the spatial robot's FREE_TORSO_JOINT
    "joint": tuple(f"{j}_{a}" for a in ARMS for j in JOINTS),
    "site": ("torso_front", *(f"hand_tip_{a}" for a in ARMS)),
    "actuator": tuple(f"{j}_{a}_motor" for a in ARMS for j in ACTUATED_JOINTS),
}
_OBJ_TYPES = {
    "body": _OBJ.mjOBJ_BODY,
    "joint": _OBJ.mjOBJ_JOINT,
    "site": _OBJ.mjOBJ_SITE,
    "actuator": _OBJ.mjOBJ_ACTUATOR,
}

#: The torso's yaw sensor: a joint position on the planar torso, the orientation on a free one.
YAW_SENSORS: dict[bool, tuple[str, tuple[mujoco.mjtSensor, mujoco.mjtObj, str]]] = {
    False: ("torso_yaw_pos", (mujoco.mjtSensor.mjSENS_JOINTPOS, _OBJ.mjOBJ_JOINT, "torso_yaw")),
    True: ("torso_quat", (mujoco.mjtSensor.mjSENS_FRAMEQUAT, _OBJ.mjOBJ_SITE, "torso_center")),
}

#: Sensors the controller reads: name -> (type, object type, object name).
SENSORS: dict[str, tuple[mujoco.mjtSensor, mujoco.mjtObj, str]] = {
    "torso_pos": (mujoco.mjtSensor.mjSENS_FRAMEPOS, _OBJ.mjOBJ_SITE, "torso_center"),
    "torso_linvel": (mujoco.mjtSensor.mjSENS_FRAMELINVEL, _OBJ.mjOBJ_SITE, "torso_center"),
    "torso_angvel": (mujoco.mjtSensor.mjSENS_FRAMEANGVEL, _OBJ.mjOBJ_SITE, "torso_center"),
    # the IMU's accelerometer, in the torso's frame (gravity is off: it reads the acceleration)
    "torso_accel": (mujoco.mjtSensor.mjSENS_ACCELEROMETER, _OBJ.mjOBJ_SITE, "torso_center"),
    **{f"{j}_{a}_pos": (mujoco.mjtSensor.mjSENS_JOINTPOS, _OBJ.mjOBJ_JOINT, f"{j}_{a}") for a in ARMS for j in JOINTS},
    **{f"{j}_{a}_vel": (mujoco.mjtSensor.mjSENS_JOINTVEL, _OBJ.mjOBJ_JOINT, f"{j}_{a}") for a in ARMS for j in JOINTS},
    **{f"hand_range_{a}": (mujoco.mjtSensor.mjSENS_RANGEFINDER, _OBJ.mjOBJ_SITE, f"hand_range_{a}") for a in ARMS},
    # the whole robot's centre-of-mass velocity (the torso is the root of the robot's tree)
    "robot_com_linvel": (mujoco.mjtSensor.mjSENS_SUBTREELINVEL, _OBJ.mjOBJ_BODY, "torso"),
}


#: A spatial robot's sight of the rail: each hand tip's place and velocity (world frame), from
#: which its height against the rail's axis is read (a hand camera's view of the rail).
RAIL_SIGHT_SENSORS: dict[str, tuple[mujoco.mjtSensor, mujoco.mjtObj, str]] = {
    **{f"hand_tip_pos_{a}": (mujoco.mjtSensor.mjSENS_FRAMEPOS, _OBJ.mjOBJ_SITE, f"hand_tip_{a}") for a in ARMS},
    **{f"hand_tip_vel_{a}": (mujoco.mjtSensor.mjSENS_FRAMELINVEL, _OBJ.mjOBJ_SITE, f"hand_tip_{a}") for a in ARMS},
}


#: How far behind each hand tip its range sensor sits, m (the reading minus this is the tip's gap).
RANGE_SETBACK_M = 0.01


class RobotModelError(ParameterError):
    """An MJCF file is not a usable astropark robot; the message names what is missing or wrong."""


@dataclass(frozen=True, eq=False)
class Robot:
    """A compiled robot: the MuJoCo model, its geometry and the ids the simulator needs, by name."""

    config: RobotConfig
    scenario: ScenarioConfig
    model: mujoco.MjModel
    geometry: ArmGeometry
    wall_x_m: float
    s_max_m: float
    qpos0: np.ndarray
    qvel0: np.ndarray
    ids: dict[str, int] = field(default_factory=dict)
    #: The start state of ``scenario.start`` (the ``approach`` or ``contact`` keyframe).
    start_key: str = CONTACT_KEY
    #: The arms' apparent mass at each hand tip in the contact pose, world (x, y), kg: the
    #: controller's model for the touchdown servo (free-floating torso, both arms passive).
    tip_inertia_kg: dict[str, np.ndarray] = field(default_factory=dict)
    #: The same for the wrist point's motion relative to the torso under the arm's own joint
    #: torques, kg: the servo's model while it tracks the body's velocity at the wrist.
    relative_tip_inertia_kg: dict[str, np.ndarray] = field(default_factory=dict)
    #: The mass the wall stops at each hand tip at touchdown (all joints passive), kg.
    tip_impact_mass_kg: dict[str, float] = field(default_factory=dict)
    #: How far the reach-out pose holds the hand tips ahead of the contact pose, m.
    reach_out_m: float = 0.0
    #: How the touchdown brings the hands to the wall from free flight.
    approach_plan: ApproachPlan | None = None
    #: The largest total normal force the hands can push in the contact pose within the drives'
    #: peak torques, N (inf: unlimited).
    push_capacity_n: float = math.inf
    #: Peak torque per motor joint (``shoulder_left`` ...), N m (inf: unlimited).
    torque_limits_n_m: dict[str, float] = field(default_factory=dict)
    #: No-load speed per motor joint, rad/s (inf: unlimited).
    speed_limits_rad_s: dict[str, float] = field(default_factory=dict)
    #: The spatial robot's handrail (None: a planar robot, which meets a bulkhead only).
    rail: Rail | None = None
    #: Each hand's compliant palm (travel 0: rigid hands).
    palm: Palm = field(default_factory=Palm)
    #: The hand tips' levers about the centre of mass in the contact pose, m: ahead of it
    #: along the wall normal (d_x0) and half their spacing along the wall (d_y).
    hand_lever_m: tuple[float, float] = (math.nan, math.nan)
    #: How far the reach-out pose leads the hands toward the drift along the wall (+y), m.
    lateral_lead_m: float = 0.0
    #: How far the arms can lead the hands along the wall in the reach-out pose, m.
    lateral_room_m: float = 0.0
    #: The most kinetic energy the drives can take out over s_max, J (inf: unlimited drives).
    braking_energy_j: float = math.inf

    @property
    def spatial(self) -> bool:
        """Whether the torso floats on a free joint (``robot.model = "spatial"``)."""
        return self.ids.get("torso_quat_qpos", -1) >= 0

    @property
    def total_mass_kg(self) -> float:
        return float(np.sum(self.model.body_mass[self.ids["torso"] :]))


def mjcf_path(robot: RobotConfig) -> Path:
    """The MJCF file of ``robot.mjcf`` (the package's asset for ``builtin``)."""
    if robot.mjcf == BUILTIN_ROBOT:
        asset = SPATIAL_ASSET if robot.model == "spatial" else ASSET
        with resources.as_file(resources.files("astropark.simulation") / "assets" / asset) as p:
            return Path(p)
    p = Path(robot.mjcf).expanduser()
    if not p.is_file():
        raise RobotModelError(f"robot.mjcf: file not found: {p}")
    return p


def _rod_inertia(mass: float, length: float, radius: float) -> list[float]:
    axial = 0.5 * mass * radius * radius
    transverse = mass * (3 * radius * radius + length * length) / 12.0
    return [axial, transverse, transverse]


def _check_names(model: mujoco.MjModel, source: str, kind: str = "planar") -> None:
    missing = [
        f"{kind} {name}"
        for kind, names in REQUIRED_NAMES.items()
        for name in names
        if mujoco.mj_name2id(model, _OBJ_TYPES[kind], name) < 0
    ]
    spatial = has_free_torso(model)
    if not spatial:
        missing += [f"joint {j}" for j in PLANAR_TORSO_JOINTS if mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, j) < 0]
    if missing:
        raise RobotModelError(f"{source}: not an astropark robot, missing: {', '.join(missing)}")
    if spatial != (kind == "spatial"):
        found = (
            f"a free joint {FREE_TORSO_JOINT!r}" if spatial else f"the planar joints {', '.join(PLANAR_TORSO_JOINTS)}"
        )
        raise RobotModelError(
            f"{source}: its torso has {found}; set robot.model = {'spatial' if spatial else 'planar'!r}"
        )
    want = {
        **(
            {}
            if spatial
            else {
                "torso_x": (mujoco.mjtJoint.mjJNT_SLIDE, (1, 0, 0)),
                "torso_y": (mujoco.mjtJoint.mjJNT_SLIDE, (0, 1, 0)),
                "torso_yaw": (mujoco.mjtJoint.mjJNT_HINGE, (0, 0, 1)),
            }
        ),
        **{f"{j}_{a}": (mujoco.mjtJoint.mjJNT_HINGE, (0, 0, 1)) for a in ARMS for j in JOINTS},
    }
    for name, (jtype, axis) in want.items():
        jid = mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, name)
        if model.jnt_type[jid] != jtype or not np.allclose(model.jnt_axis[jid], axis):
            kind = "slide" if jtype == mujoco.mjtJoint.mjJNT_SLIDE else "hinge"
            raise RobotModelError(f"{source}: joint {name} must be a {kind} with axis {' '.join(map(str, axis))}")


def _link_bodies(model: mujoco.MjModel, side: str) -> tuple[int, int, int]:
    """Body ids of the upper arm, forearm and hand (the bodies of the three arm joints)."""
    return tuple(int(model.jnt_bodyid[mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, f"{j}_{side}")]) for j in JOINTS)  # type: ignore[return-value]


def _geometry(model: mujoco.MjModel, source: str) -> ArmGeometry:
    """Read the arms' geometry from a compiled model, checking that it is planar and symmetric."""
    per_side = []
    for side in ARMS:
        upper, fore, hand = _link_bodies(model, side)
        tip = model.site_pos[mujoco.mj_name2id(model, _OBJ.mjOBJ_SITE, f"hand_tip_{side}")]
        for what, vec in (
            ("forearm body", model.body_pos[fore]),
            ("hand body", model.body_pos[hand]),
            (f"hand_tip_{side} site", tip),
        ):
            if abs(vec[1]) > 1e-9 or abs(vec[2]) > 1e-9 or vec[0] <= 0:
                raise RobotModelError(f"{source}: the {side} {what} must lie on its parent link's +x axis")
        shoulder = model.body_pos[upper]
        elbow = mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, f"elbow_{side}")
        if not model.jnt_limited[elbow]:
            raise RobotModelError(f"{source}: joint elbow_{side} needs a range (its flexion limit)")
        lo, hi = model.jnt_range[elbow]
        limit = -lo if side == "left" else hi
        if limit <= 0:
            raise RobotModelError(
                f"{source}: joint elbow_{side} must flex to {'negative' if side == 'left' else 'positive'}"
                " angles (elbows bend outward)"
            )
        per_side.append(
            (
                float(model.body_pos[fore][0]),
                float(model.body_pos[hand][0]),
                float(tip[0]),
                float(shoulder[1]) if side == "left" else -float(shoulder[1]),
                float(limit),
                float(shoulder[0]),
            )
        )
    (l1, l2, l3, sy, lim, sx), right = per_side
    if not np.allclose(per_side[0], right, rtol=0, atol=1e-9) or sy <= 0 or abs(sx) > 1e-9:
        raise RobotModelError(f"{source}: the arms must be mirror images, shoulders at (0, +-y) on the torso")
    return ArmGeometry(l1, l2, l3, sy, lim)


def _apply_overrides(spec: mujoco.MjSpec, model: mujoco.MjModel, robot: RobotConfig, scale: float) -> None:
    """Mass scaling and the configuration's overrides, applied through the spec."""
    for b in range(1, model.nbody):
        body = spec.body(mujoco.mj_id2name(model, _OBJ.mjOBJ_BODY, b))
        body.mass *= scale
        body.inertia = [v * scale for v in body.inertia]
    lengths = {"upper_arm": robot.upper_arm_m, "forearm": robot.forearm_m, "hand": robot.hand_m}
    for side in ARMS:
        bodies = dict(zip(("upper_arm", "forearm", "hand"), _link_bodies(model, side), strict=False))
        for part, length in lengths.items():
            if length is None:
                continue
            name = mujoco.mj_id2name(model, _OBJ.mjOBJ_BODY, bodies[part])
            body = spec.body(name)
            body.ipos = [length / 2, 0, 0]
            body.inertia = _rod_inertia(body.mass, length, LINK_RADIUS_M[part])
            child = {"upper_arm": "forearm", "forearm": "hand"}.get(part)
            if child is not None:
                spec.body(mujoco.mj_id2name(model, _OBJ.mjOBJ_BODY, bodies[child])).pos = [length, 0, 0]
            else:
                spec.site(f"hand_tip_{side}").pos = [length, 0, 0]
            geom = spec.geom(f"{name}_geom")  # the built-in robot's visual, if the file has one
            if geom is not None and part != "hand":
                geom.fromto = [0, 0, 0, length, 0, 0]
            elif geom is not None:
                geom.pos = [length / 2, 0, 0]
                geom.size = [length / 2, geom.size[1], geom.size[2]]
        if robot.wrist_stiffness_n_m_per_rad is not None:
            spec.joint(f"wrist_{side}").stiffness = [robot.wrist_stiffness_n_m_per_rad, 0.0, 0.0]
        if robot.wrist_damping_n_m_s_per_rad is not None:
            spec.joint(f"wrist_{side}").damping = [robot.wrist_damping_n_m_s_per_rad, 0.0, 0.0]
        if robot.elbow_limit_rad is not None:
            lim = robot.elbow_limit_rad
            spec.joint(f"elbow_{side}").range = [-lim, 0] if side == "left" else [0, lim]


#: The MJCF custom numerics (and ``robot`` keys) that describe the compliant palm.
PALM_NUMERICS = ("palm_stiffness_n_per_m", "palm_damping_n_s_per_m2", "palm_travel_m")


def _palm(model: mujoco.MjModel, robot: RobotConfig, source: str) -> Palm:
    """The compliant palm: each value from ``robot`` where set, else the MJCF's custom numeric
    of the same name, else 0 (no numerics at all: rigid hands)."""
    values = []
    for name in PALM_NUMERICS:
        v = getattr(robot, name)
        if v is None:
            nid = mujoco.mj_name2id(model, _OBJ.mjOBJ_NUMERIC, name)
            v = float(model.numeric_data[model.numeric_adr[nid]]) if nid >= 0 else 0.0
        values.append(v)
    try:
        return Palm(*values)
    except ParameterError as exc:
        raise RobotModelError(f"{source}: {exc}") from None


def _ensure_sensors_and_wall(spec: mujoco.MjSpec, model: mujoco.MjModel, palm_travel_m: float = 0.0) -> None:
    if spec.site("torso_center") is None:
        spec.body("torso").add_site(name="torso_center", pos=[0, 0, 0], size=[0.01, 0, 0])
    for side in ARMS:
        if spec.site(f"hand_range_{side}") is None:
            tip = mujoco.mj_name2id(model, _OBJ.mjOBJ_SITE, f"hand_tip_{side}")
            hand = mujoco.mj_id2name(model, _OBJ.mjOBJ_BODY, int(model.site_bodyid[tip]))
            tip_x = float(spec.site(f"hand_tip_{side}").pos[0])
            # set back inside the hand, so that its ray starts outside the wall while the tip is
            # in it (by up to the palm's travel); its z axis along the hand's x axis (a rotation
            # of +90 deg about y)
            spec.body(hand).add_site(
                name=f"hand_range_{side}",
                pos=[tip_x - min(RANGE_SETBACK_M + palm_travel_m, 0.5 * tip_x), 0.0, 0.0],
                quat=[math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0],
                size=[0.004, 0, 0],
            )
    yaw_name, yaw_sensor = YAW_SENSORS[has_free_torso(model)]
    for name, (stype, otype, oname) in (SENSORS | {yaw_name: yaw_sensor}).items():
        if spec.sensor(name) is None:
            sensor = spec.add_sensor(name=name, type=stype, objtype=otype, objname=oname)
            if stype == mujoco.mjtSensor.mjSENS_RANGEFINDER:
                sensor.intprm = [1 << int(mujoco.mjtRayDataField.mjRAYDATA_DIST), 0, 0]  # distance only
    if spec.site("wall_surface") is None:
        spec.worldbody.add_site(name="wall_surface", pos=[0, 0, 0], size=[0.005, 0, 0])
    if spec.geom("wall_plate") is None:
        spec.worldbody.add_geom(
            name="wall_plate",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.01, 1.0, 0.5],
            contype=0,
            conaffinity=0,
            rgba=[0.6, 0.6, 0.65, 0.4],
        )


#: The hand-contact actuators of ``physics.mode = "implicit"``: name -> (hand tip site, gear).
#: Site transmission at the tip with the wall surface as ``refsite``: their length is the tip's
#: position in the wall frame (x: penetration, y: along the wall) and their velocity its rate.
#: A spatial robot's hands also have a vertical one (z: up the wall).
def contact_actuators(spatial: bool = True) -> dict[str, tuple[str, list[float]]]:
    axes = [("normal", [1.0, 0, 0, 0, 0, 0]), ("tangential", [0, 1.0, 0, 0, 0, 0])]
    if spatial:
        axes.append(("vertical", [0, 0, 1.0, 0, 0, 0]))
    return {f"contact_{axis}_{side}": (f"hand_tip_{side}", gear) for side in ARMS for axis, gear in axes}


def _add_contact_actuators(spec: mujoco.MjSpec, spatial: bool) -> None:
    """Affine actuators force = ctrl - c v: the contact law's spring and rest in ``ctrl``, its
    stiff damping in the velocity bias, which ``implicitfast`` integrates implicitly."""
    for name, (site, gear) in contact_actuators(spatial).items():
        if spec.actuator(name) is not None:
            raise RobotModelError(f"the actuator name {name!r} is reserved for the hand contact")
        act = spec.add_actuator(name=name, target=site, refsite="wall_surface", gear=gear)
        act.trntype = mujoco.mjtTrn.mjTRN_SITE
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.gainprm[0] = 1.0
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.ctrllimited = False
        act.forcelimited = False


def build_robot(
    robot: RobotConfig | None = None,
    scenario: ScenarioConfig | None = None,
    physics: PhysicsConfig | None = None,
    *,
    actuators: ActuatorConfig | None = None,
    touchdown: TouchdownConfig | None = None,
) -> Robot:
    """Load, check and compile the robot for a run, and compute its start states."""
    robot = robot or RobotConfig()
    scenario = scenario or ScenarioConfig()
    physics = physics or PhysicsConfig()
    touchdown = touchdown or TouchdownConfig()
    path = mjcf_path(robot)
    source = "robot.mjcf" if robot.mjcf == BUILTIN_ROBOT else path.name
    scenario.require_in_plane(robot.model)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
        model = spec.compile()
    except (ValueError, RuntimeError) as exc:
        raise RobotModelError(f"{source}: MuJoCo cannot load it ({' '.join(str(exc).split())})") from None
    _check_names(model, source, robot.model)
    for key in (CONTACT_KEY, APPROACH_KEY):
        if spec.key(key) is not None:
            raise RobotModelError(f"{source}: the keyframe name {key!r} is reserved for the start states")
    _geometry(model, source)  # the file's own arms must be valid before they are changed
    scale = scenario.mass_kg / float(np.sum(model.body_mass))
    spec.option.timestep = physics.step_s
    spec.option.integrator = INTEGRATORS[physics.integrator]
    _apply_overrides(spec, model, robot, scale)
    limits = _apply_actuator_limits(spec, actuators or ActuatorConfig())
    palm = _palm(model, robot, source)
    _ensure_sensors_and_wall(spec, model, palm.travel_m)
    if physics.mode == "implicit":
        _add_contact_actuators(spec, has_free_torso(model))
    model = spec.compile()
    geom = _geometry(model, source)
    if not robot.initial_elbow_flexion_rad < geom.elbow_limit_rad:
        raise ParameterError(
            f"robot.initial_elbow_flexion_rad must be below the elbow limit "
            f"{geom.elbow_limit_rad:.4g} rad, got {show(robot.initial_elbow_flexion_rad)}"
        )
    if not robot.hand_offset_m < 0.5 * geom.upper_arm_m:
        raise ParameterError(
            f"robot.hand_offset_m must be below half the upper arm ({0.5 * geom.upper_arm_m:g} m), "
            f"got {show(robot.hand_offset_m)}"
        )
    # Contact pose with the torso at the origin: the wall where the hand tips are. The passive
    # wrist is relaxed in the contact pose (hand square to the wall): a spring preloaded at
    # contact would push the tip along the wall from the first instant. An approaching robot
    # holds its pose in its own frame, so its wrists are relaxed square to its own front.
    wall_x = normal_reach(geom, robot.hand_offset_m, robot.initial_elbow_flexion_rad) + geom.hand_m
    yaw = scenario.yaw_rad if scenario.start == "catch" else 0.0
    c, s_ = math.cos(yaw), math.sin(yaw)
    for side, y in (("left", geom.shoulder_y_m), ("right", -geom.shoulder_y_m)):
        q_contact = arm_ik(geom, robot.hand_offset_m, side, np.array([-s_ * y, c * y]), wall_x, yaw)
        spec.joint(f"wrist_{side}").springref = q_contact[2]
    spec.site("wall_surface").pos = [wall_x, 0, 0]
    spec.geom("wall_plate").pos = [wall_x + 0.01, 0, 0]
    rail = _place_rail(spec, scenario, wall_x) if has_free_torso(model) else None
    model = spec.compile()
    ids = _ids(model)
    qpos0, qvel0 = contact_state(robot, scenario, geom, model, ids, wall_x)
    inertia = tip_inertia_kg(model, qpos0, ids)
    torque = {f"{j}_{a}": limits[j][0] for a in ARMS for j in ACTUATED_JOINTS}
    speed = {f"{j}_{a}": limits[j][1] for a in ARMS for j in ACTUATED_JOINTS}
    decel = approach_decel_max_m_s2(model, qpos0, qvel0, ids, inertia, torque, speed, touchdown.drive_share)
    impact_kg = tip_impact_mass_kg(model, qpos0, ids)
    # a padded hand may land as fast as its pad stops its own apparent mass within its share
    # of the travel (the heavier hand decides)
    landing = landing_speed_m_s(palm, max(impact_kg.values()), touchdown.pad_travel_share) if palm.compliant else None
    plan = plan_approach(
        scenario.v_x_m_s,
        touchdown,
        decel_max_m_s2=decel,
        reach_room_m=reach_room_m(geom, robot, touchdown),
        landing_speed_m_s=landing,
    )
    reach = plan.fold_m
    lever = hand_lever_m(model, qpos0, ids)
    s_max = travel_limit_m(geom, robot)
    room = lead_room_m(geom, robot, touchdown, reach)
    if rail is not None:  # the lead keeps both hands on the rail, the drift until touchdown counted
        drift = abs(scenario.v_y_m_s) * scenario.approach_gap_m / scenario.v_x_m_s
        room = min(room, max(0.5 * rail.length_m - lever[1] - drift - RAIL_END_MARGIN_M, 0.0))
    lead = lateral_lead_m(scenario, touchdown, lever[0], room)
    aim = scenario.rail_height_m if touchdown.aim_at_rail and has_free_torso(model) else None
    qpos_a, qvel_a = approach_state(robot, scenario, geom, model, ids, wall_x, reach, lead, aim)
    # the start states become part of the model, as keyframes
    spec.add_key(name=CONTACT_KEY, qpos=qpos0.tolist(), qvel=qvel0.tolist())
    spec.add_key(name=APPROACH_KEY, qpos=qpos_a.tolist(), qvel=qvel_a.tolist())
    model = spec.compile()
    ids["contact_key"] = mujoco.mj_name2id(model, _OBJ.mjOBJ_KEY, CONTACT_KEY)
    ids["approach_key"] = mujoco.mj_name2id(model, _OBJ.mjOBJ_KEY, APPROACH_KEY)
    start = APPROACH_KEY if scenario.start == "approach" else CONTACT_KEY
    return Robot(
        robot,
        scenario,
        model,
        geom,
        wall_x,
        s_max,
        qpos0,
        qvel0,
        ids,
        start_key=start,
        tip_inertia_kg=inertia,
        relative_tip_inertia_kg=relative_tip_inertia_kg(model, qpos0, ids),
        tip_impact_mass_kg=impact_kg,
        reach_out_m=reach,
        approach_plan=plan,
        push_capacity_n=push_capacity_n(model, qpos0, ids, torque),
        torque_limits_n_m=torque,
        speed_limits_rad_s=speed,
        palm=palm,
        hand_lever_m=lever,
        lateral_lead_m=lead,
        lateral_room_m=room,
        braking_energy_j=braking_energy_j(model, qpos0, ids, geom, robot, wall_x, s_max, torque),
        rail=rail,
    )


#: How far inside the rail's ends the lateral lead keeps the hand tips, m (a palm's half width).
RAIL_END_MARGIN_M = 0.02

#: A handrail's visual in the robot's file, set from the scenario (added if the file has none).
RAIL_GEOM = "handrail"


def _place_rail(spec: mujoco.MjSpec, scenario: ScenarioConfig, wall_x: float) -> Rail:
    """The spatial robot's handrail from ``scenario.rail_*``: its front at the wall's contact
    plane (x = ``wall_x``, where the hands land), its axis along world y at
    ``scenario.rail_height_m``, the bulkhead (``wall_plate``) its diameter plus its standoff
    behind that front. Its geom (:data:`RAIL_GEOM`, a box: the flat front the contact law and
    the range sensors meet, as tall as the rail's diameter) and the bulkhead's are placed to
    match."""
    radius = 0.5 * scenario.rail_diameter_m
    rail = Rail((wall_x + radius, 0.0, scenario.rail_height_m), (0.0, 1.0, 0.0), radius, scenario.rail_length_m)
    geom = spec.geom(RAIL_GEOM)
    if geom is None:
        geom = spec.worldbody.add_geom(
            name=RAIL_GEOM, type=mujoco.mjtGeom.mjGEOM_BOX, contype=0, conaffinity=0, rgba=[0.8, 0.7, 0.2, 1]
        )
    # drawn, and seen by the hands' range sensors, as the contact law meets it: a bar whose
    # front face is flat and the rail's diameter tall
    geom.type = mujoco.mjtGeom.mjGEOM_BOX
    geom.pos = list(rail.center_m)
    geom.quat = [1.0, 0.0, 0.0, 0.0]
    geom.size = [radius, 0.5 * rail.length_m, radius]
    spec.geom("wall_plate").pos = [wall_x + rail_depth_m(scenario) + 0.01, 0, 0]
    for name, (stype, otype, oname) in RAIL_SIGHT_SENSORS.items():
        if spec.sensor(name) is None:
            spec.add_sensor(name=name, type=stype, objtype=otype, objname=oname)
    return rail


def rail_depth_m(scenario: ScenarioConfig) -> float:
    """How far behind the rail's front the bulkhead is: the rail's diameter plus its standoff, m."""
    return scenario.rail_diameter_m + scenario.rail_standoff_m


def _apply_actuator_limits(spec: mujoco.MjSpec, actuators: ActuatorConfig) -> dict[str, tuple[float, float]]:
    """The motors' peak torques as MuJoCo ``ctrlrange`` (the controller sets torque = ctrl, gear 1).

    Returns joint -> (peak torque N m, no-load speed rad/s)."""
    limits = {j: (actuators.torque_limit_n_m(j), actuators.speed_limit_rad_s(j)) for j in ACTUATED_JOINTS}
    for side in ARMS:
        # a spatial robot's shoulder-pitch drive has the shoulder's limits
        motors = [(j, spec.actuator(f"{j}_{side}_motor")) for j in ACTUATED_JOINTS]
        pitch = spec.actuator(f"shoulder_pitch_{side}_motor")
        if pitch is not None:
            motors.append(("shoulder", pitch))
        for j, motor in motors:
            if math.isfinite(limits[j][0]):
                motor.ctrllimited = True
                motor.ctrlrange = [-limits[j][0], limits[j][0]]
            else:
                motor.ctrllimited = False
    return limits


def build_robot_for(config: ParkingConfig) -> Robot:
    """:func:`build_robot` for the sections of a run's configuration."""
    return build_robot(
        config.robot, config.scenario, config.physics, actuators=config.actuators, touchdown=config.touchdown
    )


def _ids(model: mujoco.MjModel) -> dict[str, int]:
    ids = {
        "torso": mujoco.mj_name2id(model, _OBJ.mjOBJ_BODY, "torso"),
        "torso_front": mujoco.mj_name2id(model, _OBJ.mjOBJ_SITE, "torso_front"),
    }
    for side in ARMS:
        ids[f"hand_tip_{side}"] = mujoco.mj_name2id(model, _OBJ.mjOBJ_SITE, f"hand_tip_{side}")
        ids[f"hand_{side}"] = _link_bodies(model, side)[2]
        for j in JOINTS:
            jid = mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, f"{j}_{side}")
            ids[f"{j}_{side}_qpos"] = int(model.jnt_qposadr[jid])
            ids[f"{j}_{side}_dof"] = int(model.jnt_dofadr[jid])
        for j in ACTUATED_JOINTS:
            ids[f"{j}_{side}_motor"] = mujoco.mj_name2id(model, _OBJ.mjOBJ_ACTUATOR, f"{j}_{side}_motor")
    for name in contact_actuators():
        ids[name] = mujoco.mj_name2id(model, _OBJ.mjOBJ_ACTUATOR, name)  # -1 in reference mode
    ids.update(torso_ids(model))
    for side in ARMS:  # the spatial robot's second shoulder joint (-1 on a planar robot)
        jid = mujoco.mj_name2id(model, _OBJ.mjOBJ_JOINT, f"shoulder_pitch_{side}")
        ids[f"shoulder_pitch_{side}_qpos"] = int(model.jnt_qposadr[jid]) if jid >= 0 else -1
        ids[f"shoulder_pitch_{side}_dof"] = int(model.jnt_dofadr[jid]) if jid >= 0 else -1
        motor = f"shoulder_pitch_{side}_motor"
        ids[motor] = mujoco.mj_name2id(model, _OBJ.mjOBJ_ACTUATOR, motor)
    return ids
