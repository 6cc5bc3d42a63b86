"""The controller protocol: the simulator flies any object with reset, compute and a
declaration, and "pressed" has one definition."""

from __future__ import annotations

import numpy as np
import pytest

from astropark.config import ParkingConfig
from astropark.constants import ARMS
from astropark.control import ArmKinematics
from astropark.control.controller import ControlOutput, ParkingController
from astropark.control.protocol import Controller, ControllerDeclaration, is_pressed
from astropark.errors import ParameterError
from astropark.simulation import Simulator, build_robot_for


class Limp:
    """A controller that gives no torque at all: the arms are passive."""

    def __init__(self, kinematics: ArmKinematics) -> None:
        self.calls = 0
        self._declared = ControllerDeclaration(kinematics, contact_force_n=3.0, contact_gap_m=1e-3, v_stop_m_s=0.01)

    @property
    def declaration(self) -> ControllerDeclaration:
        return self._declared

    def reset(self, *, in_contact: bool = True) -> None:
        self.calls = 0

    def compute(self, readings) -> ControlOutput:  # type: ignore[no-untyped-def]
        self.calls += 1
        return ControlOutput({a: (0.0, 0.0) for a in ARMS}, 0.0, 0.0, 1.0)


def test_the_simulator_flies_any_controller_through_the_protocol():
    robot = build_robot_for(ParkingConfig().replace({"scenario.start": "catch"}))
    g = robot.geometry
    limp = Limp(ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m))
    assert isinstance(limp, Controller)
    traj = Simulator(robot, limp).run(0.05)
    assert limp.calls == traj.data.shape[0]
    assert np.all(traj.column("tau_elbow_left_n_m") == 0.0)
    # limp arms fold under the torso's momentum: the torso keeps most of its speed
    assert traj.column("torso_vx_m_s")[-1] > 0.9


def test_the_parking_controller_declares_its_thresholds():
    from astropark.experiments.parking import build_simulator

    sim, _ = build_simulator(ParkingConfig())
    declared = sim.controller.declaration
    assert isinstance(sim.controller, ParkingController)
    cfg = ParkingConfig()
    assert declared.contact_force_n == cfg.touchdown.contact_force_n
    assert declared.contact_gap_m == cfg.touchdown.contact_gap_m
    assert declared.v_stop_m_s == cfg.controller.v_stop_m_s


@pytest.mark.parametrize(
    "force,gap,pressed",
    [(5.0, -1e-4, True), (5.0, None, True), (5.0, 0.01, False), (2.0, -1e-4, False), (3.0, 0.0, False)],
)
def test_pressed_is_one_predicate(force, gap, pressed):
    assert is_pressed(force, gap, 3.0, 1e-3) is pressed


def test_a_bad_declaration_is_refused():
    with pytest.raises(ParameterError, match="contact_force_n"):
        ControllerDeclaration(
            ArmKinematics(0.3, 0.3, 0.08, 0.2), contact_force_n=0.0, contact_gap_m=1e-3, v_stop_m_s=0.01
        )
