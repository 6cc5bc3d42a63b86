"""The task-space hand hold: a PD that keeps each hand tip at its contact point."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import ControllerConfig
from ..errors import require_non_negative

_DEFAULTS = ControllerConfig()


@dataclass(frozen=True)
class HandHold:
    """Task-space impedance that holds each hand tip at its contact point (engineering choice).

    J^T F alone leaves the arm's own closed-chain dynamics uncompensated: while the torso
    advances, the folding arm needs inertial forces, and where the mapped force cannot supply
    them (it starts from zero at contact) the hand is pulled off the wall and chatters. This
    PD on the tip's deviation from the point where it touched the wall (from kinematics and
    sensor readings) supplies them; at the wall it only adds -K times the penetration.
    """

    k_n_per_m: float = _DEFAULTS.hold_k_n_per_m
    d_n_s_per_m: float = _DEFAULTS.hold_d_n_s_per_m
    k_tangential_n_per_m: float = _DEFAULTS.hold_k_tangential_n_per_m
    d_tangential_n_s_per_m: float = _DEFAULTS.hold_d_tangential_n_s_per_m

    def __post_init__(self) -> None:
        for name in ("k_n_per_m", "d_n_s_per_m", "k_tangential_n_per_m", "d_tangential_n_s_per_m"):
            require_non_negative(name, getattr(self, name))

    def force(self, tip: np.ndarray, tip_velocity: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Hold force on the wall (x normal, y tangential), N.

        Along the wall the hold is a damper by default: a spring to the first contact point
        would, once friction has let the hand creep a few mm, push the wall the wrong way and
        undo the tangential braking (B.4: v_y left at 0.22 m/s with a 4000 N/m spring).
        """
        e = tip - anchor
        return np.array(
            [
                -self.k_n_per_m * e[0] - self.d_n_s_per_m * tip_velocity[0],
                -self.k_tangential_n_per_m * e[1] - self.d_tangential_n_s_per_m * tip_velocity[1],
            ]
        )
