"""The stiction-speed study: B.1 and B.4 (travel-limited) for v_s in 1e-3..1e-1 m/s, with the
rule v_d = 2.5 v_s, at the default physics step. Used by the report and
``benchmarks/stiction_study.py``; the README gives the choice it supports.
"""

from __future__ import annotations

from collections.abc import Callable

from .parking import run_parking
from .studies import builtin_studies

STICTION_SPEEDS_M_S = (1e-3, 3e-3, 1e-2, 3e-2, 1e-1)
#: v_d = V_D_OVER_V_S x v_s.
V_D_OVER_V_S = 2.5


def stiction_study(
    speeds_m_s: tuple[float, ...] = STICTION_SPEEDS_M_S, *, on_row: Callable[[dict[str, object]], None] | None = None
) -> list[dict[str, object]]:
    """One row per (v_s, case): peak force, t_d, s, hand slip, final v_y and yaw, Gamma, bar;
    ``on_row`` is called with each row as it is ready."""
    studies = builtin_studies()
    cases = {
        "B.1": studies["B.1"].cases[0].config("travel-limited"),
        "B.4": studies["B.4"].cases[0].config("travel-limited"),
    }
    rows: list[dict[str, object]] = []
    for vs in speeds_m_s:
        for name, cfg in cases.items():
            res = run_parking(cfg.replace({"contact.v_stiction_m_s": vs, "contact.v_friction_m_s": V_D_OVER_V_S * vs}))
            s = res.summary
            rows.append(
                {
                    "v_stiction_m_s": vs,
                    "v_friction_m_s": V_D_OVER_V_S * vs,
                    "case": name,
                    "peak_force_n": s.robot.peak_force_n,
                    "expected_peak_force_n": s.expected.peak_force_n,
                    "stabilization_time_s": s.robot.stabilization_time_s,
                    "parking_distance_m": s.robot.parking_distance_m,
                    "hand_slip_m": s.hand_slip_m,
                    "final_vy_m_s": s.final_vy_m_s,
                    "final_yaw_deg": s.final_yaw_deg,
                    "gamma": s.gamma,
                    "bar_passed": s.outcome.bar_passed,
                    "failure": None if s.failure is None else s.failure.detail,
                }
            )
            if on_row is not None:
                on_row(rows[-1])
    return rows
