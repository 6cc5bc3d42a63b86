"""Commands that run many parkings: ``study``, ``sweep`` and ``sweep-summary``."""

from __future__ import annotations

import contextlib
import json
import sys
import time
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.table import Table

from ..errors import ParameterError
from ..formatting import format_number
from .common import JsonOpt, app, out, print_verdict, share_text
from .run import ConfigOpt, SetOpt, resolve_config
from .tables import Column, print_table


@app.command()
def study(
    name: Annotated[str, typer.Argument(help="B.1 .. B.4, 'all', or a study .toml file.")],
    json_out: JsonOpt = False,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Write study.json here, run by run; rerunning resumes from it.")
    ] = None,
    jobs: Annotated[int, typer.Option("--jobs", help="Parallel processes (joblib).")] = 1,
    config: ConfigOpt = None,
    sets: SetOpt = None,
) -> None:
    """Run the paper's studies (Table III) with the paper's and the travel-limited scaling.

    Each case overrides a base configuration (--config, --set). With --out, every finished run
    is stored at once and a rerun of the same command reuses the stored runs of the same
    configuration. Ends with one verdict line. Exit status: 0 every run parked and met the
    quality bar, 3 every run parked but some missed the bar, 1 some run failed to park (its
    reason is printed), 2 bad input, 130 interrupted (what was kept is said).
    """
    from ..experiments.studies import resolve_studies, run_studies, study_exit_code, study_jobs, study_verdict

    if jobs < 1:
        raise ParameterError(f"--jobs must be >= 1, got {jobs}")
    base = resolve_config(config, sets)
    studies = resolve_studies(name)
    total = len(study_jobs(studies, base=base))
    stored: dict[str, dict[str, Any]] = {}
    path = None if out_dir is None else out_dir / "study.json"
    if out_dir is not None:
        from .run import check_writable_folder

        check_writable_folder(out_dir)  # before the work, not after it
        stored = _stored_study_rows(path)  # type: ignore[arg-type]
    finished: list[dict[str, Any]] = []

    def keep(row: dict[str, Any]) -> None:
        finished.append(row)
        if path is not None:
            by_hash = stored | {str(r["config_hash"]): r for r in finished}
            path.write_text(json.dumps(list(by_hash.values()), indent=2))
        if status is not None:
            status.update(f"running {total} parkings: {len(finished)} done")

    err = Console(stderr=True)
    status = err.status(f"running {total} parkings", spinner="dots") if not json_out else None
    try:
        with status or contextlib.nullcontext():
            rows = run_studies(studies, n_jobs=jobs, base=base, done=stored, on_row=keep)
    except KeyboardInterrupt:
        kept = f"stored in {path}; run the same command again to resume" if path else "not kept (no --out)"
        print(f"astropark: interrupted: {len(finished)} of {total} runs finished, {kept}", file=sys.stderr)
        raise typer.Exit(130) from None
    if json_out:
        typer.echo(json.dumps(rows, indent=2))
    else:
        reused = sum(str(r["config_hash"]) in stored for r in rows)
        _print_study(rows)
        if reused:
            out.print(f"{reused} of {total} runs reused from {path}")
    code = study_exit_code(rows)
    if not json_out:
        print_verdict(study_verdict(rows), code)
    raise typer.Exit(code)


def _stored_study_rows(path: Path) -> dict[str, dict[str, Any]]:
    """The runs a previous ``study --out`` stored, by configuration hash (none if no file)."""
    if not path.is_file():
        return {}
    try:
        rows = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ParameterError(
            f"--out {path.parent}: its study.json cannot be read ({exc}); remove it or name another folder"
        ) from None
    if not isinstance(rows, list) or not all(isinstance(r, dict) and "config_hash" in r for r in rows):
        raise ParameterError(f"--out {path.parent}: its study.json is not a study's; remove it or name another folder")
    return {str(r["config_hash"]): r for r in rows}


def _ratio(a: object, b: object) -> str:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b > 0:
        return f"{a / b:.2f}"
    return "-"


def _print_study(rows: list[dict[str, Any]]) -> None:
    """The studies as one table (split by columns where the console is narrow); the runs that
    missed the bar or failed are numbered in it, with their verdicts below it."""
    # runs out of the plane (the spatial robot) also show their pitch and vertical speed
    spatial = any(row.get(k) for row in rows for k in ("final_pitch_deg", "final_vz_m_s", "final_roll_deg"))
    out_of_plane = ("roll end (deg)", "pitch end (deg)", "v_z end (m/s)") if spatial else ()
    columns = [
        Column("case", text=True),
        Column("scaling", text=True),
        *(Column(c) for c in ("f_max (N)", "t_d (s)", "s (m)", "Gamma", "touchdown / f_max")),
        *(Column(c) for c in ("yaw end (deg)", "v_y end (m/s)", *out_of_plane)),
        Column("limit", text=True),
        Column("bar", text=True),
    ]
    cells: list[list[str]] = []
    notes: list[str] = []
    for row in rows:
        r, e = row.get("robot") or {}, row.get("expected") or {}

        def pair(k: str, r: dict = r, e: dict = e) -> str:
            return f"{format_number(r.get(k))}\n{format_number(e.get(k))}"

        if row.get("bar_passed"):
            bar = "pass"
        else:
            bar = f"{'FAIL' if row.get('failed') else 'miss'} [{len(notes) + 1}]"
            notes.append(f"[{len(notes) + 1}] {row['study']} {row['case']} {row['scaling']}: {row.get('verdict')}")
        missed = row.get("bar_missed") or []
        limit = (
            str(row.get("limit_reason") or "-")
            if row.get("failed")
            else ("bar: " + ", ".join(missed) if missed else "-")
        )
        cells.append(
            [
                f"{row['study']} {row['case']}",
                str(row["scaling"]),
                pair("peak_force_n"),
                pair("stabilization_time_s"),
                pair("parking_distance_m"),
                format_number(row["gamma"]) if row["gamma"] is not None else "inf",
                _ratio(row.get("touchdown_peak_force_n"), e.get("peak_force_n")),
                format_number(row.get("final_yaw_deg"), floor=1e-3),
                format_number(row.get("final_vy_m_s"), floor=1e-4),
                *(
                    (
                        format_number(row.get("final_roll_deg"), floor=1e-3),
                        format_number(row.get("final_pitch_deg"), floor=1e-3),
                        format_number(row.get("final_vz_m_s"), floor=1e-4),
                    )
                    if spatial
                    else ()
                ),
                limit,
                bar,
            ]
        )
    print_table(out, "studies: robot (top) and its expected model (below)", columns, cells, key=2)
    at_end = "yaw, v_y, roll, pitch and v_z" if spatial else "yaw and v_y"
    out.print(f"Gamma: the robot's against the human (1 = the human's parking). {at_end}: the robot's at the end.")
    for note in notes:
        out.print(note, highlight=False)


@app.command()
def sweep(
    spec_path: Annotated[
        Path,
        typer.Argument(
            metavar="SPEC.toml",
            help="Sweep spec file (see astropark.experiments.sweep_spec), or a built-in one: envelope, compare-ideal.",
        ),
    ],
    out_dir: Annotated[Path | None, typer.Option("--out", help="Results folder (default runs/sweep-<name>).")] = None,
    workers: Annotated[int, typer.Option("--workers", help="Local worker processes.")] = 2,
    cluster: Annotated[
        str | None, typer.Option("--cluster", help="tcp://HOST:PORT (Dask), ray://HOST:PORT or ray.")
    ] = None,
    restart: Annotated[
        bool, typer.Option("--restart", help="Discard stored runs that are not runs of this spec, or of other code.")
    ] = False,
) -> None:
    """Run a parameter sweep; rerunning resumes where it stopped."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from ..experiments.sweep import check_cluster, load_spec, run_sweep, stored_keys

    if workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {workers}")
    check_cluster(cluster)
    spec = load_spec(spec_path)
    folder = out_dir or Path("runs") / f"sweep-{spec.name}"
    total = len(spec.runs())
    already = len(stored_keys(folder) & {r.hash for r in spec.runs()}) if not restart else 0
    counts = {"failed": 0}
    t0 = time.perf_counter()
    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("failed {task.fields[failed]}"),
        TextColumn("{task.fields[rate]} runs/s"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
    ) as prog:
        task = prog.add_task(spec.name, total=total, completed=already, failed=0, rate="-")

        def on_row(row: dict[str, object]) -> None:
            counts["failed"] += bool(row.get("failed"))
            done = prog.tasks[0].completed + 1 - already
            rate = done / max(time.perf_counter() - t0, 1e-9)
            prog.update(task, advance=1, failed=counts["failed"], rate=f"{rate:.2f}")

        try:
            had, ran = run_sweep(spec, folder, workers=workers, cluster=cluster, restart=restart, on_row=on_row)
        except KeyboardInterrupt:
            prog.stop()
            keys = {r.hash for r in spec.runs()}
            stored = len(stored_keys(folder) & keys)
            print(
                f"astropark: interrupted: {stored} of {len(keys)} runs are stored in {folder}; run the same command "
                "again to resume",
                file=sys.stderr,
            )
            raise typer.Exit(130) from None
    out.print(
        f"{spec.name}: {had} runs were already stored, {ran} run now ({counts['failed']} failed); results in {folder}"
    )


@app.command("sweep-summary")
def sweep_summary(
    folder: Annotated[Path, typer.Argument(help="A sweep's results folder.")],
    json_out: JsonOpt = False,
) -> None:
    """Summarise a sweep: parked / failed by reason, Gamma quantiles, and maps."""
    from ..experiments.sweep import read_results, summarize
    from ..reporting.plotting import write_sweep_maps

    df = read_results(folder)
    summary = summarize(df)
    paths = write_sweep_maps(df, folder)
    if json_out:
        typer.echo(json.dumps(summary | {"figures": [str(p) for p in paths]}, indent=2))
        return
    t = Table(title=f"sweep {folder}: {summary['runs']} runs")
    t.add_column("outcome")
    t.add_column("runs", justify="right")
    t.add_row("parked (at rest and square at the wall, no failure)", str(summary["parked"]))
    t.add_row("parked and met the quality bar", str(summary["bar_passed"]))
    for reason, n in summary["failed_by_reason"].items():
        t.add_row(f"failed: {reason}", str(n))
    out.print(t)
    if summary["gamma_quantiles"]:
        out.print(
            "Gamma quantiles (parked runs): " + ", ".join(f"{k} {v:.3f}" for k, v in summary["gamma_quantiles"].items())
        )
    out.print("wrote " + ", ".join(str(p) for p in paths))
    n = summary["runs"]
    print_verdict(
        f"parked: {share_text(summary['parked'], n)}; met the quality bar: {share_text(summary['bar_passed'], n)}", 0
    )
