"""From a measured :class:`~astropark.trial.Trial` to a :class:`~astropark.record.ParkingRecord`.

Steps (spec section 2):

1. **Noise floors** of force and position, estimated robustly from the second differences
   of the raw samples (for white noise, var(d2) = 6 sigma^2; the smooth signal contributes
   next to nothing at >= 100 Hz), with the median absolute deviation.
2. **Zero-phase low-pass filtering** (Butterworth, ``scipy.signal.sosfiltfilt``).
3. **Contact onset** (unless the trial's ``# contact_time_s:`` metadata gives it, as a
   simulated record does) by back-extrapolating the force ramp: a quadratic is fitted to the raw
   force between ``onset_low_fraction`` and ``onset_high_fraction`` of the peak (well above
   the noise, on the rising edge before the peak) and its zero crossing is the onset. A bare
   threshold would be late by (threshold / ramp slope) and would move with the noise.
   A constant sensor offset, estimated from the free-flight samples before contact, is
   removed first.
4. **Velocity and acceleration** by differentiating the filtered position (or by filtering
   the trial's own ``velocity_m_s`` column when it has one). The position is filtered
   extended by straight lines at both ends (the free flight before contact, the motion at the
   end), so a record that starts only 20 ms before contact gets no filter start-up transient.
5. The signals are re-sampled on a grid starting exactly at contact (t = 0, x = 0).
6. **Stop thresholds above the noise**: f_stop and v_stop are raised to
   ``noise_factor`` times the standard deviation of the filtered force and velocity noise
   where that exceeds the spec's 0.01 N / 0.01 m/s; the values applied are reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..errors import FeatureError, ParameterError, require_positive, show
from .features import Features, StopThresholds, extract_features
from .record import ParkingRecord
from .trial import Trial


@dataclass(frozen=True)
class PreprocessOptions:
    """Filtering, onset and threshold settings.

    Attributes:
        force_cutoff_hz: low-pass cut-off of the force, Hz.
        position_cutoff_hz: low-pass cut-off of the position (and velocity), Hz.
        filter_order: Butterworth order (applied forward and backward).
        onset_low_fraction: lower end of the ramp window, fraction of the peak force.
        onset_high_fraction: upper end of the ramp window, fraction of the peak force.
        min_peak_snr: the force peak must exceed this many noise standard deviations.
        noise_factor: stop thresholds are at least this many filtered-noise std devs.
        base_thresholds: the spec's stop thresholds, raised where the noise demands.
    """

    force_cutoff_hz: float = 25.0
    position_cutoff_hz: float = 8.0
    filter_order: int = 4
    onset_low_fraction: float = 0.04
    onset_high_fraction: float = 0.30
    min_peak_snr: float = 20.0
    noise_factor: float = 4.0
    base_thresholds: StopThresholds = StopThresholds()

    def __post_init__(self) -> None:
        require_positive("force_cutoff_hz", self.force_cutoff_hz)
        require_positive("position_cutoff_hz", self.position_cutoff_hz)
        require_positive("noise_factor", self.noise_factor)
        require_positive("min_peak_snr", self.min_peak_snr)
        if not isinstance(self.filter_order, int) or not 1 <= self.filter_order <= 8:
            raise ParameterError(f"filter_order must be an integer in 1..8, got {self.filter_order!r}")
        if not 0 < self.onset_low_fraction < self.onset_high_fraction < 1:
            raise ParameterError(
                "need 0 < onset_low_fraction < onset_high_fraction < 1, got "
                f"{show(self.onset_low_fraction)}, {show(self.onset_high_fraction)}"
            )


@dataclass(frozen=True, eq=False)
class PreparedTrial:
    """A cleaned trial: the record from contact, its features and what was applied.

    Attributes:
        record: signals from contact (t = 0, x = 0).
        features: features of ``record`` with ``thresholds``.
        thresholds: stop thresholds actually applied.
        onset_time_s: contact time on the trial's own clock, s.
        force_offset_n: sensor offset removed (free-flight median), N.
        force_noise_n: raw force noise std dev, N.
        position_noise_m: raw position noise std dev, m.
        velocity_noise_m_s: std dev of the velocity noise after filtering, m/s.
        rate_hz: sampling rate, Hz.
    """

    record: ParkingRecord
    features: Features
    thresholds: StopThresholds
    onset_time_s: float
    force_offset_n: float
    force_noise_n: float
    position_noise_m: float
    velocity_noise_m_s: float
    rate_hz: float


def noise_std(y: np.ndarray) -> float:
    """Robust white-noise standard deviation from the MAD of second differences."""
    d2 = np.diff(np.asarray(y, dtype=float), n=2)
    mad = float(np.median(np.abs(d2 - np.median(d2))))
    return 1.4826 * mad / math.sqrt(6.0)


def _lowpass(y: np.ndarray, cutoff_hz: float, rate_hz: float, order: int) -> np.ndarray:
    nyq = 0.5 * rate_hz
    if cutoff_hz >= nyq:
        raise ParameterError(f"cut-off {cutoff_hz} Hz must be below the Nyquist frequency {nyq} Hz")
    sos = signal.butter(order, cutoff_hz / nyq, output="sos")
    return signal.sosfiltfilt(sos, y)


def _extended(t: np.ndarray, y: np.ndarray, t0: float, pad_s: float, end_s: float = 0.05) -> tuple[np.ndarray, slice]:
    """``y`` extended by ``pad_s`` at both ends along straight lines: before, the free flight
    fitted over the samples before the contact onset ``t0``; after, the last ``end_s`` of the
    record. Zero-phase filtering of the extended signal has no start-up transient inside the
    record, however short the lead-in (odd-reflection padding would mirror the contact's
    deceleration into the free flight). Returns the extended signal and the record's slice in it.
    """
    dt = float(np.median(np.diff(t)))
    n = int(math.ceil(pad_s / dt))
    pre = np.flatnonzero(t < t0)
    pre = pre if pre.size >= 3 else np.arange(min(3, t.size))
    post = np.flatnonzero(t >= t[-1] - end_s)
    post = post if post.size >= 3 else np.arange(t.size - 3, t.size)
    a1, a0 = np.polyfit(t[pre] - t[0], y[pre], 1)
    b1, b0 = np.polyfit(t[post] - t[-1], y[post], 1)
    k = np.arange(1, n + 1) * dt
    head = a0 - a1 * k[::-1]
    tail = b0 + b1 * k
    return np.concatenate((head, y, tail)), slice(n, n + y.size)


def _filtered_noise_gain(cutoff_hz: float, rate_hz: float, order: int, derivative: bool) -> float:
    """Std dev of (filtfilt [+ d/dt]) output per unit std dev of white input noise."""
    sos = signal.butter(order, cutoff_hz / (0.5 * rate_hz), output="sos")
    w, h = signal.sosfreqz(sos, worN=8192, fs=rate_hz)
    power = np.abs(h) ** 4  # forward and backward pass
    if derivative:
        power = power * (2 * np.pi * w) ** 2
    # white noise of unit variance has one-sided PSD 2 / rate over [0, rate / 2]
    return math.sqrt(float(np.trapezoid(power, w)) * 2.0 / rate_hz)


def detect_onset(time_s: np.ndarray, force_n: np.ndarray, *, options: PreprocessOptions) -> tuple[float, float]:
    """Contact onset time (instrument clock, s) and the sensor offset removed (N).

    Raises:
        FeatureError: no contact, or no clean rising edge before the peak.
    """
    t = np.asarray(time_s, dtype=float)
    f_raw = np.asarray(force_n, dtype=float)
    rate = 1.0 / float(np.median(np.diff(t)))
    sigma = max(noise_std(f_raw), 1e-12)
    f = _lowpass(f_raw, options.force_cutoff_hz, rate, options.filter_order)
    i_pk = int(np.argmax(f))
    # Offset: median of the samples clearly before the rising edge (free flight).
    quiet = np.flatnonzero(f[:i_pk] > max(0.02 * f[i_pk], 5 * sigma))
    pre = f_raw[: max(int(quiet[0]) - int(0.02 * rate), 0)] if quiet.size else f_raw[:0]
    offset = float(np.median(pre)) if pre.size >= 20 else 0.0
    f = f - offset
    f_raw = f_raw - offset
    f_pk = float(f[i_pk])
    f_low = float(np.min(f))
    if -f_low > max(5.0 * f_pk, options.min_peak_snr * sigma):
        raise FeatureError(
            f"no contact found: the force is negative where the contact is (down to {f_low:.4g} N, peak "
            f"{f_pk:.3g} N): the sensor logs compression as negative; negate the force column"
        )
    if f_pk < options.min_peak_snr * sigma or f_pk <= 0:
        raise FeatureError(
            f"no contact found: peak force {f_pk:.3g} N is below {options.min_peak_snr:g} x noise ({sigma:.3g} N)"
        )
    lo = max(options.onset_low_fraction * f_pk, 5 * sigma)
    hi = max(options.onset_high_fraction * f_pk, 2 * lo)
    below = np.flatnonzero(f[: i_pk + 1] < lo)
    if below.size == 0:
        # The record starts inside contact: the onset is before the first sample.
        raise FeatureError("no contact found: the record starts with the force already high (no rising edge)")
    i_lo = int(below[-1]) + 1
    above = np.flatnonzero(f[i_lo : i_pk + 1] >= hi)
    i_hi = i_lo + (int(above[0]) if above.size else i_pk - i_lo)
    if i_hi - i_lo < 3:
        i_hi = min(i_lo + 3, i_pk)
    if i_hi - i_lo < 3:
        raise FeatureError("no contact found: the force ramp is too short to locate the onset")
    tt = t[i_lo : i_hi + 1] - t[i_lo]
    c2, c1, c0 = np.polyfit(tt, f_raw[i_lo : i_hi + 1], 2)
    root = math.nan
    if abs(c2) > 1e-12:
        disc = c1 * c1 - 4 * c2 * c0
        if disc >= 0:
            roots = sorted(((-c1 - math.sqrt(disc)) / (2 * c2), (-c1 + math.sqrt(disc)) / (2 * c2)))
            cands = [r for r in roots if r <= 1e-9 and 2 * c2 * r + c1 > 0]  # rising at the root
            if cands:
                root = max(cands)
    span = tt[-1]
    if not math.isfinite(root) or root < -2.0 * span:
        c1l, c0l = np.polyfit(tt, f_raw[i_lo : i_hi + 1], 1)
        if c1l <= 0:
            raise FeatureError("no contact found: the force does not rise before its peak")
        root = -c0l / c1l
    t0 = float(t[i_lo] + root)
    if t0 < t[0]:
        raise FeatureError("no contact found: the contact onset lies before the start of the record")
    return t0, offset


def prepare_trial(
    trial: Trial, *, options: PreprocessOptions | None = None, check_consistency: bool = True
) -> PreparedTrial:
    """Detect contact, filter, differentiate and extract the features of ``trial``.

    With ``check_consistency`` (the default) a trial whose units or mass look wrong is refused
    with the likely cause (:mod:`astropark.trials.consistency`).
    """
    opt = options or PreprocessOptions()
    t = trial.time_s
    rate = trial.rate_hz
    if "contact_time_s" in trial.metadata:  # a simulated record knows its contact: no detection
        t0, offset = float(trial.metadata["contact_time_s"]), 0.0
        if not t[0] <= t0 < t[-1]:
            raise FeatureError(f"{trial.source}: contact_time_s {t0:g} s lies outside the record")
    else:
        t0, offset = detect_onset(t, trial.force_n, options=opt)
    f_filt = _lowpass(trial.force_n - offset, opt.force_cutoff_hz, rate, opt.filter_order)
    # position (and a velocity column) are filtered extended along the free flight before
    # contact and the motion at the end: a record may start only 20 ms before contact
    pad_s = 4.0 / opt.position_cutoff_hz
    x_ext, inner = _extended(t, trial.position_m, t0, pad_s)
    x_filt = _lowpass(x_ext, opt.position_cutoff_hz, rate, opt.filter_order)[inner]
    if trial.velocity_m_s is not None:
        v_ext, inner = _extended(t, trial.velocity_m_s, t0, pad_s)
        v_filt = _lowpass(v_ext, opt.position_cutoff_hz, rate, opt.filter_order)[inner]
        # A white-noise estimate of the column overstates the noise of a column that is itself
        # a derivative of the position (its noise is high-pass, removed by the filter): the
        # column is never taken as noisier than differentiating the position would be.
        v_noise = min(
            noise_std(trial.velocity_m_s)
            * _filtered_noise_gain(opt.position_cutoff_hz, rate, opt.filter_order, derivative=False),
            noise_std(trial.position_m)
            * _filtered_noise_gain(opt.position_cutoff_hz, rate, opt.filter_order, derivative=True),
        )
    else:
        v_filt = np.gradient(x_filt, t)
        v_noise = noise_std(trial.position_m) * _filtered_noise_gain(
            opt.position_cutoff_hz, rate, opt.filter_order, derivative=True
        )
    a_filt = np.gradient(v_filt, t)
    f_noise = noise_std(trial.force_n)
    f_noise_filtered = f_noise * _filtered_noise_gain(opt.force_cutoff_hz, rate, opt.filter_order, derivative=False)
    base = opt.base_thresholds
    thresholds = StopThresholds(
        f_stop_n=max(base.f_stop_n, opt.noise_factor * f_noise_filtered),
        v_stop_m_s=max(base.v_stop_m_s, opt.noise_factor * v_noise),
    )
    dt = 1.0 / rate
    n = int(math.floor((t[-1] - t0) / dt)) + 1
    t_rel = np.arange(n) * dt
    t_abs = t0 + t_rel
    x_rel = np.interp(t_abs, t, x_filt) - float(np.interp(t0, t, x_filt))
    record = ParkingRecord(
        time_s=t_rel,
        force_n=np.interp(t_abs, t, f_filt),
        position_m=x_rel,
        velocity_m_s=np.interp(t_abs, t, v_filt),
        acceleration_m_s2=np.interp(t_abs, t, a_filt),
        mass_kg=trial.mass_kg,
        label=trial.source,
        metadata=dict(trial.metadata),
    )
    features = extract_features(record, thresholds)
    if check_consistency:
        from .consistency import check_consistency as _check

        _check(record, features, trial.source)
    return PreparedTrial(
        record=record,
        features=features,
        thresholds=thresholds,
        onset_time_s=t0,
        force_offset_n=offset,
        force_noise_n=f_noise,
        position_noise_m=noise_std(trial.position_m),
        velocity_noise_m_s=v_noise,
        rate_hz=rate,
    )
