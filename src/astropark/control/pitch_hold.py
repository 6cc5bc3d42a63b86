"""The spatial robot's shoulder-pitch hold: each arm kept in the torso's x-y plane.

The planar controller drives the shoulders and elbows in that plane. On the spatial robot each
arm also turns about the torso's y axis at its shoulder (``shoulder_pitch_{arm}``); its drive
holds the arm in the plane with a joint PD, tau = -k_p q - k_d q', within the shoulder's torque
and speed limits. That stiffness out of the plane is what carries the hands' vertical friction
to the body: with the hands on the wall, it is how a vertical drift is stopped (the attitude
about x and y is not controlled: that needs a grasp).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import require_non_negative


@dataclass(frozen=True)
class PitchHold:
    """A joint PD to zero pitch (SI units)."""

    kp_n_m_per_rad: float
    kd_n_m_s_per_rad: float

    def __post_init__(self) -> None:
        require_non_negative("kp_n_m_per_rad", self.kp_n_m_per_rad)
        require_non_negative("kd_n_m_s_per_rad", self.kd_n_m_s_per_rad)

    def torque_n_m(self, q_rad: float, qd_rad_s: float) -> float:
        """The drive's torque at pitch ``q_rad`` turning at ``qd_rad_s``, N m."""
        return -self.kp_n_m_per_rad * q_rad - self.kd_n_m_s_per_rad * qd_rad_s
