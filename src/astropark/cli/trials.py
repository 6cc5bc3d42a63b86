"""Commands on human trials: ``fit``, ``evaluate`` and ``make-reference``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from ..constants import PAPER_S_MAX_M
from ..errors import ParameterError
from ..expected.identification import METHODS, fit_expected_model
from ..formatting import format_number
from ..metrics.score import score
from ..trials.reference import DEFAULT_SEED, write_reference
from .common import (
    AxisOpt,
    ForceChannelOpt,
    ForcePlatformOpt,
    ForceScaleOpt,
    ForceUnitsOpt,
    JsonOpt,
    MarkerOpt,
    MassOpt,
    NoCheckOpt,
    UnitsOpt,
    _features_table,
    _thresholds_line,
    app,
    out,
    trial_options,
)

GAMMA_HELP = (
    "Gamma (eqs. 24-28) is the sum of four weighted parts; a parking identical to the human's scores exactly 1. "
    "Above 1: less human-like (a higher peak force, a slower or faster stop, more travel, a rougher velocity). "
    "Below 1 is possible when the run travels less or moves more smoothly than the human: not better, only "
    "different; look at the parts."
)


@app.command()
def fit(
    trial: Annotated[
        Path | None, typer.Argument(help="Trial file (.csv or .c3d); default: the reference trial.")
    ] = None,
    mass_kg: MassOpt = None,
    method: Annotated[str, typer.Option(help="Identification method: paper | refined.")] = "refined",
    json_out: JsonOpt = False,
    force_channel: ForceChannelOpt = None,
    marker: MarkerOpt = None,
    axis: AxisOpt = "x",
    force_scale_n: ForceScaleOpt = 1.0,
    position_units: UnitsOpt = None,
    force_units: ForceUnitsOpt = None,
    force_platform: ForcePlatformOpt = None,
    no_consistency_check: NoCheckOpt = False,
) -> None:
    """Fit the expected model to a trial and compare the model with it."""
    if method not in METHODS:
        raise typer.BadParameter(f"must be one of {', '.join(METHODS)}, got {method!r}", param_hint="--method")
    opts = trial_options(
        mass_kg,
        position_units,
        force_units,
        force_channel,
        force_platform,
        marker,
        axis,
        force_scale_n,
        no_consistency_check,
    )
    tr = opts.read(trial)
    from ..trials.preprocess import prepare_trial

    prepared = prepare_trial(tr, check_consistency=opts.check_consistency)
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
    out.print(
        f"[bold]astropark fit[/bold] {label}: mass {tr.mass_kg:g} kg, {tr.rate_hz:.0f} Hz, {tr.time_s.size} samples"
    )
    out.print(_thresholds_line(prepared))
    ptab = Table(title="expected-model parameters")
    ptab.add_column("parameter")
    ptab.add_column("paper (eqs. 9-11)", justify="right")
    if result.method == "refined":
        ptab.add_column("refined", justify="right")
    for key, label_ in (
        ("k_n_per_m", "k_e (N/m)"),
        ("t_s_s", "t_s (s)"),
        ("c_ts_n_s_per_m", "c_ts (N s/m)"),
        ("s_c_n_s_per_m2", "s_c (N s/m^2)"),
    ):
        row = [label_, format_number(getattr(paper.params, key), 5)]
        if result.method == "refined":
            row.append(format_number(getattr(result.params, key), 5))
        ptab.add_row(*row)
    out.print(ptab)
    out.print(f"c_ts from the trial's own x(t_s), v(t_s): {format_number(result.c_ts_data_n_s_per_m, 5)} N s/m")
    cols = {"trial": prepared.features, "model (paper)": paper.features}
    if result.method == "refined":
        cols["model (refined)"] = result.features
    out.print(_features_table("features", cols, paper_col=0))
    gt = Table(title="Gamma of the model vs the trial (1 = identical)")
    for c in ("method", "Gamma", "Gamma_f", "Gamma_t", "Gamma_s", "Gamma_v"):
        gt.add_column(c, justify="right")
    for r in [paper] if result.method == "paper" else [paper, result]:
        s = r.score
        gt.add_row(r.method, *(format_number(x) for x in (s.gamma, s.gamma_f, s.gamma_t, s.gamma_s, s.gamma_v)))
    out.print(gt)


@app.command(help="Score a run against a human trial with Gamma. " + GAMMA_HELP)
def evaluate(
    run: Annotated[Path, typer.Argument(help="A run folder (from 'astropark run') or a trial file (.csv, .c3d).")],
    human: Annotated[
        Path | None,
        typer.Option(
            "--human", help="The human trial; default: a run folder's own human, else the embedded synthetic reference."
        ),
    ] = None,
    mass_kg: MassOpt = None,
    s_max_m: Annotated[
        float | None, typer.Option(help="Travel limit s_max, m; default: a run folder's, else the paper's 0.433.")
    ] = None,
    json_out: JsonOpt = False,
    force_channel: ForceChannelOpt = None,
    marker: MarkerOpt = None,
    axis: AxisOpt = "x",
    force_scale_n: ForceScaleOpt = 1.0,
    position_units: UnitsOpt = None,
    force_units: ForceUnitsOpt = None,
    force_platform: ForcePlatformOpt = None,
    no_consistency_check: NoCheckOpt = False,
) -> None:
    opts = trial_options(
        mass_kg,
        position_units,
        force_units,
        force_channel,
        force_platform,
        marker,
        axis,
        force_scale_n,
        no_consistency_check,
    )
    run_file, human_label, run_human, run_s_max = _run_source(run)
    if human is not None:
        h, human_label = opts.prepare(human), str(human)
    elif run_human is not None:
        h = run_human
    else:
        h, human_label = opts.prepare(None), "the embedded SYNTHETIC reference human"
    r = opts.prepare(run_file)
    limit = s_max_m if s_max_m is not None else (run_s_max if run_s_max is not None else PAPER_S_MAX_M)
    sc = score(r.record, h.record, human_features=h.features, s_max_m=limit)
    if json_out:
        doc = sc.to_json_dict() | {"human": human_label, "s_max_m": limit, "features": r.features.to_json_dict()}
        typer.echo(json.dumps(doc, indent=2))
        return
    out.print(f"human: {human_label}; s_max {limit:.3f} m")
    out.print(_features_table("features", {"run": r.features, "human": h.features}))
    parts = ", ".join(f"{k} {format_number(getattr(sc, f'gamma_{k}'))}" for k in ("f", "t", "s", "v"))
    out.print(
        f"Gamma = {format_number(sc.gamma)} ({parts}); 1 = the human's parking"
        + (f"  FAILED: {sc.reason}" if sc.failed else "")
    )


def _run_source(run: Path):
    """(trial file, human label, the run's human, the run's s_max) for a run folder or a file."""
    if not run.is_dir():
        return run, "", None, None
    trial, summary = run / "robot_trial.csv", run / "summary.json"
    if not trial.is_file() or not summary.is_file():
        raise ParameterError(f"{run} is not a run folder (needs robot_trial.csv and summary.json from 'astropark run')")
    from ..config import REFERENCE_HUMAN, ParkingConfig
    from ..expected.provenance import load_human

    doc = json.loads(summary.read_text())
    cfg = ParkingConfig.from_file(summary)
    label = (
        "the run's human: the embedded SYNTHETIC reference"
        if cfg.expected.human_trial == REFERENCE_HUMAN
        else f"the run's human: {cfg.expected.human_trial}"
    )
    return trial, label, load_human(cfg.expected), doc.get("s_max_m")


@app.command("make-reference")
def make_reference(
    out_path: Annotated[Path, typer.Option("--out", help="Where to write the CSV.")],
    seed: Annotated[int, typer.Option(help="Noise seed.")] = DEFAULT_SEED,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Regenerate the synthetic reference human trial (the embedded one uses the default seed)."""
    if out_path.exists() and not force:
        raise ParameterError(f"--out {out_path} exists; pass --force to overwrite it")
    if not out_path.parent.is_dir():
        raise ParameterError(f"--out {out_path}: folder {out_path.parent} does not exist")
    write_reference(str(out_path), seed=seed)
    out.print(f"wrote SYNTHETIC reference trial to {out_path} (seed {seed})")
