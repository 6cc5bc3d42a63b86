"""How numbers print, in every table, message and report: one definition.

:func:`format_number` gives a number to a few significant digits; a missing or undefined value
prints as ``-``, an infinite one as ``inf`` or ``-inf``, and a value below the noise floor the
caller names (a yaw of 1e-14 rad, a speed of 1e-18 m/s) as ``0``.
"""

from __future__ import annotations

import math
from numbers import Real


def format_number(x: object, digits: int = 4, *, floor: float = 0.0) -> str:
    """``x`` to ``digits`` significant digits (``-`` for None or nan, ``inf``/``-inf``, ``0`` where
    ``|x| < floor``); anything that is not a number prints as ``str(x)``."""
    if x is None:
        return "-"
    if isinstance(x, bool) or not isinstance(x, Real):
        return str(x)
    v = float(x)
    if math.isnan(v):
        return "-"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if abs(v) < floor:
        return "0"
    return f"{v:.{digits}g}"
