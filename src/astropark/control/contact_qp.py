"""The contact phase as one small quadratic program per control tick.

The hands' wall forces are the decision variables, per landed hand its normal push f_n (along
the wall normal, into the wall) and its push along the wall f_t: x = (f_n, f_t) per hand. One
QP trades the controller's tasks against each other, within what the contact and the drives can
give:

    minimise   w_n (sum f_n - F)^2                      total normal force of the policy
             + w_m ((sum r_y f_n - r_x f_t) - M)^2 / d^2  the attitude task's yaw moment M
             + w_t (sum f_t - F_t)^2                    the tangential task
             + w_r |x - x_even|^2                       stay near an even split (the hold)
    subject to f_n >= f_min                             unilateral, a landed hand stays loaded
               |f_t| + |f_z| <= margin mu_s (f_n + 2 G)  friction pyramid with a margin
               tau_lo <= J^T (f + h) <= tau_hi          each joint within its torque-speed envelope

where (r_x, r_y) is a hand's position relative to the torso (the moment is the wall's reaction
on the robot, counter-clockwise positive), h the hand hold's own force at that hand (not
optimised: it keeps the hand at its contact point), and d the hands' half-spacing (which puts
the moment error in newtons). The weights give the policy's normal force priority over the
attitude, and the attitude over the tangential task. Where the moment asked for is more than
the normal-force difference and friction can give, the solution gives what it can and says so
(:attr:`ContactSolution.moment_limited`): no hand is unloaded to get it.

A hand closed on a rail with a squeeze G (``grip_n``; 0 for open hands) is the grasp's
constraint set: its cone gains the squeeze's friction 2 G, and its normal force may go down to
-G (a pull), so f_min may be negative down to -G. A spatial robot's hand also carries a
vertical force f_z (what its shoulder-pitch drive asks of the wall, known before the solve):
it takes its share of the friction first, a face of the friction pyramid, and in the plane
(f_z = 0) the pyramid is the line's cone.

Solved with DAQP (dual active set, MIT licence), a few microseconds for four variables,
called through its C interface (:mod:`.daqp_c`); the matrices are assembled in compiled code
(:mod:`.contact_qp_kernels`) into buffers kept between ticks (:class:`ContactQP`). A 3D
contact is a new constraint set here (a friction pyramid per hand, and a grasp's torsion bound),
not a new controller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, require_non_negative, require_positive, show
from .contact_qp_kernels import assemble
from .daqp_c import QpBuffers, workspace


@dataclass(frozen=True)
class ContactWeights:
    """The QP's weights and margins (dimensionless weights; forces in N).

    Attributes:
        normal: weight of the policy's total normal force.
        moment: weight of the attitude task's yaw moment (its error over the half-spacing).
        tangential: weight of the tangential task.
        regularisation: weight of the distance from an even split.
        friction_margin: share of mu_s the tangential force may use, in (0, 1].
        min_normal_n: least normal force a landed hand keeps, N.
    """

    normal: float = 1000.0
    moment: float = 10.0
    tangential: float = 10.0
    regularisation: float = 1e-3
    friction_margin: float = 0.8
    min_normal_n: float = 2.0

    def __post_init__(self) -> None:
        for name in ("normal", "moment", "tangential", "regularisation"):
            require_positive(name, getattr(self, name))
        require_non_negative("min_normal_n", self.min_normal_n)
        if not 0.0 < self.friction_margin <= 1.0:
            raise ParameterError(f"friction_margin must be in (0, 1], got {show(self.friction_margin)}")


@dataclass(frozen=True)
class HandState:
    """One landed hand as the QP sees it (world frame, SI units).

    Attributes:
        lever_m: the hand tip's position relative to the torso, (x, y), m.
        jacobian: the arm's tip Jacobian over (shoulder, elbow), ((dx/dq1, dx/dq2), (dy/dq1, dy/dq2)).
        extra_force_n: a force the arm applies at the tip besides the allocated one (the hand
            hold, the press, the handover), (x, y), N.
        torque_bounds_n_m: per joint (lowest, highest) torque available now, N m (inf: none).
        vertical_force_n: the vertical force the hand carries on the wall, N (a spatial
            robot's; it uses friction before the tangential push does).
    """

    lever_m: tuple[float, float]
    jacobian: tuple[tuple[float, float], tuple[float, float]]
    extra_force_n: tuple[float, float] = (0.0, 0.0)
    torque_bounds_n_m: tuple[tuple[float, float], tuple[float, float]] = (
        (-math.inf, math.inf),
        (-math.inf, math.inf),
    )
    vertical_force_n: float = 0.0


@dataclass(frozen=True)
class ContactSolution:
    """The allocated wall forces, per hand (the order of the hands given), N.

    Attributes:
        normal_n, tangential_n: each hand's push into and along the wall, N.
        moment_n_m: the yaw moment they give the torso, N m.
        moment_limited: the moment asked for was out of reach by more than 5 %.
        status: DAQP's exit flag (1: optimal; 2: optimal with the floor on a hand's normal
            force relaxed, as the torque bounds asked; below 1: no solution, the even split in
            the cone was used).
        solve_time_s: the solver's own time, s.
    """

    normal_n: tuple[float, ...]
    tangential_n: tuple[float, ...]
    moment_n_m: float
    moment_limited: bool
    status: int
    solve_time_s: float


class ContactQP:
    """The QP's workspace for up to two hands, kept between ticks: its matrices are assembled in
    place by compiled code (:func:`.contact_qp_kernels.assemble`) and solved by DAQP's C
    interface on those same buffers (:mod:`.daqp_c`), so a tick costs DAQP's solve and little
    else. :func:`allocate_contact` is the same solve from :class:`HandState` objects.

    Args:
        weights: the weights and margins (default: :class:`ContactWeights`).
        c_interface: solve through DAQP's C interface (True) or its Python one (False);
            default: the C one where the installed DAQP's structures are known
            (:func:`.daqp_c.c_interface_available`).
    """

    def __init__(self, weights: ContactWeights | None = None, *, c_interface: bool | None = None) -> None:
        self.weights = weights or ContactWeights()
        self._c_interface = c_interface
        self._work: dict[int, QpBuffers] = {}
        self._rows: dict[int, np.ndarray] = {}

    def _workspace(self, n: int) -> QpBuffers:
        work = self._work.get(n)
        if work is None:
            # per hand: (f_n, f_t) with simple bounds, and four rows (the cone's two, the torques' two)
            work = self._work[n] = workspace(2 * n, 2 * n, 4 * n, c_interface=self._c_interface)
        return work

    def hand_rows(self, n: int) -> np.ndarray:
        """The (n, 13) array of hand rows kept for ``n`` landed hands, for a caller to fill in
        place and pass to :meth:`forces` (a row as in :meth:`solve`)."""
        rows = self._rows.get(n)
        if rows is None:
            rows = self._rows[n] = np.zeros((n, 13))
        return rows

    def forces(
        self,
        hands: np.ndarray,
        total_normal_n: float,
        tangential_n: float,
        moment_n_m: float,
        mu_s: float,
        min_normal_n: float | None = None,
        grip_n: float = 0.0,
    ) -> tuple[list[float], float, int]:
        """:meth:`solve`'s forces as (x, moment, status): x the forces per hand,
        (f_n, f_t, f_n, f_t, ...) in N, the yaw moment they give, N m, and DAQP's exit flag
        (the controller's every-tick call; :meth:`solve` says the same as a
        :class:`ContactSolution`)."""
        w = self.weights
        if not grip_n >= 0.0:
            require_non_negative("grip_n", grip_n)
        if not mu_s >= 0.0:
            require_non_negative("mu_s", mu_s)
        n = hands.shape[0]
        if n == 0:
            raise ParameterError("allocate_contact needs at least one landed hand")
        floor = w.min_normal_n if min_normal_n is None else max(float(min_normal_n), -float(grip_n))
        mu = w.friction_margin * mu_s
        work = self._workspace(n)
        assemble(
            hands,
            float(total_normal_n),
            float(tangential_n),
            float(moment_n_m),
            w.normal,
            w.moment,
            w.tangential,
            w.regularisation,
            mu,
            floor,
            2.0 * mu * float(grip_n),
            work.hess,
            work.grad,
            work.rows,
            work.upper,
            work.lower,
        )
        status = work.solve()
        if status < 1:
            # the floor on f_n and the torque bounds conflict (drives at their limits): keep the
            # cone and the torques, and let the floor give
            work.sense[0 : 2 * n : 2] = 8
            status = work.solve()
            work.sense[:] = 0
        xs: list[float] = work.x.tolist()
        if status < 1:
            # infeasible even with the floor relaxed (the torque box cannot hold the extra force):
            # fall back on the even split inside the cone, and say the moment was out of reach
            even_n = max(max(total_normal_n, 0.0) / n, floor)
            xs = [even_n, tangential_n / n] * n
            for i in range(n):
                cone = max(mu * (xs[2 * i] + 2.0 * grip_n) - abs(float(hands[i, 12])), 0.0)
                xs[2 * i + 1] = max(-cone, min(cone, xs[2 * i + 1]))
        moment = 0.0
        for i, (r_x, r_y) in enumerate(hands[:, :2].tolist()):
            moment += r_y * xs[2 * i] - r_x * xs[2 * i + 1]
        return xs, moment, status

    @staticmethod
    def moment_limited(moment_n_m: float, asked_n_m: float) -> bool:
        """Whether the moment given, ``moment_n_m``, misses the one asked for by more than 5 %."""
        return abs(moment_n_m - asked_n_m) > 0.05 * abs(asked_n_m) + 1e-6

    def solve(
        self,
        hands: np.ndarray,
        *,
        total_normal_n: float,
        tangential_n: float,
        moment_n_m: float,
        mu_s: float,
        min_normal_n: float | None = None,
        grip_n: float = 0.0,
    ) -> ContactSolution:
        """Solve for the hands of ``hands``, an (n, 13) array, one row per landed hand: its
        lever (r_x, r_y), Jacobian (j11, j12, j21, j22), extra force (e_x, e_y), torque
        bounds (lo1, hi1, lo2, hi2) and vertical force f_z, as in :class:`HandState`; the rest
        as :func:`allocate_contact`."""
        xs, moment, status = self.forces(hands, total_normal_n, tangential_n, moment_n_m, mu_s, min_normal_n, grip_n)
        return ContactSolution(
            normal_n=tuple(xs[0::2]),
            tangential_n=tuple(xs[1::2]),
            moment_n_m=moment,
            moment_limited=self.moment_limited(moment, moment_n_m),
            status=status,
            solve_time_s=self._workspace(hands.shape[0]).solve_time_s,
        )


def hand_rows(hands: Sequence[HandState]) -> np.ndarray:
    """The (n, 13) array :meth:`ContactQP.solve` takes, from :class:`HandState` objects."""
    return np.array(
        [
            (
                *h.lever_m,
                h.jacobian[0][0],
                h.jacobian[0][1],
                h.jacobian[1][0],
                h.jacobian[1][1],
                *h.extra_force_n,
                *h.torque_bounds_n_m[0],
                *h.torque_bounds_n_m[1],
                h.vertical_force_n,
            )
            for h in hands
        ],
        dtype=float,
    ).reshape(len(hands), 13)


def allocate_contact(
    hands: Sequence[HandState],
    *,
    total_normal_n: float,
    tangential_n: float,
    moment_n_m: float,
    mu_s: float,
    weights: ContactWeights | None = None,
    min_normal_n: float | None = None,
    grip_n: float = 0.0,
) -> ContactSolution:
    """Solve the module's QP for the landed ``hands``.

    Args:
        hands: the landed hands (at least one).
        total_normal_n: the policy's total normal force F, N.
        tangential_n: the tangential task's total push along the wall F_t, N.
        moment_n_m: the attitude task's yaw moment M on the torso, N m.
        mu_s: the static friction coefficient of the hand-wall contact.
        weights: the weights and margins (default: :class:`ContactWeights`).
        min_normal_n: the floor on each hand's normal force, N (default: the weights'); at
            least -``grip_n``.
        grip_n: each hand's squeeze on a rail, N (0: open hands): its cone gains mu 2 G and
            its normal force may go down to -G.

    Raises:
        ParameterError: no hand, or an impossible argument.
    """
    return ContactQP(weights).solve(
        hand_rows(hands),
        total_normal_n=total_normal_n,
        tangential_n=tangential_n,
        moment_n_m=moment_n_m,
        mu_s=mu_s,
        min_normal_n=min_normal_n,
        grip_n=grip_n,
    )
