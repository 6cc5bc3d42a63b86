"""Configuration files on disk: the rigid-hands example is the tests' rigid robot."""

from __future__ import annotations

from hands import RIGID, RIGID_TOML

from astropark.config import ParkingConfig


def test_the_rigid_hands_example_is_what_the_tests_call_rigid():
    """``examples/rigid_hands.toml`` sets exactly the keys the tests' ``RIGID`` sets, and gives
    the built-in robot rigid hands (no palm travel)."""
    from_file = ParkingConfig.from_file(RIGID_TOML)
    assert from_file == ParkingConfig().replace(RIGID)
    assert from_file.robot.palm_travel_m == 0.0
