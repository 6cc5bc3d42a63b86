"""Yawed and sideways arrivals from free flight park with the hands held where they landed."""

import numpy as np
import pytest

from astropark import ParkingConfig, run_parking
from astropark.simulation.robot import build_robot_for

TRAVEL_LIMITED = {"expected.scaling": "travel-limited"}


@pytest.mark.slow
def test_a_fast_yawed_arrival_keeps_its_leading_shoulder_off_its_stop_and_its_hands_still():
    """2 m/s with 0.1 rad of yaw: the leading arm folds furthest. With a 90 deg shoulder stop
    the shoulder sat on it from 0.5 s on, its hand's load fell below the command and the hand
    slid 31 mm; the built-in robot's shoulder turns to 130 deg, as a person's does."""
    cfg = ParkingConfig().replace({**TRAVEL_LIMITED, "scenario.v_x_m_s": 2.0, "scenario.yaw_rad": 0.1})
    result = run_parking(cfg)
    s = result.summary
    assert s.failure is None, s.failure
    assert s.hand_slip_m < 5e-3
    assert abs(s.final_yaw_deg) < 2.0
    robot = build_robot_for(cfg)
    _, hi = robot.model.jnt_range[robot.model.joint("shoulder_left").id]
    q = result.simulation.column("q_shoulder_left_rad")
    assert np.degrees(hi) == pytest.approx(130.0, abs=0.01)
    assert q.max() > np.pi / 2  # it turns past where the old stop was
    assert q.max() < hi - 0.1  # and stays clear of its own


NO_LANDING_DAMPERS = {
    "controller.hold_d_tangential_landing_n_s_per_m": 0.0,
    "controller.hold_d_normal_landing_n_s_per_m": 0.0,
}


def _holds_sideways_hands_within_5_mm_but_not_without(v_x: float, v_y: float, without: dict[str, float]) -> None:
    """The default parks the travel-limited arrival (v_x, v_y) with no bounce, its hands within
    5 mm of where they landed and its yaw within 2 deg; with the changes ``without`` it still
    parks, but its hands slip more than 5 mm."""
    arrival = {**TRAVEL_LIMITED, "scenario.v_x_m_s": v_x, "scenario.v_y_m_s": v_y}
    s = run_parking(ParkingConfig().replace(arrival)).summary
    assert s.failure is None, s.failure
    assert s.hand_slip_m < 5e-3
    assert abs(s.final_yaw_deg) < 2.0
    assert not s.touchdown.bounced
    other = run_parking(ParkingConfig().replace({**arrival, **without})).summary
    assert other.failure is None
    assert other.hand_slip_m > 5e-3


@pytest.mark.slow
@pytest.mark.parametrize("v_x, v_y", [(0.5, -0.175), (1.0716, 0.3)])
def test_the_landing_dampers_keep_sideways_hands_within_5_mm_of_where_they_landed(v_x, v_y):
    """|v_y| = 0.35 v_x at 0.5 m/s, and 0.3 m/s (the lateral bound) at B.1's speed: the first
    hand slides within 15 ms of its landing. With the hold's landing dampers (the default: along
    the wall, and on the pad's compression) each landed hand stays within 5 mm of where it
    touched, parks with no bounce and ends within 2 deg of yaw; without them they slide 7.9 and
    6.7 mm."""
    _holds_sideways_hands_within_5_mm_but_not_without(v_x, v_y, NO_LANDING_DAMPERS)


@pytest.mark.slow
@pytest.mark.parametrize("v_x, v_y", [(0.86, 0.3), (1.3, 0.3)])
def test_the_rest_s_spring_keeps_sideways_hands_where_they_rested(v_x, v_y):
    """80 kg at 0.3 m/s along the wall (0.35 v_x at 0.86 m/s): the landing slides little, but
    once the push has ramped out the unloaded hands went along the wall with the torso's turn
    as the pads sprang back and the arms' fold stopped (5.9 and 5.4 mm). Held along the wall
    where the rest found them (the default) they stay within 5 mm, and the torso, turning
    under them, still ends within 2 deg of yaw."""
    _holds_sideways_hands_within_5_mm_but_not_without(v_x, v_y, {"controller.hold_k_tangential_rest_n_per_m": 0.0})


@pytest.mark.slow
def test_the_damper_on_the_pads_lets_b4_keep_its_peak_force_with_the_damper_along_the_wall():
    """B.4 from free flight (67 kg, paper scaling): the damper along the wall alone holds the
    hands but puts the peak force past the bar (the touchdown peak rises through the oblique
    arm); with the damper on the pads' compression as well the peak is within it again, and the
    hands slip less than without either."""
    b4 = {"scenario.mass_kg": 67.0, "scenario.v_x_m_s": 1.0716, "scenario.v_y_m_s": 0.3, "scenario.duration_s": 1.5}
    results = {
        name: run_parking(ParkingConfig().replace({**b4, **changes}))
        for name, changes in (
            ("default", {}),
            ("along the wall only", {"controller.hold_d_normal_landing_n_s_per_m": 0.0}),
            ("neither", NO_LANDING_DAMPERS),
        )
    }
    peak = {name: next(c for c in r.quality_checks() if c.name.startswith("peak force")) for name, r in results.items()}
    assert peak["default"].passed, peak["default"]
    assert not peak["along the wall only"].passed, peak["along the wall only"]
    assert all(c.passed for c in results["default"].quality_checks())
    slip = {name: r.summary.hand_slip_m for name, r in results.items()}
    assert slip["default"] < 0.7 * slip["neither"], slip


@pytest.mark.slow
def test_a_fast_sideways_arrival_s_unloaded_hand_is_held_through_the_rest():
    """2 m/s drifting at 0.3 m/s: after the push an unloaded hand drifted along the wall as the
    arms folded while the hold gave way at rest (5.3 mm). Held through the rest, it stays
    within 5 mm of where it landed."""
    arrival = {**TRAVEL_LIMITED, "scenario.v_x_m_s": 2.0, "scenario.v_y_m_s": 0.3}
    s = run_parking(ParkingConfig().replace(arrival)).summary
    assert s.failure is None, s.failure
    assert s.hand_slip_m < 5e-3
    assert abs(s.final_yaw_deg) < 2.0
    assert not s.touchdown.bounced


@pytest.mark.slow
def test_a_hand_landing_after_the_first_meets_the_wall_no_faster_than_the_body():
    """1.03 m/s, yawed -0.09 rad, turning at -0.12 rad/s and drifting at -0.24 m/s: the right
    hand lands some 45 ms after the left. Driven on to the plan's touchdown speed while the
    left hand braked the body (``touchdown.trailing_reach_out``), its arm extended into the
    wall, its pad bottomed out at about 250 N and it bounced off; moving with the body it lands
    on a load like the first hand's and the arrival parks."""
    arrival = {"scenario.v_x_m_s": 1.03, "scenario.v_y_m_s": -0.24, "scenario.yaw_rad": -0.09}
    cfg = ParkingConfig().replace({**arrival, "scenario.yaw_rate_rad_s": -0.12})
    result = run_parking(cfg)
    s = result.summary
    assert s.failure is None, s.failure
    assert not s.touchdown.bounced
    peak = {a: result.simulation.column(f"fn_{a}_n").max() for a in ("left", "right")}
    assert peak["right"] < 1.2 * peak["left"]
    pushed = run_parking(cfg.replace({"touchdown.trailing_reach_out": True}))
    assert pushed.summary.touchdown.bounced
    assert pushed.simulation.column("fn_right_n").max() > 1.2 * pushed.simulation.column("fn_left_n").max()


@pytest.mark.slow
def test_the_approach_servo_holds_a_turned_turning_sideways_arrival_without_chattering():
    """The same arrival before contact: the servo tracks the body's velocity at each wrist, a
    target that moves with the torso's reaction to the servo's own force. Scaled by the wrist's
    apparent mass for an external force (1.4-1.7 times the relative one here), the right
    shoulder's torque alternated between its +-120 N m limits, 97 sign changes before contact;
    with the relative mass it stays within about 25 N m and changes sign a few times."""
    arrival = {"scenario.v_x_m_s": 1.03, "scenario.v_y_m_s": -0.24, "scenario.yaw_rad": -0.09}
    result = run_parking(ParkingConfig().replace({**arrival, "scenario.yaw_rate_rad_s": -0.12}))
    sim = result.simulation
    touching = np.flatnonzero((sim.column("fn_left_n") + sim.column("fn_right_n")) > 0.0)
    before = slice(0, int(touching[0]))
    for arm in ("left", "right"):
        tau = sim.column(f"tau_shoulder_{arm}_n_m")[before]
        assert np.abs(tau).max() < 50.0, arm
        assert int(np.sum(np.sign(tau[1:]) * np.sign(tau[:-1]) < 0)) <= 5, arm
