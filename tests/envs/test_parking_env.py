"""The Gymnasium environment: Gymnasium's own checker, and the built-in controller through it
reproduces `run_parking` (outcome and trajectory)."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import astropark.envs  # noqa: E402,F401
from astropark.config import ParkingConfig  # noqa: E402
from astropark.envs import ENV_IDS, OBSERVATION_NAMES, ParkingEnv  # noqa: E402
from astropark.errors import ParameterError  # noqa: E402
from astropark.experiments.parking import run_parking  # noqa: E402


@pytest.fixture(scope="module")
def env():
    return ParkingEnv()


def test_gymnasiums_env_checker_passes(env):
    from gymnasium.utils.env_checker import check_env

    check_env(env, skip_render_check=True)


def test_the_environments_are_registered():
    for env_id in ENV_IDS:
        made = gym.make(env_id)
        assert made.observation_space.shape == (len(OBSERVATION_NAMES),)
        assert made.action_space.shape == (4,)


def test_the_built_in_controller_through_the_environment_is_astropark_run(env):
    """A zero residual flies the built-in controller: the same verdict and trajectory, bit for
    bit, as `run_parking` on the same configuration."""
    reference = run_parking(ParkingConfig())
    obs, _ = env.reset()
    steps, total, info, done = 0, 0.0, {}, False
    while not done:
        obs, reward, done, truncated, info = env.step(np.zeros(4, dtype=np.float32))
        assert not truncated
        assert np.isfinite(reward)
        total += reward
        steps += 1
    assert info["verdict"] == reference.summary.outcome.verdict()
    assert info["parked"] is True
    assert info["gamma"] == reference.summary.gamma
    np.testing.assert_array_equal(env.unwrapped.result.simulation.data, reference.simulation.data)
    assert steps == reference.simulation.data.shape[0]
    # the reward ranks it above limp arms (zero joint torques), which do not park
    limp = ParkingEnv(action_mode="torque")
    limp.reset()
    limp_total, limp_info, done = 0.0, {}, False
    while not done:
        _, reward, done, _, limp_info = limp.step(np.zeros(4, dtype=np.float32))
        limp_total += reward
    assert limp_info["parked"] is False
    assert limp_info["verdict"].startswith("FAILED")
    assert total > limp_total + 0.5, (total, limp_total)


def test_same_seed_same_episode_and_bad_actions_are_refused():
    noisy = ParkingEnv(ParkingConfig().replace({"sensing.force_noise_n": 1.0}))
    a, _ = noisy.reset(seed=3)
    first = [noisy.step(np.full(4, 0.1, dtype=np.float32))[0] for _ in range(30)]
    b, _ = noisy.reset(seed=3)
    again = [noisy.step(np.full(4, 0.1, dtype=np.float32))[0] for _ in range(30)]
    c, _ = noisy.reset(seed=4)
    other = [noisy.step(np.full(4, 0.1, dtype=np.float32))[0] for _ in range(30)]
    assert np.array_equal(a, b)
    assert all(np.array_equal(x, y) for x, y in zip(first, again, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(first, other, strict=True))
    with pytest.raises(ParameterError, match="action must have 4 entries"):
        noisy.step(np.zeros(3))
    with pytest.raises(ParameterError, match="action_mode must be one of residual, torque"):
        ParkingEnv(action_mode="velocity")


def test_the_example_reproduces_astropark_runs_outcome(capsys):
    import runpy
    from pathlib import Path

    example = Path(__file__).parents[2] / "examples" / "gym_builtin_controller.py"
    runpy.run_path(str(example), run_name="__main__")
    out = capsys.readouterr().out
    assert out.strip().splitlines()[-1] == "same outcome", out
