"""The implicit hand contact (the default physics) against the explicit reference law."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from astropark.config import ContactParams, ParkingConfig, PhysicsConfig
from astropark.constants import ARMS
from astropark.errors import ParameterError
from astropark.simulation import build_robot_for
from astropark.simulation.hand_contact import HandContact, ImplicitHandContact


def test_implicit_mode_needs_implicitfast_and_reference_is_explicit():
    with pytest.raises(ParameterError, match="physics.integrator must be implicitfast"):
        PhysicsConfig(mode="implicit", integrator="euler")
    ref = PhysicsConfig.reference()
    assert (ref.mode, ref.timestep_s, ref.step_s, ref.integrator) == ("reference", None, 2.5e-6, "euler")
    assert PhysicsConfig().step_s == 1e-4
    implicit = build_robot_for(ParkingConfig())
    explicit = build_robot_for(
        ParkingConfig().replace(
            {"physics.mode": "reference", "physics.integrator": "euler", "physics.timestep_s": 1e-5}
        )
    )
    assert implicit.model.nu == explicit.model.nu + 4  # normal and tangential contact actuators per hand
    for name in ("contact_normal_left", "contact_tangential_right"):
        assert implicit.ids[name] >= 0
        assert explicit.ids[name] == -1


def _pressed(mode: str, integrator: str, h: float, mu: float, t_end: float = 0.2):
    """Both hands pressed against the wall by constant joint torques, no controller."""
    cfg = ParkingConfig().replace({"physics.mode": mode, "physics.timestep_s": h, "physics.integrator": integrator})
    robot = build_robot_for(cfg)
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(m, d, robot.ids["contact_key"])
    mujoco.mj_forward(m, d)
    params = ContactParams(mu_s=mu, mu_k=min(mu, 0.76))
    tips = (robot.ids["hand_tip_left"], robot.ids["hand_tip_right"])
    if mode == "implicit":
        hands = ImplicitHandContact(m, d, robot.ids | {"tip_left": tips[0], "tip_right": tips[1]}, params)
    else:
        hands = HandContact(m, d, tips, robot.wall_x_m, params)
    for arm, sign in (("left", 1.0), ("right", -1.0)):
        d.ctrl[robot.ids[f"shoulder_{arm}_motor"]] = 3.0 * sign
        d.ctrl[robot.ids[f"elbow_{arm}_motor"]] = 8.0 * sign
    marks, out = (0.05, 0.1, 0.2), {}
    for _ in range(int(round(t_end / h))):
        mujoco.mj_step1(m, d)
        hands.apply()
        mujoco.mj_step2(m, d)
        hands.after_step()
        for t in marks:
            if abs(d.time - t) < h / 2:
                out[t] = (hands.normal_force_n["left"], float(d.qpos[robot.ids["torso_x_qpos"]]))
    return out


def test_implicit_contact_at_ten_times_the_step_matches_the_explicit_law():
    """Without friction, 1e-4 s implicit against 1e-5 s explicit: forces within 1 %, torso within 10 um."""
    ref = _pressed("reference", "euler", 1e-5, 0.0)
    imp = _pressed("implicit", "implicitfast", 1e-4, 0.0)
    for t in (0.05, 0.1, 0.2):
        assert imp[t][0] == pytest.approx(ref[t][0], rel=0.01, abs=0.2), t
        assert imp[t][1] == pytest.approx(ref[t][1], abs=1e-5), t


def test_implicit_contact_with_friction_converges_to_the_explicit_law():
    """With friction the implicit law approaches the explicit one as the step shrinks (hands
    pushed sideways by constant torques: a harder case than a parking, see the README)."""
    ref = _pressed("reference", "euler", 2.5e-6, 0.8)
    errors = []
    for h in (1e-4, 1e-5):
        imp = _pressed("implicit", "implicitfast", h, 0.8)
        errors.append(max(abs(imp[t][0] / ref[t][0] - 1) for t in (0.05, 0.1, 0.2)))
        assert all(imp[t][1] == pytest.approx(ref[t][1], abs=2e-4) for t in (0.05, 0.1, 0.2))
    assert errors[1] < 0.05
    assert errors[1] < errors[0] / 3  # measured: 12 % at 1e-4 s, 3 % at 1e-5 s


def test_implicit_contact_never_pulls():
    """A hand moving away from the wall gets no force (unilateral), and friction stays in its cone."""
    cfg = ParkingConfig()
    robot = build_robot_for(cfg)
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(m, d, robot.ids["contact_key"])
    tips = (robot.ids["hand_tip_left"], robot.ids["hand_tip_right"])
    hands = ImplicitHandContact(m, d, robot.ids | {"tip_left": tips[0], "tip_right": tips[1]}, ContactParams())
    d.qvel[robot.ids["torso_x_dof"]] = -0.5  # the robot recoils from the wall
    forces = []
    for _ in range(200):
        mujoco.mj_step1(m, d)
        hands.apply()
        mujoco.mj_step2(m, d)
        hands.after_step()
        for arm in ("left", "right"):
            fn, ft = hands.normal_force_n[arm], hands.tangential_force_n[arm]
            assert fn >= 0.0
            assert abs(ft) <= ContactParams().mu_s * fn + 1e-9
            forces.append(fn)
    assert max(forces) == 0.0


@pytest.mark.slow
def test_b1_default_physics_converged_against_the_reference():
    from astropark.experiments.parking import run_parking

    ref = run_parking(
        ParkingConfig().replace(
            {"physics.mode": "reference", "physics.timestep_s": 5e-6, "physics.integrator": "euler"}
        )
    ).summary.robot
    new = run_parking(ParkingConfig()).summary.robot
    assert new.peak_force_n == pytest.approx(ref.peak_force_n, rel=5e-3)
    assert new.stabilization_time_s == pytest.approx(ref.stabilization_time_s, rel=5e-3)
    assert new.parking_distance_m == pytest.approx(ref.parking_distance_m, rel=5e-3)
    assert abs(new.peak_time_s - ref.peak_time_s) <= 1e-3 + 1e-9
    assert np.isfinite(new.velocity_fluctuation_m_s2)


@pytest.mark.parametrize("slip", [-0.2, -0.005, -0.002, -1e-4, 0.0, 1e-4, 0.002, 0.005, 0.2])
def test_implicit_actuators_carry_the_adams_law(slip):
    """The inlined law of the hot path sets the actuators as friction_coefficient / friction_slope say."""
    from astropark.simulation.contact import friction_coefficient, friction_slope
    from astropark.simulation.hand_contact import NORMAL_DAMPING_THETA

    cfg = ParkingConfig()
    robot = build_robot_for(cfg)
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(m, d, robot.ids["contact_key"])
    mujoco.mj_forward(m, d)
    p = ContactParams()
    tips = (robot.ids["hand_tip_left"], robot.ids["hand_tip_right"])
    hands = ImplicitHandContact(m, d, robot.ids | {"tip_left": tips[0], "tip_right": tips[1]}, p)
    n, t = robot.ids["contact_normal_left"], robot.ids["contact_tangential_left"]
    delta, rate = 4e-4, 2e-3
    d.actuator_length[n], d.actuator_velocity[n], d.actuator_velocity[t] = delta, rate, slip
    hands.apply()
    f = p.k_n_per_m_e * delta**p.exponent + p.c_max_n_s_per_m * rate
    damping = max(0.0, -friction_slope(slip, p) * f)
    assert d.ctrl[t] == pytest.approx(friction_coefficient(slip, p) * f + damping * slip, rel=1e-12, abs=1e-12)
    assert m.actuator_biasprm[t, 2] == pytest.approx(-damping, rel=1e-12, abs=1e-12)
    theta = NORMAL_DAMPING_THETA
    spring = p.k_n_per_m_e * delta**p.exponent
    assert d.ctrl[n] == pytest.approx(-(spring + (1 - theta) * p.c_max_n_s_per_m * rate), rel=1e-12)
    h = m.opt.timestep
    assert m.actuator_biasprm[n, 2] == pytest.approx(
        -(theta * p.c_max_n_s_per_m + theta * h * p.exponent * spring / delta), rel=1e-12
    )


def test_the_explicit_step_limit_is_where_euler_on_the_contact_damping_diverges():
    """Analytic oracle: explicit Euler on m v' = -c v with the law's stiffest damping decays
    just under the limit and grows just over it."""
    from astropark.simulation.contact import explicit_step_limit_s

    p = ContactParams()
    m, f = 0.5, 240.0
    limit = explicit_step_limit_s(m, f, p)
    c = max(p.c_max_n_s_per_m, 1.5 * p.mu_s * f / p.v_stiction_m_s)
    assert limit == pytest.approx(2 * m / c)
    for factor, grows in ((0.99, False), (1.01, True)):
        v, h = 1.0, factor * limit
        for _ in range(2000):
            v += h * (-c * v / m)
        assert (abs(v) > 1.0) is grows, factor


def test_reference_mode_refuses_an_unstable_step_and_defaults_to_a_converged_one():
    from astropark.errors import UnstableStepError
    from astropark.experiments.parking import run_parking

    cfg = ParkingConfig().replace({"physics.mode": "reference", "physics.integrator": "euler"})
    assert cfg.physics.step_s == 2.5e-6
    with pytest.raises(UnstableStepError, match=r"physics.timestep_s = 0.0001 s is beyond the stability limit") as exc:
        run_parking(cfg.replace({"physics.timestep_s": 1e-4}))
    assert "for a 0.5 kg hand at 243 N; use at most 1e-05 s, or leave it unset for 2.5e-06 s" in str(exc.value)


def test_the_implicit_split_is_the_reference_law_at_every_state():
    """The implicit contact writes the law into actuators (an explicit part and an implicit
    damping): at the current state their force is the reference law's (the normal one plus the
    spring's linearisation over the step, h theta e k delta^(e-1) v), on a grid of states."""
    from astropark.simulation.contact import normal_force, tangential_force
    from astropark.simulation.hand_contact import NORMAL_DAMPING_THETA

    robot = build_robot_for(ParkingConfig().replace({"scenario.start": "catch"}))
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(m, d, robot.ids["contact_key"])
    mujoco.mj_forward(m, d)
    p = ContactParams(mu_s=0.8, mu_k=0.76)
    ids = robot.ids | {"tip_left": robot.ids["hand_tip_left"], "tip_right": robot.ids["hand_tip_right"]}
    hands = ImplicitHandContact(m, d, ids, p)
    n, t = ids["contact_normal_left"], ids["contact_tangential_left"]
    h, theta = float(m.opt.timestep), NORMAL_DAMPING_THETA
    rng = np.random.default_rng(1)
    checked = 0
    for delta, v, w in zip(
        rng.uniform(1e-6, 2e-3, 400), rng.normal(0, 0.2, 400), rng.normal(0, 0.01, 400), strict=True
    ):
        d.actuator_length[n], d.actuator_velocity[n], d.actuator_velocity[t] = delta, v, w
        hands.apply()
        f_law = normal_force(delta, v, p)
        if f_law <= 0.0:
            assert d.ctrl[n] == 0.0
            assert d.ctrl[t] == 0.0
            continue
        normal = -(d.ctrl[n] + m.actuator_biasprm[n, 2] * v)  # the actuator pushes the hand out
        spring_slope = p.exponent * p.k_n_per_m_e * delta ** (p.exponent - 1)
        assert normal == pytest.approx(f_law + h * theta * spring_slope * v, rel=1e-9, abs=1e-9)
        friction = d.ctrl[t] + m.actuator_biasprm[t, 2] * w
        assert friction == pytest.approx(tangential_force(w, f_law, p), rel=1e-9, abs=1e-9)
        checked += 1
    assert checked > 150  # the rest pull out of the wall faster than the spring pushes: no force


def test_the_record_with_the_next_apply_is_the_record_after_the_step():
    """Each step's forces as recorded from the moment rows saved at its start, after the next
    ``mj_step1`` (:meth:`record_and_apply`), are the ones read right after ``mj_step2`` from
    MuJoCo's own rows (:func:`implicit_contact_record`), to the bit, while the hands press."""
    from astropark.simulation.contact_kernels import implicit_contact_record

    robot = build_robot_for(ParkingConfig())
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(m, d, robot.ids["contact_key"])
    mujoco.mj_forward(m, d)
    tips = {"tip_left": robot.ids["hand_tip_left"], "tip_right": robot.ids["hand_tip_right"]}
    hands = ImplicitHandContact(m, d, robot.ids | tips, ContactParams())
    acts = np.array([[robot.ids[f"contact_{axis}_{a}"] for axis in ("normal", "tangential")] for a in ARMS])
    for arm, sign in (("left", 1.0), ("right", -1.0)):
        d.ctrl[robot.ids[f"shoulder_{arm}_motor"]] = 3.0 * sign
        d.ctrl[robot.ids[f"elbow_{arm}_motor"]] = 8.0 * sign
    mujoco.mj_step1(m, d)
    hands.apply()
    pressed = 0
    for _ in range(300):
        mujoco.mj_step2(m, d)
        fn, ft, fz = np.zeros(2), np.zeros(2), np.zeros(2)
        rows = (d.actuator_moment, d.moment_rowadr, d.moment_rownnz, d.moment_colind)
        live = implicit_contact_record(d.qvel, *rows, acts, hands.step_law, fn, ft, fz)
        mujoco.mj_step1(m, d)
        hands.record_and_apply()
        got = hands.normal_force_n, hands.tangential_force_n
        assert [got[0][a] for a in ARMS] == fn.tolist() and [got[1][a] for a in ARMS] == ft.tolist()
        pressed += live > 0.0
    assert pressed == 300
