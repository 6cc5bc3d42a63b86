"""The spatial robot (``robot.model = "spatial"``): the planar robot's masses and lengths, the
planar robot's motion in the plane, and the conservation laws of a free-floating body."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from robot_edits import long_forearms_heavy_hands

from astropark import ParkingConfig
from astropark.errors import ParameterError
from astropark.simulation import build_robot_for
from astropark.simulation.robot import RobotModelError

ASSETS = Path(__file__).resolve().parents[2] / "src" / "astropark" / "simulation" / "assets"
PLANAR_ASSET, SPATIAL_ASSET = ASSETS / "robot_astronaut.xml", ASSETS / "spatial_astronaut.xml"
ARMS = ("left", "right")
DRIVEN = ("shoulder_pitch", "shoulder", "elbow")
SPATIAL = {"robot.model": "spatial"}


def _asset(path: Path, timestep_s: float, integrator: int) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(path))
    spec.option.timestep = timestep_s
    spec.option.integrator = integrator
    return spec.compile()


def _spatial(timestep_s: float = 1e-4, mass_kg: float = 80.0) -> mujoco.MjModel:
    cfg = ParkingConfig().replace({**SPATIAL, "physics.timestep_s": timestep_s, "scenario.mass_kg": mass_kg})
    return build_robot_for(cfg).model


def _momentum(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """The robot's linear momentum and its angular momentum about its centre of mass (world)."""
    mujoco.mj_subtreeVel(model, data)
    torso = model.body("torso").id
    return model.body_subtreemass[torso] * data.subtree_linvel[torso].copy(), data.subtree_angmom[torso].copy()


def test_masses_and_lengths_are_the_planar_robots():
    spatial, planar = build_robot_for(ParkingConfig().replace(SPATIAL)).model, build_robot_for(ParkingConfig()).model
    for name in ("torso", *(f"{b}_{a}" for a in ARMS for b in ("upper_arm", "forearm", "hand"))):
        s, p = spatial.body(name), planar.body(name)
        assert s.mass[0] == pytest.approx(p.mass[0], rel=1e-12), name
        np.testing.assert_allclose(s.inertia, p.inertia, rtol=1e-12, err_msg=name)
        np.testing.assert_array_equal(s.pos, p.pos, err_msg=name)
    for a in ARMS:
        np.testing.assert_array_equal(spatial.site(f"hand_tip_{a}").pos, planar.site(f"hand_tip_{a}").pos)
    assert float(np.sum(_spatial(mass_kg=60.0).body_mass)) == pytest.approx(60.0)


def _torques(t: float) -> dict[str, float]:
    """A smooth, uneven torque program on the planar joints, N m."""
    return {
        "shoulder_left": 3.0 * np.sin(7.0 * t),
        "elbow_left": -2.0 * np.cos(5.0 * t),
        "shoulder_right": 1.5 * np.sin(11.0 * t + 0.3),
        "elbow_right": 2.5 * np.sin(3.0 * t),
    }


def test_in_the_plane_it_moves_as_the_planar_robot():
    """The two assets from the same start (drifting and turning in the plane) under the same
    torques on the planar joints: the spatial robot's torso and arms follow the planar robot's,
    and nothing leaves the plane."""
    h, steps = 1e-4, 5000
    integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    ms, mp = _asset(SPATIAL_ASSET, h, integrator), _asset(PLANAR_ASSET, h, integrator)
    ds, dp = mujoco.MjData(ms), mujoco.MjData(mp)
    v, omega = (1.07, 0.2), 0.15
    dp.qvel[mp.joint("torso_x").dofadr[0]], dp.qvel[mp.joint("torso_y").dofadr[0]] = v
    dp.qvel[mp.joint("torso_yaw").dofadr[0]] = omega
    free_q, free_v = ms.joint("torso_free").qposadr[0], ms.joint("torso_free").dofadr[0]
    ds.qvel[free_v : free_v + 2] = v
    ds.qvel[free_v + 5] = omega  # about the torso's z axis (a free joint's rotation is in its own frame)
    for a in ARMS:
        for j, q in (("shoulder", 0.3), ("elbow", -0.6 if a == "left" else 0.6), ("wrist", 0.2)):
            dp.qpos[mp.joint(f"{j}_{a}").qposadr[0]] = ds.qpos[ms.joint(f"{j}_{a}").qposadr[0]] = q
    for k in range(steps):
        for name, value in _torques(k * h).items():
            dp.ctrl[mp.actuator(f"{name}_motor").id] = ds.ctrl[ms.actuator(f"{name}_motor").id] = value
        mujoco.mj_step(mp, dp)
        mujoco.mj_step(ms, ds)
    w, x, y, z = ds.qpos[free_q + 3 : free_q + 7]
    assert abs(x) < 1e-12 and abs(y) < 1e-12  # no roll or pitch
    assert abs(ds.qpos[free_q + 2]) < 1e-12  # no vertical motion
    np.testing.assert_allclose(ds.qpos[free_q : free_q + 2], dp.qpos[:2], atol=1e-9)
    assert 2.0 * np.arctan2(z, w) == pytest.approx(dp.qpos[mp.joint("torso_yaw").qposadr[0]], abs=1e-9)
    for a in ARMS:
        assert abs(ds.qpos[ms.joint(f"shoulder_pitch_{a}").qposadr[0]]) < 1e-12
        for j in ("shoulder", "elbow", "wrist"):
            assert ds.qpos[ms.joint(f"{j}_{a}").qposadr[0]] == pytest.approx(
                dp.qpos[mp.joint(f"{j}_{a}").qposadr[0]], abs=1e-9
            )


def _spin_up(model: mujoco.MjModel, steps: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Drive every motor (the shoulders' pitch too, so the robot moves in 3D), free-floating
    with no contact; the momentum after each step."""
    d = mujoco.MjData(model)
    free = model.joint("torso_free").dofadr[0]
    d.qvel[free : free + 6] = (1.0, 0.3, -0.2, 0.1, -0.05, 0.2)
    for a in ARMS:  # elbows flexed, away from their limits (a limit is a constraint, not a torque)
        d.qpos[model.joint(f"elbow_{a}").qposadr[0]] = -0.8 if a == "left" else 0.8
        wrist = model.joint(f"wrist_{a}").qposadr[0]
        d.qpos[wrist] = model.qpos_spring[wrist]  # relaxed: its stiff spring is not set ringing
    motors = [model.actuator(f"{j}_{a}_motor").id for a in ARMS for j in DRIVEN]
    out = []
    h = model.opt.timestep
    for k in range(steps):
        for i, motor in enumerate(motors):
            d.ctrl[motor] = 4.0 * np.sin((3.0 + i) * k * h + i)
        mujoco.mj_step(model, d)
        out.append(_momentum(model, d))
    return out


def test_internal_torques_conserve_linear_and_angular_momentum():
    """Driven in 3D with no contact (the hand-contact actuators idle), by RK4, whose error is
    far below the tolerances."""
    model = _spatial(1e-4)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    history = _spin_up(model, 4000)
    p0, l0 = history[0]
    assert np.linalg.norm(p0) > 50.0 and np.linalg.norm(l0) > 0.5  # a real drift and spin
    for p, ang in history:
        np.testing.assert_allclose(p, p0, rtol=0, atol=1e-9 * np.linalg.norm(p0))
        np.testing.assert_allclose(ang, l0, rtol=0, atol=1e-7 * np.linalg.norm(l0))


def test_momentum_error_of_the_default_integrator_converges_with_the_step():
    """implicitfast (the default physics' integrator) keeps the momentum to first order."""
    errors = []
    for h in (2e-4, 1e-4, 5e-5):
        history = _spin_up(_spatial(h), int(round(0.4 / h)))
        p0, l0 = history[0]
        errors.append(max(np.linalg.norm(p - p0) + np.linalg.norm(ang - l0) for p, ang in history))
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] > 1.6  # first order


def test_energy_is_conserved_without_damping():
    """No drive, no joint damping, the wrists' springs only: kinetic plus spring energy is
    constant, to the integrator's error, which falls with the step."""
    drift = []
    for h in (2e-4, 1e-4):
        spec = mujoco.MjSpec.from_file(str(SPATIAL_ASSET))
        for j in spec.joints:
            j.damping = [0.0] * len(j.damping)
        spec.option.timestep = h
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
        spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
        m = spec.compile()
        d = mujoco.MjData(m)
        d.qvel[:6] = (0.5, 0.1, 0.0, 0.2, -0.1, 0.3)
        for a in ARMS:  # elbows flexed, away from their limits (a limit is a constraint)
            d.qpos[m.joint(f"elbow_{a}").qposadr[0]] = -0.8 if a == "left" else 0.8
            d.qvel[m.joint(f"shoulder_{a}").dofadr[0]] = 1.0
            d.qvel[m.joint(f"shoulder_pitch_{a}").dofadr[0]] = -0.5
            d.qvel[m.joint(f"wrist_{a}").dofadr[0]] = 2.0
        mujoco.mj_forward(m, d)
        e0 = float(d.energy.sum())
        worst = 0.0
        for _ in range(int(round(0.5 / h))):
            mujoco.mj_step(m, d)
            worst = max(worst, abs(float(d.energy.sum()) - e0))
        drift.append(worst / e0)
    assert drift[1] < 1e-8
    assert drift[0] > drift[1]


@pytest.fixture(scope="module")
def b1_both():
    from astropark.experiments.parking import run_parking

    return run_parking(ParkingConfig()), run_parking(ParkingConfig().replace(SPATIAL))


@pytest.mark.slow
def test_the_spatial_robot_parks_b1_as_the_planar_robot(b1_both):
    """The plane as an oracle: B.1 from free flight, the same controller and contact law. The
    one difference is numerical: past the stiction speed the spatial friction is stepped with
    its secant (implicit; a grip's load would make it chatter explicit) where the planar law
    leaves it explicit. It shows while the landing hands slide, 24-40 ms after the first touch:
    1e-5 of the peak force, 1.3e-5 m of the torso's travel and 1.0 N of the left pad's force
    here (1.2e-6 m and 0.3 N without the landing's dampers)."""
    planar, spatial = b1_both
    assert planar.summary.outcome.parked and spatial.summary.outcome.parked
    p, s = planar.summary.robot, spatial.summary.robot
    for name in ("peak_force_n", "stabilization_time_s", "parking_distance_m"):
        assert getattr(s, name) == pytest.approx(getattr(p, name), rel=1e-4), name
    assert spatial.summary.gamma == pytest.approx(planar.summary.gamma, rel=1e-4)
    a, b = planar.trajectory, spatial.trajectory
    assert len(a) == len(b)
    np.testing.assert_allclose(b["torso_x_m"], a["torso_x_m"], rtol=0, atol=2.5e-5)  # of 0.34 m
    np.testing.assert_allclose(b["fn_left_n"], a["fn_left_n"], rtol=0, atol=2.0)  # of a 233 N peak


def test_the_robot_kind_must_match_its_mjcf():
    with pytest.raises(RobotModelError, match="robot.model = 'planar'"):
        build_robot_for(ParkingConfig().replace({**SPATIAL, "robot.mjcf": str(PLANAR_ASSET)}))
    with pytest.raises(RobotModelError, match="robot.model = 'spatial'"):
        build_robot_for(ParkingConfig().replace({"robot.mjcf": str(SPATIAL_ASSET)}))


def test_the_spatial_robot_may_arrive_turned_from_free_flight_but_is_caught_level():
    ParkingConfig().replace({**SPATIAL, "scenario.v_z_m_s": 0.3, "scenario.roll_rad": 0.05})
    with pytest.raises(ParameterError, match="scenario.roll_rad must be 0 for a catch"):
        ParkingConfig().replace({**SPATIAL, "scenario.roll_rad": 0.05, "scenario.start": "catch"})
    with pytest.raises(ParameterError, match="scenario.v_z_m_s must be 0 for a planar robot"):
        ParkingConfig().replace({"scenario.v_z_m_s": 0.3})


def test_a_turned_arrival_starts_with_its_attitude_and_the_whole_robot_at_its_velocity():
    """Free flight turned about all three axes and turning about all three: the torso's Euler
    angles are the scenario's, the centre of mass moves at (v_x, v_y, v_z) and the robot turns
    rigidly at the scenario's rates (world frame)."""
    from astropark.simulation.torso import roll_pitch_rad, torso_yaw_rad

    turned = {"scenario.roll_rad": 0.05, "scenario.pitch_rad": -0.04, "scenario.yaw_rad": 0.03}
    rates = {"scenario.roll_rate_rad_s": 0.1, "scenario.pitch_rate_rad_s": -0.1, "scenario.yaw_rate_rad_s": 0.05}
    cfg = ParkingConfig().replace({**SPATIAL, **turned, **rates, "scenario.v_y_m_s": 0.1, "scenario.v_z_m_s": 0.3})
    robot = build_robot_for(cfg)
    m, ids = robot.model, robot.ids
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, ids["approach_key"])
    mujoco.mj_forward(m, d)
    assert torso_yaw_rad(d.qpos, ids) == pytest.approx(0.03, abs=1e-12)
    assert roll_pitch_rad(d.qpos, ids) == pytest.approx((0.05, -0.04), abs=1e-12)
    mujoco.mj_subtreeVel(m, d)
    torso = m.body("torso").id
    np.testing.assert_allclose(d.subtree_linvel[torso], (cfg.scenario.v_x_m_s, 0.1, 0.3), atol=1e-12)
    world_rates = d.xmat[torso].reshape(3, 3) @ d.qvel[ids["torso_x_dof"] + 3 : ids["torso_x_dof"] + 6]
    np.testing.assert_allclose(world_rates, (0.1, -0.1, 0.05), atol=1e-12)
    assert not d.qvel[ids["torso_x_dof"] + 6 :].any()  # the arms move with the torso


@pytest.mark.slow
def test_without_a_grasp_a_vertical_drift_pitches_the_robot_off_the_wall():
    """The paper's claim for 3D: the hands' friction can take out a vertical drift as it does a
    lateral one, but its moment about the centre of mass (the hands d_x ahead of it) turns the
    body in pitch, and two hands pressing on a flat wall at one height have no lever to cancel
    it. B.1 with v_z = 0.3 m/s: the robot pitches past 30 deg (and, run long enough, a hand
    comes off); it does not park. (A grasp's torsion about a horizontal rail is that moment.)"""
    from astropark.experiments.parking import run_parking

    res = run_parking(ParkingConfig().replace({**SPATIAL, "scenario.v_z_m_s": 0.3}))
    s = res.summary
    assert not s.outcome.parked
    assert s.final_pitch_deg > 30.0 and abs(s.final_roll_deg) < 1e-6  # it turns about y only
    t = res.trajectory
    # the hands did carry vertical friction: the torso's vertical speed fell while they held
    k = int(np.argmax((t["fn_left_n"] > 0).to_numpy()))
    assert t["torso_vz_m_s"].iloc[k : k + 150].min() < 0.29
    assert abs(t["torso_pitch_rad"].iloc[k]) < 1e-3  # level when it landed


@pytest.mark.slow
def test_a_spatial_robot_edited_from_the_built_in_file_parks_b1_within_the_bar(tmp_path):
    """A second 3D robot: the built-in spatial MJCF edited through MjSpec (forearms 0.38 m, hands
    of 1 kg) parks B.1 from free flight within the quality bar, with nothing tuned."""
    from astropark.experiments.parking import run_parking

    spec = long_forearms_heavy_hands(mujoco.MjSpec.from_file(str(SPATIAL_ASSET)))
    src = tmp_path / "long_forearms_spatial.xml"
    src.write_text(spec.to_xml())
    res = run_parking(ParkingConfig().replace({**SPATIAL, "robot.mjcf": str(src)}))
    assert res.summary.outcome.parked
    assert [c for c in res.quality_checks() if not c.passed] == []
    assert res.summary.s_max_m > 0.45


def test_a_grip_ramps_its_squeeze_and_holds_torsion_within_its_bound():
    from astropark.simulation.grasp import GripSettings

    robot = build_robot_for(ParkingConfig().replace(SPATIAL))
    m, ids = robot.model, robot.ids
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    settings = GripSettings(200.0, 0.05, 500.0, 0.0, 0.8, 0.017)
    grasp = settings.build(m, d, (ids["hand_left"], ids["hand_right"]))
    forces = np.array([50.0, 0.0])
    grasp.update(0.0, {}, forces)  # no hand has landed: open
    assert not grasp.squeeze_n.any() and not d.xfrc_applied.any()
    grasp.update(0.025, {"left": 0.0}, forces)  # half-way closed, at the pose of the grasp
    assert grasp.squeeze_n[0] == pytest.approx(100.0) and grasp.squeeze_n[1] == 0.0
    assert grasp.torsion_n_m[0] == 0.0
    # the hand turns 0.1 rad about y (its arm pitched): the spring asks 50 N m, the grip holds
    # mu_s (f_n + 2 G) R = 0.8 (50 + 400) 0.017 = 6.12 N m, and slips the rest
    d.qpos[ids["shoulder_pitch_left_qpos"]] = 0.1
    mujoco.mj_kinematics(m, d)
    grasp.update(0.05, {"left": 0.0}, forces)
    cap = 0.8 * (50.0 + 400.0) * 0.017
    assert grasp.squeeze_n[0] == pytest.approx(200.0)
    assert grasp.torsion_n_m[0] == pytest.approx(-cap)
    assert d.xfrc_applied[ids["hand_left"], 4] == pytest.approx(-cap)
    assert grasp.slip_rad["left"] == pytest.approx(0.1 - cap / 500.0, rel=1e-6)
    summary = grasp.summary()
    assert summary["left"]["gripped"] and not summary["right"]["gripped"]
    assert summary["left"]["max_grip_force_n"] == 200.0


@pytest.mark.slow
def test_a_grip_stops_a_vertical_drift_level_by_turning_the_arms_on_the_rail():
    """B.1 with v_z = 0.3 m/s and the default grip parks within the quality bar, the torso level:
    the shoulder-pitch drives hold the torso, the arms turn on the rail, and the grips' torsion
    (at its bound mu_s (f_n + 2 G) R, slipping) takes out the body's angular momentum about the
    rail. No force at the rail has a moment about its axis, so that momentum, m v_z times the
    centre of mass's distance from the rail, sets a floor on the stopping time: it cannot come
    before H / (2 torsion bound), whatever the controller does. The expected model's record
    (1.2 s) is too short for it; the record's automatic length follows that bound."""
    from astropark.experiments.parking import run_parking

    drift = {**SPATIAL, "scenario.v_z_m_s": 0.3, "controller.grasp": "grip"}
    cfg = ParkingConfig().replace(drift)
    grip, radius = cfg.controller.grip_force_n, 0.5 * cfg.scenario.rail_diameter_m
    res = run_parking(cfg)
    assert res.simulation.column("time_s")[-1] > 3.0  # the automatic record: twice the floor below, + 0.5 s
    s = res.summary
    assert s.outcome.parked and s.outcome.bar_passed, s.outcome.verdict()
    assert abs(s.final_pitch_deg) < 0.1 and abs(s.final_roll_deg) < 0.1 and abs(s.final_vz_m_s) < 0.01
    assert s.grasp is not None
    for g in s.grasp.values():
        assert g["gripped"] and g["max_grip_force_n"] == grip and g["torsion_slip_rad"] > 0.1
        assert not g["missed_rail"] and not g["slid_off_rail"]
        assert 0.0 < g["max_pull_n"] <= grip  # the arms swinging out were held within the grip
        # the bound at the largest load a hand carried (mu_s: the contact's)
        bound = cfg.contact.mu_s * (s.robot.peak_force_n + 2.0 * grip) * radius
        assert g["max_torsion_n_m"] <= bound + 1e-9
    t = res.trajectory
    q_pitch = t["q_shoulder_pitch_left_rad"].to_numpy()
    assert q_pitch[-1] > np.radians(20.0)  # the arms ended turned up on the rail
    assert np.abs(t["torso_pitch_rad"].to_numpy()).max() < np.radians(1.0)  # the torso stayed level
    # the floor on the stop: H about the rail over both grips' largest torsion
    k = int(np.argmax((t["fn_left_n"] > 0).to_numpy()))
    lever_m = float(res.simulation.meta["wall_x_m"]) - float(t["torso_x_m"].iloc[k])  # rail to torso
    h0 = 80.0 * 0.3 * lever_m
    floor_s = h0 / (2.0 * max(g["max_torsion_n_m"] for g in s.grasp.values()))
    vz = t["torso_vz_m_s"].to_numpy()
    time_s = t["time_s"].to_numpy()
    stopped = time_s[int(np.argmax(vz < 0.01))] - time_s[k]
    assert floor_s < stopped < 2.0 * floor_s + 0.5
    # the expected model's own record ends before the drift is out: not parked then
    short = run_parking(ParkingConfig().replace({**drift, "scenario.duration_s": 1.2})).summary
    assert not short.outcome.parked and abs(short.final_vz_m_s) > 0.01


def test_a_grasp_needs_the_spatial_robot():
    with pytest.raises(ParameterError, match="controller.grasp = 'grip' needs robot.model = 'spatial'"):
        ParkingConfig().replace({"controller.grasp": "grip"})


@pytest.mark.slow
@pytest.mark.parametrize("signs", [(1, 1, 1, 1), (-1, -1, -1, -1), (1, -1, 1, -1), (-1, 1, -1, 1)])
def test_with_a_grip_a_turned_lateral_and_vertical_arrival_parks_level(signs):
    """From free flight, v_y and v_z 0.3 m/s, turned 3 deg about each axis and turning at
    0.1 rad/s about each (signs of v_y, v_z, the angles and the rates): with the default grip it
    parks, square within 2 deg about every axis, both hands on the rail (each aimed at it in the
    reach-out pose, and landed on it), every grip within its bound. (All 16 sign combinations
    park with the automatic record.)"""
    from astropark.experiments.parking import run_parking

    s_y, s_z, s_a, s_r = signs
    arrival = {
        **SPATIAL,
        "scenario.v_y_m_s": 0.3 * s_y,
        "scenario.v_z_m_s": 0.3 * s_z,
        **{f"scenario.{a}_rad": 0.0524 * s_a for a in ("roll", "pitch", "yaw")},
        **{f"scenario.{a}_rate_rad_s": 0.1 * s_r for a in ("roll", "pitch", "yaw")},
        "controller.grasp": "grip",
    }
    cfg = ParkingConfig().replace(arrival)
    grip = cfg.controller.grip_force_n
    res = run_parking(cfg)
    s = res.summary
    assert s.outcome.parked, s.outcome.verdict()
    assert max(abs(s.final_roll_deg), abs(s.final_pitch_deg), abs(s.final_yaw_deg)) < 2.0
    assert max(abs(s.final_vz_m_s), abs(s.final_vy_m_s), abs(s.final_vx_m_s)) < 0.01
    assert s.grasp is not None
    for g in s.grasp.values():
        assert g["gripped"] and g["max_grip_force_n"] == grip and g["max_pull_n"] <= grip
        assert not g["missed_rail"] and not g["slid_off_rail"]
    t = res.trajectory
    assert (t["gap_left_m"].iloc[-1] < 1e-3) and (t["gap_right_m"].iloc[-1] < 1e-3)  # both on the rail
    # at rest the hands do not squeeze each other along the rail: the attitude's lever there is
    # a push-pull across them (held to a share of a small push, the QP wound the squeeze up to
    # +-224 N at the friction limit, and the robot slid along the rail)
    rest = t["time_s"] >= t["time_s"].iloc[-1] - 0.5
    assert max(t.loc[rest, "ft_left_n"].abs().max(), t.loc[rest, "ft_right_n"].abs().max()) < 10.0


def test_a_gripped_records_length_follows_the_torsion_bound():
    """The record a gripped vertical stop gets: twice H / (2 mu_s 2 G R) plus 0.5 s, H = m d
    (|v_z| + d |omega_pitch|) with d the arm's length; nothing without a grip or a drift."""
    from astropark.experiments.parking import grip_record_s
    from astropark.simulation import build_robot_for

    cfg = ParkingConfig().replace({**SPATIAL, "scenario.v_z_m_s": -0.2, "controller.grasp": "grip"})
    robot = build_robot_for(cfg)
    g = robot.geometry
    d = g.upper_arm_m + g.forearm_m + g.hand_m
    h = 80.0 * d * 0.2
    torsion = cfg.contact.mu_s * 2.0 * cfg.controller.grip_force_n * 0.5 * cfg.scenario.rail_diameter_m
    assert grip_record_s(cfg, robot) == pytest.approx(2.0 * h / (2.0 * torsion) + 0.5)
    bigger = cfg.replace({"controller.grip_force_n": 2.0 * cfg.controller.grip_force_n})
    assert grip_record_s(bigger, robot) - 0.5 == pytest.approx(0.5 * (grip_record_s(cfg, robot) - 0.5))
    assert grip_record_s(cfg.replace({"controller.grasp": "none"}), robot) == 0.0
    assert grip_record_s(cfg.replace({"scenario.v_z_m_s": 0.0}), robot) == 0.0


def test_the_rail_is_placed_from_the_scenario_with_the_bulkhead_behind_it():
    cfg = ParkingConfig().replace(
        {**SPATIAL, "scenario.rail_diameter_m": 0.03, "scenario.rail_length_m": 0.8, "scenario.rail_height_m": 0.05}
    )
    robot = build_robot_for(cfg)
    rail, m, wall = robot.rail, robot.model, robot.wall_x_m
    assert rail is not None and rail.radius_m == 0.015 and rail.length_m == 0.8
    assert rail.center_m == pytest.approx((wall + 0.015, 0.0, 0.05))  # its front where the hands land
    g = m.geom("handrail")
    assert g.pos == pytest.approx(rail.center_m) and g.size == pytest.approx([0.015, 0.4, 0.015])
    plate = m.geom("wall_plate")
    front = plate.pos[0] - plate.size[0]
    assert front == pytest.approx(wall + 0.03 + cfg.scenario.rail_standoff_m)  # diameter + standoff behind
    assert build_robot_for(ParkingConfig()).rail is None  # the planar robot meets a bulkhead only


@pytest.mark.parametrize(
    "scenario",
    [
        {"scenario.v_z_m_s": 0.3},
        {"scenario.rail_height_m": -0.06, "scenario.v_z_m_s": -0.2},
        {
            "scenario.v_y_m_s": -0.3,
            "scenario.v_z_m_s": 0.3,
            **{f"scenario.{a}_rad": -0.0524 for a in ("roll", "pitch", "yaw")},
            **{f"scenario.{a}_rate_rad_s": 0.1 for a in ("roll", "pitch", "yaw")},
        },
    ],
)
def test_the_reach_out_pose_aims_each_hand_at_the_rail(scenario):
    """Carried rigidly by the arrival (the whole robot at its velocity and turn rates), each
    hand tip meets the wall's plane at the rail's axis height; with the aim off it does not."""
    from astropark.simulation.start_state import _touch_height_m

    cfg = ParkingConfig().replace({**SPATIAL, **scenario})
    robot = build_robot_for(cfg)
    m, ids = robot.model, robot.ids
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, ids["approach_key"])
    z_rail = cfg.scenario.rail_height_m
    for i in range(2):
        assert _touch_height_m(m, d, ids, d.qpos.copy(), cfg.scenario, robot.wall_x_m, i) == pytest.approx(
            z_rail, abs=1e-4
        )
    flat = build_robot_for(cfg.replace({"touchdown.aim_at_rail": False}))
    d2 = mujoco.MjData(flat.model)
    mujoco.mj_resetDataKeyframe(flat.model, d2, flat.ids["approach_key"])
    assert d2.qpos[flat.ids["shoulder_pitch_left_qpos"]] == 0.0
    misses = [
        abs(_touch_height_m(flat.model, d2, flat.ids, d2.qpos.copy(), cfg.scenario, flat.wall_x_m, i) - z_rail)
        for i in range(2)
    ]
    assert max(misses) > 0.5 * cfg.scenario.rail_diameter_m


@pytest.mark.slow
def test_hands_aimed_at_the_rail_land_on_it_and_unaimed_ones_miss_it():
    """A turned arrival (v_y, v_z 0.3 m/s, 3 deg and 0.1 rad/s about each axis): aimed, both tips
    land within the rail's radius of its axis and both grip; unaimed, a hand lands beside the
    25 mm rail, cannot close, and the parking fails. A rail 60 mm below the hands' start is
    reached as well."""
    from astropark.experiments.parking import run_parking

    turned = {
        **SPATIAL,
        "controller.grasp": "grip",
        "scenario.v_y_m_s": 0.3,
        "scenario.v_z_m_s": 0.3,
        **{f"scenario.{a}_rad": 0.0524 for a in ("roll", "pitch", "yaw")},
        **{f"scenario.{a}_rate_rad_s": 0.1 for a in ("roll", "pitch", "yaw")},
        "scenario.duration_s": 1.2,
    }
    for keys, lands in ((turned, True), ({**turned, "touchdown.aim_at_rail": False}, False)):
        res = run_parking(ParkingConfig().replace(keys), partial_record=True)
        g = res.summary.grasp
        assert g is not None
        assert all(not h["missed_rail"] and h["gripped"] for h in g.values()) == lands, g
        if not lands:
            assert any(h["missed_rail"] and not h["gripped"] for h in g.values())
            assert not res.summary.outcome.parked and "did not hold the rail" in res.summary.outcome.hint
    low = {**SPATIAL, "controller.grasp": "grip", "scenario.rail_height_m": -0.06}
    s = run_parking(ParkingConfig().replace(low)).summary
    assert s.outcome.parked and all(h["gripped"] for h in s.grasp.values()), s.outcome.verdict()


def test_a_closed_hand_lets_go_past_the_rails_end_and_one_beside_the_rail_cannot_close():
    from astropark.simulation.grasp import GripSettings

    robot = build_robot_for(ParkingConfig().replace(SPATIAL))
    m, ids = robot.model, robot.ids
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    grasp = GripSettings(200.0, 0.05, 500.0, 0.0, 0.8, 0.0125).build(m, d, (ids["hand_left"], ids["hand_right"]))
    grasp.on_rail = np.array([1.0, 0.0])  # the left tip landed on the rail, the right one beside it
    touched = {"left": 0.0, "right": 0.0}
    grasp.update(0.06, touched, np.zeros(2))
    assert grasp.squeeze_n[0] == 200.0 and grasp.squeeze_n[1] == 0.0
    grasp.on_rail[:] = (0.0, 1.0)  # the left slides past an end; the right is on the rail now
    grasp.update(0.07, touched, np.zeros(2))
    assert not grasp.squeeze_n.any() and d.xfrc_applied[ids["hand_left"], 4] == 0.0
    s = grasp.summary()
    assert s["left"]["gripped"] and s["left"]["slid_off_rail"] and not s["left"]["missed_rail"]
    assert s["right"]["missed_rail"] and not s["right"]["gripped"]  # it missed at its landing: it stays open


def test_a_closed_hands_range_reads_the_rails_front_along_the_hand():
    """The fingers wrap the rail: the range sensor of a closed hand reads the distance along the
    hand to the rail's front plane (the contact law's), and a gripped hand's logged range stays
    within millimetres of its contact."""
    from astropark.experiments.parking import run_parking

    keys = {
        **SPATIAL,
        "controller.grasp": "grip",
        "scenario.v_y_m_s": 0.3,
        "scenario.v_z_m_s": 0.3,
        **{f"scenario.{a}_rad": -0.0524 for a in ("roll", "pitch", "yaw")},
        **{f"scenario.{a}_rate_rad_s": -0.1 for a in ("roll", "pitch", "yaw")},
        "scenario.duration_s": 1.2,
    }  # its right hand slides up past the rail's top edge before its grip has closed
    res = run_parking(ParkingConfig().replace(keys), partial_record=True)
    t = res.trajectory
    late = t["time_s"] > 0.3
    for arm in ("left", "right"):
        r = t.loc[late, f"range_{arm}_m"].to_numpy()
        # at most a few mm off the front (not the bulkhead, 65 mm further), at most the pad's
        # compression into it
        assert np.all(np.isfinite(r)) and r.max() < 0.01 and r.min() > -0.05


def test_once_a_hand_has_landed_the_other_is_servoed_to_meet_the_rail():
    """The shoulder-pitch drive of a hand not yet landed, the other one landed: the joint PD on
    the angle that closes the rail's height above its tip at the predicted touchdown (the
    offset plus its rate times the range over the closing speed), over the tip's reach. In
    free flight it holds the aimed pose's pitch; unaimed, it holds it after a landing too."""
    from astropark.control.controller import SensorReadings
    from astropark.experiments.parking import prepare_parking

    run = prepare_parking(ParkingConfig().replace({**SPATIAL, "controller.grasp": "grip"}))
    ctrl = run.simulator.controller
    hold = ctrl.pitch_hold
    arms = ("left", "right")
    s = SensorReadings(
        time_s=0.0,
        torso_yaw_rad=0.0,
        torso_omega_rad_s=0.0,
        torso_position_m=(0.0, 0.0),
        torso_velocity_m_s=(0.5, 0.0),
        q_rad={a: (0.1, -1.0, 0.0) for a in arms},
        qd_rad_s={a: (0.0, 0.0, 0.0) for a in arms},
        com_velocity_m_s=(0.5, 0.0),
        hand_range_m={"left": 0.0, "right": 0.02},
        shoulder_pitch_rad={"left": 0.05, "right": 0.04},
        shoulder_pitch_rate_rad_s={"left": 0.0, "right": 0.1},
        rail_offset_m={"left": 0.0, "right": 0.01},
        rail_offset_rate_m_s={"left": 0.0, "right": -0.05},
    )
    states = {a: (0.7, 0.0) for a in arms}
    ctrl.reset(in_contact=False)
    flight = ctrl._pitch_torques(s, None, states)  # the first tick: the pose's pitch is held
    assert flight["right"] == pytest.approx(hold.torque_n_m(0.0, 0.1))
    out = ctrl._pitch_torques(s, {"left": True, "right": False}, states)
    predicted = 0.01 - 0.05 * 0.02 / 0.5  # the rail 9 mm above the tip at touchdown: raise it
    assert out["right"] == pytest.approx(-hold.kp_n_m_per_rad * predicted / 0.7 - hold.kd_n_m_s_per_rad * 0.1)
    assert out["left"] == pytest.approx(hold.torso_torque_n_m(-1.0, 0.0, 0.0, 0.0, 0.0))  # closed: the torso level
    ctrl.aim_at_rail = False
    assert ctrl._pitch_torques(s, {"left": True, "right": False}, states)["right"] == pytest.approx(
        hold.torque_n_m(0.0, 0.1)
    )
