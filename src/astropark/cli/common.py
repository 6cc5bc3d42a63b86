"""Shared pieces of the command line: the typer app, the console, option types, formatting."""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from ..constants import TABLE_IV
from ..errors import ParameterError
from ..formatting import format_number
from ..trials.features import Features
from ..trials.preprocess import PreparedTrial
from ..trials.reference import reference_trial
from ..trials.trial import Trial, read_trial

app = typer.Typer(
    name="astropark",
    help="Humanoid parking of a robot astronaut: human trials, expected model, simulator, score.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
#: Feature labels: v0 contact speed, f_max peak force, t_h peak time, t_d stabilization time,
#: a_min most negative torso acceleration (velocity fluctuation), s parking distance.
FEATURE_LEGEND = (
    "v0 contact speed, f_max peak force, t_h its time, t_d stabilization time, a_min velocity "
    "fluctuation (most negative acceleration), s parking distance"
)
out = Console(width=None if sys.stdout.isatty() or "COLUMNS" in os.environ else 120)

MassOpt = Annotated[float | None, typer.Option("--mass-kg", help="Total moving mass, kg (overrides the file).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of tables.")]
ForceChannelOpt = Annotated[str | None, typer.Option(help="C3D: analog channel of the normal force.")]
MarkerOpt = Annotated[str | None, typer.Option(help="C3D: torso marker label.")]
AxisOpt = Annotated[str, typer.Option(help="C3D: wall-normal lab axis, optionally signed (x, -y, ...).")]
ForceScaleOpt = Annotated[float, typer.Option("--force-scale-n", help="C3D: newtons per analog unit.")]
UnitsOpt = Annotated[
    str | None, typer.Option(help="Position units (mm, cm, m); default: the file's (CSV '# position_units:').")
]
ForceUnitsOpt = Annotated[str | None, typer.Option(help="CSV: force units (N, kN); default '# force_units:' or N.")]
NoCheckOpt = Annotated[
    bool, typer.Option("--no-consistency-check", help="Accept a trial whose units or mass look wrong.")
]
ForcePlatformOpt = Annotated[
    list[int] | None,
    typer.Option("--force-platform", help="C3D: force platform (1-based) whose force is the hands' (repeatable)."),
]


@dataclass(frozen=True)
class TrialOptions:
    """How to read trial files: one definition for every command that reads them."""

    mass_kg: float | None = None
    position_units: str | None = None
    force_units: str | None = None
    force_channel: str | None = None
    force_platforms: tuple[int, ...] | None = None
    marker: str | None = None
    axis: str = "x"
    force_scale_n: float = 1.0
    check_consistency: bool = True

    def read(self, path: Path | None) -> Trial:
        """The trial at ``path`` (the embedded reference for ``None``), with the options that
        apply to its format: C3D options to ``.c3d`` files, the unit options to CSV files."""
        if path is None:
            trial = reference_trial()
            if self.mass_kg is not None:
                from dataclasses import replace

                if not self.mass_kg > 0:
                    raise ParameterError(f"--mass-kg must be > 0, got {self.mass_kg:g}")
                trial = replace(trial, mass_kg=float(self.mass_kg))
            return trial
        if path.suffix.lower() == ".c3d":
            return read_trial(
                path,
                mass_kg=self.mass_kg,
                force_channel=self.force_channel,
                marker=self.marker,
                axis=self.axis,
                force_platforms=self.force_platforms,
                force_scale_n=self.force_scale_n,
                position_units=self.position_units,
            )
        return read_trial(path, mass_kg=self.mass_kg, position_units=self.position_units, force_units=self.force_units)

    def prepare(self, path: Path | None) -> PreparedTrial:
        from ..trials.preprocess import prepare_trial

        return prepare_trial(self.read(path), check_consistency=self.check_consistency)


def trial_options(
    mass_kg: float | None,
    position_units: str | None,
    force_units: str | None,
    force_channel: str | None,
    force_platform: list[int] | None,
    marker: str | None,
    axis: str,
    force_scale_n: float,
    no_check: bool,
) -> TrialOptions:
    return TrialOptions(
        mass_kg,
        position_units,
        force_units,
        force_channel,
        tuple(force_platform) if force_platform else None,
        marker,
        axis,
        force_scale_n,
        not no_check,
    )


FEATURE_ROWS = (
    ("v0_m_s", "v0 (m/s)", None),
    ("peak_force_n", "f_max (N)", "peak_force_n"),
    ("peak_time_s", "t_h (s)", None),
    ("stabilization_time_s", "t_d (s)", "stabilization_time_s"),
    ("velocity_fluctuation_m_s2", "a_min (m/s^2)", "velocity_fluctuation_m_s2"),
    ("parking_distance_m", "s (m)", "parking_distance_m"),
)


def _features_table(title: str, columns: dict[str, Features], paper_col: int | None = None) -> Table:
    table = Table(title=title)
    table.add_column("feature")
    for name in columns:
        table.add_column(name, justify="right")
    if paper_col is not None:
        table.add_column("paper's " + ("human" if paper_col == 0 else "expected model"), justify="right")
    for key, label, paper_key in FEATURE_ROWS:
        row = [label] + [format_number(getattr(f, key)) for f in columns.values()]
        if paper_col is not None:
            row.append(format_number(TABLE_IV[paper_key][paper_col]) if paper_key else "")
        table.add_row(*row)
    return table


def share_text(k: int, n: int) -> str:
    """``k`` of ``n`` as a share with one binomial standard error: ``19/20 (95 +- 5 %)``."""
    if n <= 0:
        return "0/0"
    p = k / n
    return f"{k}/{n} ({100 * p:.0f} +- {100 * math.sqrt(p * (1 - p) / n):.0f} %)"


def print_verdict(line: str, exit_code: int) -> None:
    """The command's last line: its verdict, green when it parked and met the bar."""
    colour = {0: "green", 3: "yellow"}.get(exit_code, "red")
    out.print(f"[{colour}]{line}[/{colour}]", highlight=False, soft_wrap=True)


def _thresholds_line(p: PreparedTrial) -> str:
    return (
        f"stop thresholds applied: f_stop = {p.thresholds.f_stop_n:.3g} N, v_stop = {p.thresholds.v_stop_m_s:.3g} m/s "
        f"(noise: force {p.force_noise_n:.3g} N, position {p.position_noise_m * 1e3:.3g} mm, filtered velocity "
        f"{p.velocity_noise_m_s * 1e3:.3g} mm/s); contact at t = {p.onset_time_s:.4f} s on the trial clock"
    )
