"""The compliant palm: a massless pad of progressive stiffness on each hand tip.

What meets the wall is the pad's surface, through the paper's IMPACT law; the pad carries the
same force to the hand. Its compression e (0 <= e < L, the travel) gives the force

    P(e, e') = (2 k L / pi) tan(pi e / (2 L)) + lam e e'

a spring of stiffness k at first touch that stiffens without bound toward the travel (it never
bottoms out hard) and a Hunt-Crossley damper lam e e' (no force jump at touchdown; it grows with
the compression). A hand landing at speed u with apparent mass m then stops over tens of
milliseconds with a peak near u sqrt(k m) instead of within a fraction of a millisecond: an
impact that a control loop of a few milliseconds, or one with tens of milliseconds of delay,
never has to react within (:func:`catch`).

The simulator integrates the pad with the IMPACT law in series
(:func:`astropark.simulation.contact.make_palm_solver`); the controller knows the same pad: a
hand's force pad reading gives its compression (:meth:`Palm.compression_m`), so the hand's
position on the wall is known while the pad gives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ParameterError


@dataclass(frozen=True)
class Palm:
    """One hand's pad (SI units). ``travel_m = 0``: no pad, the hand tip meets the wall itself.

    Attributes:
        stiffness_n_per_m: k, the pad's stiffness at first touch, N/m.
        damping_n_s_per_m2: lam, the Hunt-Crossley damping, N s/m^2 (force lam e e').
        travel_m: L, the compression at which the spring's force grows without bound, m.
    """

    stiffness_n_per_m: float = 0.0
    damping_n_s_per_m2: float = 0.0
    travel_m: float = 0.0

    def __post_init__(self) -> None:
        for name in ("stiffness_n_per_m", "damping_n_s_per_m2", "travel_m"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"palm {name} must be a finite number >= 0, got {v!r}")
        if self.travel_m > 0.0 and self.stiffness_n_per_m <= 0.0:
            raise ParameterError(f"palm stiffness_n_per_m must be > 0 with a travel, got {self.stiffness_n_per_m!r}")

    @property
    def compliant(self) -> bool:
        return self.travel_m > 0.0

    def elastic_force_n(self, e_m: float) -> float:
        """The spring's force at compression ``e_m``, N (inf at or beyond the travel)."""
        if e_m <= 0.0:
            return 0.0
        if e_m >= self.travel_m:
            return math.inf
        k, L = self.stiffness_n_per_m, self.travel_m
        return 2.0 * k * L / math.pi * math.tan(0.5 * math.pi * e_m / L)

    def compression_m(self, force_n: float) -> float:
        """The compression at which the spring carries ``force_n``, m (the inverse of
        :meth:`elastic_force_n`; 0 without a pad)."""
        if force_n <= 0.0 or not self.compliant:
            return 0.0
        k, L = self.stiffness_n_per_m, self.travel_m
        return 2.0 * L / math.pi * math.atan(0.5 * math.pi * force_n / (k * L))


@dataclass(frozen=True)
class Catch:
    """A hand of apparent mass m landing at speed u on its pad, pushed at a constant force
    (:func:`catch`), SI units: the peak pad force, the largest compression and whether the
    pad came off the wall (a bounce)."""

    peak_force_n: float
    max_compression_m: float
    bounced: bool


def deepest_compression_m(palm: Palm, mass_kg: float, speed_m_s: float, *, step_s: float = 1e-5) -> float:
    """How deep the pad gives when it stops a point mass ``mass_kg`` landing at ``speed_m_s``
    with nothing pushing (semi-implicit Euler, rigid wall), m: the compression at which the
    mass has come to rest. It never reaches the travel (the spring grows without bound)."""
    if not palm.compliant:
        raise ParameterError("deepest_compression_m needs a compliant palm (palm travel_m > 0)")
    e, v, lam, cap = 0.0, float(speed_m_s), palm.damping_n_s_per_m2, palm.travel_m * (1.0 - 1e-9)
    while v > 0.0:
        f = palm.elastic_force_n(e) + lam * e * v if e > 0.0 else 0.0
        v -= step_s * f / mass_kg
        e = min(e + step_s * max(v, 0.0), cap)
    return e


def landing_speed_m_s(palm: Palm, mass_kg: float, travel_share: float) -> float:
    """The fastest landing of a hand of apparent mass ``mass_kg`` that the pad stops within
    ``travel_share`` of its travel, m/s (bisection on :func:`deepest_compression_m`; the
    pad's own damping counts, nothing else does)."""
    if not palm.compliant:
        raise ParameterError("landing_speed_m_s needs a compliant palm (palm travel_m > 0)")
    if not 0.0 < travel_share < 1.0:
        raise ParameterError(f"travel_share must be in (0, 1), got {travel_share!r}")
    target = travel_share * palm.travel_m
    lo, hi = 0.0, 1.0
    while deepest_compression_m(palm, mass_kg, hi) < target:
        lo, hi = hi, 2.0 * hi
        if hi > 1e3:
            return math.inf
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if deepest_compression_m(palm, mass_kg, mid) < target else (lo, mid)
    return lo


def catch(palm: Palm, mass_kg: float, speed_m_s: float, push_n: float = 0.0, *, duration_s: float = 0.2) -> Catch:
    """The pad stopping a point mass ``mass_kg`` that lands at ``speed_m_s`` while pushed toward
    the wall with ``push_n`` (semi-implicit Euler at 1e-5 s, rigid wall): the model the
    touchdown plan uses to choose how fast a hand may land."""
    if not palm.compliant:
        raise ParameterError("catch needs a compliant palm (palm travel_m > 0)")
    h, e, v, t = 1e-5, 0.0, float(speed_m_s), 0.0
    peak, deepest, left = 0.0, 0.0, False
    lam = palm.damping_n_s_per_m2
    while t < duration_s:
        f = max(palm.elastic_force_n(e) + lam * e * v, 0.0) if e > 0.0 else 0.0
        v += h * (push_n - f) / mass_kg
        e = min(e + h * v, palm.travel_m * (1.0 - 1e-9))
        t += h
        peak, deepest = max(peak, f), max(deepest, e)
        if e < 0.0:
            left = True
            break
    return Catch(peak, deepest, left)
