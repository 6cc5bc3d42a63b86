"""The parking as a Gymnasium environment: one episode is one run of :func:`run_parking`.

**Observation**: what the controller senses at a control tick (:class:`SensorReadings`), as a
vector of :data:`OBSERVATION_NAMES` (SI units; a range sensor with nothing in range reads -1,
an unknown centre-of-mass velocity 0).

**Action**: four numbers in [-1, 1], one per drive (shoulder, elbow; left, right arm):

- ``action_mode = "residual"`` (default): torques added to the built-in controller's, as a
  share ``residual_share`` of each drive's peak torque; the zero action flies the built-in
  controller exactly (:func:`astropark.run_parking`'s run, bit for bit);
- ``action_mode = "torque"``: the joint torques themselves, as a share of each peak torque.

Drives without a torque limit (``actuators.set = "unlimited"``) are scaled by
:data:`UNLIMITED_SCALE_N_M`. Either way the drives' torque-speed envelope applies.

**Reward**, per control tick of ``dt`` seconds, following the expected model:
``-(w_force e_f^2 + w_velocity e_v^2) dt`` with e_f the total normal force's error against the
model's force over the model's peak and e_v the torso velocity's against the model's over
v0; ``- w_torque mean((tau / tau_peak)^2) dt``; ``- w_slip`` per millimetre of hand-tip travel
along the wall; ``- w_bounce`` once when a hand bounces. At the end the run is judged as every
front end judges it (:mod:`astropark.metrics.outcome`): ``+ w_parked`` if it parked,
``- w_failed`` if not, and ``info`` holds the verdict.

An episode ends (``terminated``) when the run does: its duration after contact is up, the
torso touched the wall, no contact came, or the simulation diverged (``info["diverged"]``
gives MuJoCo's reason, and the last finite observation is returned).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..config import ParkingConfig
from ..constants import ACTUATED_JOINTS, ARM_JOINTS, ARMS
from ..control.controller import SensorReadings
from ..errors import ParameterError, PhysicsError
from ..experiments.parking import ParkingResult, prepare_parking

#: The observation vector's entries, in order.
OBSERVATION_NAMES: tuple[str, ...] = (
    "time_s",
    "torso_yaw_rad",
    "torso_omega_rad_s",
    "torso_x_m",
    "torso_y_m",
    "torso_vx_m_s",
    "torso_vy_m_s",
    *(f"q_{j}_{a}_rad" for a in ARMS for j in ARM_JOINTS),
    *(f"qd_{j}_{a}_rad_s" for a in ARMS for j in ARM_JOINTS),
    *(f"hand_force_{a}_n" for a in ARMS),
    *(f"hand_range_{a}_m" for a in ARMS),
    "com_vx_m_s",
    "com_vy_m_s",
)
#: Action scale of a drive without a torque limit, N m.
UNLIMITED_SCALE_N_M = 120.0
ACTION_MODES = ("residual", "torque")
_DRIVES = tuple((a, j) for a in ARMS for j in ACTUATED_JOINTS)


@dataclass(frozen=True)
class RewardWeights:
    """The reward's weights (see the module docstring); all >= 0."""

    force: float = 1.0
    velocity: float = 1.0
    torque: float = 0.01
    slip: float = 0.1
    bounce: float = 1.0
    parked: float = 1.0
    failed: float = 1.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ParameterError(f"RewardWeights.{name} must be a finite number >= 0, got {value!r}")


def observation(r: SensorReadings) -> np.ndarray:
    """The observation vector of one tick's readings (:data:`OBSERVATION_NAMES`)."""
    com = r.com_velocity_m_s or (0.0, 0.0)
    return np.array(
        [
            r.time_s,
            r.torso_yaw_rad,
            r.torso_omega_rad_s,
            *r.torso_position_m,
            *r.torso_velocity_m_s,
            *(q for a in ARMS for q in r.q_rad[a]),
            *(qd for a in ARMS for qd in r.qd_rad_s[a]),
            *(r.hand_force_n[a] for a in ARMS),
            *(-1.0 if r.hand_range_m[a] is None else float(r.hand_range_m[a]) for a in ARMS),  # type: ignore[arg-type]
            *com,
        ],
        dtype=np.float64,
    )


class ParkingEnv(gym.Env[np.ndarray, np.ndarray]):
    """One parking per episode (see the module docstring).

    Args:
        config: the run (default: study B.1 from free flight, the built-in robot).
        action_mode: ``residual`` or ``torque``.
        residual_share: in ``residual`` mode, the action's full scale as a share of each
            drive's peak torque, in (0, 1].
        reward_weights: the reward's weights.
        render_mode: none is supported (``astropark animate`` renders a run folder).
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 (Gymnasium's class attribute)

    def __init__(
        self,
        config: ParkingConfig | None = None,
        *,
        action_mode: str = "residual",
        residual_share: float = 0.2,
        reward_weights: RewardWeights | None = None,
        render_mode: str | None = None,
    ) -> None:
        if action_mode not in ACTION_MODES:
            raise ParameterError(f"action_mode must be one of {', '.join(ACTION_MODES)}, got {action_mode!r}")
        if not (isinstance(residual_share, (int, float)) and 0.0 < residual_share <= 1.0):
            raise ParameterError(f"residual_share must be in (0, 1], got {residual_share!r}")
        if render_mode is not None:
            raise ParameterError(f"render_mode {render_mode!r} is not supported (none is)")
        self.config = config or ParkingConfig()
        self.action_mode = action_mode
        self.weights = reward_weights or RewardWeights()
        self.render_mode = render_mode
        self._run = prepare_parking(self.config)
        sim = self._run.simulator
        limits = sim.robot.torque_limits_n_m
        peak = [limits.get(f"{j}_{a}", math.inf) for a, j in _DRIVES]
        self._peak_n_m = np.array([p if math.isfinite(p) else UNLIMITED_SCALE_N_M for p in peak])
        self._scale_n_m = self._peak_n_m * (residual_share if action_mode == "residual" else 1.0)
        self._dt = sim.control_period_s
        self._v0 = self._run.params.v0_m_s
        self._force_scale_n = self._run.expected_peak_force_n
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(len(OBSERVATION_NAMES),), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(_DRIVES),), dtype=np.float32)
        self._obs = np.zeros(len(OBSERVATION_NAMES))
        self._tips: tuple[float, float] | None = None
        self._bounced = False
        self._done = True
        self.result: ParkingResult | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """Start a run; ``seed`` sets the sensing noise's seed (``sensing.seed``), so the same
        seed gives the same episode."""
        super().reset(seed=seed)
        sim = self._run.simulator
        if seed is not None and sim.sensing is not None:
            sim.sensing = replace(sim.sensing, seed=int(seed))
        readings = sim.reset(self._run.duration_s)
        self._obs = observation(readings)
        self._tips = None
        self._bounced = False
        self._done = False
        self.result = None
        return self._obs.copy(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self._done:
            raise RuntimeError("the episode has ended: call reset()")
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
        if a.shape != (len(_DRIVES),):
            raise ParameterError(f"action must have {len(_DRIVES)} entries, got shape {np.shape(action)}")
        tau = a * self._scale_n_m
        torques = {arm: (float(tau[2 * i]), float(tau[2 * i + 1])) for i, arm in enumerate(ARMS)}
        sim = self._run.simulator
        info: dict[str, Any] = {}
        try:
            residual = self.action_mode == "residual"
            step = sim.step(extra_torque_n_m=torques) if residual else sim.step(torques)
        except PhysicsError as exc:
            self._done = True
            return self._obs.copy(), -self.weights.failed, True, False, {"diverged": str(exc)}
        row = sim.last_row()
        reward = self._tick_reward(row)
        if not self._bounced and sim.bounce is not None:
            self._bounced = True
            reward -= self.weights.bounce
        obs = observation(step.readings)
        if not np.all(np.isfinite(obs)):
            self._done = True
            return self._obs.copy(), reward - self.weights.failed, True, False, {"diverged": "non-finite observation"}
        self._obs = obs
        if step.done:
            self._done = True
            try:
                self.result = self._run.score(sim.trajectory())
            except PhysicsError as exc:
                return obs.copy(), reward - self.weights.failed, True, False, {"diverged": str(exc)}
            outcome = self.result.summary.outcome
            reward += self.weights.parked if outcome.parked else -self.weights.failed
            info = outcome.to_json_dict() | {"gamma": self.result.summary.gamma}
        return obs.copy(), float(reward), step.done, False, info

    def _tick_reward(self, row: dict[str, float]) -> float:
        w, dt = self.weights, self._dt
        force = row["fn_left_n"] + row["fn_right_n"]
        e_f = (force - row["expected_force_n"]) / self._force_scale_n
        e_v = (row["torso_vx_m_s"] - row["expected_velocity_m_s"]) / self._v0 if row["expected_force_n"] > 0 else 0.0
        tau = np.array([row[f"tau_{j}_{a}_n_m"] for a, j in _DRIVES]) / self._peak_n_m
        tips = (row["tip_y_left_m"], row["tip_y_right_m"])
        slip_mm = 0.0
        if self._tips is not None and max(row["fn_left_n"], row["fn_right_n"]) > 0.0:
            slip_mm = 1e3 * sum(abs(b - a) for a, b in zip(self._tips, tips, strict=True))
        self._tips = tips
        return -(w.force * e_f**2 + w.velocity * e_v**2 + w.torque * float(np.mean(tau**2))) * dt - w.slip * slip_mm
