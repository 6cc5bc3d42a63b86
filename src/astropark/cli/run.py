"""``astropark run`` (one parking) and ``astropark config show`` (the resolved configuration)."""

from __future__ import annotations

import datetime
import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from ..config import REFERENCE_HUMAN, ConfigError, ParkingConfig
from ..constants import TABLE_IV
from ..errors import ParameterError
from ..formatting import format_number
from .common import FEATURE_ROWS, JsonOpt, app, out, print_verdict
from .tables import Column, print_table

config_app = typer.Typer(
    help="The run configuration: every key, its default and its unit.", no_args_is_help=True, rich_markup_mode=None
)
app.add_typer(config_app, name="config")

ConfigOpt = Annotated[
    Path | None,
    typer.Option(
        "--config", metavar="FILE", help="A configuration TOML file, or a run's summary.json to reproduce that run."
    ),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set", metavar="KEY=VALUE", help="KEY=VALUE with a dotted key, e.g. --set contact.mu_s=0.6 (repeatable)."
    ),
]

#: Shortcut options of ``run`` -> the dotted key each sets.
SHORTCUTS = {
    "--mass-kg": "scenario.mass_kg",
    "--v0": "scenario.v_x_m_s",
    "--vy": "scenario.v_y_m_s",
    "--duration-s": "scenario.duration_s",
    "--scaling": "expected.scaling",
}


def resolve_config(
    config: Path | None, sets: list[str] | None, shortcuts: dict[str, Any] | None = None
) -> ParkingConfig:
    """The configuration from a file (or defaults), then the shortcut options, then ``--set``."""
    cfg = ParkingConfig.from_file(config) if config is not None else ParkingConfig()
    changes: dict[str, Any] = {}
    origin: dict[str, str] = {}
    for option, value in (shortcuts or {}).items():
        if value is not None:
            key = SHORTCUTS[option]
            try:
                cfg.replace({key: value})
            except ParameterError as exc:  # name the option the user typed
                raise ConfigError(str(exc).replace(key, f"{option} ({key})", 1)) from None
            changes[key] = value
            origin[key] = option
    for item in sets or []:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--set needs KEY=VALUE with a dotted key, got {item!r}")
        if key in origin:
            raise ConfigError(f"{key} is set twice: by {origin[key]} and by --set")
        changes[key] = value
        origin[key] = "--set"
    return cfg.replace(changes) if changes else cfg


#: Suffixes that make an --out folder look like a file name.
FILE_SUFFIXES = (".txt", ".json", ".csv", ".parquet", ".toml", ".png", ".gif", ".mp4", ".html")


def check_out_folder(folder: Path, *, force: bool = False) -> None:
    """Refuse, before any work, an --out that cannot be a run folder, one that already holds a
    run (unless ``force``: then its old files are removed, so that nothing stale, such as an
    old animation, stays beside the new run), or one that cannot be written."""
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {folder} exists and is not a folder")
    if not folder.exists() and folder.suffix.lower() in FILE_SUFFIXES:
        raise ConfigError(f"--out names a folder for the run's files; {folder} looks like a file name")
    if folder.is_dir() and any(folder.iterdir()):
        if not (folder / "summary.json").is_file():
            raise ConfigError(f"--out {folder} is a folder with other files in it; name a new or empty folder")
        if not force:
            raise ConfigError(f"--out {folder} already holds a run; pass --force to replace it, or name another folder")
        for old in folder.iterdir():
            if old.is_file() and old.suffix.lower() in RUN_FILE_SUFFIXES:
                old.unlink()
    check_writable_folder(folder)


#: The kinds of file a run folder holds (replaced with ``--force``).
RUN_FILE_SUFFIXES = (".json", ".parquet", ".csv", ".png", ".gif", ".mp4")


def check_writable_folder(folder: Path, *, option: str | None = None) -> None:
    """Create ``folder`` (and its parents) now and check that it can be written, so that a bad
    --out fails before any work rather than after it (``option``: the --out value, when
    ``folder`` is the folder of the file it names)."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".astropark-write-check"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        where = f"--out {option}: its folder {folder}" if option else f"--out {folder}"
        raise ConfigError(f"{where} cannot be written: {exc.strerror or exc}") from None


@config_app.command("show")
def config_show(config: ConfigOpt = None, sets: SetOpt = None) -> None:
    """Print the fully resolved configuration as TOML (every key, SI units in the names)."""
    typer.echo(resolve_config(config, sets).to_toml(), nl=False)


@app.command("run")
def run_cmd(
    config: ConfigOpt = None,
    sets: SetOpt = None,
    mass_kg: Annotated[float | None, typer.Option("--mass-kg", help="Shortcut: scenario.mass_kg (kg).")] = None,
    v0: Annotated[float | None, typer.Option("--v0", help="Shortcut: scenario.v_x_m_s (m/s).")] = None,
    vy: Annotated[float | None, typer.Option("--vy", help="Shortcut: scenario.v_y_m_s (m/s).")] = None,
    duration_s: Annotated[float | None, typer.Option("--duration-s", help="Shortcut: scenario.duration_s (s).")] = None,
    scaling: Annotated[
        str | None, typer.Option("--scaling", help="Shortcut: expected.scaling (paper | travel-limited).")
    ] = None,
    out_dir: Annotated[Path | None, typer.Option("--out", help="Output folder (default runs/run-<time>).")] = None,
    force: Annotated[bool, typer.Option("--force", help="Replace the run already in --out.")] = False,
    json_out: JsonOpt = False,
) -> None:
    """Simulate one robot parking (study B.1 by default) and score it.

    Ends with one verdict line. Exit status: 0 parked and the quality bar met, 3 parked with
    the bar missed (the checks that missed are named), 1 the parking failed (its reason is
    printed), 2 bad input.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..expected.provenance import load_human
    from ..experiments.parking import run_parking
    from ..reporting.run_folder import write_run
    from ..simulation.robot import mjcf_path

    cfg = resolve_config(
        config, sets, {"--mass-kg": mass_kg, "--v0": v0, "--vy": vy, "--duration-s": duration_s, "--scaling": scaling}
    )
    folder = out_dir or Path("runs") / datetime.datetime.now().strftime("run-%Y%m%d-%H%M%S")
    check_out_folder(folder, force=force)
    mjcf_path(cfg.robot)  # inputs are checked before any work
    load_human(cfg.expected)
    err = Console(stderr=True)
    # the bar appears with the simulation, after the run's inputs are checked
    prog = Progress(
        TextColumn("simulating"),
        BarColumn(),
        TextColumn("{task.completed:.2f}/{task.total:.2f} s"),
        TimeElapsedColumn(),
        console=err,
        disable=json_out,
        transient=True,
    )
    task = prog.add_task("sim", total=1.0)

    def show(t_s: float, end_s: float) -> None:
        if not prog.live.is_started:
            prog.start()
        prog.update(task, completed=t_s, total=end_s)

    try:
        result = run_parking(cfg, progress=show)
    finally:
        if prog.live.is_started:
            prog.stop()
    write_run(result, folder)
    doc = result.to_json_dict()
    verdict = result.summary.outcome
    if json_out:
        typer.echo(json.dumps(doc, indent=2))
    else:
        _print_run(result, doc, folder)
        print_verdict(verdict.verdict(), verdict.exit_code)
    raise typer.Exit(verdict.exit_code)


def _print_run(result: Any, doc: dict[str, Any], folder: Path) -> None:
    s, cfg = result.summary, result.config
    sc = cfg.scenario
    paper = s.at_human_case and cfg.expected.human_trial == REFERENCE_HUMAN and cfg.expected.identification == "refined"
    human = "the SYNTHETIC reference human" if cfg.expected.human_trial == REFERENCE_HUMAN else cfg.expected.human_trial
    title = f"m = {sc.mass_kg:g} kg, v_x = {sc.v_x_m_s:g} m/s, v_y = {sc.v_y_m_s:g} m/s; human: {human}"
    cleaned = s.robot_cleaned
    heads = ["human", "expected", "robot"] + (["robot cleaned"] if cleaned is not None else [])
    heads += ["paper: human", "paper: expected", "paper: robot"] if paper else []
    rows = []
    for key, label, paper_key in FEATURE_ROWS:
        row = [label, *(format_number(getattr(f, key)) for f in (s.human, s.expected, s.robot))]
        row += [format_number(getattr(cleaned, key))] if cleaned is not None else []
        if paper:
            row += [format_number(v) for v in TABLE_IV[paper_key]] if paper_key else ["", "", ""]
        rows.append(row)
    row = ["Gamma", "1", format_number(s.expected_gamma)]
    row += ["-", format_number(s.gamma)] if cleaned is not None else [format_number(s.gamma)]
    rows.append(row + ([format_number(v) for v in TABLE_IV["gamma"]] if paper else []))
    columns = [Column("feature", text=True), *(Column(h) for h in heads)]
    print_table(out, ("Table IV comparison, " if paper else "") + title, columns, rows)
    out.print(
        "robot: features of the simulator's signals (the quality bar compares them with the expected model's); "
        "robot cleaned: of its record cleaned as the human's is, the features its Gamma against the human "
        "is computed from."
    )
    out.print(
        f"Gamma of the robot against its expected model: {format_number(s.gamma_vs_expected)} (1 = parked exactly as "
        f"the model asked); two-sided Gamma against the human (parts cannot cancel, >= 1): "
        f"{format_number(s.gamma_two_sided)}"
    )
    if not s.at_human_case:
        out.print(
            f"This run ({sc.mass_kg:g} kg, {sc.v_x_m_s:g} m/s) is not the human's own parking "
            f"({s.human.v0_m_s:.4g} m/s at {result.human.record.mass_kg:g} kg): Gamma against the human is shown "
            "for reference only; the quality bar compares the robot with its expected model."
        )
    td, act = s.touchdown, s.actuation
    if td is not None and td.start == "approach":
        plan = td.plan
        out.print(
            f"touchdown from free flight: first contact at {1e3 * td.first_contact_time_s:.1f} ms "
            f"({', '.join(f'{a} {1e3 * t:.1f}' for a, t in td.contact_time_s.items())} ms), planned hand speed "
            f"{float(plan.get('touchdown_speed_m_s', float('nan'))):.3f} m/s (plan limited by "
            f"{plan.get('plan_limited_by', '-')}), bounced: {'yes' if td.bounced else 'no'}"
        )
    elif td is not None:
        out.print("touchdown: caught at contact (the hand tips start at rest on the wall)")
    window = 1e3 * td.window_s if td is not None else float("nan")
    out.print(
        f"touchdown peak (first {window:.1f} ms after contact, physics-step resolution): "
        f"{s.touchdown_peak_force_n:.1f} N = {s.touchdown_peak_force_n / s.expected.peak_force_n:.2f} x the "
        f"expected peak; hand slip {s.hand_slip_m * 1e3:.2f} mm; final yaw {s.final_yaw_deg:.3f} deg; "
        f"s_max {s.s_max_m:.3f} m"
    )
    if act is not None:
        joints = ", ".join(f"{j} {act.max_torque_n_m[j]:.1f}/{act.torque_limits_n_m[j]:g}" for j in act.max_torque_n_m)
        out.print(
            f"drives, max |torque| / limit (N m): {joints}; torque-limited in {100 * act.limited_fraction:.1f} % "
            "of the control ticks"
        )
    checks = [[c.name, c.value_text(), c.limit, "pass" if c.passed else "FAIL"] for c in result.quality_checks()]
    columns = [Column("check", text=True), Column("value"), Column("limit", text=True), Column("", text=True)]
    print_table(out, "quality bar", columns, checks)
    out.print(
        f"wrote {folder}/: trajectory.parquet, summary.json (configuration {doc['config_hash']}), "
        "robot_trial.csv and fig15-18 PNGs"
    )
