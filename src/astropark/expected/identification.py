"""Fitting the expected model to a human trial (spec section 3).

- ``paper``: eqs. 9-11 exactly: t_s = 0.75 t_h; k_e = f_max / x_h; c_ts by force continuity
  at t_s with the *model's* closed-form x(t_s), v(t_s) (the data-based value is reported too);
  s_c from the momentum balance over [t_s, t_d] of the trial's velocity, written with
  (t - t_s) to match the damping law.
- ``refined``: starts from the paper's values and minimises, over (k_e, t_s, s_c) in log
  coordinates with Nelder-Mead (c_ts stays tied to k_e and t_s by force continuity, eq. 10,
  so the refined model keeps the paper's continuous force), the squared relative deviations of the four Gamma parts
  from their ideal values (alpha, beta, gamma, eta) plus a small weight on the normalised
  RMS errors of the force and position curves (which keeps the curve shape human-like and
  the problem well posed). The mass and v0 are the trial's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import integrate, optimize

from ..constants import ALPHA, BETA, ETA, GAMMA_S_WEIGHT
from ..errors import FitError, ParameterError
from ..metrics.score import ParkingScore, score
from ..trials.features import Features, extract_features
from ..trials.preprocess import PreparedTrial
from .model import ExpectedModelParams, model_state, simulate

Method = Literal["paper", "refined"]
METHODS: tuple[str, ...] = ("paper", "refined")


@dataclass(frozen=True, eq=False)
class FitResult:
    """An identified expected model and how well it reproduces its trial.

    Attributes:
        method: ``paper`` or ``refined``.
        params: the fitted parameters.
        features: the fitted model's features (same thresholds as the trial's).
        score: Gamma of the model against the trial.
        c_ts_data_n_s_per_m: eq. 10 evaluated with the trial's own x(t_s), v(t_s).
        paper_params: the ``paper`` method's parameters (the refined fit's start).
        iterations: optimiser function evaluations (0 for ``paper``).
    """

    method: str
    params: ExpectedModelParams
    features: Features
    score: ParkingScore
    c_ts_data_n_s_per_m: float
    paper_params: ExpectedModelParams
    iterations: int = 0


def _paper_params(prepared: PreparedTrial) -> tuple[ExpectedModelParams, float]:
    rec, feat = prepared.record, prepared.features
    if not feat.stopped:
        raise FitError(f"{rec.label}: the trial never reaches its stabilization time; cannot apply eq. 11")
    if feat.peak_position_m <= 0:
        raise FitError(f"{rec.label}: displacement at the force peak is {feat.peak_position_m:.4g} m; eq. 9 needs > 0")
    t_s = 0.75 * feat.peak_time_s
    k = feat.peak_force_n / feat.peak_position_m
    m, v0 = rec.mass_kg, feat.v0_m_s
    w = math.sqrt(k / m)
    if w * t_s >= math.pi / 2:
        raise FitError(f"{rec.label}: t_s = 0.75 t_h = {t_s:.4g} s is past the model's maximum compression")
    x_s = v0 / w * math.sin(w * t_s)
    v_s = v0 * math.cos(w * t_s)
    c_ts = k * x_s / v_s
    x_data = float(np.interp(t_s, rec.time_s, rec.position_m))
    v_data = float(np.interp(t_s, rec.time_s, rec.velocity_m_s))
    c_ts_data = k * x_data / v_data if v_data > 0 else math.nan
    t_d = feat.stabilization_time_s
    sel = (rec.time_s >= t_s) & (rec.time_s <= t_d)
    tt = np.concatenate(([t_s], rec.time_s[sel], [t_d]))
    vv = np.interp(tt, rec.time_s, rec.velocity_m_s)
    int_v = float(integrate.trapezoid(vv, tt))
    int_tv = float(integrate.trapezoid((tt - t_s) * vv, tt))
    s_c = (m * v_data - c_ts * int_v) / int_tv
    if s_c < 0:
        raise FitError(
            f"{rec.label}: eq. 11 gives a negative damping slope s_c = {s_c:.4g} N s/m^2 "
            "(the trial decelerates less than constant damping c_ts would)"
        )
    return ExpectedModelParams(m, v0, k, t_s, c_ts, s_c), c_ts_data


def _evaluate(params: ExpectedModelParams, prepared: PreparedTrial) -> tuple[Features, ParkingScore]:
    duration = max(prepared.record.duration_s, 1.5 * prepared.features.stabilization_time_s)
    rec = simulate(params, duration_s=duration, rate_hz=5000.0)
    feats = extract_features(rec, prepared.thresholds)
    sc = score(rec, prepared.record, human_features=prepared.features, robot_features=feats, s_max_m=math.inf)
    return feats, sc


def _curve_errors(params: ExpectedModelParams, prepared: PreparedTrial) -> tuple[float, float]:
    rec, feat = prepared.record, prepared.features
    sel = rec.time_s <= feat.stabilization_time_s
    f, x, _, _ = model_state(params, rec.time_s[sel])
    ef = float(np.sqrt(np.mean((f - rec.force_n[sel]) ** 2))) / feat.peak_force_n
    ex = float(np.sqrt(np.mean((x - rec.position_m[sel]) ** 2))) / feat.parking_distance_m
    return ef, ex


def fit_expected_model(
    prepared: PreparedTrial,
    *,
    method: Method = "refined",
    curve_weight: float = 0.05,
    max_evaluations: int = 3000,
) -> FitResult:
    """Identify the expected model from a prepared trial.

    Args:
        prepared: the trial after :func:`astropark.preprocess.prepare_trial`.
        method: ``paper`` (eqs. 9-11) or ``refined`` (see module docstring).
        curve_weight: weight of the curve errors in the refined objective.
        max_evaluations: cap on the refined optimiser's function evaluations.

    Raises:
        ParameterError: unknown method.
        FitError: the trial does not support the identification.
    """
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    paper, c_ts_data = _paper_params(prepared)
    if method == "paper":
        feats, sc = _evaluate(paper, prepared)
        return FitResult("paper", paper, feats, sc, c_ts_data, paper, 0)

    m, v0 = paper.mass_kg, paper.v0_m_s
    ideal = np.array([ALPHA, BETA, GAMMA_S_WEIGHT, ETA])

    def unpack(z: np.ndarray) -> ExpectedModelParams | None:
        k, t_s, s_c = (float(v) for v in np.exp(z))
        w = math.sqrt(k / m)
        if w * t_s >= math.pi / 2:
            return None
        c = math.sqrt(k * m) * math.tan(w * t_s)  # eq. 10: the force stays continuous at t_s
        try:
            return ExpectedModelParams(m, v0, k, t_s, c, s_c)
        except ParameterError:
            return None

    rejected: dict[str, int] = {}

    def objective(z: np.ndarray) -> float:
        p = unpack(z)
        if p is None:
            rejected["its elastic phase ends past maximum compression"] = 1 + rejected.get(
                "its elastic phase ends past maximum compression", 0
            )
            return 1e6
        try:
            _, sc = _evaluate(p, prepared)
        except (ValueError, ArithmeticError):
            rejected["it could not be evaluated"] = 1 + rejected.get("it could not be evaluated", 0)
            return 1e6
        if sc.failed:
            why = sc.failure.kind.value if sc.failure is not None else "failed"
            rejected[why] = 1 + rejected.get(why, 0)
            return 1e3
        parts = np.array([sc.gamma_f, sc.gamma_t, sc.gamma_s, sc.gamma_v])
        ef, ex = _curve_errors(p, prepared)
        return float(np.sum(((parts - ideal) / ideal) ** 2) + curve_weight * (ef * ef + ex * ex))

    # Multi-start Nelder-Mead: the objective has separate basins in t_s (a short elastic
    # phase with strong damping growth, or a long one), so start from the paper's t_s = 0.75 t_h
    # and from 0.6, 0.9 and 1.05 t_h, keep the best, and restart it once with a fresh simplex.
    t_h = prepared.features.peak_time_s
    starts = [paper.t_s_s] + [f * t_h for f in (0.6, 0.9, 1.05)]
    nfev = 0
    res = None
    per_start = max(max_evaluations // (2 * len(starts)), 50)
    for t_s0 in starts:
        z0 = np.log([paper.k_n_per_m, t_s0, max(paper.s_c_n_s_per_m2, 1e-3)])
        if unpack(z0) is None:
            continue
        r = optimize.minimize(
            objective, z0, method="Nelder-Mead", options={"maxfev": per_start, "xatol": 1e-7, "fatol": 1e-12}
        )
        nfev += int(r.nfev)
        if res is None or r.fun < res.fun:
            res = r
    if res is None:
        raise FitError(f"{prepared.record.label}: no valid starting point for the refined fit")
    res = optimize.minimize(
        objective, res.x, method="Nelder-Mead", options={"maxfev": max_evaluations // 2, "xatol": 1e-7, "fatol": 1e-12}
    )
    nfev += int(res.nfev)
    assert res is not None
    best = unpack(res.x)
    if best is None or not math.isfinite(res.fun) or res.fun >= 1e3:
        common = sorted(rejected.items(), key=lambda kv: -kv[1])
        why = "; ".join(f"{reason} ({n} of {nfev} tried)" for reason, n in common[:3]) or "none was valid"
        raise FitError(
            f"{prepared.record.label}: the refined fit found no expected model that parks like this trial: {why}. "
            "Check that the record goes on until the body is at rest, or use --method paper (eqs. 9-11)"
        )
    feats, sc = _evaluate(best, prepared)
    return FitResult("refined", best, feats, sc, c_ts_data, paper, nfev)


__all__ = ["FitResult", "METHODS", "fit_expected_model"]
