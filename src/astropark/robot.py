"""The robot astronaut model: MJCF asset, variations through ``mujoco.MjSpec``, initial pose.

Geometry (engineering choice, spec section 4): upper arm 0.34 m, forearm 0.33 m, hand
0.08 m (a tall adult's proportions), shoulders 0.20 m either side of the torso centre, elbow
flexion limit 150 deg. At contact the hands are square to the wall straight ahead of the
shoulders with the elbows bent by ``initial_elbow_flexion_rad``; the default (0.8767 rad =
50.2 deg) is the angle at which the travel limit computed from this geometry is the paper's
s_max = 0.433 m (:func:`travel_limit_m` computes it for any configuration). Shorter,
average-adult arms (0.31 / 0.29 m) would have to start at 21.5 deg from straight, close to
the singular straight arm, and fold at 19 rad/s at contact; these fold at 7.5 rad/s.

Wrist (engineering choice): a passive spring of 150 N m/rad, relaxed in the contact pose.
The hand is a 0.08 m strut pushed end-on against the wall, which buckles at k / L = 375 N
per hand with the prototype's 30 N m/rad: at 2 m/s the hands then folded, the stiff contact
damper acted on the hand's small rotational inertia and chattered. 150 N m/rad moves the
buckling load to 1.9 kN per hand; the B.1 hand slip is 3.3 mm (1.4 mm at 30 N m/rad).

Touchdown (engineering choice): the robot "catches" the wall like a human. In the last
moments of free flight the arms retract the hands relative to the torso, so that the hand
tips meet the wall at zero normal speed; the simulation starts at that instant, with the
torso moving at v0 (the same definition of v0 as the human's: torso speed at contact) and
arm joint rates that keep the hand tips at rest along the wall normal (J qdot = -v_base).
Without it the hands hit the wall at the robot's speed: a 40 kN, 0.2 ms spike and chatter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources

import mujoco
import numpy as np

from .constants import ARMS, PAPER_HUMAN_V0_M_S
from .errors import ParameterError, checked_replace, require_non_negative, require_positive

ASSET = "robot_astronaut.xml"
#: Mass of the paper's robot as built in the asset, kg.
NOMINAL_MASS_KG = 80.0
NOMINAL_LINKS_M = (0.34, 0.33, 0.08)
INTEGRATORS = {"euler": mujoco.mjtIntegrator.mjINT_EULER, "rk4": mujoco.mjtIntegrator.mjINT_RK4,
               "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}


@dataclass(frozen=True)
class RobotConfig:
    """A variation of the robot and its contact state.

    Attributes:
        mass_kg: total mass, kg; every part is scaled in proportion (spec section 4).
        upper_arm_m, forearm_m, hand_m: link lengths, m.
        initial_elbow_flexion_rad: elbow bend at contact, rad (0 = straight arm).
        elbow_limit_rad: elbow flexion limit, rad.
        v_x_m_s, v_y_m_s: torso velocity at contact, m/s (x toward the wall).
        yaw_rad: torso yaw at contact, rad (counter-clockwise positive).
        timestep_s: physics step, s.
        integrator: ``euler`` (MuJoCo's semi-implicit Euler), ``rk4`` or ``implicitfast``.
        wrist_stiffness_n_m_per_rad: passive wrist spring, N m/rad.
        hand_offset_m: how far outside the shoulder line each hand touches the wall, m.
        catch_tangential: the catch also stops the hands along the wall (they touch without
            sliding); otherwise they touch moving along the wall with the torso.
    """

    mass_kg: float = NOMINAL_MASS_KG
    upper_arm_m: float = NOMINAL_LINKS_M[0]
    forearm_m: float = NOMINAL_LINKS_M[1]
    hand_m: float = NOMINAL_LINKS_M[2]
    initial_elbow_flexion_rad: float = 0.8766502
    elbow_limit_rad: float = 2.618
    v_x_m_s: float = PAPER_HUMAN_V0_M_S
    v_y_m_s: float = 0.0
    yaw_rad: float = 0.0
    timestep_s: float = 1e-5
    integrator: str = "euler"
    wrist_stiffness_n_m_per_rad: float = 150.0
    hand_offset_m: float = 0.0
    catch_tangential: bool = True

    def __post_init__(self) -> None:
        for name in ("mass_kg", "upper_arm_m", "forearm_m", "hand_m", "elbow_limit_rad", "timestep_s", "v_x_m_s"):
            require_positive(name, getattr(self, name))
        require_non_negative("wrist_stiffness_n_m_per_rad", self.wrist_stiffness_n_m_per_rad)
        for name in ("v_y_m_s", "yaw_rad", "initial_elbow_flexion_rad"):
            if not math.isfinite(getattr(self, name)):
                raise ParameterError(f"{name} must be finite, got {getattr(self, name)!r}")
        if not 0 < self.initial_elbow_flexion_rad < self.elbow_limit_rad < math.pi:
            raise ParameterError(
                "need 0 < initial_elbow_flexion_rad < elbow_limit_rad < pi, got "
                f"{self.initial_elbow_flexion_rad!r}, {self.elbow_limit_rad!r}"
            )
        if not math.isfinite(self.hand_offset_m) or not 0 <= self.hand_offset_m < 0.5 * self.upper_arm_m:
            raise ParameterError(f"hand_offset_m must be in [0, {0.5 * self.upper_arm_m:g}) m, got {self.hand_offset_m!r}")
        if abs(self.yaw_rad) > 0.5:
            raise ParameterError(f"yaw_rad must be within +-0.5 rad for the hands to reach the wall, got {self.yaw_rad!r}")
        if self.integrator not in INTEGRATORS:
            raise ParameterError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {self.integrator!r}")

    def replace(self, **changes: float | str | bool) -> "RobotConfig":
        """A copy with some fields changed (validated again)."""
        return checked_replace(self, "robot", **changes)


def _reach(l1: float, l2: float, flexion: float) -> float:
    """Shoulder-to-wrist distance of a 2-link arm with the elbow flexed by ``flexion``."""
    return math.sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * math.cos(flexion))


SHOULDER_Y_M = 0.2
#: Name of the keyframe holding the state at first contact.
CONTACT_KEY = "contact"


def _normal_reach(cfg: RobotConfig, flexion: float) -> float:
    """Shoulder-to-wrist distance along the wall normal, the wrist ``hand_offset_m`` outside."""
    r = _reach(cfg.upper_arm_m, cfg.forearm_m, flexion)
    if r <= cfg.hand_offset_m:
        return 0.0
    return math.sqrt(r * r - cfg.hand_offset_m**2)


def travel_limit_m(cfg: RobotConfig) -> float:
    """Geometric travel limit s_max: torso travel until the elbow reaches its flexion limit.

    The hand stays square to the wall at its contact point, so the wrist is fixed
    ``hand_offset_m`` outside the shoulder line; the torso advances by the loss of the
    shoulder-wrist reach along the normal.
    """
    return _normal_reach(cfg, cfg.initial_elbow_flexion_rad) - _normal_reach(cfg, cfg.elbow_limit_rad)


def _rod_inertia(mass: float, length: float, radius: float) -> list[float]:
    axial = 0.5 * mass * radius * radius
    transverse = mass * (3 * radius * radius + length * length) / 12.0
    return [axial, transverse, transverse]


@dataclass(frozen=True, eq=False)
class Robot:
    """A compiled robot: the MuJoCo model plus the ids the simulator needs, by name."""

    config: RobotConfig
    model: mujoco.MjModel
    wall_x_m: float
    s_max_m: float
    qpos0: np.ndarray
    qvel0: np.ndarray
    ids: dict[str, int] = field(default_factory=dict)

    @property
    def total_mass_kg(self) -> float:
        return float(np.sum(self.model.body_mass[self.ids["torso"]:]))


@lru_cache(maxsize=1)
def _asset_path() -> str:
    ref = resources.files("astropark") / "assets" / ASSET
    with resources.as_file(ref) as p:
        return str(p)


def arm_ik(cfg: RobotConfig, side: str, shoulder_xy: np.ndarray, wall_x: float, yaw: float) -> tuple[float, float, float]:
    """Joint angles (shoulder, elbow, wrist) putting the hand square on the wall, ``hand_offset_m``
    outside the shoulder."""
    l1, l2, l3 = cfg.upper_arm_m, cfg.forearm_m, cfg.hand_m
    out = cfg.hand_offset_m if side == "left" else -cfg.hand_offset_m
    wrist = np.array([wall_x - l3, shoulder_xy[1] + out])
    d = wrist - shoulder_xy
    r = float(np.hypot(*d))
    c = (r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1 < c < 1:
        raise ParameterError(f"{side} hand cannot reach the wall (reach {r:.3f} m)")
    flex = math.acos(c)
    sgn = 1.0 if side == "left" else -1.0  # elbows bend outward
    base = math.atan2(d[1], d[0])
    inner = math.atan2(l2 * math.sin(flex), l1 + l2 * math.cos(flex))
    phi1 = base + sgn * inner  # absolute upper-arm angle
    q1 = phi1 - yaw
    q2 = -sgn * flex
    q3 = -(yaw + q1 + q2)  # hand absolute angle 0: square to the wall
    return q1, q2, q3


def build_robot(cfg: RobotConfig | None = None) -> Robot:
    """Compile the robot for ``cfg`` through ``MjSpec`` and compute its contact pose."""
    cfg = cfg or RobotConfig()
    spec = mujoco.MjSpec.from_file(_asset_path())
    spec.option.timestep = cfg.timestep_s
    spec.option.integrator = INTEGRATORS[cfg.integrator]
    scale = cfg.mass_kg / NOMINAL_MASS_KG
    spec.body("torso").mass *= scale
    spec.body("torso").inertia = [v * scale for v in spec.body("torso").inertia]
    for side in ARMS:
        for part, length, radius in (("upper_arm", cfg.upper_arm_m, 0.04), ("forearm", cfg.forearm_m, 0.035)):
            b = spec.body(f"{part}_{side}")
            b.mass *= scale
            b.ipos = [length / 2, 0, 0]
            b.inertia = _rod_inertia(b.mass, length, radius)
            spec.geom(f"{part}_{side}_geom").fromto = [0, 0, 0, length, 0, 0]
        spec.body(f"forearm_{side}").pos = [cfg.upper_arm_m, 0, 0]
        hand = spec.body(f"hand_{side}")
        hand.pos = [cfg.forearm_m, 0, 0]
        hand.mass *= scale
        hand.ipos = [cfg.hand_m / 2, 0, 0]
        hand.inertia = _rod_inertia(hand.mass, cfg.hand_m, 0.02)
        spec.geom(f"hand_{side}_geom").pos = [cfg.hand_m / 2, 0, 0]
        spec.geom(f"hand_{side}_geom").size = [cfg.hand_m / 2, 0.02, 0.045]
        spec.site(f"hand_tip_{side}").pos = [cfg.hand_m, 0, 0]
        spec.joint(f"wrist_{side}").stiffness = [cfg.wrist_stiffness_n_m_per_rad, 0.0, 0.0]
        lim = cfg.elbow_limit_rad
        spec.joint(f"elbow_{side}").range = [-lim, 0] if side == "left" else [0, lim]
    # Contact pose with the torso at the origin: wall where the hand tips are.
    shoulder_y = SHOULDER_Y_M
    wall_x = _normal_reach(cfg, cfg.initial_elbow_flexion_rad) + cfg.hand_m
    # The passive wrist is relaxed in the contact pose (hand square to the wall): a spring
    # preloaded at contact would push the tip along the wall from the first instant.
    c, s_ = math.cos(cfg.yaw_rad), math.sin(cfg.yaw_rad)
    for side, y in (("left", shoulder_y), ("right", -shoulder_y)):
        q_contact = arm_ik(cfg, side, np.array([-s_ * y, c * y]), wall_x, cfg.yaw_rad)
        spec.joint(f"wrist_{side}").springref = q_contact[2]
    spec.site("wall_surface").pos = [wall_x, 0, 0]
    spec.geom("wall_plate").pos = [wall_x + 0.01, 0, 0]
    model = spec.compile()
    ids = {
        "torso": mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso"),
        "torso_front": mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "torso_front"),
    }
    for side in ARMS:
        ids[f"hand_tip_{side}"] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"hand_tip_{side}")
        ids[f"hand_{side}"] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"hand_{side}")
        for j in ("shoulder", "elbow", "wrist"):
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{j}_{side}")
            ids[f"{j}_{side}_qpos"] = int(model.jnt_qposadr[jid])
            ids[f"{j}_{side}_dof"] = int(model.jnt_dofadr[jid])
    for j in ("torso_x", "torso_y", "torso_yaw"):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        ids[f"{j}_qpos"] = int(model.jnt_qposadr[jid])
        ids[f"{j}_dof"] = int(model.jnt_dofadr[jid])
    qpos0, qvel0 = _contact_state(cfg, model, ids, wall_x)
    # the contact state becomes part of the model, as the keyframe "contact"
    spec.add_key(name=CONTACT_KEY, qpos=qpos0.tolist(), qvel=qvel0.tolist())
    model = spec.compile()
    ids["contact_key"] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, CONTACT_KEY)
    return Robot(cfg, model, wall_x, travel_limit_m(cfg), qpos0, qvel0, ids)


def _contact_state(cfg: RobotConfig, model: mujoco.MjModel, ids: dict[str, int], wall_x: float) -> tuple[np.ndarray, np.ndarray]:
    qpos = np.zeros(model.nq)
    qvel = np.zeros(model.nv)
    qpos[ids["torso_yaw_qpos"]] = cfg.yaw_rad
    c, s = math.cos(cfg.yaw_rad), math.sin(cfg.yaw_rad)
    for side, y in (("left", SHOULDER_Y_M), ("right", -SHOULDER_Y_M)):
        shoulder = np.array([-s * y, c * y])
        q = arm_ik(cfg, side, shoulder, wall_x, cfg.yaw_rad)
        for j, val in zip(("shoulder", "elbow", "wrist"), q):
            qpos[ids[f"{j}_{side}_qpos"]] = val
    qvel[ids["torso_x_dof"]] = cfg.v_x_m_s
    qvel[ids["torso_y_dof"]] = cfg.v_y_m_s
    # Catch: joint rates that hold each hand tip still along the wall normal, and keep the
    # hand square to the wall (wrist rate cancels the others), while it moves along y with the torso.
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    jac = np.zeros((3, model.nv))
    for side in ARMS:
        mujoco.mj_jacSite(model, data, jac, None, ids[f"hand_tip_{side}"])
        cols = [ids[f"shoulder_{side}_dof"], ids[f"elbow_{side}_dof"], ids[f"wrist_{side}_dof"]]
        # with wrist rate = -(q1' + q2'), the tip moves like the wrist: use columns q1 - q3, q2 - q3
        a = np.column_stack((jac[:2, cols[0]] - jac[:2, cols[2]], jac[:2, cols[1]] - jac[:2, cols[2]]))
        target = np.array([-cfg.v_x_m_s, -cfg.v_y_m_s if cfg.catch_tangential else 0.0])
        qd = np.linalg.solve(a, target)
        qvel[cols[0]], qvel[cols[1]], qvel[cols[2]] = qd[0], qd[1], -(qd[0] + qd[1])
    return qpos, qvel
