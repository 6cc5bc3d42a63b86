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
