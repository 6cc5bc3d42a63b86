"""The planar lateral bound: how much sideways speed two hands on a flat wall can stop.

Friction f_y at the hands stops the body's sideways momentum m v_y, but it acts d_x ahead of
the centre of mass, so it also turns the body. In the plane the only moment that can cancel it
is a normal-force difference across the hands. Take the angular momentum about the contact
point P of the hand on the drift side (the left hand for v_y > 0), a point fixed in space:

- the left hand's force passes through P, and so does the friction at the other hand (it acts
  along the wall, through P): neither has a moment about P;
- only the other hand's normal force f_r, a distance D = y_l - y_r along the wall, has one;
- the body arrives with L_P = m (d_yl v_x - d_x0 v_y) about P, d_x0 being the centre of mass's
  distance from the wall and d_yl its distance along the wall from the left hand, and it ends
  at rest with none.

So the other hand must push with the impulse integral(f_r dt) = m (d_yl v_x - d_x0 v_y) / D,
which cannot be negative:

    |v_y| / v_x <= d_yl / d_x0.

The bound is exact for a rigid body (the arms at rest at the end give back what they stored)
and does not depend on the force profile: the arms fold as the body travels and shorten the
friction's lever, but the body drifts toward the left hand by as much and shortens the normal
force's lever in step. With the hands straight ahead of the shoulders d_yl is the half-spacing
d_y. Hands led toward the drift by a lead l (the reach-out pose's
``touchdown.lateral_lead_share``) raise it to (d_y + l) / d_x0, up to what the arms can reach;
with the full lead, (v_y / v_x) d_x0, the hands' midpoint is where the centre of mass meets the
wall, the wall's force stops the body through its centre of mass, and both hands share the load
evenly. A grasp (a torsion about the wall normal through the hand) lifts the bound further; on
a flat wall nothing else can.
"""

from __future__ import annotations

from ..errors import ParameterError, require_non_negative, require_positive, show


def lateral_bound_ratio(d_x0_m: float, d_y_m: float, lead_room_m: float = 0.0, lead_share: float = 1.0) -> float:
    """The largest |v_y| / v_x two hands can stop in the plane (module docstring).

    Args:
        d_x0_m: the centre of mass's distance from the wall at first contact, m.
        d_y_m: the hands' half-spacing along the wall, m.
        lead_room_m: how far the arms can lead the hands toward the drift, m (0: straight ahead).
        lead_share: the share of the full lead, (v_y / v_x) d_x0, the hands are led by (up to
            ``lead_room_m``), in [0, 1].

    Returns:
        The largest k = |v_y| / v_x with d_y + lead(k) >= k d_x0 (inf: any).
    """
    require_positive("d_x0_m", d_x0_m)
    require_positive("d_y_m", d_y_m)
    require_non_negative("lead_room_m", lead_room_m)
    if not 0.0 <= lead_share <= 1.0:
        raise ParameterError(f"lead_share must be in [0, 1], got {show(lead_share)}")
    # while the full lead is within the room the condition is d_y >= (1 - share) k d_x0
    if lead_share >= 1.0 or d_y_m / (1.0 - lead_share) > lead_room_m:
        return (d_y_m + lead_share * lead_room_m) / d_x0_m
    return d_y_m / ((1.0 - lead_share) * d_x0_m)


def other_hand_impulse_n_s(
    mass_kg: float, v_x_m_s: float, v_y_m_s: float, d_x0_m: float, d_yl_m: float, spacing_m: float
) -> float:
    """The normal impulse the hand away from the drift must give over the parking, N s (module
    docstring: m (d_yl v_x - d_x0 |v_y|) / D); negative: beyond the bound."""
    require_positive("spacing_m", spacing_m)
    return mass_kg * (d_yl_m * v_x_m_s - d_x0_m * abs(v_y_m_s)) / spacing_m
