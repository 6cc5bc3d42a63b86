"""The planar lateral bound: how much sideways speed two hands on a flat wall can stop.

Friction f_y at the hands stops the body's sideways momentum m v_y, but it acts d_x ahead of
the centre of mass, so it also turns the body by d_x f_y. In the plane the only moment that can
cancel it is a normal-force difference across the hands' half-spacing d_y, and that difference
is at most the total normal force F. Over the parking the angular momentum must come back to
zero, so

    m v_y * mean(d_x) <= d_y * integral(F dt) = d_y * m v_x,

where the mean of d_x is taken over the time friction acts, weighted by the force (the hands
carry friction in proportion to their load). The arms fold as the body travels, so d_x(t) =
d_x0 - s(t) shortens and the bound rises late in the parking. The sideways speed a parking can
stop is then at most

    |v_y| / v_x <= d_y / mean_F(d_x0 - s(t)).

A grasp (a torsion about the wall normal through the hand) lifts the bound; on a flat wall
nothing else can.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError, require_positive


def lateral_bound_ratio(
    d_x0_m: float, d_y_m: float, time_s: np.ndarray, force_n: np.ndarray, travel_m: np.ndarray
) -> float:
    """The largest |v_y| / v_x two hands can stop in the plane (module docstring).

    Args:
        d_x0_m: the hands' lever ahead of the centre of mass at first contact, m.
        d_y_m: the hands' half-spacing across the wall, m.
        time_s, force_n, travel_m: the parking's force profile (total normal force, N) and the
            body's travel since contact (m) on the same times (an expected model's, for a
            bound known before the run).

    Returns:
        The ratio (inf if the levers fold to nothing while the force acts).
    """
    require_positive("d_x0_m", d_x0_m)
    require_positive("d_y_m", d_y_m)
    t, f, s = (np.asarray(a, dtype=float) for a in (time_s, force_n, travel_m))
    if not (t.shape == f.shape == s.shape) or t.size < 2:
        raise ParameterError("time_s, force_n and travel_m need the same length, at least 2")
    f = np.clip(f, 0.0, None)
    impulse = float(np.trapezoid(f, t))
    if impulse <= 0.0:
        raise ParameterError("force_n has no impulse: no friction can act")
    lever = float(np.trapezoid(f * np.clip(d_x0_m - s, 0.0, None), t)) / impulse
    return d_y_m / lever if lever > 0.0 else math.inf
