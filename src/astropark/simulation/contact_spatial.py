"""The hand-rail contact in 3D: the paper's IMPACT law along the rail's radius, ADAMS friction in
the tangent plane, and the bounds a grasp puts on it.

Pure mathematics on NumPy vectors (world frame, SI units); the planar law it extends is
:mod:`astropark.simulation.contact`.

**Geometry.** The rail is a cylinder of radius R and length L about an axis through its centre
c along the unit vector e. A hand touches it with a spherical pad of radius r at the point p
(its palm's centre). With w = (p - c) - ((p - c) . e) e the offset from the axis, the contact
normal is n = w / |w| (out of the rail, toward the hand), the penetration is
delta = R + r - |w| (> 0 in contact), its rate is -v . n, and the slip is the tangential
velocity v - (v . n) n. A hand beyond the rail's ends, |(p - c) . e| > L / 2, does not touch it.

**Normal force.** :func:`astropark.simulation.contact.normal_force` of (delta, its rate): the
IMPACT law, unchanged.

**Friction.** Isotropic ADAMS friction: the planar law's signed coefficient mu(v) of the slip
speed |s| (:func:`astropark.simulation.contact.friction_coefficient`), along the slip:

    f_t = mu(|s|) f_n s / |s|      (0 for s = 0)

Through zero slip it is the planar law's stiff viscous region, -1.5 mu_s f_n / v_s times s, the
same in every tangential direction, so it is continuous; along one tangent it is the planar law.
Its circumferential part, times the rail's radius, is the torsion the contact gives about the
rail's axis.

**A grasp.** A hand that has closed on the rail squeezes it with a grip force G on two opposite
sides (fingers and palm). The squeeze is internal to the hand and the rail, so it does not push
the body; it adds 2 G to the normal load that friction acts on, and the fingers can hold the
hand against a pull of up to G. So, with f_n the wall-side force (IMPACT) and mu the friction
coefficient:

- tangential force (along the rail and around it) |f_t| <= mu (f_n + 2 G);
- torsion about the rail's axis <= mu (f_n + 2 G) R (the circumferential friction at radius R);
- pull away from the rail <= G.

These are :class:`GraspLimits`. A grip asked for more slips: the caller reports it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import ContactParams
from ..errors import ParameterError, show
from .contact import friction_coefficient, normal_force


def _unit(v: np.ndarray, name: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    norm = float(np.linalg.norm(v)) if v.shape == (3,) else math.nan
    if not (math.isfinite(norm) and norm > 0.0):
        raise ParameterError(f"{name} must be a finite, non-zero 3-vector, got {show(v.tolist())}")
    return v / norm


@dataclass(frozen=True)
class Rail:
    """A handrail: a cylinder about an axis (SI units, world frame).

    Attributes:
        center_m: the axis' midpoint, m.
        axis: the axis' direction (normalised here).
        radius_m: the rail's radius, m (> 0).
        length_m: its length along the axis, m (> 0).
    """

    center_m: tuple[float, float, float]
    axis: tuple[float, float, float]
    radius_m: float
    length_m: float

    def __post_init__(self) -> None:
        c = np.asarray(self.center_m, dtype=float)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise ParameterError(f"center_m must be a finite 3-vector, got {show(self.center_m)}")
        object.__setattr__(self, "axis", tuple(_unit(np.asarray(self.axis), "axis").tolist()))
        for name in ("radius_m", "length_m"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0.0):
                raise ParameterError(f"{name} must be a finite number > 0, got {show(v)}")


@dataclass(frozen=True)
class RailContact:
    """Where a hand's pad meets the rail (world frame).

    Attributes:
        delta_m: penetration, m (> 0 in contact).
        delta_rate_m_s: its rate, m/s (> 0 moving in).
        normal: unit normal, out of the rail toward the hand.
        slip_m_s: the pad's tangential velocity, m/s.
        axial_m: where along the axis, from the rail's centre, m.
    """

    delta_m: float
    delta_rate_m_s: float
    normal: np.ndarray
    slip_m_s: np.ndarray
    axial_m: float


def rail_contact(rail: Rail, point_m: np.ndarray, velocity_m_s: np.ndarray, pad_radius_m: float) -> RailContact | None:
    """The contact of a spherical pad of radius ``pad_radius_m`` centred at ``point_m`` (moving at
    ``velocity_m_s``) with ``rail``, or ``None`` beyond the rail's ends or on its axis."""
    e = np.asarray(rail.axis)
    rel = np.asarray(point_m, dtype=float) - np.asarray(rail.center_m)
    axial = float(rel @ e)
    if abs(axial) > 0.5 * rail.length_m:
        return None
    w = rel - axial * e
    dist = float(np.linalg.norm(w))
    if dist == 0.0:
        return None
    n = w / dist
    v = np.asarray(velocity_m_s, dtype=float)
    v_n = float(v @ n)
    return RailContact(rail.radius_m + pad_radius_m - dist, -v_n, n, v - v_n * n, axial)


def spatial_friction(slip_m_s: np.ndarray, f_n: float, p: ContactParams) -> np.ndarray:
    """Isotropic ADAMS friction on the hand, N: mu(|s|) f_n along the slip ``slip_m_s``."""
    s = np.asarray(slip_m_s, dtype=float)
    speed = float(np.linalg.norm(s))
    if f_n <= 0.0 or speed == 0.0:
        return np.zeros(3)
    return (friction_coefficient(speed, p) * f_n / speed) * s


def hand_rail_force(contact: RailContact | None, p: ContactParams) -> tuple[float, np.ndarray]:
    """The rail's force on a hand's pad: (normal force, N >= 0; total force vector, N)."""
    if contact is None:
        return 0.0, np.zeros(3)
    f_n = normal_force(contact.delta_m, contact.delta_rate_m_s, p)
    return f_n, f_n * contact.normal + spatial_friction(contact.slip_m_s, f_n, p)


def torsion_about_axis_n_m(rail: Rail, contact: RailContact, force_n: np.ndarray) -> float:
    """The moment of a force at the contact about the rail's axis, N m (right-handed about
    ``rail.axis``): its circumferential part times the rail's radius."""
    e = np.asarray(rail.axis)
    arm = rail.radius_m * contact.normal  # the contact point from the axis
    return float(np.cross(arm, force_n) @ e)


@dataclass(frozen=True)
class GraspLimits:
    """What a hand closed on a rail can hold (see the module docstring).

    Attributes:
        grip_force_n: the squeeze G on each of two opposite sides, N (>= 0; 0: an open hand).
        mu: the friction coefficient (static, for holding).
        radius_m: the rail's radius, m.
    """

    grip_force_n: float
    mu: float
    radius_m: float

    def __post_init__(self) -> None:
        for name in ("grip_force_n", "mu", "radius_m"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"{name} must be a finite number >= 0, got {show(v)}")

    def tangential_n(self, normal_n: float) -> float:
        """The largest tangential force, N, with the wall-side normal force ``normal_n``."""
        return self.mu * (max(normal_n, 0.0) + 2.0 * self.grip_force_n)

    def torsion_n_m(self, normal_n: float) -> float:
        """The largest torsion about the rail's axis, N m."""
        return self.tangential_n(normal_n) * self.radius_m

    @property
    def pull_n(self) -> float:
        """The largest pull away from the rail, N."""
        return self.grip_force_n

    def holds(self, normal_n: float, tangential_n: float) -> bool:
        """Whether a hand pushing ``normal_n`` (negative: pulling) with ``tangential_n`` along
        the rail's surface stays gripped."""
        if normal_n < -self.pull_n:
            return False
        return abs(tangential_n) <= self.tangential_n(normal_n)
