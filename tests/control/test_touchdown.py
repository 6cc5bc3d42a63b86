"""The touchdown plan and schedule: speeds, the drives' budget, the reach, and the fold."""

from __future__ import annotations

import math

import pytest

from astropark.config import TouchdownConfig
from astropark.control.touchdown import TouchdownControl, plan_approach

INERTIA = {a: ((4.0, 0.0), (0.0, 2.0)) for a in ("left", "right")}
CFG = TouchdownConfig()


def _td(plan):
    td = TouchdownControl(INERTIA, plan)
    td.reset()
    return td


def test_schedule_far_near_and_at_the_wall():
    plan = plan_approach(1.0716, CFG)
    td = _td(plan)
    v = (1.0716, 0.0)
    u, a = plan.hand_speed_m_s, plan.decel_m_s2
    g_c = u * plan.coast_s
    assert (u, plan.match_distance_m, plan.limited_by) == (0.02, 0.04, "none")
    assert a == pytest.approx((1.0716**2 - 0.02**2) / 0.08)
    assert td.desired_tip(0.09, v, v)[0] == pytest.approx(1.0716)  # free flight: with the body
    assert td.desired_tip(g_c, v, (u, 0.0))[0] == pytest.approx(u)  # coast at u
    mid = td.desired_tip(0.02 + g_c, v, (0.7, 0.0))
    assert mid[0] == pytest.approx(math.sqrt(u * u + 2 * a * 0.02))
    assert mid[2] == pytest.approx(-a * 0.7 / mid[0])  # constant deceleration along the path


def test_the_drives_budget_moves_the_start_out_and_the_reach_raises_the_speed():
    free = plan_approach(2.0, CFG)
    assert free.limited_by == "none"
    assert free.decel_m_s2 == pytest.approx((4.0 - 0.02**2) / 0.08)
    slow = plan_approach(2.0, CFG, decel_max_m_s2=20.0)
    assert slow.limited_by == "drives"
    assert slow.decel_m_s2 == 20.0
    assert slow.match_distance_m == pytest.approx((4.0 - 0.02**2) / 40.0)
    assert slow.fold_m > free.fold_m
    short = plan_approach(2.0, CFG, decel_max_m_s2=20.0, reach_room_m=0.05)
    assert short.limited_by == "reach"
    assert short.fold_m == pytest.approx(0.05)
    assert short.hand_speed_m_s > 0.02  # the rigid hand's speed when unset
    none = plan_approach(3.5, CFG, decel_max_m_s2=0.0)
    assert none.decel_m_s2 == 0.0
    assert none.hand_speed_m_s == 3.5
    assert none.fold_m == 0.0


def test_a_padded_hand_lands_with_the_body_up_to_its_pads_landing_speed():
    """With a compliant palm and the speed unset, the hands land at the pad's landing speed:
    below it with the body (no draw-back, no fold), above it drawn back to it."""
    slow = plan_approach(1.0, CFG, landing_speed_m_s=1.15)
    assert (slow.hand_speed_m_s, slow.decel_m_s2, slow.fold_m, slow.limited_by) == (1.0, 0.0, 0.0, "none")
    fast = plan_approach(1.9, CFG, landing_speed_m_s=1.15)
    assert fast.hand_speed_m_s == 1.15 and fast.decel_m_s2 > 0.0 and fast.fold_m > 0.0
    rigid = plan_approach(1.9, CFG)
    assert rigid.hand_speed_m_s == 0.02
    told = plan_approach(1.9, TouchdownConfig(hand_speed_m_s=0.5), landing_speed_m_s=1.15)
    assert told.hand_speed_m_s == 0.5  # an explicit speed wins


def test_detection_latches_with_its_time():
    td = _td(plan_approach(1.0, CFG))
    td.detect(0.10, {"left": 2.9, "right": 0.0})
    td.detect(0.11, {"left": 3.1, "right": 0.0})
    td.detect(0.12, {"left": 0.0, "right": 5.0})
    assert td.contact_time_s == {"left": 0.11, "right": 0.12}
    assert td.first_contact_s == 0.11


@pytest.mark.parametrize("v,budget", [(1.0716, math.inf), (2.0, 20.0)])
def test_fold_equals_the_integrated_schedule(v, budget):
    """The fold the reach-out pose is sized for equals torso travel minus tip travel under the
    schedule, integrated numerically (a tip that follows it exactly, the body at constant v)."""
    plan = plan_approach(v, CFG, decel_max_m_s2=budget)
    td = _td(plan)
    dt, gap, t = 1e-6, 0.1, 0.0
    while gap > 0:
        vd = td.desired_tip(gap, (v, 0.0), (v, 0.0))[0]
        gap -= vd * dt
        t += dt
    assert v * t - 0.1 == pytest.approx(plan.fold_m, rel=3e-3)


def test_a_hand_sheds_the_bodys_speed_along_the_wall_before_it_lands():
    """Along the wall the desired speed is the body's until the match distance, falls linearly
    in the gap over it, and is (1 - share) of the body's from the coast on; share 0 keeps the
    body's speed all the way."""
    plan = plan_approach(1.0716, CFG)
    g_c = plan.hand_speed_m_s * plan.coast_s
    body = (1.0716, 0.3)
    full = _td(plan)
    assert full.desired_tip(g_c + 0.05, body, body)[1] == pytest.approx(0.3)  # before the match zone
    assert full.desired_tip(g_c + 0.01, body, body)[1] == pytest.approx(0.3 * 0.25)
    assert full.desired_tip(g_c, body, body)[1] == pytest.approx(0.0, abs=1e-12)
    assert full.desired_tip(0.0, body, body)[1] == pytest.approx(0.0, abs=1e-12)
    half = TouchdownControl(INERTIA, plan, lateral_match_share=0.5)
    half.reset()
    assert half.desired_tip(g_c, body, body)[1] == pytest.approx(0.15)
    keep = TouchdownControl(INERTIA, plan, lateral_match_share=0.0)
    keep.reset()
    assert keep.desired_tip(g_c, body, body)[1] == pytest.approx(0.3)
    # without a draw-back along the normal (a padded hand landing with the body) it still sheds
    padded = plan_approach(1.0, CFG, landing_speed_m_s=1.15)
    assert padded.decel_m_s2 == 0.0
    pd = _td(padded)
    at_coast = padded.hand_speed_m_s * padded.coast_s
    assert pd.desired_tip(at_coast, (1.0, 0.2), (1.0, 0.2))[1] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="lateral_match_share"):
        TouchdownConfig(lateral_match_share=1.5)


def test_a_hand_landing_after_the_first_is_never_driven_faster_than_the_body():
    """Once one hand is on the wall the first has begun to brake the body: the other's desired
    speed toward the wall stays at most the body's at its wrist, where it would otherwise follow
    the plan's profile from wherever it is (``trailing_reach_out``)."""
    plan = plan_approach(1.0716, TouchdownConfig(hand_speed_m_s=0.9))
    g_c = plan.hand_speed_m_s * plan.coast_s
    braked = (0.7, 0.0)  # the body's speed at this wrist, the first hand on the wall
    for reach_out, expected in ((False, 0.7), (True, math.sqrt(0.9**2 + 2 * plan.decel_m_s2 * 0.03))):
        td = TouchdownControl(INERTIA, plan, trailing_reach_out=reach_out)
        td.reset()
        assert td.desired_tip(g_c + 0.03, braked, braked)[0] == pytest.approx(0.7)  # alone: with the body
        td.detect(0.05, {"left": 20.0, "right": 0.0})
        assert td.desired_tip(g_c + 0.03, braked, braked)[0] == pytest.approx(expected)
    assert expected > 0.7
    with pytest.raises(ValueError, match="trailing_reach_out"):
        TouchdownConfig(trailing_reach_out="yes")  # type: ignore[arg-type]


def test_the_servo_scales_a_relative_error_by_the_relative_mass_and_the_plan_s_by_the_absolute():
    """Tracking the body's velocity at the wrist, the servo's error is a velocity relative to
    the torso, which the arm's torques change through the lighter relative mass; on the plan's
    profile (the match zone and the coast) its target is absolute, and it keeps the absolute
    mass. The force is the mass times K times the error."""
    plan = plan_approach(1.0716, CFG)
    g_c = plan.hand_speed_m_s * plan.coast_s
    relative = {a: ((3.0, 0.5), (0.5, 1.0)) for a in ("left", "right")}
    td = TouchdownControl(INERTIA, plan, relative_tip_inertia_kg=relative)
    td.reset()
    k = td.servo_rate_per_s
    body, tip = (1.0716, 0.0), (1.0, 0.0)  # the hand 0.0716 m/s slower than the body
    far = td.force("left", g_c + plan.match_distance_m + 0.1, body, tip)
    assert far == pytest.approx((3.0 * k * 0.0716, 0.5 * k * 0.0716))
    near = td.force("left", g_c + 0.5 * plan.match_distance_m, body, tip)
    vx, _, ax, _ = td.desired_tip(g_c + 0.5 * plan.match_distance_m, body, tip)
    assert near == pytest.approx((4.0 * (ax + k * (vx - 1.0)), 0.0))
    # without a relative model, the absolute mass throughout
    plain = _td(plan)
    assert plain.force("left", g_c + plan.match_distance_m + 0.1, body, tip) == pytest.approx((4.0 * k * 0.0716, 0.0))
