"""Full parking loop vs bare mujoco.mj_step on the same model, integrator and step.

Prints a profile summary and, as its last line, a JSON object
{"loop_s_per_sim_s": ..., "bare_step_s_per_sim_s": ..., "ratio": ...}.
"""

from __future__ import annotations

import cProfile
import io
import json
import pstats
import time

import mujoco

from astropark.control import ArmKinematics, NormalForceMap, ParkingController
from astropark.expected.model import ExpectedModelParams
from astropark.simulation import Simulator, build_robot

SIM_S = 0.5
REPEATS = 3  # best of three for both timings (the usual timeit practice on a shared machine)
PARAMS = ExpectedModelParams(80.0, 1.0716, 1138.0, 0.178, 290.5, 928.0)


def main() -> None:
    robot = build_robot()
    model = robot.model
    n = int(round(SIM_S / model.opt.timestep))
    g = robot.geometry
    ctrl = ParkingController(
        NormalForceMap(PARAMS), ArmKinematics(g.upper_arm_m, g.forearm_m, g.hand_m, g.shoulder_y_m)
    )
    sim = Simulator(robot, ctrl)
    bare = loop = float("inf")
    for _ in range(REPEATS):
        data = mujoco.MjData(model)
        data.qpos[:], data.qvel[:] = robot.qpos0, robot.qvel0
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        bare = min(bare, (time.perf_counter() - t0) / SIM_S)
        t0 = time.perf_counter()
        sim.run(SIM_S)
        loop = min(loop, (time.perf_counter() - t0) / SIM_S)
    prof = cProfile.Profile()
    prof.enable()
    sim.run(0.1)
    prof.disable()
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(8)
    print(buf.getvalue())
    print(json.dumps({"loop_s_per_sim_s": loop, "bare_step_s_per_sim_s": bare, "ratio": loop / bare}))


if __name__ == "__main__":
    main()
