"""Speed of one parking: our full loop (default physics, controller, contact law, logging)
against bare ``mujoco.mj_step`` of the same robot at the 1e-5 s reference step, both over the
same simulated time, measured in this run (best of three each).

The last line is one JSON object: full_parking_wall_s, bare_mj_step_1e5_wall_s, ratio.
"""

from __future__ import annotations

import cProfile
import io
import json
import pstats
import time

import mujoco

from astropark import ParkingConfig
from astropark.config import PhysicsConfig
from astropark.control import ArmKinematics, build_controller
from astropark.expected.provenance import expected_model_for, load_human
from astropark.simulation import Simulator, build_robot_for

SIM_S = 1.2
REPEATS = 3  # best of three for both timings (the usual timeit practice on a shared machine)


def main() -> None:
    cfg = ParkingConfig()  # study B.1, default physics
    human = load_human(cfg.expected)
    robot = build_robot_for(cfg)
    params = expected_model_for(cfg.scenario, cfg.expected, human, s_max_m=robot.s_max_m)
    g = robot.geometry

    def simulator() -> Simulator:
        ctrl = build_controller(
            cfg.controller, params, ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m)
        )
        return Simulator(
            robot, ctrl, contact=cfg.contact, control_period_s=cfg.controller.control_period_s, sensing=cfg.sensing
        )

    ref = PhysicsConfig.reference()
    bare_robot = build_robot_for(
        cfg.replace(
            {"physics.mode": ref.mode, "physics.timestep_s": ref.timestep_s, "physics.integrator": ref.integrator}
        )
    )
    model = bare_robot.model
    data = mujoco.MjData(model)
    n = int(round(SIM_S / ref.timestep_s))
    loop = bare = float("inf")
    for _ in range(REPEATS):
        sim = simulator()
        t0 = time.perf_counter()
        sim.run(SIM_S)
        loop = min(loop, time.perf_counter() - t0)
        mujoco.mj_resetDataKeyframe(model, data, bare_robot.ids["contact_key"])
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
    physics = {"mode": cfg.physics.mode, "timestep_s": cfg.physics.timestep_s, "integrator": cfg.physics.integrator}
    print(
        json.dumps(
            {
                "simulated_s": SIM_S,
                "physics": physics,
                "full_parking_wall_s": loop,
                "bare_mj_step_1e5_wall_s": bare,
                "ratio": loop / bare,
            }
        )
    )


if __name__ == "__main__":
    main()
