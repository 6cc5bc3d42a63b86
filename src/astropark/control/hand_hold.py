"""The task-space hand hold: a PD that keeps each hand tip at its contact point."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import ControllerConfig
from ..errors import require_non_negative, require_positive

_DEFAULTS = ControllerConfig()


@dataclass(frozen=True)
class HandHold:
    """Task-space impedance that holds each hand tip at its contact point (engineering choice).

    J^T F alone leaves the arm's own closed-chain dynamics uncompensated: while the torso
    advances, the folding arm needs inertial forces, and where the mapped force cannot supply
    them (it starts from zero at contact) the hand is pulled off the wall and chatters. This
    PD on the tip's deviation from the point where it touched the wall (from kinematics and
    sensor readings) supplies them; at the wall it only adds -K times the penetration.
    """

    k_n_per_m: float = _DEFAULTS.hold_k_n_per_m
    d_n_s_per_m: float = _DEFAULTS.hold_d_n_s_per_m
    k_tangential_n_per_m: float = _DEFAULTS.hold_k_tangential_n_per_m
    d_tangential_n_s_per_m: float = _DEFAULTS.hold_d_tangential_n_s_per_m
    #: an extra damper along the wall as a hand lands, N s/m, fading to nothing over
    #: ``landing_fade_s`` after its contact
    d_tangential_landing_n_s_per_m: float = _DEFAULTS.hold_d_tangential_landing_n_s_per_m
    landing_fade_s: float = _DEFAULTS.hold_landing_fade_s
    #: an extra damper on a padded hand's compression rate as it lands, N s/m, fading to
    #: nothing over ``normal_landing_fade_s`` after its contact
    d_normal_landing_n_s_per_m: float = _DEFAULTS.hold_d_normal_landing_n_s_per_m
    normal_landing_fade_s: float = _DEFAULTS.hold_normal_landing_fade_s
    #: at rest, a spring along the wall holding each hand where it was when the rest began,
    #: N/m, in proportion to the rest's share (:meth:`rest_force_n`)
    k_tangential_rest_n_per_m: float = _DEFAULTS.hold_k_tangential_rest_n_per_m

    def __post_init__(self) -> None:
        for name in (
            "k_n_per_m",
            "d_n_s_per_m",
            "k_tangential_n_per_m",
            "d_tangential_n_s_per_m",
            "d_tangential_landing_n_s_per_m",
            "d_normal_landing_n_s_per_m",
            "k_tangential_rest_n_per_m",
        ):
            require_non_negative(name, getattr(self, name))
        require_positive("landing_fade_s", self.landing_fade_s)
        require_positive("normal_landing_fade_s", self.normal_landing_fade_s)

    def d_tangential_at(self, since_landing_s: float | None) -> float:
        """The damper along the wall ``since_landing_s`` after the hand's contact, N s/m (None:
        a hand that did not land from free flight, without the landing's extra damper)."""
        extra = _fading(self.d_tangential_landing_n_s_per_m, since_landing_s, self.landing_fade_s)
        return self.d_tangential_n_s_per_m + extra

    def d_normal_landing_at(self, since_landing_s: float | None) -> float:
        """The landing's extra damper on the pad's compression rate ``since_landing_s`` after
        the hand's contact, N s/m (None: a hand that did not land from free flight: 0)."""
        return _fading(self.d_normal_landing_n_s_per_m, since_landing_s, self.normal_landing_fade_s)

    def rest_force_n(self, resting: float, error_m: float) -> float:
        """The rest's spring along the wall, N: -K ``resting`` e for the tip's ``error_m`` along
        the wall from where it was when the rest began, ``resting`` the rest's share in [0, 1]
        (0 before the rest, 1 once its ramp is over)."""
        return -self.k_tangential_rest_n_per_m * resting * error_m

    def force_n(
        self,
        error_m: tuple[float, float],
        velocity_m_s: tuple[float, float],
        since_landing_s: float | None = None,
    ) -> tuple[float, float]:
        """The hold's force at a hand, (x normal, y along the wall), N, for the tip's
        ``error_m`` from its contact point and its ``velocity_m_s``: -K e - D v per axis, with
        the damper along the wall of :meth:`d_tangential_at` ``since_landing_s``.

        Along the wall the hold is a damper by default: a spring to the first contact point
        would, once friction has let the hand creep a few mm, push the wall the wrong way and
        undo the tangential braking (B.4: v_y left at 0.22 m/s with a 4000 N/m spring).
        """
        return (
            -self.k_n_per_m * error_m[0] - self.d_n_s_per_m * velocity_m_s[0],
            -self.k_tangential_n_per_m * error_m[1] - self.d_tangential_at(since_landing_s) * velocity_m_s[1],
        )


def _fading(value: float, since_landing_s: float | None, fade_s: float) -> float:
    """``value`` at a landing, fading linearly to 0 over ``fade_s`` after it (0 without a landing
    from free flight, ``since_landing_s`` None)."""
    if since_landing_s is None or value <= 0.0:
        return 0.0
    return value * max(0.0, 1.0 - max(since_landing_s, 0.0) / fade_s)
