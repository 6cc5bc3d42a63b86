"""Normal force mapping (eqs. 12-13): the expected model's force and velocity after contact."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import ControllerConfig
from ..expected.model import ExpectedModelParams, model_state, model_state_at

_DEFAULTS = ControllerConfig()


@dataclass(frozen=True)
class NormalForceMap:
    """Desired normal force and velocity from the expected model (eqs. 12-13).

    Elastic phase: the model's force trajectory k x_model(t). Damping phase (engineering
    choice, ``damping_law=True``): the model's damping law applied to the measured torso
    velocity, c(t) max(v, 0). It equals the model's force whenever the robot follows the
    model; it keeps braking a robot that lags behind the model after the model's own force has
    faded (where a multiplicative lambda has no authority left); and it vanishes when the
    robot stops, so a stopped robot is never pushed off the wall.
    """

    params: ExpectedModelParams
    damping_law: bool = _DEFAULTS.damping_law

    @property
    def peak_time_s(self) -> float:
        """Time of the model's force peak (at or after t_s), s."""
        t = np.linspace(0.0, max(5.0 * self.params.t_s_s, 1.5), 6001)
        f, _, _, _ = model_state(self.params, t)
        return float(t[int(np.argmax(f))])

    def desired(self, time_s: float, v_m_s: float | None = None) -> tuple[float, float]:
        """(total normal force N, expected torso velocity m/s) at ``time_s`` after contact."""
        force, _, v_d, _ = model_state_at(self.params, time_s)
        p = self.params
        if self.damping_law and v_m_s is not None and time_s >= p.t_s_s:
            force = (p.c_ts_n_s_per_m + p.s_c_n_s_per_m2 * (time_s - p.t_s_s)) * max(v_m_s, 0.0)
        return force, v_d
