"""The report's prose: the engineering choices and the paper's inconsistencies, with reasons.

Numbers that come from a run are ``str.format`` fields (``{s_max_m}``, ``{touchdown_n}``),
filled from the run the report shows; the rest are the paper's or measured once and named so.
"""

from __future__ import annotations

ENGINEERING_CHOICES: tuple[tuple[str, str], ...] = (
    (
        "Synthetic reference human (arm model with reflex hand-over from a stiffening spring to growing damping "
        "plus a yield force; hands and forearms, 3.7 kg, caught on the rail)",
        "The paper's raw data are not public. A model that is not the expected model makes identification a real "
        "test. The caught mass is what makes the torso's deceleration peak exceed f_max/m, as in the paper's human "
        "(-3.238 against -3.09 m/s^2).",
    ),
    (
        "Contact onset by back-extrapolating a quadratic fitted to the force ramp",
        "A bare threshold is late by threshold/slope and moves with the noise. "
        "The tests hold it within 1 ms on noisy synthetic trials.",
    ),
    (
        "Stop thresholds raised to 4 x the filtered noise and reported",
        "0.01 N lies below a 0.3 N sensor's noise floor.",
    ),
    (
        "Refined fit: Nelder-Mead on the Gamma parts plus the curve errors, with c_ts tied by continuity (eq. 10), "
        "four starts in t_s",
        "It keeps the paper's continuous force. The objective has separate basins in t_s.",
    ),
    (
        "Paper scaling: k = 22.5 m v0, t_s interpolated log-log through the printed values, c_ts by continuity, "
        "s_c keeps the reference fit's s_c/(m w^2)",
        "This reproduces every printed k exactly and every c_ts within {c_diff_hi:.1f} %. The printed S_c fit no unit.",
    ),
    (
        "Travel-limited scaling: time compression of the same model where its travel exceeds 0.9 s_max",
        "It keeps the human-like shape exactly. The cost is a peak force 1/alpha times higher.",
    ),
    (
        "Arm lengths 0.34 / 0.33 / 0.08 m, elbows bent 50 deg at contact, limit 150 deg",
        "This gives s_max = {s_max_m:.3f} m computed from the geometry. Shorter arms would start 21 deg from straight.",
    ),
    (
        "Compliant palms and a touchdown with the body (the default): the hands meet the wall at "
        "{touchdown_speed:.2f} m/s, the body's own speed up to the pads' landing speed",
        "Each hand tip carries a 30 mm pad, 1.5 N/mm at first touch and stiffening toward its travel, with "
        "Hunt-Crossley damping; the pad's surface meets the wall through the IMPACT law. The pads stop a hand's "
        "own apparent mass ({tip_mass:.1f} kg) over tens of milliseconds, which the control loop sees, where a "
        "rigid hand stops within a fraction of a millisecond (about 5 kN per m/s per hand). Above the pads' "
        "landing speed the hands are drawn back to it over the last centimetres. Contact is detected from each "
        "hand's force pad; the expected model starts there. Touchdown peak on B.1: {touchdown_n:.1f} N, "
        "{touchdown_ratio:.2f} x the expected peak (caught at contact instead: {touchdown_catch_n:.1f} N).",
    ),
    (
        "Where the hands are drawn back, the plan is bounded by the drives and the reach",
        "Rigid hands, or arrivals above the pads' landing speed: the draw-back drives the arms' fold, so the "
        "deceleration is at most half of what the drives' torque-speed envelope leaves at the catch's folding "
        "rate, and the fold at most what the arm can reach out. Where the fold does not fit, the touchdown speed "
        "is raised (a harder touchdown, and the run says so); where the elbows would fold beyond their no-load "
        "speed there is no draw-back at all.",
    ),
    (
        "The torso's velocity, or the centre of mass's, for the force and velocity mapping",
        "Hands that land with the body leave the torso at the body's speed, so the mapping follows the torso, "
        "which is what the human's features are measured on. Hands drawn back to under half the body's speed "
        "(rigid hands) pass the arms' momentum to the torso, which then meets the wall 9 % faster than the body; "
        "the mapping then follows the centre of mass, which carries the expected point-mass model's momentum.",
    ),
    (
        "Drives with limits: peak torque and a torque-speed envelope; the robot-arm set from the Unitree H1-2's "
        "published arm joint peak torques (about 120 N m), the human set from adult maximal isometric torques "
        "(elbow 70, shoulder 85 N m)",
        "The no-load speeds (20 and 17 rad/s) are assumptions: neither source gives them. The controller shares "
        "J^T F out within the envelope, the normal force first, the tangential part scaled by the largest factor "
        "that fits; nothing integrates, so nothing winds up. MuJoCo's ctrlrange clamps the peak torque again.",
    ),
    (
        "A bounce is a hand tip more than 0.1 mm (the IMPACT damping depth) out of the wall after it touched, while "
        "the robot still approaches",
        "A tip still in the wall whose damped law gives no force (receding slowly) has not left it. The check is "
        "made at every physics step.",
    ),
    (
        "Passive wrist 150 N m/rad, relaxed in the contact pose",
        "At 30 N m/rad the 0.08 m hand strut buckles at k / L = 375 N per hand. A spring preloaded at contact "
        "would push the tip along the wall from the first instant.",
    ),
    (
        "ADAMS contact friction, v_s = 3e-3 m/s, v_d = 2.5 v_s",
        "The coefficient passes through zero slip with a slope, as ADAMS documents it. The stiction-speed study "
        "below shows a smaller v_s holding the hands with less creep; its stiff slope is integrated implicitly.",
    ),
    (
        "Physics step 1e-4 s: the contact law's IMPACT damping (trapezoidal) and friction slope (backward Euler) "
        "integrated implicitly by MuJoCo's implicitfast, through actuators at the hand tips",
        "Explicit Euler needed 1e-5 s. The forces are recorded at the step's own Jacobian, as the integrator "
        "applied them. The convergence table measures the default step against a converged explicit reference.",
    ),
    (
        "Damping law c(t) v in the damping phase",
        "It equals the model's force when the robot follows the model, keeps braking a lagging robot, "
        "and is zero at rest.",
    ),
    (
        "Velocity mapping with the paper's gains, positional form, output clamped",
        "No wind-up. Caught at contact the robot carries less momentum than the model's point mass (its hands "
        "and forearms start at rest); a loop from contact would cut the human-like peak force.",
    ),
    (
        "Task-space hand hold (4000 N/m, 60 N s/m)",
        "It supplies the folding arm's inertial forces. Without it the hands are pulled off the wall.",
    ),
    (
        "Hands led toward the drift: the reach-out pose puts the hands' midpoint (v_y/v_x) d_x0 to the side, "
        "where the centre of mass would meet the wall",
        "The wall's force then stops a sideways arrival through the centre of mass and the hands share the load. "
        "Straight ahead, the drift side's hand must cancel the friction's moment alone, up to |v_y|/v_x = d_y/d_x0 "
        "(about 0.32 on the built-in robot; exact, from the angular momentum about that hand); B.4 then ended "
        "turned 40 deg.",
    ),
    (
        "Tangential k_f = v_y/v_x, capped by mu and by the moment the split can cancel with the hands' actual "
        "levers; attitude feedforward",
        "v_y and v_x then stop together (eq. 16); the cap is the physical origin of the paper's '30 % of v_x' "
        "for hands straight ahead.",
    ),
    (
        "Tangential force per hand in proportion to its normal load; each hand keeps at least 2 % of the load and "
        "5 N (half a smaller load)",
        "With an even split the lightly loaded hand exceeded its friction and slid. An unloaded hand lifts off and "
        "re-touches with an impact; as the push fades at the end a share alone goes to nothing.",
    ),
    (
        "At rest the drives brake the arms' swing (20 N m s/rad), not their length",
        "With the push gone nothing else stops the torso turning one way while the arms turn the other; a brake "
        "on the arms' length would hold them against the hand hold and the pads' spring-back would drift the body "
        "off the wall.",
    ),
    (
        "A catch start stops the hands along the wall too; from free flight they keep the body's sideways speed "
        "until friction stops them. The tangential hand hold is a damper, not a spring",
        "A spring to the first contact point pushed the wall the wrong way once a hand had crept a few mm "
        "and B.4 then stopped with v_y left over.",
    ),
    (
        "Velocity mapping started at the expected model's force peak, against the model's velocity profile scaled "
        "to the robot's speed there",
        "The peak force stays the model's at every speed; the scaled profile reaches zero with the model, so a "
        "robot that lags is still braked.",
    ),
)

PAPER_NOTES: tuple[tuple[str, str], ...] = (
    (
        "Eq. 25 (Gamma_t) prints a fraction that shrinks when the robot is slower",
        "We use its reciprocal, the only reading that reproduces Table IV: the printed features give "
        "{gamma_expected:.3f} and {gamma_robot:.3f} against the printed 1.034 and 1.016.",
    ),
    (
        "The stabilization time's force rule (0.01 N) is never met by a damper",
        "Force rule or speed rule (0.01 m/s); the printed 0.924 s of the expected model matches the speed rule.",
    ),
    (
        "Eq. 11 prints t, not t - t_s",
        "We write it with (t - t_s) to match the damping law; with continuity the two differ by a constant.",
    ),
    (
        "The S_c columns of Tables V-VII fit eq. 11 in no unit, and Tables V and VI disagree at 80 kg / 2 m/s",
        "We compute our s_c and print the paper's beside it.",
    ),
    (
        "The printed c_ts values are continuity at one millisecond before t_s",
        "We use continuity at t_s; the difference is {c_diff_lo:.1f}-{c_diff_hi:.1f} %.",
    ),
    (
        "The paper's scaling asks for more travel at 2.0 and 3.5 m/s than the arm has",
        "Its printed models travel {travel_20:.2f} m (2.0 m/s) and {travel_35:.2f} m (3.5 m/s), beyond the "
        "arm's {s_max_m:.3f} m, so those cases fail with the paper's numbers. "
        "The travel-limited scaling "
        "is our answer.",
    ),
)
