"""The quality bar: is a robot parking as good as its expected model asks? One implementation,
used by ``run``, ``study``, ``sweep`` and the report.

- Every run: parked (no failure); peak force, t_d and s within tolerance of the expected
  model; touchdown peak at most 1.5 x the expected peak.
- At the human's own mass and speed (study B.1), tighter tolerances (2 %, 3 %, 5 %), Gamma
  against the human in [0.98, 1.05], hand slip under 5 mm and |final yaw| under 1 deg.
- Elsewhere, 3 %, 5 %, 5 %.
- With a tangential speed (study B.4): at rest along the wall (|v_y| < 0.01 m/s), |yaw| under
  2 deg, both hands on the wall (gap <= 0.5 mm), and, for hands straight ahead of the
  shoulders, the hand on the side the robot drifts toward pushing harder (Fig. 24). Hands led
  toward the drift (``touchdown.lateral_lead_share``) share the load instead: the wall's force
  passes through the centre of mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .failure import REST_SPEED_M_S, SQUARE_YAW_DEG
from .summary import RunSummary


@dataclass(frozen=True)
class Check:
    """One line of the bar: a measured value against its limit.

    Attributes:
        name: the line's full name, as the bar table prints it.
        value: the measured value, in ``unit``.
        limit: the limit, as text.
        passed: whether ``value`` is within ``limit``.
        label: a short name for verdict lines and narrow tables (``s``, ``slip``, ...).
        unit: how ``value`` reads: ``rel`` (a fraction, printed in %), ``x`` (a ratio), ``m``
            (printed in mm), ``deg``, ``m/s``, ``N`` or ``""`` (a plain number).
    """

    name: str
    value: float
    limit: str
    passed: bool
    label: str = ""
    unit: str = ""

    def brief(self) -> str:
        """The label and the value in its reading unit, e.g. ``s +12.6 %`` or ``slip 5.32 mm``."""
        return f"{self.label or self.name} {self.value_text()}"

    def value_text(self) -> str:
        """The value in its reading unit: ``+12.6 %``, ``5.32 mm``, ``0.41x``, ``0.00 deg``."""
        v = self.value
        if not math.isfinite(v):
            text = "n/a"
        elif self.unit == "rel":
            text = f"{100 * v:+.1f} %"
        elif self.unit == "x":
            text = f"{v:.2f}x"
        elif self.unit == "m":
            text = f"{1e3 * v:.2f} mm"
        elif self.unit == "deg":
            text = f"{v:.2f} deg"
        elif self.unit == "m/s":
            text = f"{v:.3f} m/s"
        elif self.unit == "N":
            text = f"{v:+.1f} N"
        else:
            text = f"{v:.4g}"
        return text

    def to_json_dict(self) -> dict[str, object]:
        return {
            "check": self.name,
            "value": self.value if math.isfinite(self.value) else None,
            "limit": self.limit,
            "passed": self.passed,
            "label": self.label,
        }


@dataclass(frozen=True)
class Tolerances:
    """Relative tolerances of the robot's features against its expected model's."""

    peak_force: float
    stabilization_time: float
    parking_distance: float


HUMAN_CASE = Tolerances(0.02, 0.03, 0.05)
SCALED_CASE = Tolerances(0.03, 0.05, 0.05)
TOUCHDOWN_PEAK_RATIO = 1.5
GAMMA_RANGE = (0.98, 1.05)
HAND_SLIP_M = 5e-3
YAW_DEG_HUMAN_CASE = 1.0
YAW_DEG_LATERAL = SQUARE_YAW_DEG
HANDS_ON_WALL_GAP_M = 5e-4


def _rel(a: float | None, b: float | None) -> float:
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return math.inf
    return a / b - 1.0


def quality_checks(s: RunSummary) -> tuple[Check, ...]:
    """The bar's checks for one run (see the module docstring for which apply)."""
    tol = HUMAN_CASE if s.at_human_case else SCALED_CASE
    r, e = s.robot, s.expected
    checks = [Check("parked", 0.0 if s.failure is None else 1.0, "no failure", s.failure is None, "parked")]
    for name, label, value, limit in (
        ("peak force vs expected (rel)", "f_max", _rel(r.peak_force_n, e.peak_force_n), tol.peak_force),
        ("t_d vs expected (rel)", "t_d", _rel(r.stabilization_time_s, e.stabilization_time_s), tol.stabilization_time),
        ("s vs expected (rel)", "s", _rel(r.parking_distance_m, e.parking_distance_m), tol.parking_distance),
    ):
        checks.append(Check(name, value, f"|.| <= {limit:g}", abs(value) <= limit, label, "rel"))
    ratio = s.touchdown_peak_force_n / e.peak_force_n if e.peak_force_n > 0 else math.inf
    checks.append(
        Check(
            "touchdown peak / expected peak",
            ratio,
            f"<= {TOUCHDOWN_PEAK_RATIO:g}",
            ratio <= TOUCHDOWN_PEAK_RATIO,
            "touchdown",
            "x",
        )
    )
    if s.at_human_case:
        lo, hi = GAMMA_RANGE
        checks.append(Check("Gamma vs human", s.gamma, f"in [{lo:g}, {hi:g}]", lo <= s.gamma <= hi, "Gamma"))
        checks.append(
            Check("hand slip (m)", s.hand_slip_m, f"< {HAND_SLIP_M:g}", s.hand_slip_m < HAND_SLIP_M, "slip", "m")
        )
        checks.append(_yaw_check(s, YAW_DEG_HUMAN_CASE))
    if s.v_y_m_s != 0.0:
        vy = abs(s.final_vy_m_s)
        checks.append(Check("|final v_y| (m/s)", vy, f"< {REST_SPEED_M_S:g}", vy < REST_SPEED_M_S, "v_y", "m/s"))
        checks.append(_yaw_check(s, YAW_DEG_LATERAL))
        checks.append(
            Check(
                "hand gap at the end (m)",
                s.final_gap_m,
                f"<= {HANDS_ON_WALL_GAP_M:g}",
                s.final_gap_m <= HANDS_ON_WALL_GAP_M,
                "gap",
                "m",
            )
        )
        lead, other = (
            (s.mean_normal_force_left_n, s.mean_normal_force_right_n)
            if s.v_y_m_s > 0
            else (s.mean_normal_force_right_n, s.mean_normal_force_left_n)
        )
        side = "left" if s.v_y_m_s > 0 else "right"
        if s.lateral_lead_m == 0.0:
            # hands straight ahead: the friction's moment is cancelled by the drift side's
            # hand pushing harder; hands led toward the drift share the load (the wall's force
            # passes through the centre of mass)
            checks.append(
                Check(
                    f"{side} hand pushes harder (mean N, Fig. 24)", lead - other, "> 0", lead > other, "lead hand", "N"
                )
            )
    return tuple(checks)


def _yaw_check(s: RunSummary, limit_deg: float) -> Check:
    yaw = abs(s.final_yaw_deg)
    return Check("|final yaw| (deg)", yaw, f"< {limit_deg:g}", yaw < limit_deg, "yaw", "deg")


def passed(s: RunSummary) -> bool:
    """True if every check of the bar passes."""
    return all(c.passed for c in quality_checks(s))
