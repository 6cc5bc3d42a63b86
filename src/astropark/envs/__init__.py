"""Gymnasium environments for learning and testing parking controllers (the ``gym`` extra).

``import astropark.envs`` registers the environments with Gymnasium::

    import gymnasium as gym
    import astropark.envs  # noqa: F401

    env = gym.make("astropark/Parking-v0")                    # B.1 from free flight, residual torques
    env = gym.make("astropark/Parking-v0", config=my_config)  # any ParkingConfig
    env = gym.make("astropark/ParkingTorque-v0")              # the joint torques themselves

May import: :mod:`astropark.config`, :mod:`astropark.control`, :mod:`astropark.experiments`,
:mod:`astropark.metrics`, :mod:`astropark.simulation`, Gymnasium.
"""

from __future__ import annotations

from ..errors import ParameterError

try:
    import gymnasium
except ModuleNotFoundError:  # pragma: no cover - exercised without the extra
    raise ParameterError('astropark.envs needs Gymnasium, which is not installed: pip install -e ".[gym]"') from None

from .parking_env import OBSERVATION_NAMES, ParkingEnv, RewardWeights

#: The registered environment ids.
ENV_IDS = ("astropark/Parking-v0", "astropark/ParkingTorque-v0")

for _id, _mode in zip(ENV_IDS, ("residual", "torque"), strict=True):
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="astropark.envs.parking_env:ParkingEnv", kwargs={"action_mode": _mode})

__all__ = ["ENV_IDS", "OBSERVATION_NAMES", "ParkingEnv", "RewardWeights"]
