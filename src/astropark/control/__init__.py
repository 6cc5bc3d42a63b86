"""The parking controller: force mapping, tangential and attitude control, velocity mapping,
the hand hold, and the arms' kinematics, from sensor readings only.

May import: :mod:`astropark.config`, :mod:`astropark.expected`, :mod:`astropark.errors`,
:mod:`astropark.constants`, NumPy. Never MuJoCo: the controller sees readings, not the plant.
"""

from .attitude import AttitudeControl
from .controller import ControlOutput, ParkingController, SensorReadings, build_controller
from .force_map import NormalForceMap
from .hand_hold import HandHold
from .kinematics import ArmKinematics
from .tangential import TangentialControl
from .velocity_mapping import VelocityMapping

__all__ = [
    "ArmKinematics",
    "AttitudeControl",
    "ControlOutput",
    "HandHold",
    "NormalForceMap",
    "ParkingController",
    "SensorReadings",
    "TangentialControl",
    "VelocityMapping",
    "build_controller",
]
