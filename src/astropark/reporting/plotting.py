"""Figures (matplotlib, Agg): the paper's Figs. 15-18 for one run, and a sweep's maps."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..experiments.parking import ParkingResult  # noqa: E402
from ..experiments.sweep import outcome  # noqa: E402


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_figures(result: ParkingResult, out_dir: str | Path) -> list[Path]:
    """Write fig15_torques.png .. fig18_joint_angles.png into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tr = result.simulation
    t = tr.column("time_s")
    h = result.human.record
    e = result.expected
    paths = []
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name in ("tau_shoulder_left_n_m", "tau_elbow_left_n_m"):
        ax.plot(t, tr.column(name), label=name.replace("tau_", "").replace("_n_m", ""))
    ax.set(xlabel="time since contact (s)", ylabel="joint torque (N m)", title="Fig. 15: left-arm joint torques")
    ax.legend()
    paths.append(_save(fig, out / "fig15_torques.png"))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(h.time_s, h.force_n, label="human (synthetic reference)", color="k")
    ax.plot(e.time_s, e.force_n, "--", label="expected model")
    ax.plot(t, tr.column("fn_left_n") + tr.column("fn_right_n"), label="robot")
    ax.set(
        xlabel="time since contact (s)",
        ylabel="normal contact force (N)",
        title="Fig. 16: contact force",
        xlim=(0, t[-1]),
    )
    ax.legend()
    paths.append(_save(fig, out / "fig16_contact_force.png"))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(h.time_s, h.position_m, label="human (synthetic reference)", color="k")
    ax.plot(e.time_s, e.position_m, "--", label="expected model")
    ax.plot(t, tr.column("torso_x_m") - tr.column("torso_x_m")[0], label="robot")
    ax.axhline(result.summary.s_max_m, color="r", lw=0.8, label="s_max")
    ax.set(
        xlabel="time since contact (s)",
        ylabel="torso displacement (m)",
        title="Fig. 17: torso position",
        xlim=(0, t[-1]),
    )
    ax.legend()
    paths.append(_save(fig, out / "fig17_torso_position.png"))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name in ("q_shoulder_left_rad", "q_elbow_left_rad"):
        ax.plot(t, np.degrees(tr.column(name)), label=name.replace("q_", "").replace("_rad", ""))
    ax.set(xlabel="time since contact (s)", ylabel="joint angle (deg)", title="Fig. 18: left shoulder and elbow")
    ax.legend()
    paths.append(_save(fig, out / "fig18_joint_angles.png"))
    return paths


def write_sweep_maps(df: pd.DataFrame, out_dir: str | Path) -> list[Path]:
    """Gamma over v0 x mass, and the failure map over v_x x v_y, for a sweep's results."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    failed = df["failed"].astype(bool).to_numpy()
    paths = []
    vx = df["scenario.v_x_m_s"].to_numpy(dtype=float)
    vy = df["scenario.v_y_m_s"].to_numpy(dtype=float)
    mass = df["scenario.mass_kg"].to_numpy(dtype=float)
    gamma = pd.to_numeric(df["gamma"], errors="coerce").to_numpy(dtype=float)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ok = ~failed & np.isfinite(gamma)
    sc = ax.scatter(
        vx[ok],
        mass[ok],
        c=gamma[ok],
        cmap="viridis",
        s=28,
        # the scale spans the data: Gamma below 1 (less travel or a smoother stop than the human) shows
        vmin=min(1.0, float(np.nanmin(gamma[ok]))) if ok.any() else 1.0,
        vmax=max(1.2, float(np.nanmax(gamma[ok]))) if ok.any() else 1.2,
    )
    ax.scatter(vx[~ok], mass[~ok], marker="x", color="r", s=28, label="failed")
    fig.colorbar(sc, ax=ax, label="Gamma (1 = human)")
    ax.set(xlabel="v_x at contact (m/s)", ylabel="mass (kg)", title="Gamma over v0 x mass")
    if (~ok).any():
        ax.legend()
    paths.append(_save(fig, out / "gamma_v0_mass.png"))

    kinds = df.apply(outcome, axis=1).to_numpy()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    parked, loose = kinds == "parked", kinds == "not at rest"
    ax.scatter(vx[parked], vy[parked], color="g", s=24, label="parked (at rest)")
    ax.scatter(vx[loose], vy[loose], color="orange", s=24, label="stopped, still sliding or turned")
    ax.scatter(vx[failed], vy[failed], color="r", marker="x", s=28, label="failed")
    xs = np.linspace(max(vx.min(), 1e-3), vx.max(), 50) if len(vx) else np.array([0.0, 1.0])
    ax.plot(xs, 0.3 * xs, "k--", lw=1, label="paper's claim: v_y = 0.3 v_x")
    ax.set(xlabel="v_x at contact (m/s)", ylabel="v_y at contact (m/s)", title="Where parking works")
    ax.legend()
    paths.append(_save(fig, out / "failure_map_vx_vy.png"))
    return paths
