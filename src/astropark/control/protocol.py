"""What the simulator may know of a controller: :class:`Controller` and its declaration.

The simulator talks to a controller only through :meth:`Controller.reset`,
:meth:`Controller.compute` and what the controller declares about itself
(:class:`ControllerDeclaration`); it never reads a controller's internals. Any object with
these three members can fly the robot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from ..errors import require_non_negative, require_positive
from .kinematics import ArmKinematics

if TYPE_CHECKING:  # the protocol's types only (controller.py imports this module's users)
    from .controller import ControlOutput, SensorReadings


@dataclass(frozen=True)
class ControllerDeclaration:
    """What a controller declares to the simulator (SI units).

    Attributes:
        kinematics: the controller's own model of its arms (which the velocity estimator's
            hand-kinematics measurement uses, with the controller's errors in it).
        contact_force_n: a hand whose force pad reads more than this is pressed on the wall, N.
        contact_gap_m: ... and only while its range sensor puts its tip within this of the wall, m.
        v_stop_m_s: torso speed below which the parking is over, m/s (a hand that leaves the
            wall while the torso still approaches faster is a bounce).
        latency_s: the loop delay the controller compensates for, s.
    """

    kinematics: ArmKinematics
    contact_force_n: float
    contact_gap_m: float
    v_stop_m_s: float
    latency_s: float = 0.0

    def __post_init__(self) -> None:
        require_positive("contact_force_n", self.contact_force_n)
        require_positive("contact_gap_m", self.contact_gap_m)
        require_positive("v_stop_m_s", self.v_stop_m_s)
        require_non_negative("latency_s", self.latency_s)


@runtime_checkable
class Controller(Protocol):
    """A parking controller as the simulator sees it."""

    @property
    def declaration(self) -> ControllerDeclaration:
        """What the controller declares about itself."""
        ...

    def reset(self, *, in_contact: bool = True) -> None:
        """Forget the run; ``in_contact``: the run starts with both hands on the wall."""
        ...

    def compute(self, readings: SensorReadings) -> ControlOutput:
        """The joint torques for this tick from the sensor readings."""
        ...


def is_pressed(force_n: float, gap_m: float | None, contact_force_n: float, contact_gap_m: float) -> bool:
    """Whether a hand is pressed on the wall: its pad reads more than ``contact_force_n``
    while its range sensor puts the tip within ``contact_gap_m`` of the wall (a pad alone would
    read noise in free flight as contact). A range sensor that sees nothing (None) does not
    veto: the tip may be past the wall's surface. The one definition the touchdown's contact
    detection, the hand hold's anchor and the estimator's pressed hands all use."""
    return force_n > contact_force_n and (gap_m is None or gap_m <= contact_gap_m)
