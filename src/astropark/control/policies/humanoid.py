"""The humanoid policy (default): the expected model's force, mapped.

The elastic phase maps the model's force open loop (lambda = 1); from the model's force peak
(``mapping_from_peak``) the velocity mapping scales it with lambda; the damping phase applies
the model's damping law to the measured velocity (:class:`~astropark.control.NormalForceMap`);
rest ramps the push out once the robot has stopped after t_s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..force_map import NormalForceMap
from ..velocity_mapping import VelocityMapping
from .rest import RestRamp


@dataclass
class HumanoidLaw:
    """Force mapping + velocity mapping from the peak + rest (module docstring)."""

    expected: NormalForceMap
    velocity: VelocityMapping
    rest: RestRamp
    mapping_from_peak: bool = True
    _elastic_phase_over: bool = field(default=False, init=False)
    _mapping_start_s: float | None = field(default=None, init=False)

    @property
    def press_until_s(self) -> float:
        if self._mapping_start_s is None:
            self._mapping_start_s = max(self.expected.params.t_s_s, self.expected.peak_time_s)
        return self._mapping_start_s

    def reset(self) -> None:
        self.velocity.reset()
        self.rest.reset()
        self._elastic_phase_over = False

    def total_force(
        self, time_s: float, v_m_s: float, travel_m: float, *, rest_v_m_s: float | None = None
    ) -> tuple[float, float, float, float]:
        f_x, v_d = self.expected.desired(time_s, v_m_s)
        if time_s >= self.expected.params.t_s_s:
            self._elastic_phase_over = True
        self.rest.update(time_s, v_m_s if rest_v_m_s is None else rest_v_m_s, self._elastic_phase_over)
        if self.mapping_from_peak and time_s < self.press_until_s:
            self.velocity.start(v_m_s, v_d)  # elastic phase: open-loop force mapping, lambda = 1
            lam = 1.0
        else:
            lam = self.velocity.update(v_m_s, v_d)
        return self.rest.apply(time_s, v_m_s, lam * f_x), f_x, v_d, lam
