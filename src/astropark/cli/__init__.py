"""The ``astropark`` command: one module per group of commands, all on one typer app.

May import: everything. Commands parse options into a :class:`astropark.config.ParkingConfig`
and call the package's Python API; they hold no logic of their own.
"""

from .main import app, main

__all__ = ["app", "main"]
