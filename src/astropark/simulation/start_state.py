"""The states a run starts from: at contact (the catch) or in free flight (the approach).

Both are computed with the torso at the origin of x and stored in the model as keyframes by
:func:`astropark.simulation.robot.build_robot`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..config import RobotConfig, ScenarioConfig, TouchdownConfig
from ..constants import ACTUATED_JOINTS, ARM_JOINTS, ARMS
from .arm_geometry import ArmGeometry, arm_ik, lateral_room_m, normal_reach
from .torso import attitude_quat, set_torso_yaw

JOINTS = ARM_JOINTS


def reach_room_m(geom: ArmGeometry, robot: RobotConfig, touchdown: TouchdownConfig) -> float:
    """How far ahead of the contact pose the arm can hold its hand tip, m (the elbow flexed by
    ``touchdown.min_elbow_flexion_rad`` at least)."""
    flex_min = min(touchdown.min_elbow_flexion_rad, robot.initial_elbow_flexion_rad)
    return normal_reach(geom, robot.hand_offset_m, flex_min) - normal_reach(
        geom, robot.hand_offset_m, robot.initial_elbow_flexion_rad
    )


def lead_room_m(geom: ArmGeometry, robot: RobotConfig, touchdown: TouchdownConfig, reach_m: float = 0.0) -> float:
    """How far the arms can lead the hands along the wall in the reach-out pose ``reach_m``
    ahead of the contact pose, the elbow flexed by ``touchdown.min_elbow_flexion_rad`` at
    least, m."""
    flex_min = min(touchdown.min_elbow_flexion_rad, robot.initial_elbow_flexion_rad)
    ahead = normal_reach(geom, robot.hand_offset_m, robot.initial_elbow_flexion_rad) + reach_m
    return lateral_room_m(geom, robot.hand_offset_m, flex_min, ahead)


def lateral_lead_m(scenario: ScenarioConfig, touchdown: TouchdownConfig, d_x0_m: float, room_m: float) -> float:
    """The reach-out pose's lateral lead, m (``touchdown.lateral_lead_share``): the hands'
    midpoint moved toward the drift by (v_y / v_x) d_x0, where the centre of mass d_x0 behind
    them would meet the wall, within ``room_m`` (:func:`lead_room_m`)."""
    if scenario.v_x_m_s <= 0.0 or touchdown.lateral_lead_share <= 0.0:
        return 0.0
    full = scenario.v_y_m_s / scenario.v_x_m_s * d_x0_m
    return touchdown.lateral_lead_share * max(-room_m, min(room_m, full))


def approach_decel_max_m_s2(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    qvel: np.ndarray,
    ids: dict[str, int],
    inertia: dict[str, np.ndarray],
    torque_limits_n_m: dict[str, float],
    speed_limits_rad_s: dict[str, float],
    share: float,
) -> float:
    """The draw-back's deceleration budget, m/s^2: ``share`` of the force the drives can give
    at the wrist along the wall normal in the contact pose, over the arm's apparent mass.

    The draw-back drives the fold (torque along the motion), so each drive gives what its
    torque-speed envelope leaves at the joint rate of the catch, ``qvel`` (the rates that hold
    the hands still on the wall): zero if that rate is beyond its no-load speed."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, model.nv))
    budget = math.inf
    for side in ARMS:
        body = ids[f"hand_{side}"]
        mujoco.mj_jac(model, data, jac, None, data.xpos[body], body)
        force = _normal_force_within_limits(jac[0], ids, side, torque_limits_n_m, speed_limits_rad_s, qvel)
        budget = min(budget, share * force / float(inertia[side][0, 0]))
    return budget


def _normal_force_within_limits(
    jac_x: np.ndarray,
    ids: dict[str, int],
    side: str,
    torque_limits_n_m: dict[str, float],
    speed_limits_rad_s: dict[str, float] | None = None,
    qvel: np.ndarray | None = None,
) -> float:
    """The largest force along the wall normal one arm's drives give at a point whose Jacobian
    row along x is ``jac_x``: min over its joints of limit / |dx/dq|, N (inf: unlimited). With
    ``speed_limits_rad_s`` and ``qvel``, each limit is what the torque-speed envelope leaves
    driving at that rate."""
    force = math.inf
    for j in ACTUATED_JOINTS:
        dof = ids[f"{j}_{side}_dof"]
        lever = abs(float(jac_x[dof]))
        limit = torque_limits_n_m.get(f"{j}_{side}", math.inf)
        top = math.inf if speed_limits_rad_s is None else speed_limits_rad_s.get(f"{j}_{side}", math.inf)
        if math.isfinite(top) and qvel is not None:
            limit *= max(0.0, 1.0 - abs(float(qvel[dof])) / top)
        if lever > 0 and math.isfinite(limit):
            force = min(force, limit / lever)
    return force


def contact_state(
    robot: RobotConfig,
    scenario: ScenarioConfig,
    geom: ArmGeometry,
    model: mujoco.MjModel,
    ids: dict[str, int],
    wall_x: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The catch: hand tips on the wall at rest along its normal, the torso at (v_x, v_y)."""
    qpos = np.zeros(model.nq)
    qvel = np.zeros(model.nv)
    set_torso_yaw(qpos, ids, scenario.yaw_rad)
    c, s = math.cos(scenario.yaw_rad), math.sin(scenario.yaw_rad)
    for side, y in (("left", geom.shoulder_y_m), ("right", -geom.shoulder_y_m)):
        shoulder = np.array([-s * y, c * y])
        q = arm_ik(geom, robot.hand_offset_m, side, shoulder, wall_x, scenario.yaw_rad)
        for j, val in zip(JOINTS, q, strict=False):
            qpos[ids[f"{j}_{side}_qpos"]] = val
    omega = scenario.yaw_rate_rad_s
    qvel[ids["torso_x_dof"]] = scenario.v_x_m_s
    qvel[ids["torso_y_dof"]] = scenario.v_y_m_s
    qvel[ids["torso_yaw_dof"]] = omega
    if "torso_z_dof" in ids:  # a spatial robot's vertical drift
        qvel[ids["torso_z_dof"]] = scenario.v_z_m_s
    # Catch: joint rates that hold each hand tip still along the wall normal, and keep the hand
    # square to the wall (wrist rate cancels the others and the torso's turn), while it moves
    # along y with the torso.
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    jac = np.zeros((3, model.nv))
    base = [ids["torso_x_dof"], ids["torso_y_dof"], ids["torso_yaw_dof"]]
    for side in ARMS:
        mujoco.mj_jacSite(model, data, jac, None, ids[f"hand_tip_{side}"])
        cols = [ids[f"shoulder_{side}_dof"], ids[f"elbow_{side}_dof"], ids[f"wrist_{side}_dof"]]
        # with wrist rate = -(q1' + q2') - omega, the tip's velocity is the torso's part minus
        # the wrist column times omega, plus columns q1 - q3 and q2 - q3 times the arm's rates
        a = np.column_stack((jac[:2, cols[0]] - jac[:2, cols[2]], jac[:2, cols[1]] - jac[:2, cols[2]]))
        carried = jac[:2, base] @ qvel[base] - jac[:2, cols[2]] * omega
        target = -carried if robot.catch_tangential else np.array([-carried[0], 0.0])
        qd = np.linalg.solve(a, target)
        qvel[cols[0]], qvel[cols[1]], qvel[cols[2]] = qd[0], qd[1], -(qd[0] + qd[1]) - omega
    return qpos, qvel


def approach_state(
    robot: RobotConfig,
    scenario: ScenarioConfig,
    geom: ArmGeometry,
    model: mujoco.MjModel,
    ids: dict[str, int],
    wall_x: float,
    reach_m: float,
    lead_m: float = 0.0,
    rail_z_m: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Free flight: the reach-out pose (the contact pose of an unyawed torso with the wrists
    ``reach_m`` further ahead and ``lead_m`` along +y, each passive wrist at rest at its spring's
    relaxed angle), turned with the torso by the yaw; the whole robot at
    (v_x, v_y) (its centre of mass) turning at ``scenario.yaw_rate_rad_s``, the nearest hand tip
    ``scenario.approach_gap_m`` from the wall. With ``rail_z_m`` (a spatial robot's rail axis
    height, m) each arm's shoulder pitch is set so that its tip meets the wall at that height
    (:func:`aim_at_rail`)."""
    qpos = np.zeros(model.nq)
    qvel = np.zeros(model.nv)
    for side, y in (("left", geom.shoulder_y_m), ("right", -geom.shoulder_y_m)):
        q = arm_ik(geom, robot.hand_offset_m, side, np.array([0.0, y]), wall_x + reach_m, 0.0, lead_m)
        wrist = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"wrist_{side}")
        q = (q[0], q[1], float(model.qpos_spring[model.jnt_qposadr[wrist]]))
        for j, val in zip(JOINTS, q, strict=False):
            qpos[ids[f"{j}_{side}_qpos"]] = val
    spatial = ids["torso_quat_qpos"] >= 0
    if spatial:  # a free torso may start turned about x and y too
        a = ids["torso_quat_qpos"]
        qpos[a : a + 4] = attitude_quat(scenario.yaw_rad, scenario.pitch_rad, scenario.roll_rad)
    else:
        set_torso_yaw(qpos, ids, scenario.yaw_rad)
    data = mujoco.MjData(model)
    for _ in range(2 if spatial and rail_z_m is not None else 1):
        qpos[ids["torso_x_qpos"]] = 0.0
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        nearest = max(float(data.site_xpos[ids[f"hand_tip_{side}"], 0]) for side in ARMS)
        qpos[ids["torso_x_qpos"]] = wall_x - scenario.approach_gap_m - nearest
        if spatial and rail_z_m is not None:
            aim_at_rail(model, ids, qpos, scenario, wall_x, rail_z_m)
    # the whole robot as one rigid body: its centre of mass at (v_x, v_y), turning at omega, so
    # the torso moves at v_com - omega z x (com - torso)
    omega = scenario.yaw_rate_rad_s
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    torso = model.body("torso").id
    lever = data.subtree_com[torso, :2] - data.xpos[torso, :2]
    if spatial:
        # in 3D: the torso moves at v_com - w x (com - torso), w the world-frame turn rates about
        # x, y and z; a free joint takes its angular velocity in the torso's own frame
        w = np.array([scenario.roll_rate_rad_s, scenario.pitch_rate_rad_s, omega])
        lever3 = data.subtree_com[torso] - data.xpos[torso]
        v = np.array([scenario.v_x_m_s, scenario.v_y_m_s, scenario.v_z_m_s]) - np.cross(w, lever3)
        dof = ids["torso_x_dof"]
        qvel[dof : dof + 3] = v
        qvel[dof + 3 : dof + 6] = data.xmat[torso].reshape(3, 3).T @ w
        return qpos, qvel
    qvel[ids["torso_x_dof"]] = scenario.v_x_m_s + omega * float(lever[1])
    qvel[ids["torso_y_dof"]] = scenario.v_y_m_s - omega * float(lever[0])
    qvel[ids["torso_yaw_dof"]] = omega
    return qpos, qvel


def _inverse_mass(model: mujoco.MjModel, qpos: np.ndarray) -> tuple[mujoco.MjData, np.ndarray]:
    """The state at ``qpos`` (kinematics computed) and its inverse mass matrix."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    m_inv = np.zeros((model.nv, model.nv))
    mujoco.mj_solveM(model, data, m_inv, np.eye(model.nv))
    return data, m_inv


def tip_impact_mass_kg(model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int]) -> dict[str, float]:
    """The mass a force along the wall normal at each hand tip meets at ``qpos``,
    1 / (j_x M^-1 j_x^T), kg: the mass the wall stops at touchdown (everything passive)."""
    data, m_inv = _inverse_mass(model, qpos)
    jac = np.zeros((3, model.nv))
    out = {}
    for side in ARMS:
        mujoco.mj_jacSite(model, data, jac, None, ids[f"hand_tip_{side}"])
        out[side] = 1.0 / float(jac[0] @ m_inv @ jac[0])
    return out


def _wrist_jacobians(
    model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int]
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The inverse mass matrix at ``qpos`` and each arm's wrist-point Jacobian over world
    (x, y), (2, nv)."""
    data, m_inv = _inverse_mass(model, qpos)
    jacobians = {}
    for side in ARMS:
        jac = np.zeros((3, model.nv))
        body = ids[f"hand_{side}"]
        mujoco.mj_jac(model, data, jac, None, data.xpos[body], body)
        jacobians[side] = jac[:2]
    return m_inv, jacobians


def tip_inertia_kg(model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int]) -> dict[str, np.ndarray]:
    """Each arm's apparent mass at its wrist (the hand's joint) at ``qpos``, world (x, y), kg.

    A force F at the wrist point is what the shoulder and elbow give with tau = J_w^T F (J_w
    the wrist point's Jacobian, which the passive wrist does not enter); it accelerates the
    point by J_w M^-1 J_w^T F with the torso free and the other arm passive. The hand, on its
    passive spring, follows: along the wall normal the tip moves with the wrist point.
    """
    m_inv, jacobians = _wrist_jacobians(model, qpos, ids)
    return {side: np.linalg.inv(j @ m_inv @ j.T) for side, j in jacobians.items()}


def relative_tip_inertia_kg(model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int]) -> dict[str, np.ndarray]:
    """Each arm's apparent mass at its wrist point for its motion relative to the torso under
    its own joint torques at ``qpos``, world (x, y), kg: (J_a (M^-1)_aa J_a^T)^-1, J_a the wrist
    point's Jacobian over the arm's shoulder and elbow.

    The torques tau = J_a^T F act between the arm and the torso, so they move the wrist point
    relative to the torso by J_a (M^-1)_aa J_a^T F, the torso's reaction included: the mass for
    a servo that tracks the body's velocity at the wrist. It is lighter than
    :func:`tip_inertia_kg` (about 0.7 of it along the normal and 0.6 along the wall in the
    built-in contact pose).
    """
    m_inv, jacobians = _wrist_jacobians(model, qpos, ids)
    out = {}
    for side, j in jacobians.items():
        cols = [ids[f"{joint}_{side}_dof"] for joint in ("shoulder", "elbow")]
        j_a = j[:, cols]
        out[side] = np.linalg.inv(j_a @ m_inv[np.ix_(cols, cols)] @ j_a.T)
    return out


def push_capacity_n(
    model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int], torque_limits_n_m: dict[str, float]
) -> float:
    """The largest total normal force both hands can push on the wall at ``qpos`` within the
    drives' peak torques, N (per hand min over its joints of limit / |dx_tip/dq|; inf if
    unlimited)."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, model.nv))
    total = 0.0
    for side in ARMS:
        mujoco.mj_jacSite(model, data, jac, None, ids[f"hand_tip_{side}"])
        total += _normal_force_within_limits(jac[0], ids, side, torque_limits_n_m)
    return total


def braking_energy_j(
    model: mujoco.MjModel,
    qpos0: np.ndarray,
    ids: dict[str, int],
    geom: ArmGeometry,
    robot: RobotConfig,
    wall_x: float,
    s_max_m: float,
    torque_limits_n_m: dict[str, float],
    samples: int = 60,
) -> float:
    """The most kinetic energy the drives can take out over the travel limit, J: the push
    capacity (:func:`push_capacity_n`) integrated over the fold, the hands square on the wall at
    their contact points while the torso advances from the contact pose to ``s_max_m``. The
    capacity falls as the elbows flex (their lever on the wall grows), so an arrival with more
    kinetic energy than this cannot be parked within s_max by any force profile (inf: unlimited
    drives)."""
    if not all(math.isfinite(v) for v in torque_limits_n_m.values()):
        return math.inf
    travel = np.linspace(0.0, s_max_m, samples)
    caps = []
    for s in travel:
        q = qpos0.copy()
        q[ids["torso_x_qpos"]] = qpos0[ids["torso_x_qpos"]] + s
        q[ids["torso_y_qpos"]] = 0.0
        set_torso_yaw(q, ids, 0.0)
        for side, y in (("left", geom.shoulder_y_m), ("right", -geom.shoulder_y_m)):
            shoulder = np.array([float(q[ids["torso_x_qpos"]]), y])
            for j, val in zip(JOINTS, arm_ik(geom, robot.hand_offset_m, side, shoulder, wall_x, 0.0), strict=False):
                q[ids[f"{j}_{side}_qpos"]] = val
        caps.append(push_capacity_n(model, q, ids, torque_limits_n_m))
    return float(np.trapezoid(caps, travel))


def hand_lever_m(model: mujoco.MjModel, qpos: np.ndarray, ids: dict[str, int]) -> tuple[float, float]:
    """The hand tips' levers about the robot's centre of mass at ``qpos``, m: how far ahead of
    it they are along the wall normal (their mean), and half their spacing along the wall."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    com = data.subtree_com[ids["torso"]]
    tips = np.array([data.site_xpos[ids[f"hand_tip_{side}"], :2] for side in ARMS])
    return float(tips[:, 0].mean() - com[0]), float(0.5 * abs(tips[0, 1] - tips[1, 1]))


def _rigid_tip_path(model: mujoco.MjModel, data: mujoco.MjData, ids: dict[str, int], scenario: ScenarioConfig):
    """Each hand tip's place at time t of a rigid flight from ``data``'s pose (kinematics and
    centre of mass computed): the centre of mass at the scenario's velocity, the body turning
    about it at its world-frame rates. Returns (tips (2, 3) at t = 0, p(t) for one tip)."""
    com = data.subtree_com[ids["torso"]].copy()
    v = np.array([scenario.v_x_m_s, scenario.v_y_m_s, scenario.v_z_m_s])
    w = np.array([scenario.roll_rate_rad_s, scenario.pitch_rate_rad_s, scenario.yaw_rate_rad_s])
    rate = float(np.linalg.norm(w))
    axis = w / rate if rate > 0.0 else np.zeros(3)

    def at(p0: np.ndarray, t: float) -> np.ndarray:
        r = p0 - com
        a = rate * t  # Rodrigues' rotation of r by a about axis
        r_t = r * math.cos(a) + np.cross(axis, r) * math.sin(a) + axis * (axis @ r) * (1.0 - math.cos(a))
        return com + v * t + r_t

    tips = np.array([data.site_xpos[ids[f"hand_tip_{side}"]] for side in ARMS])
    return tips, at


def _touch_height_m(model, data, ids, qpos, scenario, wall_x: float, arm: int) -> float:
    """Where (z, m) hand ``arm`` (0 left, 1 right) meets the wall's plane in a rigid flight
    from ``qpos``."""
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    tips, at = _rigid_tip_path(model, data, ids, scenario)
    p0 = tips[arm]
    t = max((wall_x - p0[0]) / scenario.v_x_m_s, 0.0)
    for _ in range(4):  # Newton on x(t) = wall_x (the turn bends the path a little)
        dt = 1e-4
        x, x2 = at(p0, t)[0], at(p0, t + dt)[0]
        slope = (x2 - x) / dt
        if slope <= 0.0:
            break
        t = max(t + (wall_x - x) / slope, 0.0)
    return float(at(p0, t)[2])


def aim_at_rail(
    model: mujoco.MjModel,
    ids: dict[str, int],
    qpos: np.ndarray,
    scenario: ScenarioConfig,
    wall_x: float,
    rail_z_m: float,
    tol_m: float = 1e-4,
) -> None:
    """Set each arm's shoulder pitch in ``qpos`` (in place) so that, in a rigid flight at the
    scenario's velocity and turn rates, its hand tip meets the wall's plane at height
    ``rail_z_m`` (Newton's method on the pitch, a few iterations; within ``tol_m``)."""
    data = mujoco.MjData(model)
    for i, side in enumerate(ARMS):
        a = ids[f"shoulder_pitch_{side}_qpos"]
        for _ in range(8):
            z = _touch_height_m(model, data, ids, qpos, scenario, wall_x, i) - rail_z_m
            if abs(z) < tol_m:
                break
            q = qpos[a]
            qpos[a] = q + 1e-4
            slope = (_touch_height_m(model, data, ids, qpos, scenario, wall_x, i) - rail_z_m - z) / 1e-4
            qpos[a] = q if slope == 0.0 else float(np.clip(q - z / slope, -1.0, 1.0))
