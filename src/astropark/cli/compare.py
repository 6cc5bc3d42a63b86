"""``compare``: every parking policy on the same scenarios."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from ..errors import ParameterError
from ..formatting import format_number
from .common import JsonOpt, app, out, print_verdict, share_text
from .run import ConfigOpt, SetOpt, resolve_config
from .tables import Column, print_table


@app.command()
def compare(
    samples: Annotated[int, typer.Option("--samples", help="Monte Carlo draws per controller.")] = 200,
    json_out: JsonOpt = False,
    out_dir: Annotated[Path, typer.Option("--out", help="Results folder (resumable).")] = Path("runs/compare"),
    workers: Annotated[int, typer.Option("--workers", help="Local worker processes.")] = 2,
    cluster: Annotated[
        str | None, typer.Option("--cluster", help="tcp://HOST:PORT (Dask), ray://HOST:PORT or ray.")
    ] = None,
    restart: Annotated[bool, typer.Option("--restart", help="Discard stored runs of other code or specs.")] = False,
    fault_draws: Annotated[
        int,
        typer.Option(
            "--fault-draws",
            help="Also run one fault at a time (delays, control period, estimator, pads, model error) "
            "on this many shared draws per controller and level; 0: skip.",
        ),
    ] = 0,
    controllers: Annotated[
        str | None,
        typer.Option(
            "--controllers",
            help="Comma-separated policies to run (default: all of them), e.g. humanoid,paper.",
        ),
    ] = None,
    config: ConfigOpt = None,
    sets: SetOpt = None,
) -> None:
    """Run every controller (humanoid, paper, impedance, min-force, tau-dot) on the travel-limited study
    cases and a Monte Carlo of a calibrated robot over speed, v_y, mass, friction, sensor noise,
    sensing and actuation delays and the controller's model error, on the sweep engine.

    Prints, per controller, the share that parked, Gamma (median, q90), the median peak force
    (over all runs and over those that did not fail, "ok"), t_d and s (ok), touchdown peak and
    largest joint torque, and the failures by what limited them. Rerunning
    the same command resumes. With ``--fault-draws`` it also prints the share parked with one
    fault at a time, per controller and level (``by_fault`` in each JSON object).
    """
    from ..experiments.compare import run_compare, summarize_controllers

    if samples < 1:
        raise ParameterError(f"--samples must be >= 1, got {samples}")
    if workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {workers}")
    if fault_draws < 0:
        raise ParameterError(f"--fault-draws must be >= 0, got {fault_draws}")
    from ..experiments.sweep import check_cluster

    check_cluster(cluster)
    kinds = tuple(k.strip() for k in controllers.split(",") if k.strip()) if controllers is not None else None
    base = resolve_config(config, sets)
    err = Console(stderr=True)
    with err.status("comparing the controllers (resumable: rerun to continue)", spinner="dots"):
        df = run_compare(
            out_dir, samples=samples, workers=workers, cluster=cluster, base=base, restart=restart, controllers=kinds
        )
    rows = summarize_controllers(df)
    faults = []
    if fault_draws:
        from ..experiments.compare import run_fault_study, summarize_faults

        with err.status("one fault at a time (resumable)", spinner="dots"):
            fdf = run_fault_study(
                out_dir / "faults",
                draws=fault_draws,
                workers=workers,
                cluster=cluster,
                base=base,
                restart=restart,
                controllers=kinds,
            )
        faults = summarize_faults(fdf)
        for r in rows:
            r["by_fault"] = {}
            for f in faults:
                if f["controller"] == r["controller"]:
                    r["by_fault"].setdefault(f["fault"], {})[repr(f["level"])] = f["parked_fraction"]
    (out_dir / "compare.json").write_text(json.dumps(rows, indent=2))
    if json_out:
        typer.echo(json.dumps(rows, indent=2))
        return
    cols = (
        "runs",
        "parked",
        "Gamma median",
        "Gamma q90",
        "f_max (N)",
        "f_max ok (N)",
        "t_d ok (s)",
        "s ok (m)",
        "touchdown (N)",
        "max torque (N m)",
    )
    columns = [Column("controller", text=True), *(Column(c) for c in cols), Column("failures", text=True)]
    cells = [
        [
            r["controller"],
            str(r["runs"]),
            f"{100 * r['parked_fraction']:.0f} %",
            *(
                format_number(r[k])
                for k in (
                    "gamma_median",
                    "gamma_q90",
                    "peak_force_n_median",
                    "peak_force_n_median_no_failure",
                    "t_d_s_median",
                    "travel_m_median",
                    "touchdown_peak_force_n_median",
                    "max_joint_torque_n_m_median",
                )
            ),
            ", ".join(f"{k} {v}" for k, v in r["failures"].items()) or "-",
        ]
        for r in rows
    ]
    print_table(out, f"controllers compared ({len(df)} runs; the same scenarios for each)", columns, cells)
    if faults:
        _print_fault_table(faults)
    out.print(f"results and specs in {out_dir}/ (compare.json holds this table)")
    parts = [
        f"{r['controller']} {share_text(round(r['parked_fraction'] * r['runs']), r['runs'])}"
        f" (bar met {round(r['bar_fraction'] * r['runs'])})"
        for r in rows
    ]
    print_verdict("parked: " + "; ".join(parts), 0)


def _print_fault_table(faults: list[dict[str, Any]]) -> None:
    """Share parked per fault and level (rows) and controller (columns)."""
    kinds = list(dict.fromkeys(f["controller"] for f in faults))
    cells: dict[tuple[str, float], dict[str, float]] = {}
    for f in faults:
        cells.setdefault((f["fault"], f["level"]), {})[f["controller"]] = f["parked_fraction"]
    rows = [
        [fault, "-" if fault == "none" else f"{level:g}", *(f"{100 * by[k]:.0f} %" for k in kinds)]
        for (fault, level), by in cells.items()
    ]
    columns = [Column("fault", text=True), Column("level"), *(Column(k) for k in kinds)]
    title = "share parked, one fault at a time (same draws for every controller)"
    print_table(out, title, columns, rows, key=2)
