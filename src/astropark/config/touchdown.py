"""The touchdown strategy's settings: how the hands are brought to the wall from free flight.

The strategy (:mod:`astropark.control.touchdown`) is a human's: reach out toward the wall, and
in the last centimetres draw the hands back against the body's motion so that they meet the
wall almost at rest; a hand stops on the wall within a fraction of a millisecond, so the force
spike is about its apparent mass times its speed over that time (spec section 10).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .sections import _Section

#: The touchdown speed of a rigid hand when ``touchdown.hand_speed_m_s`` is unset, m/s.
RIGID_HAND_SPEED_M_S = 0.02


@dataclass(frozen=True)
class TouchdownConfig(_Section):
    """Settings of the approach and of contact detection (SI units).

    Attributes:
        hand_speed_m_s: hand-tip speed toward the wall at touchdown, m/s (never above the
            body's). Unset: 0.02 for a rigid hand, whose spike grows about 5 kN per m/s per
            hand on the built-in arm (its apparent mass at the tip is 2.9 kg); for a compliant
            palm the fastest landing the pad stops within ``pad_travel_share`` of its travel
            (``astropark.control.palm.landing_speed_m_s``), so that up to that speed the hands
            meet the wall with the body, as a human's do.
        pad_travel_share: share of a compliant palm's travel the landing of the hand's own
            apparent mass may use when ``hand_speed_m_s`` is unset, in (0, 1).
        match_distance_m: gap at which a hand starts to slow down relative to the wall, m.
        coast_s: time the hand coasts at ``hand_speed_m_s`` before it meets the wall, s (lets
            the velocity servo settle).
        servo_rate_per_s: bandwidth of the hand velocity servo, 1/s.
        latency_phase_rad: the servo's phase-lag budget at its bandwidth: the rate is at most
            this over the loop's latency (its delays plus half the control period), rad. With no
            delay and a 1 ms period the cap (1200 1/s) is above the default rate.
        contact_force_n: normal force on a hand's force pad above which its contact is
            detected, N.
        contact_gap_m: a pad reading counts only while the hand's range sensor puts its tip
            within this of the wall, m (a noisy pad alone would detect contact in free flight).
        min_elbow_flexion_rad: least elbow flexion of the reach-out pose, rad (keeps the arm
            off the straight-arm singularity).
        press_force_n: least normal force each hand pushes with from its detected contact until
            the expected model's force peak, N (keeps a hand on the wall while the model's force
            is still rising from zero).
        handover_s: time over which a landed hand's velocity servo (now holding the hand at
            rest on the wall) fades out after its contact is detected, s. 0 (default): the
            compliant palm stops the hand; the servo's push on a padded hand that has just
            landed slips it along the wall (B.1: 18.8 mm with 0.02 s). Rigid hands landing at
            0.02 m/s used 0.02 s.
        drive_share: share of the force the drives can give at the wrist in the contact pose
            that the draw-back may use; where ``match_distance_m`` would need more, the hand
            starts to slow down farther from the wall.
        lateral_lead_share: share of the full lateral lead the reach-out pose takes, in [0, 1].
            The full lead puts the hands' midpoint where the centre of mass would meet the wall,
            (v_y / v_x) d_x0 to the side of the drift (d_x0: the hands' lever ahead of it): the
            wall's force then stops the drift through the centre of mass, with no yaw moment
            to cancel (:mod:`astropark.metrics.lateral`). 0: the hands straight ahead. The lead
            is capped by the arm's reach at ``min_elbow_flexion_rad``.
        lateral_match_share: share of the body's speed along the wall that each hand sheds
            before it lands, in [0, 1]: over the last ``match_distance_m`` before its coast the
            hand's desired speed along the wall falls from the body's to (1 - share) times it,
            so that a hand lands at rest along the wall and its friction does not have to stop
            it (and the arm's own momentum) in the first milliseconds. 0: the hands keep the
            body's speed along the wall, and friction stops them on the wall. Beyond
            ``controller.attitude_latency_s`` of loop latency the share is scaled down as the
            attitude's damping is (on the fault study's 40 draws at 10 ms of delay: 37 park
            with the full share, 40 with half, 38 with none).
        trailing_reach_out: once one hand has landed, the other follows the plan's speed profile
            toward the wall even where it is faster than the body's speed at its wrist (the arm
            extends to bring it in sooner). False (default): every hand's approach speed is
            capped at the body's at its wrist, so that a hand landing after the first, on a body
            the first has begun to brake, meets the wall no faster than the body does.
        aim_at_rail: a spatial robot's reach-out pose turns each arm about its shoulder-pitch
            axis so that, carried by the arrival's motion (the whole robot moving rigidly at its
            velocity and turn rates), its hand tip meets the rail at the height of its axis;
            the drives hold that pitch in free flight, and once one hand has landed (the flight
            no longer the arrival's) they servo the other to meet the rail from its sight of
            it (the rail's height above the tip and its rate, predicted to touchdown). A landed
            hand's arm holds the pitch it landed at, or with a grip the torso level. False: the
            arms in the torso's plane, as a planar robot's.
    """

    SECTION: ClassVar[str] = "touchdown"
    hand_speed_m_s: float | None = None
    pad_travel_share: float = 0.7
    match_distance_m: float = 0.04
    coast_s: float = 0.01
    servo_rate_per_s: float = 800.0
    latency_phase_rad: float = 0.6
    contact_force_n: float = 3.0
    contact_gap_m: float = 0.001
    min_elbow_flexion_rad: float = 0.25
    press_force_n: float = 10.0
    handover_s: float = 0.0
    drive_share: float = 0.5
    lateral_lead_share: float = 1.0
    lateral_match_share: float = 1.0
    trailing_reach_out: bool = False
    aim_at_rail: bool = True

    def __post_init__(self) -> None:
        if self.hand_speed_m_s is not None:
            self._positive("hand_speed_m_s")
        if not 0.0 < self.pad_travel_share < 1.0:
            self._fail("pad_travel_share", "in (0, 1)")
        self._positive(
            "match_distance_m",
            "servo_rate_per_s",
            "contact_force_n",
            "contact_gap_m",
            "min_elbow_flexion_rad",
            "latency_phase_rad",
        )
        self._non_negative("coast_s", "press_force_n", "handover_s")
        self._positive("drive_share")
        if self.drive_share > 1.0:
            self._fail("drive_share", "<= 1")
        self._flag("aim_at_rail")
        self._flag("trailing_reach_out")
        for name in ("lateral_lead_share", "lateral_match_share"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                self._fail(name, "in [0, 1]")
