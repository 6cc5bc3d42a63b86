"""Attitude control (eqs. 17-19): the differential normal force between the hands."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import ControllerConfig
from ..errors import ParameterError, require_non_negative, show

_DEFAULTS = ControllerConfig()


@dataclass(frozen=True)
class AttitudeControl:
    """Differential normal force delta_f = k_n theta + k_d omega (eqs. 17-19)."""

    k_n_n_per_rad: float = _DEFAULTS.attitude_kn_n_per_rad
    k_d_n_s_per_rad: float = _DEFAULTS.attitude_kd_n_s_per_rad
    min_share: float = _DEFAULTS.attitude_min_share
    min_force_n: float = _DEFAULTS.attitude_min_force_n

    def __post_init__(self) -> None:
        require_non_negative("min_force_n", self.min_force_n)
        require_non_negative("k_n_n_per_rad", self.k_n_n_per_rad)
        require_non_negative("k_d_n_s_per_rad", self.k_d_n_s_per_rad)
        if not 0.0 <= self.min_share < 0.5:
            raise ParameterError(f"min_share must be in [0, 0.5), got {show(self.min_share)}")

    def split(
        self,
        f_x_n: float,
        yaw_rad: float,
        omega_rad_s: float,
        moment_ff_n_m: float,
        levers_y_m: tuple[float, float],
    ) -> dict[str, float]:
        """Per-arm normal forces, each >= 0, summing to ``f_x_n`` where possible.

        ``moment_ff_n_m`` is a yaw moment (counter-clockwise positive) the split must cancel,
        e.g. the tangential forces' moment; ``levers_y_m`` the left and the right hand's
        position along the wall relative to the torso, m (left > right; hands straight ahead of
        the shoulders: +-d_y). The yaw PD asks the difference k_n theta + k_d omega across the
        hands' half-spacing, as eqs. 17-19 do for hands either side of the torso.
        """
        y_l, y_r = levers_y_m
        span = max(y_l - y_r, 1e-6)
        # the wall's reaction f at y turns the torso by y f (left: CCW): the normal forces'
        # moment y_l f_l + y_r f_r must be the PD's (-span (k_n theta + k_d omega)) less the
        # moment to cancel
        moment = -span * (self.k_n_n_per_rad * yaw_rad + self.k_d_n_s_per_rad * omega_rad_s) - moment_ff_n_m
        left = (moment - y_r * f_x_n) / span
        # each hand keeps at least min_share of the load: an unloaded hand lifts off the wall
        # and its re-touchdown is an impact (B.4: a 21 N spike on top of the peak force)
        floor_l, floor_r = self.floors_n(f_x_n, levers_y_m)
        lo, hi = floor_l, f_x_n - floor_r
        left = max(lo, min(hi, left)) if hi >= lo else 0.5 * f_x_n
        return {"left": left, "right": f_x_n - left}

    def floors_n(self, f_x_n: float, levers_y_m: tuple[float, float]) -> tuple[float, float]:
        """The least normal force the left and the right hand keep out of ``f_x_n``, N: a
        share ``min_share`` of it, and ``min_force_n`` where the hand's share of the moment-free
        split (kept within 25-75 %) is more. As the push fades at the end of a parking a share
        alone goes to nothing, and a pad held at no compression lifts; the moment-free split
        (even for hands either side of the torso, uneven for hands led toward the drift) keeps
        the floors from turning the torso themselves (on the envelope: 18 % of the parked runs
        end turning faster than 0.02 rad/s, against 30 % with even floors), and the 25 % keeps
        the hand near the torso's line loaded (with none, 6 of 200 draws bounced, against 2)."""
        y_l, y_r = levers_y_m
        span = y_l - y_r
        s_l = min(max(-y_r / span, 0.25), 0.75) if span > 0.0 else 0.5
        share = self.min_share * f_x_n
        return (
            max(share, min(self.min_force_n, s_l * f_x_n)),
            max(share, min(self.min_force_n, (1.0 - s_l) * f_x_n)),
        )

    def tangential_bounds(
        self, levers_y_m: tuple[float, float], d_x_m: float, budget: float, f_x_n: float
    ) -> tuple[float, float]:
        """The range of f_y / f_x whose yaw moment (the reaction -f_y at ``d_x_m`` ahead) the
        split of ``f_x_n`` can cancel with each hand above its floor, narrowed about its middle
        to ``budget`` of its width (the rest is left to the yaw PD)."""
        y_l, y_r = levers_y_m
        span = y_l - y_r
        if f_x_n > 0.0:
            floor_l, floor_r = self.floors_n(f_x_n, levers_y_m)
            share_l, share_r = floor_l / f_x_n, floor_r / f_x_n
        else:
            share_l = share_r = 0.5
        lo = (y_r + share_l * span) / d_x_m
        hi = (y_l - share_r * span) / d_x_m
        mid, half = 0.5 * (lo + hi), 0.5 * budget * (hi - lo)
        return mid - half, mid + half
