"""The reproduction report: one self-contained HTML page (Jinja2, figures embedded as data URIs).

``build_report(out)`` runs (or, with ``reuse=True``, reuses from ``out/cache``) study B.1 and all
of Table III with both scalings, from free flight and caught at contact, draws the paper's Figs.
15-26 (from free flight), the touchdown table and the parking envelope under the drives' limits,
runs the physics-step convergence study, renders the B.1 and B.4 animations, and writes
``out/report.html``.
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

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .. import __version__
from ..config import SCALINGS, STARTS, ParkingConfig
from ..config.sections import CONTROLLER_KINDS
from ..constants import PAPER_SCALING_TABLE, TABLE_IV
from ..expected.model import ExpectedModelParams, simulate
from ..expected.scaling import paper_table_params, scale_paper, scale_travel_limited, travel_m
from ..experiments.parking import ParkingResult, run_parking
from ..experiments.studies import builtin_studies, run_case
from ..experiments.sweep_store import code_fingerprint
from ..formatting import format_number
from .plotting import subplots, write_figures
from .report_text import ENGINEERING_CHOICES, PAPER_NOTES


def _png(fig: Figure) -> str:
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=100)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _file_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode()


@dataclass
class CaseRun:
    row: dict[str, Any]
    traj: pd.DataFrame


#: The two starts the studies are run with: from free flight, and caught at contact.


def _run_case(study: str, case, scaling: str, cache: Path, reuse: bool, start: str) -> CaseRun:
    stem = f"{study}_{case.name}_{scaling}_{start}".replace("/", "_")
    tp, rp = cache / f"{stem}.parquet", cache / f"{stem}.json"
    code = code_fingerprint()
    if reuse and tp.is_file() and rp.is_file():
        row = json.loads(rp.read_text())
        if row.get("code") == code:  # only results of this very code are reused
            return CaseRun(row, pd.read_parquet(tp))
    base = ParkingConfig().replace({"scenario.start": start})
    row, res = run_case(case, scaling, base)  # the same code and numbers as `astropark study`
    row["astropark_version"] = __version__
    row["code"] = code
    cache.mkdir(parents=True, exist_ok=True)
    traj = res.trajectory if res is not None else pd.DataFrame()
    traj.to_parquet(tp)
    rp.write_text(json.dumps(row))
    return CaseRun(row, traj)


def _from_contact(cr: CaseRun) -> tuple[np.ndarray, int]:
    """A run's time axis from its first contact, s, and the log row at or before that contact."""
    t = cr.traj["time_s"].to_numpy()
    t_c = cr.row.get("first_contact_time_s") or 0.0
    k = max(int(np.searchsorted(t, t_c + 1e-12, side="right")) - 1, 0)
    return t - t_c, k


def _force_position_figs(runs: list[CaseRun], label_key: str, title: str, s_max_m: float) -> tuple[str, str]:
    f1, a1 = subplots(figsize=(6.4, 3.6))
    f2, a2 = subplots(figsize=(6.4, 3.6))
    for k, cr in enumerate(runs):
        if cr.traj.empty or cr.row.get("expected_parameters") is None:
            continue
        color = f"C{k}"
        p = ExpectedModelParams(**cr.row["expected_parameters"])
        t, k0 = _from_contact(cr)
        e = simulate(p, duration_s=float(t[-1]), rate_hz=2000)
        lab = f"{cr.row[label_key]:g}"
        a1.plot(e.time_s, e.force_n, "--", color=color, label=f"expected {lab}")
        a1.plot(t, cr.traj["fn_left_n"] + cr.traj["fn_right_n"], color=color, label=f"robot {lab}")
        a2.plot(e.time_s, e.position_m, "--", color=color)
        a2.plot(t, cr.traj["torso_x_m"] - cr.traj["torso_x_m"].iloc[k0], color=color, label=f"robot {lab}")
    a1.set(xlabel="time since first contact (s)", ylabel="normal contact force (N)", title=f"{title}: contact force")
    a2.axhline(s_max_m, color="r", lw=0.8, label="s_max")
    a2.set(
        xlabel="time since first contact (s)",
        ylabel="torso displacement from contact (m)",
        title=f"{title}: torso position",
    )
    a1.legend(fontsize=7)
    a2.legend(fontsize=7)
    return _png(f1), _png(f2)


def _lines(t: pd.Series, series: dict[str, pd.Series], ylabel: str, title: str) -> str:
    """One time-series figure as a data URI."""
    fig, ax = subplots(figsize=(6.4, 3.6))
    for label, y in series.items():
        ax.plot(t, y, label=label)
    ax.set(xlabel="time since first contact (s)", ylabel=ylabel, title=title)
    if len(series) > 1:
        ax.legend(fontsize=7)
    return _png(fig)


def _b4_figs(cr: CaseRun) -> dict[str, str]:
    d = cr.traj
    t, _ = _from_contact(cr)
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


def write_run_folder(result: ParkingResult, folder: Path) -> None:
    """A run folder as ``astropark run`` writes it: trajectory, summary and trial-format CSV."""
    from .run_folder import write_run

    write_run(result, folder, figures=False)


def _study_runs(cache: Path, reuse: bool) -> dict[tuple[str, str, str, str], CaseRun]:
    """Every built-in study case with both scalings and both starts, keyed (study, case,
    scaling, start)."""
    runs: dict[tuple[str, str, str, str], CaseRun] = {}
    for start in STARTS:
        for st in builtin_studies().values():
            for case in st.cases:
                for scaling in SCALINGS:
                    runs[(st.name, case.name, scaling, start)] = _run_case(st.name, case, scaling, cache, reuse, start)
    for cr in runs.values():
        r = cr.row
        failed_checks = [c["check"] for c in r.get("quality_bar", []) if not c["passed"]]
        r["bar"] = "pass" if r.get("bar_passed") else "FAIL: " + ", ".join(failed_checks or ["diverged"])
    return runs


def _convergence() -> list[dict[str, Any]]:
    """The step-convergence study of :func:`~astropark.experiments.convergence.default_cases`."""
    from ..experiments.convergence import default_cases, step_study

    return step_study(default_cases())


def _table_iv(b1: ParkingResult, b1_catch: ParkingResult) -> list[dict[str, Any]]:
    """Table IV: human, expected model and robot (from free flight), ours beside the paper's,
    and the robot caught at contact beside them."""
    s, c = b1.summary, b1_catch.summary
    rows = []
    for key, label in (
        ("peak_force_n", "Peak contact force (N)"),
        ("stabilization_time_s", "Stabilization time (s)"),
        ("velocity_fluctuation_m_s2", "Velocity fluctuation (m/s^2)"),
        ("parking_distance_m", "Parking distance (m)"),
    ):
        ours = (getattr(s.human, key), getattr(s.expected, key), getattr(s.robot, key))
        rows.append({"label": label, "ours": ours, "catch": getattr(c.robot, key), "paper": TABLE_IV[key]})
    rows.append(
        {"label": "Gamma", "ours": (1.0, s.expected_gamma, s.gamma), "catch": c.gamma, "paper": TABLE_IV["gamma"]}
    )
    for r in rows:
        r["diff"] = tuple(o / p - 1 for o, p in zip(r["ours"], r["paper"], strict=True))
    return rows


def _touchdown_rows(runs: dict[tuple[str, str, str, str], CaseRun]) -> list[dict[str, Any]]:
    """Per study case (travel-limited), the touchdown from free flight beside the catch."""
    rows = []
    for (study, case, scaling, start), cr in runs.items():
        if scaling != "travel-limited" or start != "approach":
            continue
        r = cr.row
        catch = runs[(study, case, scaling, "catch")].row
        e_peak = (r.get("expected") or {}).get("peak_force_n") or math.nan
        lim = r.get("torque_limits_n_m") or {}
        plan = r.get("approach_plan") or {}

        def worst(joint: str, row: dict[str, Any]) -> float:
            torques = row.get("max_joint_torque_n_m") or {}
            return max((v for k, v in torques.items() if k.startswith(joint)), default=math.nan)

        rows.append(
            {
                "study": study,
                "case": case,
                "first_contact_ms": 1e3 * (r.get("first_contact_time_s") or math.nan),
                "touchdown_n": r.get("touchdown_peak_force_n"),
                "expected_peak_n": e_peak,
                "ratio": (r.get("touchdown_peak_force_n") or math.nan) / e_peak,
                "catch_ratio": (catch.get("touchdown_peak_force_n") or math.nan) / e_peak,
                "touchdown_speed": plan.get("touchdown_speed_m_s"),
                "plan_limited_by": plan.get("plan_limited_by", "-"),
                "shoulder": worst("shoulder", r),
                "elbow": worst("elbow", r),
                "shoulder_catch": worst("shoulder", catch),
                "elbow_catch": worst("elbow", catch),
                "limit_shoulder": lim.get("shoulder_left"),
                "limit_elbow": lim.get("elbow_left"),
                "limited_fraction": r.get("torque_limited_fraction"),
                "bounced": r.get("bounced"),
                "reason": r.get("limit_reason"),
                "catch_reason": catch.get("limit_reason"),
            }
        )
    return rows


def _envelope(cache: Path, spec_path: str | Path, reuse: bool, workers: int = 2) -> tuple[str, list[dict[str, Any]]]:
    """The envelope sweep: its map, and the count per actuator set and limiting reason. Stored in
    ``cache/envelope-<name>`` and resumed there."""
    from ..experiments.sweep import load_spec, read_results, run_sweep
    from .plotting import envelope_figure

    spec = load_spec(spec_path)
    folder = cache / f"envelope-{spec.name}"
    manifest = folder / "manifest.json"
    # like the study runs, only results of this very code are reused
    stale = not reuse or (manifest.exists() and json.loads(manifest.read_text()).get("code") != code_fingerprint())
    run_sweep(spec, folder, workers=workers, restart=stale)
    df = read_results(folder)
    keys = {r.hash for r in spec.runs()}
    df = df[df["key"].isin(keys)]
    beyond = df["beyond_lateral_bound"] if "beyond_lateral_bound" in df else pd.Series(False, index=df.index)
    counts = (
        df.assign(bar=df["bar_passed"].astype(bool), beyond=beyond.fillna(False).astype(bool))
        .groupby(["actuators.set", "limit_reason"])
        .agg(runs=("key", "size"), bar=("bar", "sum"), beyond=("beyond", "sum"))
        .reset_index()
        .to_dict(orient="records")
    )
    return _png(envelope_figure(df)), counts


def _comparison(
    cache: Path, samples: int, fault_draws: int, reuse: bool
) -> tuple[list[dict[str, Any]], dict[str, str], list[dict[str, Any]]]:
    """The controllers compared (:mod:`astropark.experiments.compare`): the per-controller table,
    its figures and (``fault_draws`` > 0) the one-fault-at-a-time table. Stored in
    ``cache/compare`` and resumed there."""
    from ..experiments.compare import run_compare, run_fault_study, summarize_controllers, summarize_faults
    from .plotting import compare_figures, fault_figure

    folder = cache / "compare"
    stale = not reuse
    for manifest in folder.glob("**/manifest.json"):
        stale = stale or json.loads(manifest.read_text()).get("code") != code_fingerprint()
    df = run_compare(folder, samples=samples, workers=2, restart=stale)
    figs = {k: _png(f) for k, f in compare_figures(df).items()}
    faults: list[dict[str, Any]] = []
    if fault_draws:
        fdf = run_fault_study(folder / "faults", draws=fault_draws, workers=2, restart=stale)
        faults = _fault_cells(summarize_faults(fdf))
        figs["faults"] = _png(fault_figure(fdf))
    return summarize_controllers(df), figs, faults


def _fault_cells(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The fault table's rows: fault, level, runs per controller and the share parked by each."""
    cells: dict[tuple[str, float], dict[str, Any]] = {}
    for r in rows:
        c = cells.setdefault((r["fault"], r["level"]), {"fault": r["fault"], "level": r["level"], "parked": {}})
        c["parked"][r["controller"]] = r["parked_fraction"]
        c["runs"] = r["runs"]
    return list(cells.values())


def _scaling_rows() -> list[dict[str, Any]]:
    """Tables V-VII: the paper's printed models beside our paper and travel-limited scalings."""
    rows = []
    for m, v0, k, t_s, c_ts, s_c in PAPER_SCALING_TABLE:
        ours = scale_paper(m, v0)
        limited = scale_travel_limited(m, v0)
        printed = paper_table_params(m, v0)
        assert printed is not None  # every row of the table is a printed case
        rows.append(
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
                "travel_paper": travel_m(printed),
                "travel_ours": travel_m(ours),
                "travel_limited": travel_m(limited),
                "alpha": limited.t_s_s / ours.t_s_s,
            }
        )
    return rows


def _facts(b1: ParkingResult, b1_catch: ParkingResult, scaling_rows: list[dict[str, Any]]) -> dict[str, float]:
    """The numbers the report's prose quotes, computed here (see :mod:`.report_text`)."""
    from ..constants import ETA
    from ..metrics.score import score_features
    from ..trials.features import Features

    def printed(col: int) -> Features:
        return Features(
            1.0716,
            TABLE_IV["peak_force_n"][col],
            0.2,
            0.15,
            TABLE_IV["stabilization_time_s"][col],
            "speed",
            TABLE_IV["parking_distance_m"][col],
            TABLE_IV["velocity_fluctuation_m_s2"][col],
            0.01,
            0.01,
        )

    from ..simulation import build_robot_for

    diffs = [100 * abs(r["c_diff"]) for r in scaling_rows]
    plan = b1.summary.touchdown.plan if b1.summary.touchdown else {}
    tip_mass = build_robot_for(b1.config).tip_impact_mass_kg["left"]
    travel = {r["v0"]: r["travel_paper"] for r in scaling_rows if r["m"] == 80.0}
    return {
        "s_max_m": b1.summary.s_max_m,
        "touchdown_n": b1.summary.touchdown_peak_force_n,
        "touchdown_ratio": b1.summary.touchdown_peak_force_n / b1.summary.expected.peak_force_n,
        "touchdown_catch_n": b1_catch.summary.touchdown_peak_force_n,
        "touchdown_speed": float(plan["touchdown_speed_m_s"]),
        "match_mm": 1e3 * float(plan["match_distance_m"]),
        "fold_mm": 1e3 * float(plan["fold_m"]),
        "tip_mass": tip_mass,
        "gamma_expected": score_features(printed(1), printed(0), gamma_v=ETA).gamma,
        "gamma_robot": score_features(printed(2), printed(0), gamma_v=ETA).gamma,
        "c_diff_lo": min(diffs),
        "c_diff_hi": max(diffs),
        "travel_20": travel[2.0],
        "travel_35": travel[3.5],
    }


def _animations(out: Path, b1_dir: Path) -> tuple[dict[str, str], str]:
    """GIFs of B.1 and B.4 (travel-limited), and which renderer made them."""
    from .animation import animate

    b4_dir = out / "b4"
    write_run_folder(run_parking(builtin_studies()["B.4"].cases[0].config("travel-limited")), b4_dir)
    anims, used = {}, set()
    for name, d in (("B.1", b1_dir), ("B.4", b4_dir)):
        path, u = animate(d, fmt="gif", size=(480, 360), fps=20)
        used.add(u)
        anims[name] = _file_uri(path, "image/gif")
    return anims, "MuJoCo offscreen rendering" if used == {"mujoco"} else "matplotlib drawing (no GL context)"


def build_report(
    out: str | Path,
    *,
    reuse: bool = True,
    animations: bool = True,
    envelope_spec: str | Path | None = "envelope",
    convergence: bool = True,
    compare_samples: int | None = 200,
    compare_fault_draws: int = 8,
) -> Path:
    """Run (or reuse) everything and write ``out/report.html``; returns its path.

    Args:
        out: the report folder.
        reuse: reuse the study runs (and the envelope sweep) stored in ``out/cache`` by this code.
        animations: render the B.1 and B.4 animations.
        envelope_spec: the envelope sweep spec (the built-in ``envelope``, 108 runs, by default;
            ``None``: no envelope section).
        convergence: run the physics-step convergence study (several minutes).
        compare_samples: Monte Carlo draws per controller of the comparison (``None``: no
            comparison section).
        compare_fault_draws: shared draws per controller and level of the one-fault-at-a-time
            study (0: none).
    """
    from jinja2 import Environment, PackageLoader, select_autoescape

    out_p = Path(out)
    out_p.mkdir(parents=True, exist_ok=True)
    b1_dir = out_p / "b1"
    b1 = run_parking(ParkingConfig())
    b1_catch = run_parking(ParkingConfig().replace({"scenario.start": "catch"}))
    write_run_folder(b1, b1_dir)
    s_max = b1.summary.s_max_m
    figs = {p.stem.split("_")[0]: _file_uri(p, "image/png") for p in write_figures(b1, b1_dir)}
    runs = _study_runs(out_p / "cache", reuse)
    tl = {k: v for k, v in runs.items() if k[2] == "travel-limited" and k[3] == "approach"}
    figs["fig19"], figs["fig20"] = _force_position_figs(
        [v for k, v in tl.items() if k[0] == "B.2"], "v_x_m_s", "Figs. 19-20 (B.2)", s_max
    )
    figs["fig21"], figs["fig22"] = _force_position_figs(
        [v for k, v in tl.items() if k[0] == "B.3"], "mass_kg", "Figs. 21-22 (B.3)", s_max
    )
    figs |= _b4_figs(next(v for k, v in tl.items() if k[0] == "B.4"))
    conv = _convergence() if convergence else []
    from ..experiments.stiction_study import stiction_study

    stiction = stiction_study()
    anims, anim_note = _animations(out_p, b1_dir) if animations else ({}, "")
    envelope_map, envelope_counts = _envelope(out_p / "cache", envelope_spec, reuse) if envelope_spec else ("", [])
    compare_rows, compare_figs, fault_rows = (
        _comparison(out_p / "cache", compare_samples, compare_fault_draws, reuse) if compare_samples else ([], {}, [])
    )
    scaling_rows = _scaling_rows()
    facts = _facts(b1, b1_catch, scaling_rows)
    env = Environment(
        loader=PackageLoader("astropark.reporting", "templates"), autoescape=select_autoescape(["html", "j2"])
    )
    env.filters["f"] = format_number
    env.filters["pct"] = lambda x: f"{100 * x:+.1f} %" if isinstance(x, float) and math.isfinite(x) else "-"
    env.filters["fixed"] = lambda x, n=3: f"{x:+.{n}f}" if isinstance(x, float) and math.isfinite(x) else "-"
    env.filters["share"] = lambda x: f"{100 * x:.1f} %" if isinstance(x, float) and math.isfinite(x) else "-"
    env.filters["pct2"] = lambda x: f"{100 * x:+.2f} %" if isinstance(x, float) and math.isfinite(x) else "-"
    html = env.get_template("report.html.j2").render(
        version=__version__,
        generated=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        table_iv=_table_iv(b1, b1_catch),
        b1=b1,
        b1_catch=b1_catch,
        b1_checks=b1.quality_checks(),
        touchdown_rows=_touchdown_rows(runs),
        envelope_map=envelope_map,
        envelope_counts=envelope_counts,
        compare_rows=compare_rows,
        compare_figs=compare_figs,
        compare_samples=compare_samples,
        fault_rows=fault_rows,
        fault_draws=compare_fault_draws,
        controller_kinds=CONTROLLER_KINDS,
        rows=[cr.row for cr in runs.values()],
        scaling_rows=scaling_rows,
        figs=figs,
        conv=conv,
        stiction=stiction,
        anims=anims,
        anim_note=anim_note,
        human=b1.human,
        s_max_m=s_max,
        choices=[(c, why.format(**facts)) for c, why in ENGINEERING_CHOICES],
        paper_notes=[(c, why.format(**facts)) for c, why in PAPER_NOTES],
    )
    path = out_p / "report.html"
    path.write_text(html, encoding="utf-8")
    return path
