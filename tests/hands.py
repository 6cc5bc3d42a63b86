"""The hands a test runs with: the built-in robot has compliant palms; ``RIGID`` gives it rigid
hands, with the settings of ``examples/rigid_hands.toml``."""

from __future__ import annotations

from pathlib import Path

RIGID = {
    "robot.palm_travel_m": 0.0,
    "touchdown.handover_s": 0.02,
    "controller.hold_anchor": "first-contact",
    "controller.hold_d_tangential_landing_n_s_per_m": 0.0,
}

#: The same as a configuration file.
RIGID_TOML = Path(__file__).resolve().parents[1] / "examples" / "rigid_hands.toml"
