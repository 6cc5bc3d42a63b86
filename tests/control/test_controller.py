"""The parking controller's own reading of its sensors (the pieces are in test_pieces.py)."""

from __future__ import annotations

import math

import pytest

from astropark.control.controller import ParkingController, SensorReadings


def _readings(yaw_rad: float, q: tuple[float, float, float], range_m: float | None) -> SensorReadings:
    return SensorReadings(
        time_s=0.0,
        torso_yaw_rad=yaw_rad,
        torso_omega_rad_s=0.0,
        torso_position_m=(0.0, 0.0),
        torso_velocity_m_s=(0.0, 0.0),
        q_rad={"left": q, "right": (-q[0], -q[1], -q[2])},
        qd_rad_s={"left": (0.0, 0.0, 0.0), "right": (0.0, 0.0, 0.0)},
        hand_range_m={"left": range_m, "right": range_m},
    )


@pytest.mark.parametrize("angle_deg", [0.0, 30.0, 50.0, -40.0])
def test_a_turned_hand_reads_its_gap_along_the_wall_normal(angle_deg):
    """A range sensor along a hand turned by a to the wall normal reads d / cos(a) for a
    normal gap d: the controller turns it back (the pad's compression of a hand the folding
    forearm has turned 50 deg would read 1.56 times too deep). Either arm, any split of the
    angle over yaw and joints."""
    a = math.radians(angle_deg)
    gap = -0.02
    turned = _readings(0.1, (a - 0.1 - 0.4, 1.2, -0.8), gap / math.cos(a))  # yaw + joints = a
    assert ParkingController._normal_gap_m("left", turned) == pytest.approx(gap, rel=1e-12)
    mirrored = _readings(0.0, (a - 0.4, 1.2, -0.8), gap / math.cos(a))  # the right hand at -a
    assert ParkingController._normal_gap_m("right", mirrored) == pytest.approx(gap, rel=1e-12)
    assert ParkingController._normal_gap_m("left", _readings(0.0, (0.0, 0.0, 0.0), None)) is None


def test_a_padded_hand_is_held_at_the_compression_its_force_asks_for():
    """The pad hold is the hand hold's spring and damper on the pad's compression against the
    compression the hand's share of the wall force gives (:meth:`Palm.compression_m`): at that
    compression and at rest it adds nothing; deeper it eases off, shallower it pushes, and a
    pad springing back is braked."""
    from astropark.control.force_map import NormalForceMap
    from astropark.control.kinematics import ArmKinematics
    from astropark.control.palm import Palm
    from astropark.expected.model import ExpectedModelParams

    palm = Palm(1500.0, 1e4, 0.03)
    ctl = ParkingController(
        NormalForceMap(ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)),
        ArmKinematics(0.3, 0.3, 0.1, 0.2),
        palm=palm,
    )
    e50 = palm.compression_m(50.0)
    k, d = ctl.hold.k_n_per_m, ctl.hold.d_n_s_per_m
    ctl._palm_now = {"left": (e50, 0.0)}
    assert ctl._pad_hold_n("left", 50.0) == pytest.approx(0.0, abs=1e-9)
    ctl._palm_now = {"left": (e50 + 1e-3, 0.0)}
    assert ctl._pad_hold_n("left", 50.0) == pytest.approx(-k * 1e-3)
    ctl._palm_now = {"left": (e50, -0.1)}  # springing back at 0.1 m/s
    assert ctl._pad_hold_n("left", 50.0) == pytest.approx(0.1 * d)


def test_the_attitude_damping_is_scaled_down_for_a_slow_loop():
    """The yaw PD's damping gain holds up to ``attitude_latency_s`` of loop latency (delays
    plus half the control period) and is scaled by that over the latency beyond."""
    from astropark.config import ControllerConfig
    from astropark.control.controller import build_controller
    from astropark.control.kinematics import ArmKinematics
    from astropark.expected.model import ExpectedModelParams

    params = ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)
    kin = ArmKinematics(0.34, 0.33, 0.08, 0.2)
    cfg = ControllerConfig()
    fast = build_controller(cfg, params, kin, latency_s=0.002)
    assert fast.attitude.k_d_n_s_per_rad == cfg.attitude_kd_n_s_per_rad
    slow = build_controller(cfg, params, kin, latency_s=0.01)
    assert slow.attitude.k_d_n_s_per_rad == pytest.approx(cfg.attitude_kd_n_s_per_rad * 0.005 / 0.0105)
    assert slow.attitude.k_n_n_per_rad == cfg.attitude_kn_n_per_rad


def test_the_hold_s_landing_damper_and_its_hold_at_rest_give_way_to_a_slow_loop():
    """Whole up to ``hold_latency_s`` of loop latency (delays plus half the control period),
    nothing from twice that on, linear in between."""
    from astropark.config import ControllerConfig
    from astropark.control.controller import build_controller
    from astropark.control.kinematics import ArmKinematics
    from astropark.expected.model import ExpectedModelParams

    params = ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)
    kin = ArmKinematics(0.34, 0.33, 0.08, 0.2)
    cfg = ControllerConfig(hold_d_tangential_landing_n_s_per_m=440.0, hold_d_normal_landing_n_s_per_m=30.0)
    assert cfg.hold_latency_s == 0.002 and cfg.control_period_s == 0.001
    for latency_s, share in ((0.0, 1.0), (0.0015, 1.0), (0.002, 0.75), (0.003, 0.25), (0.005, 0.0), (0.01, 0.0)):
        ctl = build_controller(cfg, params, kin, latency_s=latency_s)
        assert ctl.rest_hold_share == pytest.approx(share), latency_s
        assert ctl.hold.d_tangential_landing_n_s_per_m == pytest.approx(share * cfg.hold_d_tangential_landing_n_s_per_m)
        assert ctl.hold.d_normal_landing_n_s_per_m == pytest.approx(share * cfg.hold_d_normal_landing_n_s_per_m)
        assert ctl.hold.d_tangential_n_s_per_m == cfg.hold_d_tangential_n_s_per_m  # the held damper is not scaled


def test_a_pad_is_not_released_faster_than_it_springs_back():
    """A padded hand drawn back faster than half the speed its pad can spring back at (its
    spring against its damper) would leave the pad's surface behind, off the wall: the hold
    then pushes, in proportion to the excess, even where its spring would pull."""
    from astropark.control.controller import PAD_RELEASE_BRAKE_S, PAD_RELEASE_SHARE
    from astropark.control.force_map import NormalForceMap
    from astropark.control.kinematics import ArmKinematics
    from astropark.control.palm import Palm
    from astropark.expected.model import ExpectedModelParams

    palm = Palm(1500.0, 1e4, 0.03)
    ctl = ParkingController(
        NormalForceMap(ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)),
        ArmKinematics(0.3, 0.3, 0.1, 0.2),
        palm=palm,
    )
    e = 0.015
    spring_back = palm.elastic_force_n(e) / (palm.damping_n_s_per_m2 * e)  # about 0.19 m/s
    floor = -PAD_RELEASE_SHARE * spring_back
    ctl._palm_now = {"left": (e, floor + 1e-3)}  # slower than the floor: the plain hold
    k, d = ctl.hold.k_n_per_m, ctl.hold.d_n_s_per_m
    assert ctl._pad_hold_n("left", 0.0) == pytest.approx(-k * e - d * (floor + 1e-3))
    ctl._palm_now = {"left": (e, floor - 0.1)}  # 0.1 m/s too fast: braked
    assert ctl._pad_hold_n("left", 0.0) == pytest.approx(k * PAD_RELEASE_BRAKE_S * 0.1)


def test_a_landing_pad_s_compression_rate_is_damped_harder_for_the_landing_s_time():
    """Just after a landing from free flight the pad hold's damper on the compression rate is
    the hold's plus the landing's, fading out; without a landing (a catch) it is the hold's."""
    from astropark.control.force_map import NormalForceMap
    from astropark.control.hand_hold import HandHold
    from astropark.control.kinematics import ArmKinematics
    from astropark.control.palm import Palm
    from astropark.expected.model import ExpectedModelParams

    ctl = ParkingController(
        NormalForceMap(ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)),
        ArmKinematics(0.3, 0.3, 0.1, 0.2),
        palm=Palm(1500.0, 1e4, 0.03),
        hold=HandHold(d_normal_landing_n_s_per_m=40.0, normal_landing_fade_s=0.05),
    )
    e, rate = 0.004, 0.8  # compressing
    ctl._palm_now = {"left": (e, rate)}
    wanted = ctl.palm.compression_m(20.0)
    k, d = ctl.hold.k_n_per_m, ctl.hold.d_n_s_per_m
    plain = -k * (e - wanted) - d * rate
    assert ctl._pad_hold_n("left", 20.0) == pytest.approx(plain)
    assert ctl._pad_hold_n("left", 20.0, None) == pytest.approx(plain)
    assert ctl._pad_hold_n("left", 20.0, 0.0) == pytest.approx(plain - 40.0 * rate)
    assert ctl._pad_hold_n("left", 20.0, 0.025) == pytest.approx(plain - 20.0 * rate)
    assert ctl._pad_hold_n("left", 20.0, 0.05) == pytest.approx(plain)


def test_an_open_hand_at_rest_is_held_along_the_wall_where_the_rest_found_it():
    """The rest's spring along the wall: nothing before the rest, none where the hand was when
    the rest began, -K share e for a hand moved e from there, forgotten on reset; a closed hand
    (a grip) has none."""
    from astropark.control.force_map import NormalForceMap
    from astropark.control.hand_hold import HandHold
    from astropark.control.kinematics import ArmKinematics
    from astropark.expected.model import ExpectedModelParams

    def controller(grip_n: float) -> ParkingController:
        return ParkingController(
            NormalForceMap(ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)),
            ArmKinematics(0.3, 0.3, 0.1, 0.2),
            hold=HandHold(k_tangential_rest_n_per_m=800.0),
            grip_n=grip_n,
        )

    s = _readings(0.0, (0.3, 1.0, -0.5), None)
    tip = (0.5, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # x, y, their rates, J
    moved = (0.5, 0.203, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ctl = controller(0.0)
    assert ctl._hand_hold_n("left", tip, s, None, 0.0)[2] == 0.0  # landed here, at rest: no force
    assert ctl._hand_hold_n("left", moved, s, None, 0.0)[2] == 0.0  # before the rest: no spring
    assert ctl._hand_hold_n("left", tip, s, None, 0.5)[2] == 0.0  # the rest begins here
    assert ctl._hand_hold_n("left", moved, s, None, 0.5)[2] == pytest.approx(-800.0 * 0.5 * 0.003)
    assert ctl._hand_hold_n("left", moved, s, None, 1.0)[2] == pytest.approx(-800.0 * 0.003)
    ctl.reset()
    assert ctl._hand_hold_n("left", moved, s, None, 1.0)[2] == 0.0  # a new run: anchored anew
    gripped = controller(100.0)
    gripped._hand_hold_n("left", tip, s, None, 0.5)
    assert gripped._hand_hold_n("left", moved, s, None, 1.0)[2] == 0.0
