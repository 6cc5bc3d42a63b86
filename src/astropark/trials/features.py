"""Parking features (spec section 2), one definition for human, expected model and robot.

- ``v0_m_s``: torso normal velocity at contact (t = 0).
- ``peak_force_n``, ``peak_time_s``, ``peak_position_m``: f_max, t_h, x_h.
- ``stabilization_time_s`` (t_d): first time after the force peak at which the contact force is
  below ``f_stop_n`` *or* the torso speed is below ``v_stop_m_s`` (crossing time linearly
  interpolated between samples). ``nan`` if the record never gets there.
- ``parking_distance_m`` (s): the maximum torso displacement over [0, t_d] (the whole record if
  t_d is not reached). Parking ends at t_d by definition, so s does not depend on how long a
  record runs on after the stop (engineering choice).
- ``velocity_fluctuation_m_s2`` (a_min): the most negative torso acceleration over [0, t_d].
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..constants import F_STOP_N, V_STOP_M_S
from ..errors import FeatureError, require_positive
from .record import ParkingRecord


@dataclass(frozen=True)
class StopThresholds:
    """Thresholds of the stabilization time, as applied (spec section 2).

    Attributes:
        f_stop_n: force below which the body counts as stopped, N.
        v_stop_m_s: torso speed below which the body counts as stopped, m/s.
    """

    f_stop_n: float = F_STOP_N
    v_stop_m_s: float = V_STOP_M_S

    def __post_init__(self) -> None:
        require_positive("f_stop_n", self.f_stop_n)
        require_positive("v_stop_m_s", self.v_stop_m_s)


@dataclass(frozen=True)
class Features:
    """The features of one parking, SI units (field names carry them)."""

    v0_m_s: float
    peak_force_n: float
    peak_time_s: float
    peak_position_m: float
    stabilization_time_s: float
    stop_rule: str
    parking_distance_m: float
    velocity_fluctuation_m_s2: float
    f_stop_n: float
    v_stop_m_s: float

    #: The keys every JSON output uses (a stable contract).
    JSON_KEYS = (
        "v0_m_s",
        "peak_force_n",
        "peak_time_s",
        "stabilization_time_s",
        "parking_distance_m",
        "velocity_fluctuation_m_s2",
    )

    def to_json_dict(self) -> dict[str, float | None]:
        """The six contract keys, with ``None`` for a value that is not finite."""
        d = asdict(self)
        return {k: (float(d[k]) if math.isfinite(d[k]) else None) for k in self.JSON_KEYS}

    @classmethod
    def undefined(cls, thresholds: StopThresholds) -> Features:
        """The features of a record that has none (no contact force in it): every value nan."""
        nan = math.nan
        return cls(nan, nan, nan, nan, nan, "none", nan, nan, thresholds.f_stop_n, thresholds.v_stop_m_s)

    @property
    def stopped(self) -> bool:
        """True when the stabilization time was reached inside the record."""
        return math.isfinite(self.stabilization_time_s)


def _crossing_time(t: np.ndarray, y: np.ndarray, level: float, start: int) -> float:
    """First time at or after index ``start`` where ``y`` drops below ``level`` (interpolated)."""
    below = np.flatnonzero(y[start:] < level)
    if below.size == 0:
        return math.inf
    i = start + int(below[0])
    if i == start:
        return float(t[i])
    y0, y1 = y[i - 1], y[i]
    frac = (y0 - level) / (y0 - y1) if y0 != y1 else 0.0
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))


def extract_features(record: ParkingRecord, thresholds: StopThresholds | None = None) -> Features:
    """Compute the features of ``record`` (see module docstring for the definitions).

    Raises:
        FeatureError: if the record has no positive force peak.
    """
    th = thresholds or StopThresholds()
    t = record.time_s
    f = record.force_n
    x = record.position_m
    v = record.velocity_m_s
    a = record.acceleration_m_s2
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
        raise FeatureError(f"{record.label}: signals contain non-finite values")
    i_peak = int(np.argmax(f))
    f_max = float(f[i_peak])
    if f_max <= th.f_stop_n:
        raise FeatureError(f"{record.label}: no contact force above {th.f_stop_n:.3g} N")
    t_force = _crossing_time(t, f, th.f_stop_n, i_peak)
    t_speed = _crossing_time(t, np.abs(v), th.v_stop_m_s, i_peak)
    t_d = min(t_force, t_speed)
    rule = "force" if t_force <= t_speed else "speed"
    if not math.isfinite(t_d):
        t_d, rule = math.nan, "none"
        window = np.ones_like(t, dtype=bool)
    else:
        window = t <= t_d
        window[: i_peak + 1] = True
    x_end = float(np.interp(t_d, t, x)) if math.isfinite(t_d) else -math.inf
    a_end = float(np.interp(t_d, t, a)) if math.isfinite(t_d) else math.inf
    return Features(
        v0_m_s=float(np.interp(0.0, t, v)),
        peak_force_n=f_max,
        peak_time_s=float(t[i_peak]),
        peak_position_m=float(x[i_peak]),
        stabilization_time_s=float(t_d),
        stop_rule=rule,
        parking_distance_m=max(float(np.max(x[window])), x_end),
        velocity_fluctuation_m_s2=min(float(np.min(a[window])), a_end),
        f_stop_n=th.f_stop_n,
        v_stop_m_s=th.v_stop_m_s,
    )
