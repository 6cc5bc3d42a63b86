"""Controllers compared on the same scenarios: every parking policy on the travel-limited study
cases and on a Monte Carlo over speed, sideways speed, mass, friction, sensing (the torso's
velocity estimated by the Kalman filter from a noisy, biased accelerometer and a noisy pose
sensor; force-pad noise; sensing and actuation delays) and the controller's model error (mass,
link lengths), each fault within the range where it alone does not break the parking.

Everything runs on the sweep engine (:mod:`.sweep`): one spec per study case and one Monte Carlo
spec, each with ``controller.kind`` as a grid over the policies, written into the output folder
(where they can be read and rerun) and resumed there; ``cluster`` runs them on Dask or Ray.
Within the Monte Carlo every policy meets the same drawn scenarios, with the same noise seed.

**One fault at a time** (:data:`FAULTS`, ``fault_draws`` > 0): every policy on the same physical
draws (v_x 0.6-1.27 m/s, where all of them park most draws without faults), first without any
fault, then with one fault at a time at each of its levels, so that each fault's effect on each
controller is read against that controller's own fault-free share.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..config import ParkingConfig
from ..config.sections import CONTROLLER_KINDS
from ..errors import ParameterError
from .studies import builtin_studies
from .sweep import read_results, run_sweep
from .sweep_spec import SweepSpec, spec_from_tables

#: The Monte Carlo's distributions (TOML inline tables of the sweep spec): a calibrated robot,
#: each fault within the range where the policies still park most draws when it is alone (the
#: one-fault-at-a-time study, :data:`FAULTS`, shows where each one breaks them).
MONTE_CARLO: dict[str, dict[str, list[float]]] = {
    "scenario.v_x_m_s": {"uniform": [0.6, 1.6]},
    "scenario.v_y_m_s": {"uniform": [0.0, 0.2]},
    "scenario.mass_kg": {"uniform": [60.0, 100.0]},
    "contact.mu_s": {"uniform": [0.78, 0.9]},
    "sensing.accel_noise_m_s2": {"uniform": [0.0, 0.05]},
    "sensing.accel_bias_m_s2": {"uniform": [-0.1, 0.1]},
    "sensing.position_noise_m": {"uniform": [0.0, 0.002]},
    "sensing.force_noise_n": {"uniform": [0.0, 0.5]},
    "sensing.delay_s": {"choice": [0.0, 0.001, 0.002]},
    "actuators.delay_s": {"choice": [0.0, 0.001]},
    "controller.mass_error": {"uniform": [-0.1, 0.1]},
    "controller.length_error": {"uniform": [-0.002, 0.002]},
}
#: The fault-by-fault study's physical draws (shared by every fault and level).
FAULT_DRAWS: dict[str, dict[str, list[float]]] = {
    "scenario.v_x_m_s": {"uniform": [0.6, 1.27]},
    "scenario.v_y_m_s": {"uniform": [0.0, 0.2]},
    "scenario.mass_kg": {"uniform": [60.0, 100.0]},
    "contact.mu_s": {"uniform": [0.78, 0.9]},
}
#: Every policy meets a draw with the same noise seed (common random numbers).
SHARED_SEED = {"sensing.seed": {"choice": list(range(1, 1000))}}
#: A Kalman estimate with a good IMU and pose sensor, the base of the estimator's faults.
_KALMAN = {"sensing.estimator": "kalman", "sensing.accel_noise_m_s2": 0.02, "sensing.position_noise_m": 5e-4}
#: One fault at a time: name -> (configuration key, levels, what else the fault's runs set).
FAULTS: dict[str, tuple[str, tuple[float, ...], dict[str, object]]] = {
    "sensing delay (s)": ("sensing.delay_s", (0.001, 0.002, 0.005, 0.01, 0.02, 0.05), {}),
    "actuation delay (s)": ("actuators.delay_s", (0.001, 0.002, 0.005, 0.01), {}),
    "control period (s)": ("controller.control_period_s", (0.002, 0.005, 0.01), {}),
    "accelerometer bias (m/s^2), Kalman": ("sensing.accel_bias_m_s2", (0.0, 0.05, 0.1, 0.2), _KALMAN),
    "pose noise (m), Kalman": ("sensing.position_noise_m", (0.002, 0.005, 0.01), _KALMAN),
    "force-pad noise (N)": ("sensing.force_noise_n", (0.5, 1.0, 2.0), {}),
    "force-pad bias (N)": ("sensing.force_bias_n", (-2.0, 1.0, 2.0), {}),
    "believed mass error": ("controller.mass_error", (-0.1, 0.1), {}),
    "believed link-length error": (
        "controller.length_error",
        (-0.01, -0.005, -0.002, -0.001, 0.001, 0.002, 0.005, 0.01),
        {},
    ),
}


def _checked_kinds(kinds: tuple[str, ...] | None) -> tuple[str, ...]:
    """The policies to run, in their canonical order (None: all of them)."""
    if kinds is None:
        return CONTROLLER_KINDS
    unknown = [k for k in kinds if k not in CONTROLLER_KINDS]
    if unknown or not kinds:
        raise ParameterError(
            f"controllers must be among {', '.join(CONTROLLER_KINDS)}, got {', '.join(unknown) or 'none'}"
        )
    return tuple(k for k in CONTROLLER_KINDS if k in kinds)


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in name.split(" (")[0].lower()).strip("-")


def _spec(
    out: Path,
    name: str,
    *,
    seed: int,
    samples: int,
    fixed: dict[str, Any],
    grid: dict[str, list[Any]],
    random: dict[str, Any] | None = None,
) -> SweepSpec:
    """A validated spec, written to ``out / NAME.toml`` to be read and rerun as it is."""
    tables = {"sweep": {"name": name, "seed": seed, "samples": samples}, "fixed": fixed, "grid": grid}
    spec = spec_from_tables(tables | ({"random": random} if random else {}), source=f"{name}.toml", stem=name)
    (out / f"{name}.toml").write_text(spec.to_toml())
    return spec


def write_fault_specs(
    out: Path, draws: int, seed: int = 0, *, controllers: tuple[str, ...] | None = None
) -> dict[str, SweepSpec]:
    """The fault-by-fault study's specs, written into ``out``: ``none`` (no fault) and one per
    fault in :data:`FAULTS`, each over the policies (default: every one) and the fault's levels
    on the same ``draws``."""
    kinds = list(_checked_kinds(controllers))
    out.mkdir(parents=True, exist_ok=True)
    specs = {}
    for name, (key, levels, extra) in {"none": ("", (), {}), **FAULTS}.items():
        fixed = {"expected.scaling": "travel-limited"} | extra
        fixed.pop(key, None)  # the fault's own key is the grid's
        grid: dict[str, list[Any]] = {"controller.kind": kinds} | ({key: list(levels)} if key else {})
        specs[name] = _spec(
            out,
            f"faults-{_slug(name)}",
            seed=seed,
            samples=draws,
            fixed=fixed,
            grid=grid,
            random=FAULT_DRAWS | SHARED_SEED,
        )
    return specs


def run_fault_study(
    out: str | Path,
    *,
    draws: int = 8,
    workers: int = 1,
    cluster: str | None = None,
    base: ParkingConfig | None = None,
    restart: bool = False,
    controllers: tuple[str, ...] | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) the fault-by-fault study in ``out`` over ``controllers`` (default: every
    policy); every run's row, with columns ``fault`` (a name of :data:`FAULTS`, or ``none``) and
    ``level`` (the fault's value)."""
    out_p = Path(out)
    frames = []
    for name, spec in write_fault_specs(out_p, draws, controllers=controllers).items():
        df = _run_spec(spec, out_p, workers=workers, cluster=cluster, restart=restart, base=base, on_row=on_row)
        df["fault"] = name
        df["level"] = df[FAULTS[name][0]].astype(float) if name in FAULTS else 0.0
        frames.append(df)
    return _concat(frames)


def _run_spec(
    spec: SweepSpec,
    out: Path,
    *,
    workers: int,
    cluster: str | None,
    restart: bool,
    base: ParkingConfig | None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) one spec in ``out / its name``; the rows of its runs (``on_row`` is
    called with each row run now)."""
    folder = out / spec.name
    run_sweep(spec, folder, workers=workers, cluster=cluster, restart=restart, base=base, on_row=on_row)
    df = read_results(folder)
    return df[df["key"].isin({r.hash for r in spec.runs(base)})].copy()


def _concat(frames: list[pd.DataFrame]) -> pd.DataFrame:
    with warnings.catch_warnings():
        # unset configuration values (e.g. robot.upper_arm_m) are all-NA columns: keep them
        warnings.simplefilter("ignore", FutureWarning)
        return pd.concat([f for f in frames if not f.empty], ignore_index=True)


def summarize_faults(df: pd.DataFrame) -> list[dict[str, Any]]:
    """Per fault, level and policy: runs, the share parked and the failures by limiting reason
    (fault ``none`` is each policy's fault-free share)."""
    rows = []
    order = {name: i for i, name in enumerate(["none", *FAULTS])}
    groups = dict(list(df.groupby(["fault", "level"])))
    for fault, level in sorted(groups, key=lambda k: (order.get(k[0], len(order)), k[1])):
        d = groups[(fault, level)]
        for kind in CONTROLLER_KINDS:
            dk = d[d["controller.kind"] == kind]
            if dk.empty:
                continue
            reasons = dk["limit_reason"].astype(str)
            rows.append(
                {
                    "fault": str(fault),
                    "level": float(level),
                    "controller": kind,
                    "runs": int(len(dk)),
                    "parked_fraction": float((reasons == "parked").mean()),
                    "failures": {str(k): int(v) for k, v in reasons[reasons != "parked"].value_counts().items()},
                }
            )
    return rows


def write_specs(
    out: Path, samples: int, seed: int = 0, *, controllers: tuple[str, ...] | None = None
) -> list[SweepSpec]:
    """The sweep specs of a comparison over ``controllers`` (default: every policy), written into
    ``out`` (one per study case, one Monte Carlo)."""
    out.mkdir(parents=True, exist_ok=True)
    grid: dict[str, list[Any]] = {"controller.kind": list(_checked_kinds(controllers))}
    specs = []
    seen: set[tuple[object, ...]] = set()
    for study in builtin_studies().values():
        for case in study.cases:
            overrides = dict(case.overrides) | {"expected.scaling": "travel-limited"}
            key = tuple(sorted(overrides.items()))
            if key in seen:  # B.3 at 80 kg is B.2 at 2.0 m/s
                continue
            seen.add(key)
            name = f"compare-{study.name}-{case.name}".replace(".", "_")
            specs.append(_spec(out, name, seed=seed, samples=1, fixed=overrides, grid=grid))
    fixed = {"expected.scaling": "travel-limited", "sensing.estimator": "kalman"}
    specs.append(
        _spec(
            out,
            "compare-montecarlo",
            seed=seed,
            samples=samples,
            fixed=fixed,
            grid=grid,
            random=MONTE_CARLO | SHARED_SEED,
        )
    )
    return specs


def run_compare(
    out: str | Path,
    *,
    samples: int = 200,
    workers: int = 1,
    cluster: str | None = None,
    base: ParkingConfig | None = None,
    restart: bool = False,
    controllers: tuple[str, ...] | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) the comparison of ``controllers`` (default: every policy) in ``out`` and
    return every run's row (column ``source``: ``studies`` or ``montecarlo``)."""
    out_p = Path(out)
    frames = []
    for spec in write_specs(out_p, samples, controllers=controllers):
        df = _run_spec(spec, out_p, workers=workers, cluster=cluster, restart=restart, base=base, on_row=on_row)
        df["source"] = "montecarlo" if spec.name.endswith("montecarlo") else "studies"
        frames.append(df)
    return _concat(frames)


def _median(x: pd.Series) -> float | None:
    v = pd.to_numeric(x, errors="coerce").dropna()
    return float(v.median()) if len(v) else None


def summarize_controllers(df: pd.DataFrame) -> list[dict[str, Any]]:
    """Per policy: runs, the share that parked (``limit_reason == "parked"``), the failures by
    limiting reason, and two kinds of medians.

    Over the runs that did not fail (a typed failure: bounce, no contact, torso on the wall,
    hand off the wall): Gamma (median and 90th percentile), peak force, stopping time t_d and
    torso travel s (``*_no_failure`` and ``t_d_s_median``, ``travel_m_median``). Over every run:
    peak force, touchdown peak and largest joint torque (a failed run's spike counts: it is what
    a robot would feel)."""
    rows = []
    for kind in CONTROLLER_KINDS:
        d = df[df["controller.kind"] == kind]
        if d.empty:
            continue
        reasons = d["limit_reason"].astype(str)
        gamma = pd.to_numeric(d["gamma"], errors="coerce")
        ok = d[np.isfinite(gamma)]
        gamma = gamma[np.isfinite(gamma)]
        torque = (
            d[["max_shoulder_torque_n_m", "max_elbow_torque_n_m"]].max(axis=1) if "max_elbow_torque_n_m" in d else None
        )
        rows.append(
            {
                "controller": kind,
                "runs": int(len(d)),
                "parked_fraction": float((reasons == "parked").mean()),
                "bar_fraction": float(d["bar_passed"].astype(bool).mean()),
                "gamma_median": float(gamma.median()) if len(gamma) else None,
                "gamma_q90": float(gamma.quantile(0.9)) if len(gamma) else None,
                "peak_force_n_median": _median(d["robot_peak_force_n"]),
                "touchdown_peak_force_n_median": _median(d["touchdown_peak_force_n"]),
                "max_joint_torque_n_m_median": _median(torque) if torque is not None else None,
                "peak_force_n_median_no_failure": _median(ok["robot_peak_force_n"]),
                "t_d_s_median": _median(ok["robot_stabilization_time_s"]),
                "travel_m_median": _median(ok["robot_parking_distance_m"]),
                "failures": {str(k): int(v) for k, v in reasons[reasons != "parked"].value_counts().items()},
            }
        )
    return rows
