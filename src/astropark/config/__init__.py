"""The run configuration: one frozen, validated tree (:class:`ParkingConfig`) of seven sections.

May import: :mod:`astropark.errors` and :mod:`astropark.constants` only. Every other part of
the package reads its settings from here.
"""

from .sections import (
    BUILTIN_ROBOT,
    IDENTIFICATIONS,
    INTEGRATORS,
    REFERENCE_HUMAN,
    SCALINGS,
    ContactParams,
    ControllerConfig,
    ExpectedConfig,
    PhysicsConfig,
    RobotConfig,
    ScenarioConfig,
    SensingConfig,
)
from .tree import SECTIONS, ConfigError, ParkingConfig, coerce, flatten, keys

__all__ = [
    "BUILTIN_ROBOT",
    "IDENTIFICATIONS",
    "INTEGRATORS",
    "REFERENCE_HUMAN",
    "SCALINGS",
    "SECTIONS",
    "ConfigError",
    "ContactParams",
    "ControllerConfig",
    "ExpectedConfig",
    "ParkingConfig",
    "PhysicsConfig",
    "RobotConfig",
    "ScenarioConfig",
    "SensingConfig",
    "coerce",
    "flatten",
    "keys",
]
