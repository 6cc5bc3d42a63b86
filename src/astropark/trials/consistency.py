"""Physical consistency of a prepared trial: catch wrong units or a wrong mass before they
turn into plausible-looking nonsense.

The body comes to rest against the wall, so the contact force's impulse matches the momentum
it had: J = integral of f dt ~ m v0 (a little less when the hands and forearms are stopped
before the load comes on: 0.92 for the reference human). A position in millimetres makes v0
and s 1000 times too large and J / (m v0) 1000 times too small; a force in kilonewtons makes
f_max and J 1000 times too small. The checks name the likely cause and the fix; pass
``check_consistency=False`` (``--no-consistency-check``) to accept a trial anyway.
"""

from __future__ import annotations

import numpy as np

from ..errors import TrialFormatError
from ..formatting import format_number as _fmt
from .features import Features
from .record import ParkingRecord

#: Plausible ranges for a person or a robot parking by hand (SI).
V0_RANGE_M_S = (0.02, 10.0)
DISTANCE_RANGE_M = (0.002, 3.0)
PEAK_FORCE_RANGE_N = (0.5, 5e4)
MASS_RANGE_KG = (5.0, 1000.0)
#: Accepted range of J / (m v0).
IMPULSE_RATIO_RANGE = (0.5, 1.5)


class TrialConsistencyError(TrialFormatError):
    """A trial is not physically consistent; the message names the likely cause and the fix."""


def check_consistency(record: ParkingRecord, features: Features, source: str) -> None:
    """Raise :class:`TrialConsistencyError` if the trial's units or mass look wrong."""
    m, v0, s, f = record.mass_kg, features.v0_m_s, features.parking_distance_m, features.peak_force_n
    impulse = float(np.trapezoid(np.clip(record.force_n, 0.0, None), record.time_s))
    momentum = m * abs(v0)
    ratio = impulse / momentum if momentum > 0 else float("inf")
    override = "(or pass --no-consistency-check to accept the trial as it is)"
    numbers = (
        f"v0 = {_fmt(v0)} m/s, s = {_fmt(s)} m, f_max = {_fmt(f)} N, impulse {_fmt(impulse)} N s "
        f"for m v0 = {_fmt(momentum)} kg m/s"
    )
    lo, hi = IMPULSE_RATIO_RANGE
    for unit, factor in (("millimetres", 1e3), ("centimetres", 1e2)):
        if v0 > V0_RANGE_M_S[1] and lo <= ratio * factor <= hi:
            short = "mm" if factor == 1e3 else "cm"
            raise TrialConsistencyError(
                f"{source}: position looks like {unit} ({numbers}): add '# position_units: {short}' to the file or "
                f"pass --position-units {short} {override}"
            )
    if lo <= ratio * 1e3 <= hi and v0 <= V0_RANGE_M_S[1]:
        raise TrialConsistencyError(
            f"{source}: force looks like kilonewtons ({numbers}): add '# force_units: kN' to the file or pass "
            f"--force-units kN {override}"
        )
    if not lo <= ratio <= hi:
        raise TrialConsistencyError(
            f"{source}: the contact impulse does not match the momentum ({numbers}, ratio {ratio:.3g}; a body that "
            f"stops gives about 1): check the mass (mass_kg, --mass-kg) and the force and position units {override}"
        )
    for name, value, (a, b), unit in (
        ("v0", v0, V0_RANGE_M_S, "m/s"),
        ("parking distance", s, DISTANCE_RANGE_M, "m"),
        ("peak force", f, PEAK_FORCE_RANGE_N, "N"),
        ("mass", m, MASS_RANGE_KG, "kg"),
    ):
        if not a <= value <= b:
            raise TrialConsistencyError(
                f"{source}: {name} {_fmt(value)} {unit} is outside the plausible range {a:g}-{b:g} {unit} for a "
                f"person or robot parking ({numbers}) {override}"
            )
