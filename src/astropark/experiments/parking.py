"""One robot parking against its human and expected model: :func:`run_parking`.

Given a :class:`~astropark.config.ParkingConfig`, it loads the human (``expected.*``), builds
the robot (``robot.*``, ``scenario.*``, ``physics.*``), takes the expected model the human and
the scaling give for the scenario, simulates under the controller (``controller.*``,
``contact.*``, ``sensing.*``), and scores both the expected model and the robot against the
human with Gamma.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from ..config import ParkingConfig, PhysicsConfig
from ..constants import ACTUATED_JOINTS, ARMS
from ..control import ArmKinematics, build_controller
from ..control.torque_limits import JointLimits
from ..control.touchdown import TouchdownControl, build_touchdown
from ..errors import FeatureError, ParameterError, UnstableStepError
from ..expected.model import ExpectedModelParams, simulate
from ..expected.provenance import at_human_case, expected_model_for, fitted_model, load_human
from ..expected.scaling import travel_m
from ..metrics.actuation import ActuationSummary, TouchdownSummary, touchdown_window_s
from ..metrics.failure import Failure, FailureKind, bounced, did_not_stop, hand_left_wall, not_settled
from ..metrics.lateral import lateral_bound_ratio
from ..metrics.quality import Check, quality_checks
from ..metrics.score import ParkingScore, score
from ..metrics.summary import RunSummary
from ..simulation import Robot, Simulator, Trajectory, build_robot_for
from ..simulation.contact import explicit_step_limit_s
from ..simulation.contact_spatial import GraspLimits
from ..simulation.delays import whole_ticks
from ..simulation.grasp import GripSettings
from ..simulation.hand_contact import BOUNCE_CLEARANCE_M
from ..trials.features import Features, StopThresholds, extract_features
from ..trials.preprocess import PreparedTrial, prepare_trial
from ..trials.record import ParkingRecord


@dataclass(frozen=True, eq=False)
class ParkingResult:
    """Everything one parking produced.

    Attributes:
        config: the run's configuration.
        human: the prepared human trial the run is judged against.
        expected_model: the expected model the robot followed.
        expected: the expected model's parking, sampled.
        simulation: the simulator's trajectory (numpy table and failure).
        robot: the robot's parking as a record (total normal force, torso x).
        robot_score, expected_score: Gamma of each against the human.
        summary: the run's numbers (:class:`~astropark.metrics.RunSummary`).
    """

    config: ParkingConfig
    human: PreparedTrial
    expected_model: ExpectedModelParams
    expected: ParkingRecord
    simulation: Trajectory
    robot: ParkingRecord
    robot_score: ParkingScore
    expected_score: ParkingScore
    summary: RunSummary

    @property
    def trajectory(self) -> pd.DataFrame:
        """The robot's trajectory, one row per control tick (SI units in the column names)."""
        return self.simulation.to_dataframe()

    def quality_checks(self) -> tuple[Check, ...]:
        """The quality bar for this run."""
        return quality_checks(self.summary)

    def to_json_dict(self) -> dict[str, object]:
        """What ``summary.json`` holds: the resolved configuration, the numbers, the model."""
        return {
            "config": self.config.to_dict(),
            "config_hash": self.config.hash,
            **self.summary.to_json_dict(),
            "expected_parameters": self.expected_model.to_json_dict(),
            "wall_x_m": float(self.simulation.meta.get("wall_x_m", 0.0)),
        }


def run_parking(
    config: ParkingConfig | None = None,
    *,
    progress: Callable[[float, float], None] | None = None,
    partial_record: bool = False,
) -> ParkingResult:
    """Simulate one parking and score it (see the module docstring).

    Args:
        config: the run (default: study B.1 with the built-in robot and reference human).
        progress: called now and then with the simulated time and the time the run will end
            (an estimate until the first contact), s.
        partial_record: accept a ``scenario.duration_s`` that ends before the expected model
            stops (to look at the touchdown alone, or in a sweep that fixes the duration); the
            run then fails "did not stop", its detail naming the record and t_d.

    Raises:
        PhysicsError: the simulation diverged.
        ParameterError: ``scenario.duration_s`` is too short to judge the parking (unless
            ``partial_record``); the message gives the duration to use.
    """
    run = prepare_parking(config, partial_record=partial_record)
    return run.score(run.simulator.run(run.duration_s, progress=progress))


@dataclass(frozen=True, eq=False)
class PreparedParking:
    """A parking ready to simulate: its simulator, the human and expected model it is judged
    against, and its record's length. :func:`run_parking` is ``prepare_parking(cfg)`` then
    ``score(simulator.run(duration_s))``; a stepping front end (the Gymnasium environment)
    drives ``simulator.reset``/``step`` itself and scores the trajectory the same way.

    Attributes:
        config: the run's configuration.
        simulator: the robot, its controller and the loop.
        human: the prepared human trial.
        params: the expected model the robot follows.
        duration_s: the record's length after the first contact, s.
        expected_t_d_s: the expected model's stabilization time, s.
        expected_peak_force_n: the expected model's peak contact force, N.
    """

    config: ParkingConfig
    simulator: Simulator
    human: PreparedTrial
    params: ExpectedModelParams
    duration_s: float
    expected_t_d_s: float
    expected_peak_force_n: float

    def score(self, traj: Trajectory) -> ParkingResult:
        """The run's result from its trajectory: failures, features, Gamma, the summary."""
        return _score(self, traj)


def prepare_parking(config: ParkingConfig | None = None, *, partial_record: bool = False) -> PreparedParking:
    """Build a parking's simulator and check its record's length and physics step before any
    simulation (see :func:`run_parking` for ``partial_record`` and the errors)."""
    cfg = config or ParkingConfig()
    human = load_human(cfg.expected)
    sim, params = build_simulator(cfg, human)
    probe = expected_probe(params, human.thresholds)
    duration_s, t_d = record_duration_s(
        cfg.scenario.duration_s, params, human.thresholds, partial_record=partial_record, probe=probe
    )
    if cfg.scenario.duration_s is None:
        duration_s = max(duration_s, grip_record_s(cfg, sim.robot))
    if cfg.physics.mode == "reference":
        check_explicit_step(cfg, sim.robot, probe.peak_force_n)
    return PreparedParking(cfg, sim, human, params, duration_s, t_d, probe.peak_force_n)


def _score(run: PreparedParking, traj: Trajectory) -> ParkingResult:
    cfg, human, params, duration_s, t_d_expected = run.config, run.human, run.params, run.duration_s, run.expected_t_d_s
    sc = cfg.scenario
    robot = run.simulator.robot
    th = human.thresholds
    expected = simulate(params, duration_s=max(duration_s, 1.5))
    exp_features = extract_features(expected, th)
    robot_rec = traj.to_record()
    final_gap = float(max(traj.column("gap_left_m")[-1], traj.column("gap_right_m")[-1]))
    bounce = traj.meta.get("bounce")
    # a bounce comes first: what follows it (the torso at the wall, no stop) is its consequence
    failure = (_bounce(traj, *bounce) if bounce else None) or traj.failure or hand_left_wall(final_gap)  # type: ignore[misc]
    try:
        rf = extract_features(robot_rec, th)
    except FeatureError:  # no force in the record's control ticks: the contact was too brief
        failure = failure or Failure(
            FailureKind.NO_CONTACT, "no hand force was recorded at a control tick (the contact was too brief)"
        )
        rf = Features.undefined(th)
    # Gamma against the human compares like with like: the robot's signals pass through the same
    # cleaning as the human's (force and position filtered, velocity and acceleration from
    # them), as `astropark evaluate` does with the run folder's robot_trial.csv; the cleaned
    # features are kept beside the raw ones. The quality bar compares the raw features with the
    # expected model's, both noise-free simulations. A failed run scores +inf whatever its
    # record; it is not filtered (it may be too short for the filter).
    cleaned = robot_rec if failure is not None else prepare_trial(traj.to_trial(), check_consistency=False).record
    cleaned_features = rf if failure is not None else extract_features(cleaned, th)
    final = {
        k: float(traj.column(f"torso_{k}")[-1])
        for k in ("vx_m_s", "vy_m_s", "yaw_rad", "omega_rad_s", "vz_m_s", "roll_rad", "pitch_rad")
    }
    robot_score = score(
        cleaned,
        human.record,
        human_features=human.features,
        robot_features=cleaned_features,
        s_max_m=robot.s_max_m,
        failure=failure,
    )
    if robot_score.failure is not None and robot_score.failure.kind is FailureKind.DID_NOT_STOP:
        failure = did_not_stop(duration_s, t_d_expected)
        robot_score = score(cleaned, human.record, human_features=human.features, failure=failure)
    if robot_score.failure is None:  # it stopped its approach; did it come to rest, square?
        unsettled = not_settled(
            final["vx_m_s"],
            final["vy_m_s"],
            math.degrees(final["yaw_rad"]),
            final_vz_m_s=final["vz_m_s"],
            final_roll_deg=math.degrees(final["roll_rad"]),
            final_pitch_deg=math.degrees(final["pitch_rad"]),
        )
        if unsettled is not None:
            failure = unsettled
            robot_score = score(cleaned, human.record, human_features=human.features, failure=failure)
    failure = robot_score.failure
    expected_score = score(expected, human.record, human_features=human.features, s_max_m=robot.s_max_m)
    # like for like at any mass and speed: the robot against the model it was asked to follow
    # (undefined, nan, when the model itself does not stop within the record)
    gamma_vs_expected = math.nan
    if exp_features.stopped:
        gamma_vs_expected = score(
            robot_rec,
            expected,
            human_features=exp_features,
            robot_features=rf,
            thresholds=th,
            s_max_m=robot.s_max_m,
            failure=failure,
        ).gamma
    plan = robot.approach_plan.to_json_dict() if sc.start == "approach" and robot.approach_plan else {}
    touchdown = _touchdown_summary(traj, params, plan)
    k = traj.contact_row
    summary = RunSummary(
        human=human.features,
        expected=exp_features,
        robot=rf,
        gamma=robot_score.gamma,
        expected_gamma=expected_score.gamma,
        gamma_vs_expected=gamma_vs_expected,
        failure=failure,
        touchdown_peak_force_n=touchdown.peak_force_n,
        final_yaw_deg=math.degrees(final["yaw_rad"]),
        final_vx_m_s=final["vx_m_s"],
        final_vy_m_s=final["vy_m_s"],
        final_yaw_rate_rad_s=final["omega_rad_s"],
        final_vz_m_s=final["vz_m_s"],
        final_roll_deg=math.degrees(final["roll_rad"]),
        final_pitch_deg=math.degrees(final["pitch_rad"]),
        braking_energy_j=robot.braking_energy_j,
        arrival_energy_j=0.5 * sc.mass_kg * (sc.v_x_m_s**2 + sc.v_y_m_s**2 + sc.v_z_m_s**2),
        hand_slip_m=_hand_slip_m(traj),
        final_gap_m=final_gap,
        mean_normal_force_left_n=float(traj.column("fn_left_n")[k:].mean()),
        mean_normal_force_right_n=float(traj.column("fn_right_n")[k:].mean()),
        s_max_m=robot.s_max_m,
        expected_travel_m=travel_m(params),
        v_y_m_s=sc.v_y_m_s,
        at_human_case=at_human_case(sc, fitted_model(human, cfg.expected.identification)),
        touchdown=touchdown,
        actuation=_actuation_summary(traj),
        gamma_two_sided=robot_score.gamma_two_sided if failure is None else math.inf,
        lateral_bound_ratio=lateral_bound_ratio(
            *robot.hand_lever_m,
            robot.lateral_room_m,
            cfg.touchdown.lateral_lead_share if cfg.scenario.start == "approach" else 0.0,
        ),
        lateral_lead_m=robot.lateral_lead_m if cfg.scenario.start == "approach" else 0.0,
        v_x_m_s=sc.v_x_m_s,
        robot_cleaned=cleaned_features,
        allocation=cfg.controller.allocation,
        grasp=traj.meta.get("grasp"),  # type: ignore[arg-type]
    )
    return ParkingResult(cfg, human, params, expected, traj, robot_rec, robot_score, expected_score, summary)


#: The shortest record the default duration gives, s (the paper's B.1 record).
MIN_DURATION_S = 1.2
#: Time the model needs: t_d times this, plus :data:`DURATION_MARGIN_S`.
DURATION_FACTOR = 1.25
DURATION_MARGIN_S = 0.2
#: An explicit duration must reach this far past the expected model's t_d, s.
MIN_SETTLE_S = 0.1
#: How long the expected model is simulated to find its t_d, s.
_PROBE_S = 8.0


def grip_record_s(cfg: ParkingConfig, robot: Robot) -> float:
    """The record a gripped vertical stop needs after contact, s (0 without a grip or a drift
    out of the plane).

    No force at the rail has a moment about its axis, so the body's angular momentum about the
    rail, H = m (d |v_z| + d^2 |omega_pitch|), is taken out only by the grips' torsion, at most
    mu_s 2 G R per hand once the push is gone; d is bounded by the arm's length. The stop cannot
    come before H / (2 mu_s 2 G R); the record runs twice that plus :data:`GRIP_SETTLE_S` (B.1
    with v_z 0.3 m/s: a floor of 1.6 s, a record of 3.8 s; the run stops its drift at 1.3 s).
    """
    c, sc = cfg.controller, cfg.scenario
    if c.grasp != "grip" or not robot.spatial or c.grip_force_n <= 0.0:
        return 0.0
    g = robot.geometry
    d = g.upper_arm_m + g.forearm_m + g.hand_m
    h = sc.mass_kg * d * (abs(sc.v_z_m_s) + d * abs(sc.pitch_rate_rad_s))
    if h <= 0.0:
        return 0.0
    torsion = 2.0 * GraspLimits(c.grip_force_n, cfg.contact.mu_s, 0.5 * sc.rail_diameter_m).torsion_n_m(0.0)
    return 2.0 * h / torsion + GRIP_SETTLE_S


#: What a gripped record runs past twice its torsion-limited floor, s (the arms settle).
GRIP_SETTLE_S = 0.5


def expected_probe(params: ExpectedModelParams, thresholds: StopThresholds) -> Features:
    """The expected model's features over a record long enough to see it stop (8 s)."""
    return extract_features(simulate(params, duration_s=_PROBE_S), thresholds)


def record_duration_s(
    duration_s: float | None,
    params: ExpectedModelParams,
    thresholds: StopThresholds,
    *,
    partial_record: bool = False,
    probe: Features | None = None,
) -> tuple[float, float]:
    """The record's length after the first contact, s: ``duration_s`` if set, else what the
    expected model needs (``max(1.2, 1.25 t_d + 0.2)``); and the expected model's t_d, s.

    Raises:
        ParameterError: ``duration_s`` ends before the expected model could stop (t_d + 0.1 s;
            unless ``partial_record``), or the expected model does not stop at all; the message
            gives the duration to use.
    """
    probe = probe or expected_probe(params, thresholds)
    if not probe.stopped:
        raise ParameterError(
            f"the expected model does not stop within {_PROBE_S:g} s of contact (m {params.mass_kg:g} kg, "
            f"v0 {params.v0_m_s:g} m/s); no record can judge this parking"
        )
    t_d = probe.stabilization_time_s
    auto = max(MIN_DURATION_S, DURATION_FACTOR * t_d + DURATION_MARGIN_S)
    if duration_s is None:
        return auto, t_d
    if duration_s < t_d + MIN_SETTLE_S and not partial_record:
        raise ParameterError(
            f"scenario.duration_s = {duration_s:g} s ends before the expected model stops (t_d = {t_d:.3f} s "
            f"after contact): use at least {t_d + MIN_SETTLE_S:.2f} s, or leave it unset for {auto:.2f} s"
        )
    return float(duration_s), t_d


def check_explicit_step(cfg: ParkingConfig, robot: Robot, force_n: float) -> None:
    """Refuse a ``physics.mode = "reference"`` step beyond the explicit contact law's stability
    limit on the robot's lightest hand pressed with ``force_n`` (the expected peak), naming
    the step to use."""
    model = robot.model
    hand_kg = min(float(model.body_mass[model.site_bodyid[robot.ids[f"hand_tip_{a}"]]]) for a in ARMS)
    limit = explicit_step_limit_s(hand_kg, force_n, cfg.contact)
    step, default = cfg.physics.step_s, PhysicsConfig.reference().step_s
    if step > limit:
        raise UnstableStepError(
            f"physics.timestep_s = {step:g} s is beyond the stability limit of the explicit contact law "
            f"(physics.mode = 'reference') on the robot's hands: {limit:.2g} s for a {hand_kg:.3g} kg hand "
            f"at {force_n:.0f} N; use at most {limit:.2g} s, or leave it unset for {default:g} s"
        )


def build_simulator(
    config: ParkingConfig,
    human: PreparedTrial | None = None,
    *,
    on_step: Callable[[Any], None] | None = None,
) -> tuple[Simulator, ExpectedModelParams]:
    """The robot, its controller and the simulator of a run, and the expected model it follows.

    Args:
        config: the run.
        human: the prepared human (default: loaded from ``config.expected``).
        on_step: called with the MuJoCo state after every physics step.
    """
    cfg, sc = config, config.scenario
    human = human or load_human(cfg.expected)
    robot = build_robot_for(cfg)
    params = expected_model_for(sc, cfg.expected, human, s_max_m=robot.s_max_m, push_capacity_n=robot.push_capacity_n)
    g = robot.geometry
    c = cfg.controller
    # the controller's own model of the robot, wrong by the configured fractions
    believed = params.with_mass(params.mass_kg * (1.0 + c.mass_error)) if c.mass_error else params
    stretch = 1.0 + c.length_error
    ctrl = build_controller(
        cfg.controller,
        believed,
        ArmKinematics(g.upper_arm_m * stretch, g.forearm_m * stretch, g.hand_m * stretch, g.shoulder_y_m),
        touchdown=_touchdown_for(cfg, robot),
        limits=_limits_for(cfg, robot),
        com_velocity=follows_centre_of_mass(cfg, robot),
        palm=robot.palm,
        mu_s=cfg.contact.mu_s,
        latency_s=loop_latency_s(cfg) if c.latency_s is None else c.latency_s,
        spatial=robot.spatial,
        aim_at_rail=cfg.touchdown.aim_at_rail,
    )
    sim = Simulator(
        robot,
        ctrl,
        contact=cfg.contact,
        control_period_s=cfg.controller.control_period_s,
        sensing=cfg.sensing,
        actuation_delay_s=cfg.actuators.delay_s,
        on_step=on_step,
        grip=(
            GripSettings(
                grip_force_n=cfg.controller.grip_force_n,
                close_s=cfg.controller.grip_close_s,
                stiffness_n_m_per_rad=cfg.controller.grip_stiffness_n_m_per_rad,
                damping_n_m_s_per_rad=cfg.controller.grip_damping_n_m_s_per_rad,
                mu_s=cfg.contact.mu_s,
                rail_radius_m=0.5 * cfg.scenario.rail_diameter_m,
                pull_stiffness_n_per_m=cfg.controller.grip_pull_stiffness_n_per_m,
                pull_damping_n_s_per_m=cfg.controller.grip_pull_damping_n_s_per_m,
                release_m=cfg.controller.grip_release_m,
            )
            if cfg.controller.grasp == "grip"
            else None
        ),
    )
    return sim, params


def follows_centre_of_mass(cfg: ParkingConfig, robot: Robot) -> bool:
    """Whether the force and velocity mapping follow the centre of mass (else the torso):
    ``controller.velocity_feedback``, and for ``auto`` the centre of mass only from free
    flight with hands drawn back to under half the body's speed. Such a draw-back passes the
    arms' momentum to the torso before contact (rigid hands at 0.02 m/s: the torso meets the
    wall 9 % faster than the body), and the torso's speed would ask for a force the body's
    momentum does not need. Hands that land with the body, or nearly, leave the torso at the
    body's speed, and following it ends the parking when the torso, as the human's, stops."""
    fb = cfg.controller.velocity_feedback
    if fb != "auto":
        return fb == "com"
    plan = robot.approach_plan
    return cfg.scenario.start == "approach" and plan is not None and plan.hand_speed_m_s < 0.5 * plan.v_x_m_s


def _touchdown_for(cfg: ParkingConfig, robot: Robot) -> TouchdownControl | None:
    """The approach servo and contact detection for a run from free flight (else None)."""
    if cfg.scenario.start != "approach":
        return None
    scale = 1.0 + cfg.controller.mass_error  # the controller's belief of the arms' apparent masses

    def believed(masses: dict[str, np.ndarray]) -> dict[str, tuple[tuple[float, ...], ...]]:
        return {a: tuple(tuple(scale * float(x) for x in row) for row in masses[a]) for a in ARMS}

    assert robot.approach_plan is not None
    c = cfg.controller
    return build_touchdown(
        cfg.touchdown,
        believed(robot.tip_inertia_kg),  # type: ignore[arg-type]
        robot.approach_plan,
        relative_tip_inertia_kg=believed(robot.relative_tip_inertia_kg) if robot.relative_tip_inertia_kg else None,  # type: ignore[arg-type]
        latency_s=loop_latency_s(cfg) if c.latency_s is None else c.latency_s,
        control_period_s=c.control_period_s,
        match_latency_s=c.attitude_latency_s,
    )


def loop_latency_s(cfg: ParkingConfig) -> float:
    """The loop's delay as the simulator applies it: the sensing and the actuation delays, each
    rounded down to whole control periods, s."""
    period = cfg.controller.control_period_s
    return sum(whole_ticks(d, period) * period for d in (cfg.sensing.delay_s, cfg.actuators.delay_s))


def _limits_for(cfg: ParkingConfig, robot: Robot) -> dict[str, JointLimits] | None:
    """The drives' limits as the controller knows them (None: unlimited)."""
    if not cfg.actuators.limited:
        return None
    tq, sp = robot.torque_limits_n_m, robot.speed_limits_rad_s
    return {
        a: JointLimits((tq[f"shoulder_{a}"], tq[f"elbow_{a}"]), (sp[f"shoulder_{a}"], sp[f"elbow_{a}"])) for a in ARMS
    }


def _bounce(traj: Trajectory, arm: str, time_s: float) -> Failure:
    """The bounce of ``arm`` at ``time_s``, with how long the hand stayed off the wall (its tip
    more than the bounce clearance out of it), how far it lifted, and whether it landed again."""
    t, gap = traj.column("time_s"), traj.column(f"gap_{arm}_m")
    after = t >= time_s - 1e-9
    off = gap[after] > BOUNCE_CLEARANCE_M
    if not off.any():
        return bounced(arm, time_s)
    back = np.flatnonzero(~off[np.argmax(off) :])
    end = np.argmax(off) + (back[0] if back.size else off.size)
    span = slice(int(np.argmax(off)), int(end))
    times = t[after]
    landed = bool(back.size)
    off_s = float((times[end] if landed else times[-1]) - times[span.start])
    return bounced(arm, time_s, off_s=off_s, max_gap_m=float(gap[after][span].max()), landed_again=landed)


def _hand_slip_m(traj: Trajectory) -> float:
    """Largest travel of a hand tip along the wall from that hand's own first touch on, m.

    A hand that lands after the other is still in flight until it touches: its travel before
    then is the approach's, not a slip. A hand that never touches does not slip (its failure
    is the run's verdict)."""
    return max(hand_slip_along_wall_m(traj.column(f"tip_y_{a}_m"), traj.column(f"fn_{a}_n")) for a in ARMS)


def hand_slip_along_wall_m(tip_y_m: np.ndarray, normal_force_n: np.ndarray) -> float:
    """Travel (peak to peak) of one hand tip along the wall, ``tip_y_m``, from the first row
    where its normal force ``normal_force_n`` is positive on, m (0 if it never is)."""
    touched = np.flatnonzero(np.asarray(normal_force_n) > 0.0)
    return float(np.ptp(np.asarray(tip_y_m)[touched[0] :])) if touched.size else 0.0


def _touchdown_summary(traj: Trajectory, params: ExpectedModelParams, plan: dict[str, float | str]) -> TouchdownSummary:
    meta = traj.meta
    t = traj.column("time_s")
    t_c = float(meta.get("first_contact_time_s", 0.0))
    window = touchdown_window_s(params.t_s_s)
    period = float(meta.get("control_period_s", 0.0))
    # each row holds the largest force of the control period ending at it, at the physics step
    rows = (t > t_c) & (t - period < t_c + window) if math.isfinite(t_c) else np.zeros_like(t, dtype=bool)
    peak = float(np.max(traj.column("fn_max_in_period_n")[rows], initial=0.0))
    return TouchdownSummary(
        start=str(meta.get("start", "catch")),
        first_contact_time_s=t_c,
        contact_time_s=dict(meta.get("contact_time_s", {})),  # type: ignore[arg-type]
        detected_contact_time_s=dict(meta.get("detected_contact_time_s", {})),  # type: ignore[arg-type]
        window_s=window,
        peak_force_n=peak,
        bounced=bool(meta.get("bounce")),
        plan=plan,
    )


def _actuation_summary(traj: Trajectory) -> ActuationSummary:
    joints = [f"{j}_{a}" for a in ARMS for j in ACTUATED_JOINTS]
    first = traj.meta.get("first_contact_time_s")
    t = traj.column("time_s")
    contact = t >= float(first) if isinstance(first, (int, float)) else np.ones(t.shape, dtype=bool)
    return ActuationSummary.from_log(
        traj.column("time_s"),
        {j: traj.column(f"tau_{j}_n_m") for j in joints},
        {j: traj.column(f"qd_{j}_rad_s") for j in joints},
        traj.column("torque_limited"),
        traj.meta.get("torque_limits_n_m", {}),  # type: ignore[arg-type]
        traj.meta.get("speed_limits_rad_s", {}),  # type: ignore[arg-type]
        traj.column("attitude_limited")[contact],
    )
