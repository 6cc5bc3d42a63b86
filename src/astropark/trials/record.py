"""`ParkingRecord`: one parking (human, expected model or robot) on a time base from contact.

Every source of a parking ends up as this one data object, so features and the parking score
are computed by the same code for all three (spec section 2: "the same definitions for human,
expected model and robot").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import ParameterError, require_positive


@dataclass(frozen=True, eq=False)
class ParkingRecord:
    """A parking signal set, time measured from first contact (t = 0, x = 0 at contact).

    Attributes:
        time_s: strictly increasing sample times, s, starting at 0 (contact).
        force_n: total normal contact force on the hands, N (>= 0 up to noise).
        position_m: torso normal displacement since contact, m (toward the wall positive).
        velocity_m_s: torso normal velocity, m/s.
        acceleration_m_s2: torso normal acceleration, m/s^2.
        mass_kg: total moving mass, kg.
        label: a name for tables and figures ("human", "expected", "robot", a file name).
    """

    time_s: np.ndarray
    force_n: np.ndarray
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    mass_kg: float
    label: str = "run"
    metadata: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        require_positive("mass_kg", self.mass_kg)
        n = None
        for name in ("time_s", "force_n", "position_m", "velocity_m_s", "acceleration_m_s2"):
            arr = np.array(getattr(self, name), dtype=float)  # a copy: the caller's array stays writable
            if arr.ndim != 1:
                raise ParameterError(f"{name} must be one-dimensional, got shape {arr.shape}")
            if n is None:
                n = arr.size
            elif arr.size != n:
                raise ParameterError(f"{name} has {arr.size} samples, time_s has {n}")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if n is None or n < 3:
            raise ParameterError(f"a parking record needs at least 3 samples, got {n}")
        if np.any(np.diff(self.time_s) <= 0):
            raise ParameterError("time_s must be strictly increasing")

    @property
    def duration_s(self) -> float:
        """Length of the record after contact, s."""
        return float(self.time_s[-1] - self.time_s[0])

    def to_dataframe(self) -> pd.DataFrame:
        """The signals as a DataFrame with unit-suffixed column names."""
        return pd.DataFrame(
            {
                "time_s": self.time_s,
                "force_n": self.force_n,
                "position_m": self.position_m,
                "velocity_m_s": self.velocity_m_s,
                "acceleration_m_s2": self.acceleration_m_s2,
            }
        )
