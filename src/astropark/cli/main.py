"""The ``astropark`` command line (typer + rich): the entry point and its error handling.

Exit status: 0 success (for ``run`` and ``study``: parked and the quality bar met); 3 parked
with the quality bar missed; 1 a parking failed (a result: ``run`` and ``study`` print its
typed reason); 2 bad input (one line on stderr naming the problem, never a traceback); 130
interrupted.
"""

from __future__ import annotations

import os
import sys

import typer

from ..errors import AstroparkError

# isort: off
from . import trials, run, experiments, compare, media  # noqa: F401  (they register their commands, in help order)

# isort: on
from .common import app


def _one_line(msg: str) -> str:
    return " ".join(str(msg).split())


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every user error into one line and exit status 2."""
    # The command renders offscreen only (no windows): MuJoCo picks its GL back end when it is
    # imported, so the program's default is set before any command imports it. EGL works on
    # CPU-only machines with Mesa (llvmpipe); set MUJOCO_GL=osmesa to use OSMesa instead.
    os.environ.setdefault("MUJOCO_GL", "egl")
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
