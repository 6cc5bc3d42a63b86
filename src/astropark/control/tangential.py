"""Tangential control (eqs. 14-16): the hands' push along the wall."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import ControllerConfig
from ..errors import require_non_negative, require_positive

_DEFAULTS = ControllerConfig()


@dataclass(frozen=True)
class TangentialControl:
    """f_y = k_f f_x, the wall's reaction opposing the torso's tangential velocity (eqs. 14-16).

    k_f (engineering choice) follows eq. 16 read as a feedback law: k_f = v_y / v_x, so that
    the tangential and normal speeds fall in proportion and reach zero together (the paper's
    "v_y = k_f v_x"). It is capped by ``k_f_max`` (< mu_k, so the hands never slide) and by the
    yaw-moment budget the controller passes in: the friction at hands d_x ahead of the torso
    turns it, and the differential normal force over the hands' lateral spacing can cancel at
    most f_y <= f_x d_y / d_x of it. That budget (about 0.27 for this robot's arms) is the
    physical reason for the paper's remark that about 30 % of v_x can be parked.
    """

    k_f_max: float = _DEFAULTS.k_f_max
    v_min_m_s: float = _DEFAULTS.tangential_v_min_m_s

    def __post_init__(self) -> None:
        require_non_negative("k_f_max", self.k_f_max)
        require_positive("v_min_m_s", self.v_min_m_s)

    def k_f(self, v_x_m_s: float, v_y_m_s: float, budget: float | tuple[float, float] = math.inf) -> float:
        """Signed ratio f_y / f_x (positive pushes the wall along +y); ``budget``: its cap
        either way, or its (lowest, highest) values (hands led toward the drift cancel more
        moment one way than the other)."""
        lo, hi = budget if isinstance(budget, tuple) else (-budget, budget)
        lo, hi = max(lo, -self.k_f_max), min(hi, self.k_f_max)
        ratio = v_y_m_s / max(v_x_m_s, self.v_min_m_s)
        if lo > hi:  # no room either way: no tangential push
            return 0.0
        return max(lo, min(hi, ratio))

    def force_y(
        self, f_x_n: float, v_x_m_s: float, v_y_m_s: float, budget: float | tuple[float, float] = math.inf
    ) -> float:
        """Tangential force the hands exert on the wall, N."""
        return f_x_n * self.k_f(v_x_m_s, v_y_m_s, budget)
