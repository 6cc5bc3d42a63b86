"""The paper's expected model: a two-phase variable spring-damper (spec section 3, eqs. 1-11).

``m x'' + c(t) x' + k(t) x = 0`` from x(0) = 0, x'(0) = v0, contact force f = c x' + k x:

1. elastic phase, 0 <= t < t_s: c = 0, k = k_e, so x = (v0/w) sin(w t), w = sqrt(k_e/m);
2. damping phase, t >= t_s: k = 0, c(t) = c_ts + s_c (t - t_s).

Both phases are solved in closed form. In the damping phase m v' = -c(t) v gives
``v = v_s exp(-(a tau + b tau^2))`` with tau = t - t_s, a = c_ts/m, b = s_c/(2m), and
``x = x_s + v_s I(tau)`` where ``I`` is the Gaussian integral written with the scaled
complementary error function ``erfcx`` so that it neither overflows nor cancels.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import special

from ..errors import ParameterError, checked_replace, require_non_negative, require_positive, show
from ..trials.features import Features, StopThresholds, extract_features
from ..trials.record import ParkingRecord


@dataclass(frozen=True)
class ExpectedModelParams:
    """Parameters of the expected model, SI units.

    Attributes:
        mass_kg: moving mass m, kg.
        v0_m_s: normal velocity at contact, m/s (> 0: toward the wall).
        k_n_per_m: elastic-phase stiffness k_e, N/m.
        t_s_s: end of the elastic phase t_s, s. Must lie before the elastic phase's maximum
            compression (w t_s < pi/2), or the body would already be moving back.
        c_ts_n_s_per_m: damping at the start of the damping phase, N s/m.
        s_c_n_s_per_m2: growth rate of the damping, N s/m per s (N s/m^2 in the paper's
            loose units), >= 0.
    """

    mass_kg: float
    v0_m_s: float
    k_n_per_m: float
    t_s_s: float
    c_ts_n_s_per_m: float
    s_c_n_s_per_m2: float

    def __post_init__(self) -> None:
        require_positive("mass_kg", self.mass_kg)
        require_positive("v0_m_s", self.v0_m_s)
        require_positive("k_n_per_m", self.k_n_per_m)
        require_positive("t_s_s", self.t_s_s)
        require_non_negative("c_ts_n_s_per_m", self.c_ts_n_s_per_m)
        require_non_negative("s_c_n_s_per_m2", self.s_c_n_s_per_m2)
        if self.c_ts_n_s_per_m == 0 and self.s_c_n_s_per_m2 == 0:
            raise ParameterError("c_ts_n_s_per_m and s_c_n_s_per_m2 cannot both be 0 (the body would never stop)")
        if self.omega_rad_s * self.t_s_s >= math.pi / 2:
            raise ParameterError(
                f"t_s_s={show(self.t_s_s)} is past the elastic phase's maximum compression "
                f"(pi / 2 / w = {math.pi / 2 / self.omega_rad_s:.4g} s)"
            )

    @property
    def omega_rad_s(self) -> float:
        """Elastic-phase natural frequency w = sqrt(k_e / m), rad/s."""
        return math.sqrt(self.k_n_per_m / self.mass_kg)

    @property
    def x_ts_m(self) -> float:
        """Displacement at t_s (closed form), m."""
        return self.v0_m_s / self.omega_rad_s * math.sin(self.omega_rad_s * self.t_s_s)

    @property
    def v_ts_m_s(self) -> float:
        """Velocity at t_s (closed form), m/s."""
        return self.v0_m_s * math.cos(self.omega_rad_s * self.t_s_s)

    def to_json_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}

    def with_mass(self, mass_kg: float) -> ExpectedModelParams:
        """The same motion x(t), v(t) for another mass: k, c_ts and s_c scale with m, so
        the force scales by ``mass_kg / self.mass_kg``."""
        require_positive("mass_kg", mass_kg)
        r = mass_kg / self.mass_kg
        return self.replace(
            mass_kg=mass_kg,
            k_n_per_m=self.k_n_per_m * r,
            c_ts_n_s_per_m=self.c_ts_n_s_per_m * r,
            s_c_n_s_per_m2=self.s_c_n_s_per_m2 * r,
        )

    def replace(self, **changes: float) -> ExpectedModelParams:
        """A copy with some fields changed (validated again)."""
        return checked_replace(self, "expected-model", **changes)


def _damping_integral(tau: np.ndarray, a: float, b: float) -> np.ndarray:
    """I(tau) = integral_0^tau exp(-(a u + b u^2)) du for a >= 0, b >= 0, stably."""
    tau = np.asarray(tau, dtype=float)
    if b <= 0.0:
        if a <= 0.0:
            return tau.copy()
        return -np.expm1(-a * tau) / a
    sb = math.sqrt(b)
    z0 = a / (2.0 * sb)
    z1 = z0 + sb * tau
    return (
        math.sqrt(math.pi) / (2.0 * sb) * (special.erfcx(z0) - np.exp(-(a * tau + b * tau * tau)) * special.erfcx(z1))
    )


def model_state(
    params: ExpectedModelParams, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form (force N, position m, velocity m/s, acceleration m/s^2) at ``time_s`` >= 0."""
    t = np.asarray(time_s, dtype=float)
    p = params
    m, w = p.mass_kg, p.omega_rad_s
    x = np.empty_like(t)
    v = np.empty_like(t)
    f = np.empty_like(t)
    el = t < p.t_s_s
    te = t[el]
    x[el] = p.v0_m_s / w * np.sin(w * te)
    v[el] = p.v0_m_s * np.cos(w * te)
    f[el] = p.k_n_per_m * x[el]
    tau = t[~el] - p.t_s_s
    a = p.c_ts_n_s_per_m / m
    b = p.s_c_n_s_per_m2 / (2.0 * m)
    v_s = p.v_ts_m_s
    v[~el] = v_s * np.exp(-(a * tau + b * tau * tau))
    x[~el] = p.x_ts_m + v_s * _damping_integral(tau, a, b)
    f[~el] = (p.c_ts_n_s_per_m + p.s_c_n_s_per_m2 * tau) * v[~el]
    return f, x, v, -f / m


def model_state_at(params: ExpectedModelParams, time_s: float) -> tuple[float, float, float, float]:
    """Scalar twin of :func:`model_state` for one time (the controller's per-tick call).

    Same closed forms, evaluated with ``math`` (about 10x faster than numpy on one sample);
    the tests check the two agree.
    """
    p = params
    m, w, t = p.mass_kg, p.omega_rad_s, max(float(time_s), 0.0)
    if t < p.t_s_s:
        x = p.v0_m_s / w * math.sin(w * t)
        f = p.k_n_per_m * x
        return f, x, p.v0_m_s * math.cos(w * t), -f / m
    tau = t - p.t_s_s
    a = p.c_ts_n_s_per_m / m
    b = p.s_c_n_s_per_m2 / (2.0 * m)
    decay = math.exp(-(a * tau + b * tau * tau))
    v = p.v_ts_m_s * decay
    if b <= 0.0:
        integral = -math.expm1(-a * tau) / a if a > 0 else tau
    else:
        sb = math.sqrt(b)
        z0 = a / (2.0 * sb)
        integral = (
            math.sqrt(math.pi) / (2.0 * sb) * (float(special.erfcx(z0)) - decay * float(special.erfcx(z0 + sb * tau)))
        )
    f = (p.c_ts_n_s_per_m + p.s_c_n_s_per_m2 * tau) * v
    return f, p.x_ts_m + p.v_ts_m_s * integral, v, -f / m


def speed_stop_time_s(params: ExpectedModelParams, v_stop_m_s: float) -> float:
    """Time at which the model's speed falls to ``v_stop_m_s`` (closed form), s."""
    require_positive("v_stop_m_s", v_stop_m_s)
    p = params
    if v_stop_m_s >= p.v_ts_m_s:
        # reached in the elastic phase: v0 cos(w t) = v_stop
        return math.acos(min(v_stop_m_s / p.v0_m_s, 1.0)) / p.omega_rad_s
    a = p.c_ts_n_s_per_m / p.mass_kg
    b = p.s_c_n_s_per_m2 / (2.0 * p.mass_kg)
    rhs = math.log(p.v_ts_m_s / v_stop_m_s)
    tau = rhs / a if b == 0 else (-a + math.sqrt(a * a + 4 * b * rhs)) / (2 * b)
    return p.t_s_s + tau


def simulate(
    params: ExpectedModelParams,
    *,
    duration_s: float | None = None,
    rate_hz: float = 10_000.0,
    label: str = "expected",
) -> ParkingRecord:
    """Sample the expected model from contact.

    Args:
        params: the model.
        duration_s: length of the record, s. Default: 1.25 x the time at which the speed
            falls to 0.001 m/s, and at least 1.5 s.
        rate_hz: sampling rate, Hz.
        label: record label.
    """
    require_positive("rate_hz", rate_hz)
    if duration_s is None:
        duration_s = max(1.5, 1.25 * speed_stop_time_s(params, 1e-3))
    require_positive("duration_s", duration_s)
    n = int(round(duration_s * rate_hz)) + 1
    t = np.arange(n) / rate_hz
    f, x, v, a = model_state(params, t)
    return ParkingRecord(
        time_s=t, force_n=f, position_m=x, velocity_m_s=v, acceleration_m_s2=a, mass_kg=params.mass_kg, label=label
    )


def model_features(
    params: ExpectedModelParams,
    *,
    thresholds: StopThresholds | None = None,
    duration_s: float | None = None,
    rate_hz: float = 10_000.0,
) -> Features:
    """Features of the simulated model, by the same code as a trial's."""
    return extract_features(simulate(params, duration_s=duration_s, rate_hz=rate_hz), thresholds)
