"""One robot parking against the human and its expected model (the paper's study B.1 by default).

:func:`run_parking` builds the robot for a scenario, the expected model (the refined fit of
the reference human trial at the reference mass and speed; the paper scaling elsewhere),
simulates, and scores both the expected model and the robot against the human with Gamma.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .controller import (
    ArmKinematics,
    AttitudeControl,
    HandHold,
    NormalForceMap,
    ParkingController,
    TangentialControl,
    VelocityMapping,
)
from .constants import PAPER_HUMAN_MASS_KG, PAPER_HUMAN_V0_M_S
from .contact import ContactParams
from .errors import require_positive, require_whole_multiple
from .expected_model import ExpectedModelParams, simulate
from .features import Features, extract_features
from .identification import fit_expected_model
from .preprocess import PreparedTrial, prepare_trial
from .record import ParkingRecord
from .reference import reference_trial
from .robot import RobotConfig, build_robot
from .errors import ParameterError
from .scaling import TRAVEL_TARGET_FRACTION, limit_travel, paper_table_params, scale_paper
from .score import ParkingScore, score
from .simulation import SensorNoise, Simulator, Trajectory


@dataclass(frozen=True)
class Scenario:
    """A parking to simulate (SI units).

    Attributes:
        mass_kg: robot total mass, kg.
        v0_m_s: normal (x) torso speed at contact, m/s.
        v_y_m_s: tangential torso speed at contact, m/s.
        yaw_rad: torso yaw at contact, rad.
        duration_s: simulated time after contact, s.
        timestep_s: physics step, s.
        control_period_s: controller period, s (a whole multiple of ``timestep_s``).
        scaling: ``paper`` or ``travel-limited`` (see :func:`expected_for`).
    """

    mass_kg: float = PAPER_HUMAN_MASS_KG
    v0_m_s: float = PAPER_HUMAN_V0_M_S
    v_y_m_s: float = 0.0
    yaw_rad: float = 0.0
    duration_s: float = 1.2
    timestep_s: float = RobotConfig.timestep_s
    control_period_s: float = 1e-3
    scaling: str = "paper"

    def __post_init__(self) -> None:
        for name in ("mass_kg", "v0_m_s", "duration_s", "timestep_s", "control_period_s"):
            require_positive(name, getattr(self, name))
        if self.scaling not in SCALING_NAMES:
            raise ParameterError(f"scaling must be one of {', '.join(SCALING_NAMES)}, got {self.scaling!r}")
        require_whole_multiple("control_period_s", self.control_period_s, self.timestep_s, "timestep_s")


@dataclass(frozen=True)
class ControllerSettings:
    """The controller's tunable gains, flattened for sweeps.

    The defaults are the controller pieces' own (the paper's where it gives them); every value
    is validated by the piece it configures.
    """

    velocity_kp_s_per_m: float = VelocityMapping.k_p_s_per_m
    velocity_kd_s_per_m: float = VelocityMapping.k_d_s_per_m
    lambda_max: float = VelocityMapping.lambda_max
    attitude_kn_n_per_rad: float = AttitudeControl.k_n_n_per_rad
    attitude_kd_n_s_per_rad: float = AttitudeControl.k_d_n_s_per_rad
    k_f_max: float = TangentialControl.k_f_max
    yaw_budget: float = ParkingController.yaw_budget
    attitude_min_share: float = AttitudeControl.min_share
    hold_k_n_per_m: float = HandHold.k_n_per_m
    hold_d_n_s_per_m: float = HandHold.d_n_s_per_m
    hold_k_tangential_n_per_m: float = HandHold.k_tangential_n_per_m
    hold_d_tangential_n_s_per_m: float = HandHold.d_tangential_n_s_per_m

    def build(self, expected: ExpectedModelParams, kinematics: ArmKinematics) -> ParkingController:
        return ParkingController(
            NormalForceMap(expected),
            kinematics,
            tangential=TangentialControl(k_f_max=self.k_f_max),
            attitude=AttitudeControl(self.attitude_kn_n_per_rad, self.attitude_kd_n_s_per_rad, self.attitude_min_share),
            velocity=VelocityMapping(k_p_s_per_m=self.velocity_kp_s_per_m, k_d_s_per_m=self.velocity_kd_s_per_m,
                                     lambda_max=self.lambda_max),
            hold=HandHold(self.hold_k_n_per_m, self.hold_d_n_s_per_m, self.hold_k_tangential_n_per_m,
                          self.hold_d_tangential_n_s_per_m),
            yaw_budget=self.yaw_budget,
        )


@dataclass(frozen=True, eq=False)
class ParkingResult:
    """Everything a parking produced."""

    scenario: Scenario
    human: PreparedTrial
    expected_params: ExpectedModelParams
    expected: ParkingRecord
    expected_features: Features
    expected_score: ParkingScore
    trajectory: Trajectory
    robot: ParkingRecord
    robot_features: Features
    robot_score: ParkingScore
    touchdown_peak_force_n: float
    s_max_m: float

    def quality_checks(self) -> dict[str, tuple[float, bool]]:
        """Issue 3's B.1 quality bar: name -> (measured value, passed)."""
        rf, ef = self.robot_features, self.expected_features
        s = self.summary()["robot"]
        assert isinstance(s, dict)
        rel = lambda a, b: a / b - 1.0  # noqa: E731
        g = self.robot_score.gamma
        checks = {
            "parked (finite Gamma)": (g, math.isfinite(g) and not self.robot_score.failed),
            "peak force vs expected (rel, |.| <= 0.02)": (rel(rf.peak_force_n, ef.peak_force_n), False),
            "t_d vs expected (rel, |.| <= 0.03)": (rel(rf.stabilization_time_s, ef.stabilization_time_s), False),
            "s vs expected (rel, |.| <= 0.05)": (rel(rf.parking_distance_m, ef.parking_distance_m), False),
            "Gamma vs human in [0.98, 1.05]": (g, 0.98 <= g <= 1.05),
            "touchdown peak / expected peak (<= 1.5)": (self.touchdown_peak_force_n / ef.peak_force_n, False),
            "hand slip (m, < 0.005)": (float(s["hand_slip_m"]), float(s["hand_slip_m"]) < 0.005),
            "|final yaw| (deg, < 1)": (abs(float(s["final_yaw_deg"])), abs(float(s["final_yaw_deg"])) < 1.0),
        }
        for key, limit in (("peak force", 0.02), ("t_d", 0.03), ("s vs", 0.05)):
            name = next(k for k in checks if k.startswith(key))
            checks[name] = (checks[name][0], abs(checks[name][0]) <= limit)
        name = "touchdown peak / expected peak (<= 1.5)"
        checks[name] = (checks[name][0], checks[name][0] <= 1.5)
        return checks

    def summary(self) -> dict[str, object]:
        def fin(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        tr = self.trajectory
        robot = self.robot_features.to_json_dict() | {
            "gamma": fin(self.robot_score.gamma),
            "failed": self.robot_score.failed,
            "reason": self.robot_score.reason,
            "touchdown_peak_force_n": self.touchdown_peak_force_n,
            "final_yaw_deg": math.degrees(float(tr.column("torso_yaw_rad")[-1])),
            "final_vx_m_s": float(tr.column("torso_vx_m_s")[-1]),
            "final_vy_m_s": float(tr.column("torso_vy_m_s")[-1]),
            "hand_slip_m": float(max(np.ptp(tr.column("tip_y_left_m")[1:]), np.ptp(tr.column("tip_y_right_m")[1:]))),
            "final_gap_m": float(max(tr.column("gap_left_m")[-1], tr.column("gap_right_m")[-1])),
        }
        return {
            "scenario": self.scenario.__dict__,
            "s_max_m": self.s_max_m,
            "wall_x_m": float(tr.meta.get("wall_x_m", 0.0)),
            "human": self.human.features.to_json_dict() | {"gamma": 1.0},
            "expected": self.expected_features.to_json_dict() | {"gamma": fin(self.expected_score.gamma)},
            "robot": robot,
            "expected_parameters": self.expected_params.to_json_dict(),
        }


SCALING_NAMES = ("paper", "travel-limited")


@lru_cache(maxsize=4)
def _refined_fit(human: PreparedTrial) -> ExpectedModelParams:
    """The refined fit of ``human``, once per trial object (the fit costs about a second)."""
    return fit_expected_model(human, method="refined").params


@lru_cache(maxsize=1)
def reference_human() -> PreparedTrial:
    """The embedded reference trial, prepared once per process."""
    return prepare_trial(reference_trial())


def expected_for(scenario: Scenario, human: PreparedTrial, *, s_max_m: float) -> ExpectedModelParams:
    """The robot's expected model for ``scenario``.

    - At the human's own mass and speed (within 1 %): the refined fit of ``human`` (B.1).
    - ``paper``: elsewhere, the paper's printed Tables V-VII model where the case is printed
      (what the paper asked of its robot), else the paper scaling law
      (:func:`astropark.scaling.scale_paper`).
    - ``travel-limited``: the human fit or the paper scaling law, time-compressed where its
      travel would exceed 90 % of the robot's s_max (:func:`astropark.scaling.limit_travel`).
    """
    ref = _refined_fit(human)
    same_mass = abs(scenario.mass_kg - ref.mass_kg) < 1e-9
    if same_mass and abs(scenario.v0_m_s - ref.v0_m_s) / ref.v0_m_s < 0.01:
        base = ref.replace(v0_m_s=scenario.v0_m_s)
    elif scenario.scaling == "paper":
        base = paper_table_params(scenario.mass_kg, scenario.v0_m_s) or scale_paper(scenario.mass_kg, scenario.v0_m_s)
    else:
        base = scale_paper(scenario.mass_kg, scenario.v0_m_s)
    if scenario.scaling == "travel-limited":
        return limit_travel(base, TRAVEL_TARGET_FRACTION * s_max_m)
    return base


def run_parking(
    scenario: Scenario | None = None,
    *,
    human: PreparedTrial | None = None,
    contact: ContactParams | None = None,
    controller: ControllerSettings | None = None,
    sensor_noise: SensorNoise | None = None,
    progress: Callable[[float], None] | None = None,
) -> ParkingResult:
    """Simulate ``scenario`` and score the robot and the expected model against the human."""
    sc = scenario or Scenario()
    hp = human or reference_human()
    cfg = RobotConfig(mass_kg=sc.mass_kg, v_x_m_s=sc.v0_m_s, v_y_m_s=sc.v_y_m_s, yaw_rad=sc.yaw_rad,
                      timestep_s=sc.timestep_s)
    robot = build_robot(cfg)
    params = expected_for(sc, hp, s_max_m=robot.s_max_m)
    ctrl = (controller or ControllerSettings()).build(params, ArmKinematics(cfg.upper_arm_m, cfg.forearm_m, cfg.hand_m))
    traj = Simulator(robot, ctrl, contact=contact, control_period_s=sc.control_period_s,
                     sensor_noise=sensor_noise).run(sc.duration_s, progress=progress)
    th = hp.thresholds
    expected = simulate(params, duration_s=max(sc.duration_s, 1.5))
    exp_features = extract_features(expected, th)
    robot_rec = traj.to_record()
    failure = traj.failure
    final_gap = max(traj.column("gap_left_m")[-1], traj.column("gap_right_m")[-1])
    if failure is None and final_gap > 2e-3:
        failure = f"a hand left the wall (gap {final_gap * 1e3:.1f} mm at the end)"
    if failure is not None:
        from dataclasses import replace

        robot_rec = replace(robot_rec, failure=failure)
    rf = extract_features(robot_rec, th)
    t = traj.column("time_s")
    early = t <= 0.05
    return ParkingResult(
        scenario=sc,
        human=hp,
        expected_params=params,
        expected=expected,
        expected_features=exp_features,
        expected_score=score(expected, hp.record, human_features=hp.features, s_max_m=robot.s_max_m),
        trajectory=traj,
        robot=robot_rec,
        robot_features=rf,
        robot_score=score(robot_rec, hp.record, human_features=hp.features, s_max_m=robot.s_max_m),
        touchdown_peak_force_n=float(np.max(traj.column("fn_max_in_period_n")[early])),
        s_max_m=robot.s_max_m,
    )
