"""Velocity mapping (eqs. 20-23): the adaptive compensation factor lambda.

The paper's gains (Section V.B.2) are k_p = 20 s/m and k_d = 0.01 s/m; they are the defaults
of :class:`astropark.config.ControllerConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..config import ControllerConfig
from ..errors import ParameterError, require_non_negative, show

_DEFAULTS = ControllerConfig()


@dataclass
class VelocityMapping:
    """Adaptive compensation factor lambda (eqs. 20-23), positional form, output clamped.

    Defaults are the paper's gains, k_p = 20 s/m and k_d = 0.01 s/m, acting on
    e = v - r_0 v_d: the robot's velocity against the model's velocity profile scaled by the
    ratio r_0 = v / v_d at the moment the mapping starts (:meth:`start`; lambda_0 = 1 there, as
    in eq. 23). The scaled profile keeps the model's deceleration shape and reaches zero with
    the model, so a robot that lags at the end is still braked.
    """

    k_p_s_per_m: float = _DEFAULTS.velocity_kp_s_per_m
    k_d_s_per_m: float = _DEFAULTS.velocity_kd_s_per_m
    lambda_min: float = _DEFAULTS.lambda_min
    lambda_max: float = _DEFAULTS.lambda_max
    _e_prev: float = field(default=0.0, init=False)
    _r0: float = field(default=1.0, init=False)
    value: float = field(default=1.0, init=False)

    def __post_init__(self) -> None:
        require_non_negative("k_p_s_per_m", self.k_p_s_per_m)
        require_non_negative("k_d_s_per_m", self.k_d_s_per_m)
        require_non_negative("lambda_min", self.lambda_min)
        if not self.lambda_max > max(1.0, self.lambda_min):
            raise ParameterError(f"lambda_max must exceed 1 and lambda_min, got {show(self.lambda_max)}")

    def reset(self) -> None:
        self._e_prev = 0.0
        self._r0 = 1.0
        self.value = 1.0

    def start(self, v_m_s: float, v_expected_m_s: float) -> None:
        """(Re)start the mapping here: lambda = 1, reference profile scaled to the current velocity."""
        self.reset()
        if v_expected_m_s > 1e-6:
            self._r0 = v_m_s / v_expected_m_s

    def update(self, v_m_s: float, v_expected_m_s: float) -> float:
        e = v_m_s - self._r0 * v_expected_m_s
        lam = 1.0 + self.k_p_s_per_m * e + self.k_d_s_per_m * (e - self._e_prev)
        self._e_prev = e
        self.value = min(self.lambda_max, max(self.lambda_min, lam))
        return self.value
