"""Physics-step convergence of the B.1 parking: peak force, t_d and s at dt and dt/5.

Prints one JSON line per step and, last, the relative differences between dt and dt/5.
"""

from __future__ import annotations

import json
import sys

from astropark import ParkingConfig, run_parking


def main(dt: float = 1e-5) -> None:
    rows = {}
    for step in (dt, dt / 5):
        res = run_parking(ParkingConfig().replace({"physics.timestep_s": step, "scenario.duration_s": 1.2}))
        f = res.summary.robot
        rows[step] = (f.peak_force_n, f.stabilization_time_s, f.parking_distance_m)
        print(
            json.dumps(
                {
                    "timestep_s": step,
                    "peak_force_n": rows[step][0],
                    "stabilization_time_s": rows[step][1],
                    "parking_distance_m": rows[step][2],
                    "touchdown_peak_force_n": res.summary.touchdown_peak_force_n,
                }
            )
        )
    a, b = rows[dt], rows[dt / 5]
    print(
        json.dumps(
            {
                "rel_diff_peak_force": abs(a[0] / b[0] - 1),
                "rel_diff_t_d": abs(a[1] / b[1] - 1),
                "rel_diff_s": abs(a[2] / b[2] - 1),
            }
        )
    )


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1e-5)
