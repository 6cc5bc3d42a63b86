"""Drive the Gymnasium environment with the built-in controller (a zero residual) and compare
its outcome with `astropark run`'s (study B.1 from free flight).

    pip install -e ".[gym]"
    python examples/gym_builtin_controller.py
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import astropark.envs  # noqa: F401  (registers the environments)
from astropark import ParkingConfig
from astropark.experiments.parking import run_parking


def fly(env: gym.Env, seed: int = 0) -> tuple[float, dict]:
    """One episode with the zero action: the built-in controller flies alone."""
    obs, info = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        total += reward
        done = terminated or truncated
    return total, info


def main() -> None:
    env = gym.make("astropark/Parking-v0")
    total, info = fly(env)
    reference = run_parking(ParkingConfig()).summary.outcome
    print(f"environment: {info['verdict']} (return {total:.3f})")
    print(f"astropark run: {reference.verdict()}")
    print("same outcome" if info["verdict"] == reference.verdict() else "DIFFERENT outcome")


if __name__ == "__main__":
    main()
