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

    def __post_init__(self) -> None:
        require_non_negative("k_n_n_per_rad", self.k_n_n_per_rad)
        require_non_negative("k_d_n_s_per_rad", self.k_d_n_s_per_rad)
        if not 0.0 <= self.min_share < 0.5:
            raise ParameterError(f"min_share must be in [0, 0.5), got {show(self.min_share)}")

    def split(
        self, f_x_n: float, yaw_rad: float, omega_rad_s: float, moment_ff_n_m: float, half_spacing_m: float
    ) -> dict[str, float]:
        """Per-arm normal forces, each >= 0, summing to ``f_x_n`` where possible.

        ``moment_ff_n_m`` is a yaw moment (counter-clockwise positive) the split must cancel,
        e.g. the tangential forces' moment; hands ``half_spacing_m`` either side of the torso.
        """
        # the wall's reaction f at lateral offset +-y turns the torso by +-y f: left CCW
        df = self.k_n_n_per_rad * yaw_rad + self.k_d_n_s_per_rad * omega_rad_s + moment_ff_n_m / (2 * half_spacing_m)
        half = 0.5 * f_x_n
        # each hand keeps at least min_share of the load: an unloaded hand lifts off the wall
        # and its re-touchdown is an impact (B.4: a 21 N spike on top of the peak force)
        lim = half - self.min_share * f_x_n
        df = max(-lim, min(lim, df))
        return {"left": half - df, "right": half + df}
