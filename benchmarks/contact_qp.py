"""Time per control tick of the contact-force allocation: the QP (``controller.allocation =
"qp"``, :mod:`astropark.control.contact_qp`) against the heuristic split on the very same
inputs, every tick of one parking (B.1 from free flight, or KEY=VALUE changes), measured in
this run.

Two QP times: the whole allocation (the controller's ``_qp_wall_forces``: the hands' rows
from the arms' state and torque bounds, the solve, the forces handed back) and the solve
within it (``ContactQP.forces``: the compiled assembly, DAQP, the moment given).

The last line is one JSON object: ticks, qp_median_us, qp_p99_us (the whole allocation),
solve_median_us, solve_p99_us, heuristic_median_us, ratio (the whole allocation's median
over the heuristic's).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from astropark import ParkingConfig
from astropark.experiments.parking import prepare_parking


def main() -> None:
    changes = dict(arg.split("=", 1) for arg in sys.argv[1:])
    cfg = ParkingConfig().replace({"controller.allocation": "qp", **changes})
    run = prepare_parking(cfg)
    sim = run.simulator
    ctrl = sim.controller
    qp_call, heuristic_call, solve_call = ctrl._qp_wall_forces, ctrl._heuristic_wall_forces, ctrl._qp.forces
    qp_s: list[float] = []
    heuristic_s: list[float] = []
    solve_s: list[float] = []

    def timed_solve(*args):  # type: ignore[no-untyped-def]
        t0 = time.perf_counter()
        out = solve_call(*args)
        solve_s.append(time.perf_counter() - t0)
        return out

    def timed_qp(states, extra, total, v_x, v_y, yaw, omega, d_y, press_n, xy, qd, *grasp):  # type: ignore[no-untyped-def]
        t0 = time.perf_counter()
        out = qp_call(states, extra, total, v_x, v_y, yaw, omega, d_y, press_n, xy, qd, *grasp)
        qp_s.append(time.perf_counter() - t0)
        contact = {a: a in extra for a in ("left", "right")}
        d_x = max(0.5 * (states["left"][0] + states["right"][0]) - xy[0], 1e-3)
        ys = {a: states[a][1] - xy[1] for a in ("left", "right")}
        t0 = time.perf_counter()
        heuristic_call(contact, total, v_x, v_y, yaw, omega, d_x, ys, press_n)
        heuristic_s.append(time.perf_counter() - t0)
        return out

    ctrl._qp_wall_forces = timed_qp  # type: ignore[method-assign]
    ctrl._qp.forces = timed_solve  # type: ignore[method-assign]
    sim.run(run.duration_s)
    qp, heur, solve = np.array(qp_s) * 1e6, np.array(heuristic_s) * 1e6, np.array(solve_s) * 1e6
    print(
        json.dumps(
            {
                "changes": changes,
                "ticks": int(qp.size),
                "qp_median_us": float(np.median(qp)),
                "qp_p99_us": float(np.percentile(qp, 99)),
                "solve_median_us": float(np.median(solve)),
                "solve_p99_us": float(np.percentile(solve, 99)),
                "heuristic_median_us": float(np.median(heur)),
                "ratio": float(np.median(qp) / np.median(heur)),
            }
        )
    )


if __name__ == "__main__":
    main()
