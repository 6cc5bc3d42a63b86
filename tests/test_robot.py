"""Robot model: geometry, MjSpec variations, kinematics the controller uses, conservation laws."""

from __future__ import annotations


import mujoco
import numpy as np
import pytest

from astropark.controller import ArmKinematics, AttitudeControl, VelocityMapping, TangentialControl
from astropark.errors import ParameterError
from astropark.robot import ARMS, RobotConfig, build_robot, travel_limit_m


def test_paper_masses_and_travel_limit():
    r = build_robot()
    assert r.total_mass_kg == pytest.approx(80.0)
    assert r.model.body_mass[r.ids["torso"]] == pytest.approx(67.0)
    assert r.s_max_m == pytest.approx(0.433, abs=5e-4)
    assert travel_limit_m(RobotConfig(upper_arm_m=0.40)) > r.s_max_m
    assert np.allclose(r.model.opt.gravity, 0)


def test_mass_scaling_and_link_lengths_through_mjspec():
    r = build_robot(RobotConfig(mass_kg=100.0, upper_arm_m=0.36))
    assert r.total_mass_kg == pytest.approx(100.0)
    assert r.model.body_mass[r.ids["torso"]] == pytest.approx(67.0 * 1.25)
    d = mujoco.MjData(r.model)
    d.qpos[:] = r.qpos0
    mujoco.mj_forward(r.model, d)
    for a in ARMS:
        assert d.site_xpos[r.ids[f"hand_tip_{a}"], 0] == pytest.approx(r.wall_x_m, abs=1e-9)


def test_contact_state_is_a_named_keyframe():
    r = build_robot(RobotConfig(v_y_m_s=0.1, yaw_rad=0.05))
    key = r.model.key("contact")
    np.testing.assert_array_equal(key.qpos, r.qpos0)
    np.testing.assert_array_equal(key.qvel, r.qvel0)


def test_catch_initial_state_has_hands_at_rest_on_wall():
    r = build_robot(RobotConfig(v_y_m_s=0.2))
    d = mujoco.MjData(r.model)
    d.qpos[:], d.qvel[:] = r.qpos0, r.qvel0
    mujoco.mj_forward(r.model, d)
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        mujoco.mj_jacSite(r.model, d, jac, None, r.ids[f"hand_tip_{a}"])
        v = jac @ d.qvel
        assert abs(v[0]) < 1e-9  # no normal speed at touchdown


def test_analytic_jacobian_matches_mujoco():
    cfg = RobotConfig(yaw_rad=0.1)
    r = build_robot(cfg)
    d = mujoco.MjData(r.model)
    rng = np.random.default_rng(0)
    d.qpos[:] = r.qpos0 + rng.normal(0, 0.1, r.model.nq)
    mujoco.mj_forward(r.model, d)
    kin = ArmKinematics(cfg.upper_arm_m, cfg.forearm_m, cfg.hand_m)
    yaw = d.qpos[r.ids["torso_yaw_qpos"]]
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        q = tuple(d.qpos[r.ids[f"{j}_{a}_qpos"]] for j in ("shoulder", "elbow", "wrist"))
        mujoco.mj_jacSite(r.model, d, jac, None, r.ids[f"hand_tip_{a}"])
        mj = jac[:2, [r.ids[f"shoulder_{a}_dof"], r.ids[f"elbow_{a}_dof"]]]
        np.testing.assert_allclose(kin.tip_jacobian(yaw, q), mj, atol=1e-12)
        xy = (d.qpos[r.ids["torso_x_qpos"]], d.qpos[r.ids["torso_y_qpos"]])
        np.testing.assert_allclose(kin.tip_world(a, xy, yaw, q), d.site_xpos[r.ids[f"hand_tip_{a}"], :2], atol=1e-12)


def test_jt_f_hand_computed_case():
    """Straight arm along x at zero yaw: a force F_x gives no torque, F_y gives lever-arm torques."""
    kin = ArmKinematics(0.3, 0.3, 0.1)
    j = kin.tip_jacobian(0.0, (0.0, 0.0, 0.0))
    tau = j.T @ np.array([100.0, 10.0])
    np.testing.assert_allclose(tau, [10.0 * 0.7, 10.0 * 0.4], atol=1e-12)


def test_attitude_sign_reduces_rotation():
    """CCW yaw: the right hand (y < 0) pushes harder; the wall's reaction there turns the torso CW."""
    split = AttitudeControl(1000.0, 0.0).split(200.0, 0.05, 0.0)
    assert split["right"] > split["left"] and split["left"] + split["right"] == pytest.approx(200.0)
    # moment about the torso of the wall's reactions (-f x at y = +-0.2): negative = clockwise
    moment = 0.2 * (-split["left"]) * -1 + (-0.2) * (-split["right"]) * -1
    assert moment < 0


def test_tangential_force_direction_ratio_and_caps():
    tc = TangentialControl(k_f_max=0.5)
    assert tc.force_y(100.0, 1.0, 0.2) == pytest.approx(20.0)  # k_f = v_y / v_x
    assert tc.force_y(100.0, 1.0, -0.2) == pytest.approx(-20.0)  # the reaction opposes v_y
    assert tc.force_y(100.0, 1.0, 0.9) == pytest.approx(50.0)  # capped below mu_k
    assert tc.force_y(100.0, 1.0, 0.9, budget=0.25) == pytest.approx(25.0)  # yaw-moment budget
    assert tc.force_y(100.0, 0.0, 0.0) == 0.0


def test_attitude_feedforward_cancels_friction_moment():
    """Moment of the wall's reactions about the torso centre is zero with the feedforward."""
    d_x, d_y, f_x, f_y = 0.75, 0.2, 200.0, 40.0
    split = AttitudeControl(0.0, 0.0).split(f_x, 0.0, 0.0, -d_x * f_y, d_y)
    moment = d_y * split["left"] - d_y * split["right"] - d_x * f_y
    assert moment == pytest.approx(0.0, abs=1e-9)
    assert split["left"] > split["right"]  # moving +y: the left hand pushes harder (Fig. 24)


def test_velocity_mapping_sign_and_no_windup():
    vm = VelocityMapping(k_p_s_per_m=20.0, k_d_s_per_m=0.0, lambda_max=2.0)
    assert vm.update(1.02, 1.0) == pytest.approx(1.4)  # faster than expected -> lambda grows
    assert vm.update(0.98, 1.0) == pytest.approx(0.6)  # slower -> shrinks
    assert vm.update(1.1, 1.0) == pytest.approx(2.0)  # clamped at lambda_max
    for _ in range(100):
        vm.update(2.0, 1.0)  # long saturation
    assert vm.update(1.0, 1.0) == pytest.approx(1.0)  # back on track: no wound-up offset


def test_velocity_mapping_defaults_are_the_papers_and_start_resets():
    vm = VelocityMapping()
    assert (vm.k_p_s_per_m, vm.k_d_s_per_m) == (20.0, 0.01)
    vm.start(0.95, 1.0)  # the reference profile is scaled to the velocity at the start
    assert vm.update(0.95, 1.0) == pytest.approx(1.0)
    assert vm.update(0.96, 1.0) == pytest.approx(1.0 + 20 * 0.01 + 0.01 * 0.01)
    vm.start(0.95, 1.0)
    assert vm.update(0.02, 0.0) == pytest.approx(1.0 + 20 * 0.02 + 0.01 * 0.02)  # lagging at the end: brake


def _free_run(cfg: RobotConfig, steps: int, damping_off: bool):
    r = build_robot(cfg)
    m = r.model
    if damping_off:
        m.dof_damping[:] = 0.0
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = r.qpos0, r.qvel0
    mujoco.mj_forward(m, d)
    out = []
    for _ in range(steps):
        mujoco.mj_step(m, d)
        mujoco.mj_subtreeVel(m, d)
        out.append((d.subtree_linvel[r.ids["torso"]].copy(), float(d.energy.sum())))
    return r, out


def test_linear_momentum_conserved_without_contact():
    """Free robot (no contact, no control, no joint damping), RK4: momentum conserved to 1e-9.

    The simulator's semi-implicit Euler conserves momentum only to O(h) in generalized
    coordinates (a few 1e-6 relative over 0.05 s); that bound is the next test.
    """
    r, out = _free_run(RobotConfig(v_y_m_s=0.3, integrator="rk4"), 5000, damping_off=True)
    p = np.array([o[0] for o in out]) * r.total_mass_kg
    assert np.max(np.abs(p - p[0])) <= 1e-9 * np.linalg.norm(p[0])


def test_implicit_damping_momentum_leak_is_small():
    r, out = _free_run(RobotConfig(v_y_m_s=0.3), 5000, damping_off=False)
    p = np.array([o[0] for o in out]) * r.total_mass_kg
    assert np.max(np.abs(p - p[0])) <= 1e-4 * np.linalg.norm(p[0])


@pytest.mark.parametrize("integrator", ["euler", "implicitfast"])
def test_energy_drift_shrinks_with_step(integrator):
    drifts = []
    for dt in (2e-4, 5e-5):
        steps = int(0.2 / dt)
        _, out = _free_run(RobotConfig(timestep_s=dt, integrator=integrator), steps, damping_off=True)
        e = np.array([o[1] for o in out])
        drifts.append(np.max(np.abs(e - e[0])) / abs(e[0]))
    assert drifts[1] < drifts[0] / 2
    assert drifts[1] < 1e-2


@pytest.mark.parametrize("kwargs,match", [({"mass_kg": -80.0}, "mass_kg"), ({"integrator": "leapfrog"}, "integrator"),
                                          ({"yaw_rad": 1.0}, "yaw_rad"), ({"timestep_s": 0.0}, "timestep_s")])
def test_bad_robot_config(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        RobotConfig(**kwargs)


def test_tip_velocity_matches_mujoco():
    cfg = RobotConfig(yaw_rad=0.1, v_y_m_s=0.2)
    r = build_robot(cfg)
    d = mujoco.MjData(r.model)
    rng = np.random.default_rng(1)
    d.qpos[:] = r.qpos0 + rng.normal(0, 0.1, r.model.nq)
    d.qvel[:] = rng.normal(0, 1.0, r.model.nv)
    mujoco.mj_forward(r.model, d)
    kin = ArmKinematics(cfg.upper_arm_m, cfg.forearm_m, cfg.hand_m)
    i = r.ids
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        q = tuple(d.qpos[i[f"{j}_{a}_qpos"]] for j in ("shoulder", "elbow", "wrist"))
        qd = tuple(d.qvel[i[f"{j}_{a}_dof"]] for j in ("shoulder", "elbow", "wrist"))
        mujoco.mj_jacSite(r.model, d, jac, None, i[f"hand_tip_{a}"])
        v = kin.tip_velocity(a, (d.qpos[i["torso_x_qpos"]], d.qpos[i["torso_y_qpos"]]),
                             (d.qvel[i["torso_x_dof"]], d.qvel[i["torso_y_dof"]]), d.qpos[i["torso_yaw_qpos"]],
                             d.qvel[i["torso_yaw_dof"]], q, qd)
        np.testing.assert_allclose(v, (jac @ d.qvel)[:2], atol=1e-12)
