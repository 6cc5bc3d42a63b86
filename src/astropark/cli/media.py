"""Commands that render: ``report``, ``animate`` and ``version``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .. import __version__
from ..config import ConfigError
from ..errors import ParameterError
from .common import app, out


@app.command()
def animate(
    run_dir: Annotated[Path, typer.Argument(help="A folder written by 'astropark run'.")],
    fmt: Annotated[str, typer.Option("--format", help="mp4 | gif.")] = "mp4",
    out_path: Annotated[Path | None, typer.Option("--out", help="Output file (default RUN_DIR/animation.FMT).")] = None,
    renderer: Annotated[str, typer.Option(help="auto | mujoco | matplotlib.")] = "auto",
) -> None:
    """Render a run: MuJoCo offscreen (EGL/OSMesa), else a matplotlib drawing."""
    from ..reporting.animation import animate as _animate
    from .run import check_writable_folder

    if out_path is not None:
        if out_path.is_dir():
            raise ConfigError(f"--out {out_path} is a folder; name the animation file, e.g. {out_path / 'run.mp4'}")
        check_writable_folder(out_path.parent, option=str(out_path))  # before rendering, not after it
    path, used = _animate(run_dir, fmt=fmt, out=out_path, renderer=renderer)
    note = ""
    if used != "mujoco" and renderer == "auto":
        note = " (no GL context could be made for MuJoCo, so a matplotlib drawing)"
    out.print(f"wrote {path} with the {used} renderer{note}")


@app.command()
def report(
    out_dir: Annotated[Path, typer.Option("--out", help="Report folder.")] = Path("runs/report"),
    fresh: Annotated[bool, typer.Option("--fresh", help="Rerun everything instead of reusing out/cache.")] = False,
    no_animations: Annotated[bool, typer.Option("--no-animations", help="Skip the animations.")] = False,
    full: Annotated[
        bool,
        typer.Option(
            "--full",
            help="The full counts: 200 comparison draws per controller and 20 fault draws for every controller "
            "(default: 20, and 8 for the default controller).",
        ),
    ] = False,
    pdf: Annotated[bool, typer.Option("--pdf", help="Also write report.pdf with headless Chromium.")] = False,
) -> None:
    """Run (or reuse) every study and write a self-contained HTML reproduction report.

    Progress goes to stderr: a bar in a terminal, plain lines when piped. The page states the
    draws of each section, their standard error, and how long it took.
    """
    import time
    from dataclasses import replace

    from ..reporting.progress import stages_for
    from ..reporting.report import build_report, find_chromium
    from ..reporting.report_data import FULL_PLAN, ReportPlan
    from .run import check_writable_folder

    if pdf and find_chromium() is None:
        raise ParameterError("--pdf needs Chromium, which is not installed (apt-get install chromium, or make report)")
    check_writable_folder(out_dir)
    plan = replace(FULL_PLAN if full else ReportPlan(), animations=not no_animations)
    t0 = time.perf_counter()
    stages = stages_for()
    try:
        path = build_report(out_dir, plan=plan, reuse=not fresh, stages=stages, pdf=pdf)
    finally:
        stages.close()
    built = time.perf_counter() - t0
    extra = f" and {path.with_suffix('.pdf')}" if pdf else ""
    out.print(f"wrote {path}{extra} in {built:.0f} s", highlight=False)


@app.command()
def version() -> None:
    """Print the versions of astropark and MuJoCo."""
    from importlib.metadata import version as _version

    typer.echo(f"astropark {__version__}, mujoco {_version('mujoco')}")
