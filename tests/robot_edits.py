"""Edits of a built-in robot's MJCF that the tests make through MjSpec."""

from __future__ import annotations

import mujoco


def long_forearms_heavy_hands(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """Forearms of 0.38 m instead of 0.33 m and hands of 1 kg instead of 0.5 kg (in place)."""
    for side in ("left", "right"):
        spec.body(f"hand_{side}").pos = [0.38, 0, 0]
        spec.geom(f"forearm_{side}_geom").fromto = [0, 0, 0, 0.38, 0, 0]
        spec.body(f"forearm_{side}").ipos = [0.19, 0, 0]
        spec.body(f"hand_{side}").mass = 1.0
    return spec
