"""MuJoCo's GL back end, checked before MuJoCo is imported (no MuJoCo import here).

MuJoCo picks its GL back end from ``MUJOCO_GL`` when it is imported, and an invalid value fails
there with a traceback. :func:`check_mujoco_gl` refuses it first, naming it; the parts that
import MuJoCo (:mod:`astropark.simulation`, the animation) call it, so commands that do not
simulate or render work whatever the variable says.
"""

from __future__ import annotations

import os

from .errors import ParameterError

#: Values of MUJOCO_GL that MuJoCo accepts on Linux (an invalid one fails at ``import mujoco``).
MUJOCO_GL_VALUES = (
    "",
    "egl",
    "osmesa",
    "glx",
    "glfw",
    "enable",
    "enabled",
    "on",
    "true",
    "1",
    "disable",
    "disabled",
    "off",
    "false",
    "0",
)


def check_mujoco_gl() -> None:
    """Refuse an invalid ``MUJOCO_GL`` before MuJoCo is imported, naming it."""
    value = os.environ.get("MUJOCO_GL", "")
    if value.lower().strip() not in MUJOCO_GL_VALUES:
        raise ParameterError(f"MUJOCO_GL={value!r} is not a value MuJoCo accepts; use egl or osmesa, or unset it")
