"""The paper's controller as printed (eqs. 12-23), read faithfully.

- Force mapping: the expected model's force trajectory f(t) from contact (eq. 12), no damping
  law on the measured velocity.
- Velocity mapping from contact, the incremental PD of eq. 22 with the paper's gains
  (k_p = 20, k_d = 0.01): d_lambda_k = k_p (e_k - e_{k-1}) + k_d (e_k - 2 e_{k-1} + e_{k-2}),
  lambda_k = lambda_{k-1} + d_lambda_k, lambda_0 = 1 (eq. 23), with e = v - v_d: the sign the
  spec fixes, lambda grows when the robot is faster than the model. lambda is kept >= 0 (the
  hands cannot pull); the paper gives no other bound.
- No rest: the paper does not say what happens once the robot has stopped; the model's force
  fades by itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..force_map import NormalForceMap


@dataclass
class PaperLaw:
    """f(t) x lambda, lambda by the incremental PD from contact (module docstring)."""

    expected: NormalForceMap
    k_p_s_per_m: float = 20.0
    k_d_s_per_m: float = 0.01
    _lam: float = field(default=1.0, init=False)
    _e: list[float] = field(default_factory=list, init=False)

    @property
    def press_until_s(self) -> float:
        return self.expected.peak_time_s

    def reset(self) -> None:
        self._lam = 1.0
        self._e = []

    def total_force(
        self, time_s: float, v_m_s: float, travel_m: float, *, rest_v_m_s: float | None = None
    ) -> tuple[float, float, float, float]:
        f, v_d = self.expected.desired(time_s)
        e = v_m_s - v_d
        if len(self._e) >= 1:
            e1 = self._e[-1]
            e2 = self._e[-2] if len(self._e) >= 2 else e1
            self._lam = max(0.0, self._lam + self.k_p_s_per_m * (e - e1) + self.k_d_s_per_m * (e - 2.0 * e1 + e2))
        self._e = [*self._e[-1:], e]
        return self._lam * f, f, v_d, self._lam
