"""Robot model: geometry, MjSpec variations, kinematics the controller uses, conservation laws."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from robot_edits import long_forearms_heavy_hands

from astropark.config import ParkingConfig, PhysicsConfig, RobotConfig, ScenarioConfig
from astropark.constants import ARMS
from astropark.control import ArmKinematics
from astropark.errors import ParameterError
from astropark.simulation.robot import RobotModelError, build_robot, travel_limit_m


def _robot(scenario=None, robot=None, physics=None):
    return build_robot(
        RobotConfig(**(robot or {})), ScenarioConfig(**(scenario or {})), PhysicsConfig(**(physics or {}))
    )


def _kin(r):
    g = r.geometry
    return ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m)


def test_paper_masses_and_travel_limit():
    r = build_robot()
    assert r.total_mass_kg == pytest.approx(80.0)
    assert r.model.body_mass[r.ids["torso"]] == pytest.approx(67.0)
    assert r.s_max_m == pytest.approx(0.433, abs=5e-4)
    assert _robot(robot={"upper_arm_m": 0.40}).s_max_m > r.s_max_m
    assert travel_limit_m(r.geometry, RobotConfig()) == r.s_max_m
    g = r.geometry
    assert (g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m) == (0.34, 0.33, 0.08, 0.2)
    assert np.allclose(r.model.opt.gravity, 0)


def test_mass_scaling_and_link_lengths_through_mjspec():
    r = _robot({"mass_kg": 100.0}, {"upper_arm_m": 0.36})
    assert r.total_mass_kg == pytest.approx(100.0)
    assert r.model.body_mass[r.ids["torso"]] == pytest.approx(67.0 * 1.25)
    d = mujoco.MjData(r.model)
    d.qpos[:] = r.qpos0
    mujoco.mj_forward(r.model, d)
    for a in ARMS:
        assert d.site_xpos[r.ids[f"hand_tip_{a}"], 0] == pytest.approx(r.wall_x_m, abs=1e-9)


def test_the_wrist_s_spring_and_damper_are_set_through_mjspec():
    built_in = _robot()
    r = _robot(robot={"wrist_stiffness_n_m_per_rad": 80.0, "wrist_damping_n_m_s_per_rad": 4.0})
    for a in ARMS:
        j = built_in.model.joint(f"wrist_{a}")
        assert (built_in.model.jnt_stiffness[j.id], built_in.model.dof_damping[j.dofadr[0]]) == (150.0, 0.5)
        j = r.model.joint(f"wrist_{a}")
        assert (r.model.jnt_stiffness[j.id], r.model.dof_damping[j.dofadr[0]]) == (80.0, 4.0)
    with pytest.raises(ParameterError, match="robot.wrist_damping_n_m_s_per_rad"):
        ParkingConfig().replace({"robot.wrist_damping_n_m_s_per_rad": -1.0})


def test_contact_state_is_a_named_keyframe():
    r = _robot({"v_y_m_s": 0.1, "yaw_rad": 0.05})
    key = r.model.key("contact")
    np.testing.assert_array_equal(key.qpos, r.qpos0)
    np.testing.assert_array_equal(key.qvel, r.qvel0)


def test_catch_initial_state_has_hands_at_rest_on_wall():
    r = _robot({"v_y_m_s": 0.2})
    d = mujoco.MjData(r.model)
    d.qpos[:], d.qvel[:] = r.qpos0, r.qvel0
    mujoco.mj_forward(r.model, d)
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        mujoco.mj_jacSite(r.model, d, jac, None, r.ids[f"hand_tip_{a}"])
        v = jac @ d.qvel
        assert abs(v[0]) < 1e-9  # no normal speed at touchdown


def _state(r, key: str) -> mujoco.MjData:
    d = mujoco.MjData(r.model)
    mujoco.mj_resetDataKeyframe(r.model, d, r.model.key(key).id)
    mujoco.mj_forward(r.model, d)
    mujoco.mj_subtreeVel(r.model, d)
    return d


def test_yaw_rate_in_free_flight_turns_the_robot_rigidly_about_its_centre_of_mass():
    omega = 0.2
    r = _robot({"yaw_rate_rad_s": omega, "v_y_m_s": 0.1})
    d = _state(r, "approach")
    torso = r.ids["torso"]
    np.testing.assert_allclose(d.subtree_linvel[torso, :2], (ScenarioConfig().v_x_m_s, 0.1), atol=1e-12)
    assert d.qvel[r.ids["torso_yaw_dof"]] == omega
    for a in ARMS:  # the arms at rest relative to the torso
        assert all(d.qvel[r.ids[f"{j}_{a}_dof"]] == 0.0 for j in ("shoulder", "elbow", "wrist"))
    # rigid rotation: the tips' velocities differ by omega z x (their separation)
    jac = np.zeros((3, r.model.nv))
    v = {}
    for a in ARMS:
        mujoco.mj_jacSite(r.model, d, jac, None, r.ids[f"hand_tip_{a}"])
        v[a] = jac[:2] @ d.qvel
    sep = d.site_xpos[r.ids["hand_tip_left"], :2] - d.site_xpos[r.ids["hand_tip_right"], :2]
    np.testing.assert_allclose(v["left"] - v["right"], omega * np.array([-sep[1], sep[0]]), atol=1e-12)


def test_yaw_rate_at_catch_keeps_the_hands_at_rest_and_square():
    omega = -0.15
    r = _robot({"yaw_rate_rad_s": omega, "start": "catch"})
    d = _state(r, "contact")
    assert d.qvel[r.ids["torso_yaw_dof"]] == omega
    jac, jacr = np.zeros((3, r.model.nv)), np.zeros((3, r.model.nv))
    for a in ARMS:
        mujoco.mj_jacSite(r.model, d, jac, jacr, r.ids[f"hand_tip_{a}"])
        np.testing.assert_allclose(jac[:2] @ d.qvel, 0.0, atol=1e-12)
        assert abs(float(jacr[2] @ d.qvel)) < 1e-12  # the hand does not turn


def test_yaw_rate_out_of_range_is_refused():
    with pytest.raises(ParameterError, match="yaw_rate_rad_s"):
        ScenarioConfig(yaw_rate_rad_s=3.0)


def test_analytic_jacobian_matches_mujoco():
    r = _robot({"yaw_rad": 0.1})
    d = mujoco.MjData(r.model)
    rng = np.random.default_rng(0)
    d.qpos[:] = r.qpos0 + rng.normal(0, 0.1, r.model.nq)
    mujoco.mj_forward(r.model, d)
    kin = _kin(r)
    yaw = d.qpos[r.ids["torso_yaw_qpos"]]
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        q = tuple(d.qpos[r.ids[f"{j}_{a}_qpos"]] for j in ("shoulder", "elbow", "wrist"))
        mujoco.mj_jacSite(r.model, d, jac, None, r.ids[f"hand_tip_{a}"])
        mj = jac[:2, [r.ids[f"shoulder_{a}_dof"], r.ids[f"elbow_{a}_dof"]]]
        np.testing.assert_allclose(kin.tip_jacobian(yaw, q), mj, atol=1e-12)
        xy = (d.qpos[r.ids["torso_x_qpos"]], d.qpos[r.ids["torso_y_qpos"]])
        np.testing.assert_allclose(kin.tip_world(a, xy, yaw, q), d.site_xpos[r.ids[f"hand_tip_{a}"], :2], atol=1e-12)


def _free_run(scenario: dict, physics: dict, steps: int, damping_off: bool, rk4: bool = False):
    r = _robot(scenario, physics=physics)
    m = r.model
    if rk4:  # free flight with mj_step: RK4 is allowed here (the simulator cannot split it)
        m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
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
    r, out = _free_run({"v_y_m_s": 0.3}, {}, 5000, damping_off=True, rk4=True)
    p = np.array([o[0] for o in out]) * r.total_mass_kg
    assert np.max(np.abs(p - p[0])) <= 1e-9 * np.linalg.norm(p[0])


def test_implicit_damping_momentum_leak_is_small():
    r, out = _free_run({"v_y_m_s": 0.3}, {}, 5000, damping_off=False)
    p = np.array([o[0] for o in out]) * r.total_mass_kg
    assert np.max(np.abs(p - p[0])) <= 1e-4 * np.linalg.norm(p[0])


@pytest.mark.parametrize("integrator", ["euler", "implicitfast"])
def test_energy_drift_shrinks_with_step(integrator):
    drifts = []
    for dt in (2e-4, 5e-5):
        steps = int(0.2 / dt)
        _, out = _free_run(
            {},
            {"timestep_s": dt, "integrator": integrator, "mode": "reference" if integrator == "euler" else "implicit"},
            steps,
            damping_off=True,
        )
        e = np.array([o[1] for o in out])
        drifts.append(np.max(np.abs(e - e[0])) / abs(e[0]))
    assert drifts[1] < drifts[0] / 2
    assert drifts[1] < 1e-2


@pytest.mark.parametrize(
    "changes,match",
    [
        ({"scenario.mass_kg": -80.0}, "scenario.mass_kg"),
        ({"physics.integrator": "leapfrog"}, "physics.integrator"),
        ({"scenario.yaw_rad": 1.0}, "scenario.yaw_rad"),
        ({"physics.timestep_s": 0.0}, "physics.timestep_s"),
    ],
)
def test_bad_robot_config(changes, match):
    with pytest.raises(ParameterError, match=match):
        ParkingConfig().replace(changes)


def test_tip_velocity_matches_mujoco():
    r = _robot({"yaw_rad": 0.1, "v_y_m_s": 0.2})
    d = mujoco.MjData(r.model)
    rng = np.random.default_rng(1)
    d.qpos[:] = r.qpos0 + rng.normal(0, 0.1, r.model.nq)
    d.qvel[:] = rng.normal(0, 1.0, r.model.nv)
    mujoco.mj_forward(r.model, d)
    kin = _kin(r)
    i = r.ids
    jac = np.zeros((3, r.model.nv))
    for a in ARMS:
        q = tuple(d.qpos[i[f"{j}_{a}_qpos"]] for j in ("shoulder", "elbow", "wrist"))
        qd = tuple(d.qvel[i[f"{j}_{a}_dof"]] for j in ("shoulder", "elbow", "wrist"))
        mujoco.mj_jacSite(r.model, d, jac, None, i[f"hand_tip_{a}"])
        v = kin.tip_velocity(
            a,
            (d.qpos[i["torso_x_qpos"]], d.qpos[i["torso_y_qpos"]]),
            (d.qvel[i["torso_x_dof"]], d.qvel[i["torso_y_dof"]]),
            d.qpos[i["torso_yaw_qpos"]],
            d.qvel[i["torso_yaw_dof"]],
            q,
            qd,
        )
        np.testing.assert_allclose(v, (jac @ d.qvel)[:2], atol=1e-12)


def test_missing_names_are_listed(tmp_path):
    src = tmp_path / "src.xml"
    from astropark.simulation.robot import mjcf_path

    text = mjcf_path(RobotConfig()).read_text().replace('name="hand_tip_left"', 'name="tip_l"')
    text = text.replace('name="elbow_right_motor"', 'name="elbow_r_motor"')
    src.write_text(text)
    with pytest.raises(RobotModelError, match="missing: site hand_tip_left, actuator elbow_right_motor"):
        _robot(robot={"mjcf": str(src)})


def test_missing_file_and_unloadable_file(tmp_path):
    with pytest.raises(RobotModelError, match="file not found"):
        _robot(robot={"mjcf": str(tmp_path / "none.xml")})
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(RobotModelError, match="MuJoCo cannot load it"):
        _robot(robot={"mjcf": str(bad)})


def test_sensors_site_and_wall_are_added_where_missing(tmp_path):
    import re

    from astropark.simulation.robot import SENSORS, YAW_SENSORS, mjcf_path

    text = mjcf_path(RobotConfig()).read_text()
    text = re.sub(r"<sensor>.*</sensor>", "", text, flags=re.S)
    text = re.sub(r'<site name="torso_center"[^>]*/>', "", text)
    text = re.sub(r'<geom name="wall_plate"[^>]*/>', "", text)
    src = tmp_path / "bare.xml"
    src.write_text(text)
    r = _robot(robot={"mjcf": str(src)})
    names = {mujoco.mj_id2name(r.model, mujoco.mjtObj.mjOBJ_SENSOR, i) for i in range(r.model.nsensor)}
    assert names == set(SENSORS) | {YAW_SENSORS[False][0]}  # the planar torso's yaw joint sensor
    ref = _robot()
    np.testing.assert_array_equal(r.qpos0, ref.qpos0)
    assert r.s_max_m == ref.s_max_m


EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "robots"


def test_second_robot_geometry_and_travel_limit_come_from_its_file():
    cfg = ParkingConfig.from_file(EXAMPLES / "compact_astronaut.toml")
    r = _robot(
        robot={
            "mjcf": str(EXAMPLES / "compact_astronaut.xml"),
            "initial_elbow_flexion_rad": cfg.robot.initial_elbow_flexion_rad,
        }
    )
    g = r.geometry
    assert (g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m, g.elbow_limit_rad) == (0.32, 0.30, 0.10, 0.22, 2.7)
    reach = lambda f: math.sqrt(0.32**2 + 0.30**2 + 2 * 0.32 * 0.30 * math.cos(f))  # noqa: E731
    assert r.s_max_m == pytest.approx(reach(0.9) - reach(2.7), rel=1e-12)
    assert r.total_mass_kg == pytest.approx(80.0)


@pytest.mark.slow
@pytest.mark.parametrize("start", ["approach", "catch"])
def test_second_robot_parks_b1_within_the_bar(monkeypatch, start):
    """The compact robot, with the built-in robot's palms declared in its own file, parks B.1
    within the bar from free flight with the default drives, and caught at contact with
    unlimited drives (the paper's set-up). With rigid hands it bounced from free flight."""
    from astropark.experiments.parking import run_parking
    from astropark.simulation.robot import build_robot_for

    monkeypatch.chdir(EXAMPLES.parents[1])  # the example's mjcf path is relative to the project
    cfg = ParkingConfig.from_file(EXAMPLES / "compact_astronaut.toml")
    if start == "catch":
        cfg = cfg.replace({"scenario.start": "catch", "actuators.set": "unlimited"})
    assert build_robot_for(cfg).palm.compliant  # read from the robot's file
    res = run_parking(cfg)
    failed = [c for c in res.quality_checks() if not c.passed]
    assert failed == []
    assert res.summary.at_human_case
    assert res.summary.s_max_m == pytest.approx(0.4212, abs=1e-3)


@pytest.mark.slow
def test_a_robot_edited_from_the_built_in_file_parks_b1_within_the_bar(tmp_path):
    """A user's robot made by editing the built-in MJCF through MjSpec (forearms 0.38 m instead
    of 0.33 m, hands of 1 kg instead of 0.5 kg) parks B.1 from free flight within the bar with
    nothing tuned: the touchdown's apparent masses, landing speed and reach come from the file."""
    from astropark.config import RobotConfig
    from astropark.experiments.parking import run_parking
    from astropark.simulation.robot import mjcf_path

    spec = long_forearms_heavy_hands(mujoco.MjSpec.from_file(str(mjcf_path(RobotConfig()))))
    src = tmp_path / "long_forearms.xml"
    src.write_text(spec.to_xml())
    res = run_parking(ParkingConfig().replace({"robot.mjcf": str(src)}))
    assert res.summary.s_max_m > 0.45  # longer forearms fold over more travel
    failed = [c for c in res.quality_checks() if not c.passed]
    assert failed == []


def test_the_braking_energy_is_the_push_capacity_over_the_fold():
    """The drives' braking energy lies between the least and the largest push capacity over the
    fold times s_max (the capacity at contact is the largest), and is unbounded without limits."""
    r = _robot()
    assert math.isfinite(r.braking_energy_j)
    assert 0.3 * r.push_capacity_n * r.s_max_m < r.braking_energy_j < r.push_capacity_n * r.s_max_m
    from astropark.config import ActuatorConfig

    assert math.isinf(build_robot(actuators=ActuatorConfig(set="unlimited")).braking_energy_j)
