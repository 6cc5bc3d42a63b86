"""The robot simulator: the MJCF robot (built through MjSpec), the contact law at the hands,
the sensors the controller reads, the trajectory log and the loop.

May import: MuJoCo, :mod:`astropark.control` (the controller interface), :mod:`astropark.metrics`
(failure kinds), :mod:`astropark.trials` (records), :mod:`astropark.config`,
:mod:`astropark.errors`, :mod:`astropark.constants`. This and :mod:`astropark.reporting` are
the only parts of the package that import MuJoCo.
"""

from ..mujoco_env import check_mujoco_gl

check_mujoco_gl()  # before anything below imports MuJoCo

from .contact import friction_coefficient, normal_force, tangential_force  # noqa: E402
from .log import LOG_COLUMNS, Trajectory  # noqa: E402
from .robot import ArmGeometry, Robot, RobotModelError, build_robot, build_robot_for, travel_limit_m  # noqa: E402
from .simulator import Simulator  # noqa: E402

__all__ = [
    "LOG_COLUMNS",
    "ArmGeometry",
    "Robot",
    "RobotModelError",
    "Simulator",
    "Trajectory",
    "build_robot",
    "build_robot_for",
    "friction_coefficient",
    "normal_force",
    "tangential_force",
    "travel_limit_m",
]
