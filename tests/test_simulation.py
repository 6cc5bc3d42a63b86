"""The simulation loop: control-rate check, divergence, determinism and a short B.1 run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.controller import ArmKinematics, NormalForceMap, ParkingController
from astropark.errors import ParameterError, PhysicsError
from astropark.expected_model import ExpectedModelParams
from astropark.contact import ContactParams
from astropark.parking import Scenario, run_parking
from astropark.robot import RobotConfig, build_robot
from astropark.simulation import Simulator

PARAMS = ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)


def _sim(cfg=RobotConfig(), control_period_s=1e-3, contact=None):
    robot = build_robot(cfg)
    ctrl = ParkingController(NormalForceMap(PARAMS), ArmKinematics(cfg.upper_arm_m, cfg.forearm_m, cfg.hand_m))
    return Simulator(robot, ctrl, control_period_s=control_period_s, contact=contact)


def test_control_period_must_be_whole_multiple():
    with pytest.raises(ParameterError, match="whole multiple"):
        _sim(control_period_s=1.5e-3 + 1e-5 / 3)


def test_rk4_is_refused_with_reason():
    with pytest.raises(ParameterError, match="rk4"):
        _sim(RobotConfig(integrator="rk4"))


def test_divergence_raises_physics_error():
    """An absurdly stiff contact at a coarse step blows up: a named error, not garbage."""
    sim = _sim(RobotConfig(timestep_s=5e-4), control_period_s=1e-3,
               contact=ContactParams(k_n_per_m_e=1e12, c_max_n_s_per_m=1e9))
    with pytest.raises(PhysicsError):
        sim.run(0.2)


def test_same_inputs_bit_identical():
    a = _sim().run(0.05).data
    b = _sim().run(0.05).data
    assert np.array_equal(a, b)


def test_trajectory_dataframe_and_parquet(tmp_path):
    tr = _sim().run(0.02)
    df = tr.to_dataframe()
    assert {"fn_left_n", "tau_elbow_right_n_m", "lambda", "expected_force_n"} <= set(df.columns)
    back = __import__("pandas").read_parquet(tr.to_parquet(tmp_path / "t.parquet"))
    assert back.equals(df)


@pytest.mark.slow
def test_b1_meets_quality_bar():
    res = run_parking(Scenario(duration_s=1.0))
    rf, ef = res.robot_features, res.expected_features
    assert not res.robot_score.failed, res.robot_score.reason
    assert math.isfinite(res.robot_score.gamma)
    assert rf.parking_distance_m == pytest.approx(ef.parking_distance_m, rel=0.05)
    assert rf.peak_force_n == pytest.approx(ef.peak_force_n, rel=0.02)
    assert rf.stabilization_time_s == pytest.approx(ef.stabilization_time_s, rel=0.03)
    assert 0.98 <= res.robot_score.gamma <= 1.05
    assert res.touchdown_peak_force_n <= 1.5 * ef.peak_force_n
    s = res.summary()["robot"]
    assert abs(s["final_yaw_deg"]) < 1.0 and s["hand_slip_m"] < 5e-3
    assert all(ok for _, ok in res.quality_checks().values())
