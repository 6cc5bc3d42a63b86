"""The spatial robot astronaut: a free-floating torso and two arms with a two-joint shoulder.

The MJCF asset is ``assets/spatial_astronaut.xml`` (its header lists the joints); this module
loads it, scales its masses to a total mass through ``MjSpec`` (as the planar robot's builder
does) and names its elements. With every ``shoulder_pitch_{arm}`` at 0 and an arrival in the
x-y plane it moves exactly as the planar robot does (the tests hold the two together), which is
what makes the plane an oracle for the spatial robot.

Every element is accessed by name; :data:`SPATIAL_NAMES` lists the ones a spatial robot must
have.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from ..constants import ARMS
from ..errors import ParameterError, require_positive
from .robot import RobotModelError

#: The built-in spatial robot's asset.
SPATIAL_ASSET = Path(__file__).resolve().parent / "assets" / "spatial_astronaut.xml"

#: Per arm, the joints from the torso out (the wrist is passive).
SPATIAL_ARM_JOINTS = ("shoulder_pitch", "shoulder", "elbow", "wrist")
#: Per arm, the driven joints (each has a motor ``{joint}_{arm}_motor``).
SPATIAL_DRIVEN_JOINTS = ("shoulder_pitch", "shoulder", "elbow")

#: The names a spatial robot's MJCF must have, by kind.
SPATIAL_NAMES: dict[str, tuple[str, ...]] = {
    "body": ("torso", *(f"{b}_{a}" for a in ARMS for b in ("upper_arm", "forearm", "hand"))),
    "joint": ("torso_free", *(f"{j}_{a}" for a in ARMS for j in SPATIAL_ARM_JOINTS)),
    "actuator": tuple(f"{j}_{a}_motor" for a in ARMS for j in SPATIAL_DRIVEN_JOINTS),
    "site": ("torso_center", "torso_front", "wall_surface", *(f"hand_tip_{a}" for a in ARMS)),
}

_OBJ = {
    "body": mujoco.mjtObj.mjOBJ_BODY,
    "joint": mujoco.mjtObj.mjOBJ_JOINT,
    "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR,
    "site": mujoco.mjtObj.mjOBJ_SITE,
}
_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


@dataclass(frozen=True, eq=False)
class SpatialRobot:
    """A compiled spatial robot.

    Attributes:
        model: the MuJoCo model (masses scaled to ``mass_kg``).
        mass_kg: its total mass, kg.
        ids: element ids by name (``torso``, ``hand_tip_left``, ...), and for every joint
            ``{joint}_qpos`` and ``{joint}_dof`` (its first qpos and dof address).
    """

    model: mujoco.MjModel
    mass_kg: float
    ids: dict[str, int]

    def torso_quat_qpos(self) -> slice:
        """The torso orientation's place in qpos (w, x, y, z)."""
        adr = self.ids["torso_free_qpos"]
        return slice(adr + 3, adr + 7)


def _ids(model: mujoco.MjModel, source: str) -> dict[str, int]:
    ids: dict[str, int] = {}
    missing = []
    for kind, names in SPATIAL_NAMES.items():
        for name in names:
            i = mujoco.mj_name2id(model, _OBJ[kind], name)
            if i < 0:
                missing.append(f"{kind} {name!r}")
            ids[name] = i
    if missing:
        raise RobotModelError(f"{source}: a spatial robot needs " + ", ".join(missing))
    for name in SPATIAL_NAMES["joint"]:
        j = ids[name]
        ids[f"{name}_qpos"] = int(model.jnt_qposadr[j])
        ids[f"{name}_dof"] = int(model.jnt_dofadr[j])
    return ids


def build_spatial_robot(
    *,
    mass_kg: float = 80.0,
    timestep_s: float = 1e-4,
    integrator: str = "implicitfast",
    mjcf: Path | None = None,
) -> SpatialRobot:
    """Load the spatial robot (the built-in asset or ``mjcf``), scale every body's mass and
    inertia so the robot weighs ``mass_kg`` kg, and compile it with a physics step of
    ``timestep_s`` seconds and ``integrator`` (``"implicitfast"``, ``"euler"`` or ``"rk4"``).

    Raises:
        ParameterError: a mass or step that is not a finite number > 0, or an unknown
            integrator.
        RobotModelError: the MJCF cannot be loaded or lacks a name of :data:`SPATIAL_NAMES`.
    """
    require_positive("mass_kg", mass_kg)
    require_positive("timestep_s", timestep_s)
    if integrator not in _INTEGRATORS:
        raise ParameterError(f"integrator must be one of {', '.join(_INTEGRATORS)}, got {integrator!r}")
    path = mjcf or SPATIAL_ASSET
    try:
        spec = mujoco.MjSpec.from_file(str(path))
        model = spec.compile()
    except (ValueError, RuntimeError) as exc:
        raise RobotModelError(f"{path.name}: MuJoCo cannot load it ({' '.join(str(exc).split())})") from None
    _ids(model, path.name)
    scale = mass_kg / float(np.sum(model.body_mass))
    for b in range(1, model.nbody):
        body = spec.body(mujoco.mj_id2name(model, _OBJ["body"], b))
        body.mass *= scale
        body.inertia = [v * scale for v in body.inertia]
    spec.option.timestep = timestep_s
    spec.option.integrator = _INTEGRATORS[integrator]
    model = spec.compile()
    return SpatialRobot(model, float(np.sum(model.body_mass)), _ids(model, path.name))


def momentum(model: mujoco.MjModel, data: mujoco.MjData, torso_id: int) -> tuple[np.ndarray, np.ndarray]:
    """The whole robot's linear momentum, kg m/s, and its angular momentum about its centre of
    mass, kg m^2/s, both in the world frame (the torso is the root of the robot's tree)."""
    mujoco.mj_subtreeVel(model, data)
    mass = float(model.body_subtreemass[torso_id])
    return mass * data.subtree_linvel[torso_id].copy(), data.subtree_angmom[torso_id].copy()
