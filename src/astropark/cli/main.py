"""The ``astropark`` command line (typer + rich).

Every error the user can cause (bad file, bad option, impossible value) ends with one line on
stderr naming the problem and exit status 2, never a traceback.
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer
from rich.console import Console
from rich.table import Table

from .. import __version__
from ..constants import PAPER_S_MAX_M, TABLE_IV
from ..errors import AstroparkError
from ..trials.features import Features
from ..expected.identification import METHODS, fit_expected_model
from ..trials.preprocess import PreparedTrial, prepare_trial
from ..trials.reference import DEFAULT_SEED, reference_trial, write_reference
from ..metrics.score import score
from ..trials.trial import Trial, read_trial

app = typer.Typer(
    name="astropark",
    help="Humanoid parking of a robot astronaut: human trials, expected model, simulator, score.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
out = Console(width=None if sys.stdout.isatty() else 120)

MassOpt = Annotated[Optional[float], typer.Option("--mass-kg", help="Total moving mass, kg (overrides the file).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of tables.")]
ForceChannelOpt = Annotated[Optional[str], typer.Option(help="C3D: analog channel of the normal force.")]
MarkerOpt = Annotated[Optional[str], typer.Option(help="C3D: torso marker label.")]
AxisOpt = Annotated[str, typer.Option(help="C3D: wall-normal lab axis, optionally signed (x, -y, ...).")]
ForceScaleOpt = Annotated[float, typer.Option("--force-scale-n", help="C3D: newtons per analog unit.")]
UnitsOpt = Annotated[Optional[str], typer.Option(help="C3D: marker units (mm, cm, m); default from the file.")]


def _load(
    path: Optional[Path],
    mass_kg: Optional[float],
    force_channel: Optional[str] = None,
    marker: Optional[str] = None,
    axis: str = "x",
    force_scale_n: float = 1.0,
    position_units: Optional[str] = None,
) -> Trial:
    if path is None:
        trial = reference_trial()
        if mass_kg is not None:
            from dataclasses import replace

            from ..errors import require_positive

            require_positive("mass_kg", mass_kg)
            trial = replace(trial, mass_kg=float(mass_kg))
        return trial
    return read_trial(
        path, mass_kg=mass_kg, force_channel=force_channel, marker=marker, axis=axis,
        force_scale_n=force_scale_n, position_units=position_units,
    )


def _fmt(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}" if math.isfinite(x) else "inf" if x > 0 else "n/a"


FEATURE_ROWS = (
    ("v0_m_s", "contact speed v0 (m/s)", None),
    ("peak_force_n", "peak contact force (N)", "peak_force_n"),
    ("peak_time_s", "peak time t_h (s)", None),
    ("stabilization_time_s", "stabilization time t_d (s)", "stabilization_time_s"),
    ("velocity_fluctuation_m_s2", "velocity fluctuation a_min (m/s^2)", "velocity_fluctuation_m_s2"),
    ("parking_distance_m", "parking distance s (m)", "parking_distance_m"),
)


def _features_table(title: str, columns: dict[str, Features], paper_col: int | None = None) -> Table:
    table = Table(title=title)
    table.add_column("feature")
    for name in columns:
        table.add_column(name, justify="right")
    if paper_col is not None:
        table.add_column("paper's " + ("human" if paper_col == 0 else "expected model"), justify="right")
    for key, label, paper_key in FEATURE_ROWS:
        row = [label] + [_fmt(getattr(f, key)) for f in columns.values()]
        if paper_col is not None:
            row.append(_fmt(TABLE_IV[paper_key][paper_col]) if paper_key else "")
        table.add_row(*row)
    return table


def _thresholds_line(p: PreparedTrial) -> str:
    return (
        f"stop thresholds applied: f_stop = {p.thresholds.f_stop_n:.3g} N, v_stop = {p.thresholds.v_stop_m_s:.3g} m/s "
        f"(noise: force {p.force_noise_n:.3g} N, position {p.position_noise_m * 1e3:.3g} mm, filtered velocity "
        f"{p.velocity_noise_m_s * 1e3:.3g} mm/s); contact at t = {p.onset_time_s:.4f} s on the trial clock"
    )


@app.command()
def fit(
    trial: Annotated[Optional[Path], typer.Argument(help="Trial file (.csv or .c3d); default: the reference trial.")] = None,
    mass_kg: MassOpt = None,
    method: Annotated[str, typer.Option(help="Identification method: paper | refined.")] = "refined",
    json_out: JsonOpt = False,
    force_channel: ForceChannelOpt = None,
    marker: MarkerOpt = None,
    axis: AxisOpt = "x",
    force_scale_n: ForceScaleOpt = 1.0,
    position_units: UnitsOpt = None,
) -> None:
    """Fit the expected model to a trial and compare the model with it."""
    if method not in METHODS:
        raise typer.BadParameter(f"must be one of {', '.join(METHODS)}, got {method!r}", param_hint="--method")
    tr = _load(trial, mass_kg, force_channel, marker, axis, force_scale_n, position_units)
    prepared = prepare_trial(tr)
    paper = fit_expected_model(prepared, method="paper")
    result = paper if method == "paper" else fit_expected_model(prepared, method="refined")
    synthetic = tr.metadata.get("synthetic", "").lower() == "true"
    if json_out:
        p = result.params
        doc: dict[str, Any] = {
            "method": result.method,
            "source": tr.source,
            "synthetic": synthetic,
            "parameters": {
                "k_n_per_m": p.k_n_per_m,
                "t_s_s": p.t_s_s,
                "c_ts_n_s_per_m": p.c_ts_n_s_per_m,
                "s_c_n_s_per_m2": p.s_c_n_s_per_m2,
                "mass_kg": p.mass_kg,
                "v0_m_s": p.v0_m_s,
            },
            "trial": prepared.features.to_json_dict(),
            "model": result.features.to_json_dict(),
            "gamma": result.score.to_json_dict()["gamma"],
            "thresholds": {"f_stop_n": prepared.thresholds.f_stop_n, "v_stop_m_s": prepared.thresholds.v_stop_m_s},
        }
        typer.echo(json.dumps(doc, indent=2))
        return
    label = f"{tr.source}" + (" [SYNTHETIC]" if synthetic else "")
    out.print(f"[bold]astropark fit[/bold] {label}: mass {tr.mass_kg:g} kg, {tr.rate_hz:.0f} Hz, {tr.time_s.size} samples")
    out.print(_thresholds_line(prepared))
    ptab = Table(title="expected-model parameters")
    ptab.add_column("parameter")
    ptab.add_column("paper (eqs. 9-11)", justify="right")
    if result.method == "refined":
        ptab.add_column("refined", justify="right")
    for key, label_ in (
        ("k_n_per_m", "k_e (N/m)"), ("t_s_s", "t_s (s)"), ("c_ts_n_s_per_m", "c_ts (N s/m)"),
        ("s_c_n_s_per_m2", "s_c (N s/m^2)"),
    ):
        row = [label_, _fmt(getattr(paper.params, key), 5)]
        if result.method == "refined":
            row.append(_fmt(getattr(result.params, key), 5))
        ptab.add_row(*row)
    out.print(ptab)
    out.print(f"c_ts from the trial's own x(t_s), v(t_s): {_fmt(result.c_ts_data_n_s_per_m, 5)} N s/m")
    cols = {"trial": prepared.features, "model (paper)": paper.features}
    if result.method == "refined":
        cols["model (refined)"] = result.features
    out.print(_features_table("features", cols, paper_col=0))
    gt = Table(title="Gamma of the model vs the trial (1 = identical)")
    for c in ("method", "Gamma", "Gamma_f", "Gamma_t", "Gamma_s", "Gamma_v"):
        gt.add_column(c, justify="right")
    for r in ([paper] if result.method == "paper" else [paper, result]):
        s = r.score
        gt.add_row(r.method, *(_fmt(x) for x in (s.gamma, s.gamma_f, s.gamma_t, s.gamma_s, s.gamma_v)))
    out.print(gt)


@app.command()
def evaluate(
    run: Annotated[Path, typer.Argument(help="The run to score, in trial format (.csv or .c3d).")],
    human: Annotated[Path, typer.Option("--human", help="The human trial to score against.")],
    mass_kg: MassOpt = None,
    s_max_m: Annotated[float, typer.Option(help="Travel limit s_max, m.")] = PAPER_S_MAX_M,
    json_out: JsonOpt = False,
) -> None:
    """Score one trial-format file against a human trial with Gamma (eqs. 24-28)."""
    h = prepare_trial(_load(human, mass_kg))
    r = prepare_trial(_load(run, mass_kg))
    sc = score(r.record, h.record, human_features=h.features, s_max_m=s_max_m)
    if json_out:
        typer.echo(json.dumps(sc.to_json_dict(), indent=2))
        return
    out.print(_features_table("features", {"run": r.features, "human": h.features}))
    out.print(
        f"Gamma = {_fmt(sc.gamma)} (f {_fmt(sc.gamma_f)}, t {_fmt(sc.gamma_t)}, s {_fmt(sc.gamma_s)}, "
        f"v {_fmt(sc.gamma_v)})" + (f"  FAILED: {sc.reason}" if sc.failed else "")
    )


@app.command("run")
def run_cmd(
    mass_kg: Annotated[float, typer.Option("--mass-kg", help="Robot total mass, kg.")] = 80.0,
    v0: Annotated[float, typer.Option("--v0", help="Normal torso speed at contact, m/s.")] = 1.0716,
    vy: Annotated[float, typer.Option("--vy", help="Tangential torso speed at contact, m/s.")] = 0.0,
    duration_s: Annotated[float, typer.Option("--duration-s", help="Simulated time after contact, s.")] = 1.2,
    scaling: Annotated[str, typer.Option(help="Expected model away from the human's mass and speed: "
                                         "paper | travel-limited.")] = "paper",
    out_dir: Annotated[Optional[Path], typer.Option("--out", help="Output folder (default runs/<timestamp>).")] = None,
    json_out: JsonOpt = False,
) -> None:
    """Simulate the robot parking (study B.1 by default) and compare it with Table IV."""
    import datetime

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..experiments.parking import Scenario, run_parking
    from ..reporting.plotting import write_figures

    scenario = Scenario(mass_kg=mass_kg, v0_m_s=v0, v_y_m_s=vy, duration_s=duration_s, scaling=scaling)
    folder = out_dir or Path("runs") / datetime.datetime.now().strftime("run-%Y%m%d-%H%M%S")
    err = Console(stderr=True)
    with Progress(TextColumn("simulating"), BarColumn(), TextColumn("{task.completed:.2f}/{task.total:.2f} s"),
                  TimeElapsedColumn(), console=err, disable=json_out, transient=True) as prog:
        task = prog.add_task("sim", total=duration_s)
        result = run_parking(scenario, progress=lambda t: prog.update(task, completed=t))
    folder.mkdir(parents=True, exist_ok=True)
    result.trajectory.to_parquet(folder / "trajectory.parquet")
    summary = result.summary()
    (folder / "summary.json").write_text(json.dumps(summary, indent=2))
    write_figures(result, folder)
    if json_out:
        typer.echo(json.dumps(summary, indent=2))
        return
    table = Table(title=f"Table IV comparison (m = {mass_kg:g} kg, v0 = {v0:g} m/s); human is the SYNTHETIC reference")
    for c in ("feature", "human", "expected model", "robot", "paper human", "paper expected", "paper robot"):
        table.add_column(c, justify="right")
    cols = (result.human.features, result.expected_features, result.robot_features)
    for key, label, paper_key in FEATURE_ROWS:
        if paper_key is None:
            continue
        table.add_row(label, *(_fmt(getattr(f, key)) for f in cols), *(_fmt(v) for v in TABLE_IV[paper_key]))
    table.add_row("Gamma", "1", _fmt(result.expected_score.gamma), _fmt(result.robot_score.gamma),
                  *(_fmt(v) for v in TABLE_IV["gamma"]))
    out.print(table)
    r = summary["robot"]
    assert isinstance(r, dict)
    out.print(
        f"touchdown peak (first 50 ms, physics-step resolution): {r['touchdown_peak_force_n']:.1f} N; "
        f"hand slip {r['hand_slip_m'] * 1e3:.2f} mm; final yaw {r['final_yaw_deg']:.3f} deg; s_max {result.s_max_m:.3f} m"
    )
    if result.robot_score.failed:
        out.print(f"[red]robot parking FAILED: {result.robot_score.reason}[/red]")
    qt = Table(title="quality bar (issue 3, study B.1)")
    qt.add_column("check")
    qt.add_column("value", justify="right")
    qt.add_column("", justify="center")
    for name, (value, ok) in result.quality_checks().items():
        qt.add_row(name, _fmt(value), "[green]pass[/green]" if ok else "[red]FAIL[/red]")
    out.print(qt)
    out.print(f"wrote {folder}/trajectory.parquet, summary.json and fig15-18 PNGs")


@app.command()
def study(
    name: Annotated[str, typer.Argument(help="B.1 .. B.4, 'all', or a study .toml file.")],
    json_out: JsonOpt = False,
    out_dir: Annotated[Optional[Path], typer.Option("--out", help="Write study.json here too.")] = None,
    jobs: Annotated[int, typer.Option("--jobs", help="Parallel processes (joblib).")] = 1,
) -> None:
    """Run the paper's studies (Table III) with the paper's and the travel-limited scaling."""
    from ..errors import require_positive
    from ..experiments.studies import case_checks, resolve_studies, run_studies

    require_positive("jobs", jobs)
    studies = resolve_studies(name)
    err = Console(stderr=True)
    with err.status(f"running {sum(len(s.cases) for s in studies) * 2} parkings", spinner="dots") if not json_out else contextlib.nullcontext():
        rows = run_studies(studies, n_jobs=jobs)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "study.json").write_text(json.dumps(rows, indent=2))
    if json_out:
        typer.echo(json.dumps(rows, indent=2))
        return
    table = Table(title="studies: robot vs its expected model")
    for c in ("study", "case", "scaling", "exp. travel (m)", "f_max r/e (N)", "t_d r/e (s)", "s r/e (m)", "Gamma",
              "yaw (deg)", "v_y end", "bar", "reason"):
        table.add_column(c)
    for row in rows:
        r, e = row.get("robot") or {}, row.get("expected") or {}
        def pair(k: str) -> str:
            a, b = r.get(k), e.get(k)
            return f"{_fmt(a) if a is not None else '-'} / {_fmt(b) if b is not None else '-'}"
        checks = case_checks(row)
        verdict = "pass" if all(checks.values()) else "FAIL: " + ", ".join(k for k, v in checks.items() if not v)
        table.add_row(str(row["study"]), str(row["case"]), str(row["scaling"]), _fmt(row.get("expected_travel_m") or math.nan),
                      pair("peak_force_n"), pair("stabilization_time_s"), pair("parking_distance_m"),
                      _fmt(row["gamma"]) if row["gamma"] is not None else "inf",
                      _fmt(row["final_yaw_deg"]) if row["final_yaw_deg"] is not None else "-",
                      _fmt(row["final_vy_m_s"]) if row["final_vy_m_s"] is not None else "-", verdict,
                      str(row["reason"] or ""))
    out.print(table)


@app.command()
def sweep(
    spec_path: Annotated[Path, typer.Argument(metavar="SPEC.toml", help="Sweep spec (see astropark.sweep).")],
    out_dir: Annotated[Optional[Path], typer.Option("--out", help="Results folder (default runs/sweep-<name>).")] = None,
    workers: Annotated[int, typer.Option("--workers", help="Local worker processes.")] = 2,
    cluster: Annotated[Optional[str], typer.Option("--cluster", help="tcp://HOST:PORT (Dask), ray://HOST:PORT or ray.")] = None,
    restart: Annotated[bool, typer.Option("--restart", help="Discard results of a different spec in --out.")] = False,
) -> None:
    """Run a parameter sweep; rerunning resumes where it stopped."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from ..errors import ParameterError
    from ..experiments.sweep import load_spec, run_sweep, stored_keys

    if workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {workers}")
    spec = load_spec(spec_path)
    folder = out_dir or Path("runs") / f"sweep-{spec.name}"
    total = len(spec.runs())
    already = len(stored_keys(folder) & {r.key for r in spec.runs()}) if not restart else 0
    counts = {"failed": 0}
    t0 = __import__("time").perf_counter()
    with Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("failed {task.fields[failed]}"), TextColumn("{task.fields[rate]} runs/s"),
                  TimeRemainingColumn(), console=Console(stderr=True)) as prog:
        task = prog.add_task(spec.name, total=total, completed=already, failed=0, rate="-")

        def on_row(row: dict[str, object]) -> None:
            counts["failed"] += bool(row.get("failed"))
            done = prog.tasks[0].completed + 1 - already
            rate = done / max(__import__("time").perf_counter() - t0, 1e-9)
            prog.update(task, advance=1, failed=counts["failed"], rate=f"{rate:.2f}")

        had, ran = run_sweep(spec, folder, workers=workers, cluster=cluster, restart=restart, on_row=on_row)
    out.print(f"{spec.name}: {had} runs were already stored, {ran} run now ({counts['failed']} failed); results in {folder}")


@app.command("sweep-summary")
def sweep_summary(
    folder: Annotated[Path, typer.Argument(help="A sweep's results folder.")],
    json_out: JsonOpt = False,
) -> None:
    """Summarise a sweep: parked / failed by reason, Gamma quantiles, and maps."""
    from ..reporting.plotting import write_sweep_maps
    from ..experiments.sweep import read_results, summarize

    df = read_results(folder)
    summary = summarize(df)
    paths = write_sweep_maps(df, folder)
    if json_out:
        typer.echo(json.dumps(summary | {"figures": [str(p) for p in paths]}, indent=2))
        return
    t = Table(title=f"sweep {folder}: {summary['runs']} runs")
    t.add_column("outcome")
    t.add_column("runs", justify="right")
    t.add_row("parked (finite Gamma, at rest, |yaw| < 2 deg)", str(summary["parked"]))
    t.add_row("stopped but sliding along the wall or turned", str(summary["not_at_rest"]))
    for reason, n in summary["failed_by_reason"].items():
        t.add_row(f"failed: {reason}", str(n))
    out.print(t)
    if summary["gamma_quantiles"]:
        out.print("Gamma quantiles (parked runs): " + ", ".join(f"{k} {v:.3f}" for k, v in summary["gamma_quantiles"].items()))
    out.print("wrote " + ", ".join(str(p) for p in paths))


@app.command()
def animate(
    run_dir: Annotated[Path, typer.Argument(help="A folder written by 'astropark run'.")],
    fmt: Annotated[str, typer.Option("--format", help="mp4 | gif.")] = "mp4",
    out_path: Annotated[Optional[Path], typer.Option("--out", help="Output file (default RUN_DIR/animation.FMT).")] = None,
    renderer: Annotated[str, typer.Option(help="auto | mujoco | matplotlib.")] = "auto",
) -> None:
    """Render a run: MuJoCo offscreen (EGL/OSMesa), else a matplotlib drawing."""
    from ..reporting.animation import animate as _animate

    path, used = _animate(run_dir, fmt=fmt, out=out_path, renderer=renderer)
    note = "" if used == "mujoco" else " (matplotlib drawing: no GL context could be made for MuJoCo)"
    out.print(f"wrote {path} with the {used} renderer{note}")


@app.command()
def report(
    out_dir: Annotated[Path, typer.Option("--out", help="Report folder.")] = Path("runs/report"),
    fresh: Annotated[bool, typer.Option("--fresh", help="Rerun the studies instead of reusing out/cache.")] = False,
    no_animations: Annotated[bool, typer.Option("--no-animations", help="Skip the animations.")] = False,
) -> None:
    """Run (or reuse) all studies and write a self-contained HTML reproduction report."""
    from ..reporting.report import build_report

    err = Console(stderr=True)
    with err.status("running B.1, the studies, the convergence study and the animations", spinner="dots"):
        path = build_report(out_dir, reuse=not fresh, animations=not no_animations)
    out.print(f"wrote {path}")


@app.command("make-reference")
def make_reference(
    out_path: Annotated[Path, typer.Option("--out", help="Where to write the CSV.")],
    seed: Annotated[int, typer.Option(help="Noise seed.")] = DEFAULT_SEED,
) -> None:
    """Regenerate the synthetic reference human trial (the embedded one uses the default seed)."""
    write_reference(str(out_path), seed=seed)
    out.print(f"wrote SYNTHETIC reference trial to {out_path} (seed {seed})")


@app.command()
def version() -> None:
    """Print the versions of astropark and MuJoCo."""
    import mujoco

    typer.echo(f"astropark {__version__}, mujoco {mujoco.__version__}")


def _one_line(msg: str) -> str:
    return " ".join(str(msg).split())


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every user error into one line and exit status 2."""
    try:
        rv = app(args=argv, prog_name="astropark", standalone_mode=False)
    except typer.Abort:
        print("astropark: aborted", file=sys.stderr)
        sys.exit(130)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (AstroparkError, OSError) as exc:
        print(f"astropark: error: {_one_line(str(exc))}", file=sys.stderr)
        sys.exit(2)
    except Exception as exc:
        # Usage errors of the click family (bad option, missing argument): typer re-exports
        # only some of their classes, so recognise them by their interface.
        if hasattr(exc, "format_message") and hasattr(exc, "exit_code"):
            print(f"astropark: error: {_one_line(exc.format_message())}", file=sys.stderr)
            sys.exit(2)
        raise
    sys.exit(rv if isinstance(rv, int) else 0)
