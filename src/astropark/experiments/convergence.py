"""The physics-step convergence study: the default step against a converged reference.

The reference is ``physics.mode = "reference"`` (the contact law applied explicitly, Euler),
its step halved from 1e-5 s until peak force, t_d and s change by less than 0.1 %; the finest
is the converged reference. The default physics is then compared with it. Used by
``benchmarks/step_convergence.py`` and the report.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..config import ParkingConfig, PhysicsConfig
from ..errors import UnstableStepError
from .parking import run_parking

#: Relative change below which the reference counts as converged.
CONVERGED_REL = 1e-3


@dataclass(frozen=True)
class StepResult:
    """The features of one run that the study compares (SI units, yaw in degrees)."""

    label: str
    timestep_s: float
    peak_force_n: float
    peak_time_s: float
    stabilization_time_s: float
    parking_distance_m: float
    final_yaw_deg: float
    final_vy_m_s: float
    touchdown_peak_force_n: float
    expected_peak_force_n: float


def _run(label: str, config: ParkingConfig) -> StepResult:
    s = run_parking(config).summary
    r = s.robot
    return StepResult(
        label,
        config.physics.step_s,
        r.peak_force_n,
        r.peak_time_s,
        r.stabilization_time_s,
        r.parking_distance_m,
        s.final_yaw_deg,
        s.final_vy_m_s,
        s.touchdown_peak_force_n,
        s.expected.peak_force_n,
    )


def _rel(a: float, b: float) -> float:
    return abs(a / b - 1.0)


def converged_reference(config: ParkingConfig, start_s: float = 1e-5, finest_s: float = 1.25e-6) -> list[StepResult]:
    """Reference runs at start_s, start_s / 2, ... until converged (or at ``finest_s``); steps
    beyond the explicit law's stability limit for the case are skipped."""
    out: list[StepResult] = []
    dt = start_s
    while dt >= finest_s * 0.999:
        phys = PhysicsConfig(mode="reference", timestep_s=dt, integrator="euler")
        changes = {
            "physics.mode": phys.mode,
            "physics.timestep_s": dt,
            "physics.integrator": phys.integrator,
            "controller.control_period_s": config.controller.control_period_s,
        }
        try:
            out.append(_run("reference", config.replace(changes)))
        except UnstableStepError:
            dt /= 2
            continue
        if len(out) >= 2:
            a, b = out[-2], out[-1]
            if (
                max(
                    _rel(a.peak_force_n, b.peak_force_n),
                    _rel(a.stabilization_time_s, b.stabilization_time_s),
                    _rel(a.parking_distance_m, b.parking_distance_m),
                    0.1 * abs(a.touchdown_peak_force_n - b.touchdown_peak_force_n) / b.expected_peak_force_n,
                )
                < CONVERGED_REL
            ):
                break
        dt /= 2
    return out


def compare(candidate: StepResult, reference: StepResult) -> dict[str, float]:
    """The study's measures of ``candidate`` against ``reference``."""
    return {
        "peak_force_rel": candidate.peak_force_n / reference.peak_force_n - 1.0,
        "stabilization_time_rel": candidate.stabilization_time_s / reference.stabilization_time_s - 1.0,
        "parking_distance_rel": candidate.parking_distance_m / reference.parking_distance_m - 1.0,
        "peak_time_diff_s": candidate.peak_time_s - reference.peak_time_s,
        "stabilization_time_diff_s": candidate.stabilization_time_s - reference.stabilization_time_s,
        "final_yaw_diff_deg": candidate.final_yaw_deg - reference.final_yaw_deg,
        "final_vy_diff_m_s": candidate.final_vy_m_s - reference.final_vy_m_s,
        # the touchdown spike's error as a share of the expected peak, the scale of its own bar
        "touchdown_peak_rel": (candidate.touchdown_peak_force_n - reference.touchdown_peak_force_n)
        / reference.expected_peak_force_n,
    }


#: The bar: relative limits for peak force, t_d and s; absolute for times, yaw and v_y.
BAR = {
    "peak_force_rel": 5e-3,
    "stabilization_time_rel": 5e-3,
    "parking_distance_rel": 5e-3,
    "peak_time_diff_s": 1e-3,
    "stabilization_time_diff_s": 1e-3,
    "final_yaw_diff_deg": 0.1,
    "final_vy_diff_m_s": 2e-3,
    # the touchdown spike (a few steps of 1e-4 s) within 5 % of the expected peak (its own bar
    # is 1.5 x the expected peak)
    "touchdown_peak_rel": 0.05,
}


def within_bar(measures: dict[str, float]) -> bool:
    # a time difference of exactly one control tick is the tick the peak falls on: allow it
    return all(abs(v) <= BAR[k] * (1 + 1e-6) for k, v in measures.items())


def default_cases() -> dict[str, ParkingConfig]:
    """The cases the benchmark and the report study: from free flight B.1, B.2 at 0.8 m/s and
    B.4, and B.2 at 3.5 m/s caught at contact with unlimited drives (the fastest contact the
    default physics resolves), all travel-limited."""
    from .studies import builtin_studies

    st = builtin_studies()
    catch = {"scenario.start": "catch", "actuators.set": "unlimited"}
    return {
        "B.1": st["B.1"].cases[0].config("travel-limited"),
        "B.2 0.8 m/s": st["B.2"].cases[0].config("travel-limited"),
        "B.4": st["B.4"].cases[0].config("travel-limited"),
        "B.2 3.5 m/s, catch": st["B.2"].cases[2].config("travel-limited").replace(catch),
    }


def step_study(
    cases: dict[str, ParkingConfig],
    steps: tuple[float, ...] = (),
    *,
    on_case: Callable[[str], None] | None = None,
) -> list[dict[str, object]]:
    """For each case: the converged reference, and the default step (plus ``steps``) against it;
    ``on_case`` is called with each case's name when it is done."""
    rows: list[dict[str, object]] = []
    for name, cfg in cases.items():
        refs = converged_reference(cfg)
        ref = refs[-1]
        change = compare(refs[-2], ref) if len(refs) >= 2 else {}
        for dt in (cfg.physics.step_s, *steps):
            cand = _run("implicit", cfg.replace({"physics.timestep_s": dt}))
            m = compare(cand, ref)
            rows.append(
                {
                    "case": name,
                    "timestep_s": dt,
                    "reference_timestep_s": ref.timestep_s,
                    "reference_last_change": change,
                    **m,
                    "within_bar": within_bar(m),
                    "peak_force_n": cand.peak_force_n,
                    "reference_peak_force_n": ref.peak_force_n,
                }
            )
        if on_case is not None:
            on_case(name)
    return rows
