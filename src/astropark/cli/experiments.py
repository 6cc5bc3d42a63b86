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
from .common import EXIT_PARKING_FAILED, JsonOpt, _fmt, app, out
from .run import ConfigOpt, SetOpt, resolve_config


@app.command()
def study(
    name: Annotated[str, typer.Argument(help="B.1 .. B.4, 'all', or a study .toml file.")],
    json_out: JsonOpt = False,
    out_dir: Annotated[Path | None, typer.Option("--out", help="Write study.json here too.")] = None,
    jobs: Annotated[int, typer.Option("--jobs", help="Parallel processes (joblib).")] = 1,
    config: ConfigOpt = None,
    sets: SetOpt = None,
) -> None:
    """Run the paper's studies (Table III) with the paper's and the travel-limited scaling.

    Each case overrides a base configuration (--config, --set). Exit status: 0 every run
    parked, 1 some run failed to park (its reason is printed), 2 bad input.
    """
    from ..experiments.studies import any_failed, resolve_studies, run_studies

    if jobs < 1:
        raise ParameterError(f"--jobs must be >= 1, got {jobs}")
    base = resolve_config(config, sets)
    studies = resolve_studies(name)
    if out_dir is not None:
        from .run import check_writable_folder

        check_writable_folder(out_dir)  # before the work, not after it
    err = Console(stderr=True)
    with (
        err.status(f"running {sum(len(s.cases) for s in studies) * 2} parkings", spinner="dots")
        if not json_out
        else contextlib.nullcontext()
    ):
        rows = run_studies(studies, n_jobs=jobs, base=base)
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "study.json").write_text(json.dumps(rows, indent=2))
    if json_out:
        typer.echo(json.dumps(rows, indent=2))
    else:
        _print_study(rows)
    if any_failed(rows):
        raise typer.Exit(EXIT_PARKING_FAILED)


def _fixed(x: object, digits: int) -> str:
    return f"{x:+.{digits}f}" if isinstance(x, (int, float)) else "-"


def _ratio(a: object, b: object) -> str:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b > 0:
        return f"{a / b:.2f}"
    return "-"


def _print_study(rows: list[dict[str, Any]]) -> None:
    """The studies as one table; failures are numbered in it, with their full reasons below it."""
    table = Table(title="studies: robot (top) and its expected model (below)")
    cols = ("case", "scaling", "f_max (N)", "t_d (s)", "s (m)", "Gamma", "touchdown / f_max", "yaw end (deg)")
    for c in (*cols, "v_y end (m/s)", "limit", "bar"):
        table.add_column(c, justify="left" if c in ("case", "scaling", "limit", "bar") else "right", overflow="fold")
    notes: list[str] = []
    for row in rows:
        r, e = row.get("robot") or {}, row.get("expected") or {}

        def pair(k: str, r: dict = r, e: dict = e) -> str:
            a, b = r.get(k), e.get(k)
            return f"{_fmt(a) if a is not None else '-'}\n{_fmt(b) if b is not None else '-'}"

        if row.get("bar_passed"):
            verdict = "pass"
        else:
            failed = [c["check"] for c in row.get("quality_bar", []) if not c["passed"]]
            kind = row.get("failure_kind")
            verdict = f"FAIL [{len(notes) + 1}]"
            why = f"({kind.lower().replace('_', ' ')}) {row['reason']}" if kind else "missed " + ", ".join(failed)
            limit = row.get("limit_reason")
            notes.append(
                f"[{len(notes) + 1}] {row['study']} {row['case']} {row['scaling']}"
                + (f" (limited by {limit})" if limit and limit != "parked" else "")
                + f": {why}"
            )
        table.add_row(
            f"{row['study']} {row['case']}",
            str(row["scaling"]),
            pair("peak_force_n"),
            pair("stabilization_time_s"),
            pair("parking_distance_m"),
            _fmt(row["gamma"]) if row["gamma"] is not None else "inf",
            _ratio(row.get("touchdown_peak_force_n"), e.get("peak_force_n")),
            _fixed(row.get("final_yaw_deg"), 3),
            _fixed(row.get("final_vy_m_s"), 4),
            str(row.get("limit_reason") or "-"),
            verdict,
        )
    out.print(table)
    out.print("Gamma: the robot's against the human (1 = the human's parking). yaw and v_y: the robot's at the end.")
    for note in notes:
        out.print(note)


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
    t.add_row("parked (finite Gamma, at rest, |yaw| < 2 deg)", str(summary["parked"]))
    t.add_row("stopped but sliding along the wall or turned", str(summary["not_at_rest"]))
    t.add_row("met the quality bar", str(summary["bar_passed"]))
    for reason, n in summary["failed_by_reason"].items():
        t.add_row(f"failed: {reason}", str(n))
    out.print(t)
    if summary["gamma_quantiles"]:
        out.print(
            "Gamma quantiles (parked runs): " + ", ".join(f"{k} {v:.3f}" for k, v in summary["gamma_quantiles"].items())
        )
    out.print("wrote " + ", ".join(str(p) for p in paths))
