"""summary.json and the Python result say the same things: every number under ``robot`` in the
JSON is the robot's feature (``s.robot``) or a value of the summary itself (``s.<name>``, or its
touchdown and drives); nothing is in one shape only."""

from __future__ import annotations

from astropark.config import ParkingConfig
from astropark.experiments.parking import run_parking


def test_every_json_robot_key_is_an_attribute_of_the_python_summary():
    res = run_parking(ParkingConfig().replace({"scenario.duration_s": 0.05}), partial_record=True)
    s, doc = res.summary, res.to_json_dict()
    features = set(s.robot.to_json_dict())
    nested = set(s.touchdown.to_json_dict()) | set(s.actuation.to_json_dict())
    renamed = {"failed": "failed", "reason": "failure", "failure_kind": "failure"}
    for key in doc["robot"]:
        where = key in features or hasattr(s, key) or key in nested or hasattr(s, renamed.get(key, "-"))
        assert where, f"robot.{key} in summary.json has no counterpart on RunSummary"
    for key in ("parked", "bar_passed", "limit_reason", "bar_missed", "verdict"):
        assert key in doc
    assert doc["robot"]["hand_slip_m"] == s.hand_slip_m
