"""The arm actuators' limits: named sets with their sources, and per-joint overrides.

Each torque-controlled joint (shoulder, elbow) has a peak torque and a no-load speed. The
torque available is the peak torque when the joint brakes (torque against its motion) and falls
linearly to zero at the no-load speed when it drives (torque along its motion): the usual
torque-speed envelope of an electric joint drive (and, roughly, of a muscle).

Sets (``actuators.set``):

- ``robot-arm`` (default): a human-scale humanoid arm, the Unitree H1-2's published arm joint
  peak torques (shoulder about 120 N m, elbow about 120 N m; Unitree H1-2 product
  specification). Unitree does not publish its arm joints' speeds: the no-load speed 20 rad/s
  is an assumption.
- ``human``: adult maximal isometric joint torques, the middle of the ranges the engineering
  spec gives (elbow flexion 50-90 N m, shoulder flexion 60-110 N m): elbow 70 N m, shoulder
  85 N m; no-load speed 17 rad/s, the order of an unloaded adult elbow flexion (about
  1000 deg/s; an assumption of this package, not a measured value).
- ``unlimited``: no limits (the paper's assumption).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..constants import ACTUATED_JOINTS
from .sections import _Section

#: Named actuator sets: name -> {joint: (peak torque N m, no-load speed rad/s)}.
ACTUATOR_SETS: dict[str, dict[str, tuple[float, float]]] = {
    "robot-arm": {"shoulder": (120.0, 20.0), "elbow": (120.0, 20.0)},
    "human": {"shoulder": (85.0, 17.0), "elbow": (70.0, 17.0)},
    "unlimited": {"shoulder": (math.inf, math.inf), "elbow": (math.inf, math.inf)},
}


@dataclass(frozen=True)
class ActuatorConfig(_Section):
    """Torque and speed limits of the shoulder and elbow drives (both arms alike).

    Attributes:
        set: ``robot-arm``, ``human`` or ``unlimited`` (see the module docstring).
        shoulder_torque_n_m, elbow_torque_n_m: peak torque, N m; unset: the set's.
        shoulder_speed_rad_s, elbow_speed_rad_s: no-load speed, rad/s; unset: the set's.
        delay_s: actuation delay, s (0 to 0.1, rounded down to whole control periods): each
            torque command reaches the drives this long after the controller computed it (bus
            and drive latency); until the first one arrives the drives give no torque. The
            sensing delay is ``sensing.delay_s``; the loop's delay is their sum.
    """

    SECTION: ClassVar[str] = "actuators"
    set: str = "robot-arm"
    shoulder_torque_n_m: float | None = None
    elbow_torque_n_m: float | None = None
    shoulder_speed_rad_s: float | None = None
    elbow_speed_rad_s: float | None = None
    delay_s: float = 0.0

    def __post_init__(self) -> None:
        self._choice("set", tuple(ACTUATOR_SETS))
        self._non_negative("delay_s")
        if self.delay_s > 0.1:
            self._fail("delay_s", "at most 0.1 s")
        self._optional_positive("shoulder_torque_n_m", "elbow_torque_n_m", "shoulder_speed_rad_s", "elbow_speed_rad_s")

    def torque_limit_n_m(self, joint: str) -> float:
        """Peak torque of ``joint`` (``shoulder`` or ``elbow``), N m (inf: unlimited)."""
        own = getattr(self, f"{joint}_torque_n_m")
        return ACTUATOR_SETS[self.set][joint][0] if own is None else float(own)

    def speed_limit_rad_s(self, joint: str) -> float:
        """No-load speed of ``joint``, rad/s (inf: unlimited)."""
        own = getattr(self, f"{joint}_speed_rad_s")
        return ACTUATOR_SETS[self.set][joint][1] if own is None else float(own)

    @property
    def limited(self) -> bool:
        """True if any joint has a finite torque limit."""
        return any(math.isfinite(self.torque_limit_n_m(j)) for j in ACTUATED_JOINTS)
