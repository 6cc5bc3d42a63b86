"""Why a parking failed: every failure check of the package, with typed outcomes.

A failed parking is a result, not an error. It carries a :class:`FailureKind` (for counting
and for programs) and a detail sentence with the numbers (for people). The checks here are the
only place where a run is judged failed; the simulator, the score and the run assembly call them.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

#: A hand tip farther than this from the wall at the end of a run has left it, m.
HAND_OFF_WALL_GAP_M = 2e-3
#: At rest at the end: the torso slower than this along and across the wall, m/s.
REST_SPEED_M_S = 0.01
#: Square at the end: the torso's yaw within this, degrees.
SQUARE_YAW_DEG = 2.0


class FailureKind(enum.Enum):
    """The kinds of failed parking (the value is the phrase printed in tables)."""

    TORSO_HIT_WALL = "torso touched the wall"
    HAND_LEFT_WALL = "a hand left the wall"
    TRAVEL_LIMIT = "travel beyond s_max"
    REBOUND = "rebound"
    DID_NOT_STOP = "did not stop"
    DIVERGED = "diverged"
    NO_CONTACT = "no hand reached the wall"
    BOUNCE = "a hand bounced off the wall"
    NOT_SETTLED = "not at rest and square at the end"


@dataclass(frozen=True)
class Failure:
    """A failed parking: its kind and a sentence with the numbers."""

    kind: FailureKind
    detail: str
    #: when it happened, s from the start of the run (where one instant is known)
    time_s: float | None = None

    def __str__(self) -> str:
        return self.detail

    def to_json_dict(self) -> dict[str, str]:
        return {"kind": self.kind.name, "detail": self.detail}


def torso_hit_wall(time_s: float) -> Failure:
    return Failure(FailureKind.TORSO_HIT_WALL, f"torso touched the wall at t = {time_s:.3f} s", time_s)


def no_contact(time_s: float) -> Failure:
    return Failure(FailureKind.NO_CONTACT, f"no hand reached the wall within {time_s:.3f} s of free flight")


def bounced(
    arm: str,
    time_s: float,
    *,
    off_s: float | None = None,
    max_gap_m: float | None = None,
    landed_again: bool | None = None,
) -> Failure:
    """A hand that had touched the wall lost it while the robot still approached the wall;
    ``off_s`` (how long it stayed off), ``max_gap_m`` (how far it lifted) and ``landed_again``
    say what happened, where known."""
    detail = f"the {arm} hand bounced off the wall at t = {time_s:.4f} s"
    if off_s is not None and max_gap_m is not None:
        then = "then landed again" if landed_again else "and did not land again"
        detail += f" (off it for {1e3 * off_s:.0f} ms, lifting {1e3 * max_gap_m:.2f} mm, {then})"
    return Failure(FailureKind.BOUNCE, detail, time_s)


def diverged(message: str) -> Failure:
    return Failure(FailureKind.DIVERGED, f"diverged: {message}")


def hand_left_wall(final_gap_m: float) -> Failure | None:
    """A failure if a hand tip ends more than :data:`HAND_OFF_WALL_GAP_M` from the wall."""
    if final_gap_m > HAND_OFF_WALL_GAP_M:
        return Failure(FailureKind.HAND_LEFT_WALL, f"a hand left the wall (gap {final_gap_m * 1e3:.1f} mm at the end)")
    return None


def not_settled(
    final_vx_m_s: float,
    final_vy_m_s: float,
    final_yaw_deg: float,
    *,
    final_vz_m_s: float = 0.0,
    final_roll_deg: float = 0.0,
    final_pitch_deg: float = 0.0,
) -> Failure | None:
    """A failure if the torso ends still moving (faster than :data:`REST_SPEED_M_S` along any
    axis) or turned (beyond :data:`SQUARE_YAW_DEG` about any axis; roll, pitch and v_z are 0 on
    a planar robot): it stopped its approach but did not come to rest square at the wall."""
    parts = [
        f"{name} {value:+.3f} m/s"
        for name, value in (("v_x", final_vx_m_s), ("v_y", final_vy_m_s), ("v_z", final_vz_m_s))
        if not abs(value) < REST_SPEED_M_S
    ]
    for name, value in (("yaw", final_yaw_deg), ("roll", final_roll_deg), ("pitch", final_pitch_deg)):
        if not abs(value) < SQUARE_YAW_DEG:
            parts.append(f"{name} {value:+.1f} deg")
    if not parts:
        return None
    return Failure(
        FailureKind.NOT_SETTLED,
        f"not at rest and square at the end: {', '.join(parts)} (limits {REST_SPEED_M_S:g} m/s, "
        f"{SQUARE_YAW_DEG:g} deg)",
    )


def did_not_stop(record_s: float | None = None, expected_t_d_s: float | None = None) -> Failure:
    """The run did not stop within its record (``record_s`` after contact, s), which may end
    before the expected model stops (``expected_t_d_s``, s): then the detail says so."""
    detail = "did not stop within the record"
    if record_s is not None and expected_t_d_s is not None and record_s < expected_t_d_s:
        detail += (
            f" ({record_s:g} s after contact, which ends before the expected model stops at t_d = "
            f"{expected_t_d_s:.3f} s: a partial record)"
        )
    return Failure(FailureKind.DID_NOT_STOP, detail)


def travel_limit(distance_m: float, s_max_m: float) -> Failure | None:
    """A failure if the parking distance reaches the travel limit."""
    if distance_m >= s_max_m:
        return Failure(
            FailureKind.TRAVEL_LIMIT, f"parking distance {distance_m:.4f} m >= travel limit s_max = {s_max_m:.4f} m"
        )
    return None


def rebound(velocity_after_peak_m_s: np.ndarray, limit_m_s: float) -> Failure | None:
    """A failure if the body moves back from the wall faster than ``limit_m_s`` after the peak."""
    if velocity_after_peak_m_s.size and float(velocity_after_peak_m_s.min()) < -limit_m_s:
        return Failure(
            FailureKind.REBOUND,
            f"rebound: torso velocity {float(velocity_after_peak_m_s.min()):.4f} m/s away from the wall after the peak",
        )
    return None


def non_finite_signals() -> Failure:
    return diverged("non-finite signals")
