"""Reference numbers from the paper, copied here so the package works on its own.

Source: "Stable Parking Control of a Robot Astronaut in a Space Station Based on Human
Dynamics", Tables II, IV-VII and eqs. 24-28, as restated in the project's engineering spec
(``shared/spec/parking-model.md``, sections 5, 7 and 8). Values are in SI units.
"""

from __future__ import annotations

from typing import Final

#: The robot's arms, in the order used for every per-arm array.
ARMS: Final = ("left", "right")
#: Each arm's joints, from the torso out (the wrist is passive), and the torque-controlled ones.
ARM_JOINTS: Final = ("shoulder", "elbow", "wrist")
ACTUATED_JOINTS: Final = ("shoulder", "elbow")
#: The controller's default period, s (1 kHz).
CONTROL_PERIOD_S: Final = 1e-3
#: Why a MuJoCo RK4 step cannot run the loop (it has no mj_step1/mj_step2 split).
RK4_REFUSAL: Final = "rk4 cannot be split into mj_step1/mj_step2; use euler or implicitfast"

#: Weights of the parking score (eq. 24-28): force, time, distance, velocity.
ALPHA: Final = 0.40
BETA: Final = 0.20
GAMMA_S_WEIGHT: Final = 0.25
ETA: Final = 0.15

#: Geometric travel limit of the paper's robot (eq. 26 text), m.
PAPER_S_MAX_M: Final = 0.433

#: Number of equally spaced samples used by Gamma_v (eq. 27 text).
GAMMA_V_SAMPLES: Final = 300

#: Default stop thresholds of the stabilization time (spec section 2).
F_STOP_N: Final = 0.01
V_STOP_M_S: Final = 0.01

#: The paper's human subject (Section II.A): subject + air-bearing sled.
PAPER_HUMAN_MASS_KG: Final = 80.0
PAPER_HUMAN_V0_M_S: Final = 1.0716

#: Table IV (study B.1): feature -> (human, expected model, robot).
TABLE_IV: Final[dict[str, tuple[float, float, float]]] = {
    "peak_force_n": (247.0, 246.8, 246.5),
    "stabilization_time_s": (0.785, 0.924, 0.916),
    "velocity_fluctuation_m_s2": (-3.238, -3.321, -3.32),
    "parking_distance_m": (0.3373, 0.3311, 0.3101),
    "gamma": (1.0, 1.034, 1.016),
}

#: Tables V-VII: (mass_kg, v0_m_s, k_n_per_m, t_s_s, c_ts_n_s_per_m, S_c as printed).
PAPER_SCALING_TABLE: Final[tuple[tuple[float, float, float, float, float, float], ...]] = (
    (80.0, 0.8, 1440.0, 0.14, 227.12, 1.50),
    (80.0, 2.0, 3600.0, 0.05, 183.04, 4.27),
    (80.0, 3.5, 6300.0, 0.03, 186.84, 13.07),
    (60.0, 2.0, 2700.0, 0.05, 137.28, 3.42),
    (80.0, 2.0, 3600.0, 0.05, 183.04, 4.57),
    (100.0, 2.0, 4500.0, 0.05, 228.80, 5.71),
    (67.0, 1.0716, 1615.0, 0.13, 241.60, 1.5),
)

#: Stiffness scaling constant of the paper's tables: k_e = KAPPA * m * v0 (spec section 3), 1/s.
KAPPA_PER_S: Final = 22.5

#: Table II contact constants (ADAMS IMPACT).
CONTACT_K_N_PER_M_E: Final = 2.855e6
CONTACT_EXPONENT: Final = 1.5
CONTACT_C_N_S_PER_M: Final = 2.8e4
CONTACT_DEPTH_M: Final = 1.0e-4
FRICTION_MU_S: Final = 0.8
FRICTION_MU_K: Final = 0.76
