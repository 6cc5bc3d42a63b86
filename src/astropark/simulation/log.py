"""The trajectory log: one row per control tick, written by column name."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..constants import ACTUATED_JOINTS, ARM_JOINTS, ARMS
from ..metrics.failure import Failure
from ..trials.record import ParkingRecord
from ..trials.trial import Trial
from .torso import roll_pitch_rad, torso_yaw_rad

_J = ARM_JOINTS
#: The touchdown's and the drives' columns kept as the tick gave them.
_TOUCHDOWN_COLUMNS = ("range_left_m", "range_right_m", "contact_left", "contact_right", "torque_limited")
_POWER_COLUMNS = tuple(f"power_{j}_{a}_w" for a in ARMS for j in ACTUATED_JOINTS)
#: The centre of mass's, the sensed velocity's and the attitude's columns.
_COM_COLUMNS = ("com_x_m", "com_vx_m_s", "sensed_vx_m_s", "attitude_limited")
#: The touchdown, drive and centre-of-mass columns.
_CONTROL_COLUMNS = (*_TOUCHDOWN_COLUMNS, *_POWER_COLUMNS, *_COM_COLUMNS)
#: The motion out of the x-y plane (0 on a planar robot): the torso's height, vertical speed,
#: roll about x and pitch about y (z-y-x Euler angles of its orientation), and each arm's
#: shoulder pitch.
_SPATIAL_COLUMNS = (
    "torso_z_m",
    "torso_vz_m_s",
    "torso_roll_rad",
    "torso_pitch_rad",
    "q_shoulder_pitch_left_rad",
    "q_shoulder_pitch_right_rad",
)
#: The columns of a trajectory, SI units in the names.
LOG_COLUMNS: tuple[str, ...] = (
    "time_s",
    "torso_x_m",
    "torso_y_m",
    "torso_yaw_rad",
    "torso_vx_m_s",
    "torso_vy_m_s",
    "torso_omega_rad_s",
    *(f"q_{j}_{a}_rad" for a in ARMS for j in _J),
    *(f"qd_{j}_{a}_rad_s" for a in ARMS for j in _J),
    *(f"tau_{j}_{a}_n_m" for a in ARMS for j in ACTUATED_JOINTS),
    "fn_left_n",
    "fn_right_n",
    "ft_left_n",
    "ft_right_n",
    "gap_left_m",
    "gap_right_m",
    "tip_y_left_m",
    "tip_y_right_m",
    "fn_max_in_period_n",
    "expected_force_n",
    "expected_velocity_m_s",
    "lambda",
    *_CONTROL_COLUMNS,
    *_SPATIAL_COLUMNS,
)


class TrajectoryLog:
    """A preallocated table of :data:`LOG_COLUMNS`, one row per control tick (filled by
    :meth:`TickLogger.fill`)."""

    def __init__(self, n_rows: int, columns: tuple[str, ...] = LOG_COLUMNS) -> None:
        self.columns = columns
        self.data = np.zeros((n_rows, len(columns)))
        self._index = {c: i for i, c in enumerate(columns)}


_JOINTS = ARM_JOINTS
_STATE_COLUMNS = (
    "torso_x_m",
    "torso_y_m",
    "torso_yaw_rad",
    "torso_vx_m_s",
    "torso_vy_m_s",
    "torso_omega_rad_s",
    *(f"q_{j}_{a}_rad" for a in ARMS for j in _JOINTS),
    *(f"qd_{j}_{a}_rad_s" for a in ARMS for j in _JOINTS),
)
_TORQUE_COLUMNS = tuple(f"tau_{j}_{a}_n_m" for a in ARMS for j in ACTUATED_JOINTS)


class TickLogger:
    """Writes one control tick of a run into a :class:`TrajectoryLog`, by column name.

    Each tick keeps what the row needs as it was (the MuJoCo state's arrays by slice copy,
    the controller's and the contact's values as one tuple); :meth:`fill` computes the rows'
    columns from them, all ticks at once (the per-tick work was a tenth of the loop's).

    Args:
        log: the table to fill.
        ids: the robot's ids by name (qpos and dof addresses, hand-tip sites).
        wall_x_m: the wall's position, m (the gaps are measured from it).
        nq, nv: the model's position and velocity sizes.
    """

    def __init__(self, log: TrajectoryLog, ids: dict[str, int], wall_x_m: float, nq: int, nv: int) -> None:
        self._log = log
        n = log.data.shape[0]
        self._qpos, self._qvel = np.zeros((n, nq)), np.zeros((n, nv))
        #: per tick, the values of _TICK_VALUES
        self._ticks = np.zeros((n, len(_TICK_VALUES)))
        self._filled = 0
        self._motor_dofs = [ids[f"{j}_{a}_dof"] for a in ARMS for j in ACTUATED_JOINTS]
        self._torso = ids["torso"]
        # a free torso has no yaw entry in qpos: its yaw is read from its orientation
        self._free = ids["torso_yaw_qpos"] < 0
        self._ids = ids
        # a spatial robot's shoulder-pitch joints (-1: none; logged as 0)
        self._pitch_q = [ids.get(f"shoulder_pitch_{a}_qpos", -1) for a in ARMS]
        yaw = ids["torso_x_qpos"] if self._free else ids["torso_yaw_qpos"]
        self._q = [ids["torso_x_qpos"], ids["torso_y_qpos"], yaw] + [
            ids[f"{j}_{a}_qpos"] for a in ARMS for j in _JOINTS
        ]
        self._v = [ids[f"{j}_dof"] for j in ("torso_x", "torso_y", "torso_yaw")] + [
            ids[f"{j}_{a}_dof"] for a in ARMS for j in _JOINTS
        ]
        self._tips = (ids["hand_tip_left"], ids["hand_tip_right"])
        self._wall = wall_x_m
        self._views: tuple | None = None

    def write(self, row: int, time_s: float, data, out, hands, applied, readings) -> None:
        """Log ``data`` (MuJoCo state), ``out`` (the controller's output), ``hands`` (the contact),
        ``applied`` (the four motor torques the drives give, N m) and ``readings`` (the sensors)."""
        views = self._views
        if views is None or views[0] is not data:  # MuJoCo's arrays as views, made once per state
            views = self._views = (data, data.qpos, data.qvel, data.site_xpos, data.subtree_com, data.subtree_linvel)
        _, qpos, qvel, xpos, com, com_v = views
        self._qpos[row] = qpos
        self._qvel[row] = qvel
        rng, (tl, tr) = readings.hand_range_m, self._tips
        range_l, range_r = rng["left"], rng["right"]
        self._ticks[row] = (
            time_s,
            *applied,
            range_l if range_l is not None else np.nan,
            range_r if range_r is not None else np.nan,
            out.contact["left"],
            out.contact["right"],
            out.limited,
            # the whole robot's centre of mass (the torso is the root of its tree), as of the
            # last step's kinematics
            com[self._torso, 0],
            com_v[self._torso, 0],
            # the torso's velocity toward the wall as the controller had it (read or estimated)
            readings.torso_velocity_m_s[0],
            out.attitude_limited,
            *hands.forces_n,
            xpos[tl, 0],
            xpos[tl, 1],
            xpos[tr, 0],
            xpos[tr, 1],
            hands.peak_total_normal_n,
            out.expected_force_n,
            out.expected_velocity_m_s,
            out.lam,
        )

    def fill(self, rows: int) -> None:
        """Compute the log's columns of the ticks written before ``rows`` (those not yet done)."""
        a, log = self._filled, self._log
        if rows <= a:
            return
        qpos, qvel, ticks = self._qpos[a:rows], self._qvel[a:rows], self._ticks[a:rows]
        tick = {name: ticks[:, i] for i, name in enumerate(_TICK_VALUES)}
        q, v = qpos[:, self._q], qvel[:, self._v]
        if self._free:
            ids = self._ids
            q[:, 2] = [torso_yaw_rad(row, ids) for row in qpos]
            roll_pitch = np.array([roll_pitch_rad(row, ids) for row in qpos]).reshape(-1, 2)
            z, vz = qpos[:, ids["torso_z_qpos"]], qvel[:, ids["torso_z_dof"]]
            arms = [qpos[:, k] if k >= 0 else np.zeros(len(qpos)) for k in self._pitch_q]
            spatial = np.column_stack([z, vz, roll_pitch, *arms])
        else:
            spatial = np.zeros((len(qpos), len(_SPATIAL_COLUMNS)))
        applied = np.column_stack([tick[f"applied_{i}"] for i in range(4)])
        power = applied * qvel[:, self._motor_dofs]
        columns = {
            **dict(zip(_STATE_COLUMNS, [*q[:, :3].T, *v[:, :3].T, *q[:, 3:].T, *v[:, 3:].T], strict=True)),
            **dict(zip(_TORQUE_COLUMNS, applied.T, strict=True)),
            **dict(zip(_POWER_COLUMNS, power.T, strict=True)),
            **dict(zip(_SPATIAL_COLUMNS, spatial.T, strict=True)),
            "gap_left_m": self._wall - tick["tip_x_left_m"],
            "gap_right_m": self._wall - tick["tip_x_right_m"],
            **{name: tick[name] for name in _TICK_VALUES if name in log._index},
        }
        if len(columns) != len(log.columns):  # every column has its values (none left at 0)
            missing = sorted(set(log.columns) - set(columns))
            raise RuntimeError(f"the tick log has no values for {', '.join(missing)}")
        for name, values in columns.items():
            log.data[a:rows, log._index[name]] = values
        self._filled = rows


#: The values :class:`TickLogger` keeps per tick besides the state (log columns by their names).
_TICK_VALUES = (
    "time_s",
    *(f"applied_{i}" for i in range(4)),
    *_TOUCHDOWN_COLUMNS,
    *_COM_COLUMNS,
    "fn_left_n",
    "fn_right_n",
    "ft_left_n",
    "ft_right_n",
    "tip_x_left_m",
    "tip_y_left_m",
    "tip_x_right_m",
    "tip_y_right_m",
    "fn_max_in_period_n",
    "expected_force_n",
    "expected_velocity_m_s",
    "lambda",
)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated parking, one row per control tick (columns in :data:`LOG_COLUMNS`).

    ``gap_*_m`` is the hand tip's distance from the wall (negative = penetration).
    ``failure`` is set when the run ended as a failed parking (e.g. torso-wall contact).
    """

    data: np.ndarray
    mass_kg: float
    s_max_m: float
    failure: Failure | None = None
    meta: dict[str, float | str] = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        return self.data[:, LOG_COLUMNS.index(name)]

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame(self.data, columns=list(LOG_COLUMNS))

    def to_parquet(self, path: str | Path) -> Path:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        self.to_dataframe().to_parquet(p, index=False)
        return p

    def to_trial(self) -> Trial:
        """The whole run as a measured trial would be (total normal force, torso x and v_x), with
        its first contact in the metadata (``contact_time_s``, so no onset detection): the input
        of the same cleaning and features as a human's (:func:`astropark.trials.prepare_trial`)."""
        t = self.column("time_s")
        return Trial(
            time_s=t.copy(),
            force_n=self.column("fn_left_n") + self.column("fn_right_n"),
            position_m=self.column("torso_x_m") - self.column("torso_x_m")[0],
            mass_kg=self.mass_kg,
            velocity_m_s=self.column("torso_vx_m_s").copy(),
            metadata={"contact_time_s": repr(float(t[self.contact_row]))},
            source="robot",
        )

    @property
    def contact_row(self) -> int:
        """The last row at or before the first contact (0 for a run that starts in contact)."""
        t_c = float(self.meta.get("first_contact_time_s", 0.0))
        t = self.column("time_s")
        return max(int(np.searchsorted(t, t_c + 1e-12, side="right")) - 1, 0)

    def to_record(self, label: str = "robot") -> ParkingRecord:
        """The robot's parking from its first contact as a :class:`ParkingRecord` (total normal
        force, torso x); time and travel count from the log row at or before the contact."""
        k = self.contact_row
        t = self.column("time_s")[k:] - self.column("time_s")[k]
        v = self.column("torso_vx_m_s")[k:]
        x = self.column("torso_x_m")[k:]
        return ParkingRecord(
            time_s=t,
            force_n=self.column("fn_left_n")[k:] + self.column("fn_right_n")[k:],
            position_m=x - x[0],
            velocity_m_s=v,
            acceleration_m_s2=np.gradient(v, t),
            mass_kg=self.mass_kg,
            label=label,
        )
