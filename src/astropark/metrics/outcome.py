"""The outcome of a parking: one definition, used by every front end and by the exit codes.

A run **parked** when it failed in no way (:mod:`.failure`): it stopped within its travel, the
torso never touched the wall, no hand bounced or left the wall, and it ended at rest and square.
Whether it parked *like the human* is the quality bar's verdict (:mod:`.quality`), given beside
it with the checks that missed. ``limit_reason`` names what stopped a failed run from parking,
from its failure's kind, so a table's reason and its note always agree.

Exit codes (``run``, ``study``): :data:`EXIT_PARKED` parked and the bar met,
:data:`EXIT_BAR_MISSED` parked with the bar missed, :data:`EXIT_FAILED` a parking failed,
2 bad input.
"""

from __future__ import annotations

from dataclasses import dataclass

from .failure import Failure, FailureKind
from .quality import Check, quality_checks
from .summary import RunSummary

#: Exit status: parked and the quality bar met.
EXIT_PARKED = 0
#: Exit status: a parking failed (a result, not an error; bad input exits 2).
EXIT_FAILED = 1
#: Exit status: parked, the quality bar missed.
EXIT_BAR_MISSED = 3

#: The limit reasons, in table order: ``parked`` and the failure kinds grouped by cause.
REASONS = ("parked", "bounce", "torque", "travel", "friction/yaw", "rebound", "no contact", "diverged")

_REASON_OF_KIND = {
    FailureKind.BOUNCE: "bounce",
    FailureKind.HAND_LEFT_WALL: "bounce",
    FailureKind.NOT_SETTLED: "friction/yaw",
    FailureKind.REBOUND: "rebound",
    FailureKind.NO_CONTACT: "no contact",
    FailureKind.DIVERGED: "diverged",
}
#: Kinds whose reason is ``torque`` when the drives were at their limits, else ``travel``.
_STOPPING_KINDS = (FailureKind.TRAVEL_LIMIT, FailureKind.TORSO_HIT_WALL, FailureKind.DID_NOT_STOP)


def limit_reason(failure: Failure | None, *, torque_limited: bool = False) -> str:
    """``parked``, or the cause of ``failure`` (one of :data:`REASONS`):

    - ``bounce``: a hand lost the wall after touching it;
    - ``torque`` / ``travel``: it reached the travel limit or the wall, or did not stop, with its
      drives at their limits during the run / within them;
    - ``friction/yaw``: it stopped its approach but ended sliding along the wall or turned;
    - ``rebound``, ``no contact``, ``diverged``: as named.
    """
    if failure is None:
        return "parked"
    if failure.kind in _STOPPING_KINDS:
        return "torque" if torque_limited else "travel"
    return _REASON_OF_KIND[failure.kind]


@dataclass(frozen=True)
class Outcome:
    """A run's verdict: parked or failed (with its typed failure), and the quality bar.

    Attributes:
        failure: why the parking failed, or ``None`` (it parked).
        missed: the quality bar's checks that missed (the ``parked`` check excluded).
        reason: :func:`limit_reason` of the failure.
    """

    failure: Failure | None
    missed: tuple[Check, ...]
    reason: str

    @property
    def parked(self) -> bool:
        return self.failure is None

    @property
    def bar_passed(self) -> bool:
        return self.parked and not self.missed

    @property
    def exit_code(self) -> int:
        if not self.parked:
            return EXIT_FAILED
        return EXIT_PARKED if not self.missed else EXIT_BAR_MISSED

    def verdict(self) -> str:
        """One line, e.g. ``PARKED, quality bar missed: s +12.6 %, t_d +6.7 %``."""
        if self.failure is not None:
            return f"FAILED ({self.reason}): {self.failure.detail}"
        if not self.missed:
            return "PARKED, quality bar met"
        return "PARKED, quality bar missed: " + ", ".join(c.brief() for c in self.missed)

    def to_json_dict(self) -> dict[str, object]:
        return {
            "parked": self.parked,
            "bar_passed": self.bar_passed,
            "limit_reason": self.reason,
            "bar_missed": [c.label or c.name for c in self.missed],
            "verdict": self.verdict(),
        }


def outcome_of(summary: RunSummary) -> Outcome:
    """The outcome of one run from its summary."""
    checks = quality_checks(summary)
    limited = summary.actuation is not None and summary.actuation.torque_limited
    return Outcome(
        summary.failure,
        tuple(c for c in checks if not c.passed and c.name != "parked"),
        limit_reason(summary.failure, torque_limited=limited),
    )


def diverged_outcome(failure: Failure) -> Outcome:
    """The outcome of a run that diverged (no summary exists)."""
    return Outcome(failure, (), limit_reason(failure))
