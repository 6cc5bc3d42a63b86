"""The simulation loop: control-rate check, divergence, determinism, and B.1 against its bar
and against the trajectory of the previous release."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pandas as pd
import pytest
from regression_cases import CASES, DATA, recorded_with

from astropark.config import ContactParams, ParkingConfig, PhysicsConfig, RobotConfig, ScenarioConfig
from astropark.control import ArmKinematics, NormalForceMap, ParkingController
from astropark.errors import ParameterError, PhysicsError
from astropark.expected.model import ExpectedModelParams
from astropark.experiments.parking import run_parking
from astropark.metrics import FailureKind
from astropark.simulation import LOG_COLUMNS, Simulator, build_robot

PARAMS = ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)


def _sim(physics=None, control_period_s=1e-3, contact=None, noise=None, robot_config=None):
    robot = build_robot(robot_config or RobotConfig(), ScenarioConfig(start="catch"), physics or PhysicsConfig())
    g = robot.geometry
    ctrl = ParkingController(
        NormalForceMap(PARAMS), ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m)
    )
    return Simulator(robot, ctrl, control_period_s=control_period_s, contact=contact, sensing=noise)


def test_control_period_must_be_whole_multiple():
    with pytest.raises(ParameterError, match="whole multiple"):
        _sim(control_period_s=1.5e-3 + 1e-5 / 3)
    with pytest.raises(ParameterError, match="controller.control_period_s.*physics.timestep_s"):
        ParkingConfig().replace({"controller.control_period_s": 1.5e-3 + 1e-5 / 3})


def test_rk4_is_refused_with_reason():
    with pytest.raises(ParameterError, match="rk4 cannot be split"):
        PhysicsConfig(integrator="rk4")


def test_divergence_raises_physics_error():
    """An absurdly stiff contact at a coarse step blows up: a named error, not garbage. (Rigid
    hands: a palm's pad, solved implicitly in series, keeps even this contact in check.)"""
    sim = _sim(
        PhysicsConfig(timestep_s=5e-4),
        control_period_s=1e-3,
        contact=ContactParams(k_n_per_m_e=1e12, c_max_n_s_per_m=1e9),
        robot_config=RobotConfig(palm_travel_m=0.0),
    )
    with pytest.raises(PhysicsError):
        sim.run(0.2)


def test_same_inputs_bit_identical():
    a = _sim().run(0.05).data
    b = _sim().run(0.05).data
    assert np.array_equal(a, b)


def test_sensors_computed_once_per_period_change_nothing():
    """MuJoCo computes the sensors only in a period's last step (they are read once per
    period); a probe on every step has them computed in every step: the runs are the same to
    the bit, so the skipped computations fed nothing, and the flag is restored after a period."""
    plain = _sim()
    a = plain.run(0.05).data
    assert not plain.robot.model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    probed = _sim()
    probed.on_step = lambda data: None
    b = probed.run(0.05).data
    assert np.array_equal(a, b)


def test_same_noise_seed_same_run_other_seed_other_run():
    from astropark.config import SensingConfig

    a = _sim(noise=SensingConfig(velocity_noise_m_s=0.01, seed=3)).run(0.05).data
    b = _sim(noise=SensingConfig(velocity_noise_m_s=0.01, seed=3)).run(0.05).data
    c = _sim(noise=SensingConfig(velocity_noise_m_s=0.01, seed=4)).run(0.05).data
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_trajectory_dataframe_and_parquet(tmp_path):
    tr = _sim().run(0.02)
    df = tr.to_dataframe()
    assert list(df.columns) == list(LOG_COLUMNS)
    assert {"fn_left_n", "tau_elbow_right_n_m", "lambda", "expected_force_n"} <= set(df.columns)
    back = pd.read_parquet(tr.to_parquet(tmp_path / "t.parquet"))
    assert back.equals(df)


@pytest.fixture(scope="module")
def b1():
    return run_parking(CASES["b1_trajectory.parquet"]())


def _recorded_columns(result, before: pd.DataFrame) -> np.ndarray:
    """The run's values in the recorded table's columns (newer columns are not in the record)."""
    assert set(before.columns) <= set(result.trajectory.columns)
    return result.trajectory[list(before.columns)].to_numpy()


#: The contact forces as the log records them: recomputed after each step from the applied law
#: and the end-of-step velocity (a sum whose order may change with the code computing it), so
#: they hold to round-off; every other column, the physics itself, holds bit for bit.
RECORDED_FORCES = ("fn_left_n", "fn_right_n", "ft_left_n", "ft_right_n", "fn_max_in_period_n")


def _assert_same_run(before: pd.DataFrame, result, name: str) -> None:
    now = _recorded_columns(result, before)
    forces = [i for i, c in enumerate(before.columns) if c in RECORDED_FORCES]
    rest = [i for i in range(len(before.columns)) if i not in forces]
    np.testing.assert_array_equal(before.to_numpy()[:, rest], now[:, rest], err_msg=recorded_with(name))
    np.testing.assert_allclose(
        now[:, forces], before.to_numpy()[:, forces], rtol=0, atol=1e-9, err_msg=recorded_with(name)
    )


@pytest.mark.slow
def test_b1_trajectory_unchanged(b1):
    """B.1 caught at contact is bit for bit the recorded trajectory (recorded with the implicit
    contact physics and the ADAMS friction law; the configuration redesign before them was
    checked bit-identical to astropark 0.1), its recorded forces to round-off."""
    _assert_same_run(pd.read_parquet(DATA / "b1_trajectory.parquet"), b1, "b1_trajectory.parquet")


@pytest.mark.slow
def test_b1_approach_trajectory_unchanged():
    """B.1 from free flight with the default drives is bit for bit its recorded trajectory
    (re-record ``tests/data/b1_approach_trajectory.parquet`` when the physics or the touchdown
    is changed on purpose); its recorded forces to round-off."""
    res = run_parking(CASES["b1_approach_trajectory.parquet"]())
    name = "b1_approach_trajectory.parquet"
    _assert_same_run(pd.read_parquet(DATA / name), res, name)


@pytest.mark.slow
def test_b4_trajectory_unchanged():
    res = run_parking(CASES["b4_trajectory.parquet"]())
    before = pd.read_parquet(DATA / "b4_trajectory.parquet")
    now = _recorded_columns(res, before)
    forces = np.isin(before.columns, RECORDED_FORCES)
    for cols, atol in ((~forces, 1e-12), (forces, 1e-9)):
        np.testing.assert_allclose(
            now[:, cols], before.to_numpy()[:, cols], rtol=0, atol=atol, err_msg=recorded_with("b4_trajectory.parquet")
        )
    # the outcome, not only the trajectory. The catch starts with the hands straight ahead of
    # the shoulders (no lead toward the drift), and at 0.28 the arrival is close to the hands'
    # lateral bound there (0.32). The split gives the leading left hand most of the load, the
    # tangential push is capped at the moment that split can cancel with each hand keeping
    # 5 N, and so the drift is not stopped and the torso ends turned: the friction/yaw limit,
    # named. (Before the split used the hands' actual levers the torso ended turned 22 deg.)
    s = res.summary
    assert s.failure is not None
    assert s.failure.kind is FailureKind.NOT_SETTLED
    assert s.outcome.reason == "friction/yaw"
    assert not s.touchdown.bounced
    assert s.failure.detail.startswith("not at rest and square at the end: v_y +0.067 m/s, yaw -5.3 deg")
    assert s.final_gap_m < 5e-4
    tr = res.trajectory
    contact = (tr.time_s > 0.1) & (tr.time_s < 1.0)
    assert tr.fn_right_n[contact].max() < 20.0 < 150.0 < tr.fn_left_n[contact].max()


def test_the_qp_names_a_yaw_moment_out_of_the_hands_reach():
    """The B.4 catch, hands straight ahead, shared out by the QP (the default): each landed hand
    keeps a fifth of the load, so the normal-force difference cannot cancel the moment of the
    friction that stops the drift. The QP says so at nearly every tick, and the run's reason
    names the attitude (the heuristic unloads the right hand instead and ends at friction/yaw)."""
    res = run_parking(CASES["b4_trajectory.parquet"]().replace({"controller.allocation": "qp"}))
    s = res.summary
    assert s.failure is not None and s.failure.kind in (FailureKind.REBOUND, FailureKind.NOT_SETTLED)
    assert s.actuation.attitude_limited_fraction > 0.5
    assert s.outcome.reason == "attitude"
    assert "beyond what the hands' normal-force difference" in s.outcome.verdict()
    assert res.to_json_dict()["robot"]["attitude_limited_fraction"] == s.actuation.attitude_limited_fraction
    # the heuristic never says so: its split gives the attitude all the load it asks for
    heuristic = run_parking(CASES["b4_trajectory.parquet"]()).summary
    assert heuristic.actuation.attitude_limited_fraction == 0.0
    assert heuristic.outcome.reason == "friction/yaw"


@pytest.mark.slow
def test_b1_meets_quality_bar(b1):
    s = b1.summary
    rf, ef = s.robot, s.expected
    assert not s.failed, s.failure
    assert math.isfinite(s.gamma)
    assert rf.parking_distance_m == pytest.approx(ef.parking_distance_m, rel=0.05)
    assert rf.peak_force_n == pytest.approx(ef.peak_force_n, rel=0.02)
    assert rf.stabilization_time_s == pytest.approx(ef.stabilization_time_s, rel=0.03)
    assert 0.98 <= s.gamma <= 1.05
    assert s.touchdown_peak_force_n <= 1.5 * ef.peak_force_n
    assert abs(s.final_yaw_deg) < 1.0
    assert s.hand_slip_m < 5e-3
    checks = b1.quality_checks()
    assert s.at_human_case
    assert len(checks) == 8
    assert all(c.passed for c in checks)
    assert s.outcome.bar_passed
    assert s.outcome.exit_code == 0
    assert s.outcome.verdict() == "PARKED, quality bar met"


def test_every_recording_can_be_re_recorded():
    """Each recorded trajectory has its case in the recorder's list, and its versions noted."""
    import json

    assert {p.name for p in DATA.glob("*_trajectory.parquet")} == set(CASES)
    assert set(json.loads((DATA / "regression.json").read_text())) == set(CASES)
    assert "scripts/record_regression.py" in recorded_with("b4_trajectory.parquet")


def test_an_impossible_arrival_is_a_failed_parking_not_an_error():
    """At 100 m/s the hands touch for a few milliseconds between control ticks: the run fails
    with its reason (no features to extract is not an error)."""
    res = run_parking(ParkingConfig().replace({"scenario.v_x_m_s": 100.0}))
    s = res.summary
    assert s.failure is not None
    assert s.failure.kind is FailureKind.BOUNCE
    assert math.isinf(s.gamma)
    assert "did not land again" in s.failure.detail
    assert s.outcome.exit_code == 1
