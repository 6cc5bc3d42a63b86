"""Saturation-aware torques: the arm's wish J^T F shared out within its drives' limits.

Each drive gives its peak torque when it brakes (torque against its joint's motion) and
less when it drives, falling linearly to zero at its no-load speed (the torque-speed
envelope of :mod:`astropark.config.actuators`).

:func:`allocate` gives the normal force priority: the normal part of J^T F (the push on the
wall and the hand hold along the normal) is scaled down only if it alone exceeds a limit, and
the tangential part (friction control and the hold along the wall) gets what is left, scaled by
the largest factor in [0, 1] that keeps every joint within its limit. Nothing integrates, so
nothing winds up: each tick starts from the wish.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def available_torque_n_m(wish_n_m: float, qd_rad_s: float, peak_n_m: float, no_load_rad_s: float) -> float:
    """The torque magnitude a drive of peak torque ``peak_n_m`` and no-load speed
    ``no_load_rad_s`` gives in the direction of ``wish_n_m`` at joint rate ``qd_rad_s``: the
    peak when it brakes, falling linearly to zero at the no-load speed when it drives."""
    if wish_n_m * qd_rad_s <= 0.0 or not math.isfinite(no_load_rad_s):
        return peak_n_m
    return peak_n_m * max(0.0, 1.0 - abs(qd_rad_s) / no_load_rad_s)


@dataclass(frozen=True)
class JointLimits:
    """One arm's (shoulder, elbow) peak torques, N m, and no-load speeds, rad/s (inf: none)."""

    torque_n_m: tuple[float, float]
    speed_rad_s: tuple[float, float] = (math.inf, math.inf)

    def available_n_m(self, wish_n_m: float, joint: int, qd_rad_s: float) -> float:
        """The torque magnitude joint ``joint`` can give in the direction of ``wish_n_m``."""
        return available_torque_n_m(wish_n_m, qd_rad_s, self.torque_n_m[joint], self.speed_rad_s[joint])

    def bounds(self, joint: int, qd_rad_s: float) -> tuple[float, float]:
        """The torques joint ``joint`` can give at rate ``qd_rad_s``: (lowest, highest), N m
        (``available_n_m`` in both directions: the one the joint moves in is the driving one)."""
        peak, no_load = self.torque_n_m[joint], self.speed_rad_s[joint]
        if qd_rad_s == 0.0 or not math.isfinite(no_load):
            return -peak, peak
        driving = peak * max(0.0, 1.0 - abs(qd_rad_s) / no_load)
        return (-peak, driving) if qd_rad_s > 0.0 else (-driving, peak)


def _largest_share(base: tuple[float, float], part: tuple[float, float], box: list[tuple[float, float]]) -> float:
    """The largest a in [0, 1] with base + a part inside ``box`` per joint (base must be inside)."""
    a = 1.0
    for (lo, hi), b, p in zip(box, base, part, strict=True):
        if p > 0.0:
            a = min(a, (hi - b) / p)
        elif p < 0.0:
            a = min(a, (lo - b) / p)
    return max(0.0, a)


def allocate(
    normal: tuple[float, float], tangential: tuple[float, float], limits: JointLimits, qd: tuple[float, float]
) -> tuple[tuple[float, float], bool]:
    """(torques, limited): s ``normal`` + alpha ``tangential``, s then alpha as large as the
    envelope allows in [0, 1], the normal part first (module docstring)."""
    wish = (normal[0] + tangential[0], normal[1] + tangential[1])
    box = [limits.bounds(0, qd[0]), limits.bounds(1, qd[1])]
    if box[0][0] <= wish[0] <= box[0][1] and box[1][0] <= wish[1] <= box[1][1]:  # within both
        return wish, False
    s_n = _largest_share((0.0, 0.0), normal, box)
    base = (s_n * normal[0], s_n * normal[1])
    alpha = _largest_share(base, tangential, box)
    return (base[0] + alpha * tangential[0], base[1] + alpha * tangential[1]), True


def scale_within(
    wish: tuple[float, float], limits: JointLimits, qd: tuple[float, float]
) -> tuple[tuple[float, float], bool]:
    """``wish`` scaled as a whole (its direction kept) to fit the limits; (torques, limited)."""
    s = _largest_share((0.0, 0.0), wish, [limits.bounds(i, qd[i]) for i in (0, 1)])
    return (s * wish[0], s * wish[1]), s < 1.0
