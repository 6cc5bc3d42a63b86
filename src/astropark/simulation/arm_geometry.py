"""The arms' planar geometry: link lengths, reach, the travel limit s_max and inverse kinematics."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import RobotConfig
from ..errors import ParameterError


@dataclass(frozen=True)
class ArmGeometry:
    """The arms as built (symmetric), SI units.

    Attributes:
        upper_arm_m, forearm_m, hand_m: link lengths, m.
        shoulder_y_m: lateral distance of each shoulder from the torso centre, m.
        elbow_limit_rad: elbow flexion limit, rad.
    """

    upper_arm_m: float
    forearm_m: float
    hand_m: float
    shoulder_y_m: float
    elbow_limit_rad: float


def reach(l1: float, l2: float, flexion: float) -> float:
    """Shoulder-to-wrist distance of a 2-link arm with the elbow flexed by ``flexion``."""
    return math.sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * math.cos(flexion))


def normal_reach(g: ArmGeometry, hand_offset_m: float, flexion: float) -> float:
    """Shoulder-to-wrist distance along the wall normal, the wrist ``hand_offset_m`` outside."""
    r = reach(g.upper_arm_m, g.forearm_m, flexion)
    if r <= hand_offset_m:
        return 0.0
    return math.sqrt(r * r - hand_offset_m**2)


def travel_limit_m(g: ArmGeometry, robot: RobotConfig) -> float:
    """Geometric travel limit s_max: torso travel until the elbow reaches its flexion limit.

    The hand stays square to the wall at its contact point, so the wrist is fixed
    ``hand_offset_m`` outside the shoulder line; the torso advances by the loss of the
    shoulder-wrist reach along the normal.
    """
    return normal_reach(g, robot.hand_offset_m, robot.initial_elbow_flexion_rad) - normal_reach(
        g, robot.hand_offset_m, g.elbow_limit_rad
    )


def lateral_room_m(g: ArmGeometry, hand_offset_m: float, flexion_min_rad: float, normal_m: float) -> float:
    """How far along the wall the wrist can move from ``hand_offset_m`` outside the shoulder
    while ``normal_m`` ahead of it, with the elbow flexed by ``flexion_min_rad`` at least, m
    (either way: the reach is what limits it; 0 if it cannot)."""
    r_max = reach(g.upper_arm_m, g.forearm_m, flexion_min_rad)
    return max(math.sqrt(max(r_max * r_max - normal_m * normal_m, 0.0)) - hand_offset_m, 0.0)


def arm_ik(
    g: ArmGeometry,
    hand_offset_m: float,
    side: str,
    shoulder_xy: np.ndarray,
    wall_x: float,
    yaw: float,
    lead_m: float = 0.0,
) -> tuple[float, float, float]:
    """Joint angles (shoulder, elbow, wrist) putting the hand square on the wall, ``hand_offset_m``
    outside the shoulder and ``lead_m`` further along the wall's +y."""
    l1, l2, l3 = g.upper_arm_m, g.forearm_m, g.hand_m
    out = hand_offset_m if side == "left" else -hand_offset_m
    wrist = np.array([wall_x - l3, shoulder_xy[1] + out + lead_m])
    d = wrist - shoulder_xy
    r = float(np.hypot(*d))
    c = (r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1 < c < 1:
        raise ParameterError(f"the {side} hand cannot reach the wall (reach {r:.3f} m)")
    flex = math.acos(c)
    sgn = 1.0 if side == "left" else -1.0  # elbows bend outward
    base = math.atan2(d[1], d[0])
    inner = math.atan2(l2 * math.sin(flex), l1 + l2 * math.cos(flex))
    phi1 = base + sgn * inner  # absolute upper-arm angle
    q1 = phi1 - yaw
    q2 = -sgn * flex
    q3 = -(yaw + q1 + q2)  # hand absolute angle 0: square to the wall
    return q1, q2, q3
