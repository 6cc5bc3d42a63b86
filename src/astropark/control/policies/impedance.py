"""A plain Cartesian impedance: a spring-damper between the hands' contact points and the body.

F = k s + c v (clipped at 0: the hands cannot pull), v the speed the controller follows (the
centre of mass from free flight) and s its travel since contact. Tuning rule: critically
damped, c = 2 sqrt(k m), so the travel of a mass m arriving at v0 is v0 / (e w) with
w = sqrt(k / m); w is chosen so that it equals the expected model's travel s_e:
w = v0 / (e s_e). The damper gives c v0 at the instant of contact: an impedance stop is hardest
at touchdown, the opposite of the human's rising force. Rest as the humanoid's, once the robot
has stopped after 1 / w (the travel peak).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...expected.model import ExpectedModelParams
from ...expected.scaling import travel_m as model_travel_m
from .rest import RestRamp


@dataclass
class ImpedanceLaw:
    """F = k s + c v at the hands, critically damped (module docstring)."""

    k_n_per_m: float
    c_n_s_per_m: float
    rest: RestRamp

    @classmethod
    def tuned(cls, expected: ExpectedModelParams, rest: RestRamp) -> ImpedanceLaw:
        """Critically damped, stopping a mass m from v0 within the expected model's travel."""
        m, v0 = expected.mass_kg, expected.v0_m_s
        w = v0 / (math.e * model_travel_m(expected))
        return cls(m * w * w, 2.0 * m * w, rest)

    @property
    def press_until_s(self) -> float:
        return 0.0  # the damper pushes from the first instant

    def reset(self) -> None:
        self.rest.reset()

    def total_force(
        self, time_s: float, v_m_s: float, travel_m: float, *, rest_v_m_s: float | None = None
    ) -> tuple[float, float, float, float]:
        w = 2.0 * self.k_n_per_m / self.c_n_s_per_m  # = sqrt(k / m) for critical damping
        self.rest.update(time_s, v_m_s if rest_v_m_s is None else rest_v_m_s, time_s >= 1.0 / w)
        f = max(0.0, self.k_n_per_m * travel_m + self.c_n_s_per_m * v_m_s)
        return self.rest.apply(time_s, v_m_s, f), f, v_m_s, 1.0
