"""Time-to-contact braking: hold the rate of change of tau constant (Lee 1976).

D. N. Lee, "A theory of visual control of braking based on information about time-to-
collision", Perception 5 (1976) 437-459: an observer closing on a target can brake from tau, the
time to reach it at the present speed, alone, by holding its rate of change constant.

Here the "target" is the stop point: with x = s_target - s the travel left (s_target the
expected model's travel, as for the other policies) and v the speed, tau = x / v and
dtau/dt = -1 + x a / v^2 under a deceleration a. Holding dtau/dt = -k takes
a = (1 - k) v^2 / x, so the force is m (1 - k) v^2 / x. On a point mass the stop point is
reached at rest at t = x0 / (k v0) for any 0 < k < 1 (x = x0 (1 - k v0 t / x0)^(1/k)):

- k = 1/2 is the constant deceleration, the min-force stop (:mod:`.min_force`);
- k < 1/2 brakes harder at first, with a peak (1 - k) m v0^2 / x0 at contact, and the
  deceleration fades to zero as the body comes to rest: a soft arrival;
- k > 1/2 would end with an unbounded deceleration.

``controller.tau_dot`` sets k (default 0.4, a soft arrival; this package's choice, not a value
from the paper). Ramp-in, cap and rest as the min-force stop's.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...expected.model import ExpectedModelParams
from ...expected.scaling import travel_m as model_travel_m
from .min_force import MinForceLaw
from .rest import RestRamp


@dataclass
class TauDotLaw(MinForceLaw):
    """m (1 - k) v^2 / (s_target - s): constant dtau/dt = -k (module docstring)."""

    tau_dot: float = 0.4

    @classmethod
    def tuned_k(cls, expected: ExpectedModelParams, rest: RestRamp, tau_dot: float) -> TauDotLaw:
        """Braking to rest at the expected model's travel with dtau/dt = -``tau_dot``."""
        s_t = model_travel_m(expected)
        m, v0 = expected.mass_kg, expected.v0_m_s
        return cls(m, s_t, (1.0 - tau_dot) * m * v0 * v0 / s_t, rest, tau_dot=tau_dot)

    def braking_force_n(self, v_m_s: float, left_m: float) -> float:
        return self.mass_kg * (1.0 - self.tau_dot) * v_m_s**2 / left_m
