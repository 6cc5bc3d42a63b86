"""Commands that render: ``report``, ``animate`` and ``version``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from .. import __version__
from ..config import ConfigError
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
    fresh: Annotated[bool, typer.Option("--fresh", help="Rerun the studies instead of reusing out/cache.")] = False,
    no_animations: Annotated[bool, typer.Option("--no-animations", help="Skip the animations.")] = False,
) -> None:
    """Run (or reuse) all studies and write a self-contained HTML reproduction report."""
    from ..reporting.report import build_report

    err = Console(stderr=True)
    with err.status("running B.1, the studies, the convergence study and the animations", spinner="dots"):
        path = build_report(out_dir, reuse=not fresh, animations=not no_animations)
    out.print(f"wrote {path}")


@app.command()
def version() -> None:
    """Print the versions of astropark and MuJoCo."""
    from importlib.metadata import version as _version

    typer.echo(f"astropark {__version__}, mujoco {_version('mujoco')}")
