"""The torso's planar coordinates read from a free joint's quaternion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from astropark.simulation.torso import attitude_quat, roll_pitch_rad, set_torso_yaw, torso_yaw_rad, yaw_from_quat

IDS = {"torso_yaw_qpos": -1, "torso_quat_qpos": 3}


def _quat(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """q = q_z(yaw) q_y(pitch) q_x(roll), (w, x, y, z)."""

    def mul(a, b):
        w1, x1, y1, z1 = a
        w2, x2, y2, z2 = b
        return np.array(
            [
                w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            ]
        )

    qz = (math.cos(yaw / 2), 0, 0, math.sin(yaw / 2))
    qy = (math.cos(pitch / 2), 0, math.sin(pitch / 2), 0)
    qx = (math.cos(roll / 2), math.sin(roll / 2), 0, 0)
    return mul(mul(qz, qy), qx)


@pytest.mark.parametrize(("yaw", "pitch", "roll"), [(0.3, 0.0, 0.0), (-0.2, 0.05, -0.04), (0.1, -0.3, 0.2)])
def test_euler_angles_come_back_from_the_quaternion(yaw, pitch, roll):
    qpos = np.zeros(7)
    qpos[3:7] = _quat(yaw, pitch, roll)
    assert torso_yaw_rad(qpos, IDS) == pytest.approx(yaw, abs=1e-12)
    assert roll_pitch_rad(qpos, IDS) == pytest.approx((roll, pitch), abs=1e-12)
    assert yaw_from_quat(*qpos[3:7]) == pytest.approx(yaw, abs=1e-12)


def test_setting_the_yaw_of_a_free_torso_writes_a_unit_quaternion():
    qpos = np.zeros(7)
    set_torso_yaw(qpos, IDS, -0.4)
    assert np.linalg.norm(qpos[3:7]) == pytest.approx(1.0)
    assert torso_yaw_rad(qpos, IDS) == pytest.approx(-0.4)
    assert roll_pitch_rad(qpos, IDS) == (0.0, 0.0)


def test_a_planar_torso_has_its_yaw_in_qpos_and_no_roll_or_pitch():
    ids = {"torso_yaw_qpos": 2, "torso_quat_qpos": -1}
    qpos = np.array([0.1, 0.2, 0.3])
    assert torso_yaw_rad(qpos, ids) == 0.3
    set_torso_yaw(qpos, ids, -0.1)
    assert qpos[2] == -0.1 and roll_pitch_rad(qpos, ids) == (0.0, 0.0)


def test_attitude_quat_is_the_z_y_x_product():
    np.testing.assert_allclose(attitude_quat(0.1, -0.3, 0.2), _quat(0.1, -0.3, 0.2), atol=1e-15)
