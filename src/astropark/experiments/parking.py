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

import numpy as np
import pandas as pd

from ..config import ParkingConfig
from ..control import ArmKinematics, build_controller
from ..expected.model import ExpectedModelParams, simulate
from ..expected.provenance import at_human_case, expected_model_for, fitted_model, load_human
from ..expected.scaling import travel_m
from ..metrics.failure import hand_left_wall
from ..metrics.quality import Check, quality_checks
from ..metrics.score import ParkingScore, score
from ..metrics.summary import RunSummary
from ..simulation import Simulator, Trajectory, build_robot_for
from ..trials.features import extract_features
from ..trials.preprocess import PreparedTrial
from ..trials.record import ParkingRecord

#: The touchdown window: the first this many seconds after contact.
TOUCHDOWN_WINDOW_S = 0.05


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
    config: ParkingConfig | None = None, *, progress: Callable[[float], None] | None = None
) -> ParkingResult:
    """Simulate one parking and score it (see the module docstring).

    Args:
        config: the run (default: study B.1 with the built-in robot and reference human).
        progress: called now and then with the simulated time, s.

    Raises:
        PhysicsError: the simulation diverged.
    """
    cfg = config or ParkingConfig()
    sc = cfg.scenario
    human = load_human(cfg.expected)
    robot = build_robot_for(cfg)
    params = expected_model_for(sc, cfg.expected, human, s_max_m=robot.s_max_m)
    g = robot.geometry
    ctrl = build_controller(cfg.controller, params, ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m))
    traj = Simulator(
        robot, ctrl, contact=cfg.contact, control_period_s=cfg.controller.control_period_s, sensing=cfg.sensing
    ).run(sc.duration_s, progress=progress)
    th = human.thresholds
    expected = simulate(params, duration_s=max(sc.duration_s, 1.5))
    exp_features = extract_features(expected, th)
    robot_rec = traj.to_record()
    final_gap = float(max(traj.column("gap_left_m")[-1], traj.column("gap_right_m")[-1]))
    failure = traj.failure or hand_left_wall(final_gap)
    rf = extract_features(robot_rec, th)
    robot_score = score(robot_rec, human.record, human_features=human.features, s_max_m=robot.s_max_m, failure=failure)
    expected_score = score(expected, human.record, human_features=human.features, s_max_m=robot.s_max_m)
    # like for like at any mass and speed: the robot against the model it was asked to follow
    # (undefined, nan, when the model itself does not stop within the record)
    gamma_vs_expected = math.nan
    if exp_features.stopped:
        gamma_vs_expected = score(
            robot_rec, expected, human_features=exp_features, thresholds=th, s_max_m=robot.s_max_m, failure=failure
        ).gamma
    t = traj.column("time_s")
    summary = RunSummary(
        human=human.features,
        expected=exp_features,
        robot=rf,
        gamma=robot_score.gamma,
        expected_gamma=expected_score.gamma,
        gamma_vs_expected=gamma_vs_expected,
        failure=robot_score.failure,
        touchdown_peak_force_n=float(np.max(traj.column("fn_max_in_period_n")[t <= TOUCHDOWN_WINDOW_S])),
        final_yaw_deg=math.degrees(float(traj.column("torso_yaw_rad")[-1])),
        final_vx_m_s=float(traj.column("torso_vx_m_s")[-1]),
        final_vy_m_s=float(traj.column("torso_vy_m_s")[-1]),
        hand_slip_m=float(max(np.ptp(traj.column("tip_y_left_m")[1:]), np.ptp(traj.column("tip_y_right_m")[1:]))),
        final_gap_m=final_gap,
        mean_normal_force_left_n=float(traj.column("fn_left_n").mean()),
        mean_normal_force_right_n=float(traj.column("fn_right_n").mean()),
        s_max_m=robot.s_max_m,
        expected_travel_m=travel_m(params),
        v_y_m_s=sc.v_y_m_s,
        at_human_case=at_human_case(sc, fitted_model(human, cfg.expected.identification)),
    )
    return ParkingResult(cfg, human, params, expected, traj, robot_rec, robot_score, expected_score, summary)
