"""The force-optimal stop: constant deceleration within the expected model's travel.

For a body of mass m at speed v (the speed the controller follows, the centre of mass from free
flight) with d = s_target - s of travel left (s its travel since contact; s_target the
expected model's, the same travel the other policies are given), the least constant force
that stops it there is m v^2 / (2 d); applied as feedback (recomputed each tick) it holds the
deceleration constant and is the physical lower bound on the peak force of any stop within
that travel, about m v0^2 / (2 s_target) (= the work-energy bound). A linear ramp over
``ramp_s`` (20 ms) starts it from zero at contact, and it is capped at ``cap`` x that bound as
the remaining travel vanishes. Rest as the humanoid's, once stopped.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...expected.model import ExpectedModelParams
from ...expected.scaling import travel_m as model_travel_m
from .rest import RestRamp

#: Ramp-in time of the min-force stop, s.
RAMP_S = 0.02


@dataclass
class MinForceLaw:
    """m v^2 / (2 (s_target - s)), ramped in and capped (module docstring)."""

    mass_kg: float
    travel_target_m: float
    bound_n: float
    rest: RestRamp
    ramp_s: float = RAMP_S
    cap: float = 2.0

    @classmethod
    def tuned(cls, expected: ExpectedModelParams, rest: RestRamp) -> MinForceLaw:
        """Stopping within the expected model's travel (its mass and contact speed)."""
        s_t = model_travel_m(expected)
        m, v0 = expected.mass_kg, expected.v0_m_s
        return cls(m, s_t, m * v0 * v0 / (2.0 * s_t), rest)

    def braking_force_n(self, v_m_s: float, left_m: float) -> float:
        """The force that stops the mass at speed ``v_m_s`` in ``left_m`` at constant deceleration, N."""
        return self.mass_kg * v_m_s**2 / (2.0 * left_m)

    @property
    def press_until_s(self) -> float:
        return self.ramp_s

    def reset(self) -> None:
        self.rest.reset()

    def total_force(
        self, time_s: float, v_m_s: float, travel_m: float, *, rest_v_m_s: float | None = None
    ) -> tuple[float, float, float, float]:
        self.rest.update(time_s, v_m_s if rest_v_m_s is None else rest_v_m_s, time_s >= self.ramp_s)
        left = max(self.travel_target_m - travel_m, 1e-4)
        f = self.braking_force_n(max(v_m_s, 0.0), left)
        f = min(f, self.cap * self.bound_n) * min(1.0, time_s / self.ramp_s)
        return self.rest.apply(time_s, v_m_s, f), f, v_m_s, 1.0
