"""The reproduction report: one self-contained HTML page (Jinja2, figures embedded as data URIs).

``build_report(out)`` runs (or, with ``reuse=True``, reuses from ``out/cache``) study B.1 and all
of Table III with both scalings, draws the paper's Figs. 15-26, runs the physics-step
convergence study, renders the B.1 and B.4 animations, and writes ``out/report.html``.
"""

from __future__ import annotations

import base64
import datetime
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .. import __version__  # noqa: E402
from ..config import ParkingConfig  # noqa: E402
from ..constants import PAPER_SCALING_TABLE, TABLE_IV  # noqa: E402
from ..expected.model import ExpectedModelParams, simulate  # noqa: E402
from ..expected.scaling import paper_table_params, scale_paper, scale_travel_limited, travel_m  # noqa: E402
from ..experiments.parking import ParkingResult, run_parking  # noqa: E402
from ..experiments.studies import builtin_studies, run_case  # noqa: E402
from ..experiments.sweep_store import code_fingerprint  # noqa: E402
from .plotting import write_figures  # noqa: E402

ENGINEERING_CHOICES: tuple[tuple[str, str], ...] = (
    (
        "Synthetic reference human (arm model with reflex hand-over from a stiffening spring to growing damping "
        "plus a yield force; hands and forearms, 3.7 kg, caught on the rail)",
        "The paper's raw data are not public. A model that is not the expected model makes identification a real "
        "test. The caught mass is what makes the torso's deceleration peak exceed f_max/m, as in the paper's human "
        "(-3.238 against -3.09 m/s^2).",
    ),
    (
        "Contact onset by back-extrapolating a quadratic fitted to the force ramp",
        "A bare threshold is late by threshold/slope and moves with the noise. "
        "Measured error on noisy data: under 1 ms.",
    ),
    (
        "Stop thresholds raised to 4 x the filtered noise and reported",
        "0.01 N lies below a 0.3 N sensor's noise floor.",
    ),
    (
        "Refined fit: Nelder-Mead on the Gamma parts plus the curve errors, with c_ts tied by continuity (eq. 10), "
        "four starts in t_s",
        "It keeps the paper's continuous force. The objective has separate basins in t_s.",
    ),
    (
        "Paper scaling: k = 22.5 m v0, t_s interpolated log-log through the printed values, c_ts by continuity, "
        "s_c keeps the reference fit's s_c/(m w^2)",
        "This reproduces every printed k exactly and every c_ts within 4 %. The printed S_c fit no unit.",
    ),
    (
        "Travel-limited scaling: time compression of the same model where its travel exceeds 0.9 s_max",
        "It keeps the human-like shape exactly. The cost is a peak force 1/alpha times higher.",
    ),
    (
        "Arm lengths 0.34 / 0.33 / 0.08 m, elbows bent 50 deg at contact, limit 150 deg",
        "This gives s_max = {s_max_m:.3f} m computed from the geometry. Shorter arms would start 21 deg from straight.",
    ),
    (
        "Touchdown as a catch: the hand tips start at rest on the wall",
        "Without it the hands hit at the robot's speed: a 40 kN spike and chatter. "
        "Touchdown peak on B.1: {touchdown_n:.1f} N.",
    ),
    (
        "Passive wrist 150 N m/rad, relaxed in the contact pose",
        "At 30 N m/rad the hand strut buckles at 375 N per hand. A preloaded spring made kN spikes.",
    ),
    (
        "Friction transition speeds v_s = 0.02 m/s, v_d = 0.05 m/s",
        "The stiction damper mu_s f_n/v_s must stay stable for the explicit step.",
    ),
    (
        "MuJoCo Euler at 1e-5 s, contact applied between mj_step1 and mj_step2",
        "5e-5 s chatters at touchdown. 2e-5 s is converged for B.1 but chatters above about 1 kN (B.2 at 3.5 m/s, "
        "travel-limited). See the convergence table for dt against dt/5.",
    ),
    (
        "Damping law c(t) v in the damping phase",
        "It equals the model's force when the robot follows the model, keeps braking a lagging robot, "
        "and is zero at rest.",
    ),
    (
        "Velocity mapping with the paper's gains, positional form, output clamped",
        "No wind-up. A soft touchdown leaves the robot 8 % short of the point mass's momentum; a loop from "
        "contact would cut the peak force by 5-10 %.",
    ),
    (
        "Task-space hand hold (4000 N/m, 60 N s/m)",
        "It supplies the folding arm's inertial forces. Without it the hands are pulled off the wall.",
    ),
    (
        "Tangential k_f = v_y/v_x, capped by mu and by the yaw-moment budget d_y/d_x; attitude feedforward",
        "v_y and v_x then stop together (eq. 16). The budget is the physical origin of the paper's '30 % of v_x'; "
        "a 200-run sweep puts the limit at v_y/v_x = 0.25-0.30.",
    ),
    (
        "Tangential force per hand in proportion to its normal load; each hand keeps at least 2 % of the load",
        "With an even split the lightly loaded hand exceeded its friction and slid. An unloaded hand lifts off and "
        "re-touches with an impact.",
    ),
    (
        "Catch along the wall too, and a tangential hand hold that is a damper, not a spring",
        "A spring to the first contact point pushed the wall the wrong way once a hand had crept a few mm "
        "(B.4: v_y stuck at 0.22 m/s).",
    ),
    (
        "Velocity mapping started at the expected model's force peak, against the model's velocity profile scaled "
        "to the robot's speed there",
        "The peak force stays the model's at every speed; the scaled profile reaches zero with the model, so a "
        "robot that lags is still braked.",
    ),
)

PAPER_NOTES: tuple[tuple[str, str], ...] = (
    (
        "Eq. 25 (Gamma_t) prints a fraction that shrinks when the robot is slower",
        "We use its reciprocal, the only reading that reproduces Table IV (1.033 and 1.015 against the printed "
        "1.034 and 1.016).",
    ),
    (
        "The stabilization time's force rule (0.01 N) is never met by a damper",
        "Force rule or speed rule (0.01 m/s); the printed 0.924 s of the expected model matches the speed rule.",
    ),
    (
        "Eq. 11 prints t, not t - t_s",
        "We write it with (t - t_s) to match the damping law; with continuity the two differ by a constant.",
    ),
    (
        "The S_c columns of Tables V-VII fit eq. 11 in no unit, and Tables V and VI disagree at 80 kg / 2 m/s",
        "We compute our s_c and print the paper's beside it.",
    ),
    (
        "The printed c_ts values are continuity at one millisecond before t_s",
        "We use continuity at t_s; the difference is 1-3.6 %.",
    ),
    (
        "The paper's scaling asks for 0.92 m (2.0 m/s) and 1.51 m (3.5 m/s) of travel",
        "This is beyond the arm's {s_max_m:.3f} m, so those cases fail with the paper's numbers. "
        "The travel-limited scaling "
        "is our answer.",
    ),
)


def _png(fig: plt.Figure) -> str:
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _file_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode()


@dataclass
class CaseRun:
    row: dict[str, Any]
    traj: pd.DataFrame


def _run_case(study: str, case, scaling: str, cache: Path, reuse: bool) -> CaseRun:  # type: ignore[no-untyped-def]
    stem = f"{study}_{case.name}_{scaling}".replace("/", "_")
    tp, rp = cache / f"{stem}.parquet", cache / f"{stem}.json"
    code = code_fingerprint()
    if reuse and tp.is_file() and rp.is_file():
        row = json.loads(rp.read_text())
        if row.get("code") == code:  # only results of this very code are reused
            return CaseRun(row, pd.read_parquet(tp))
    row, res = run_case(case, scaling)  # the same code and numbers as `astropark study`
    row["astropark_version"] = __version__
    row["code"] = code
    cache.mkdir(parents=True, exist_ok=True)
    traj = res.trajectory if res is not None else pd.DataFrame()
    traj.to_parquet(tp)
    rp.write_text(json.dumps(row))
    return CaseRun(row, traj)


def _force_position_figs(runs: list[CaseRun], label_key: str, title: str, s_max_m: float) -> tuple[str, str]:
    f1, a1 = plt.subplots(figsize=(6.4, 3.6))
    f2, a2 = plt.subplots(figsize=(6.4, 3.6))
    for k, cr in enumerate(runs):
        if cr.traj.empty or cr.row.get("expected_parameters") is None:
            continue
        color = f"C{k}"
        p = ExpectedModelParams(**cr.row["expected_parameters"])
        t = cr.traj["time_s"].to_numpy()
        e = simulate(p, duration_s=float(t[-1]), rate_hz=2000)
        lab = f"{cr.row[label_key]:g}"
        a1.plot(e.time_s, e.force_n, "--", color=color, label=f"expected {lab}")
        a1.plot(t, cr.traj["fn_left_n"] + cr.traj["fn_right_n"], color=color, label=f"robot {lab}")
        a2.plot(e.time_s, e.position_m, "--", color=color)
        a2.plot(t, cr.traj["torso_x_m"] - cr.traj["torso_x_m"].iloc[0], color=color, label=f"robot {lab}")
    a1.set(xlabel="time since contact (s)", ylabel="normal contact force (N)", title=f"{title}: contact force")
    a2.axhline(s_max_m, color="r", lw=0.8, label="s_max")
    a2.set(xlabel="time since contact (s)", ylabel="torso displacement (m)", title=f"{title}: torso position")
    a1.legend(fontsize=7)
    a2.legend(fontsize=7)
    return _png(f1), _png(f2)


def _lines(t: pd.Series, series: dict[str, pd.Series], ylabel: str, title: str) -> str:
    """One time-series figure as a data URI."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for label, y in series.items():
        ax.plot(t, y, label=label)
    ax.set(xlabel="time (s)", ylabel=ylabel, title=title)
    if len(series) > 1:
        ax.legend(fontsize=7)
    return _png(fig)


def _b4_figs(cr: CaseRun) -> dict[str, str]:
    d = cr.traj
    t = d["time_s"]
    torques = {
        c.replace("tau_", "").replace("_n_m", ""): d[c]
        for c in ("tau_shoulder_left_n_m", "tau_elbow_left_n_m", "tau_shoulder_right_n_m", "tau_elbow_right_n_m")
    }
    return {
        "fig23": _lines(t, torques, "torque (N m)", "Fig. 23: joint torques, left and right"),
        "fig24": _lines(
            t,
            {"left": d["fn_left_n"], "right": d["fn_right_n"]},
            "normal force (N)",
            "Fig. 24: left vs right arm normal force",
        ),
        "fig25": _lines(
            t,
            {"v_x": d["torso_vx_m_s"], "v_y": d["torso_vy_m_s"]},
            "torso velocity (m/s)",
            "Fig. 25: torso velocity, X and Y",
        ),
        "fig26": _lines(t, {"yaw": np.degrees(d["torso_yaw_rad"])}, "torso yaw (deg)", "Fig. 26: torso orientation"),
    }


def _fmt(x: object, digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}g}" if math.isfinite(x) else "inf"
    return str(x)


def write_run_folder(result: ParkingResult, folder: Path) -> None:
    """A run folder as ``astropark run`` writes it: trajectory, summary and trial-format CSV."""
    from .run_folder import write_run

    write_run(result, folder, figures=False)


def build_report(out: str | Path, *, reuse: bool = True, animations: bool = True) -> Path:
    """Run (or reuse) everything and write ``out/report.html``; returns its path."""
    from jinja2 import Environment, PackageLoader, select_autoescape

    out_p = Path(out)
    out_p.mkdir(parents=True, exist_ok=True)
    cache = out_p / "cache"
    b1_dir = out_p / "b1"
    b1 = run_parking(ParkingConfig())
    write_run_folder(b1, b1_dir)
    figs15_18 = {p.stem.split("_")[0]: _file_uri(p, "image/png") for p in write_figures(b1, b1_dir)}
    studies = builtin_studies()
    runs: dict[tuple[str, str, str], CaseRun] = {}
    for st in studies.values():
        for case in st.cases:
            for scaling in ("paper", "travel-limited"):
                runs[(st.name, case.name, scaling)] = _run_case(st.name, case, scaling, cache, reuse)
    rows = [cr.row for cr in runs.values()]
    for r in rows:
        failed_checks = [c["check"] for c in r.get("quality_bar", []) if not c["passed"]]
        r["bar"] = "pass" if r.get("bar_passed") else "FAIL: " + ", ".join(failed_checks or ["diverged"])
    tl = {k: v for k, v in runs.items() if k[2] == "travel-limited"}
    fig19, fig20 = _force_position_figs(
        [v for k, v in tl.items() if k[0] == "B.2"], "v_x_m_s", "Figs. 19-20 (B.2)", b1.summary.s_max_m
    )
    fig21, fig22 = _force_position_figs(
        [v for k, v in tl.items() if k[0] == "B.3"], "mass_kg", "Figs. 21-22 (B.3)", b1.summary.s_max_m
    )
    b4_key = next(k for k in tl if k[0] == "B.4")
    b4 = _b4_figs(tl[b4_key])
    # convergence: B.1 at the default step and a fifth of it
    conv = []
    dt0 = ParkingConfig().physics.timestep_s
    fast = {"scenario.v_x_m_s": 3.5, "expected.scaling": "travel-limited", "scenario.duration_s": 1.0}
    for name, base in (("B.1", ParkingConfig()), ("B.2 3.5 m/s travel-limited", ParkingConfig().replace(fast))):
        for dt in (dt0, dt0 / 5):
            r = b1 if (name == "B.1" and dt == dt0) else run_parking(base.replace({"physics.timestep_s": dt}))
            f = r.summary.robot
            conv.append(
                {
                    "case": name,
                    "dt": dt,
                    "f": f.peak_force_n,
                    "td": f.stabilization_time_s,
                    "s": f.parking_distance_m,
                    "touch": r.summary.touchdown_peak_force_n,
                }
            )
    conv_rel = [
        {"case": conv[i]["case"], **{k: abs(conv[i][k] / conv[i + 1][k] - 1) for k in ("f", "td", "s")}} for i in (0, 2)
    ]
    table_iv = []
    for key, label in (
        ("peak_force_n", "Peak contact force (N)"),
        ("stabilization_time_s", "Stabilization time (s)"),
        ("velocity_fluctuation_m_s2", "Velocity fluctuation (m/s^2)"),
        ("parking_distance_m", "Parking distance (m)"),
    ):
        ours = (getattr(b1.summary.human, key), getattr(b1.summary.expected, key), getattr(b1.summary.robot, key))
        table_iv.append(
            {
                "label": label,
                "ours": ours,
                "paper": TABLE_IV[key],
                "diff": tuple(o / p - 1 for o, p in zip(ours, TABLE_IV[key], strict=False)),
            }
        )
    gammas = (1.0, b1.expected_score.gamma, b1.robot_score.gamma)
    table_iv.append(
        {
            "label": "Gamma",
            "ours": gammas,
            "paper": TABLE_IV["gamma"],
            "diff": tuple(o / p - 1 for o, p in zip(gammas, TABLE_IV["gamma"], strict=False)),
        }
    )
    scaling_rows = []
    for m, v0, k, t_s, c_ts, s_c in PAPER_SCALING_TABLE:
        ours = scale_paper(m, v0)
        limited = scale_travel_limited(m, v0)
        scaling_rows.append(
            {
                "m": m,
                "v0": v0,
                "k_paper": k,
                "k_ours": ours.k_n_per_m,
                "ts_paper": t_s,
                "ts_ours": ours.t_s_s,
                "c_paper": c_ts,
                "c_ours": ours.c_ts_n_s_per_m,
                "c_diff": ours.c_ts_n_s_per_m / c_ts - 1,
                "sc_paper": s_c,
                "sc_ours": ours.s_c_n_s_per_m2,
                "travel_paper": travel_m(paper_table_params(m, v0)),
                "travel_ours": travel_m(ours),
                "travel_limited": travel_m(limited),
                "alpha": limited.t_s_s / ours.t_s_s,
            }
        )
    anims: dict[str, str] = {}
    anim_note = ""
    if animations:
        from .animation import animate

        b4_dir = out_p / "b4"
        b4_dir.mkdir(exist_ok=True)
        write_run_folder(run_parking(studies["B.4"].cases[0].config("travel-limited")), b4_dir)
        used = set()
        for name, d in (("B.1", b1_dir), ("B.4", b4_dir)):
            path, u = animate(d, fmt="gif", size=(480, 360), fps=20)
            used.add(u)
            anims[name] = _file_uri(path, "image/gif")
        anim_note = "MuJoCo offscreen rendering" if used == {"mujoco"} else "matplotlib drawing (no GL context)"
    env = Environment(
        loader=PackageLoader("astropark.reporting", "templates"), autoescape=select_autoescape(["html", "j2"])
    )
    env.filters["f"] = _fmt
    env.filters["pct"] = lambda x: f"{100 * x:+.1f} %" if isinstance(x, float) and math.isfinite(x) else "-"
    html = env.get_template("report.html.j2").render(
        version=__version__,
        generated=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        table_iv=table_iv,
        b1=b1,
        b1_checks=b1.quality_checks(),
        rows=rows,
        scaling_rows=scaling_rows,
        figs=figs15_18 | {"fig19": fig19, "fig20": fig20, "fig21": fig21, "fig22": fig22} | b4,
        conv=conv,
        conv_rel=conv_rel,
        anims=anims,
        anim_note=anim_note,
        human=b1.human,
        choices=[
            (c, why.format(s_max_m=b1.summary.s_max_m, touchdown_n=b1.summary.touchdown_peak_force_n))
            for c, why in ENGINEERING_CHOICES
        ],
        paper_notes=[(c, why.format(s_max_m=b1.summary.s_max_m)) for c, why in PAPER_NOTES],
        s_max_m=b1.summary.s_max_m,
    )
    path = out_p / "report.html"
    path.write_text(html, encoding="utf-8")
    return path
