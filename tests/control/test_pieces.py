"""Controller pieces against hand-computed cases: J^T F, attitude sign, k_f, velocity mapping."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.control import ArmKinematics, AttitudeControl, TangentialControl, VelocityMapping


def test_jt_f_hand_computed_case():
    """Straight arm along x at zero yaw: a force F_x gives no torque, F_y gives lever-arm torques."""
    kin = ArmKinematics(0.3, 0.3, 0.1, 0.2)
    j = kin.tip_jacobian(0.0, (0.0, 0.0, 0.0))
    tau = j.T @ np.array([100.0, 10.0])
    np.testing.assert_allclose(tau, [10.0 * 0.7, 10.0 * 0.4], atol=1e-12)


def test_attitude_sign_reduces_rotation():
    """CCW yaw: the right hand (y < 0) pushes harder; the wall's reaction there turns the torso CW."""
    split = AttitudeControl(1000.0, 0.0).split(200.0, 0.05, 0.0, 0.0, (0.2, -0.2))
    assert split["right"] > split["left"]
    assert split["left"] + split["right"] == pytest.approx(200.0)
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
    split = AttitudeControl(0.0, 0.0).split(f_x, 0.0, 0.0, -d_x * f_y, (d_y, -d_y))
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


def test_the_hand_hold_s_landing_damper_fades_out_over_its_time():
    from astropark.control.hand_hold import HandHold
    from astropark.errors import ParameterError

    hold = HandHold(d_tangential_n_s_per_m=60.0, d_tangential_landing_n_s_per_m=440.0, landing_fade_s=0.3)
    assert hold.d_tangential_at(None) == 60.0  # no landing from free flight: no extra damper
    assert hold.d_tangential_at(0.0) == pytest.approx(500.0)
    assert hold.d_tangential_at(0.15) == pytest.approx(280.0)
    assert hold.d_tangential_at(0.3) == pytest.approx(60.0)
    assert hold.d_tangential_at(2.0) == pytest.approx(60.0)
    assert HandHold(d_tangential_landing_n_s_per_m=0.0).d_tangential_at(0.0) == 60.0  # 0: none
    # the hold's force: -K e - D v per axis, the damper along the wall the landing's
    hold = HandHold(1000.0, 50.0, 200.0, 60.0, 440.0, 0.3)
    assert hold.force_n((0.002, -0.001), (0.1, 0.05), 0.15) == pytest.approx((-2.0 - 5.0, 0.2 - 280.0 * 0.05))
    assert hold.force_n((0.002, -0.001), (0.1, 0.05)) == pytest.approx((-7.0, 0.2 - 3.0))
    with pytest.raises(ParameterError, match="landing_fade_s"):
        HandHold(landing_fade_s=0.0)


def test_the_landing_damper_on_the_pad_s_compression_fades_out_over_its_own_time():
    from astropark.control.hand_hold import HandHold
    from astropark.errors import ParameterError

    hold = HandHold(d_tangential_landing_n_s_per_m=0.0, d_normal_landing_n_s_per_m=30.0, normal_landing_fade_s=0.05)
    assert hold.d_normal_landing_at(None) == 0.0  # no landing from free flight: none
    assert hold.d_normal_landing_at(0.0) == pytest.approx(30.0)
    assert hold.d_normal_landing_at(0.02) == pytest.approx(18.0)
    assert hold.d_normal_landing_at(0.05) == 0.0
    assert hold.d_normal_landing_at(1.0) == 0.0
    assert hold.d_tangential_at(0.0) == hold.d_tangential_n_s_per_m  # the damper along the wall is its own
    assert HandHold(d_normal_landing_n_s_per_m=0.0).d_normal_landing_at(0.0) == 0.0  # 0: none
    with pytest.raises(ParameterError, match="normal_landing_fade_s"):
        HandHold(normal_landing_fade_s=0.0)
    with pytest.raises(ParameterError, match="d_normal_landing_n_s_per_m"):
        HandHold(d_normal_landing_n_s_per_m=-1.0)


def test_the_rest_s_spring_along_the_wall_grows_with_the_rest():
    from astropark.control.hand_hold import HandHold
    from astropark.errors import ParameterError

    hold = HandHold(k_tangential_rest_n_per_m=1000.0)
    assert hold.rest_force_n(0.0, 0.004) == 0.0  # before the rest
    assert hold.rest_force_n(0.25, 0.004) == pytest.approx(-1.0)
    assert hold.rest_force_n(1.0, -0.004) == pytest.approx(4.0)
    assert HandHold(k_tangential_rest_n_per_m=0.0).rest_force_n(1.0, 0.004) == 0.0  # 0: none
    with pytest.raises(ParameterError, match="k_tangential_rest_n_per_m"):
        HandHold(k_tangential_rest_n_per_m=-1.0)
