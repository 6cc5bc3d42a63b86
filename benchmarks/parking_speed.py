"""Speed of one parking: our full loop (default physics, controller, contact law, logging; B.1
from free flight, SIM_S after the first contact) against bare ``mujoco.mj_step`` of the same
robot at the 1e-5 s reference step, both over the same simulated time, measured in this run
(best of five each).

Arguments KEY=VALUE change the run (dotted configuration keys), e.g.
``python benchmarks/parking_speed.py controller.allocation=qp``.

The last line is one JSON object: full_parking_wall_s, bare_mj_step_1e5_wall_s, ratio.
"""

from __future__ import annotations

import cProfile
import io
import json
import pstats
import sys
import time

import mujoco

from astropark import ParkingConfig
from astropark.config import PhysicsConfig
from astropark.expected.provenance import load_human
from astropark.experiments.parking import build_simulator
from astropark.simulation import Simulator, build_robot_for

SIM_S = 1.2
REPEATS = 5  # best of five for both timings (timeit practice; three still varied by +-5 % on a shared machine)


def main() -> None:
    changes = dict(arg.split("=", 1) for arg in sys.argv[1:])
    # study B.1 from free flight, default physics (and the changes asked for)
    cfg = ParkingConfig().replace(changes)
    human = load_human(cfg.expected)

    def simulator() -> Simulator:
        return build_simulator(cfg, human)[0]

    # the baseline: bare mj_step of the same model at 1e-5 s, the explicit law's stable step
    ref = PhysicsConfig.reference()
    bare_robot = build_robot_for(
        cfg.replace({"physics.mode": ref.mode, "physics.timestep_s": 1e-5, "physics.integrator": ref.integrator})
    )
    model = bare_robot.model
    data = mujoco.MjData(model)
    loop = bare = float("inf")
    simulated = SIM_S
    for _ in range(REPEATS):
        sim = simulator()
        t0 = time.perf_counter()
        traj = sim.run(SIM_S)
        loop = min(loop, time.perf_counter() - t0)
        simulated = float(traj.column("time_s")[-1])
        n = int(round(simulated / bare_robot.model.opt.timestep))
        mujoco.mj_resetDataKeyframe(model, data, bare_robot.ids["approach_key"])
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        bare = min(bare, time.perf_counter() - t0)
    prof = cProfile.Profile()
    sim = simulator()
    prof.enable()
    sim.run(0.3)
    prof.disable()
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(8)
    print(buf.getvalue())
    physics = {"mode": cfg.physics.mode, "timestep_s": cfg.physics.step_s, "integrator": cfg.physics.integrator}
    print(
        json.dumps(
            {
                "changes": changes,
                "simulated_s": simulated,
                "physics": physics,
                "full_parking_wall_s": loop,
                "bare_mj_step_1e5_wall_s": bare,
                "ratio": loop / bare,
            }
        )
    )


if __name__ == "__main__":
    main()
