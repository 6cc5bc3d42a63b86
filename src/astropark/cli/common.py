"""Shared pieces of the command line: the typer app, the console, option types, formatting."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from ..constants import TABLE_IV
from ..trials.features import Features
from ..trials.preprocess import PreparedTrial
from ..trials.reference import reference_trial
from ..trials.trial import Trial, read_trial

#: Exit status of a parking that failed (a result, not an error); bad input exits 2.
EXIT_PARKING_FAILED = 1

app = typer.Typer(
    name="astropark",
    help="Humanoid parking of a robot astronaut: human trials, expected model, simulator, score.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
out = Console(width=None if sys.stdout.isatty() else 120)

MassOpt = Annotated[float | None, typer.Option("--mass-kg", help="Total moving mass, kg (overrides the file).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of tables.")]
ForceChannelOpt = Annotated[str | None, typer.Option(help="C3D: analog channel of the normal force.")]
MarkerOpt = Annotated[str | None, typer.Option(help="C3D: torso marker label.")]
AxisOpt = Annotated[str, typer.Option(help="C3D: wall-normal lab axis, optionally signed (x, -y, ...).")]
ForceScaleOpt = Annotated[float, typer.Option("--force-scale-n", help="C3D: newtons per analog unit.")]
UnitsOpt = Annotated[str | None, typer.Option(help="C3D: marker units (mm, cm, m); default from the file.")]
ForcePlatformOpt = Annotated[
    list[int] | None,
    typer.Option("--force-platform", help="C3D: force platform (1-based) whose force is the hands' (repeatable)."),
]


def _load(
    path: Path | None,
    mass_kg: float | None,
    force_channel: str | None = None,
    marker: str | None = None,
    axis: str = "x",
    force_scale_n: float = 1.0,
    position_units: str | None = None,
    force_platforms: list[int] | None = None,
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
        path,
        mass_kg=mass_kg,
        force_channel=force_channel,
        marker=marker,
        axis=axis,
        force_scale_n=force_scale_n,
        position_units=position_units,
        force_platforms=tuple(force_platforms) if force_platforms else None,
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
