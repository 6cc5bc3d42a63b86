"""The torso's velocity estimated, not read: a Kalman filter on an IMU and a pose sensor.

Per world axis the state is (position p, velocity v, accelerometer bias b). Each control tick
the accelerometer's reading a (rotated to the world frame) drives the prediction,
p += v dt + (a - b) dt^2 / 2, v += (a - b) dt, with the accelerometer's white noise as process
noise and a slow random walk of the bias; the pose sensor's position corrects it. The filter
starts from the first position with an unknown velocity (1 m/s standard deviation).

**The drift before the run.** A robot that drifts toward a wall has been tracking itself for a
while before it reaches out. :meth:`VelocityEstimator.preroll` runs the filter over the
readings of ``sensing.preroll_s`` of that drift: a free-floating body without forces moves
uniformly, so its accelerometer reads only its bias and noise and its pose sensor the uniform
motion plus noise. The filter thus enters the run converged as far as that drift allows, not
from rest.

**The hands' kinematics once they touch.** A hand pressed on the wall does not move along its
normal, so the torso's velocity toward the wall is minus the hand tip's velocity relative to the
torso: the arm's forward kinematics (the controller's model of its links) on the joint encoders
and the torso's yaw rate. Each tick at least one hand's force pad reads above the contact
threshold, that velocity corrects the x axis as a direct velocity measurement
(:meth:`AxisKalman.correct_velocity`). It is relative to the wall itself, so neither the
accelerometer's bias nor the pose sensor's noise reaches it; a wrong link length does, as a
scale error.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import require_positive

#: Floor of the position measurement's standard deviation, m (a noise-free pose still has one).
POSITION_STD_FLOOR_M = 1e-4
#: Standard deviation of the initial velocity, m/s, and of the initial bias, m/s^2.
INITIAL_VELOCITY_STD_M_S = 1.0
INITIAL_BIAS_STD_M_S2 = 0.5
#: Random walk of the accelerometer bias, m/s^2 per sqrt(s).
BIAS_WALK_M_S2_PER_SQRT_S = 0.01
#: Floor of the standard deviation of the velocity a pressed hand's kinematics gives, m/s (the
#: hand is not exactly at rest: the contact's compliance and the passive wrist's spring).
HAND_VELOCITY_STD_FLOOR_M_S = 0.005


@dataclass
class AxisKalman:
    """One axis of the filter (module docstring); SI units."""

    accel_std_m_s2: float
    position_std_m: float
    x: np.ndarray = field(default_factory=lambda: np.zeros(3), init=False)
    p: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)), init=False)
    _t: float | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        require_positive("position_std_m", self.position_std_m)

    def update(self, time_s: float, accel_m_s2: float, position_m: float) -> float:
        """Fold in one tick's readings; returns the velocity estimate, m/s."""
        r = self.position_std_m**2
        if self._t is None:
            self.x = np.array([position_m, 0.0, 0.0])
            self.p = np.diag([r, INITIAL_VELOCITY_STD_M_S**2, INITIAL_BIAS_STD_M_S2**2])
            self._t = time_s
            return 0.0
        dt = time_s - self._t
        self._t = time_s
        if dt > 0:
            f = np.array([[1.0, dt, -0.5 * dt * dt], [0.0, 1.0, -dt], [0.0, 0.0, 1.0]])
            g = np.array([0.5 * dt * dt, dt, 0.0])
            self.x = f @ self.x + g * accel_m_s2
            q = np.outer(g, g) * max(self.accel_std_m_s2, 1e-6) ** 2
            q[2, 2] += BIAS_WALK_M_S2_PER_SQRT_S**2 * dt
            self.p = f @ self.p @ f.T + q
        # position update (H = [1, 0, 0])
        s = self.p[0, 0] + r
        k = self.p[:, 0] / s
        self.x = self.x + k * (position_m - self.x[0])
        self.p = self.p - np.outer(k, self.p[0, :])
        return float(self.x[1])

    def correct_velocity(self, velocity_m_s: float, std_m_s: float) -> float:
        """Fold in a direct measurement of the velocity (H = [0, 1, 0]) after this tick's
        :meth:`update`; returns the velocity estimate, m/s."""
        require_positive("std_m_s", std_m_s)
        if self._t is None:
            raise ValueError("correct_velocity needs a prior update")
        s = self.p[1, 1] + std_m_s**2
        k = self.p[:, 1] / s
        self.x = self.x + k * (velocity_m_s - self.x[1])
        self.p = self.p - np.outer(k, self.p[1, :])
        return float(self.x[1])


@dataclass
class VelocityEstimator:
    """The torso's world (x, y) velocity from an accelerometer and a pose sensor."""

    accel_std_m_s2: float
    position_std_m: float
    axes: tuple[AxisKalman, AxisKalman] = field(init=False)

    def __post_init__(self) -> None:
        std = max(self.position_std_m, POSITION_STD_FLOOR_M)
        self.axes = (AxisKalman(self.accel_std_m_s2, std), AxisKalman(self.accel_std_m_s2, std))

    def update(
        self,
        time_s: float,
        accel_m_s2: tuple[float, float],
        position_m: tuple[float, float],
        *,
        wall_vx_m_s: float | None = None,
        wall_vx_std_m_s: float = HAND_VELOCITY_STD_FLOOR_M_S,
    ) -> tuple[float, float]:
        """The velocity estimate after this tick's readings (world frame), m/s.

        Args:
            wall_vx_m_s: the torso's velocity toward the wall from the pressed hands'
                kinematics, m/s (None: no hand is pressed on the wall).
            wall_vx_std_m_s: that measurement's standard deviation, m/s.
        """
        vx = self.axes[0].update(time_s, accel_m_s2[0], position_m[0])
        # (the tangential axis is not corrected: a hand may still slide along the wall)
        if wall_vx_m_s is not None:
            vx = self.axes[0].correct_velocity(wall_vx_m_s, max(wall_vx_std_m_s, HAND_VELOCITY_STD_FLOOR_M_S))
        return vx, self.axes[1].update(time_s, accel_m_s2[1], position_m[1])

    @property
    def position_m(self) -> tuple[float, float]:
        """The filtered torso position (world x, y), m."""
        return float(self.axes[0].x[0]), float(self.axes[1].x[0])

    def preroll(
        self,
        *,
        duration_s: float,
        period_s: float,
        velocity_m_s: tuple[float, float],
        position_m: tuple[float, float],
        accel_bias_m_s2: float,
        accel_noise_m_s2: float,
        position_noise_m: float,
        rng: np.random.Generator,
    ) -> tuple[float, float]:
        """Track the uniform drift that ends at ``position_m`` at time 0 for ``duration_s``
        before it, one update per ``period_s`` (module docstring); returns the velocity
        estimate at its end, m/s. The readings are drawn with the given faults from ``rng``."""
        require_positive("period_s", period_s)
        n = int(round(duration_s / period_s))
        est = (0.0, 0.0)
        for i in range(n, 0, -1):
            t = -i * period_s
            acc = tuple(
                accel_bias_m_s2 + (rng.normal(0, accel_noise_m_s2) if accel_noise_m_s2 else 0.0) for _ in range(2)
            )
            pos = tuple(
                p + v * t + (rng.normal(0, position_noise_m) if position_noise_m else 0.0)
                for p, v in zip(position_m, velocity_m_s, strict=True)
            )
            est = self.update(t, acc, pos)  # type: ignore[arg-type]
        return est
